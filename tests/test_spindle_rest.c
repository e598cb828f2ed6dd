// test_spindle_rest.c - the massless implicit spindle (spindle_step at 1 ms) against an
// independent slow oracle, the FULL-MASS Mileusnic 2006 model of spindle.md, for motion that
// starts from a settled rest: fusimotor drive on from the first instant, activations settled,
// every fibre at its static equilibrium (SPref §7). The old solve ran away at the first moving
// step after such a rest (Ia 1e22-1e49 pps, x 1e64 L0); the tests that start at the passive
// equilibrium and switch gamma on at t = 0 never saw it.
//
// The oracle is written here from spindle.md alone (its own Table 1, §6), not from spindle.c:
// the x-form of Eq. 6 (SPref §4), Newton's law for each polar-region mass,
//   M x'' = K_SR (L - L0SR - x) - C beta sgn(x') |x'|^a (x - R) - K_PR (x - L0PR) - Gamma,
// C = C_L when x' > 0 else C_S (the polar-region velocity, §4 FLAG), integrated by classical
// RK4 at a fixed step (SPref §8: RK4 at 1e-5 s is within 0.1 pps of 2.5e-6 s). Potentials
// Eq. 7 and 8 clipped at 0, Ia with partial occlusion, II the plain sum (§5).
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "spindle.h"
#include "test_support.h"

// ---------------------------------------------------------------------------
// the oracle

#define PI 3.14159265358979323846
enum { B1, B2, CH };
static const double K_SR = 10.4649, K_PR = 0.15, MASS = 0.0002, C_L = 1.0, C_S = 0.42, R_V = 0.46, A_V = 0.3;
static const double L0SR = 0.04, L0PR = 0.76, LNSR = 0.0423, LNPR = 0.89, X_SEC = 0.7, L_SEC = 0.04, S_OCC = 0.156;
static const double BETA0[3] = {0.0605, 0.0822, 0.0822}, BETA_G[3] = {0.2592, -0.046, -0.069};
static const double GAMMA_G[3] = {0.0289, 0.0636, 0.0954}, G_PRI[3] = {20000, 10000, 10000}, G_SEC[3] = {0, 7250, 7250};
static const double FREQ[3] = {60, 60, 90};

typedef struct oracle {
  double T[3], Td[3];      // fibre tension [FU] and its rate [FU/s]
  double beta[3], gam[3];  // settled activations: constant drive from the start
  double mass;             // M [FU/(L0/s^2)]: Table 1's, or a fraction of it
} oracle;

static double act(double g, double freq) { return g > 0 ? g * g / (g * g + freq * freq) : 0.0; }  // Eq. 1, p = 2

static void oracle_init(oracle* o, double L, double gd, double gs, double mass_scale) {
  o->mass = MASS * mass_scale;
  double f[3] = {act(gd, FREQ[B1]), act(gs, FREQ[B2]), act(gs, FREQ[CH])};
  for (int k = 0; k < 3; k++) {
    o->beta[k] = BETA0[k] + BETA_G[k] * f[k];
    o->gam[k] = GAMMA_G[k] * f[k];
    o->T[k] = (K_PR * (L - L0SR - L0PR) + o->gam[k]) / (1 + K_PR / K_SR);  // T*, §7
    o->Td[k] = 0.0;
  }
}

// Eq. 6: d2T/dt2 for fibre k at (T, dT/dt) with fascicle L, dL/dt, d2L/dt2
static double tension_accel(const oracle* o, int k, const double* Ls, double T, double Td) {
  double v_pr = Ls[1] - Td / K_SR, l_pr = Ls[0] - L0SR - T / K_SR, C = v_pr > 0 ? C_L : C_S;
  double visc = v_pr == 0 ? 0.0 : C * o->beta[k] * copysign(pow(fabs(v_pr), A_V), v_pr) * (l_pr - R_V);
  return K_SR / o->mass * (visc + K_PR * (l_pr - L0PR) + o->mass * Ls[2] + o->gam[k] - T);
}

// a length path: L, dL/dt, d2L/dt2 at t
typedef void (*length_fn)(const void* ctx, double t, double* Ls);

// RK4 from t0 to t1 in steps of at most h, the path evaluated at every stage
static void oracle_advance(oracle* o, length_fn len, const void* ctx, double t0, double t1, double h) {
  long n = lround(ceil((t1 - t0) / h - 1e-9));
  if (n < 1) n = 1;
  double dt = (t1 - t0) / (double)n;
  for (long j = 0; j < n; j++) {
    double t = t0 + (double)j * dt, La[3], Lm[3], Lb[3];
    len(ctx, t, La), len(ctx, t + 0.5 * dt, Lm), len(ctx, t + dt, Lb);
    for (int k = 0; k < 3; k++) {
      double T = o->T[k], Td = o->Td[k];
      double k1 = Td, a1 = tension_accel(o, k, La, T, Td);
      double k2 = Td + 0.5 * dt * a1, a2 = tension_accel(o, k, Lm, T + 0.5 * dt * k1, k2);
      double k3 = Td + 0.5 * dt * a2, a3 = tension_accel(o, k, Lm, T + 0.5 * dt * k2, k3);
      double k4 = Td + dt * a3, a4 = tension_accel(o, k, Lb, T + dt * k3, k4);
      o->T[k] = T + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      o->Td[k] = Td + dt / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
    }
  }
}

static void oracle_rates(const oracle* o, double L, double* ia, double* ii) {
  double pri[3], sec = 0;
  for (int k = 0; k < 3; k++) {
    double sr = o->T[k] / K_SR - (LNSR - L0SR), l_pr = L - L0SR - o->T[k] / K_SR;  // Eq. 7, 8
    pri[k] = fmax(G_PRI[k] * sr, 0.0);
    if (k != B1) sec += fmax(G_SEC[k] * (X_SEC * (L_SEC / L0SR) * sr + (1 - X_SEC) * (L_SEC / L0PR) * (l_pr - LNPR)), 0.0);
  }
  double b1 = pri[B1], st = pri[B2] + pri[CH];
  *ia = fmax(b1, st) + S_OCC * fmin(b1, st);
  *ii = sec;
}

// ---------------------------------------------------------------------------
// length paths

typedef struct ramp_path {
  double l_from, l_to, t_on, v;  // rest at l_from until t_on, then v [L0/s] to l_to, hold
} ramp_path;

static double ramp_len(const ramp_path* r, double t) {
  double l = r->l_from + (r->l_to > r->l_from ? 1 : -1) * r->v * fmax(t - r->t_on, 0.0);
  return r->l_to > r->l_from ? fmin(l, r->l_to) : fmax(l, r->l_to);
}

static double ramp_end(const ramp_path* r) { return r->t_on + fabs(r->l_to - r->l_from) / r->v; }

// piecewise linear: d2L/dt2 = 0 between the corners, and the corners' impulses are left out,
// as the tension form of Eq. 6 is meant to be fed (SPref §4: then dT/dt stays continuous and
// there is no initial burst, as in the paper's model)
static void ramp_path_fn(const void* ctx, double t, double* Ls) {
  const ramp_path* r = ctx;
  Ls[0] = ramp_len(r, t);
  Ls[1] = t > r->t_on && t < ramp_end(r) ? (r->l_to > r->l_from ? r->v : -r->v) : 0.0;
  Ls[2] = 0.0;
}

// smooth: rest at lc until t_on, then a C2 onset envelope (over t_env) on a sum of sinusoids,
// plus a C2 smooth ramp of height dl from t_r over d_r
typedef struct smooth_path {
  double lc, t_on, t_env, amp[3], freq[3], phase[3], dl, t_r, d_r;
} smooth_path;

static double smoothstep5(double s) {  // 0 -> 1 with zero first and second derivatives at both ends
  s = fmin(fmax(s, 0.0), 1.0);
  return s * s * s * (10 + s * (-15 + 6 * s));
}

static double smooth_len(const smooth_path* p, double t) {
  double g = 0;
  for (int j = 0; j < 3; j++) g += p->amp[j] * sin(2 * PI * p->freq[j] * (t - p->t_on) + p->phase[j]);
  return p->lc + smoothstep5((t - p->t_on) / p->t_env) * g + p->dl * smoothstep5((t - p->t_r) / p->d_r);
}

// its derivatives by central differences over 1e-4 s (errors ~1e-7 L0/s, ~1e-6 L0/s^2)
static void smooth_path_fn(const void* ctx, double t, double* Ls) {
  const double h = 1e-4;
  double lm = smooth_len(ctx, t - h), l = smooth_len(ctx, t), lp = smooth_len(ctx, t + h);
  Ls[0] = l, Ls[1] = (lp - lm) / (2 * h), Ls[2] = (lp - 2 * l + lm) / (h * h);
}

// a fixed-seed generator (splitmix64), uniform in [0, 1)
static uint64_t rng_state = 0x5eed5111d1eULL;
static double uniform(void) {
  uint64_t z = (rng_state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return (double)(z >> 11) * 0x1.0p-53;
}

// ---------------------------------------------------------------------------
// the comparison

// the oracle's step: 2e-5 s (SPref §8: 0.22 pps from 2.5e-6 s at the worst of four hard cases)
static const double ORACLE_DT = 2e-5, FINE_DT = 5e-6, STEP = 1e-3;

typedef struct cmp_result {
  double ia_err, ii_err;         // max |spindle - oracle| outside the excluded windows [pps]
  double t_ia, t_ii;             // where
  double worst_excess;           // max of |err| - tolerance (<= 0: within it)
  double t_excess, excess_got, excess_want;
  double ia_max, ii_max;         // the spindle's maxima over the whole run
} cmp_result;

static double tolerance(double want) { return fmax(4.0, 0.05 * fabs(want)); }

// Run spindle_step at 1 ms and the oracle (RK4 at oracle_dt) along len from t = 0 to t_end
// with constant drives gd, gs, both started at the static equilibrium with the activations
// settled. Samples within `window` s after any of the nexcl corner times are not compared.
// Every state is checked finite, every x in (0, 2) L0, at every step.
//
// ring_avg: where the polar-region velocity turns through 0 or steps at a corner, the
// full-mass fibres ring at sqrt(K_SR/M) = 229 rad/s (SPref §8), lightly damped while
// shortening (C_S = 0.42): +-15 pps, still +-5 pps 100 ms on. A massless model has no such
// mode. With ring_avg both series are compared as centred means over one period (27 ms),
// which cancel the ring and keep the slow response, at the same tolerance; and the raw
// series within 20 pps.
enum { RING_SAMPLES = 27 };
static const double RAW_RING_TOL = 20.0;

static cmp_result compare(length_fn len, const void* ctx, double gd, double gs, double t_end, const double* excl, int nexcl,
                          double window, double oracle_dt, int ring_avg, double mass_scale) {
  const spindle_params params = spindle_params_default(), *P = &params;
  spindle_state s;
  spindle_out o;
  oracle q;
  double Ls[3];
  len(ctx, 0.0, Ls);
  double L = Ls[0];
  spindle_equilibrium(P, L, gd, gs, &s, &o);
  oracle_init(&q, L, gd, gs, mass_scale);
  cmp_result r = {0};
  r.worst_excess = -INFINITY;
  long n = lround(t_end / STEP);
  double* series = malloc(4 * (size_t)(n + 1) * sizeof *series);  // spindle Ia, II; oracle Ia, II
  assert_non_null(series);
  for (long k = 1; k <= n; k++) {
    double t0 = (double)(k - 1) * STEP, t = (double)k * STEP;
    len(ctx, t, Ls);
    L = Ls[0];
    spindle_step(P, &s, L, gd, gs, STEP, &o);
    for (int e = 0; e < nexcl; e++)  // the oracle's RK4 steps split at the path's corners
      if (excl[e] > t0 + 1e-12 && excl[e] < t - 1e-12) {
        oracle_advance(&q, len, ctx, t0, excl[e], oracle_dt);
        t0 = excl[e];
      }
    oracle_advance(&q, len, ctx, t0, t, oracle_dt);
    for (int f = 0; f < SPINDLE_NFIBRE; f++) {
      if (!(isfinite(s.x[f]) && isfinite(s.v[f]) && isfinite(o.tension[f]) && s.x[f] > 0.0 && s.x[f] < 2.0))
        fail_msg("t = %.3f s: fibre %d state x = %g L0, v = %g L0/s, T = %g FU", t, f, s.x[f], s.v[f], o.tension[f]);
    }
    if (!(isfinite(o.ia) && isfinite(o.ii) && o.ia >= 0 && o.ii >= 0)) fail_msg("t = %.3f s: Ia %g, II %g pps", t, o.ia, o.ii);
    r.ia_max = fmax(r.ia_max, o.ia);
    r.ii_max = fmax(r.ii_max, o.ii);
    double* row = series + 4 * k;
    row[0] = o.ia, row[1] = o.ii;
    oracle_rates(&q, L, &row[2], &row[3]);
  }
  const int half = ring_avg ? RING_SAMPLES / 2 : 0;
  for (long k = 1 + half; k <= n - half; k++) {
    double t = (double)k * STEP, m[4] = {0};
    int skip = 0;
    for (int e = 0; e < nexcl; e++) skip |= t >= excl[e] - 1e-9 - half * STEP && t < excl[e] + window - 1e-9;
    if (skip) continue;
    for (long j = k - half; j <= k + half; j++)
      for (int c = 0; c < 4; c++) m[c] += series[4 * j + c] / (2 * half + 1);
    const double* raw = series + 4 * k;
    if (ring_avg && (fabs(raw[0] - raw[2]) > RAW_RING_TOL || fabs(raw[1] - raw[3]) > RAW_RING_TOL))
      fail_msg("t = %.3f s: the spindle gives Ia %.2f, II %.2f pps, the full-mass oracle %.2f, %.2f (more than %g apart)", t, raw[0],
               raw[1], raw[2], raw[3], RAW_RING_TOL);
    double ea = fabs(m[0] - m[2]), ei = fabs(m[1] - m[3]);
    if (ea > r.ia_err) r.ia_err = ea, r.t_ia = t;
    if (ei > r.ii_err) r.ii_err = ei, r.t_ii = t;
    double xa = ea - tolerance(m[2]), xi = ei - tolerance(m[3]);
    if (xa > r.worst_excess) r.worst_excess = xa, r.t_excess = t, r.excess_got = m[0], r.excess_want = m[2];
    if (xi > r.worst_excess) r.worst_excess = xi, r.t_excess = t, r.excess_got = m[1], r.excess_want = m[3];
  }
  free(series);
  return r;
}

static void report(const char* what, const cmp_result* r) {
  printf("# %-44s max |dIa| %5.2f pps (t %.3f), |dII| %5.2f (t %.3f); Ia max %6.1f, II max %6.1f\n", what, r->ia_err, r->t_ia,
         r->ii_err, r->t_ii, r->ia_max, r->ii_max);
  if (r->worst_excess > 0)
    fail_msg("%s: at t = %.3f s the spindle gives %.2f pps, the full-mass oracle %.2f (tolerance max(4, 5 %%))", what, r->t_excess,
             r->excess_got, r->excess_want);
}

static const double DRIVES[][2] = {{0, 70}, {70, 0}, {70, 70}, {100, 30}};  // (gamma_dyn, gamma_stat) [pps]

// ---------------------------------------------------------------------------
// the tests

// spindle.md §10-11's ramp-and-hold, 0.95 -> 1.08 L0 from t = 1 s, 3.3 s in all, but with the
// drive on and settled from the start
static void ramp_from_rest(void** state) {
  (void)state;
  static const double v[] = {0.11, 0.66, 1.55};
  char what[96];
  for (int c = 0; c < 3; c++)
    for (size_t d = 0; d < sizeof DRIVES / sizeof DRIVES[0]; d++) {
      ramp_path p = {0.95, 1.08, 1.0, v[c]};
      double corners[2] = {p.t_on, ramp_end(&p)};
      cmp_result r = compare(ramp_path_fn, &p, DRIVES[d][0], DRIVES[d][1], 3.3, corners, 2, 0.1, ORACLE_DT, 0, 1.0);
      snprintf(what, sizeof what, "ramp %.2f L0/s, gamma (%g, %g)", v[c], DRIVES[d][0], DRIVES[d][1]);
      report(what, &r);
      // physiology: the stretch raises both rates above their settled values
      assert_true(r.ia_max > 100.0 && r.ii_max > 70.0);
    }
}

// the same stretch released: 1.08 -> 0.95 L0 from t = 1 s; and a creep of 1e-4 L0/s from rest
static void shortening_from_rest(void** state) {
  (void)state;
  static const double v[] = {0.11, 0.66, 1.55};
  char what[96];
  for (int c = 0; c < 3; c++)
    for (size_t d = 0; d < sizeof DRIVES / sizeof DRIVES[0]; d += 2) {
      ramp_path p = {1.08, 0.95, 1.0, v[c]};
      double corners[2] = {p.t_on, ramp_end(&p)};
      cmp_result r = compare(ramp_path_fn, &p, DRIVES[d][0], DRIVES[d][1], 2.5, corners, 2, 0.1, ORACLE_DT, 1, 1.0);
      snprintf(what, sizeof what, "release %.2f L0/s, gamma (%g, %g)", v[c], DRIVES[d][0], DRIVES[d][1]);
      report(what, &r);
    }
  for (size_t d = 0; d < sizeof DRIVES / sizeof DRIVES[0]; d++) {
    // 1e-4 L0/s from 1.0 L0 after 0.2 s at rest, for 1 s (the oracle at 5e-6 s: at 2e-5 its
    // RK4 chatter at v ~ 0 rectifies into a drift of up to 4 pps, SPref §8)
    ramp_path p = {1.0, 0.9, 0.2, 1e-4};
    cmp_result r = compare(ramp_path_fn, &p, DRIVES[d][0], DRIVES[d][1], 1.2, NULL, 0, 0, FINE_DT, 0, 1.0);
    snprintf(what, sizeof what, "creep -1e-4 L0/s, gamma (%g, %g)", DRIVES[d][0], DRIVES[d][1]);
    report(what, &r);
    spindle_params P = spindle_params_default();
    spindle_state s;
    spindle_out o;
    spindle_equilibrium(&P, 1.0, DRIVES[d][0], DRIVES[d][1], &s, &o);
    assert_true(r.ia_max <= o.ia + 0.5);  // no runaway: never above rest by more than the jitter
  }
}

// random smooth stretches from rest with random constant drives in [0, 150] pps
static void random_smooth(void** state) {
  (void)state;
  char what[96];
  for (int c = 0; c < 5; c++) {
    smooth_path p = {.lc = 0.95 + 0.1 * uniform(), .t_on = 0.3 + 0.4 * uniform(), .t_env = 0.2 + 0.3 * uniform()};
    double peak_amp = 0;
    for (int j = 0; j < 3; j++) {
      p.freq[j] = 0.3 + 2.7 * uniform();
      p.phase[j] = 2 * PI * uniform();
      p.amp[j] = uniform();
      peak_amp += p.amp[j];
    }
    p.dl = 0.1 * (2 * uniform() - 1), p.t_r = 0.5 + 1.0 * uniform(), p.d_r = 0.1 + 0.4 * uniform();
    // scale the sinusoids to a peak velocity of 0.5-2 L0/s, keeping 0.8 <= L <= 1.2
    double target = 0.5 + 1.5 * uniform(), vmax = 0, room = 0.2 - fabs(p.lc - 1.0) - fabs(p.dl);
    for (int j = 0; j < 3; j++) p.amp[j] *= room / peak_amp;
    for (double t = 0; t < 2.5; t += 1e-3) vmax = fmax(vmax, fabs(smooth_len(&p, t + 1e-4) - smooth_len(&p, t - 1e-4)) / 2e-4);
    if (vmax > target)
      for (int j = 0; j < 3; j++) p.amp[j] *= target / vmax;
    double gd = 150 * uniform(), gs = 150 * uniform(), lmin = 9, lmax = 0;
    for (double t = 0; t < 2.5; t += 1e-3) lmin = fmin(lmin, smooth_len(&p, t)), lmax = fmax(lmax, smooth_len(&p, t));
    assert_true(lmin >= 0.8 && lmax <= 1.2);
    // Table 1's mass: within 20 pps everywhere. Its fibres ring, and their momentum carries
    // them through the reversals of the polar-region velocity where a massless one sticks
    // (|v|^0.3 has an infinite slope at 0) and then creeps: up to 12 pps (13 %) apart for
    // some 50 ms after a reversal, even as 27-ms means. At a quarter of the mass the gap is
    // down to 1-5 pps (and at 1/16 to <= 2.4 pps, at 1.25e-6 s, too slow to run here): the
    // massless variant is the limit M -> 0, and is held to max(4 pps, 5 %) of M/4.
    cmp_result r = compare(smooth_path_fn, &p, gd, gs, 2.5, NULL, 0, 0, ORACLE_DT, 1, 1.0);
    snprintf(what, sizeof what, "random %d, Table 1 mass (raw within 20 pps)", c);
    printf("# %-44s max |dIa| %5.2f pps (t %.3f), |dII| %5.2f (t %.3f), as 27-ms means\n", what, r.ia_err, r.t_ia, r.ii_err, r.t_ii);
    r = compare(smooth_path_fn, &p, gd, gs, 2.5, NULL, 0, 0, 1e-5, 1, 0.25);
    snprintf(what, sizeof what, "random %d (L %.2f-%.2f, gamma %.0f, %.0f), M/4", c, lmin, lmax, gd, gs);
    report(what, &r);
  }
}

// the stress of the bug report: any drive in [0, 1000] pps, lengths across (0, 2) L0, big
// jumps and fast swings: every state finite, rates finite and >= 0, x between 0 and 2 L0
// wherever L allows it (its equilibrium x* ~ L - 0.05 L0)
static void extreme_inputs(void** state) {
  (void)state;
  spindle_params P = spindle_params_default();
  static const double g[] = {0, 1, 70, 300, 1000};
  static const double dts[] = {1e-3, 1e-4, 1e-7, 1e-2};
  for (size_t a = 0; a < 5; a++)
    for (size_t b = 0; b < 5; b++)
      for (size_t d = 0; d < 4; d++) {
        spindle_state s;
        spindle_out o;
        spindle_equilibrium(&P, 0.95, g[a], g[b], &s, &o);
        for (int k = 0; k < 3000; k++) {
          double t = k * dts[d];
          // rest, then jumps and a fast swing over 0.02-1.98 L0
          double L = k < 100 ? 0.95 : (k < 1000 ? 0.02 + 1.96 * (0.5 + 0.5 * sin(2 * PI * 7 * t)) : (k / 200 % 2 ? 1.98 : 0.02));
          spindle_step(&P, &s, L, g[a], g[b], dts[d], &o);
          for (int f = 0; f < SPINDLE_NFIBRE; f++)
            if (!(isfinite(s.x[f]) && isfinite(s.v[f]) && s.x[f] > -0.1 && s.x[f] < 2.0 && isfinite(o.tension[f])))
              fail_msg("gamma (%g, %g), dt %g, step %d, L %.3f: x[%d] = %g L0, v = %g", g[a], g[b], dts[d], k, L, f, s.x[f], s.v[f]);
          if (!(isfinite(o.ia) && isfinite(o.ii) && o.ia >= 0 && o.ii >= 0 && o.ia < 1e5 && o.ii < 1e5))
            fail_msg("gamma (%g, %g), dt %g, step %d: Ia %g, II %g", g[a], g[b], dts[d], k, o.ia, o.ii);
        }
      }
}

// sinew spindle itself: gamma_static 70 from the first row, 1 s at 0.95 L0, ramp at 0.66 L0/s
static void cli_ramp(void** state) {
  (void)state;
  assert_int_equal(scratch_dir_make("spindle-rest"), 0);
  char drive[128], out[128], args[512];
  snprintf(drive, sizeof drive, "%s/drive.csv", scratch_dir);
  snprintf(out, sizeof out, "%s/out.csv", scratch_dir);
  ramp_path p = {0.95, 1.08, 1.0, 0.66};
  char text[256];
  snprintf(text, sizeof text, "t,l,gamma_static\n0,0.95,70\n1,0.95,70\n%.17g,1.08,70\n3.3,1.08,70\n", ramp_end(&p));
  write_text(drive, text);
  snprintf(args, sizeof args, "spindle --drive %s --out %s", drive, out);
  assert_int_equal(run_sinew(args), 0);
  csv_table t;
  diag err;
  assert_int_equal(csv_load(out, &t, &err), 0);
  assert_int_equal(t.nrow, 3301);
  int cia = csv_col(&t, "ia"), cii = csv_col(&t, "ii"), cx = csv_col(&t, "bag2.x");
  assert_true(cia > 0 && cii > 0 && cx > 0);
  oracle q;
  oracle_init(&q, 0.95, 0, 70, 1.0);
  const double corners[2] = {p.t_on, ramp_end(&p)};
  double worst_ia = 0, worst_ii = 0, t_prev = 0;
  for (int r = 0; r < t.nrow; r++) {
    double tt = csv_at(&t, r, 0), ia = csv_at(&t, r, cia), ii = csv_at(&t, r, cii), x = csv_at(&t, r, cx);
    if (!(isfinite(ia) && isfinite(ii) && ia >= 0 && ii >= 0 && x > 0 && x < 2)) fail_msg("t = %.3f: Ia %g, II %g, bag2.x %g", tt, ia, ii, x);
    if (r > 0) {
      double t0 = t_prev;
      for (int e = 0; e < 2; e++)
        if (corners[e] > t0 + 1e-12 && corners[e] < tt - 1e-12) oracle_advance(&q, ramp_path_fn, &p, t0, corners[e], ORACLE_DT), t0 = corners[e];
      oracle_advance(&q, ramp_path_fn, &p, t0, tt, ORACLE_DT);
    }
    t_prev = tt;
    if ((tt >= 1.0 && tt < 1.1) || (tt >= ramp_end(&p) && tt < ramp_end(&p) + 0.1)) continue;
    double want_ia, want_ii;
    oracle_rates(&q, ramp_len(&p, tt), &want_ia, &want_ii);
    worst_ia = fmax(worst_ia, fabs(ia - want_ia));
    worst_ii = fmax(worst_ii, fabs(ii - want_ii));
    if (fabs(ia - want_ia) > tolerance(want_ia) || fabs(ii - want_ii) > tolerance(want_ii))
      fail_msg("t = %.3f: sinew spindle Ia %.2f, II %.2f; oracle %.2f, %.2f", tt, ia, ii, want_ia, want_ii);
  }
  printf("# sinew spindle, gamma_static 70 from the first row, 0.66 L0/s: max |dIa| %.2f, |dII| %.2f pps\n", worst_ia, worst_ii);
  // physiology: settled Ia at 0.95 L0 is the static equilibrium (SPref §11: 64.81), and the
  // ramp raises it well above (SPref §11 from a gamma step: 168 at the ramp's end)
  assert_near(csv_at(&t, 999, cia), 64.81, 0.05);
  csv_free(&t);
  assert_int_equal(scratch_dir_remove(), 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(ramp_from_rest), cmocka_unit_test(shortening_from_rest), cmocka_unit_test(random_smooth),
      cmocka_unit_test(extreme_inputs), cmocka_unit_test(cli_ramp),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
