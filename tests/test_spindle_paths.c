// test_spindle_paths.c - every available implementation of the spindle step (spindle_step
// one by one, and the lane steps across spindles per instruction set, src/vm/spindle_lanes.h)
// gives the same bits: each is forced on the same runs and its states and outputs compared
// byte for byte with the scalar step's, step by step, directly, through vm_afferents and
// through the command (SINEW_VM_PATH).
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "spindle.h"
#include "test_support.h"

enum { NMAX = 17, STEPS = 4000 };

// L with L - L0SR == L0PR exactly: at x = L0PR and no drive a fibre's force is exactly 0, so
// the step leaves it to the general solve (A = 0) while its block's others move
static double balanced_length(const spindle_params* p) {
  double L = p->l0_sr + p->l0_pr;
  for (int k = 0; k < 64 && L - p->l0_sr != p->l0_pr; k++) L = nextafter(L, L - p->l0_sr < p->l0_pr ? 2.0 : 0.0);
  if (L - p->l0_sr != p->l0_pr) fail_msg("no balanced length");
  return L;
}

// Spindle i's length [L0], drives [pps] and the step size at step k. Each spindle cycles
// through rest, stretch and release ramps of its own speed (up to 2 L0/s), holds and a
// sinusoid; one goes short enough for the lever floor, one stays balanced; the drives go
// from none to high and switch mid-run; the step size changes (the decays' renewal), and one
// step has dt = 0 (every lane in the general solve).
static void inputs(const spindle_params* p, int i, long k, double* L, double* gd, double* gs, double* dt) {
  const double t = 1e-3 * (double)k, w = 2.0 * 3.14159265358979323846;
  double base = 0.95 + 0.01 * (i % 5), speed = 0.1 + 0.12 * i, ph = (double)((k + 37 * i) % 600);
  if (ph < 100) *L = base;                                        // rest
  else if (ph < 200) *L = base + speed * 1e-3 * (ph - 100);       // stretch
  else if (ph < 300) *L = base + speed * 0.1;                     // hold
  else if (ph < 400) *L = base + speed * 1e-3 * (400 - ph);       // release
  else if (ph < 450) *L = base;                                   // rest
  else *L = base + 0.04 * sin(w * (1.0 + 0.3 * i) * t);          // sinusoid
  if (i == 4) *L = 0.7 - 0.25 * (0.5 - 0.5 * cos(w * 0.5 * t));   // down to 0.45 L0: the lever floor
  if (i == 6) *L = balanced_length(p);                            // exactly balanced, no drive
  static const double levels[] = {0.0, 30.0, 70.0, 200.0, 1000.0};
  int sw = (int)((k + 250 * i) / 700);
  *gd = levels[(i + sw) % 5];
  *gs = levels[(2 * i + 3 * sw) % 5];
  if (i % 4 == 0 && sw % 2) *gd = 0.0, *gs = 0.0;
  if (i == 6) *gd = 0.0, *gs = 0.0;
  *dt = k >= 1000 && k < 1100 ? 5e-4 : k >= 1600 && k < 1650 ? 2e-3 : 1e-3;
  if (k == 1500) *dt = 0.0;
}

// the start: equilibrium at the first step's length and drive; spindle 6 exactly balanced
static void start(const spindle_params* p, int n, spindle_state* s) {
  for (int i = 0; i < n; i++) {
    double L, gd, gs, dt;
    spindle_out o;
    inputs(p, i, 0, &L, &gd, &gs, &dt);
    spindle_equilibrium(p, L, gd, gs, &s[i], &o);
    if (i == 6)
      for (int f = 0; f < SPINDLE_NFIBRE; f++) s[i].x[f] = p->l0_pr, s[i].v[f] = 0.0, s[i].z[f] = 0.0;
  }
}

static void fail_at(const char* what, const char* path, int n, long k, const void* a, const void* b, size_t size,
                    size_t each) {
  size_t at = 0;
  while (at < size && ((const unsigned char*)a)[at] == ((const unsigned char*)b)[at]) at++;
  fail_msg("%s: path %s, %d spindles, step %ld: spindle %zu differs at byte %zu", what, path, n, k, at / each,
           at % each);
}

// n spindles by path k and by the scalar step side by side, compared after every step
static void run_pair(const spindle_params* p, int path, int n, long steps) {
  spindle_state s0[NMAX], s1[NMAX];
  spindle_out o0[NMAX], o1[NMAX];
  double L[NMAX], gd[NMAX], gs[NMAX], dt = 1e-3;
  start(p, n, s0);
  memcpy(s1, s0, sizeof s0);
  for (long k = 0; k < steps; k++) {
    for (int i = 0; i < n; i++) inputs(p, i, k, &L[i], &gd[i], &gs[i], &dt);
    if (k == 2222 && n > 3) {  // one spindle set between steps: decay_dt = 0, renewed in one lane
      spindle_out o;
      spindle_equilibrium(p, L[3], gd[3], gs[3], &s0[3], &o);
      spindle_equilibrium(p, L[3], gd[3], gs[3], &s1[3], &o);
    }
    memset(o0, 0xa5, sizeof o0);
    memset(o1, 0x5a, sizeof o1);  // every byte written, or the comparison fails
    for (int i = 0; i < n; i++) spindle_step(p, &s0[i], L[i], gd[i], gs[i], dt, &o0[i]);
    assert_int_equal(spindle_step_path(p, path, n, s1, L, gd, gs, dt, o1), 0);
    if (memcmp(s0, s1, (size_t)n * sizeof s0[0]))
      fail_at("state", vm_path_name(path), n, k, s0, s1, (size_t)n * sizeof s0[0], sizeof s0[0]);
    if (memcmp(o0, o1, (size_t)n * sizeof o0[0]))
      fail_at("output", vm_path_name(path), n, k, o0, o1, (size_t)n * sizeof o0[0], sizeof o0[0]);
  }
}

static int paths_tried;

// the spindles alone: every path, spindle counts that leave padding lanes for every width
static void paths_match_scalar_step_by_step(void** state) {
  (void)state;
  const spindle_params p = spindle_params_default();
  static const int counts[] = {1, 2, 3, 5, 8, 13, 17};
  for (int k = 0; k < vm_path_count(); k++) {
    if (!vm_path_available(k)) continue;
    for (size_t c = 0; c < sizeof counts / sizeof counts[0]; c++) run_pair(&p, k, counts[c], STEPS);
    paths_tried++;
  }
  print_message("%d paths held to the scalar step's bytes\n", paths_tried);
}

// the spindle's numbers themselves: an FNV-1a hash of every state and output byte of 17
// spindles over STEPS scalar steps (the paths give the same bytes), golden, so that a change
// fails until SPINDLE_HASH is updated on purpose; and the paths tried are this CPU's
#define SPINDLE_HASH 0x4580a3c07d6d9e93ull
static void golden_hash_and_paths(void** state) {
  (void)state;
  const spindle_params p = spindle_params_default();
  enum { N = 17 };
  spindle_state s[NMAX];
  spindle_out o[NMAX];
  double L[NMAX], gd[NMAX], gs[NMAX], dt = 1e-3;
  start(&p, N, s);
  uint64_t h = 14695981039346656037ull;
  for (long k = 0; k < STEPS; k++) {
    for (int i = 0; i < N; i++) inputs(&p, i, k, &L[i], &gd[i], &gs[i], &dt);
    memset(o, 0, sizeof o);
    for (int i = 0; i < N; i++) spindle_step(&p, &s[i], L[i], gd[i], gs[i], dt, &o[i]);
    const unsigned char* b = (const unsigned char*)s;
    for (size_t j = 0; j < N * sizeof s[0]; j++) h = (h ^ b[j]) * 1099511628211ull;
    b = (const unsigned char*)o;
    for (size_t j = 0; j < N * sizeof o[0]; j++) h = (h ^ b[j]) * 1099511628211ull;
  }
  print_message("# 17 spindles over %d steps: hash %016llx\n", STEPS, (unsigned long long)h);
  if (h != SPINDLE_HASH)
    fail_msg("spindle hash %016llx, golden %016llx (the spindle's numbers changed: update SPINDLE_HASH on purpose)",
             (unsigned long long)h, (unsigned long long)SPINDLE_HASH);
  int want = 1;  // scalar
#if defined(SINEW_VM_LANES)  // the build's (tests/CMakeLists.txt), as the library's
  want += vm_path_find("sse2") >= 0;
#endif
#if defined(SINEW_VM_X86_PATHS)
  if (__builtin_cpu_supports("avx2")) want += 3;  // avx2, avx2x8, avx2x2
  if (__builtin_cpu_supports("avx512f")) want += 1;
#endif
  int avail = 0;
  for (int k = 0; k < vm_path_count(); k++) avail += vm_path_available(k) != 0;
  assert_int_equal(avail, want);
}

// parameters off Table 1: a != 0.3 (the general solve in every lane) and p != 2 (Eq. 1 by pow)
static void other_parameters_match_too(void** state) {
  (void)state;
  spindle_params p = spindle_params_default();
  p.a = 0.35;
  p.p = 2.2;
  for (int k = 0; k < vm_path_count(); k++)
    if (vm_path_available(k)) run_pair(&p, k, 13, 1700);
}

static void unavailable_path_is_refused(void** state) {
  (void)state;
  const spindle_params p = spindle_params_default();
  spindle_state s[1];
  start(&p, 1, s);
  double L = 1.0, g = 0.0;
  assert_int_equal(spindle_step_path(&p, vm_path_count(), 1, s, &L, &g, &g, 1e-3, NULL), -1);
  assert_int_equal(spindle_step_path(&p, -1, 1, s, &L, &g, &g, 1e-3, NULL), -1);
  assert_int_equal(spindle_step_path(&p, 0, 1, s, &L, &g, &g, 1e-3, NULL), 0);  // out may be NULL
}

// ---------------------------------------------------------------------------
// through vm_afferents: a model's muscles with lengths and drives from inputs()

enum { NMUSCLE = 13 };

static vm_model* model(void) {
  vm_fibre_type types[2] = {vm_fibre_type_set_a(0), vm_fibre_type_set_a(1)};
  vm_passive pas = vm_passive_default();
  vm_muscle_spec specs[NMUSCLE];
  for (int i = 0; i < NMUSCLE; i++) {
    vm_muscle_spec s = varied_muscle(i);
    s.ngroup = 1 + i % 2;
    for (int g = 0; g < s.ngroup; g++) s.group[g] = (vm_group_spec){(g + i) % 2, 1.0 / s.ngroup, 0, -1};
    specs[i] = s;
  }
  vm_error err;
  vm_model* m = vm_model_new(types, 2, &pas, specs, NMUSCLE, &err);
  if (!m) fail_msg("model: %s", err.msg);
  return m;
}

// the muscles' state at step k: the core stepped for real (forces, Af for the energetics),
// then each fascicle put at inputs()'s length; the drives likewise
static void drive(const vm_model* m, vm_data* d, vm_afferents* const* a, int na, long k, double* dt) {
  const spindle_params p = spindle_params_default();
  for (int i = 0; i < m->nmuscle; i++) {
    d->lce[i] = m->l0[i];
    d->excitation[i] = 0.5 - 0.5 * cos(0.01 * (double)k + i);
    d->excitation_rate[i] = 0.0;
  }
  assert_int_equal(vm_step(m, d, 1e-3), 0);
  for (int i = 0; i < m->nmuscle; i++) {
    double L, gd, gs;
    inputs(&p, i, k, &L, &gd, &gs, dt);
    d->lce[i] = L * m->l0[i];
    for (int j = 0; j < na; j++) a[j]->gamma_dynamic[i] = gd, a[j]->gamma_static[i] = gs;
  }
}

static void afferents_match_scalar_step_by_step(void** state) {
  (void)state;
  vm_model* m = model();
  vm_data* d = vm_data_new(m);
  assert_non_null(d);
  for (int i = 0; i < m->nmuscle; i++) {
    d->lmt[i] = vm_passive_lmt(m, i, m->l0[i]);
    assert_int_equal(vm_equilibrate(m, d, i), 0);
  }
  vm_afferents* a[8];
  int na = 0, path_of[8];
  for (int k = 0; k < vm_path_count() && na < 8; k++) {
    if (!vm_path_available(k)) continue;
    a[na] = vm_afferents_new(m);
    assert_non_null(a[na]);
    assert_int_equal(vm_afferents_set_path(a[na], k), 0);
    assert_int_equal(a[na]->path, k);
    path_of[na++] = k;
  }
  assert_int_equal(path_of[0], 0);
  double dt = 1e-3;
  drive(m, d, a, na, 0, &dt);
  for (int j = 0; j < na; j++) vm_afferents_init(a[j], m, d);
  size_t size = vm_afferents_state_size(a[0]);
  unsigned char* ref = malloc(size);
  unsigned char* got = malloc(size);
  assert_non_null(ref);
  assert_non_null(got);
  // some spindles and organs only, out of order, as the reflex loops ask for them
  static const int some_s[] = {12, 0, 5, 7, 3}, some_o[] = {1, 12};
  for (long k = 1; k < STEPS; k++) {
    drive(m, d, a, na, k, &dt);
    for (int j = 0; j < na; j++) {
      if (k >= 3000 && k < 3300) vm_afferents_step_some(a[j], m, d, dt, some_s, 5, some_o, 2);
      else vm_afferents_step(a[j], m, d, dt);
    }
    vm_afferents_save(a[0], ref);
    for (int j = 1; j < na; j++) {
      vm_afferents_save(a[j], got);
      if (memcmp(ref, got, size)) {
        size_t at = 0;
        while (ref[at] == got[at]) at++;
        fail_msg("afferents on path %s differ at step %ld, byte %zu", vm_path_name(path_of[j]), k, at);
      }
    }
    // a path switched mid-run takes over the state as it is
    if (k == 2500 && na > 1) assert_int_equal(vm_afferents_set_path(a[na - 1], path_of[1]), 0);
    if (k == 2800 && na > 1) assert_int_equal(vm_afferents_set_path(a[na - 1], path_of[na - 1]), 0);
  }
  int before = a[0]->path;
  assert_int_equal(vm_afferents_set_path(a[0], vm_path_count()), -1);
  assert_int_equal(a[0]->path, before);
  free(ref);
  free(got);
  for (int j = 0; j < na; j++) vm_afferents_free(a[j]);
  vm_data_free(d);
  vm_model_free(m);
}

// the path at creation follows the muscle core's choice, and SINEW_VM_PATH
static void afferents_path_is_chosen_as_the_core_chooses(void** state) {
  (void)state;
  vm_model* m = model();
  unsetenv("SINEW_VM_PATH");
  vm_afferents* a = vm_afferents_new(m);
  vm_data* d = vm_data_new(m);
  assert_int_equal(a->path, vm_path_default(NMUSCLE));
  assert_int_equal(a->path, vm_data_path(d));
  vm_afferents_free(a);
  vm_data_free(d);
  setenv("SINEW_VM_PATH", "scalar", 1);
  a = vm_afferents_new(m);
  assert_int_equal(a->path, 0);
  vm_afferents_free(a);
  setenv("SINEW_VM_PATH", "no-such-path", 1);
  a = vm_afferents_new(m);
  assert_int_equal(a->path, vm_path_default(NMUSCLE));
  vm_afferents_free(a);
  unsetenv("SINEW_VM_PATH");
  vm_model_free(m);
}

// (through the command, every path's afferents.csv of the cat run and the walk replay is
// compared with the scalar path's by test_vm_paths: SINEW_VM_PATH sets both paths)

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(paths_match_scalar_step_by_step), cmocka_unit_test(golden_hash_and_paths),
      cmocka_unit_test(other_parameters_match_too),
      cmocka_unit_test(unavailable_path_is_refused),
      cmocka_unit_test(afferents_match_scalar_step_by_step),
      cmocka_unit_test(afferents_path_is_chosen_as_the_core_chooses),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
