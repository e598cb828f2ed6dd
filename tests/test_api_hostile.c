// test_api_hostile.c - the C API (sinew/sinew.h) used as a careless or hostile caller would
// (issue 18): every call either does its job or returns an error naming what was wrong,
// and none ends the process or corrupts memory.
#include <pthread.h>
#include <sched.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sinew/sinew.h"
#include "sinew/units.h"
#include "test_support.h"

#define DEG SINEW_DEG


// the data's state header (api.c's state_head): magic, version, size, model hash, steps,
// history length (40 bytes), the controller's history length, onset step, phase, phase
// count and hash (32), and the model's name (64)
#define STATE_HEAD (40 + 32 + 64)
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


// the state of a data after n steps of a cyclic excitation (malloc'd, size in *n_out)
static void* take_state(sinew_data* d, size_t* n_out) {
  sinew_error err;
  size_t n = sinew_state_size(d);
  void* buf = malloc(n);
  if (sinew_get_state(d, buf, n, &err)) fail_msg("%s", err.msg);
  *n_out = n;
  return buf;
}

// High 3: a failed data's state is refused (ODE used to abort renormalising its NaN
// quaternions); set_state checks every value before ODE sees it
static void failed_and_corrupt_states_are_refused(void** state) {
  (void)state;
  sinew_error err;
  sinew_model* m = load_model("tests/data/runaway.xml");
  sinew_data* d = sinew_data_new(m, NULL, NULL, &err);
  size_t n;
  void* good = take_state(d, &n);
  sinew_inputs(d, SINEW_EXCITATION)[0] = 1.0;
  assert_int_equal(sinew_step(d, 2000, &err), -1);
  assert_true(sinew_failed(d));
  void* buf = malloc(n);
  assert_int_equal(sinew_get_state(d, buf, n, &err), -1);
  assert_msg_has(err, "failed");
  // a good state still restores into the failed data
  assert_int_equal(sinew_set_state(d, good, n, &err), 0);
  assert_false(sinew_failed(d));
  free(buf);
  free(good);
  sinew_data_free(d);
  sinew_model_free(m);

  m = load_model("limbs/planar_arm.xml");
  d = sinew_data_new(m, NULL, NULL, &err);
  sinew_inputs(d, SINEW_EXCITATION)[3] = 0.5;
  assert_int_equal(sinew_step(d, 100, &err), 0);
  good = take_state(d, &n);
  buf = malloc(n);
  double t = sinew_time(d);
  // every double of the state made NaN, one at a time (and a zero quaternion): refused
  // with nothing changed, or (a value a step reads afresh) taken and stepped without a crash
  size_t refused = 0, nd = n / sizeof(double);
  for (size_t k = 0; k < nd; k++) {
    memcpy(buf, good, n);
    double nan = NAN;
    memcpy((char*)buf + k * sizeof(double), &nan, sizeof nan);
    if (sinew_set_state(d, buf, n, &err)) {
      refused++;
      assert_near(sinew_time(d), t, 0.0);
    } else {
      sinew_step(d, 2, &err);
    }
    assert_int_equal(sinew_set_state(d, good, n, &err), 0);
  }
  print_message("# %zu of %zu NaN doubles refused\n", refused, nd);
  assert_true(refused > nd / 2);
  // the first body's quaternion (after the headers, joints' q, qd, torque and stop flags)
  size_t body0 = STATE_HEAD + 24 + 3 * 2 * sizeof(double) + 2 * sizeof(int);
  memcpy(buf, good, n);
  memset((char*)buf + body0 + 3 * sizeof(double), 0, 4 * sizeof(double));
  assert_int_equal(sinew_set_state(d, buf, n, &err), -1);
  assert_msg_has(err, "body 'r_humerus'");
  memcpy(buf, good, n);
  double twice = 2.0;
  memcpy((char*)buf + body0 + 3 * sizeof(double), &twice, sizeof twice);
  assert_int_equal(sinew_set_state(d, buf, n, &err), -1);
  assert_msg_has(err, "not a unit rotation");
  free(buf);
  free(good);
  sinew_data_free(d);
  sinew_model_free(m);
}

// Medium 9: every header field and count of a state is checked (a negative step count wrote
// out of bounds in history_push)
static void state_header_is_checked(void** state) {
  (void)state;
  sinew_error err;
  sinew_model* m = load_model("limbs/planar_arm.xml");
  sinew_data* d = sinew_data_new(m, NULL, NULL, &err);
  char rx[512];
  snprintf(rx, sizeof rx, "%s/limbs/planar_arm_reflex.xml", SINEW_ROOT);
  assert_int_equal(sinew_load_reflexes(d, rx, &err), 0);
  assert_int_equal(sinew_step(d, 50, &err), 0);
  size_t n;
  char* good = take_state(d, &n);
  char* buf = malloc(n);
  // magic, version, size, model, steps, hist_len: 4 + 4 + 8 + 8 + 8 + 8 bytes
  struct {
    size_t at, width;
    long long value;
    const char* says;
  } bad[] = {{0, 4, 1, "not a sinew state"},          {4, 4, 7, "version"},
             {8, 8, 12, "size"},                      {16, 8, 99, "another model"},
             {24, 8, -5, "step count"},               {24, 8, 49, "step count"},
             {24, 8, (long long)1 << 62, "step count"}, {32, 8, -1, "size"},
             {32, 8, 3, "size"}};
  for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
    memcpy(buf, good, n);
    if (bad[k].width == 4) {
      int v = (int)bad[k].value;
      memcpy(buf + bad[k].at, &v, 4);
    } else {
      memcpy(buf + bad[k].at, &bad[k].value, 8);
    }
    if (sinew_set_state(d, buf, n, &err) != -1) fail_msg("bad header %zu taken", k);
    assert_msg_has(err, bad[k].says);
  }
  // the sim's own header: steps, time and flags
  memcpy(buf, good, n);
  long neg = -3;
  memcpy(buf + STATE_HEAD + 8, &neg, sizeof neg);
  assert_int_equal(sinew_set_state(d, buf, n, &err), -1);
  memcpy(buf, good, n);
  int flag = 7;
  memcpy(buf + STATE_HEAD + 16, &flag, sizeof flag);
  assert_int_equal(sinew_set_state(d, buf, n, &err), -1);
  assert_msg_has(err, "inconsistent");
  // a short buffer, and NULL
  assert_int_equal(sinew_set_state(d, good, n - 1, &err), -1);
  assert_int_equal(sinew_set_state(d, NULL, n, &err), -1);
  assert_int_equal(sinew_set_state(d, good, n, &err), 0);
  assert_int_equal(sinew_step(d, 10, &err), 0);
  free(buf);
  free(good);
  sinew_data_free(d);
  sinew_model_free(m);
}

// Low: a state names its model by a hash of the parameters: a model loaded again from the
// same file takes it, another model (also one at a freed model's address) refuses it
static void state_model_identity(void** state) {
  (void)state;
  sinew_error err;
  sinew_model* m = load_model("limbs/planar_arm.xml");
  sinew_data* d = sinew_data_new(m, NULL, NULL, &err);
  assert_int_equal(sinew_step(d, 20, &err), 0);
  size_t n;
  void* snap = take_state(d, &n);
  sinew_data_free(d);
  sinew_model_free(m);
  // the same file again: the same model
  m = load_model("limbs/planar_arm.xml");
  d = sinew_data_new(m, NULL, NULL, &err);
  assert_int_equal(sinew_set_state(d, snap, n, &err), 0);
  assert_near(sinew_time(d), 0.02, 1e-15);
  sinew_data_free(d);
  sinew_model_free(m);
  // one parameter changed: another model, of the same size (at the freed one's address, maybe)
  char path[512];
  snprintf(path, sizeof path, "%s/limbs/planar_arm.xml", SINEW_ROOT);
  const char* key = "BIClong.mass";
  double value = 0.3;
  m = sinew_load_overrides(path, &key, &value, 1, &err);
  assert_non_null(m);
  d = sinew_data_new(m, NULL, NULL, &err);
  assert_int_equal(sinew_state_size(d), n);
  assert_int_equal(sinew_set_state(d, snap, n, &err), -1);
  assert_msg_has(err, "another model");
  sinew_data_free(d);
  sinew_model_free(m);
  free(snap);
}

// Medium 15: the excitation stays in [0, 1] within the step whatever the rate
static void excitation_rate_is_limited(void** state) {
  (void)state;
  sinew_error err;
  sinew_model* m = load_model("limbs/planar_arm.xml");
  sinew_data* d = sinew_data_new(m, NULL, NULL, &err);
  sinew_data* lim = sinew_data_new(m, NULL, NULL, &err);
  double* e = sinew_inputs(d, SINEW_EXCITATION);
  double* r = sinew_inputs(d, SINEW_EXCITATION_RATE);
  e[3] = 0.9;
  r[3] = 1000.0;
  e[4] = 0.1;
  r[4] = -1000.0;
  // the same step with the rates at their limits, (1 - u)/dt and -u/dt: the same bits
  sinew_inputs(lim, SINEW_EXCITATION)[3] = 0.9;
  sinew_inputs(lim, SINEW_EXCITATION_RATE)[3] = (1.0 - 0.9) / 1e-3;
  sinew_inputs(lim, SINEW_EXCITATION)[4] = 0.1;
  sinew_inputs(lim, SINEW_EXCITATION_RATE)[4] = -0.1 / 1e-3;
  for (int k = 0; k < 20; k++) {
    assert_int_equal(sinew_step(d, 1, &err), 0);
    assert_int_equal(sinew_step(lim, 1, &err), 0);
    for (int i = 3; i <= 4; i++) {
      assert_near(sinew_outputs(d, SINEW_FORCE)[i], sinew_outputs(lim, SINEW_FORCE)[i], 0.0);
      assert_near(sinew_outputs(d, SINEW_U_EFF)[i], sinew_outputs(lim, SINEW_U_EFF)[i], 0.0);
    }
  }
  // issue 19: what the step used is its start value (not the ramp's end)
  assert_near(sinew_outputs(d, SINEW_EXCITATION_USED)[3], 0.9, 0.0);
  assert_near(sinew_outputs(d, SINEW_EXCITATION_USED)[4], 0.1, 0.0);
  e[3] = 0.2;
  r[3] = 10.0;
  assert_int_equal(sinew_step(d, 1, &err), 0);
  assert_near(sinew_outputs(d, SINEW_EXCITATION_USED)[3], 0.2, 0.0);
  sinew_data_free(d);
  sinew_data_free(lim);
  sinew_model_free(m);
}

// Low: q0, the kinematic drive's angles and opt->dt are checked; the error names the joint
static void angles_and_dt_are_checked(void** state) {
  (void)state;
  sinew_error err;
  sinew_model* m = load_model("limbs/planar_arm.xml");
  double q[2] = {0, 1000};
  assert_null(sinew_data_new(m, q, NULL, &err));
  assert_msg_has(err, "joint 'r_elbow_flex'");
  assert_msg_has(err, "outside");
  sinew_options bad_dt[] = {{.dt = NAN}, {.dt = -1}, {.dt = 1.0}};
  for (int k = 0; k < 3; k++) {
    assert_null(sinew_data_new(m, NULL, &bad_dt[k], &err));
    print_message("# dt %g: %s\n", bad_dt[k].dt, err.msg);
  }
  sinew_options zero = {.dt = 0};
  sinew_data* d = sinew_data_new(m, NULL, &zero, &err);
  assert_non_null(d);
  assert_near(sinew_dt(d), 1e-3, 0.0);
  assert_int_equal(sinew_reset(d, q, &err), -1);
  assert_msg_has(err, "joint 'r_elbow_flex'");
  assert_int_equal(sinew_set_kinematics(d, q, NULL, &err), -1);
  assert_msg_has(err, "joint 'r_elbow_flex'");
  q[1] = NAN;
  assert_int_equal(sinew_set_kinematics(d, q, NULL, &err), -1);
  assert_msg_has(err, "not finite");
  q[1] = 1.0;
  assert_int_equal(sinew_set_kinematics(d, q, NULL, &err), 0);
  assert_near(sinew_outputs(d, SINEW_Q)[1], 1.0, 0.0);
  sinew_data_free(d);
  sinew_model_free(m);
}

// Low: NULL arguments give errors, not crashes; indices out of range give NaN or NULL
static void null_arguments_are_errors(void** state) {
  (void)state;
  sinew_error err;
  err.msg[0] = 0;
  assert_null(sinew_load(NULL, &err));
  assert_msg_has(err, "NULL");
  char path[512];
  snprintf(path, sizeof path, "%s/limbs/planar_arm.xml", SINEW_ROOT);
  assert_null(sinew_load_overrides(path, NULL, NULL, 2, &err));
  const char* keys[] = {NULL};
  double values[] = {1};
  assert_null(sinew_load_overrides(path, keys, values, 1, &err));
  assert_msg_has(err, "NULL");
  assert_null(sinew_load_overrides(path, keys, values, -3, &err));
  assert_null(sinew_data_new(NULL, NULL, NULL, &err));
  assert_int_equal(sinew_step(NULL, 1, &err), -1);
  assert_int_equal(sinew_reset(NULL, NULL, &err), -1);
  double buf[8];
  assert_int_equal(sinew_get_state(NULL, buf, sizeof buf, &err), -1);
  assert_int_equal(sinew_set_state(NULL, buf, sizeof buf, &err), -1);
  assert_int_equal(sinew_set_kinematics(NULL, buf, NULL, &err), -1);
  assert_int_equal(sinew_load_excitation(NULL, "x.csv", &err), -1);
  assert_int_equal(sinew_load_fusimotor(NULL, NULL, &err), -1);
  assert_int_equal(sinew_load_perturbation(NULL, NULL, &err), -1);
  assert_int_equal(sinew_load_reflexes(NULL, NULL, &err), -1);
  assert_null(sinew_recorder_open(NULL, "/tmp", SINEW_RECORD_KINEMATICS, 0, &err));
  sinew_run_result rr;
  assert_int_equal(sinew_run(NULL, NULL, &rr, &err), 2);
  sinew_replay_result pr;
  assert_int_equal(sinew_replay(NULL, NULL, &pr, &err), 2);
  assert_int_equal(sinew_model_count(NULL, SINEW_JOINT), 0);
  assert_null(sinew_inputs(NULL, SINEW_EXCITATION));
  assert_null(sinew_outputs(NULL, SINEW_Q));
  // and with a model and data
  sinew_model* m = load_model("limbs/planar_arm.xml");
  double lo = 0, hi = 0, init = 0;
  sinew_joint_range(m, 99, &lo, &hi, &init);
  assert_true(isnan(lo) && isnan(hi) && isnan(init));
  sinew_joint_range(m, -1, &lo, NULL, NULL);
  assert_true(isnan(lo));
  sinew_joint_range(m, 1, &lo, &hi, &init);
  assert_near(hi, 130 * DEG, 1e-12);
  sinew_data* d = sinew_data_new(m, NULL, NULL, &err);
  assert_int_equal(sinew_set_kinematics(d, NULL, NULL, &err), -1);
  assert_int_equal(sinew_get_state(d, NULL, 100, &err), -1);
  assert_int_equal(sinew_step(d, -1, &err), -1);
  assert_null(sinew_outputs(d, SINEW_NOUTPUT));
  assert_null(sinew_outputs(d, (sinew_output)-1));
  assert_int_equal(sinew_step(d, 5, &err), 0);
  sinew_data_free(d);
  sinew_model_free(m);
}

// Low: a controller may not step its own data (busy), and one that frees it ends the step
// with an error instead of a use after free
static int stepping_controller(sinew_data* d, void* user) {
  sinew_error* err = user;
  return sinew_step(d, 1, err) == -1 ? 0 : 1;  // 0: refused, as it must be
}
static int freeing_controller(sinew_data* d, void* user) {
  (void)user;
  sinew_data_free(d);
  return 0;
}

static void controller_misuse(void** state) {
  (void)state;
  sinew_error err, inner;
  sinew_model* m = load_model("limbs/planar_arm.xml");
  sinew_data* d = sinew_data_new(m, NULL, NULL, &err);
  sinew_set_controller(d, stepping_controller, &inner);
  assert_int_equal(sinew_step(d, 3, &err), 0);
  assert_non_null(strstr(inner.msg, "in use"));
  assert_int_equal(sinew_steps(d), 3);
  sinew_set_controller(d, freeing_controller, NULL);
  assert_int_equal(sinew_step(d, 3, &err), -1);
  assert_msg_has(err, "freed its own data");
  // d is gone (ASan: no use after free, no leak)
  sinew_model_free(m);
}

// Low: one data stepped from four threads at once: every call but one at a time fails
// loudly ("in use") instead of giving a silently different result
typedef struct {
  sinew_data* d;
  int ok, busy;
} job;

static void* stepper(void* arg) {
  job* j = arg;
  sinew_error err;
  for (int k = 0; k < 400; k++) {
    if (sinew_step(j->d, 1, &err) == 0) j->ok++;
    else if (strstr(err.msg, "in use")) j->busy++;
    else fail_msg("%s", err.msg);
  }
  return NULL;
}

// a controller that holds its step open until the main thread has tried the data
static atomic_int inside, tried;
static int holding_controller(sinew_data* d, void* user) {
  (void)d, (void)user;
  atomic_store(&inside, 1);
  while (!atomic_load(&tried)) sched_yield();
  return 0;
}
static void* one_step(void* arg) {
  sinew_error err;
  if (sinew_step(arg, 1, &err)) fail_msg("%s", err.msg);
  return NULL;
}

static void concurrent_use_fails_loudly(void** state) {
  (void)state;
  sinew_error err;
  sinew_model* m = load_model("limbs/planar_arm.xml");
  sinew_data* d = sinew_data_new(m, NULL, NULL, &err);
  // a call while another thread's step is under way fails, naming the reason
  sinew_set_controller(d, holding_controller, NULL);
  pthread_t t;
  pthread_create(&t, NULL, one_step, d);
  while (!atomic_load(&inside)) sched_yield();
  assert_int_equal(sinew_step(d, 1, &err), -1);
  assert_msg_has(err, "in use by another call");
  size_t n = sinew_state_size(d);
  void* buf = malloc(n);
  assert_int_equal(sinew_get_state(d, buf, n, &err), -1);
  assert_int_equal(sinew_reset(d, NULL, &err), -1);
  atomic_store(&tried, 1);
  pthread_join(t, NULL);
  assert_int_equal(sinew_steps(d), 1);
  assert_int_equal(sinew_get_state(d, buf, n, &err), 0);
  free(buf);
  sinew_set_controller(d, NULL, NULL);
  assert_int_equal(sinew_reset(d, NULL, &err), 0);
  job jobs[4];
  pthread_t th[4];
  for (int k = 0; k < 4; k++) {
    jobs[k] = (job){d, 0, 0};
    pthread_create(&th[k], NULL, stepper, &jobs[k]);
  }
  int ok = 0, busy = 0;
  for (int k = 0; k < 4; k++) {
    pthread_join(th[k], NULL);
    ok += jobs[k].ok;
    busy += jobs[k].busy;
  }
  print_message("# %d steps taken, %d refused as concurrent\n", ok, busy);
  assert_int_equal(ok + busy, 1600);
  assert_int_equal(sinew_steps(d), ok);  // every step taken counted once: none raced
  // the steps taken are those of one thread's run of as many steps
  sinew_data* ref = sinew_data_new(m, NULL, NULL, &err);
  assert_int_equal(sinew_step(ref, ok, &err), 0);
  assert_memory_equal(sinew_outputs(ref, SINEW_Q), sinew_outputs(d, SINEW_Q), 2 * sizeof(double));
  sinew_data_free(ref);
  sinew_data_free(d);
  sinew_model_free(m);
}

// Low: the recorder: no file outside its folder, rows only of its model's data, .sto headers
// that announce the rows written
static void recorder_misuse(void** state) {
  (void)state;
  sinew_error err;
  assert_int_equal(scratch_dir_make("api-rec"), 0);
  sinew_model* arm = load_model("limbs/planar_arm.xml");
  sinew_model* cat = load_model("limbs/cat_hindlimb.xml");
  sinew_data* d = sinew_data_new(arm, NULL, NULL, &err);
  sinew_data* dc = sinew_data_new(cat, NULL, NULL, &err);
  char dir[256], path[512];
  snprintf(dir, sizeof dir, "%s/rec", scratch_dir);
  sinew_recorder* r = sinew_recorder_open(d, dir, SINEW_RECORD_KINEMATICS | SINEW_RECORD_MUSCLES, 0, &err);
  assert_non_null(r);
  const char* bad[] = {"../x", "a/b", "", ".", "..", "/etc/x"};
  for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
    assert_null(sinew_recorder_extra(r, bad[k], &err));
    assert_msg_has(err, "not a file name");
  }
  snprintf(path, sizeof path, "%s/x", scratch_dir);
  assert_false(file_exists(path));
  sinew_recorder_row(r, d);
  sinew_recorder_row(r, dc);  // another model's data: refused (it overflowed the heap)
  assert_int_equal(sinew_recorder_commit(r, &err), -1);
  assert_msg_has(err, "another model");
  sinew_recorder_free(r);
  snprintf(path, sizeof path, "%s/kinematics.csv", dir);
  assert_false(file_exists(path));
  // .sto without a row count, and with another count than written
  assert_null(sinew_recorder_open(d, dir, SINEW_RECORD_KINEMATICS | SINEW_RECORD_STO, 0, &err));
  assert_msg_has(err, "nrows");
  r = sinew_recorder_open(d, dir, SINEW_RECORD_KINEMATICS | SINEW_RECORD_STO, 3, &err);
  assert_non_null(r);
  sinew_recorder_row(r, d);
  assert_int_equal(sinew_recorder_commit(r, &err), -1);
  assert_msg_has(err, "announce 3 rows, 1 were written");
  sinew_recorder_free(r);
  snprintf(path, sizeof path, "%s/kinematics.sto", dir);
  assert_false(file_exists(path));
  r = sinew_recorder_open(d, dir, SINEW_RECORD_KINEMATICS | SINEW_RECORD_STO, 2, &err);
  sinew_recorder_row(r, d);
  assert_int_equal(sinew_step(d, 1, &err), 0);
  sinew_recorder_row(r, d);
  assert_int_equal(sinew_recorder_commit(r, &err), 0);
  sinew_recorder_free(r);
  char* sto = slurp(path, NULL);
  assert_non_null(sto);
  assert_non_null(strstr(sto, "nRows=2"));
  free(sto);
  sinew_data_free(dc);
  sinew_data_free(d);
  sinew_model_free(cat);
  sinew_model_free(arm);
  assert_int_equal(scratch_dir_remove(), 0);
}

// fuzz_api: a finite but huge torque overflowed ODE's step to NaN, whose assertion left the
// world's threading unfreeable (abort at sinew_data_free); the torque, and a state's far
// positions and speeds, are refused
static void huge_torques_and_speeds_are_refused(void** state) {
  (void)state;
  sinew_error err;
  sinew_model* m = load_model("limbs/planar_arm.xml");
  sinew_data* d = sinew_data_new(m, NULL, NULL, &err);
  size_t n;
  char* good = take_state(d, &n);
  sinew_inputs(d, SINEW_JOINT_TORQUE)[1] = 1e308;
  assert_int_equal(sinew_step(d, 1, &err), -1);
  assert_msg_has(err, "joint 'r_elbow_flex'");
  assert_msg_has(err, "[-1e4, 1e4] N m");
  assert_false(sinew_failed(d));
  sinew_inputs(d, SINEW_JOINT_TORQUE)[1] = 1e4;
  assert_int_equal(sinew_step(d, 1, &err), 0);
  // the first body's position and linear velocity (see failed_and_corrupt_states_are_refused)
  size_t body0 = STATE_HEAD + 24 + 3 * 2 * sizeof(double) + 2 * sizeof(int);
  char* buf = malloc(n);
  size_t at[] = {0, 7};
  for (int k = 0; k < 2; k++) {
    memcpy(buf, good, n);
    double huge = 1e300;
    memcpy(buf + body0 + at[k] * sizeof(double), &huge, sizeof huge);
    assert_int_equal(sinew_set_state(d, buf, n, &err), -1);
    assert_msg_has(err, "body 'r_humerus'");
  }
  // a state's torque too
  memcpy(buf, good, n);
  double tq = -2e4;
  memcpy(buf + STATE_HEAD + 24 + 4 * sizeof(double), &tq, sizeof tq);
  assert_int_equal(sinew_set_state(d, buf, n, &err), -1);
  assert_msg_has(err, "torque");
  free(buf);
  free(good);
  sinew_data_free(d);
  sinew_model_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(no_muscle_limb_runs),
      cmocka_unit_test(failed_and_corrupt_states_are_refused),
      cmocka_unit_test(state_header_is_checked),
      cmocka_unit_test(state_model_identity),
      cmocka_unit_test(excitation_rate_is_limited),
      cmocka_unit_test(angles_and_dt_are_checked),
      cmocka_unit_test(null_arguments_are_errors),
      cmocka_unit_test(controller_misuse),
      cmocka_unit_test(concurrent_use_fails_loudly),
      cmocka_unit_test(recorder_misuse),
      cmocka_unit_test(huge_torques_and_speeds_are_refused),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
