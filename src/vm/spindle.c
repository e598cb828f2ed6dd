// spindle.c - Mileusnic 2006 spindle (massless implicit variant), Lin & Crago 2002 tendon
// organ, Tsianos 2012 energy rate. No allocation, no I/O.
#include "spindle.h"

#include <math.h>
#include <string.h>

#include "spindle_lanes_api.h"
#include "vm_fastmath.h"
#include "vm_internal.h"
#include "vm_paths.h"

spindle_params spindle_params_default(void) {
  // SPref §6 (Table 1 of Mileusnic et al. 2006, reconstructed from eight implementations)
  return (spindle_params){
      .k_sr = 10.4649, .k_pr = 0.15, .m = 0.0002,
      .beta0 = {0.0605, 0.0822, 0.0822}, .beta_act = {0.2592, -0.046, -0.069}, .gamma_act = {0.0289, 0.0636, 0.0954},
      .c_l = 1.0, .c_s = 0.42, .r = 0.46, .a = 0.3,
      .l0_sr = 0.04, .l0_pr = 0.76, .ln_sr = 0.0423, .ln_pr = 0.89,
      .g_pri = {20000, 10000, 10000}, .g_sec = {0, 7250, 7250},
      .x_sec = 0.7, .l_sec = 0.04,
      .freq = {60, 60, 90}, .p = 2.0, .tau = {0.149, 0.205, 0.0},
      .occlusion = 0.156};
}

// Eq. 1: gamma^p / (gamma^p + freq^p)
static double drive_to_activation(double gamma, double freq, double p) {
  if (!(gamma > 0.0)) return 0.0;
  double g = p == 2.0 ? gamma * gamma : pow(gamma, p), f = p == 2.0 ? freq * freq : pow(freq, p);
  return g / (g + f);
}

static void fibre_activations(const spindle_params* p, const spindle_state* s, double gs, double* f) {
  f[SPINDLE_BAG1] = s->f_dyn;
  f[SPINDLE_BAG2] = s->f_stat;
  f[SPINDLE_CHAIN] = drive_to_activation(gs, p->freq[SPINDLE_CHAIN], p->p);  // no low-pass
}

void spindle_equilibrium(const spindle_params* p, double L, double gd, double gs, spindle_state* s, spindle_out* out) {
  s->f_dyn = drive_to_activation(gd, p->freq[SPINDLE_BAG1], p->p);
  s->f_stat = drive_to_activation(gs, p->freq[SPINDLE_BAG2], p->p);
  s->decay_dt = 0.0;
  double f[SPINDLE_NFIBRE];
  fibre_activations(p, s, gs, f);
  for (int k = 0; k < SPINDLE_NFIBRE; k++) {
    // SPref §7: T* = (K_PR (L - L0SR - L0PR) + Gamma) / (1 + K_PR/K_SR)
    double T = (p->k_pr * (L - p->l0_sr - p->l0_pr) + p->gamma_act[k] * f[k]) / (1.0 + p->k_pr / p->k_sr);
    s->x[k] = L - p->l0_sr - T / p->k_sr;
    s->v[k] = 0.0;
    s->z[k] = 0.0;
  }
  spindle_lanes_w1_outputs(p, L, s->x, f, out);  // the potentials and rates of the lane step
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

// the scalar pieces the lane steps (spindle_lanes.h) hand their rare lanes to
double spindle_fibre_velocity_general(const spindle_params* p, double F0, double beta, double x0, double dt,
                                      double v_prev, double* y) {
  return fibre_velocity(p, F0, beta, x0, dt, v_prev, y);
}
double spindle_drive_to_activation(double gamma, double freq, double p) { return drive_to_activation(gamma, freq, p); }

void spindle_step(const spindle_params* p, spindle_state* s, double L, double gd, double gs, double dt, spindle_out* out) {
  // the lane step at one lane (spindle_lanes.h): the one source of the step's equations
  spindle_lane_args la = {.p = p, .s = s, .lce = &L, .gd = &gd, .gs = &gs, .n = 1, .dt = dt, .out = out};
  spindle_lanes_w1(&la);
}

int spindle_step_path(const spindle_params* p, int path, int n, spindle_state* s, const double* L, const double* gd,
                      const double* gs, double dt, spindle_out* out) {
  if (!vm_path_available(path)) return -1;
  spindle_lane_args la = {.p = p, .s = s, .lce = L, .gd = gd, .gs = gs, .n = n, .dt = dt, .out = out};
  vm_path_spindles(path)(&la);
  return 0;
}

// ---------------------------------------------------------------------------
// Golgi tendon organ

static double gto_static(double force) {
  // Lin & Crago 2002: r = G1 ln(F/G2 + 1), G1 = 60 pps, G2 = 4 N (SPref §12)
  return force > 0.0 ? 60.0 * vm_log1p(force / 4.0) : 0.0;
}

// the Tustin (bilinear) discretisation of H(s) = (1.7 s^2 + 2.58 s + 0.4)/(s^2 + 2.2 s + 0.4)
static void gto_coefficients(gto_state* g, double dt) {
  const double b2 = 1.7, b1 = 2.58, b0 = 0.4, a1 = 2.2, a0 = 0.4;
  double K = 2.0 / dt, K2 = K * K;
  double D0 = K2 + a1 * K + a0;
  g->n0 = (b2 * K2 + b1 * K + b0) / D0;
  g->n1 = (-2.0 * b2 * K2 + 2.0 * b0) / D0;
  g->n2 = (b2 * K2 - b1 * K + b0) / D0;
  g->d1 = (-2.0 * K2 + 2.0 * a0) / D0;
  g->d2 = (K2 - a1 * K + a0) / D0;
  g->dt = dt;
}

void gto_init(gto_state* g, double force) {
  double x = gto_static(force);
  gto_coefficients(g, 1e-3);
  // steady state of the transposed direct form II for a constant input (DC gain 1)
  g->y = x;
  g->z2 = (g->n2 - g->d2) * x;
  g->z1 = (1.0 - g->n0) * x;
}

double gto_step(gto_state* g, double force, double dt) {
  if (dt != g->dt) gto_coefficients(g, dt);
  double x = gto_static(force);
  double y = g->n0 * x + g->z1;
  g->z1 = g->n1 * x - g->d1 * y + g->z2;
  g->z2 = g->n2 * x - g->d2 * y;
  g->y = y;
  return y > 0.0 ? y : 0.0;
}

// ---------------------------------------------------------------------------
// energetics

void vm_energy_rate_per_kg(const vm_fibre_type* t, double af, double fl, double V, double* initial, double* total) {
  // virtual-muscle.md §9 (Tsianos et al. 2012, via HBP): E_init,tet(V) = (e1 V^2 + e2 V + e3)
  // / (e4 - V) for V <= 0, extended linearly with its slope at V = 0 for V > 0
  const double a = 0.33;  // activation share of the isometric initial rate
  double e0 = t->e3 / t->e4;
  double e_init = V <= 0.0 ? (t->e1 * V * V + t->e2 * V + t->e3) / (t->e4 - V)
                           : e0 + V * (t->e2 * t->e4 + t->e3) / (t->e4 * t->e4);
  double e_xb = af * fl * (e_init - a * e0);
  if (e_xb < 0.0) e_xb = 0.0;  // fast lengthening: no negative cross-bridge heat
  double e_a = a * af * e0;    // = a/(1 - a) E_xb(L = 1, V = 0)
  *initial = e_xb + e_a;
  *total = (1.0 + t->erec) * (e_xb + e_a);
}

double vm_energy_rate(const vm_model* m, const vm_data* d, int i) {
  double V = d->vce[i] / m->l0[i], rate = 0.0;
  for (int g = m->group_adr[i]; g < m->group_adr[i] + m->group_num[i]; g++) {
    const vm_fibre_type* t = &m->type[m->group_type[g]];
    if (t->e4 <= 0.0) continue;
    double fl = d->group_fl_[g];  // FL as the last vm_step had it (VMref §4)
    for (int u = m->group_unit_adr[g]; u < m->group_unit_adr[g] + m->group_unit_num[g]; u++) {
      double init, total;
      vm_energy_rate_per_kg(t, d->af[u], fl, V, &init, &total);
      rate += d->weight[u] * total;  // the unit's recruited share of the muscle
    }
  }
  return m->mass[i] * rate;
}

// ---------------------------------------------------------------------------
// every muscle's afferents and energetics

#include <stdlib.h>

static size_t afferents_buffer_size(int n) {
  return (size_t)n * (sizeof(spindle_state) + sizeof(gto_state) + 7 * sizeof(double)) + 64;
}

vm_afferents* vm_afferents_new(const vm_model* m) {
  size_t n = (size_t)m->nmuscle;
  vm_afferents* a = calloc(1, sizeof *a);
  char* buf = calloc(1, afferents_buffer_size(m->nmuscle));
  if (!a || !buf) {
    free(a);
    free(buf);
    return NULL;
  }
  a->buffer_ = buf;
  a->n = m->nmuscle;
  a->params = spindle_params_default();
  a->spindle = (spindle_state*)buf;
  a->gto = (gto_state*)(a->spindle + n);
  double* p = (double*)(a->gto + n);
  a->gamma_dynamic = p; p += n;
  a->gamma_static = p; p += n;
  a->ia = p; p += n;
  a->ii = p; p += n;
  a->ib = p; p += n;
  a->power = p; p += n;
  a->energy = p;
  a->path = vm_path_default(m->nmuscle);  // the muscle core's choice (vm_data_new)
  return a;
}

int vm_afferents_set_path(vm_afferents* a, int k) {
  if (!vm_path_available(k)) return -1;
  a->path = k;
  return 0;
}

// the spindles of muscles idx[0..n) (idx NULL: all) by the path's lane step
static void spindles_by_lanes(vm_afferents* a, const vm_model* m, const vm_data* d, double dt, const int* idx, int n) {
  spindle_lane_args la = {.p = &a->params, .s = a->spindle, .lce = d->lce, .l0 = m->l0, .gd = a->gamma_dynamic,
                          .gs = a->gamma_static, .idx = idx, .n = n, .dt = dt, .ia = a->ia, .ii = a->ii};
  vm_path_spindles(a->path)(&la);
}

size_t vm_afferents_state_size(const vm_afferents* a) { return afferents_buffer_size(a->n); }
void vm_afferents_save(const vm_afferents* a, void* out) { memcpy(out, a->buffer_, afferents_buffer_size(a->n)); }
void vm_afferents_restore(vm_afferents* a, const void* in) { memcpy(a->buffer_, in, afferents_buffer_size(a->n)); }

int vm_afferents_state_check(const vm_afferents* a, const void* in) {
  // the buffer is doubles throughout (spindle and organ states, then 7 arrays), padded by 64 bytes
  size_t n = (size_t)a->n, per_s = sizeof(spindle_state) / sizeof(double), per_g = sizeof(gto_state) / sizeof(double);
  size_t nd = n * (per_s + per_g + 7);
  const char* p = in;
  for (size_t k = 0; k < nd; k++) {
    double v;
    memcpy(&v, p + k * sizeof v, sizeof v);
    if (!isfinite(v)) {
      size_t i = k < n * per_s ? k / per_s : k < n * (per_s + per_g) ? (k - n * per_s) / per_g : (k - n * (per_s + per_g)) % n;
      return 1 + (int)i;
    }
  }
  return 0;
}

void vm_afferents_free(vm_afferents* a) {
  if (!a) return;
  free(a->buffer_);
  free(a);
}

void vm_afferents_init(vm_afferents* a, const vm_model* m, const vm_data* d) {
  for (int i = 0; i < a->n; i++) {
    spindle_out o;
    spindle_equilibrium(&a->params, d->lce[i] / m->l0[i], a->gamma_dynamic[i], a->gamma_static[i], &a->spindle[i], &o);
    a->ia[i] = o.ia;
    a->ii[i] = o.ii;
    gto_init(&a->gto[i], d->force[i]);
    a->ib[i] = a->gto[i].y > 0 ? a->gto[i].y : 0.0;
    a->power[i] = vm_energy_rate(m, d, i);
    a->energy[i] = 0.0;
  }
}

void vm_afferents_step_some(vm_afferents* a, const vm_model* m, const vm_data* d, double dt, const int* spindles,
                            int nspindle, const int* organs, int norgan) {
  spindles_by_lanes(a, m, d, dt, spindles, nspindle);
  for (int k = 0; k < norgan; k++) a->ib[organs[k]] = gto_step(&a->gto[organs[k]], d->force[organs[k]], dt);
}

void vm_afferents_step(vm_afferents* a, const vm_model* m, const vm_data* d, double dt) {
  spindles_by_lanes(a, m, d, dt, NULL, a->n);
  for (int i = 0; i < a->n; i++) {
    a->ib[i] = gto_step(&a->gto[i], d->force[i], dt);
    double p = vm_energy_rate(m, d, i);
    a->energy[i] += 0.5 * (a->power[i] + p) * dt;  // trapezoid; the rate is never negative
    a->power[i] = p;
  }
}
