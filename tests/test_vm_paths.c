// test_vm_paths.c - every available implementation of vm_step (the scalar step and the lane
// steps per instruction set, src/vm/vm_lanes.h) gives the same bits: each is forced on the
// same runs and compared byte for byte with the scalar step, in the muscle core and through
// the command (SINEW_VM_PATH).
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "test_support.h"

// {uniform, muscles, hash} of every state byte over STEPS steps (compare_paths_of)
#define GOLDEN_HASHES                                                                     \
  {0, 13, 0x63a861776ccc109bull}, {1, 13, 0x2acef8ea360f6288ull}, {0, 11, 0xb09c48d56d775707ull}, \
      {1, 11, 0xb535f8e5bb480a6dull}, {0, 14, 0x4ffc44a770352a4eull}, {1, 14, 0x834659752109fc98ull}
#include "vm.h"

// A model that puts every branch of the lane steps in one block next to another: continuous,
// discrete and FES muscles, one to four fibre groups, units past the blocks' cached slots,
// and a count of muscles that leaves padding lanes for every width.
enum { NMUSCLE = 13, NMUSCLE_MAX = 14 };

// the lane paths this CPU runs, by the paths' own requirements (vm_step.c's path table:
// sse2 with the lanes built; avx2, avx2x8, avx2x2 with AVX2; avx512 with AVX-512F), named, so
// that a path the dispatch drops or adds on this CPU fails here
static int expected_lane_paths(void) {
  const char* want[8];
  int n = 0;
#if defined(SINEW_VM_LANES)  // the build's (tests/CMakeLists.txt), as the library's
  if (vm_path_find("sse2") >= 0) want[n++] = "sse2";
#endif
#if defined(SINEW_VM_X86_PATHS)
  if (__builtin_cpu_supports("avx2")) want[n++] = "avx2", want[n++] = "avx2x8", want[n++] = "avx2x2";
  if (__builtin_cpu_supports("avx512f")) want[n++] = "avx512";
#endif
  int got = 0;
  for (int k = 0; k < vm_path_count(); k++)
    if (vm_path_available(k) && strcmp(vm_path_name(k), "scalar")) got++;
  for (int k = 0; k < n; k++) {
    int p = vm_path_find(want[k]);
    if (p < 0 || !vm_path_available(p)) fail_msg("path %s should run on this CPU", want[k]);
  }
  if (got != n) fail_msg("%d lane paths run on this CPU, %d expected from its features", got, n);
  return n;
}

static vm_model* model_of(int uniform, int n) {
  vm_fibre_type types[4] = {vm_fibre_type_set_a(0), vm_fibre_type_set_a(1), vm_fibre_type_set_a(1),
                            vm_fibre_type_set_a(0)};
  // a third type: a faster, sagging one with yield; a fourth: a slower one without yield, so
  // that a muscle can have VM_MAX_GROUPS (4) groups that all differ
  snprintf(types[2].name, sizeof types[2].name, "%s", "fast2");
  types[2].vmax *= 1.2;
  types[2].cy = 0.2;
  types[2].vy = 0.1;
  types[2].ty = 0.2;
  snprintf(types[3].name, sizeof types[3].name, "%s", "slow2");
  types[3].vmax *= 0.8;
  types[3].cy = 0.0;
  vm_passive p = vm_passive_default();
  vm_muscle_spec specs[NMUSCLE_MAX];
  for (int i = 0; i < n; i++) {
    vm_muscle_spec s = varied_muscle(i);
    s.pennation = 0.05 * (i % 3);
    s.ur = 0.6 + 0.05 * (i % 5);
    s.recruitment = i % 3 == 1 ? VM_RECRUIT_DISCRETE : i % 5 == 4 ? VM_RECRUIT_FES : VM_RECRUIT_CONTINUOUS;
    if (uniform) s.recruitment = VM_RECRUIT_CONTINUOUS;
    int units = s.recruitment == VM_RECRUIT_CONTINUOUS ? 0 : (i == 4 ? 17 : 3 + i % 5);  // 17 > the cached slots
    s.ngroup = uniform ? 2 : 1 + i % VM_MAX_GROUPS;
    for (int g = 0; g < s.ngroup; g++)
      s.group[g] = (vm_group_spec){(g + i) % 4, 1.0 / s.ngroup, units, -1};
    specs[i] = s;
  }
  vm_error err;
  vm_model* m = vm_model_new(types, 4, &p, specs, n, &err);
  if (!m) fail_msg("model: %s", err.msg);
  return m;
}
static vm_model* mixed_model(void) { return model_of(0, NMUSCLE); }

// The same muscles, all continuous with two groups, as limbs mostly are: vm_model interleaves
// their lumped units in runs of VM_UNIT_RUN muscles, slot by slot, and the lane steps move a
// block's slot as one vector (units_block_contig) where its units are consecutive.
static vm_model* uniform_model(void) { return model_of(1, NMUSCLE); }

// every output and state array of d, with the step's status, appended to out
static size_t state_bytes(const vm_model* m, const vm_data* d, int status, unsigned char* out) {
  size_t n = 0;
#define PUT(ptr, bytes) (memcpy(out + n, (ptr), (bytes)), n += (bytes))
  const size_t nm = (size_t)m->nmuscle * sizeof(double), nu = (size_t)m->nunit * sizeof(double);
  PUT(&status, sizeof status);
  PUT(&d->newton_iters, sizeof d->newton_iters);
  PUT(&d->floor_hits, sizeof d->floor_hits);
  const double* per_muscle[] = {d->excitation, d->lmt, d->lce, d->vce, d->ace, d->force, d->u_eff};
  for (size_t k = 0; k < sizeof per_muscle / sizeof per_muscle[0]; k++) PUT(per_muscle[k], nm);
  const double* per_unit[] = {d->f_env, d->f_int, d->f_eff, d->yield, d->sag,      d->af,
                              d->weight, d->af_slope_, d->af_start_, d->af_rate_, d->weight_start_};
  for (size_t k = 0; k < sizeof per_unit / sizeof per_unit[0]; k++) PUT(per_unit[k], nu);
  PUT(d->group_fl_, (size_t)m->ngroup * sizeof(double));
#undef PUT
  return n;
}

enum { STEPS = 3000 };

// The drive of step k: excitations and paths cycling at different rates per muscle, FES
// muscles at a varying rate, one muscle clamped for a stretch and one run into a slack
// tendon; every switch of the step is crossed many times.
static void drive(const vm_model* m, vm_data* d, long k, const double* lmt_mid) {
  const double dt = 1e-3, w = 2.0 * 3.14159265358979323846;
  for (int i = 0; i < m->nmuscle; i++) {
    double f = 0.7 + 0.37 * i, ph = w * f * (double)k * dt;
    d->excitation[i] = 0.5 - 0.5 * cos(ph);
    d->excitation_rate[i] = 0.5 * w * f * sin(ph);
    if (i == 8 && (k / 400) % 2) {  // a stretch of zero drive: units de-recruit and rest
      d->excitation[i] = 0.0;
      d->excitation_rate[i] = 0.0;
    }
    d->fes_rate[i] = 20.0 + 10.0 * sin(0.5 * ph);
    d->drive[i] = m->recruitment[i] == VM_RECRUIT_FES ? VM_DRIVE_FES : VM_DRIVE_EXCITATION;
    double amp = 0.04 * m->l0[i] * (1 + i % 2);
    d->lmt[i] = lmt_mid[i] + amp * sin(1.3 * ph);
    d->vmt[i] = amp * w * f * 1.3 * cos(1.3 * ph);
    if (i == 6 && k > STEPS / 2) {  // a slow 1 Hz swing far enough to slacken the tendon
      double ps = w * (double)k * dt;
      d->lmt[i] = lmt_mid[i] - 0.6 * m->l0[i] * (1.0 - cos(ps));
      d->vmt[i] = -0.6 * m->l0[i] * w * sin(ps);
    }
  }
  // a fascicle prescribed (VMref §11's protocols) beside free ones in its block
  int clamped = k > 1000 && k < 1600;
  d->clamped[2] = clamped;
  if (clamped) d->vce[2] = 0.3 * m->l0[2] * sin(w * 2.0 * (double)k * dt);
  // a muscle driven by f_env directly (VM_DRIVE_FENV) for a while
  if (k > 2000 && k < 2600) {
    d->drive[9] = VM_DRIVE_FENV;
    d->excitation[9] = 1.2;
    d->excitation_rate[9] = 0.0;
  }
}

static void run_path(const vm_model* m, int path, unsigned char* trace, size_t* n) {
  vm_data* d = vm_data_new(m);
  assert_non_null(d);
  assert_int_equal(vm_data_set_path(m, d, path), 0);
  double lmt_mid[NMUSCLE_MAX];
  for (int i = 0; i < m->nmuscle; i++) {
    lmt_mid[i] = vm_passive_lmt(m, i, m->l0[i]);
    d->lmt[i] = lmt_mid[i];
    assert_int_equal(vm_equilibrate(m, d, i), 0);
  }
  size_t at = 0;
  for (long k = 0; k < STEPS; k++) {
    drive(m, d, k, lmt_mid);
    int status = vm_step(m, d, 1e-3);
    if (getenv("PATHS_DEBUG") && (status || k % 500 == 0))
      print_message("k %ld status %d floor %ld L6 %.3f F6 %.3g\n", k, status, d->floor_hits, d->lce[6] / m->l0[6], d->force[6]);
    at += state_bytes(m, d, status, trace + at);
    if (k == STEPS / 3) vm_rest(m, d, 7);  // a state set between steps, as a user may
  }
  *n = at;
  vm_data_free(d);
}

// FNV-1a over bytes (Box2D's EXPECTED_HASH idea): a change to the numbers, on every path at
// once, fails the golden values below until they are updated on purpose
static uint64_t fnv1a(const unsigned char* p, size_t n) {
  uint64_t h = 14695981039346656037ull;
  for (size_t k = 0; k < n; k++) h = (h ^ p[k]) * 1099511628211ull;
  return h;
}

// the golden hash of every state byte over STEPS steps of each test model (any path gives
// the same bits, so these hold on every CPU); 0: not known (printed, so it can be filled in)
static uint64_t golden_hash(int uniform, int nmuscle) {
  static const struct {
    int uniform, nmuscle;
    uint64_t hash;
  } golden[] = {GOLDEN_HASHES};
  for (size_t k = 0; k < sizeof golden / sizeof golden[0]; k++)
    if (golden[k].uniform == uniform && golden[k].nmuscle == nmuscle) return golden[k].hash;
  return 0;
}

// every available path against the scalar step on model m, step by step
static void compare_paths_of(vm_model* m, int uniform) {
  vm_data* probe = vm_data_new(m);
  unsigned char* scratch = malloc(1 << 16);
  size_t per_step = state_bytes(m, probe, 0, scratch);  // sized once
  free(scratch);
  vm_data_free(probe);
  unsigned char* ref = malloc(per_step * STEPS);
  unsigned char* got = malloc(per_step * STEPS);
  size_t nref = 0, ngot = 0;
  run_path(m, vm_path_find("scalar"), ref, &nref);
  // the run must exercise what it claims: slack floor hits and active force
  long floor_hits;
  memcpy(&floor_hits, ref + (nref - per_step) + 2 * sizeof(int), sizeof floor_hits);
  assert_true(floor_hits > 0);
  int compared = 0;
  for (int k = 0; k < vm_path_count(); k++) {
    if (!vm_path_available(k) || !strcmp(vm_path_name(k), "scalar")) continue;
    run_path(m, k, got, &ngot);
    assert_int_equal(ngot, nref);
    if (memcmp(ref, got, nref)) {
      size_t at = 0;
      while (ref[at] == got[at]) at++;
      fail_msg("path %s differs from the scalar step at step %zu (byte %zu of the step)", vm_path_name(k),
               at / per_step, at % per_step);
    }
    compared++;
  }
  uint64_t h = fnv1a(ref, nref), want = golden_hash(uniform, m->nmuscle);
  print_message("compared %d lane paths with the scalar step over %d steps of %d muscles (%s); state hash %016llx\n",
                compared, STEPS, m->nmuscle, uniform ? "uniform" : "mixed", (unsigned long long)h);
  if (h != want)
    fail_msg("the %s model of %d muscles: state hash %016llx, golden %016llx (a change to the numbers: update "
             "GOLDEN_HASHES on purpose)",
             uniform ? "uniform" : "mixed", m->nmuscle, (unsigned long long)h, (unsigned long long)want);
  assert_int_equal(compared, expected_lane_paths());
  free(ref);
  free(got);
}

// the muscle core: every branch of the lane steps, mixed in blocks
static void paths_match_scalar_step_by_step(void** state) {
  (void)state;
  vm_model* m = mixed_model();
  compare_paths_of(m, 0);
  vm_model_free(m);
}

// blocks of continuous muscles whose units are consecutive (one vector per slot), the
// partial last block beside them, a run boundary inside a block of 8 lanes
static void contiguous_unit_blocks_match_scalar_step_by_step(void** state) {
  (void)state;
  vm_model* m = uniform_model();
  // the layout: within a run, every muscle's first group, then every muscle's second
  for (int i = 0; i < NMUSCLE; i++) {
    int r0 = i / VM_UNIT_RUN * VM_UNIT_RUN, run = NMUSCLE - r0 < VM_UNIT_RUN ? NMUSCLE - r0 : VM_UNIT_RUN;
    for (int k = 0; k < 2; k++) {
      int g = m->group_adr[i] + k;
      assert_int_equal(m->group_unit_num[g], 1);
      assert_int_equal(m->group_unit_adr[g], 2 * r0 + k * run + (i - r0));
      assert_int_equal(m->unit_group[m->group_unit_adr[g]], g);
    }
    assert_int_equal(m->unit_num[i], 2);
  }
  compare_paths_of(m, 1);
  vm_model_free(m);
}

// the avx2 path's last one or two muscles on the two-lane step (13 and 14 muscles), mixed and
// uniform, and three in a padded block of four (11)
static void tails_match_scalar_step_by_step(void** state) {
  (void)state;
  const int counts[] = {11, 14};
  for (int c = 0; c < 2; c++)
    for (int uniform = 0; uniform < 2; uniform++) {
      vm_model* m = model_of(uniform, counts[c]);
      compare_paths_of(m, uniform);
      vm_model_free(m);
    }
}

// a data moves between paths mid-run and continues with the same bits
static void switching_paths_mid_run_changes_nothing(void** state) {
  (void)state;
  vm_model* m = mixed_model();
  vm_data* a = vm_data_new(m);
  vm_data* b = vm_data_new(m);
  assert_int_equal(vm_data_set_path(m, a, vm_path_find("scalar")), 0);
  double lmt_mid[NMUSCLE_MAX];
  for (int i = 0; i < m->nmuscle; i++) {
    lmt_mid[i] = vm_passive_lmt(m, i, m->l0[i]);
    a->lmt[i] = b->lmt[i] = lmt_mid[i];
    vm_equilibrate(m, a, i);
    vm_equilibrate(m, b, i);
  }
  unsigned char* sa = malloc(1 << 16);
  unsigned char* sb = malloc(1 << 16);
  for (long k = 0; k < 1200; k++) {
    // b cycles through every available path, a new one each 100 steps
    int path = (int)(k / 100) % vm_path_count();
    if (vm_path_available(path)) assert_int_equal(vm_data_set_path(m, b, path), 0);
    drive(m, a, k, lmt_mid);
    drive(m, b, k, lmt_mid);
    size_t na = state_bytes(m, a, vm_step(m, a, 1e-3), sa);
    size_t nb = state_bytes(m, b, vm_step(m, b, 1e-3), sb);
    assert_int_equal(na, nb);
    if (memcmp(sa, sb, na)) fail_msg("step %ld on path %s differs", k, vm_path_name(path));
  }
  free(sa);
  free(sb);
  vm_data_free(a);
  vm_data_free(b);
  vm_model_free(m);
}

// the lookup functions and the refusal of unknown or unavailable paths
static void path_table_is_consistent(void** state) {
  (void)state;
  assert_string_equal(vm_path_name(0), "scalar");
  assert_int_equal(vm_path_available(0), 1);
  assert_null(vm_path_name(vm_path_count()));
  assert_int_equal(vm_path_find("no-such-path"), -1);
  vm_model* m = mixed_model();
  vm_data* d = vm_data_new(m);
  int before = vm_data_path(d);
  assert_int_equal(vm_data_set_path(m, d, vm_path_count()), -1);
  assert_int_equal(vm_data_path(d), before);
  assert_true(vm_path_available(vm_path_default(m->nmuscle)));
  assert_int_equal(vm_path_default(1), 0);  // one muscle: the scalar step
  // eight lanes from 8 muscles on; fewer (the arm's 6) on four, where the CPU has both
  int a512 = vm_path_find("avx512"), a2 = vm_path_find("avx2");
  if (a512 >= 0 && vm_path_available(a512) && a2 >= 0 && vm_path_available(a2)) {
    assert_int_equal(vm_path_default(6), a2);
    assert_int_equal(vm_path_default(7), a2);
    assert_int_equal(vm_path_default(8), a512);
    assert_int_equal(vm_path_default(31), a512);
  }
  vm_data_free(d);
  vm_model_free(m);
}

// through the command: sinew run and sinew replay with SINEW_VM_PATH set to each available
// path (the muscle core's and the spindles') write the same bytes as with the scalar steps
static void command_outputs_equal_on_every_path(void** state) {
  (void)state;
  assert_int_equal(scratch_dir_make("paths"), 0);
  static const char* const jobs[][2] = {
      {"arm", "run limbs/planar_arm.xml --excitation limbs/planar_arm_excitation.csv --duration 2 --out %s/%s-arm"},
      {"cat", "run limbs/cat_hindlimb.xml --excitation limbs/cat_walk_excitation.csv --duration 0.5 --out %s/%s-cat"},
      {"walk", "replay limbs/cat_hindlimb.xml --kinematics limbs/cat_walk_kinematics.csv --excitation "
               "limbs/cat_walk_excitation.csv --out %s/%s-walk"}};
  static const char* const files[] = {"kinematics.csv", "muscles.csv", "afferents.csv"};
  char args[1024], ref[1024], got[1024];
  int compared = 0;
  for (int k = 0; k < vm_path_count(); k++) {
    if (!vm_path_available(k)) continue;
    setenv("SINEW_VM_PATH", vm_path_name(k), 1);
    for (size_t j = 0; j < sizeof jobs / sizeof jobs[0]; j++) {
      snprintf(args, sizeof args, jobs[j][1], scratch_dir, vm_path_name(k));
      if (run_sinew(args)) fail_msg("sinew %s failed on path %s", args, vm_path_name(k));
      if (k == 0) continue;
      for (size_t f = 0; f < sizeof files / sizeof files[0]; f++) {
        snprintf(ref, sizeof ref, "%s/scalar-%s/%s", scratch_dir, jobs[j][0], files[f]);
        snprintf(got, sizeof got, "%s/%s-%s/%s", scratch_dir, vm_path_name(k), jobs[j][0], files[f]);
        if (!file_exists(ref)) continue;  // replay writes no kinematics
        size_t nr, ng;
        char* a = slurp(ref, &nr);
        char* b = slurp(got, &ng);
        assert_non_null(a);
        assert_non_null(b);
        if (nr != ng || memcmp(a, b, nr)) fail_msg("%s differs from %s", got, ref);
        free(a);
        free(b);
        compared++;
      }
    }
  }
  unsetenv("SINEW_VM_PATH");
  // an unknown path is refused, naming the variable
  setenv("SINEW_VM_PATH", "no-such-path", 1);
  snprintf(args, sizeof args, "run limbs/planar_arm.xml --duration 0.01 --out %s/refused", scratch_dir);
  assert_int_equal(run_sinew(args), 2);
  assert_stderr_has("SINEW_VM_PATH");
  unsetenv("SINEW_VM_PATH");
  print_message("compared %d output files of the lane paths with the scalar step's\n", compared);
  scratch_dir_remove();
}

// A non-finite stimulus rate leaves a NaN firing rate in the state (no step fails on it):
// every path, the scalar step's odd last unit included, must take it as no activation.
// (Before, the scalar step's units went two at a time, NaN -> Af = 0, but a model's odd last
// unit went alone, NaN -> Af = 1: found by review.)
static void nan_firing_rate_is_no_activation_on_every_path(void** state) {
  (void)state;
  vm_fibre_type types[1] = {vm_fibre_type_set_a(0)};
  vm_passive p = vm_passive_default();
  vm_muscle_spec specs[2];
  for (int i = 0; i < 2; i++) {
    vm_muscle_spec s = {0};
    s.mass = 0.05;
    s.l0 = 0.08;
    s.l0t = 0.12;
    s.lmt_max = 0.26;
    s.ur = 0.6;
    s.recruitment = VM_RECRUIT_FES;
    s.ngroup = 1;
    s.group[0] = (vm_group_spec){0, 1.0, i == 0 ? 2 : 3, -1};  // 5 units: the last one alone
    specs[i] = s;
  }
  vm_model* m = vm_model_new(types, 1, &p, specs, 2, NULL);
  assert_non_null(m);
  double ref_force = NAN, ref_af = NAN;
  for (int k = 0; k < vm_path_count(); k++) {
    if (!vm_path_available(k)) continue;
    vm_data* d = vm_data_new(m);
    assert_int_equal(vm_data_set_path(m, d, k), 0);
    for (int i = 0; i < 2; i++) {
      d->lmt[i] = vm_passive_lmt(m, i, m->l0[i]);
      vm_equilibrate(m, d, i);
      d->drive[i] = VM_DRIVE_FES;
      d->excitation[i] = 1.0;
      d->fes_rate[i] = 30.0;
    }
    for (int s = 0; s < 200; s++) {
      d->fes_rate[1] = s == 100 ? NAN : 30.0;
      assert_int_equal(vm_step(m, d, 1e-3), 0);
    }
    assert_true(isnan(d->f_eff[4]));
    assert_true(d->af[4] == 0.0);
    if (k == 0) {
      ref_force = d->force[1];
      ref_af = d->af[3];
    } else if (memcmp(&ref_force, &d->force[1], sizeof ref_force) || memcmp(&ref_af, &d->af[3], sizeof ref_af)) {
      fail_msg("path %s: force %.17g af %.17g, scalar %.17g %.17g", vm_path_name(k), d->force[1], d->af[3], ref_force,
               ref_af);
    }
    vm_data_free(d);
  }
  vm_model_free(m);
}

// a step that is not a positive finite number is refused on every path, changing nothing
static void bad_step_is_refused_on_every_path(void** state) {
  (void)state;
  vm_model* m = mixed_model();
  for (int k = 0; k < vm_path_count(); k++) {
    if (!vm_path_available(k)) continue;
    vm_data* d = vm_data_new(m);
    assert_int_equal(vm_data_set_path(m, d, k), 0);
    double lce0 = d->lce[0];
    const double bad[] = {0.0, -1e-3, NAN, INFINITY};
    for (size_t j = 0; j < sizeof bad / sizeof bad[0]; j++) assert_int_equal(vm_step(m, d, bad[j]), -1);
    assert_true(d->lce[0] == lce0);
    assert_int_equal(vm_step(m, d, 1e-3), 0);
    vm_data_free(d);
  }
  vm_model_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(path_table_is_consistent),
      cmocka_unit_test(paths_match_scalar_step_by_step),
      cmocka_unit_test(contiguous_unit_blocks_match_scalar_step_by_step),
      cmocka_unit_test(tails_match_scalar_step_by_step),
      cmocka_unit_test(switching_paths_mid_run_changes_nothing),
      cmocka_unit_test(command_outputs_equal_on_every_path),
      cmocka_unit_test(nan_firing_rate_is_no_activation_on_every_path),
      cmocka_unit_test(bad_step_is_refused_on_every_path),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
