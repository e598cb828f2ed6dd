// vm_step_shared.h - the scalar pieces of the muscle step (vm_lanes.h): the rare branches
// that the lane step hands to one lane at a time (FL off its table, a slack tendon). The plain reference step of the tests (tests/reference/vm_reference.c)
// includes them too. Not installed.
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


#endif  // SINEW_VM_STEP_SHARED_H_
