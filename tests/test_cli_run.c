// test_cli_run.c - the `sinew run` and `sinew moment-arms` contracts: files, columns, rows,
// determinism, exit codes, and no outputs left behind by a failed run.
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "test_support.h"

// the quick start's files and their FNV-1a hashes (quick_start_golden_hashes)
#define QUICK_START_HASHES                                                                        \
  {"kinematics.csv", 0xb770dd6822343d47ull}, {"muscles.csv", 0x53ab1e5f05d4c8b7ull},             \
      {"afferents.csv", 0xfa746a9336a534d0ull}, {"kinematics.sto", 0xe8eedd7ee6d0377eull}, \
      {"muscles.sto", 0xaf0ff8998225b3c3ull}

static int setup(void** state) {
  (void)state;
  return scratch_dir_make("run");
}

static int teardown(void** state) {
  (void)state;
  return scratch_dir_remove();
}





static void assert_file_has(const char* path, const char* sub) {
  char* s = slurp(path, NULL);
  if (!s) fail_msg("no file %s", path);
  if (!strstr(s, sub)) fail_msg("%s lacks '%s': %.300s", path, sub, s);
  free(s);
}

static void outputs_and_columns(void** state) {
  (void)state;
  char args[1024], p[256];
  snprintf(args, sizeof args, "run limbs/planar_arm.xml --duration 0.5 --out-dt 0.01 --excitation limbs/planar_arm_excitation.csv --out %s/a", scratch_dir);
  assert_int_equal(run_sinew(args), 0);
  csv_table t;
  diag err;
  snprintf(p, sizeof p, "%s/a/kinematics.csv", scratch_dir);
  assert_int_equal(csv_load(p, &t, &err), 0);
  assert_int_equal(t.nrow, 51);
  static const char* const kin[] = {"t", "r_shoulder_elev.q", "r_shoulder_elev.qd", "r_elbow_flex.q", "r_elbow_flex.qd"};
  assert_int_equal(t.ncol, 5);
  for (int k = 0; k < 5; k++) assert_string_equal(t.name[k], kin[k]);
  assert_near(csv_at(&t, 0, 3), 90.0 * 3.14159265358979 / 180.0, 1e-9);  // the model's init
  csv_free(&t);
  snprintf(p, sizeof p, "%s/a/muscles.csv", scratch_dir);
  assert_int_equal(csv_load(p, &t, &err), 0);
  assert_int_equal(t.nrow, 51);
  static const char* const fields[] = {"excitation", "lmt", "vmt", "lce", "vce", "ace", "lce_norm", "vce_norm", "force", "force_norm"};
  for (int f = 0; f < 10; f++) {
    char name[64];
    snprintf(name, sizeof name, "BIClong.%s", fields[f]);
    assert_true(csv_col(&t, name) >= 0);
  }
  // excitation column = the file's, interpolated: BIClong 0.9 * (0.2 - 0.1) / 0.2 at t = 0.2
  assert_near(csv_at(&t, 20, csv_col(&t, "BIClong.excitation")), 0.45, 1e-9);
  assert_near(csv_at(&t, 20, csv_col(&t, "TRIlong.excitation")), 0.0, 0.0);
  csv_free(&t);
  // OpenSim storage files
  snprintf(p, sizeof p, "%s/a/kinematics.sto", scratch_dir);
  assert_file_has(p, "version=1\nnRows=51\nnColumns=5\ninDegrees=no\nendheader\ntime\tr_shoulder_elev.q\t");
  snprintf(p, sizeof p, "%s/a/muscles.sto", scratch_dir);
  assert_file_has(p, "nRows=51\n");
  snprintf(p, sizeof p, "%s/stderr", scratch_dir);
  assert_file_has(p, "sinew run: planar_arm: 0.5 s simulated");
}

static void deterministic(void** state) {
  (void)state;
  char args[1024], a[256], b[256];
  for (int k = 0; k < 2; k++) {
    snprintf(args, sizeof args, "run limbs/cat_hindlimb.xml --duration 0.3 --out %s/det%d", scratch_dir, k);
    assert_int_equal(run_sinew(args), 0);
  }
  static const char* const files[] = {"kinematics.csv", "muscles.csv", "kinematics.sto", "muscles.sto"};
  for (int f = 0; f < 4; f++) {
    snprintf(a, sizeof a, "%s/det0/%s", scratch_dir, files[f]);
    snprintf(b, sizeof b, "%s/det1/%s", scratch_dir, files[f]);
    size_t na, nb;
    char *sa = slurp(a, &na), *sb = slurp(b, &nb);
    assert_non_null(sa);
    assert_int_equal(na, nb);
    assert_memory_equal(sa, sb, na);
    free(sa);
    free(sb);
  }
}

static void no_outputs(const char* sub) {
  const char* files[] = {"kinematics.csv", "muscles.csv", "kinematics.sto", "muscles.sto"};
  for (int f = 0; f < 4; f++) {
    char p[256];
    snprintf(p, sizeof p, "%s/%s/%s", scratch_dir, sub, files[f]);
    assert_false(file_exists(p));
    strcat(p, ".tmp");
    assert_false(file_exists(p));
  }
}

static void bad_input_exits_2(void** state) {
  (void)state;
  char args[1024], err[256];
  snprintf(err, sizeof err, "%s/stderr", scratch_dir);
  static const struct { const char* limb; const char* extra; const char* msg; } cases[] = {
      {"tests/data/bad_limb_body.xml", "", "bad_limb_body.xml:20: muscle 'flexor': <point> field 'body': no body named 'r_radius'"},
      {"tests/data/bad_limb_range.xml", "", "bad_limb_range.xml:8: joint 'r_shoulder_elev': field 'range'"},
      {"tests/data/bad_limb_mass0.xml", "", "bad_limb_mass0.xml:10: body 'r_ulna_radius_hand': field 'mass'"},
      {"tests/data/bad_limb_massneg.xml", "", "bad_limb_massneg.xml:7: body 'r_humerus': field 'mass'"},
      {"limbs/planar_arm.xml", "--excitation tests/data/bad_exc_name.csv", "bad_exc_name.csv:1: column 'nosuch'"},
      {"limbs/planar_arm.xml", "--excitation tests/data/bad_exc_range.csv", "bad_exc_range.csv:3: column 'BIClong': 1.5 is outside [0, 1]"},
      {"limbs/planar_arm.xml", "--init r_elbow_flex=150", "r_elbow_flex = 150 deg is outside the joint's range"},
      {"limbs/planar_arm.xml", "--init elbow=10", "has no joint 'elbow'"},
  };
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
    snprintf(args, sizeof args, "run %s %s --duration 0.1 --out %s/bad", cases[k].limb, cases[k].extra, scratch_dir);
    assert_int_equal(run_sinew(args), 2);
    assert_file_has(err, cases[k].msg);
    no_outputs("bad");
  }
  assert_int_equal(run_sinew("moment-arms limbs/planar_arm.xml --joint nosuch"), 2);
  assert_int_equal(run_sinew("moment-arms limbs/planar_arm.xml --joint r_elbow_flex --set r_shoulder_elev=100"), 2);
}

static void blow_up_exits_1(void** state) {
  (void)state;
  char args[1024], err[256];
  snprintf(err, sizeof err, "%s/stderr", scratch_dir);
  snprintf(args, sizeof args, "run tests/data/runaway.xml --excitation tests/data/runaway_exc.csv --out %s/boom", scratch_dir);
  assert_int_equal(run_sinew(args), 1);
  assert_file_has(err, "t=");
  char* s = slurp(err, NULL);
  assert_true(strstr(s, "muscle 'puller'") || strstr(s, "body 'lever'"));
  free(s);
  no_outputs("boom");
}

static void moment_arms_contract(void** state) {
  (void)state;
  char p[256];
  assert_int_equal(run_sinew("moment-arms limbs/planar_arm.xml --joint r_elbow_flex --from 0 --to 130 --step 10"), 0);
  snprintf(p, sizeof p, "%s/stdout", scratch_dir);
  csv_table t;
  diag err;
  assert_int_equal(csv_load(p, &t, &err), 0);
  assert_int_equal(t.nrow, 14);
  assert_string_equal(t.name[0], "angle_deg");
  assert_string_equal(t.name[1], "TRIlong.lmt");
  assert_string_equal(t.name[2], "TRIlong.r");
  assert_int_equal(t.ncol, 1 + 2 * 6);
  assert_near(csv_at(&t, 9, 0), 90.0, 0.0);
  assert_near(csv_at(&t, 9, csv_col(&t, "BRA.r")), 0.0229, 0.0002);  // D.1: 2.29 cm at 90 deg
  csv_free(&t);
  // the shoulder: only the muscles that span it (TRIlong, BIClong, BICshort); the range
  // defaults to the joint's
  assert_int_equal(run_sinew("moment-arms limbs/planar_arm.xml --joint r_shoulder_elev --set r_elbow_flex=90"), 0);
  assert_int_equal(csv_load(p, &t, &err), 0);
  assert_int_equal(t.ncol, 1 + 2 * 3);
  assert_near(csv_at(&t, 0, 0), -67.5, 1e-9);
  assert_near(csv_at(&t, t.nrow - 1, 0), 89.5, 1e-9);
  csv_free(&t);
}

// the quick start's files, byte for byte: a golden FNV-1a hash of each (Box2D's
// EXPECTED_HASH idea), so that any change to the numbers or their text fails here until the
// hashes are updated on purpose
static void quick_start_golden_hashes(void** state) {
  (void)state;
  char args[512], p[256];
  snprintf(args, sizeof args, "run limbs/planar_arm.xml --excitation limbs/planar_arm_excitation.csv --out %s/qs",
           scratch_dir);
  assert_int_equal(run_sinew(args), 0);
  static const struct {
    const char* file;
    uint64_t hash;
  } golden[] = {QUICK_START_HASHES};
  for (size_t k = 0; k < sizeof golden / sizeof golden[0]; k++) {
    snprintf(p, sizeof p, "%s/qs/%s", scratch_dir, golden[k].file);
    size_t n;
    unsigned char* bytes = (unsigned char*)slurp(p, &n);
    assert_non_null(bytes);
    uint64_t h = 14695981039346656037ull;
    for (size_t i = 0; i < n; i++) h = (h ^ bytes[i]) * 1099511628211ull;
    free(bytes);
    print_message("# %s: %zu bytes, hash %016llx\n", golden[k].file, n, (unsigned long long)h);
    if (h != golden[k].hash)
      fail_msg("%s: hash %016llx, golden %016llx (the quick start's output changed: update QUICK_START_HASHES on "
               "purpose)",
               golden[k].file, (unsigned long long)h, (unsigned long long)golden[k].hash);
  }
}

// issue 19: --init takes an explicit unit; a bare number is degrees
static void init_units(void** state) {
  (void)state;
  const char* forms[3] = {"90", "90deg", "1.5707963267948966rad"};
  char args[512], p[256];
  char* first = NULL;
  for (int k = 0; k < 3; k++) {
    snprintf(args, sizeof args, "run limbs/planar_arm.xml --init r_elbow_flex=%s --duration 0.01 --out %s/iu%d", forms[k],
             scratch_dir, k);
    assert_int_equal(run_sinew(args), 0);
    snprintf(p, sizeof p, "%s/iu%d/kinematics.csv", scratch_dir, k);
    char* text = slurp(p, NULL);
    assert_non_null(text);
    if (!first) first = text;
    else {
      assert_string_equal(text, first);
      free(text);
    }
  }
  free(first);
  snprintf(args, sizeof args, "run limbs/planar_arm.xml --init r_elbow_flex=90x --duration 0.01 --out %s/bad", scratch_dir);
  assert_int_equal(run_sinew(args), 2);
  assert_stderr_has("'90x' is not a finite angle");
  snprintf(args, sizeof args, "run limbs/planar_arm.xml --init r_elbow_flex=3rad --duration 0.01 --out %s/bad", scratch_dir);
  assert_int_equal(run_sinew(args), 2);
  assert_stderr_has("[0, 2.2689280275926285] rad");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(init_units),      cmocka_unit_test(quick_start_golden_hashes),
      cmocka_unit_test(outputs_and_columns), cmocka_unit_test(deterministic),
      cmocka_unit_test(bad_input_exits_2),   cmocka_unit_test(blow_up_exits_1),
      cmocka_unit_test(moment_arms_contract),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
