// test_api_hostile.c - the C API (sinew/sinew.h) used as a careless or hostile caller would
// (issue 18): every call either does its job or returns an error naming what was wrong,
// and none ends the process or corrupts memory.
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sinew/sinew.h"
#include "test_support.h"

#define DEG (3.14159265358979323846 / 180.0)

static sinew_model* load_model(const char* rel) {
  char path[1024];
  snprintf(path, sizeof path, "%s/%s", SINEW_ROOT, rel);
  sinew_error err;
  sinew_model* m = sinew_load(path, &err);
  if (!m) fail_msg("%s:%d: %s", err.file, err.line, err.msg);
  return m;
}

// err.msg contains sub
#define assert_msg_has(err, sub)                                                             \
  do {                                                                                       \
    if (!strstr((err).msg, (sub))) fail_msg("message '%s' lacks '%s'", (err).msg, (sub)); \
  } while (0)

// High 1: a limb of one body on one hinge and no muscle runs (passive mechanics) as data,
// through sinew_run and the command; replay refuses it (it has nothing to replay)
static void no_muscle_limb_runs(void** state) {
  (void)state;
  sinew_model* m = load_model("tests/data/one_hinge_no_muscle.xml");
  assert_int_equal(sinew_model_count(m, SINEW_MUSCLE), 0);
  sinew_error err;
  sinew_options opt = {.muscles_off = 1};
  for (int off = 0; off < 2; off++) {
    sinew_data* d = sinew_data_new(m, NULL, off ? &opt : NULL, &err);
    if (!d) fail_msg("%s", err.msg);
    assert_near(sinew_outputs(d, SINEW_Q)[0], 30 * DEG, 1e-12);
    assert_int_equal(sinew_step(d, 300, &err), 0);
    assert_true(sinew_outputs(d, SINEW_Q)[0] < 10 * DEG);  // it swung down under gravity
    size_t n = sinew_state_size(d);
    void* buf = malloc(n);
    assert_int_equal(sinew_get_state(d, buf, n, &err), 0);
    assert_int_equal(sinew_reset(d, NULL, &err), 0);
    assert_int_equal(sinew_set_state(d, buf, n, &err), 0);
    assert_near(sinew_time(d), 0.3, 1e-12);
    free(buf);
    sinew_data_free(d);
  }
  assert_int_equal(scratch_dir_make("api-hostile"), 0);
  char out[256];
  snprintf(out, sizeof out, "%s/run", scratch_dir);
  sinew_run_options ro = {.duration = 0.3, .out_dir = out};
  sinew_run_result res;
  assert_int_equal(sinew_run(m, &ro, &res, &err), 0);
  assert_int_equal(res.rows, 301);
  char path[512];
  snprintf(path, sizeof path, "%s/kinematics.csv", out);
  assert_true(file_exists(path));
  snprintf(path, sizeof path, "%s/k.csv", scratch_dir);
  write_text(path, "t,hinge\n0,30\n1,0\n");
  snprintf(out, sizeof out, "%s/replay", scratch_dir);
  sinew_replay_options rp = {.kinematics = path, .out_dir = out};
  sinew_replay_result rr;
  assert_int_equal(sinew_replay(m, &rp, &rr, &err), 2);
  assert_msg_has(err, "no muscles");
  char args[512];
  snprintf(args, sizeof args, "run %s/tests/data/one_hinge_no_muscle.xml --duration 0.3 --muscles-off --out %s/cli",
           SINEW_ROOT, scratch_dir);
  assert_int_equal(run_sinew(args), 0);
  sinew_model_free(m);
  assert_int_equal(scratch_dir_remove(), 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(no_muscle_limb_runs),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
