// test_vm_curves.c - the static curves against virtual-muscle.md §11, to 1e-4.
#include "test_support.h"
#include "vm_internal.h"

static fibre_table table;
static vm_muscle_spec example;
static const vm_fibre_type *slow, *fast;

static int setup(void** state) {
  (void)state;
  load_example(&table, &example);
  slow = &table.type[fibre_table_find(&table, "slow")];
  fast = &table.type[fibre_table_find(&table, "fast")];
  return 0;
}

static void force_length(void** state) {
  (void)state;
  static const double L[] = {0.6, 0.8, 0.9, 1.0, 1.1, 1.2, 1.4};
  static const double want_slow[] = {0.63288, 0.82718, 0.93323, 1, 0.91823, 0.74872, 0.34280};
  static const double want_fast[] = {0.59925, 0.87306, 0.96726, 1, 0.96328, 0.84232, 0.43861};
  for (int k = 0; k < 7; k++) {
    assert_near(vm_fl(slow, L[k]), want_slow[k], 1e-4);
    assert_near(vm_fl(fast, L[k]), want_fast[k], 1e-4);
  }
}

static void force_velocity(void** state) {
  (void)state;
  static const double V[] = {-4, -2, -1, -0.5, 0, 0.25, 0.5, 1, 2};
  static const double want_slow[] = {0.12357, 0.29939, 0.50000, 0.68207, 1, 1.26250, 1.37059, 1.46667, 1.53617};
  static const double want_fast[] = {0.22323, 0.44382, 0.64529, 0.79431, 1, 1.14096, 1.22269, 1.31361, 1.39405};
  for (int k = 0; k < 9; k++) {
    assert_near(vm_fv(slow, 1.0, V[k]), want_slow[k], 1e-4);
    assert_near(vm_fv(fast, 1.0, V[k]), want_fast[k], 1e-4);
  }
  // zero at V_max exactly, and the length dependence of both branches
  assert_near(vm_fv(slow, 1.0, slow->vmax), 0.0, 1e-12);
  assert_near(vm_fv(fast, 1.0, fast->vmax), 0.0, 1e-12);
  assert_near(vm_fv(fast, 0.8, -1.0), 0.75505, 1e-4);
  assert_near(vm_fv(fast, 1.2, -1.0), 0.56339, 1e-4);
  assert_near(vm_fv(slow, 0.8, 0.5), 1.22918, 1e-4);
  assert_near(vm_fv(slow, 1.2, 0.5), 1.76329, 1e-4);
}

static void activation_frequency(void** state) {
  (void)state;
  static const struct { double f, L, slow, fast1, fast096, fast176; } rows[] = {
      {0.5, 1, 0.15291, 0.15291, 0.14128, 0.41955}, {1, 1, 0.50907, 0.50907, 0.47952, 0.90289},
      {2, 1, 0.95264, 0.95264, 0.93916, 0.99995},   {1, 0.8, 0.11443, 0.21031, -1, -1},
      {1, 1.2, 0.78668, 0.71216, -1, -1},           {2, 0.8, 0.71037, 0.83358, -1, -1},
      {2, 1.2, 0.97570, 0.97392, -1, -1}};
  for (size_t k = 0; k < sizeof rows / sizeof rows[0]; k++) {
    assert_near(vm_af(slow, rows[k].f, rows[k].L, 1.0, 1.0), rows[k].slow, 1e-4);
    assert_near(vm_af(fast, rows[k].f, rows[k].L, 1.0, 1.0), rows[k].fast1, 1e-4);
    if (rows[k].fast096 >= 0) {
      assert_near(vm_af(fast, rows[k].f, rows[k].L, 1.0, 0.96), rows[k].fast096, 1e-4);
      assert_near(vm_af(fast, rows[k].f, rows[k].L, 1.0, 1.76), rows[k].fast176, 1e-4);
    }
  }
  assert_near(vm_af(slow, 0.0, 1.0, 1.0, 1.0), 0.0, 0.0);
}

static void passive_and_tendon(void** state) {
  (void)state;
  const vm_passive* p = &table.passive;
  static const double lt[] = {0.94, 0.964, 0.98, 1.00, 1.02, 1.04};
  static const double se[] = {0.00079, 0.09057, 0.44907, 1.00086, 1.55680, 2.11280};
  for (int k = 0; k < 6; k++) assert_near(vm_se(p, lt[k]), se[k], 1e-4);
  // PE1 at L/L_max (use L_max = 1 so that L is L/L_max)
  static const double lr[] = {0.8, 1.0, 1.17, 1.2};
  static const double pe1[] = {0.00034, 0.02595, 0.73335, 1.13363};
  for (int k = 0; k < 4; k++) assert_near(vm_pe1(p, lr[k], 1.0, 0.0), pe1[k], 1e-4);
  // the damping term: eta V
  assert_near(vm_pe1(p, 1.0, 1.0, 2.0) - vm_pe1(p, 1.0, 1.0, 0.0), 0.02, 1e-12);
  // PE2, k2 = -21, L_r2 = 0.70 pair
  assert_near(vm_pe2(p, 0.5), -1.31373, 1e-4);
  assert_near(vm_pe2(p, 0.6), -0.14332, 1e-4);
  assert_near(vm_pe2(p, 0.7), 0.0, 1e-12);
  assert_near(vm_pe2(p, 1.0), 0.0, 0.0);
  // the other published pair, k2 = -18.7, L_r2 = 0.79 (MSMS-DB, Brown 1999)
  vm_passive q = *p;
  q.k2 = -18.7;
  q.lr2 = 0.79;
  assert_near(vm_pe2(&q, 0.5), -4.51116, 1e-4);
  assert_near(vm_pe2(&q, 0.6), -0.67836, 1e-4);
  assert_near(vm_pe2(&q, 0.7), -0.08763, 1e-4);
}

static void time_constants_and_yield(void** state) {
  (void)state;
  assert_near(vm_tf(slow, 1, 1.0, 1.0, 0.0), 0.0570, 1e-4);
  assert_near(vm_tf(slow, 1, 1.0, 2.0, 0.0), 0.0797, 1e-4);
  assert_near(vm_tf(slow, 0, 1.0, 0.0, 0.0), 0.0470, 1e-4);
  assert_near(vm_tf(slow, 0, 1.0, 0.0, 1.0), 0.0722, 1e-4);
  assert_near(vm_tf(fast, 1, 1.0, 1.0, 0.0), 0.0342, 1e-4);
  assert_near(vm_tf(fast, 1, 1.0, 2.0, 0.0), 0.0478, 1e-4);
  assert_near(vm_tf(fast, 0, 1.0, 0.0, 0.0), 0.0282, 1e-4);
  assert_near(vm_tf(fast, 0, 1.0, 0.0, 1.0), 0.0433, 1e-4);
  assert_near(vm_yield_target(slow, 0.05), 0.86229, 1e-4);
  assert_near(vm_yield_target(slow, -0.1), 0.77876, 1e-4);
  assert_near(vm_yield_target(slow, 0.5), 0.65236, 1e-4);
  assert_near(vm_yield_target(slow, 100.0), 0.65, 1e-6);
  assert_near(vm_yield_target(fast, 1.0), 1.0, 0.0);
}

static void morphometry(void** state) {
  (void)state;
  vm_model* m = compile(&table, &example);
  // virtual-muscle.md §7 and §11: PCSA 20.810 cm^2, F0 661.7647 N, L_max 1.285185
  assert_near(m->pcsa[0] * 1e4, 20.810, 1e-3);
  assert_near(m->f0[0], 661.7647, 1e-4);
  assert_near(m->lmax[0], 1.285185, 1e-6);
  assert_near(m->m_eff[0], 0.075, 1e-12);
  // exact passive equilibrium at L0 is at path 29.30437 cm (§11)
  assert_near(vm_passive_lmt(m, 0, m->l0[0]), 0.2930437, 1e-7);
  assert_near(vm_passive_lce(m, 0, 0.2930437) / m->l0[0], 1.0, 1e-6);
  // PE1 at L0 is ~2.1e-4 F0, and the tendon at F0 is within 0.1% of L0T (SE(1) = 1.0009)
  assert_near(vm_pe1(&table.passive, 1.0, m->lmax[0], 0.0), 2.1e-4, 1e-5);
  assert_near(vm_tendon_length(m, 0, m->f0[0]) / m->l0t[0], 1.0, 1e-3);
  vm_model_free(m);
}

static void tables_match_the_curves(void** state) {
  (void)state;
  // the step reads FL and PE1 from cubic-Hermite tables of their exact values and slopes
  vm_model* m = compile(&table, &example);
  double worst_fl = 0, worst_cusp = 0, worst_pe1 = 0;
  for (int k = 0; k <= 200000; k++) {
    double L = 0.31 + 2.17 * k / 200000.0;
    for (int t = 0; t < m->ntype; t++) {
      double f = NAN, f_L = NAN;
      assert_true(vm_table(m->fl_table + (size_t)t * m->table_nodes * 4, L, &f, &f_L));
      double err = fabs(f - vm_fl(&m->type[t], L));
      if (fabs(L - 1.0) < 0.01) worst_cusp = fmax(worst_cusp, err);
      else worst_fl = fmax(worst_fl, err);
    }
    double p = NAN, p_x = NAN;
    assert_true(vm_table(m->pe1_table, L, &p, &p_x));
    worst_pe1 = fmax(worst_pe1, fabs(p - vm_pe1(&table.passive, L, 1.0, 0.0)));
  }
  double worst_sp = 0, worst_sl = 0;
  for (int k = 0; k <= 400000; k++) {
    double x = -45.0 + 90.0 * k / 400000.0, sl;
    double sp = vm_softplus_table(m->softplus_table, x, &sl);
    worst_sp = fmax(worst_sp, fabs(sp - vm_softplus(x)) / (1.0 + vm_softplus(x)));
    worst_sl = fmax(worst_sl, fabs(sl - vm_sigmoid(x)));  // the slope only feeds Newton's Jacobian
  }
  printf("# tables: FL max error %.1e (%.1e within 0.01 of the cusp at L0), PE1 %.1e, tendon softplus %.1e (slope %.1e)\n",
         worst_fl, worst_cusp, worst_pe1, worst_sp, worst_sl);
  assert_true(worst_fl < 1e-9 && worst_cusp < 1e-6 && worst_pe1 < 1e-9 && worst_sp < 1e-10 && worst_sl < 1e-8);
  double f = NAN, f_L = NAN;
  assert_true(vm_table(m->fl_table, 1.0, &f, &f_L));
  assert_near(f, 1.0, 0.0);  // a node at L0: FL(1) = 1 exactly
  vm_model_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(force_length),       cmocka_unit_test(force_velocity),
      cmocka_unit_test(activation_frequency), cmocka_unit_test(passive_and_tendon),
      cmocka_unit_test(time_constants_and_yield), cmocka_unit_test(morphometry),
      cmocka_unit_test(tables_match_the_curves),
  };
  return cmocka_run_group_tests(tests, setup, NULL);
}
