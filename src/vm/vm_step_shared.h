// vm_step_shared.h - the scalar pieces of the muscle step (vm_lanes.h): recruitment, which
// runs per muscle, and the rare branches that the lane step hands to one lane at a time.
// The plain reference step of the tests (tests/reference/vm_reference.c) includes them too.
// Not installed.
#ifndef SINEW_VM_STEP_SHARED_H_
#define SINEW_VM_STEP_SHARED_H_

#include <math.h>

#include "vm.h"
#include "vm_fastmath.h"
#include "vm_internal.h"

#define SDIRK_GAMMA 0.29289321881345248  // 1 - 1/sqrt(2)
#define NEWTON_MAX 20
#define NEWTON_TOL 3e-2                  // on the Newton update of V [L0/s]; see solve_stages

// x limited to [lo, hi]; plain comparisons, which inline (fmin/fmax may be calls)
static inline double clamp(double x, double lo, double hi) { return x < lo ? lo : (x > hi ? hi : x); }

// ln(1 + e^x) and its derivative 1/(1 + e^-x), sharing one exponential
static inline double softplus_slope(double x, double* slope) {
  double E = vm_exp(-fabs(x));
  double inv = 1.0 / (1.0 + E);
  *slope = x >= 0.0 ? inv : E * inv;
  return (x > 0.0 ? x : 0.0) + vm_log1p(E);
}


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


// FL and dFL/dL at L, given ln L (VMref §4: exp(-|(L^beta - 1)/omega|^rho))
static inline void fl_and_slope(const vm_fibre_type* t, double L, double lnL, double* fl, double* fl_L) {
  double Lb = vm_exp(t->beta * lnL);
  double s = (Lb - 1.0) / t->omega;
  double as = fabs(s);
  double p = as > 0.0 ? vm_exp(t->rho * vm_log(as)) : 0.0;
  *fl = vm_exp(-p);
  double dp_ds = as > 0.0 ? t->rho * p / s : 0.0;  // d|s|^rho/ds = rho |s|^rho / s
  *fl_L = -(*fl) * dp_ds * t->beta * Lb / (L * t->omega);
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

// A slack musculotendon at the step's end: nothing in VM resists further shortening of a
// passive fascicle (F_CE is clipped at 0, so even the eta V damping vanishes), and it would
// coast to zero length. A real fibre bunches; sinew holds the fascicle at L_floor, as
// OpenSim's compliant-tendon models hold a minimum fibre length. d->lmt is the step's end.
static inline void slack_floor(const vm_model* m, vm_data* d, int i, double* L1, double* V1) {
  const vm_passive* p = &m->passive;
  *L1 = VM_L_FLOOR;
  if (*V1 < 0.0) *V1 = 0.0;
  d->ace[i] = 0.0;
  double xt = ((d->lmt[i] - *L1 * m->l0[i] * m->cos_penn[i]) / m->l0t[i] - p->lrt) / p->kt, sig;
  d->force[i] = m->f0[i] * p->ct * p->kt * vm_softplus_table(m->softplus_table, xt, &sig);
  d->floor_hits++;
}

// The first muscle of a step's end whose state is not finite or whose fascicle left
// (0.3, l_limit) L0, as 1 + its index; L1, V1 in [L0], [L0/s]
static inline int step_failed(const vm_model* m, const vm_data* d, int i, double L1, double V1) {
  return !isfinite(L1) || !isfinite(V1) || !isfinite(d->force[i]) || L1 <= VM_L_MIN || L1 >= m->l_limit[i];
}

#endif  // SINEW_VM_STEP_SHARED_H_
