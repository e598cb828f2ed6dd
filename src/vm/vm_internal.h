// vm_internal.h - helpers shared by the muscle core's files; not installed.
#ifndef SINEW_VM_INTERNAL_H_
#define SINEW_VM_INTERNAL_H_

// for the step's small hot helpers with more than one call site, where the compiler's
// size heuristics would keep a call (callgrind: half a percent of a limb step each)
#if defined(__GNUC__)
#define VM_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define VM_ALWAYS_INLINE inline
#endif

#include <math.h>
#include <stddef.h>

// ln(1 + e^x) without overflow for large x or loss of digits for very negative x
static inline double vm_softplus(double x) {
  return x > 0.0 ? x + log1p(exp(-x)) : log1p(exp(x));
}

// 1 / (1 + e^-x), the derivative of vm_softplus
static inline double vm_sigmoid(double x) {
  if (x >= 0.0) return 1.0 / (1.0 + exp(-x));
  double e = exp(x);
  return e / (1.0 + e);
}

#define VM_DEFAULT_UNITS 10          // motor units per fibre type when the file gives none
#define VM_THRESHOLD_FLOOR 0.001     // VMref §2: lowest recruitment threshold
#define VM_FMIN 0.5                  // VMref §2: firing rate at recruitment [f0.5]
#define VM_FMAX 2.0                  // VMref §2: firing rate at full excitation [f0.5]
#define VM_TU_RISE 0.03              // VMref §2.2: U_eff time constant, rising [s]
#define VM_TU_FALL 0.15              // VMref §2.2: U_eff time constant, falling [s]
#define VM_SAG_SWITCH 0.1            // VMref §3: f_eff at which a_S switches [f0.5]
#define VM_L_MIN 0.3                 // shortest fascicle before a run is called runaway [L0]
#define VM_L_FLOOR 0.4               // a fascicle on a slack tendon is held here [L0]
#define VM_L_MAX 2.5                 // longest fascicle before a run is called runaway [L0]
// n_f = n_f0 + n_f1 (1/L - 1) turns negative past L = n_f1/(n_f1 - n_f0) (1.72 L0 for slow
// fibres, VMref §3); it is floored here so that Af stays defined on such stretched fibres,
// where FL (below 1e-3 beyond 1.7 L0) leaves the active force negligible anyway
#define VM_NF_FLOOR 0.05
static inline double vm_nf(double nf0, double nf1, double inv_L) {
  double nf = nf0 + nf1 * (inv_L - 1.0);
  return nf > VM_NF_FLOOR ? nf : VM_NF_FLOOR;
}
#define VM_DENSITY 1060.0            // muscle density [kg/m^3], VMref §7
#define VM_SPECIFIC_TENSION 31.8e4   // [N/m^2] = 31.8 N/cm^2, VMref §7 (Scott 1996, Brown 1998)

// tables of FL(L) and PE1(L/L_max): nodes every 1/2048 from 1 - 1434/2048 (a node at 1) to
// past 2.5; cubic Hermite between exact values and slopes: error ~1e-14, ~4e-7 next to
// FL's cusp at L = 1
#define VM_TABLE_N 2048
#define VM_TABLE_L0 (1.0 - 1434.0 / VM_TABLE_N)
#define VM_TABLE_NODES 4508

// the tendon's softplus ln(1 + e^x) over x in [-SP_X, SP_X], nodes every 1/SP_N (error ~1e-12)
#define VM_SP_X 40.0
#define VM_SP_N 64
#define VM_SP_NODES (2 * 40 * 64 + 1)

// A table over x = x0 + k/n: per interval the cubic c0 + c1 t + c2 t^2 + c3 t^3 in t = the
// fraction of the interval, made from exact values and slopes at its ends (cubic Hermite).
static inline void vm_table_fill(double* c, double y0, double s0, double y1, double s1, double n) {
  double m0 = s0 / n, m1 = s1 / n;
  c[0] = y0;
  c[1] = m0;
  c[2] = 3.0 * (y1 - y0) - 2.0 * m0 - m1;
  c[3] = 2.0 * (y0 - y1) + m0 + m1;
}

static inline int vm_table_eval(const double* tab, int nodes, double x0, double n, double x, double* f, double* f_x) {
  double u = (x - x0) * n;
  if (!(u >= 0.0 && u < nodes - 1)) return 0;
  int k = (int)u;
  double t = u - k;
  const double* c = tab + 4 * k;
  *f = c[0] + t * (c[1] + t * (c[2] + t * c[3]));
  *f_x = (c[1] + t * (2.0 * c[2] + 3.0 * t * c[3])) * n;
  return 1;
}

// FL or PE1 at L (VM_TABLE_* nodes); returns 0 outside the table
static inline int vm_table(const double* tab, double L, double* f, double* f_L) {
  return vm_table_eval(tab, VM_TABLE_NODES, VM_TABLE_L0, VM_TABLE_N, L, f, f_L);
}

// softplus(x) and its slope from the table; exact forms outside
static inline double vm_softplus_table(const double* tab, double x, double* slope) {
  double f;
  if (vm_table_eval(tab, VM_SP_NODES, -VM_SP_X, VM_SP_N, x, &f, slope)) return f;
  *slope = vm_sigmoid(x);
  return vm_softplus(x);
}

#endif  // SINEW_VM_INTERNAL_H_
