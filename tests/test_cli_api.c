// test_cli_api.c - the public calls the commands are made of (sinew.h's block for `sinew
// muscle`, `sinew spindle`, `sinew still`, `sinew moment-arms`): each gives the command's
// bytes, reports bad input with the file, line and field (2), stops when asked (3) leaving
// nothing, and the small checks (steps, number format) say what they document.
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sinew/sinew.h"
#include "test_support.h"

static char* scratch(const char* name) {
  static char buf[8][256];
  static int k;
  char* s = buf[k++ & 7];
  snprintf(s, 256, "%s/%s", scratch_dir, name);
  return s;
}

// two files have the same bytes (both readable, non-empty)
static void assert_same_bytes(const char* a, const char* b) {
  size_t na, nb;
  char *x = slurp(a, &na), *y = slurp(b, &nb);
  if (!x || !y) fail_msg("cannot read %s or %s", a, b);
  if (na == 0 || na != nb || memcmp(x, y, na)) fail_msg("%s (%zu bytes) and %s (%zu bytes) differ", a, na, b, nb);
  free(x);
  free(y);
}

static int stop_now(double fraction, void* user) {
  (void)fraction;
  (*(int*)user)++;
  return 1;
}

// the progress reached 1 (or near it) at the end, and never went back
typedef struct progress_seen {
  double last;
  int calls, backwards;
} progress_seen;

static int watch(double fraction, void* user) {
  progress_seen* p = user;
  if (fraction < p->last || fraction < 0 || fraction > 1) p->backwards++;
  p->last = fraction;
  p->calls++;
  return 0;
}

static void muscle_run_is_sinew_muscle(void** state) {
  (void)state;
  char args[1024];
  snprintf(args, sizeof args, "muscle muscles/vm4_example.xml --drive muscles/vm4_example_drive.csv --out %s",
           scratch("cli.csv"));
  assert_int_equal(run_sinew(args), 0);
  progress_seen seen = {0};
  sinew_muscle_run_options o = {.muscle = SINEW_ROOT "/muscles/vm4_example.xml",
                                .drive = SINEW_ROOT "/muscles/vm4_example_drive.csv",
                                .out = scratch("api.csv"),
                                .progress = watch,
                                .user = &seen};
  sinew_muscle_run_result res;
  sinew_error err = {0};
  assert_int_equal(sinew_muscle_run(&o, &res, &err), 0);
  assert_same_bytes(scratch("cli.csv"), scratch("api.csv"));
  assert_string_equal(res.name, "vm4_example");
  assert_near(res.span, 2.0, 1e-12);  // the drive's t from 0 to 2 s
  assert_true(res.f0 > 0 && res.lmax > 1);
  assert_true(seen.calls > 0);
  assert_int_equal(seen.backwards, 0);
  // the same with another step and output interval, as the command's options
  snprintf(args, sizeof args,
           "muscle muscles/vm4_example.xml --drive muscles/vm4_example_drive.csv --dt 0.0005 --out-dt 0.002 --out %s",
           scratch("cli2.csv"));
  assert_int_equal(run_sinew(args), 0);
  o.dt = 0.0005;
  o.out_dt = 0.002;
  o.out = scratch("api2.csv");
  assert_int_equal(sinew_muscle_run(&o, NULL, &err), 0);
  assert_same_bytes(scratch("cli2.csv"), scratch("api2.csv"));
}

static void muscle_run_errors(void** state) {
  (void)state;
  sinew_error err = {0};
  // a drive with an unknown column: 2, naming the file and its header line
  write_text(scratch("bad.csv"), "t,u,lmt,nosuch\n0,0,0.2,1\n1,0,0.2,1\n");
  sinew_muscle_run_options o = {.muscle = SINEW_ROOT "/muscles/vm4_example.xml", .drive = scratch("bad.csv"),
                                .out = scratch("never.csv")};
  assert_int_equal(sinew_muscle_run(&o, NULL, &err), 2);
  assert_string_equal(err.file, scratch("bad.csv"));
  assert_int_equal(err.line, 1);
  assert_non_null(strstr(err.msg, "nosuch"));
  assert_false(file_exists(scratch("never.csv")));
  // a step out of bounds
  o.drive = SINEW_ROOT "/muscles/vm4_example_drive.csv";
  o.dt = 0.1;
  assert_int_equal(sinew_muscle_run(&o, NULL, &err), 2);
  assert_non_null(strstr(err.msg, "--dt"));
  o.dt = -1e-3;  // not the default: refused
  assert_int_equal(sinew_muscle_run(&o, NULL, &err), 2);
  o.dt = NAN;
  assert_int_equal(sinew_muscle_run(&o, NULL, &err), 2);
  // a muscle file that does not exist
  o.dt = 0;
  o.muscle = scratch("nosuch.xml");
  assert_int_equal(sinew_muscle_run(&o, NULL, &err), 2);
  assert_non_null(strstr(err.file, "nosuch.xml"));
  // an output that cannot be created
  o.muscle = SINEW_ROOT "/muscles/vm4_example.xml";
  o.out = "/nonexistent-folder/m.csv";
  assert_int_equal(sinew_muscle_run(&o, NULL, &err), 2);
  // stopped: 3, nothing written
  int asked = 0;
  o.out = scratch("stopped.csv");
  o.progress = stop_now;
  o.user = &asked;
  assert_int_equal(sinew_muscle_run(&o, NULL, &err), 3);
  assert_true(asked > 0);
  assert_false(file_exists(scratch("stopped.csv")));
  // a numerical failure or an out-of-range length: 1, naming the muscle
  o.progress = NULL;
  o.drive = TESTS_DATA "/bad_runaway.csv";
  assert_int_equal(sinew_muscle_run(&o, NULL, &err), 1);
  assert_non_null(strstr(err.msg, "muscle 'vm4_example'"));
  assert_false(file_exists(scratch("stopped.csv")));
  assert_int_equal(sinew_muscle_run(NULL, NULL, &err), 2);
}

static void spindle_run_is_sinew_spindle(void** state) {
  (void)state;
  // a sinusoid with both drives, and an epoch-timed ramp with v and a given, at odd steps
  FILE* fp = fopen(scratch("sp1.csv"), "w");
  assert_non_null(fp);
  fputs("t,l,gamma_dynamic,gamma_static\n", fp);
  for (int k = 0; k <= 100; k++)
    fprintf(fp, "%.17g,%.17g,%d,70\n", 0.01 * k, 1.0 + 0.1 * sin(0.0628 * k), k > 50 ? 50 : 0);
  assert_int_equal(fclose(fp), 0);
  fp = fopen(scratch("sp2.csv"), "w");
  assert_non_null(fp);
  fputs("t,l,v,a\n", fp);
  for (int k = 0; k <= 50; k++) fprintf(fp, "%.17g,%.17g,0.05,0\n", 1e9 + 0.013 * k, 0.95 + 0.05 * 0.013 * k);
  assert_int_equal(fclose(fp), 0);
  const char* drives[2] = {"sp1.csv", "sp2.csv"};
  const double dts[2][2] = {{1e-3, 1e-3}, {7e-4, 3.5e-3}};
  for (int k = 0; k < 2; k++) {
    char args[1024], cli[64], api[64];
    snprintf(cli, sizeof cli, "cli_%d.csv", k);
    snprintf(api, sizeof api, "api_%d.csv", k);
    snprintf(args, sizeof args, "spindle --drive %s --dt %.17g --out-dt %.17g --out %s", scratch(drives[k]), dts[k][0],
             dts[k][1], scratch(cli));
    assert_int_equal(run_sinew(args), 0);
    progress_seen seen = {0};
    sinew_spindle_run_options o = {.drive = scratch(drives[k]), .dt = dts[k][0], .out_dt = dts[k][1],
                                   .out = scratch(api), .progress = watch, .user = &seen};
    sinew_spindle_run_result res;
    sinew_error err = {0};
    assert_int_equal(sinew_spindle_run(&o, &res, &err), 0);
    assert_same_bytes(scratch(cli), scratch(api));
    const double span = k ? 0.65 : 1.0;
    assert_near(res.span, span, 1e-6);
    assert_int_equal(res.rows, (long)floor(res.span / dts[k][1] + 1e-9) + 1);
    assert_true(seen.calls > 0);
    assert_int_equal(seen.backwards, 0);
  }
}

static void spindle_run_errors(void** state) {
  (void)state;
  sinew_error err = {0};
  write_text(scratch("badsp.csv"), "t,l\n0,1\n1,2.5\n");  // l past 1.8 L0 on line 3
  sinew_spindle_run_options o = {.drive = scratch("badsp.csv"), .out = scratch("never.csv")};
  assert_int_equal(sinew_spindle_run(&o, NULL, &err), 2);
  assert_string_equal(err.file, scratch("badsp.csv"));
  assert_int_equal(err.line, 3);
  assert_false(file_exists(scratch("never.csv")));
  write_text(scratch("badsp.csv"), "t,l,v\n0,1,0\n1,1,0\n");  // v without a
  assert_int_equal(sinew_spindle_run(&o, NULL, &err), 2);
  assert_non_null(strstr(err.msg, "'v' and 'a'"));
  write_text(scratch("sp.csv"), "t,l\n0,1\n10,1.2\n");
  o.drive = scratch("sp.csv");
  o.out_dt = 5e-4;  // shorter than the 1 ms step
  assert_int_equal(sinew_spindle_run(&o, NULL, &err), 2);
  assert_non_null(strstr(err.msg, "--out-dt"));
  o.out_dt = -1;
  assert_int_equal(sinew_spindle_run(&o, NULL, &err), 2);
  o.out_dt = 0;
  int asked = 0;
  o.progress = stop_now;
  o.user = &asked;
  assert_int_equal(sinew_spindle_run(&o, NULL, &err), 3);
  assert_false(file_exists(scratch("never.csv")));
  o.progress = NULL;
  o.out = "/nonexistent-folder/s.csv";
  assert_int_equal(sinew_spindle_run(&o, NULL, &err), 2);
  assert_int_equal(sinew_spindle_run(NULL, NULL, &err), 2);
}

static int stop_png(void* user) {
  (void)user;
  return 1;
}

static void still_is_sinew_still(void** state) {
  (void)state;
  char args[1024];
  snprintf(args, sizeof args, "still limbs/planar_arm.xml --set r_elbow_flex=60 --size 320x240 --out %s",
           scratch("cli.png"));
  assert_int_equal(run_sinew(args), 0);
  sinew_error err = {0};
  sinew_model* m = sinew_load(SINEW_ROOT "/limbs/planar_arm.xml", &err);
  assert_non_null(m);
  double q[2];
  sinew_joint_range(m, 0, NULL, NULL, &q[0]);
  q[1] = 60 * SINEW_DEG;
  assert_int_equal(sinew_model_index(m, SINEW_JOINT, "r_elbow_flex"), 1);
  sinew_still_options o = {.q = q, .camera = SINEW_ROOT "/renders/planar_arm.cam", .width = 320, .height = 240,
                           .out = scratch("api.png")};
  assert_int_equal(sinew_still(m, &o, &err), 0);
  assert_same_bytes(scratch("cli.png"), scratch("api.png"));
  // q NULL: the model's init angles; size 0: 640x480, as the command's defaults
  snprintf(args, sizeof args, "still limbs/planar_arm.xml --out %s", scratch("cli0.png"));
  assert_int_equal(run_sinew(args), 0);
  sinew_still_options o0 = {.camera = SINEW_ROOT "/renders/planar_arm.cam", .out = scratch("api0.png")};
  assert_int_equal(sinew_still(m, &o0, &err), 0);
  assert_same_bytes(scratch("cli0.png"), scratch("api0.png"));
  // bad input: 2 (a camera that is not there, an angle out of range, an output that cannot
  // be created, a size out of bounds); stopped: 3; nothing written
  o.out = scratch("never.png");
  o.camera = scratch("nosuch.cam");
  assert_int_equal(sinew_still(m, &o, &err), 2);
  assert_non_null(strstr(err.file, "nosuch.cam"));
  o.camera = SINEW_ROOT "/renders/planar_arm.cam";
  q[1] = 4.0;
  assert_int_equal(sinew_still(m, &o, &err), 2);
  assert_non_null(strstr(err.msg, "r_elbow_flex"));
  q[1] = 1.0;
  o.width = 8;
  assert_int_equal(sinew_still(m, &o, &err), 2);
  o.width = 0;  // 640x480
  o.stop = stop_png;
  assert_int_equal(sinew_still(m, &o, &err), 3);
  assert_false(file_exists(scratch("never.png")));
  o.stop = NULL;
  o.out = "/nonexistent-folder/s.png";
  assert_int_equal(sinew_still(m, &o, &err), 2);
  assert_int_equal(sinew_still(m, NULL, &err), 2);
  sinew_model_free(m);
}

static void moment_arms_about_one_joint(void** state) {
  (void)state;
  sinew_error err = {0};
  sinew_model* m = sinew_load(SINEW_ROOT "/limbs/cat_hindlimb.xml", &err);
  assert_non_null(m);
  const int nj = sinew_model_count(m, SINEW_JOINT), nm = sinew_model_count(m, SINEW_MUSCLE);
  double *q = calloc((size_t)nj, sizeof *q), *lmt = calloc((size_t)nm, sizeof *lmt),
         *r = calloc((size_t)nm, sizeof *r), *lmt_all = calloc((size_t)nm, sizeof *lmt_all),
         *r_all = calloc((size_t)nm * (size_t)nj, sizeof *r_all);
  for (int j = 0; j < nj; j++) sinew_joint_range(m, j, NULL, NULL, &q[j]);
  assert_int_equal(sinew_pose_geometry(m, q, lmt_all, r_all, NULL, &err), 0);
  int spans = 0;
  for (int j = 0; j < nj; j++) {
    assert_int_equal(sinew_moment_arms_about(m, q, j, lmt, r, &err), 0);
    for (int i = 0; i < nm; i++) {
      // the same kinematics as the every-joint call: the same bits
      if (memcmp(&lmt[i], &lmt_all[i], sizeof(double)) || memcmp(&r[i], &r_all[i * nj + j], sizeof(double)))
        fail_msg("joint %d muscle %d: lmt %.17g / %.17g, r %.17g / %.17g", j, i, lmt[i], lmt_all[i], r[i],
                 r_all[i * nj + j]);
      int s = sinew_muscle_spans(m, i, j);
      assert_true(s == 0 || s == 1);
      spans += s;
      if (!s) assert_near(r[i], 0.0, 1e-15);  // no arm about a joint the path does not cross
    }
  }
  assert_true(spans > nm);  // the cat's biarticulars span two joints
  assert_int_equal(sinew_muscle_spans(m, nm, 0), -1);
  assert_int_equal(sinew_muscle_spans(m, 0, nj), -1);
  assert_int_equal(sinew_muscle_spans(NULL, 0, 0), -1);
  assert_int_equal(sinew_moment_arms_about(m, q, nj, lmt, r, &err), -1);
  q[0] = NAN;
  assert_int_equal(sinew_moment_arms_about(m, q, 0, lmt, r, &err), -1);
  assert_non_null(strstr(err.msg, "not finite"));
  free(q);
  free(lmt);
  free(r);
  free(lmt_all);
  free(r_all);
  sinew_model_free(m);
}

static void steps_and_numbers(void** state) {
  (void)state;
  sinew_error err = {0};
  long n = 0, every = 0;
  assert_int_equal(sinew_check_steps(1e-3, 1e-2, 2.0, 0, &n, &every, &err), 0);
  assert_int_equal(n, 2000);
  assert_int_equal(every, 10);
  assert_int_equal(sinew_check_steps(1e-3, 1.5e-3, 2.0, 0, &n, &every, &err), -1);  // not a whole multiple
  assert_non_null(strstr(err.msg, "--out-dt"));
  assert_int_equal(sinew_check_steps(1e-3, 1.5e-3, 2.0, 1, NULL, NULL, &err), 0);  // any out_dt
  assert_int_equal(sinew_check_steps(2e-2, 2e-2, 1.0, 1, NULL, NULL, &err), -1);
  assert_non_null(strstr(err.msg, "--dt"));
  assert_int_equal(sinew_check_steps(NAN, 1e-3, 1.0, 1, NULL, NULL, &err), -1);
  assert_int_equal(sinew_check_steps(1e-6, 1e-6, 1e4, 1, NULL, NULL, &err), -1);  // 1e10 steps
  // the CSVs' numbers: the shortest text that reads back
  char b[32];
  const double xs[] = {0.1, 1.0 / 3.0, -2.5e-300, 1e21, 0.0, 123456789.125};
  const char* want[] = {"0.1", "0.3333333333333333", "-2.5e-300", "1e+21", "0", "123456789.125"};
  for (int k = 0; k < 6; k++) {
    int len = sinew_format_double(b, sizeof b, xs[k]);
    assert_string_equal(b, want[k]);
    assert_int_equal(len, (int)strlen(want[k]));
    assert_true(strtod(b, NULL) == xs[k]);
  }
  char tiny[4];
  assert_int_equal(sinew_format_double(tiny, sizeof tiny, 1.0 / 3.0), 18);  // cut short, as snprintf
  assert_string_equal(tiny, "0.3");
  int have = sinew_have_ffmpeg();
  assert_int_equal(have, system("command -v ffmpeg >/dev/null 2>&1") == 0);
}

int main(void) {
  if (scratch_dir_make("cli-api")) return 1;
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(muscle_run_is_sinew_muscle),  cmocka_unit_test(muscle_run_errors),
      cmocka_unit_test(spindle_run_is_sinew_spindle), cmocka_unit_test(spindle_run_errors),
      cmocka_unit_test(still_is_sinew_still),        cmocka_unit_test(moment_arms_about_one_joint),
      cmocka_unit_test(steps_and_numbers),
  };
  int rc = cmocka_run_group_tests(tests, NULL, NULL);
  scratch_dir_remove();
  return rc;
}
