// vm_step.c - one step of every muscle: recruitment, excitation-contraction dynamics and
// musculotendon mechanics (VMref §2, §3, §5, §6). No allocation, no I/O.
//
// Integrator, and why:
// - Activation (U_eff, f_int, f_eff, Y, S) is linear in its state once its time constant is
//   frozen, so each stage is advanced by its exact solution for a linear input over the step
//   (exponential integrators). The switches that make these equations discontinuous (T_U
//   rising/falling, T_f rising/falling, a_S at f_eff = 0.1, each unit's recruitment threshold)
//   are located inside the step and the step is split there; otherwise a 1 ms step drifts by
//   ~3e-3 F0 against a fine one (VMref §3). T_f is frozen at mid-piece f_env and mid-step L.
// - The fascicle mass against the tendon is stiff when active: dF/dV / m is ~5e4 1/s, so
//   explicit steps diverge at 1 ms (VMref §6). The mechanics use the two-stage, L-stable,
//   stiffly accurate SDIRK of Alexander (1977) (gamma = 1 - 1/sqrt 2, second order), each
//   stage solved by a scalar Newton on fascicle velocity whose Jacobian includes dF/dV and the
//   tendon stiffness. L-stability damps the 150 Hz tendon-mass mode, an artefact of the
//   lumped mass, instead of letting it ring.
// - Within a step the fascicle moves ~1e-3 L0, so the length-dependent factors (FL, PE1,
//   PE2, Af through n_f) are expanded to first order about the mid-step length, and Af is
//   interpolated in time between its exact values at the step's start and end: one
//   evaluation of the transcendental factors per step, error O((V dt)^2). The tendon (stiff toe, curvature c_T/k_T ~ 6e3) and FV are evaluated
//   exactly at every Newton iterate.
#include <math.h>

#include "vm.h"
#include "vm_internal.h"

#define SDIRK_GAMMA 0.29289321881345248  // 1 - 1/sqrt(2)
#define NEWTON_MAX 20
#define NEWTON_TOL 1e-10                 // on V [L0/s]

// ---------------------------------------------------------------------------
// activation

// Two equal first-order stages, df_int/dt = (f_env - f_int)/T and df_eff/dt = (f_int -
// f_eff)/T (VMref §3), advanced exactly over dt for f_env = a + b t and frozen T.
static void cascade(double* fi, double* fe, double a, double b, double T, double dt) {
  double E = exp(-dt / T);
  double c1 = *fi - a + b * T;
  double c2 = *fe - (a - 2.0 * b * T);
  *fi = a + b * (dt - T) + c1 * E;
  *fe = a + b * (dt - 2.0 * T) + (c1 * dt / T + c2) * E;
}

// One piece of a step over which f_env = a + b t is linear. The rise/fall choice of T_f
// switches where f_int - f_eff changes sign (VMref §3); that point is found by linear
// interpolation of the difference and the piece is split there.
static void rise_fall(const vm_fibre_type* t, double L, double af, double* fi, double* fe,
                      double a, double b, double dt) {
  double d0 = *fi - *fe;
  int rising = d0 > 0.0 || (d0 == 0.0 && a >= *fi);
  double fi1 = *fi, fe1 = *fe;
  cascade(&fi1, &fe1, a, b, vm_tf(t, rising, L, a + 0.5 * b * dt, af), dt);
  double d1 = fi1 - fe1;
  if (d0 != 0.0 && (rising ? d1 < 0.0 : d1 > 0.0)) {
    double ts = dt * d0 / (d0 - d1);
    cascade(fi, fe, a, b, vm_tf(t, rising, L, a + 0.5 * b * ts, af), ts);
    double a2 = a + b * ts, rest = dt - ts;
    cascade(fi, fe, a2, b, vm_tf(t, !rising, L, a2 + 0.5 * b * rest, af), rest);
    return;
  }
  *fi = fi1;
  *fe = fe1;
}

// U_eff filter of the continuous model, VMref §2.2, exact for U = u0 + ud t. T_U is 0.03 s
// while U >= U_eff and 0.15 s otherwise; with a linear U the error U - U_eff is monotone
// within a regime, so it crosses zero at most once, at a time known in closed form.
static double ueff_advance(double ueff, double u0, double ud, double dt) {
  double e0 = u0 - ueff;
  int rising = e0 > 0.0 || (e0 == 0.0 && ud >= 0.0);
  double T = rising ? VM_TU_RISE : VM_TU_FALL;
  double tc = dt;
  if (e0 != 0.0 && (e0 > 0.0) != (ud > 0.0) && ud != 0.0) {
    double E = ud * T / (ud * T - e0);  // e(t) = ud T + (e0 - ud T) exp(-t/T) = 0
    if (E > 0.0 && E < 1.0) tc = fmin(dt, -T * log(E));
  }
  double e = ud * T + (e0 - ud * T) * exp(-tc / T);
  if (tc < dt) {
    // continue from U = U_eff in the other regime
    double T2 = rising ? VM_TU_FALL : VM_TU_RISE;
    e = ud * T2 + (0.0 - ud * T2) * exp(-(dt - tc) / T2);
  }
  return u0 + ud * dt - e;
}

// Continuous-model weights U_eff W_i (VMref §2.2, §5) into w (one per lumped unit).
static void continuous_weights(const vm_model* m, int i, double ueff, double* w) {
  int u0 = m->unit_adr[i], n = m->unit_num[i];
  double sum = 0.0;
  for (int k = 0; k < n; k++) {
    double over = ueff - m->unit_threshold[u0 + k];
    w[k] = over >= 0.0 ? over : 0.0;
    sum += w[k];
  }
  double scale = sum > 0.0 ? ueff / sum : 0.0;
  for (int k = 0; k < n; k++) w[k] *= scale;
}

// f_env of a unit as a function of the drive x: 0 below th, else c0 + c1 x (VMref §2)
typedef struct { double th, c0, c1; } rate_code;

static rate_code unit_rate_code(const vm_model* m, const vm_data* d, int i, int u) {
  const vm_fibre_type* t = &m->type[m->group_type[m->unit_group[u]]];
  switch (d->drive[i]) {
    case VM_DRIVE_FENV:
      return (rate_code){-INFINITY, 0.0, 1.0};
    case VM_DRIVE_FES:
      // VMref §2.4: every recruited unit fires at the stimulus rate, in f0.5 units
      return (rate_code){m->unit_threshold[u], d->fes_rate[i] / t->f05, 0.0};
    default: {
      // VMref §2.1: f_min + (f_max - f_min)(U - U_th)/(1 - U_th), raw U (VM4-C)
      double th = m->unit_threshold[u];
      double c1 = (VM_FMAX - VM_FMIN) / (1.0 - th);
      return (rate_code){th, VM_FMIN - c1 * th, c1};
    }
  }
}

// Advance one unit's f_int, f_eff, Y and S over the step (VMref §3).
static void unit_advance(const vm_fibre_type* t, rate_code rc, double x0, double xd, double L,
                         double V, double dt, double* fi, double* fe, double* Y, double* S,
                         double af, double* f_env_end) {
  double fe_start = *fe;
  double x1 = x0 + xd * dt;
  int on0 = x0 >= rc.th, on1 = x1 >= rc.th;
  double tc = dt;  // threshold crossing: f_env jumps there
  if (on0 != on1) tc = fmin(dt, fmax(0.0, (rc.th - x0) / xd));
  double a = on0 ? rc.c0 + rc.c1 * x0 : 0.0, b = on0 ? rc.c1 * xd : 0.0;
  if (tc > 0.0) rise_fall(t, L, af, fi, fe, a, b, tc);
  if (tc < dt) {
    double xc = x0 + xd * tc;
    a = on1 ? rc.c0 + rc.c1 * xc : 0.0;
    b = on1 ? rc.c1 * xd : 0.0;
    rise_fall(t, L, af, fi, fe, a, b, dt - tc);
  }
  *f_env_end = on1 ? fmax(0.0, rc.c0 + rc.c1 * x1) : 0.0;

  // sag (fast types), VMref §3: S -> a_S with T_S; a_S switches where f_eff crosses 0.1
  if (t->as1 != 1.0 || t->as2 != 1.0) {
    int hi0 = fe_start >= VM_SAG_SWITCH, hi1 = *fe >= VM_SAG_SWITCH;
    double ts = dt;
    if (hi0 != hi1) ts = dt * (VM_SAG_SWITCH - fe_start) / (*fe - fe_start);
    double target = hi0 ? t->as2 : t->as1;
    *S = target + (*S - target) * exp(-ts / t->ts);
    if (ts < dt) {
      target = hi1 ? t->as2 : t->as1;
      *S = target + (*S - target) * exp(-(dt - ts) / t->ts);
    }
  }
  // yield (slow types), VMref §3, target from |V| predicted at mid-step; T_Y from the type
  if (t->cy != 0.0) {
    double target = vm_yield_target(t, V);
    *Y = target + (*Y - target) * exp(-dt / t->ty);
  }
}

// ---------------------------------------------------------------------------
// mechanics

typedef struct {
  const vm_fibre_type* t;
  double A, A_t, A_tt, A_L;  // sum of w Af over the group's units at mid-step; d/dt,
                             // (d2/dt2)/2 and d/dL
  double fl, fl_L;      // FL and dFL/dL at mid-step length
} group_lin;

typedef struct {
  int ngroup;
  group_lin g[VM_MAX_GROUPS];
  double L_mid, t_mid;
  double pe1, pe1_L, pe2, pe2_L, eta;
} muscle_lin;

// FL and its derivative (VMref §4)
static void fl_and_slope(const vm_fibre_type* t, double L, double* fl, double* fl_L) {
  double Lb = pow(L, t->beta);
  double s = (Lb - 1.0) / t->omega;
  double as = fabs(s);
  double p = as > 0.0 ? pow(as, t->rho) : 0.0;
  *fl = exp(-p);
  double dp_ds = as > 0.0 ? t->rho * p / s : 0.0;  // d|s|^rho/ds = rho |s|^rho / s
  *fl_L = -(*fl) * dp_ds * t->beta * Lb / (L * t->omega);
}

// Af and its slope in L through n_f (VMref §3); p = Y S f_eff
static double af_and_slope_L(const vm_fibre_type* t, double p, double nf, double nf_L, double* af_L) {
  if (p <= 0.0) {
    *af_L = 0.0;
    return 0.0;
  }
  double lx = log(p / (t->af * nf));
  double z = exp(nf * lx);
  double ez = exp(-z);
  *af_L = ez * z * (lx - 1.0) * nf_L;  // dz/dn_f = z (ln x - 1)
  return 1.0 - ez;
}

// FV and dFV/dV at (L, V), exact (VMref §4)
static double fv_and_slope(const vm_fibre_type* t, double L, double V, double* fv_V) {
  if (V <= 0.0) {
    double cv = t->cv0 + t->cv1 * L;
    double den = t->vmax + cv * V;
    *fv_V = -t->vmax * (1.0 + cv) / (den * den);
    return (t->vmax - V) / den;
  }
  double av = t->av0 + t->av1 * L + t->av2 * L * L;
  double den = t->bv + V;
  *fv_V = -t->bv * (av + 1.0) / (den * den);
  return (t->bv - av * V) / den;
}

// Fascicle force F_CE [F0] at (L, V, t) from the linearised factors (VMref §5), with its
// slopes in V (exact) and in L (approximate: FV's own L dependence left out; Jacobian only).
static double fce_eval(const muscle_lin* ml, double L, double V, double tt, double* F_V, double* F_L) {
  double dL = L - ml->L_mid, dt = tt - ml->t_mid;
  double pe2 = ml->pe2 + ml->pe2_L * dL;
  double F = ml->pe1 + ml->pe1_L * dL + ml->eta * V;
  double fV = ml->eta, fL = ml->pe1_L;
  for (int k = 0; k < ml->ngroup; k++) {
    const group_lin* g = &ml->g[k];
    double A = g->A + (g->A_t + g->A_tt * dt) * dt + g->A_L * dL;
    if (A == 0.0) continue;
    double fl = g->fl + g->fl_L * dL, fv_V;
    double fv = fv_and_slope(g->t, L, V, &fv_V);
    double shape = fl * fv + pe2;
    F += A * shape;
    fV += A * fl * fv_V;
    fL += g->A_L * shape + A * (g->fl_L * fv + ml->pe2_L);
  }
  if (F <= 0.0) {  // VMref §5: max(0, ...)
    *F_V = *F_L = 0.0;
    return 0.0;
  }
  *F_V = fV;
  *F_L = fL;
  return F;
}

typedef struct {
  double lmt0, vmt;     // path length at step start [m], velocity [m/s]
  double l0, l0t, cosa; // [m], [m], [-]
  double K;             // F0 / (m_eff cos(a) L0): force [F0] to acceleration [L0/s^2]
  const vm_passive* p;
} mt_geom;

// fascicle acceleration [L0/s^2] and its slopes; the lumped mass moves along the path:
// m_eff cos(a) d2l/dt2 = F_SE - cos(a) F_CE (VMref §6, with the fixed-angle pennation choice)
static double accel(const muscle_lin* ml, const mt_geom* g, double L, double V, double tt,
                    double* a_L, double* a_V, double* fse_out) {
  double x = ((g->lmt0 + g->vmt * tt - L * g->l0 * g->cosa) / g->l0t - g->p->lrt) / g->p->kt;
  double fse = g->p->ct * g->p->kt * vm_softplus(x);
  double fse_L = -g->p->ct * vm_sigmoid(x) * g->l0 * g->cosa / g->l0t;
  double F_V, F_L;
  double fce = fce_eval(ml, L, V, tt, &F_V, &F_L);
  *a_L = g->K * (fse_L - g->cosa * F_L);
  *a_V = -g->K * g->cosa * F_V;
  *fse_out = fse;
  return g->K * (fse - g->cosa * fce);
}

// Solve one SDIRK stage, V = Vhat + gh accel(Lhat + gh V, V, tt), by Newton on V.
static double stage_solve(const muscle_lin* ml, const mt_geom* g, double Lhat, double Vhat,
                          double gh, double tt, double V, int* iters, double* fse) {
  for (int k = 0; k < NEWTON_MAX; k++) {
    double a_L, a_V;
    double a = accel(ml, g, Lhat + gh * V, V, tt, &a_L, &a_V, fse);
    double r = V - Vhat - gh * a;
    double J = 1.0 - gh * (gh * a_L + a_V);
    double step = r / J;
    V -= step;
    (*iters)++;
    if (fabs(step) < NEWTON_TOL * (1.0 + fabs(V))) break;
  }
  return V;
}

// ---------------------------------------------------------------------------

int vm_step(const vm_model* m, vm_data* d, double h) {
  d->newton_iters = 0;
  for (int i = 0; i < m->nmuscle; i++) {
    const double l0 = m->l0[i];
    const double L = d->lce[i] / l0, V = d->vce[i] / l0;
    // mid-step predictions from the last step's velocity and acceleration, for the frozen
    // coefficients of the activation stages (T_f, n_f, yield)
    const double L_mid = L + 0.5 * h * V;
    const double V_mid = d->clamped[i] ? V : V + 0.5 * h * d->ace[i] / l0;
    const double x0 = d->excitation[i], xd = d->excitation_rate[i];
    const int continuous = m->recruitment[i] == VM_RECRUIT_CONTINUOUS && d->drive[i] == VM_DRIVE_EXCITATION;
    const int u0 = m->unit_adr[i], nu = m->unit_num[i];

    // recruitment and activation over the step
    double w0[VM_MAX_GROUPS], w1[VM_MAX_GROUPS];
    double ueff1 = d->u_eff[i];
    if (continuous) {
      continuous_weights(m, i, d->u_eff[i], w0);
      ueff1 = ueff_advance(d->u_eff[i], x0, xd, h);
      continuous_weights(m, i, ueff1, w1);
      d->u_eff[i] = ueff1;
    }
    muscle_lin ml = {.ngroup = m->group_num[i], .L_mid = L_mid, .t_mid = 0.5 * h};
    for (int k = 0; k < ml.ngroup; k++) {
      group_lin* g = &ml.g[k];
      g->t = &m->type[m->group_type[m->group_adr[i] + k]];
      fl_and_slope(g->t, L_mid, &g->fl, &g->fl_L);
      g->A = g->A_t = g->A_tt = g->A_L = 0.0;
    }
    for (int u = u0; u < u0 + nu; u++) {
      int k = m->unit_group[u] - m->group_adr[i];
      group_lin* g = &ml.g[k];
      const vm_fibre_type* t = g->t;
      // falling T_f uses Af at mid-step, extrapolated from the last step's rate of change
      double af0 = d->af[u];
      d->af_start_[u] = af0;
      double af_mid_guess = fmin(1.0, fmax(0.0, af0 + 0.5 * h * d->af_rate_[u]));
      unit_advance(t, unit_rate_code(m, d, i, u), x0, xd, L_mid, V_mid, h, &d->f_int[u], &d->f_eff[u],
                   &d->yield[u], &d->sag[u], af_mid_guess, &d->f_env[u]);
      // Af exactly at the step's end (VMref §3), at mid-step length, with its length slope;
      // across the step Af is interpolated between its exact start and end values
      double p1 = d->yield[u] * d->sag[u] * d->f_eff[u];
      double nf = t->nf0 + t->nf1 * (1.0 / L_mid - 1.0), nf_L = -t->nf1 / (L_mid * L_mid);
      double af_L;
      double af1 = af_and_slope_L(t, p1, nf, nf_L, &af_L);
      af0 += af_L * (L_mid - L);  // the start value, moved to mid-step length
      double wa = continuous ? w0[u - u0] : m->unit_pcsa[u];
      double wb = continuous ? w1[u - u0] : m->unit_pcsa[u];
      // w(t) Af(t), both linear in t, expanded about mid-step: exact at both ends
      double wm = 0.5 * (wa + wb), w_t = (wb - wa) / h;
      double am = 0.5 * (af0 + af1), a_t = (af1 - af0) / h;
      g->A += wm * am;
      g->A_t += w_t * am + wm * a_t;
      g->A_tt += w_t * a_t;
      g->A_L += wm * af_L;
      d->weight[u] = wb;
      d->af[u] = af1;
      d->af_slope_[u] = af_L;
    }

    // passive elements about mid-step length (VMref §4)
    const vm_passive* p = &m->passive;
    double xs = (L_mid / m->lmax[i] - p->lr1) / p->k1;
    ml.pe1 = p->c1 * p->k1 * vm_softplus(xs);
    ml.pe1_L = p->c1 * vm_sigmoid(xs) / m->lmax[i];
    ml.eta = p->eta;
    double e2 = exp(p->k2 * (L_mid - p->lr2));
    double pe2 = p->c2 * (e2 - 1.0);
    ml.pe2 = pe2 < 0.0 ? pe2 : 0.0;
    ml.pe2_L = pe2 < 0.0 ? p->c2 * p->k2 * e2 : 0.0;

    double L1, V1;
    if (d->clamped[i]) {
      // fascicle prescribed: L = L + V t (VMref §11 validation protocols)
      L1 = L + V * h;
      V1 = V;
      double F_V, F_L;
      d->force[i] = m->f0[i] * fce_eval(&ml, L1, V1, h, &F_V, &F_L);
      d->ace[i] = 0.0;
    } else {
      mt_geom geom = {.lmt0 = d->lmt[i], .vmt = d->vmt[i], .l0 = l0, .l0t = m->l0t[i],
                      .cosa = m->cos_penn[i], .p = p};
      geom.K = m->f0[i] / (m->m_eff[i] * geom.cosa * l0);
      const double gh = SDIRK_GAMMA * h;
      double fse;
      // stage 1 at t + gamma h
      double Vs1 = stage_solve(&ml, &geom, L, V, gh, gh, V, &d->newton_iters, &fse);
      double acc1 = (Vs1 - V) / gh;
      // stage 2 at t + h (stiffly accurate: it is the step's result)
      double Lhat = L + (h - gh) * Vs1, Vhat = V + (h - gh) * acc1;
      V1 = stage_solve(&ml, &geom, Lhat, Vhat, gh, h, Vs1 + (h - gh) * acc1, &d->newton_iters, &fse);
      L1 = Lhat + gh * V1;
      // tendon force at the solved state, exact
      double xt = ((d->lmt[i] + d->vmt[i] * h - L1 * l0 * geom.cosa) / m->l0t[i] - p->lrt) / p->kt;
      fse = p->ct * p->kt * vm_softplus(xt);
      d->force[i] = m->f0[i] * fse;
      d->ace[i] = (V1 - Vhat) / gh * l0;
      d->lmt[i] += d->vmt[i] * h;
    }
    for (int u = u0; u < u0 + nu; u++) {
      double af = d->af[u] + d->af_slope_[u] * (L1 - L_mid);
      af = af < 0.0 ? 0.0 : (af > 1.0 ? 1.0 : af);
      d->af_rate_[u] = (af - d->af_start_[u]) / h;
      d->af[u] = af;
    }
    d->lce[i] = L1 * l0;
    d->vce[i] = V1 * l0;
    d->excitation[i] = x0 + xd * h;
    if (!isfinite(L1) || !isfinite(V1) || !isfinite(d->force[i]) || L1 <= VM_L_MIN || L1 >= m->l_limit[i])
      return i + 1;
  }
  return 0;
}
