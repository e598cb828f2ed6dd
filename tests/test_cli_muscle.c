// test_cli_muscle.c - the `sinew muscle` contract: columns, rows, exit codes, atomic outputs.
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "test_support.h"

static int setup(void** state) {
  (void)state;
  return scratch_dir_make("cli");
}

static int teardown(void** state) {
  (void)state;
  return scratch_dir_remove();
}



// run `sinew <args>` with stderr to scratch_dir/stderr; return the exit status



static void columns_and_rows(void** state) {
  (void)state;
  char args[1024], out[128];
  snprintf(out, sizeof out, "%s/out.csv", scratch_dir);
  write_text("/tmp/sinew-cli-drive.csv", "t,u,lmt\n0,0.5,0.2930437\n0.25,1,0.2930437\n0.5,0,0.2930437\n");
  snprintf(args, sizeof args, "muscle %s/muscles/vm4_example.xml --drive /tmp/sinew-cli-drive.csv --dt 0.0005 --out-dt 0.01 --out %s",
           SINEW_ROOT, out);
  assert_int_equal(run_sinew(args), 0);
  csv_table t;
  diag err;
  assert_int_equal(csv_load(out, &t, &err), 0);
  // one row per --out-dt from the first drive time: floor(0.5 / 0.01) + 1
  assert_int_equal(t.nrow, 51);
  static const char* const want[] = {"t", "lmt", "lce", "vce", "ace", "lce_norm", "vce_norm", "force", "force_norm",
                                     "slow.fenv", "slow.feff", "slow.af", "slow.y", "fast.fenv", "fast.feff", "fast.af", "fast.s"};
  for (int k = 0; k < 17; k++) assert_string_equal(t.name[k], want[k]);
  assert_near(csv_at(&t, 0, 0), 0.0, 0.0);
  assert_near(csv_at(&t, 50, 0), 0.5, 1e-12);
  // SI and normalised columns agree: lce_norm = lce / L0, force_norm = force / F0
  assert_near(csv_at(&t, 30, 5), csv_at(&t, 30, 2) / 0.068, 1e-9);
  assert_near(csv_at(&t, 30, 8), csv_at(&t, 30, 7) / 661.7647059, 1e-8);
  csv_free(&t);
  assert_false(file_exists("/tmp/sinew-cli-drive.csv.tmp"));
  // stdout when --out is absent
  snprintf(args, sizeof args, "muscle %s/muscles/vm4_example.xml --drive /tmp/sinew-cli-drive.csv --out-dt 0.1", SINEW_ROOT);
  assert_int_equal(run_sinew(args), 0);
  char path[128];
  snprintf(path, sizeof path, "%s/stdout", scratch_dir);
  char* s = slurp(path, NULL);
  assert_non_null(s);
  assert_true(strncmp(s, "t,lmt,lce,vce,ace,lce_norm,vce_norm,force,force_norm,", 53) == 0);
  int lines = 0;
  for (char* c = s; *c; c++) lines += *c == '\n';
  assert_int_equal(lines, 1 + 6);
  free(s);
  remove("/tmp/sinew-cli-drive.csv");
}

static void deterministic(void** state) {
  (void)state;
  char args[1024], a[128], b[128];
  snprintf(a, sizeof a, "%s/a.csv", scratch_dir);
  snprintf(b, sizeof b, "%s/b.csv", scratch_dir);
  // a full run of the discrete muscle through a path ramp, twice
  write_text("/tmp/sinew-cli-det.csv", "t,u,lmt\n0,0,0.2930437\n0.3,1,0.30\n0.6,0.2,0.28\n");
  for (int k = 0; k < 2; k++) {
    snprintf(args, sizeof args, "muscle %s/good_discrete.xml --drive /tmp/sinew-cli-det.csv --out %s", TESTS_DATA, k ? b : a);
    assert_int_equal(run_sinew(args), 0);
  }
  size_t na, nb;
  char *sa = slurp(a, &na), *sb = slurp(b, &nb);
  assert_true(na > 10000);
  assert_int_equal(na, nb);
  assert_memory_equal(sa, sb, na);
  free(sa);
  free(sb);
  remove("/tmp/sinew-cli-det.csv");
}

// bad input: exit 2, "file:line:" on stderr, and no output (nor its .tmp) left behind
static void bad_input(const char* muscle, const char* drive, const char* where) {
  char args[1024], out[128], tmp[140];
  snprintf(out, sizeof out, "%s/bad.csv", scratch_dir);
  snprintf(tmp, sizeof tmp, "%s.tmp", out);
  snprintf(args, sizeof args, "muscle %s --drive %s --out %s", muscle, drive, out);
  assert_int_equal(run_sinew(args), 2);
  assert_stderr_has(where);
  assert_false(file_exists(out));
  assert_false(file_exists(tmp));
}

static void bad_inputs_exit_2(void** state) {
  (void)state;
  const char* ex = SINEW_ROOT "/muscles/vm4_example.xml";
  bad_input(ex, TESTS_DATA "/bad_dup.csv", "bad_dup.csv:1: duplicate column 'u'");
  bad_input(ex, TESTS_DATA "/bad_missing.csv", "bad_missing.csv:1: missing length column");
  bad_input(ex, TESTS_DATA "/bad_t.csv", "bad_t.csv:5: column 't'");
  bad_input(ex, TESTS_DATA "/bad_u.csv", "bad_u.csv:3: column 'u'");
  bad_input(TESTS_DATA "/bad_malformed.xml", TESTS_DATA "/bad_u.csv", "bad_malformed.xml:5: malformed XML");
  bad_input(TESTS_DATA "/bad_type.xml", TESTS_DATA "/bad_u.csv", "bad_type.xml:5:");
  bad_input(TESTS_DATA "/bad_mass.xml", TESTS_DATA "/bad_u.csv", "bad_mass.xml:3: muscle 'bad': field 'mass'");
  bad_input(ex, "/nonexistent.csv", "/nonexistent.csv: cannot open");
  // FES columns on a naturally recruited muscle
  bad_input(ex, TESTS_DATA "/good_fes.csv", "good_fes.csv:1: column 'fes_amp'");
  // usage errors
  assert_int_equal(run_sinew("muscle"), 2);
  assert_int_equal(run_sinew("muscle x.xml --drive y.csv --dt -1"), 2);
  assert_int_equal(run_sinew("nosuchcommand"), 2);
  assert_int_equal(run_sinew("--help"), 0);
  assert_int_equal(run_sinew("muscle --help"), 0);
}

static void runaway_exit_1(void** state) {
  (void)state;
  // the path passes lmt_max (0.318 m) at t = 0.5532 s; it is caught at the next step
  char args[1024], out[128], tmp[140];
  snprintf(out, sizeof out, "%s/run.csv", scratch_dir);
  snprintf(tmp, sizeof tmp, "%s.tmp", out);
  snprintf(args, sizeof args, "muscle %s/muscles/vm4_example.xml --drive %s/bad_runaway.csv --out %s", SINEW_ROOT, TESTS_DATA, out);
  assert_int_equal(run_sinew(args), 1);
  assert_stderr_has("t=0.554 s");
  assert_stderr_has("muscle 'vm4_example': path length lmt");
  assert_false(file_exists(out));
  assert_false(file_exists(tmp));
}

static void drive_corners_land_at_their_time(void** state) {
  (void)state;
  // u steps up between 0.0503 and 0.0504 s; a 10 ms step must still honour it
  write_text("/tmp/sinew-cli-corner.csv", "t,u,lce\n0,0,0.068\n0.0503,0,0.068\n0.0504,1,0.068\n0.3,1,0.068\n");
  char args[1024], a[128], b[128];
  snprintf(a, sizeof a, "%s/coarse.csv", scratch_dir);
  snprintf(b, sizeof b, "%s/fine.csv", scratch_dir);
  snprintf(args, sizeof args, "muscle %s/muscles/vm4_example.xml --drive /tmp/sinew-cli-corner.csv --dt 0.01 --out-dt 0.01 --out %s", SINEW_ROOT, a);
  assert_int_equal(run_sinew(args), 0);
  snprintf(args, sizeof args, "muscle %s/muscles/vm4_example.xml --drive /tmp/sinew-cli-corner.csv --dt 0.0001 --out-dt 0.01 --out %s", SINEW_ROOT, b);
  assert_int_equal(run_sinew(args), 0);
  csv_table ta, tb;
  diag err;
  assert_int_equal(csv_load(a, &ta, &err), 0);
  assert_int_equal(csv_load(b, &tb, &err), 0);
  assert_int_equal(ta.nrow, 31);
  assert_int_equal(tb.nrow, 31);
  int cu = csv_col(&ta, "u_eff"), cf = csv_col(&ta, "force_norm");
  assert_near(csv_at(&ta, 5, cu), 0.0, 0.0);  // t = 0.05: before the step
  double worst_u = 0, worst_f = 0;
  for (int r = 0; r < ta.nrow; r++) {
    worst_u = fmax(worst_u, fabs(csv_at(&ta, r, cu) - csv_at(&tb, r, cu)));
    worst_f = fmax(worst_f, fabs(csv_at(&ta, r, cf) - csv_at(&tb, r, cf)));
  }
  printf("# 10 ms vs 0.1 ms step, drive corner mid-step: |dU_eff| %.1e, |dF| %.1e F0\n", worst_u, worst_f);
  assert_true(worst_u < 1e-9);  // the U_eff filter is integrated exactly
  assert_true(worst_f < 2e-3);
  csv_free(&ta);
  csv_free(&tb);
  remove("/tmp/sinew-cli-corner.csv");
}

static void fes_drive(void** state) {
  (void)state;
  char args[1024], out[128];
  snprintf(out, sizeof out, "%s/fes.csv", scratch_dir);
  snprintf(args, sizeof args, "muscle %s/good_fes.xml --drive %s/good_fes.csv --out %s", TESTS_DATA, TESTS_DATA, out);
  assert_int_equal(run_sinew(args), 0);
  csv_table t;
  diag err;
  assert_int_equal(csv_load(out, &t, &err), 0);
  // amplitude 0.5 recruits half of each type; 17 pps = 2 f0.5 (slow, 8.5 pps), 0.5 (fast, 34)
  int cs = csv_col(&t, "slow.fenv"), cf = csv_col(&t, "fast.fenv");
  double slow_units = csv_at(&t, t.nrow - 1, cs) / 2.0, fast_units = csv_at(&t, t.nrow - 1, cf) / 0.5;
  printf("# FES amplitude 0.5: recruited PCSA share slow %.3f, fast %.3f\n", slow_units, fast_units);
  assert_true(slow_units > 0.3 && slow_units <= 0.5);
  assert_true(fast_units > 0.3 && fast_units <= 0.5);
  assert_true(csv_at(&t, t.nrow - 1, csv_col(&t, "force_norm")) > 0.05);
  csv_free(&t);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(columns_and_rows),      cmocka_unit_test(deterministic),
      cmocka_unit_test(bad_inputs_exit_2),     cmocka_unit_test(runaway_exit_1),
      cmocka_unit_test(drive_corners_land_at_their_time), cmocka_unit_test(fes_drive),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
