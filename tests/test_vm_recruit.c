// test_vm_recruit.c - recruitment thresholds, unit sizes and weights (virtual-muscle.md §2).
#include "test_support.h"

static fibre_table table;
static vm_muscle_spec example;

static int setup(void** state) {
  (void)state;
  load_example(&table, &example);
  return 0;
}

static void continuous_thresholds_and_weights(void** state) {
  (void)state;
  // the file gives 0.001 and 0.4; the §2.2 rule without them gives the same
  vm_muscle_spec s = example;
  s.group[0].threshold = s.group[1].threshold = -1;
  vm_model* m = compile(&table, &s);
  assert_near(m->unit_threshold[0], 0.001, 1e-15);
  assert_near(m->unit_threshold[1], 0.4, 1e-15);
  vm_model_free(m);
  // steady U_eff = U: weights at U = 0.6 and 1.0 are those of the §11 table
  m = compile(&table, &example);
  vm_data* d = vm_data_new(m);
  static const double U[] = {0.1, 0.6, 1.0}, w_slow[] = {1.0, 0.74969, 0.62477};
  for (int k = 0; k < 3; k++) {
    d->clamped[0] = 1;
    d->lce[0] = m->l0[0];
    vm_rest(m, d, 0);
    d->u_eff[0] = U[k];  // start at the steady filter state
    d->excitation[0] = U[k];
    d->excitation_rate[0] = 0.0;
    vm_step(m, d, 1e-3);
    double ws = d->weight[0] / U[k], wf = d->weight[1] / U[k];
    assert_near(ws, w_slow[k], 1e-5);
    assert_near(wf, 1.0 - w_slow[k], 1e-5);
  }
  vm_data_free(d);
  vm_model_free(m);
}

static void discrete_units(void** state) {
  (void)state;
  vm_muscle_spec s = with_recruitment(example, VM_RECRUIT_DISCRETE, 10);
  vm_model* m = compile(&table, &s);
  assert_int_equal(m->nunit, 20);
  // default apportioning (RR + j)/sum(RR + i), slow rank 2: (2+1)/sum_{1..10}(2+i) = 3/75
  assert_near(m->unit_pcsa[0], 0.5 * 3.0 / 75.0, 1e-15);
  assert_near(m->unit_pcsa[9], 0.5 * 12.0 / 75.0, 1e-15);
  double sum = 0;
  for (int u = 0; u < m->nunit; u++) sum += m->unit_pcsa[u];
  assert_near(sum, 1.0, 1e-12);
  // inclusive cumulative thresholds; slow (rank 2) before fast (rank 3); the last at U_r
  assert_near(m->unit_threshold[0], 0.8 * 0.5 * 3.0 / 75.0, 1e-15);
  assert_near(m->unit_threshold[9], 0.8 * 0.5, 1e-12);
  assert_near(m->unit_threshold[19], 0.8, 1e-12);
  for (int u = 1; u < m->nunit; u++) assert_true(m->unit_threshold[u] > m->unit_threshold[u - 1]);
  vm_model_free(m);
}

static void fes_units(void** state) {
  (void)state;
  vm_muscle_spec s = with_recruitment(example, VM_RECRUIT_FES, 4);
  vm_model* m = compile(&table, &s);
  // each type reaches the same recruited fraction at the same amplitude: the type's own
  // cumulative fraction, including the unit (VM3). Slow: (3, 4, 5, 6)/18; fast: (4..7)/22
  assert_near(m->unit_threshold[0], 3.0 / 18.0, 1e-12);
  assert_near(m->unit_threshold[3], 1.0, 1e-12);
  assert_near(m->unit_threshold[4], 4.0 / 22.0, 1e-12);
  assert_near(m->unit_threshold[7], 1.0, 1e-12);
  // all recruited units fire at the stimulus rate in f0.5 units: 17 pps = 2 f0.5 slow (8.5 pps)
  vm_data* d = vm_data_new(m);
  d->clamped[0] = 1;
  d->drive[0] = VM_DRIVE_FES;
  d->lce[0] = m->l0[0];
  d->excitation[0] = 0.5;
  d->fes_rate[0] = 17.0;
  vm_step(m, d, 1e-3);
  assert_near(d->f_env[0], 2.0, 1e-12);                 // 3/18 <= 0.5: recruited
  assert_near(d->f_env[1], 2.0, 1e-12);                 // 7/18 <= 0.5
  assert_near(d->f_env[2], 0.0, 0.0);                   // 12/18 > 0.5
  assert_near(d->f_env[4], 17.0 / 34.0, 1e-12);         // fast f0.5 = 34 pps
  vm_data_free(d);
  vm_model_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(continuous_thresholds_and_weights),
      cmocka_unit_test(discrete_units),
      cmocka_unit_test(fes_units),
  };
  return cmocka_run_group_tests(tests, setup, NULL);
}
