// test_spindle.c - the Mileusnic 2006 spindle against spindle.md §11, the tendon organ, and
// the Tsianos 2012 energy rate against virtual-muscle.md §9.
#include <stdio.h>

#include "spindle.h"
#include "test_support.h"

static const spindle_params* P(void) {
  static spindle_params p;
  static int done;
  if (!done) p = spindle_params_default(), done = 1;
  return &p;
}

static void static_table(void** state) {
  (void)state;
  // §11: L, gamma_stat, gamma_dyn -> Ia, II, AP bag1, AP bag2, AP chain (clipped), to 0.01
  static const double rows[][8] = {
      {0.95, 0, 0, 0.00, 2.26, 0, 0, 0},          {0.95, 70, 0, 64.81, 36.20, 0, 32.74, 32.07},
      {0.95, 0, 70, 27.78, 2.26, 27.78, 0, 0},     {0.95, 70, 70, 69.14, 36.20, 27.78, 32.74, 32.07},
      {1.00, 0, 0, 12.17, 20.72, 10.52, 5.26, 5.26}, {1.00, 70, 0, 80.58, 54.66, 10.52, 39.80, 39.14},
      {1.00, 0, 70, 43.56, 20.72, 41.91, 5.26, 5.26}, {1.00, 70, 70, 85.48, 54.66, 41.91, 39.80, 39.14},
      {1.08, 0, 0, 38.30, 50.25, 33.13, 16.57, 16.57}, {1.08, 70, 0, 106.72, 84.19, 33.13, 51.11, 50.44},
      {1.08, 0, 70, 69.69, 50.25, 64.52, 16.57, 16.57}, {1.08, 70, 70, 111.61, 84.19, 64.52, 51.11, 50.44}};
  for (size_t k = 0; k < sizeof rows / sizeof rows[0]; k++) {
    spindle_state s;
    spindle_out o;
    spindle_equilibrium(P(), rows[k][0], rows[k][2], rows[k][1], &s, &o);
    assert_near(o.ia, rows[k][3], 0.0051);
    assert_near(o.ii, rows[k][4], 0.0051);
    for (int f = 0; f < 3; f++) assert_near(o.ap_pri[f], rows[k][5 + f], 0.0051);
    // and stepping from equilibrium stays there (no rest drift with the implicit solve)
    for (int n = 0; n < 10000; n++) spindle_step(P(), &s, rows[k][0], rows[k][2], rows[k][1], 1e-3, &o);
    assert_near(o.ia, rows[k][3], 0.05);
  }
}

// ramp 0.95 -> 1.08 L0 from t = 1 s at v; gamma on at t = 0 from passive equilibrium
static void ramp(double v, double gd, double gs, double dt, double* end, double* after, double* ii_end) {
  spindle_state s;
  spindle_out o;
  spindle_equilibrium(P(), 0.95, 0, 0, &s, &o);
  double t_end = 1.0 + 0.13 / v;
  long n = lround(3.3 / dt);
  *after = -1;
  for (long k = 1; k <= n; k++) {
    double t = k * dt, L = t < 1.0 ? 0.95 : (t < t_end ? 0.95 + v * (t - 1.0) : 1.08);
    spindle_step(P(), &s, L, gd, gs, dt, &o);
    if (t <= t_end + 1e-9) {
      *end = o.ia;
      *ii_end = o.ii;
    }
    if (*after < 0 && t >= t_end + 0.5 - 1e-9) *after = o.ia;
  }
}

static void within(double got, double want, const char* what) {
  double tol = fmax(2.0, 0.02 * fabs(want));
  if (fabs(got - want) > tol) fail_msg("%s: %.2f pps, reference %.2f (tolerance %.2f)", what, got, want, tol);
}

static void ramps(void** state) {
  (void)state;
  // §11 peak Ia at the end of the ramp (ceinms2 / full model) and 0.5 s after it
  static const double v[] = {0.11, 0.66, 1.00, 1.55};
  static const double none[] = {89.1, 125.0, 136.4, 150.0}, dyn[] = {192.0, 277.1, 304.0, 334.7}, stat[] = {142.8, 168.3, 177.0, 186.0};
  static const double ii_ref[] = {72.9, 88.7, 94.0, 97.25};
  char what[64];
  for (int k = 0; k < 4; k++) {
    double e = 0, a = 0, ii = 0;
    ramp(v[k], 0, 0, 1e-3, &e, &a, &ii);
    printf("# ramp %.2f L0/s: Ia end %.1f (ref %.1f), +0.5 s %.1f (47.25); II end %.1f (%.1f)\n", v[k], e, none[k], a, ii, ii_ref[k]);
    snprintf(what, sizeof what, "no gamma, %.2f L0/s, end", v[k]);
    within(e, none[k], what);
    within(a, 47.25, "no gamma, 0.5 s after");
    if (k < 3) within(ii, ii_ref[k], "II at the end of the ramp");
    else assert_true(ii >= 95.0 - 2.0 && ii <= 99.5 + 2.0);  // §11 gives 95-99.5 at 1.55 L0/s
    ramp(v[k], 70, 0, 1e-3, &e, &a, &ii);
    printf("#   gamma_dyn 70: end %.1f (ref %.1f), +0.5 s %.1f (101.65)\n", e, dyn[k], a);
    snprintf(what, sizeof what, "gamma_dyn, %.2f L0/s, end", v[k]);
    within(e, dyn[k], what);
    within(a, 101.65, "gamma_dyn, 0.5 s after");
    ramp(v[k], 0, 70, 1e-3, &e, &a, &ii);
    printf("#   gamma_stat 70: end %.1f (ref %.1f), +0.5 s %.1f (112.15)\n", e, stat[k], a);
    snprintf(what, sizeof what, "gamma_stat, %.2f L0/s, end", v[k]);
    within(e, stat[k], what);
    within(a, 112.15, "gamma_stat, 0.5 s after");
    // a 1 ms step agrees with 0.1 ms
    double e2 = 0, a2 = 0, ii2 = 0;
    ramp(v[k], 70, 0, 1e-4, &e2, &a2, &ii2);
    assert_true(fabs(e2 - dyn[k]) <= fmax(2.0, 0.02 * dyn[k]));
  }
}

static void sinusoid(void** state) {
  (void)state;
  // §11: L = 1 + 0.05 sin(2 pi t); Ia peak in the 3rd cycle: 81.4-82.0 (no gamma),
  // 197.2-197.6 (gamma_dyn 70), 132.9-133.5 (gamma_stat 70)
  static const double g[3][2] = {{0, 0}, {70, 0}, {0, 70}}, want[3] = {81.7, 197.4, 133.2};
  for (int c = 0; c < 3; c++) {
    spindle_state s;
    spindle_out o;
    spindle_equilibrium(P(), 1.0, 0, 0, &s, &o);
    double peak = 0;
    for (int k = 1; k <= 3000; k++) {
      double t = 1e-3 * k;
      spindle_step(P(), &s, 1.0 + 0.05 * sin(2 * 3.14159265358979 * t), g[c][0], g[c][1], 1e-3, &o);
      if (t >= 2.0 && o.ia > peak) peak = o.ia;
    }
    printf("# sinusoid, gamma (%g, %g): Ia peak %.1f pps (ref %.1f)\n", g[c][0], g[c][1], peak, want[c]);
    within(peak, want[c], "sinusoid peak");
  }
}

static void tendon_organ(void** state) {
  (void)state;
  gto_state g;
  gto_init(&g, 0.0);
  assert_near(gto_step(&g, 0.0, 1e-3), 0.0, 0.0);  // 0 at rest
  // steady Ib rises monotonically with force: 60 ln(F/4 + 1) at steady state (the filter's
  // slow pole, 5 s, nearly cancels a zero: 60 s to settle)
  double prev = 0.0;
  static const double F[] = {0.5, 2, 5, 20, 100, 500};
  for (int k = 0; k < 6; k++) {
    gto_init(&g, 0.0);
    double ib = 0;
    for (int n = 0; n < 60000; n++) ib = gto_step(&g, F[k], 1e-3);
    assert_near(ib, 60.0 * log(F[k] / 4.0 + 1.0), 1e-3);
    assert_true(ib > prev);
    prev = ib;
  }
}

static void energy_rates(void** state) {
  (void)state;
  fibre_table table;
  vm_muscle_spec spec;
  load_example(&table, &spec);
  const vm_fibre_type *slow = &table.type[fibre_table_find(&table, "slow")], *fast = &table.type[fibre_table_find(&table, "fast")];
  double init, total;
  // virtual-muscle.md §9: isometric, at L0, fully active: 172 (slow) and 1055 (fast) W/kg
  vm_energy_rate_per_kg(slow, 1.0, 1.0, 0.0, &init, &total);
  assert_near(init, 124.0 / 0.72, 1e-9);
  assert_near(init, 172.0, 0.5);
  assert_near(total, 2.5 * init, 1e-9);  // recovery r = 1.5
  vm_energy_rate_per_kg(fast, 1.0, 1.0, 0.0, &init, &total);
  assert_near(init, 1055.0, 0.5);
  assert_near(total, 2.0 * init, 1e-9);  // r = 1.0
  // shortening costs more than isometric; the rate is never negative
  double short_init, t2;
  vm_energy_rate_per_kg(slow, 1.0, 1.0, -1.0, &short_init, &t2);
  assert_true(short_init > 172.0);
  vm_energy_rate_per_kg(slow, 1.0, 1.0, 3.0, &init, &t2);
  assert_true(init >= 0.0);
  printf("# Tsianos 2012 initial rates at L0, fully active: slow 172.2, fast 1055.2 W/kg; slow at V = -1: %.1f W/kg\n", short_init);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(static_table), cmocka_unit_test(ramps), cmocka_unit_test(sinusoid),
      cmocka_unit_test(tendon_organ), cmocka_unit_test(energy_rates),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
