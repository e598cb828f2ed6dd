// spindle_reference.c - the oracle of the spindle step: Mileusnic 2006, massless implicit
// variant (SPref §4, §5, §8), one spindle at a time in plain scalar C. The library steps
// spindles only through its lane template (src/vm/spindle_lanes.h, one lane for spindle_step);
// test_spindle_paths holds every path to this file's bits. Tests only.
#include "spindle_reference.h"

#include <math.h>
#include <stdint.h>

#include "vm_fastmath.h"

// Eq. 1: gamma^p / (gamma^p + freq^p)
static double drive_to_activation(double gamma, double freq, double p) {
  if (!(gamma > 0.0)) return 0.0;
  double g = p == 2.0 ? gamma * gamma : pow(gamma, p), f = p == 2.0 ? freq * freq : pow(freq, p);
  return g / (g + f);
}

// the secondary ending's weights on the SR stretch and on the PR length (Eq. 8)
typedef struct sec_weights {
  double sr, pr;
} sec_weights;

static sec_weights secondary_weights(const spindle_params* p) {
  return (sec_weights){p->x_sec * (p->l_sec / p->l0_sr), (1.0 - p->x_sec) * (p->l_sec / p->l0_pr)};
}

// potentials of fibre k at length L with polar-region length x (SPref §5, Eq. 7, 8), each
// clipped at 0 (the ceinms2/MyoGen/bc choice; SPref recommends it). Ll = L - L0SR.
static void potentials(const spindle_params* p, sec_weights w, int k, double Ll, double x, spindle_out* out) {
  double sr_stretch = Ll - x - (p->ln_sr - p->l0_sr);  // T/K_SR - (LNSR - L0SR)
  out->tension[k] = p->k_sr * (Ll - x);
  double pri = p->g_pri[k] * sr_stretch;
  out->ap_pri[k] = pri > 0.0 ? pri : 0.0;
  out->ap_sec[k] = 0.0;
  if (k != SPINDLE_BAG1) {
    double sec = p->g_sec[k] * (w.sr * sr_stretch + w.pr * (x - p->ln_pr));
    out->ap_sec[k] = sec > 0.0 ? sec : 0.0;
  }
}

// Ia with partial occlusion, II as the plain sum (SPref §5)
static void rates(const spindle_params* p, spindle_out* out) {
  double b1 = out->ap_pri[SPINDLE_BAG1], st = out->ap_pri[SPINDLE_BAG2] + out->ap_pri[SPINDLE_CHAIN];
  double hi = b1 > st ? b1 : st, lo = b1 > st ? st : b1;
  out->ia = hi + p->occlusion * lo;
  out->ii = out->ap_sec[SPINDLE_BAG2] + out->ap_sec[SPINDLE_CHAIN];
}

static void fibre_activations(const spindle_params* p, const spindle_state* s, double gs, double* f) {
  f[SPINDLE_BAG1] = s->f_dyn;
  f[SPINDLE_BAG2] = s->f_stat;
  f[SPINDLE_CHAIN] = drive_to_activation(gs, p->freq[SPINDLE_CHAIN], p->p);  // no low-pass
}

// Floor of the viscous lever (x - R) [L0]. Eq. 6's viscous force C beta |v|^a (x - R) turns
// into negative damping once the polar region is shorter than R = 0.46 L0 (fascicles below
// about 0.5 L0, which the muscle core allows down to 0.4): the model has no meaning there
// (SPref §4), and its balance stops having a unique root. Holding the lever at >= 1 % of its
// usual size keeps the damping positive, so the step stays well posed and the fibre simply
// follows its elastic equilibrium. Never active above x = 0.47 L0, i.e. L > ~0.52 L0.
static const double lever_min = 0.01;

// One fibre's massless force balance at the step's end (SPref §4 x-form with M = 0; §8
// massless implicit, i.e. backward Euler in x with v = (x - x0)/dt):
//   h(v) = F0 - (K_SR + K_PR) dt v - C beta sgn(v) |v|^a lam(x0 + dt v) = 0,
//   F0 = K_SR (L - L0SR - x0) - K_PR (x0 - L0PR) - Gamma,   lam(x) = max(x - R, lever_min).
// The root has the sign of F0 (h(0) = F0), and C is chosen by it: the polar-region velocity
// (SPref §4 FLAG; Fig. 3E-F support it). With u = |v| and A = |F0|, h falls monotonically in
// u (strictly when stretching; when shortening, for u below ((K_SR + K_PR)/(C beta))^(1/a),
// some 2e6 L0/s, which holds at the root whenever the fibre's viscosity-free equilibrium lies
// above R), from h(0) = A > 0 to h(u_el) < 0 at u_el = A/((K_SR + K_PR) dt), where the
// elastic terms alone balance F0. So the root is unique and in [0, u_el]: x never passes that
// equilibrium. The unknown is y = u^a, or, for Table 1's a = 0.3, z = u^(1/10), which makes h
// a polynomial (u = z^10, u^a = z^3) whose slope in z stays finite away from z = 0.
//
// The bracket is tightened analytically: y(u_el), and when stretching also the viscous term
// alone at the lever x0 - R, are upper bounds; at half of either term's share (y(u_el)
// 2^-(1/10) and the viscous bound at the largest lever, times 2^-(1/3)) h >= 0, a lower bound.
// Newton is kept inside [lo, hi] and bisects whenever it would leave it or stops halving its
// step (the safeguarded Newton of rtsafe), so any start converges to the root. It starts from
// the last step's y only if that lies inside the bracket, else from the upper bound. The old
// solve started Newton from the last step's z unguarded: after a rest, z ~ 1e-6 where dh/dz ~
// z^2 vanishes, so the first step went to z ~ 1e7, v ~ 1e64 L0/s (and when shortening h has a
// second, spurious root past x = R).
static double fibre_velocity(const spindle_params* p, double F0, double beta, double x0, double dt, double v_prev,
                             double* y) {
  const double A = fabs(F0), ksum = p->k_sr + p->k_pr;
  const double y_prev = *y;
  *y = 0.0;
  if (!(A > 1e-280) || !(dt > 0.0)) return 0.0;  // balanced (or no time): no motion
  const int stretch = F0 > 0.0, fast = p->a == 0.3;
  const double sg = stretch ? 1.0 : -1.0, Cb = (stretch ? p->c_l : p->c_s) * beta, kd = ksum * dt;
  const double inv_a = 1.0 / p->a, ya = fast ? 0.1 : p->a, vm = fast ? 1.0 / 3.0 : 1.0;  // y = u^ya, u^a = y^(a/ya)
  const double lever0 = x0 - p->r > lever_min ? x0 - p->r : lever_min;
  const double ye = vm_exp(ya * vm_log(A / kd));  // y(u_el)
  double hi = ye, lo = 0.0;
  if (Cb > 0.0) {
    double yv = vm_exp(vm * vm_log(A / (Cb * lever0)));  // the viscous term alone balances A
    if (stretch && yv < hi) hi = yv;
    // lower bounds: each term at most A/2. The lever grows by at most A/ksum when stretching,
    // and (1 + e)^(-1/3) >= 1 - e/3
    double e = stretch ? A / (ksum * lever0) : 0.0;
    double yv_lo = fast ? 0.7937005259840998 * (1.0 - e / 3.0) * yv : 0.5 * yv / (1.0 + e);  // 2^(-1/3)
    double ye_lo = fast ? 0.9330329915368074 * ye : vm_exp(-ya * 0.6931471805599453) * ye;  // 2^(-1/10)
    lo = yv_lo < ye_lo ? yv_lo : ye_lo;
    if (!(lo > 0.0 && lo < hi)) lo = 0.0;
  }
  double z = v_prev * sg > 0.0 && y_prev > lo && y_prev < hi ? y_prev : hi, step = hi - lo;
  for (int it = 0; it < 100; it++) {
    double u, du, ua, dua;  // u = |v| and u^a, and their derivatives in z
    if (fast) {
      double z2 = z * z, z3 = z2 * z, z9 = z3 * z3 * z3;
      u = z9 * z, du = 10.0 * z9, ua = z3, dua = 3.0 * z2;
    } else {
      u = z > 0.0 ? vm_exp(inv_a * vm_log(z)) : 0.0, du = z > 0.0 ? inv_a * u / z : 0.0, ua = z, dua = 1.0;
    }
    double lam = x0 + sg * dt * u - p->r, dlam = sg * dt * du;
    if (!(lam > lever_min)) lam = lever_min, dlam = 0.0;
    double h = A - kd * u - Cb * ua * lam;
    double dh = -kd * du - Cb * (dua * lam + ua * dlam);
    if (h > 0.0) lo = z;
    else if (h < 0.0) hi = z;
    else break;
    // Newton if it stays inside the bracket and at least halves the step before last; else
    // bisect. Newton converges quadratically: after a relative step of 1e-6 what is left is
    // ~1e-11 in v, ~1e-9 pps. Bisection stops at a relative bracket of 1e-13.
    double zn = dh < 0.0 ? z - h / dh : -1.0, step_old = step;
    if (zn >= lo && zn <= hi && fabs(zn - z) <= 0.5 * step_old) {
      step = fabs(zn - z);
      z = zn;
      if (step <= 1e-6 * z) break;
    } else {
      z = 0.5 * (lo + hi);
      step = 0.5 * (hi - lo);
      if (hi - lo <= 1e-13 * hi) break;
    }
  }
  *y = z;
  double u;
  if (fast) {
    double z2 = z * z, z4 = z2 * z2;
    u = z4 * z4 * z2;
  } else {
    u = z > 0.0 ? vm_exp(inv_a * vm_log(z)) : 0.0;
  }
  return sg * u;
}

// x^(1/n) for a positive normal x to within a factor 2^(+-0.0861), without log or exp: a
// double's bit pattern read as an integer is 2^52 (log2 x + 1023) less at most 2^52 0.0861
// (log2(1 + m) - m on the mantissa), so dividing it by n (and rebiasing) divides log2 x by
// n to within that. Hence x^(1/n) lies in [0.9420, 2^(0.0861/n)] times the result.
static inline double root10_bits(double x) {
  return vm_bits_to_double(vm_double_to_bits(x) / 10 + ((uint64_t)1023 << 52) / 10 * 9);
}
static inline double root3_bits(double x) {
  return vm_bits_to_double(vm_double_to_bits(x) / 3 + ((uint64_t)682 << 52));
}

// fibre_velocity for Table 1's a = 0.3, where z = u^(1/10) (u = z^10, u^a = z^3): the same
// bracket, bounds, safeguarded Newton and stopping rule, but the bounds come from
// root10_bits/root3_bits widened by their error instead of exp(log) (1.3 % to 6 % looser,
// still bounds; exp(log) was more than half of the step), and Newton in the form
// dz = z h/D, D = -z dh/dz, without z^9. For A > 1e-280, dt > 0 and q = A/kd, q/(Cb lever0)
// normal (the caller checks q).
static double fibre_velocity_a03(double A, int stretch, double Cb, double c0, double kd, double q, double inv_ksum,
                                 double dt, double v_prev, double* y) {
  const double y_prev = *y, sdt = stretch ? dt : -dt;  // lam = c0 + sdt u, c0 = x0 - R
  const double t10 = root10_bits(q), ye_lo = 0.8789 * t10;  // 2^(-1/10) 0.9420
  double hi = 1.0060 * t10, lo = 0.0;                        // >= y(u_el)
  const double lever0 = c0 > lever_min ? c0 : lever_min, qv = A / (Cb * lever0);
  if (qv > 1e-300 && qv < 1e300) {  // Cb > 0
    double t3 = root3_bits(qv);
    if (stretch && 1.0201 * t3 < hi) hi = 1.0201 * t3;
    double e = stretch ? qv * Cb * inv_ksum : 0.0;      // A/(ksum lever0)
    double yv_lo = 0.7477 * (1.0 - e / 3.0) * t3;       // 2^(-1/3) 0.9420
    lo = yv_lo < ye_lo ? yv_lo : ye_lo;
    if (!(lo > 0.0 && lo < hi)) lo = 0.0;
  }
  double z = v_prev * sdt > 0.0 && y_prev > lo && y_prev < hi ? y_prev : hi, step = hi - lo;
  for (int it = 0; it < 100; it++) {
    double z2 = z * z, w = z2 * z, z5 = w * z2, u = z5 * z5;  // u = |v|, w = u^a
    double lam = c0 + sdt * u, zdlam = 10.0 * sdt * u;        // z dlam/dz
    if (!(lam > lever_min)) lam = lever_min, zdlam = 0.0;
    double Cw = Cb * w;
    double h = A - kd * u - Cw * lam;
    double D = 10.0 * kd * u + Cw * (3.0 * lam + zdlam);
    if (h > 0.0) lo = z;
    else if (h < 0.0) hi = z;
    else break;
    double dz = z * (h / D), zn = z + dz;
    if (D > 0.0 && zn >= lo && zn <= hi && fabs(dz) <= 0.5 * step) {
      step = fabs(dz);
      z = zn;
      if (step <= 1e-6 * z) break;
    } else {
      z = 0.5 * (lo + hi);
      step = 0.5 * (hi - lo);
      if (hi - lo <= 1e-13 * hi) break;
    }
  }
  *y = z;
  double z2 = z * z, z4 = z2 * z2, u = z4 * z4 * z2;
  return stretch ? u : -u;
}

void spindle_reference_step(const spindle_params* p, spindle_state* s, double L, double gd, double gs, double dt, spindle_out* out) {
  // Eq. 1 low-passes, advanced exactly for the step's drive
  double fd = drive_to_activation(gd, p->freq[SPINDLE_BAG1], p->p);
  double fs = drive_to_activation(gs, p->freq[SPINDLE_BAG2], p->p);
  if (dt != s->decay_dt) {  // the decays depend on dt alone: computed when it changes
    s->decay_dt = dt;
    s->decay_dyn = vm_exp(-dt / p->tau[SPINDLE_BAG1]);
    s->decay_stat = vm_exp(-dt / p->tau[SPINDLE_BAG2]);
  }
  s->f_dyn = fd + (s->f_dyn - fd) * s->decay_dyn;
  s->f_stat = fs + (s->f_stat - fs) * s->decay_stat;
  double f[SPINDLE_NFIBRE];
  fibre_activations(p, s, gs, f);
  // per call, not per fibre (the stores through s and out may alias p)
  const sec_weights sw = secondary_weights(p);
  const double Ll = L - p->l0_sr, k_sr = p->k_sr, k_pr = p->k_pr, l0_pr = p->l0_pr, r = p->r;
  const double c_l = p->c_l, c_s = p->c_s, kd = (k_sr + k_pr) * dt, inv_kd = 1.0 / kd, inv_ksum = 1.0 / (k_sr + k_pr);
  const int fast = p->a == 0.3;
  for (int k = 0; k < SPINDLE_NFIBRE; k++) {
    double beta = p->beta0[k] + p->beta_act[k] * f[k], Gam = p->gamma_act[k] * f[k];
    double x0 = s->x[k];
    // net elastic and active force on the polar region at x0 (SPref §4 x-form)
    double F0 = k_sr * (Ll - x0) - k_pr * (x0 - l0_pr) - Gam;
    double A = fabs(F0), q = A * inv_kd, v;
    if (fast && A > 1e-280 && q > 1e-300 && q < 1e300)  // else (or dt <= 0) the general solve
      v = fibre_velocity_a03(A, F0 > 0.0, (F0 > 0.0 ? c_l : c_s) * beta, x0 - r, kd, q, inv_ksum, dt, s->v[k], &s->z[k]);
    else
      v = fibre_velocity(p, F0, beta, x0, dt, s->v[k], &s->z[k]);
    s->v[k] = v;
    s->x[k] = x0 + dt * v;
    out->act[k] = f[k];
    potentials(p, sw, k, Ll, s->x[k], out);
  }
  rates(p, out);
}

