// test_vm_stepsize.c - every protocol at dt = 1 ms stays within 2e-3 F0 of dt = 0.1 ms.
#include <stdio.h>

#include "test_support.h"

static fibre_table table;
static vm_muscle_spec example;
static double worst;  // largest difference over all protocols [F0]

static int setup(void** state) {
  (void)state;
  load_example(&table, &example);
  return 0;
}

static int teardown(void** state) {
  (void)state;
  printf("# worst |F(dt = 1 ms) - F(dt = 0.1 ms)| over all protocols: %.2e F0\n", worst);
  return 0;
}

// run the drive at both steps; compare force_norm and lce_norm on the 1 ms output grid
static double compare(const char* what, const vm_model* m, const csv_table* drive) {
  csv_table a, b;
  assert_int_equal(run_table(m, drive, 1e-3, 1e-3, &a), 0);
  assert_int_equal(run_table(m, drive, 1e-4, 1e-3, &b), 0);
  assert_int_equal(a.nrow, b.nrow);
  int cf = csv_col(&a, "force_norm"), cl = csv_col(&a, "lce_norm");
  double df = 0, dl = 0;
  for (int r = 0; r < a.nrow; r++) {
    df = fmax(df, fabs(csv_at(&a, r, cf) - csv_at(&b, r, cf)));
    dl = fmax(dl, fabs(csv_at(&a, r, cl) - csv_at(&b, r, cl)));
  }
  printf("# %-44s max |dF| %.2e F0, max |dL| %.2e L0\n", what, df, dl);
  worst = fmax(worst, df);
  assert_true(df <= 2e-3);
  csv_free(&a);
  csv_free(&b);
  return df;
}

// u is 0 before t_on, U from t_on to t_off, then 0 again; corners are mid-step on purpose
static void step_drive(csv_table* t, const char* act, double U, double t_on, double t_off, double T,
                       const char* len, double l) {
  char cols[64];
  snprintf(cols, sizeof cols, "t,%s,%s", act, len);
  double tt[] = {0, t_on, t_on + 1e-5, t_off, t_off + 1e-5, T};
  double uu[] = {0, 0, U, U, 0, 0};
  int first = t_on > 0 ? 0 : 2;  // a step at t = 0 starts with U
  table_make(t, cols, 6 - first);
  for (int r = first; r < 6; r++) {
    table_set(t, r - first, "t", r == 2 && first ? 0.0 : tt[r]);
    table_set(t, r - first, act, uu[r]);
    table_set(t, r - first, len, l);
  }
}

static void clamped_steps(void** state) {
  (void)state;
  vm_model* m = compile(&table, &example);
  static const double U[] = {0.1, 0.3, 0.6, 1.0};
  char what[64];
  for (int k = 0; k < 4; k++) {
    csv_table d;
    step_drive(&d, "u", U[k], 0.0, 0.7, 1.2, "lce", m->l0[0]);  // on at 0, off at 0.7 s
    snprintf(what, sizeof what, "clamped U=%.1f on at 0, off at 0.7 s", U[k]);
    compare(what, m, &d);
    csv_free(&d);
    step_drive(&d, "u", U[k], 0.2005, 0.6005, 1.0, "lce", m->l0[0]);
    snprintf(what, sizeof what, "clamped U=%.1f on/off mid-step", U[k]);
    compare(what, m, &d);
    csv_free(&d);
  }
  vm_model_free(m);
}

static void single_fibre_fenv(void** state) {
  (void)state;
  static const double f[] = {0.5, 1.0, 2.0};
  char what[64];
  for (int type = 0; type < 2; type++) {
    vm_muscle_spec s = single_type(&table, example, type ? "fast" : "slow");
    vm_model* m = compile(&table, &s);
    for (int k = 0; k < 3; k++) {
      csv_table d;
      step_drive(&d, "fenv", f[k], 0.0, 0.6, 1.0, "lce", m->l0[0]);
      snprintf(what, sizeof what, "%s fenv=%.1f, 0.6 s on", type ? "fast" : "slow", f[k]);
      compare(what, m, &d);
      csv_free(&d);
    }
    vm_model_free(m);
  }
}

static void musculotendon(void** state) {
  (void)state;
  vm_model* m = compile(&table, &example);
  const double l0 = m->l0[0], lmt = vm_passive_lmt(m, 0, l0);
  csv_table d;
  step_drive(&d, "u", 1.0, 0.0, 1.5, 2.0, "lmt", lmt);
  compare("path at passive-L0 length, U=1", m, &d);
  csv_free(&d);
  step_drive(&d, "u", 0.3, 0.1005, 0.9005, 1.5, "lmt", lmt);
  compare("path at passive-L0 length, U=0.3 mid-step", m, &d);
  csv_free(&d);

  // path ramps of +-0.1 L0 at 1 L0/s under full excitation
  table_make(&d, "t,u,lmt", 6);
  double tt[] = {0, 0.5, 0.6, 0.9, 1.1, 1.5};
  double ll[] = {0, 0, 0.1, 0.1, -0.1, -0.1};
  for (int r = 0; r < 6; r++) {
    table_set(&d, r, "t", tt[r]);
    table_set(&d, r, "u", 1.0);
    table_set(&d, r, "lmt", lmt + ll[r] * l0);
  }
  compare("path ramps +-0.1 L0 at 1 L0/s, U=1", m, &d);
  csv_free(&d);

  // a 5 Hz path sine of +-0.1 L0 (rows every 1 ms), U = 0.5 and U = 1
  for (int k = 0; k < 2; k++) {
    const int n = 1501;
    table_make(&d, "t,u,lmt", n);
    for (int r = 0; r < n; r++) {
      double t = 1e-3 * r;
      table_set(&d, r, "t", t);
      table_set(&d, r, "u", k ? 1.0 : 0.5);
      table_set(&d, r, "lmt", lmt + 0.1 * l0 * sin(2 * 3.14159265358979 * 5.0 * t));
    }
    compare(k ? "5 Hz path sine +-0.1 L0, U=1" : "5 Hz path sine +-0.1 L0, U=0.5", m, &d);
    csv_free(&d);
  }
  vm_model_free(m);
}

static void discrete_units(void** state) {
  (void)state;
  vm_muscle_spec s = with_recruitment(example, VM_RECRUIT_DISCRETE, 10);
  vm_model* m = compile(&table, &s);
  const double lmt = vm_passive_lmt(m, 0, m->l0[0]);
  // an excitation ramp 0 -> 1 -> 0 crosses all 20 thresholds inside steps
  csv_table d;
  table_make(&d, "t,u,lmt", 4);
  double tt[] = {0, 0.5, 1.0, 1.5}, uu[] = {0, 1, 0, 0};
  for (int r = 0; r < 4; r++) {
    table_set(&d, r, "t", tt[r]);
    table_set(&d, r, "u", uu[r]);
    table_set(&d, r, "lmt", lmt);
  }
  compare("discrete 10 units/type, U ramp 0-1-0", m, &d);
  csv_free(&d);
  vm_model_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(clamped_steps),
      cmocka_unit_test(single_fibre_fenv),
      cmocka_unit_test(musculotendon),
      cmocka_unit_test(discrete_units),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
