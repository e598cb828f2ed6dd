// vm_reference.c - the oracle of the muscle step: one step of every muscle: recruitment, excitation-contraction dynamics and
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
// This is the reference step the library's paths are held to, bit for bit (test_vm_paths.c):
// the library itself steps muscles only through the lane template (src/vm/vm_lanes.h, one
// lane for the scalar path), and this file is its plain form, one muscle and one unit at a
// time, for tests only. It recomputes every constant at every step (slow, and plain).
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "vm_reference.h"

#include "vm.h"
#include "vm_fastmath.h"
#include "vm_internal.h"
#include "vm_step_shared.h"

// ---------------------------------------------------------------------------
// recruitment (the lane step's is recruit_block of vm_lanes.h)

// U_eff filter of the continuous model, VMref §2.2, exact for U = u0 + ud t. T_U is 0.03 s
// while U >= U_eff and 0.15 s otherwise; with a linear U the error U - U_eff is monotone
// within a regime, so it crosses zero at most once, at a time known in closed form.
static inline double ueff_advance(double ueff, double u0, double ud, double dt, const double* decay_u) {
  double e0 = u0 - ueff;
  if (e0 == 0.0 && ud == 0.0) return ueff;
  int rising = e0 > 0.0 || (e0 == 0.0 && ud >= 0.0);
  double T = rising ? VM_TU_RISE : VM_TU_FALL, inv_T = rising ? 1.0 / VM_TU_RISE : 1.0 / VM_TU_FALL;
  double tc = dt;
  if (e0 != 0.0 && (e0 > 0.0) != (ud > 0.0) && ud != 0.0) {
    double E = ud * T / (ud * T - e0);  // e(t) = ud T + (e0 - ud T) exp(-t/T) = 0
    if (E > 0.0 && E < 1.0) tc = clamp(-T * vm_log(E), 0.0, dt);
  }
  double e = ud * T + (e0 - ud * T) * (tc == dt ? decay_u[rising ? 1 : 2] : vm_exp(-tc * inv_T));
  if (tc < dt) {
    // continue from U = U_eff in the other regime
    double T2 = rising ? VM_TU_FALL : VM_TU_RISE;
    e = ud * T2 * (1.0 - vm_exp(-(dt - tc) / T2));
  }
  return u0 + ud * dt - e;
}

// Continuous-model weights U_eff W_i (VMref §2.2, §5) of muscle i's lumped units (one per
// group) into the per-unit array w.
static inline void continuous_weights(const vm_model* m, int i, double ueff, double* w) {
  const int g0 = m->group_adr[i], n = m->group_num[i];
  double wk[VM_MAX_GROUPS], sum = 0.0;
  for (int k = 0; k < n; k++) {
    double over = ueff - m->unit_threshold[m->group_unit_adr[g0 + k]];
    wk[k] = over >= 0.0 ? over : 0.0;
    sum += wk[k];
  }
  double scale = sum > 0.0 ? ueff / sum : 0.0;
  for (int k = 0; k < n; k++) w[m->group_unit_adr[g0 + k]] = wk[k] * scale;
}

// f_env of a unit as a function of the drive x: 0 below th, else c0 + c1 x (VMref §2)
typedef struct { double th, c0, c1; } rate_code;

static inline rate_code unit_rate_code(const vm_model* m, const vm_data* d, int i, int u, const vm_fibre_type* t) {
  switch (d->drive[i]) {
    case VM_DRIVE_FENV:
      return (rate_code){-INFINITY, 0.0, 1.0};
    case VM_DRIVE_FES:
      // VMref §2.4: every recruited unit fires at the stimulus rate, in f0.5 units
      return (rate_code){m->unit_threshold[u], d->fes_rate[i] / t->f05, 0.0};
    default: {
      // VMref §2.1: f_min + (f_max - f_min)(U - U_th)/(1 - U_th), raw U (VM4-C)
      double th = m->unit_threshold[u], c1 = m->unit_rate_slope[u];
      return (rate_code){th, VM_FMIN - c1 * th, c1};
    }
  }
}


// Recruitment of muscle i over a step of h (VMref §2.2): the continuous model's U_eff and
// force weights at the step's start (into w0) and end (into d->weight); other modes' fixed
// weights, the units' PCSA shares.
static inline void recruit_step(const vm_model* m, vm_data* d, int i, double h, double* w0) {
  const int g0 = m->group_adr[i], g1 = g0 + m->group_num[i];
  if (m->recruitment[i] == VM_RECRUIT_CONTINUOUS && d->drive[i] == VM_DRIVE_EXCITATION) {
    if (d->weight_ueff_[i] == d->u_eff[i]) {  // the last step's end weights, unless U_eff was set since
      for (int g = g0; g < g1; g++) w0[m->group_unit_adr[g]] = d->weight[m->group_unit_adr[g]];
    } else {
      continuous_weights(m, i, d->u_eff[i], w0);
    }
    d->u_eff[i] = ueff_advance(d->u_eff[i], d->excitation[i], d->excitation_rate[i], h, d->decay_u_);
    continuous_weights(m, i, d->u_eff[i], d->weight);
    d->weight_ueff_[i] = d->u_eff[i];
  } else {
    for (int g = g0; g < g1; g++)
      for (int u = m->group_unit_adr[g]; u < m->group_unit_adr[g] + m->group_unit_num[g]; u++)
        w0[u] = d->weight[u] = m->unit_pcsa[u];
    d->weight_ueff_[i] = NAN;
  }
}

// The first muscle of a step's end whose state is not finite or whose fascicle left
// (0.3, l_limit) L0, as 1 + its index; L1, V1 in [L0], [L0/s]
static inline int step_failed(const vm_model* m, const vm_data* d, int i, double L1, double V1) {
  return !isfinite(L1) || !isfinite(V1) || !isfinite(d->force[i]) || L1 <= VM_L_MIN || L1 >= m->l_limit[i];
}

// ---------------------------------------------------------------------------
// per-step constants of one fibre group (muscle x fibre type), shared by its units

typedef struct {
  // constants of the group for a step size (prepare fills them when h changes)
  const vm_fibre_type* t;
  const double* fl_tab;  // the type's FL table
  int    gi;            // the group's index in the model
  int    has_sag, has_yield;
  double inv_vy;        // 1 / V_Y
  double y_decay, s_decay;   // exp(-h/T_Y), exp(-h/T_S) over the whole step; none: 1
  // activation, frozen over the step at mid-step length and velocity (VMref §3)
  double tf_rise_L;     // T_f1 L^2 [s]
  double inv_L;         // 1 / L, for the falling T_f
  double nf, nf_L;      // n_f and dn_f/dL
  double inv_af_nf;     // 1 / (a_f n_f)
  double y_target;      // steady yield at |V|; no yield: 1
  // force, linearised about mid-step (see the header comment)
  double A, A_t, A_tt, A_L;  // sum of w Af over the units: value, d/dt, (d2/dt2)/2, d/dL
  double fl, fl_L;      // FL and dFL/dL
} group_step;

// Everything one muscle's step carries from phase to phase (vm_step runs each phase over
// all muscles before the next, so that independent muscles' work overlaps in the CPU).
typedef struct {
  double h_const;              // the step size the constants below are for (0: none yet)
  int ngroup;
  group_step g[VM_MAX_GROUPS];
  double L, V, L_mid, t_mid;   // fascicle at the step start [L0, L0/s]; expansion point
  double pe1, pe1_L, pe2, pe2_L, eta;
  // musculotendon geometry
  double lmt0, vmt;            // path length at step start [m], velocity [m/s]
  double l0, l0t, cosa;        // [m], [m], [-]
  double inv_l0, inv_lmax;     // 1 / l0 [1/m], 1 / L_max [1/L0]
  double K;                    // F0 / (m_eff cos(a) L0): force [F0] to acceleration [L0/s^2]
  double se_scale, se_shift;   // the tendon's softplus argument: l_T [m] * se_scale - se_shift
  double se_slope;             // c_T L0 cos(a) / L0T: dF_SE/dL per unit sigmoid
  // the SDIRK stage being solved: V = Vhat + gh accel(Lhat + gh V, V, tt)
  double Lhat, Vhat, tt, Vs;   // Vs: the iterate
  double fse, fse_L, L_eval;   // tendon force [F0] and slope at the last evaluation
  int    solved;
} muscle_step;

// ---------------------------------------------------------------------------
// activation

// Two equal first-order stages, df_int/dt = (f_env - f_int)/T and df_eff/dt = (f_int -
// f_eff)/T (VMref §3), advanced exactly over dt for f_env = a + b t and frozen T.
static VM_ALWAYS_INLINE void cascade(double* fi, double* fe, double a, double b, double T, double dt) {
  double dt_T = dt / T;
  double E = vm_exp(-dt_T);
  double c1 = *fi - a + b * T;
  double c2 = *fe - (a - 2.0 * b * T);
  *fi = a + b * (dt - T) + c1 * E;
  *fe = a + b * (dt - 2.0 * T) + (c1 * dt_T + c2) * E;
}

// T_f, VMref §3: rising T_f1 L^2 + T_f2 f_env; falling (T_f3 + T_f4 Af)/L
static inline double tf_of(const group_step* g, int rising, double f_env, double af) {
  return rising ? g->tf_rise_L + g->t->tf2 * f_env : (g->t->tf3 + g->t->tf4 * af) * g->inv_L;
}

// One piece of a step over which f_env = a + b t is linear. The rise/fall choice of T_f
// switches where f_int - f_eff changes sign (VMref §3); that point is found by linear
// interpolation of the difference and the piece is split there.
static VM_ALWAYS_INLINE void rise_fall(const group_step* g, double af, double* fi, double* fe, double a, double b,
                                       double dt) {
  double d0 = *fi - *fe;
  int rising = d0 > 0.0 || (d0 == 0.0 && a >= *fi);
  double fi1 = *fi, fe1 = *fe;
  cascade(&fi1, &fe1, a, b, tf_of(g, rising, a + 0.5 * b * dt, af), dt);
  double d1 = fi1 - fe1;
  if (d0 != 0.0 && (rising ? d1 < 0.0 : d1 > 0.0)) {
    double ts = dt * d0 / (d0 - d1);
    cascade(fi, fe, a, b, tf_of(g, rising, a + 0.5 * b * ts, af), ts);
    double a2 = a + b * ts, rest = dt - ts;
    cascade(fi, fe, a2, b, tf_of(g, !rising, a2 + 0.5 * b * rest, af), rest);
    return;
  }
  *fi = fi1;
  *fe = fe1;
}

// Advance one unit's f_int, f_eff, Y and S over the step (VMref §3).
static void unit_advance(const group_step* g, rate_code rc, double x0, double xd, double dt, double* fi_io,
                         double* fe_io, double* Y, double* S, double af, double* f_env_end) {
  const vm_fibre_type* t = g->t;
  // the rates in locals: through the pointers every update would be a store that the
  // compiler must assume changes g (callgrind: 0.7 % of a limb step)
  double f_int = *fi_io, f_eff = *fe_io;
  double *fi = &f_int, *fe = &f_eff;
  double fe_start = *fe;
  double x1 = x0 + xd * dt;
  int on0 = x0 >= rc.th, on1 = x1 >= rc.th;
  // a unit at rest that stays unrecruited has nothing to integrate but Y and S
  if (on0 || on1 || *fi != 0.0 || *fe != 0.0) {
    double tc = dt;  // threshold crossing: f_env jumps there
    if (on0 != on1) tc = clamp((rc.th - x0) / xd, 0.0, dt);
    double a = on0 ? rc.c0 + rc.c1 * x0 : 0.0, b = on0 ? rc.c1 * xd : 0.0;
    if (tc > 0.0) rise_fall(g, af, fi, fe, a, b, tc);
    if (tc < dt) {
      double xc = x0 + xd * tc;
      a = on1 ? rc.c0 + rc.c1 * xc : 0.0;
      b = on1 ? rc.c1 * xd : 0.0;
      rise_fall(g, af, fi, fe, a, b, dt - tc);
    }
  }
  *fi_io = f_int;
  *fe_io = f_eff;
  *f_env_end = on1 ? clamp(rc.c0 + rc.c1 * x1, 0.0, INFINITY) : 0.0;

  // sag (fast types), VMref §3: S -> a_S with T_S; a_S switches where f_eff crosses 0.1
  if (g->has_sag) {
    int hi0 = fe_start >= VM_SAG_SWITCH, hi1 = *fe >= VM_SAG_SWITCH;
    double target = hi0 ? t->as2 : t->as1;
    if (hi0 == hi1) {
      *S = target + (*S - target) * g->s_decay;
    } else {
      double ts = dt * (VM_SAG_SWITCH - fe_start) / (*fe - fe_start);
      *S = target + (*S - target) * vm_exp(-ts / t->ts);
      target = hi1 ? t->as2 : t->as1;
      *S = target + (*S - target) * vm_exp(-(dt - ts) / t->ts);
    }
  }
  // yield (slow types), VMref §3, target from |V| predicted at mid-step
  *Y = g->y_target + (*Y - g->y_target) * g->y_decay;
}

// ---------------------------------------------------------------------------
// mechanics

// Af and its slope in L through n_f (VMref §3); p = Y S f_eff
static double af_and_slope_L(const group_step* g, double p, double* af_L) {
  if (!(p > 0.0)) {  // a NaN rate gives no activation
    *af_L = 0.0;
    return 0.0;
  }
  double lx = vm_log(p * g->inv_af_nf);
  double z = vm_exp(g->nf * lx);
  double ez = vm_exp(-z);
  *af_L = ez * z * (lx - 1.0) * g->nf_L;  // dz/dn_f = z (ln x - 1)
  return 1.0 - ez;
}

// FV and dFV/dV at (L, V), exact (VMref §4)
static inline double fv_and_slope(const vm_fibre_type* t, double L, double V, double* fv_V) {
  if (V <= 0.0) {
    double cv = t->cv0 + t->cv1 * L;
    double inv = 1.0 / (t->vmax + cv * V);  // one division for value and slope
    *fv_V = -t->vmax * (1.0 + cv) * inv * inv;
    return (t->vmax - V) * inv;
  }
  double av = t->av0 + t->av1 * L + t->av2 * L * L;
  double inv = 1.0 / (t->bv + V);
  *fv_V = -t->bv * (av + 1.0) * inv * inv;
  return (t->bv - av * V) * inv;
}

// Fascicle force F_CE [F0] at (L, V, t) from the linearised factors (VMref §5), with its
// slopes in V (exact) and in L (approximate: FV's own L dependence left out; Jacobian only).
static VM_ALWAYS_INLINE double fce_eval(const muscle_step* ms, double L, double V, double tt, double* F_V,
                                        double* F_L) {
  double dL = L - ms->L_mid, dt = tt - ms->t_mid;
  double pe2 = ms->pe2 + ms->pe2_L * dL;
  double F = ms->pe1 + ms->pe1_L * dL + ms->eta * V;
  double fV = ms->eta, fL = ms->pe1_L;
  for (int k = 0; k < ms->ngroup; k++) {
    const group_step* g = &ms->g[k];
    double A = g->A + (g->A_t + g->A_tt * dt) * dt + g->A_L * dL;
    if (A == 0.0) continue;
    double fl = g->fl + g->fl_L * dL, fv_V;
    double fv = fv_and_slope(g->t, L, V, &fv_V);
    double shape = fl * fv + pe2;
    F += A * shape;
    fV += A * fl * fv_V;
    fL += g->A_L * shape + A * (g->fl_L * fv + ms->pe2_L);
  }
  if (F <= 0.0) {  // VMref §5: max(0, ...)
    *F_V = *F_L = 0.0;
    return 0.0;
  }
  *F_V = fV;
  *F_L = fL;
  return F;
}

// fascicle acceleration [L0/s^2] and its slopes; the lumped mass moves along the path:
// m_eff cos(a) d2l/dt2 = F_SE - cos(a) F_CE (VMref §6, with the fixed-angle pennation choice)
static double accel(muscle_step* ms, const vm_passive* p, const double* sp_tab, double L, double V, double* a_L,
                    double* a_V) {
  double x = (ms->lmt0 + ms->vmt * ms->tt - L * ms->l0 * ms->cosa) * ms->se_scale - ms->se_shift;
  double sig;
  ms->fse = p->ct * p->kt * vm_softplus_table(sp_tab, x, &sig);
  ms->fse_L = -sig * ms->se_slope;
  ms->L_eval = L;
  double F_V, F_L;
  double fce = fce_eval(ms, L, V, ms->tt, &F_V, &F_L);
  *a_L = ms->K * (ms->fse_L - ms->cosa * F_L);
  *a_V = -ms->K * ms->cosa * F_V;
  return ms->K * (ms->fse - ms->cosa * fce);
}

// Newton on every muscle's current stage, one update per muscle per sweep, so that the
// muscles' updates are independent work. A muscle is solved once its update is below
// NEWTON_TOL: Newton converges quadratically here, so the error left is of order the
// square of that update. Measured against a tolerance of 1e-8: on the planar arm's 3.5 s
// quick-start run, force within 2.1e-6 F0 and fascicle length within 8e-7 L0; on 1 s of
// the cat's walk, within 1.7e-5 F0 (sart). 1e-3 gave 2.8e-7 and 5.7e-7 F0 but needed a
// second update in half the limb's stages (3.1 updates per muscle-step against 2.0); the
// step-size error, 1.8e-4 F0 at 1 ms, is ten to a hundred times more.
static void solve_stages(muscle_step* S, int n, const vm_passive* p, const double* sp_tab, double gh, int* iters) {
  for (int sweep = 0; sweep < NEWTON_MAX; sweep++) {
    int open = 0;
    for (int i = 0; i < n; i++) {
      muscle_step* ms = &S[i];
      if (ms->solved) continue;
      double a_L, a_V, V = ms->Vs;
      double a = accel(ms, p, sp_tab, ms->Lhat + gh * V, V, &a_L, &a_V);
      double r = V - ms->Vhat - gh * a;
      double J = 1.0 - gh * (gh * a_L + a_V);
      double step = r / J;
      ms->Vs = V - step;
      (*iters)++;
      ms->solved = fabs(step) < NEWTON_TOL * (1.0 + fabs(V));
      open += !ms->solved;
    }
    if (!open) return;
  }
}

// Phase 1: fascicle state, recruitment weights at the step's start and end, and the
// per-group constants of the step.
// The constants of a muscle's step for step size h: its geometry with the quotients the step
// would otherwise divide for, and its groups' types, tables and whole-step decays. The
// scratch keeps them, so prepare fills them once per h.
static void step_constants(const vm_model* m, int i, double h, muscle_step* ms) {
  const vm_passive* p = &m->passive;
  ms->h_const = h;
  ms->ngroup = m->group_num[i];
  ms->l0 = m->l0[i];
  ms->l0t = m->l0t[i];
  ms->cosa = m->cos_penn[i];
  ms->inv_l0 = 1.0 / ms->l0;
  ms->inv_lmax = 1.0 / m->lmax[i];
  ms->K = m->f0[i] / (m->m_eff[i] * ms->cosa * ms->l0);
  ms->se_scale = 1.0 / (ms->l0t * p->kt);
  ms->se_shift = p->lrt / p->kt;
  ms->se_slope = p->ct * ms->l0 * ms->cosa / ms->l0t;
  ms->eta = p->eta;
  for (int k = 0; k < ms->ngroup; k++) {
    group_step* g = &ms->g[k];
    const int gi = m->group_adr[i] + k, ti = m->group_type[gi];
    const vm_fibre_type* t = g->t = &m->type[ti];
    g->gi = gi;
    g->fl_tab = m->fl_table + (size_t)ti * VM_TABLE_NODES * 4;
    g->has_yield = t->cy != 0.0;
    g->has_sag = t->as1 != 1.0 || t->as2 != 1.0;
    g->inv_vy = g->has_yield ? 1.0 / t->vy : 0.0;
    g->y_decay = g->has_yield ? vm_exp(-h / t->ty) : 1.0;
    g->s_decay = g->has_sag ? vm_exp(-h / t->ts) : 1.0;
  }
}

static void prepare(const vm_model* m, vm_data* d, int i, double h, muscle_step* ms, double* w0) {
  const vm_passive* p = &m->passive;
  if (ms->h_const != h) step_constants(m, i, h, ms);
  const double inv_l0 = ms->inv_l0;
  ms->L = d->lce[i] * inv_l0;
  ms->V = d->vce[i] * inv_l0;
  // mid-step predictions from the last step's velocity and acceleration, for the frozen
  // coefficients of the activation stages (T_f, n_f, yield)
  const double L_mid = ms->L + 0.5 * h * ms->V;
  const double V_mid = d->clamped[i] ? ms->V : ms->V + 0.5 * h * d->ace[i] * inv_l0;
  ms->L_mid = L_mid;
  ms->t_mid = 0.5 * h;
  recruit_step(m, d, i, h, w0);
  const double inv_L = 1.0 / L_mid;
  for (int k = 0; k < ms->ngroup; k++) {
    group_step* g = &ms->g[k];
    const vm_fibre_type* t = g->t;
    g->tf_rise_L = t->tf1 * L_mid * L_mid;
    g->inv_L = inv_L;
    g->nf = vm_nf(t->nf0, t->nf1, g->inv_L);
    g->nf_L = g->nf > VM_NF_FLOOR ? -t->nf1 * g->inv_L * g->inv_L : 0.0;
    g->inv_af_nf = 1.0 / (t->af * g->nf);
    // VMref §3: steady yield 1 - c_Y (1 - exp(-|V|/V_Y)), reached with T_Y
    g->y_target = g->has_yield ? 1.0 - t->cy * (1.0 - vm_exp(-fabs(V_mid) * g->inv_vy)) : 1.0;
    if (!vm_table(g->fl_tab, L_mid, &g->fl, &g->fl_L)) fl_and_slope(t, L_mid, vm_log(L_mid), &g->fl, &g->fl_L);
    d->group_fl_[g->gi] = g->fl;  // for the energetics, at no extra cost
    g->A = g->A_t = g->A_tt = g->A_L = 0.0;
  }
  // passive elements about mid-step length (VMref §4)
  double sig;
  double pe1_x;
  const double inv_lmax = ms->inv_lmax;
  if (vm_table(m->pe1_table, L_mid * inv_lmax, &ms->pe1, &pe1_x)) {
    ms->pe1_L = pe1_x * inv_lmax;
  } else {
    ms->pe1 = p->c1 * p->k1 * softplus_slope((L_mid / m->lmax[i] - p->lr1) / p->k1, &sig);
    ms->pe1_L = p->c1 * sig / m->lmax[i];
  }
  ms->pe2 = ms->pe2_L = 0.0;
  if (p->c2 * p->k2 * (L_mid - p->lr2) < 0.0) {  // PE2 = min(0, ...) is non-zero only here
    double e2 = vm_exp(p->k2 * (L_mid - p->lr2));
    ms->pe2 = p->c2 * (e2 - 1.0);
    ms->pe2_L = p->c2 * p->k2 * e2;
  }
  ms->lmt0 = d->lmt[i];
  ms->vmt = d->vmt[i];
  ms->solved = d->clamped[i];
}

// Phase 2: one unit's activation over the step; falling T_f uses Af at mid-step,
// extrapolated from the last step's rate of change.
static void activate(const vm_model* m, vm_data* d, int i, int u, double h, const group_step* g) {
  double af0 = d->af[u];
  d->af_start_[u] = af0;
  double af_mid_guess = clamp(af0 + 0.5 * h * d->af_rate_[u], 0.0, 1.0);
  unit_advance(g, unit_rate_code(m, d, i, u, g->t), d->excitation[i], d->excitation_rate[i], h, &d->f_int[u],
               &d->f_eff[u], &d->yield[u], &d->sag[u], af_mid_guess, &d->f_env[u]);
}

// the fibre group of unit u, in its muscle's step state
static inline const group_step* unit_group_step(const vm_model* m, const muscle_step* S, int u) {
  int gi = m->unit_group[u], i = m->group_muscle[gi];
  return &S[i].g[gi - m->group_adr[i]];
}

// Phase 3a: Af exactly at the step's end (VMref §3), at mid-step length, with its length
// slope, for every unit of every muscle: into d->af and d->af_slope_.
static void af_all_units(const vm_model* m, vm_data* d, const muscle_step* S) {
  for (int u = 0; u < m->nunit; u++)
    d->af[u] = af_and_slope_L(unit_group_step(m, S, u), d->yield[u] * d->sag[u] * d->f_eff[u], &d->af_slope_[u]);
}

// Phase 3b: across the step Af is interpolated between its exact start and end values,
// and w(t) Af(t), both linear in t, is expanded about mid-step (exact at both ends).
static void accumulate_af(vm_data* d, int u, double inv_h, const muscle_step* ms, group_step* g, const double* w0) {
  double af1 = d->af[u], af_L = d->af_slope_[u];
  double af0 = d->af_start_[u] + af_L * (ms->L_mid - ms->L);  // the start value, moved to mid-step length
  double wa = w0[u], wb = d->weight[u];
  double wm = 0.5 * (wa + wb), w_t = (wb - wa) * inv_h;
  double am = 0.5 * (af0 + af1), a_t = (af1 - af0) * inv_h;
  g->A += wm * am;
  g->A_t += w_t * am + wm * a_t;
  g->A_tt += w_t * a_t;
  g->A_L += wm * af_L;
}

// ---------------------------------------------------------------------------

static int step_scalar(const vm_model* m, vm_data* d, double h, muscle_step* S) {
  d->newton_iters = 0;
  const vm_passive* p = &m->passive;
  double* w0 = d->weight_start_;
  const int n = m->nmuscle;
  const double inv_h = 1.0 / h;
  {  // U_eff's decays over a whole step, as ueff_advance takes them (the lane steps keep them by h)
    d->decay_u_[0] = h;
    d->decay_u_[1] = vm_exp(-h * (1.0 / VM_TU_RISE));
    d->decay_u_[2] = vm_exp(-h * (1.0 / VM_TU_FALL));
  }
  for (int i = 0; i < n; i++) prepare(m, d, i, h, &S[i], w0);
  for (int i = 0; i < n; i++)
    for (int k = 0; k < m->group_num[i]; k++) {
      const int g = m->group_adr[i] + k;
      for (int u = m->group_unit_adr[g]; u < m->group_unit_adr[g] + m->group_unit_num[g]; u++) activate(m, d, i, u, h, &S[i].g[k]);
    }
  af_all_units(m, d, S);
  for (int i = 0; i < n; i++)
    for (int k = 0; k < m->group_num[i]; k++) {
      const int g = m->group_adr[i] + k;
      for (int u = m->group_unit_adr[g]; u < m->group_unit_adr[g] + m->group_unit_num[g]; u++)
        accumulate_af(d, u, inv_h, &S[i], &S[i].g[k], w0);
    }

  // mechanics: stage 1 at t + gamma h, from the guess V + gamma h a_n
  const double gh = SDIRK_GAMMA * h, inv_gh = 1.0 / gh;
  for (int i = 0; i < n; i++) {
    muscle_step* ms = &S[i];
    ms->Lhat = ms->L;
    ms->Vhat = ms->V;
    ms->tt = gh;
    ms->Vs = ms->V + gh * d->ace[i] / ms->l0;
  }
  solve_stages(S, n, p, m->softplus_table, gh, &d->newton_iters);
  // stage 2 at t + h (stiffly accurate: it is the step's result)
  for (int i = 0; i < n; i++) {
    muscle_step* ms = &S[i];
    if (d->clamped[i]) continue;
    double V1 = ms->Vs, acc1 = (V1 - ms->V) * inv_gh;
    ms->Lhat = ms->L + (h - gh) * V1;
    ms->Vhat = ms->V + (h - gh) * acc1;
    ms->tt = h;
    ms->Vs = V1 + (h - gh) * acc1;
    ms->solved = 0;
  }
  solve_stages(S, n, p, m->softplus_table, gh, &d->newton_iters);

  int failed = 0;
  for (int i = 0; i < n; i++) {
    muscle_step* ms = &S[i];
    double L1, V1;
    if (d->clamped[i]) {
      // fascicle prescribed: L = L + V t (VMref §11 validation protocols)
      L1 = ms->L + ms->V * h;
      V1 = ms->V;
      double F_V, F_L;
      d->force[i] = m->f0[i] * fce_eval(ms, L1, V1, h, &F_V, &F_L);
      d->ace[i] = 0.0;
    } else {
      V1 = ms->Vs;
      L1 = ms->Lhat + gh * V1;
      // tendon force at the solved state, from the last evaluation moved by the last update
      d->force[i] = m->f0[i] * (ms->fse + ms->fse_L * (L1 - ms->L_eval));
      d->ace[i] = (V1 - ms->Vhat) * inv_gh * ms->l0;
      d->lmt[i] += d->vmt[i] * h;
      if (L1 < VM_L_FLOOR) slack_floor(m, d, i, &L1, &V1);
    }
    for (int g = m->group_adr[i]; g < m->group_adr[i] + m->group_num[i]; g++)
      for (int u = m->group_unit_adr[g]; u < m->group_unit_adr[g] + m->group_unit_num[g]; u++) {
        double af = d->af[u] + d->af_slope_[u] * (L1 - ms->L_mid);
        af = clamp(af, 0.0, 1.0);
        d->af_rate_[u] = (af - d->af_start_[u]) * inv_h;
        d->af[u] = af;
      }
    d->lce[i] = L1 * ms->l0;
    d->vce[i] = V1 * ms->l0;
    d->excitation[i] += d->excitation_rate[i] * h;
    if (!failed && step_failed(m, d, i, L1, V1)) failed = i + 1;
  }
  return failed;
}

struct vm_reference {
  muscle_step* S;  // one per muscle
};

vm_reference* vm_reference_new(const vm_model* m) {
  vm_reference* r = calloc(1, sizeof *r);
  if (r) r->S = calloc((size_t)m->nmuscle + 1, sizeof *r->S);
  if (r && !r->S) {
    free(r);
    return NULL;
  }
  return r;
}

void vm_reference_free(vm_reference* r) {
  if (!r) return;
  free(r->S);
  free(r);
}

int vm_reference_step(vm_reference* r, const vm_model* m, vm_data* d, double h) {
  if (!(h > 0.0 && h < INFINITY)) return -1;
  for (int i = 0; i < m->nmuscle; i++) r->S[i].h_const = 0.0;  // every constant afresh
  return step_scalar(m, d, h, r->S);
}
