// test_api.c - the public C API (sinew/sinew.h): snapshots continue bit for bit, data are
// independent, errors come back without ending the process, the kinematic drive matches
// moment-arms geometry, reflexes and perturbations do what the reflex file says.
#include <pthread.h>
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

// n steps with a cyclic excitation of every muscle; the trace of q, force and ia after each
static void run_trace(sinew_data* d, int n, double* trace, int width) {
  const sinew_model* m = sinew_data_model(d);
  int nm = sinew_model_count(m, SINEW_MUSCLE), nj = sinew_model_count(m, SINEW_JOINT);
  double* e = sinew_inputs(d, SINEW_EXCITATION);
  sinew_error err;
  for (int k = 0; k < n; k++) {
    double t = sinew_time(d);
    for (int i = 0; i < nm; i++) e[i] = 0.3 + 0.3 * sin(2 * 3.14159265358979 * 1.5 * t + i);
    if (sinew_step(d, 1, &err)) fail_msg("%s", err.msg);
    double* row = trace + (size_t)k * width;
    int c = 0;
    for (int j = 0; j < nj; j++) row[c++] = sinew_outputs(d, SINEW_Q)[j];
    for (int i = 0; i < nm; i++) row[c++] = sinew_outputs(d, SINEW_FORCE)[i];
    for (int i = 0; i < nm; i++) row[c++] = sinew_outputs(d, SINEW_IA)[i];
  }
}

static void state_restores_bit_for_bit(void** state) {
  (void)state;
  const char* limbs[] = {"limbs/planar_arm.xml", "limbs/cat_hindlimb.xml"};
  for (int l = 0; l < 2; l++) {
    sinew_model* m = load_model(limbs[l]);
    int width = sinew_model_count(m, SINEW_JOINT) + 2 * sinew_model_count(m, SINEW_MUSCLE);
    sinew_error err;
    sinew_data* d = sinew_data_new(m, NULL, NULL, &err);
    assert_non_null(d);
    double* a = calloc((size_t)500 * width, sizeof(double));
    double* b = calloc((size_t)500 * width, sizeof(double));
    run_trace(d, 500, a, width);  // 0.5 s
    size_t size = sinew_state_size(d);
    void* snap = malloc(size);
    assert_int_equal(sinew_get_state(d, snap, size, &err), 0);
    run_trace(d, 500, a, width);  // the original continuation
    assert_int_equal(sinew_set_state(d, snap, size, &err), 0);
    assert_near(sinew_time(d), 0.5, 1e-12);
    run_trace(d, 500, b, width);
    assert_memory_equal(a, b, sizeof(double) * 500 * (size_t)width);
    // into another data of the same model
    sinew_data* d2 = sinew_data_new(m, NULL, NULL, &err);
    assert_int_equal(sinew_set_state(d2, snap, size, &err), 0);
    run_trace(d2, 500, b, width);
    assert_memory_equal(a, b, sizeof(double) * 500 * (size_t)width);
    // reset gives a fresh data's run
    double* c = calloc((size_t)500 * width, sizeof(double));
    sinew_data* fresh = sinew_data_new(m, NULL, NULL, &err);
    run_trace(fresh, 500, c, width);
    assert_int_equal(sinew_reset(d, NULL, &err), 0);
    run_trace(d, 500, b, width);
    assert_memory_equal(c, b, sizeof(double) * 500 * (size_t)width);
    print_message("# %s: a %zu-byte state restores bit for bit, in the same and another data; reset = fresh\n",
                  limbs[l], size);
    sinew_data_free(fresh);
    sinew_data_free(d2);
    sinew_data_free(d);
    free(snap);
    free(a);
    free(b);
    free(c);
    sinew_model_free(m);
  }
}

static void data_are_independent(void** state) {
  (void)state;
  sinew_model* m = load_model("limbs/planar_arm.xml");
  int width = sinew_model_count(m, SINEW_JOINT) + 2 * sinew_model_count(m, SINEW_MUSCLE);
  sinew_error err;
  double init[2] = {0.0, 40 * DEG};
  sinew_data* alone1 = sinew_data_new(m, NULL, NULL, &err);
  sinew_data* alone2 = sinew_data_new(m, init, NULL, &err);
  double* r1 = calloc((size_t)400 * width, sizeof(double));
  double* r2 = calloc((size_t)400 * width, sizeof(double));
  run_trace(alone1, 400, r1, width);
  run_trace(alone2, 400, r2, width);
  sinew_data* a = sinew_data_new(m, NULL, NULL, &err);
  sinew_data* b = sinew_data_new(m, init, NULL, &err);
  double* s1 = calloc((size_t)400 * width, sizeof(double));
  double* s2 = calloc((size_t)400 * width, sizeof(double));
  for (int k = 0; k < 400; k++) {  // alternately, one step each
    run_trace(a, 1, s1 + (size_t)k * width, width);
    run_trace(b, 1, s2 + (size_t)k * width, width);
  }
  assert_memory_equal(r1, s1, sizeof(double) * 400 * (size_t)width);
  assert_memory_equal(r2, s2, sizeof(double) * 400 * (size_t)width);
  sinew_data_free(alone1);
  sinew_data_free(alone2);
  sinew_data_free(a);
  sinew_data_free(b);
  free(r1), free(r2), free(s1), free(s2);
  sinew_model_free(m);
}

static int counting_controller(sinew_data* d, void* user) {
  int* calls = user;
  (*calls)++;
  sinew_inputs(d, SINEW_EXCITATION)[3] = 1.0;  // BIClong fully on
  return 0;
}

static void errors_come_back(void** state) {
  (void)state;
  sinew_error err;
  // a bad file: the file and line, and the process goes on
  write_text("/tmp/sinew-api-bad.xml", "<limb name=\"x\" fiber_types=\"" SINEW_ROOT "/muscles/fiber_types.xml\">\n"
                                       "  <body name=\"b\" bogus=\"1\"/>\n</limb>\n");
  assert_null(sinew_load("/tmp/sinew-api-bad.xml", &err));
  assert_string_equal(err.file, "/tmp/sinew-api-bad.xml");
  print_message("# %s:%d: %s\n", err.file, err.line, err.msg);
  assert_int_equal(err.line, 2);
  remove("/tmp/sinew-api-bad.xml");
  // a runaway: the time and the body or muscle; the data is failed until reset
  sinew_model* m = load_model("tests/data/runaway.xml");
  sinew_data* d = sinew_data_new(m, NULL, NULL, &err);
  assert_non_null(d);
  sinew_inputs(d, SINEW_EXCITATION)[0] = 1.0;
  int rc = sinew_step(d, 2000, &err);
  assert_int_equal(rc, -1);
  print_message("# runaway: %s\n", err.msg);
  assert_non_null(strstr(err.msg, "t="));
  assert_true(strstr(err.msg, "body 'lever'") || strstr(err.msg, "muscle 'puller'"));
  assert_true(sinew_failed(d));
  assert_int_equal(sinew_step(d, 1, &err), -1);
  assert_int_equal(sinew_reset(d, NULL, &err), 0);
  assert_false(sinew_failed(d));
  assert_int_equal(sinew_step(d, 10, &err), 0);
  // a non-finite input is an error naming the muscle, not a NaN in the results
  sinew_inputs(d, SINEW_EXCITATION)[0] = NAN;
  assert_int_equal(sinew_step(d, 1, &err), -1);
  assert_non_null(strstr(err.msg, "puller"));
  sinew_data_free(d);
  sinew_model_free(m);
  // a controller per data, with its user pointer
  m = load_model("limbs/planar_arm.xml");
  d = sinew_data_new(m, NULL, NULL, &err);
  int calls = 0;
  sinew_set_controller(d, counting_controller, &calls);
  assert_int_equal(sinew_step(d, 50, &err), 0);
  assert_int_equal(calls, 50);
  assert_near(sinew_outputs(d, SINEW_EXCITATION_USED)[3], 1.0, 0.0);
  assert_true(sinew_outputs(d, SINEW_U_EFF)[3] > 0.1);
  sinew_data_free(d);
  sinew_model_free(m);
}

static void kinematic_drive_matches_geometry(void** state) {
  (void)state;
  sinew_model* m = load_model("limbs/planar_arm.xml");
  sinew_error err;
  sinew_data* d = sinew_data_new(m, NULL, NULL, &err);
  // the elbow at 60 deg moving at 1 rad/s: vmt = -r qd, with r from sinew moment-arms
  double q[2] = {0.0, 60 * DEG}, qd[2] = {0.0, 1.0};
  assert_int_equal(sinew_set_kinematics(d, q, qd, &err), 0);
  assert_int_equal(scratch_dir_make("api"), 0);
  assert_int_equal(run_sinew("moment-arms limbs/planar_arm.xml --joint r_elbow_flex --from 60 --to 60"), 0);
  char p[256];
  snprintf(p, sizeof p, "%s/stdout", scratch_dir);
  csv_table t;
  diag e2;
  assert_int_equal(csv_load(p, &t, &e2), 0);
  int bra = sinew_model_index(m, SINEW_MUSCLE, "BRA");
  assert_near(sinew_outputs(d, SINEW_LMT)[bra], csv_at(&t, 0, csv_col(&t, "BRA.lmt")), 1e-12);
  assert_near(sinew_outputs(d, SINEW_VMT)[bra], -csv_at(&t, 0, csv_col(&t, "BRA.r")), 1e-12);
  csv_free(&t);
  scratch_dir_remove();
  // steps move the muscles, not the limb
  assert_int_equal(sinew_step(d, 100, &err), 0);
  assert_near(sinew_outputs(d, SINEW_Q)[1], 60 * DEG, 0.0);
  assert_near(sinew_time(d), 0.1, 1e-12);
  sinew_data_free(d);
  sinew_model_free(m);
}

// the reflex loop through sinew_run on an arm that is not held (the tonic table lets it fall):
// the loop still opposes the step. The README's experiment, from a held elbow, is test_hold.c's
static double elbow_deflection(sinew_model* m, const char* reflex, double* exc_nopulse_until, double* min_delay_s) {
  const char* dirs[2] = {"/tmp/sinew-api-np", "/tmp/sinew-api-p"};
  double q0[2] = {0.0, 90 * DEG};
  for (int k = 0; k < 2; k++) {
    sinew_run_options o = {.excitation = SINEW_ROOT "/limbs/planar_arm_tonic.csv", .reflex = reflex,
                           .perturb = k ? SINEW_ROOT "/limbs/planar_arm_perturb.csv" : NULL, .out_dir = dirs[k], .q0 = q0};
    sinew_error err;
    if (sinew_run(m, &o, NULL, &err)) fail_msg("%s:%d: %s", err.file, err.line, err.msg);
  }
  csv_table k0, k1, m0, m1;
  diag e;
  char p[128];
  snprintf(p, sizeof p, "%s/kinematics.csv", dirs[0]);
  assert_int_equal(csv_load(p, &k0, &e), 0);
  snprintf(p, sizeof p, "%s/kinematics.csv", dirs[1]);
  assert_int_equal(csv_load(p, &k1, &e), 0);
  snprintf(p, sizeof p, "%s/muscles.csv", dirs[0]);
  assert_int_equal(csv_load(p, &m0, &e), 0);
  snprintf(p, sizeof p, "%s/muscles.csv", dirs[1]);
  assert_int_equal(csv_load(p, &m1, &e), 0);
  int ce = csv_col(&k0, "r_elbow_flex.q");
  double worst = 0;
  for (int r = 0; r < k0.nrow; r++) worst = fmax(worst, fabs(csv_at(&k0, r, ce) - csv_at(&k1, r, ce)));
  // the first row at which a flexor's excitation differs between the runs
  *exc_nopulse_until = 1e9;
  const char* flexors[] = {"BIClong.excitation", "BICshort.excitation", "BRA.excitation"};
  for (int f = 0; f < 3; f++) {
    int c = csv_col(&m0, flexors[f]);
    for (int r = 0; r < m0.nrow; r++)
      if (csv_at(&m0, r, c) != csv_at(&m1, r, c)) {
        *exc_nopulse_until = fmin(*exc_nopulse_until, csv_at(&m0, r, 0));
        break;
      }
  }
  *min_delay_s = 0.025;
  csv_free(&k0), csv_free(&k1), csv_free(&m0), csv_free(&m1);
  int rc = system("rm -rf /tmp/sinew-api-np /tmp/sinew-api-p");
  (void)rc;
  return worst;
}

static void reflex_resists_the_pulse(void** state) {
  (void)state;
  sinew_model* m = load_model("limbs/planar_arm.xml");
  double first_diff, delay;
  double without = elbow_deflection(m, NULL, &first_diff, &delay);
  double with = elbow_deflection(m, SINEW_ROOT "/limbs/planar_arm_reflex.xml", &first_diff, &delay);
  print_message("# elbow deflection by the pulse: %.3f deg without reflexes, %.3f deg with (ratio %.3f); the flexors' "
                "excitation first differs at t = %.3f s (pulse at 0.5 s + 25 ms)\n",
                without / DEG, with / DEG, with / without, first_diff);
  assert_true(with <= 0.8 * without);
  // causality: nothing changes before the pulse reaches the spinal cord and comes back
  assert_true(first_diff >= 0.5 + delay - 0.001 - 1e-9);
  sinew_model_free(m);
}

// a reset puts the spindles back at the fusimotor table's first row, as a fresh data has them
static void reset_rewinds_the_fusimotor_table(void** state) {
  (void)state;
  write_text("/tmp/sinew-api-fus.csv", "t,BIClong.gamma_dynamic,BIClong.gamma_static\n0,200,200\n1,200,200\n");
  sinew_model* m = load_model("limbs/planar_arm.xml");
  sinew_error err;
  sinew_data* d = sinew_data_new(m, NULL, NULL, &err);
  assert_int_equal(sinew_load_fusimotor(d, "/tmp/sinew-api-fus.csv", &err), 0);
  int bic = sinew_model_index(m, SINEW_MUSCLE, "BIClong");
  double ia0 = sinew_outputs(d, SINEW_IA)[bic];
  assert_int_equal(sinew_step(d, 50, &err), 0);
  double ia50 = sinew_outputs(d, SINEW_IA)[bic];
  assert_int_equal(sinew_reset(d, NULL, &err), 0);
  assert_near(sinew_outputs(d, SINEW_IA)[bic], ia0, 0.0);
  assert_int_equal(sinew_step(d, 50, &err), 0);
  assert_near(sinew_outputs(d, SINEW_IA)[bic], ia50, 0.0);
  assert_true(ia0 > 50.0);  // gamma 200/200 drives the primary well above its passive rate
  sinew_data_free(d);
  sinew_model_free(m);
  remove("/tmp/sinew-api-fus.csv");
}

// a data without afferents still steps the reflexes' sources: the same excitations, forces
// and source Ia as with every afferent on
static void reflexes_without_other_afferents(void** state) {
  (void)state;
  sinew_model* m = load_model("limbs/planar_arm.xml");
  sinew_error err;
  sinew_options lean = {.no_afferents = 1};
  sinew_data* full = sinew_data_new(m, NULL, NULL, &err);
  sinew_data* some = sinew_data_new(m, NULL, &lean, &err);
  assert_int_equal(sinew_load_reflexes(full, SINEW_ROOT "/limbs/planar_arm_reflex.xml", &err), 0);
  assert_int_equal(sinew_load_reflexes(some, SINEW_ROOT "/limbs/planar_arm_reflex.xml", &err), 0);
  int bic = sinew_model_index(m, SINEW_MUSCLE, "BIClong");
  for (int k = 0; k < 600; k++) {
    for (int i = 0; i < 6; i++) {
      double u = 0.2 + 0.2 * sin(0.01 * k + i);
      sinew_inputs(full, SINEW_EXCITATION)[i] = u;
      sinew_inputs(some, SINEW_EXCITATION)[i] = u;
    }
    assert_int_equal(sinew_step(full, 1, &err), 0);
    assert_int_equal(sinew_step(some, 1, &err), 0);
    assert_near(sinew_outputs(some, SINEW_IA)[bic], sinew_outputs(full, SINEW_IA)[bic], 0.0);
    assert_near(sinew_outputs(some, SINEW_EXCITATION_USED)[bic], sinew_outputs(full, SINEW_EXCITATION_USED)[bic], 0.0);
    assert_near(sinew_outputs(some, SINEW_FORCE)[bic], sinew_outputs(full, SINEW_FORCE)[bic], 0.0);
  }
  sinew_data_free(full);
  sinew_data_free(some);
  sinew_model_free(m);
}

// two threads, each stepping its own data (the arm, the cat) at once: the same bits as serially
typedef struct {
  sinew_model* m;
  int n, width;
  double* trace;
} job;

static void* run_job(void* arg) {
  job* j = arg;
  sinew_error err;
  sinew_data* d = sinew_data_new(j->m, NULL, NULL, &err);
  if (d) run_trace(d, j->n, j->trace, j->width);
  sinew_data_free(d);
  return NULL;
}

static void threads_match_serial_runs(void** state) {
  (void)state;
  const char* limbs[2] = {"limbs/planar_arm.xml", "limbs/cat_hindlimb.xml"};
  job serial[2], par[2];
  for (int k = 0; k < 2; k++) {
    sinew_model* m = load_model(limbs[k]);
    int width = sinew_model_count(m, SINEW_JOINT) + 2 * sinew_model_count(m, SINEW_MUSCLE);
    serial[k] = (job){m, 800, width, calloc((size_t)800 * width, sizeof(double))};
    par[k] = (job){m, 800, width, calloc((size_t)800 * width, sizeof(double))};
    run_job(&serial[k]);
  }
  pthread_t th[2];
  for (int k = 0; k < 2; k++) assert_int_equal(pthread_create(&th[k], NULL, run_job, &par[k]), 0);
  for (int k = 0; k < 2; k++) pthread_join(th[k], NULL);
  for (int k = 0; k < 2; k++) {
    assert_memory_equal(serial[k].trace, par[k].trace, sizeof(double) * 800 * (size_t)serial[k].width);
    free(serial[k].trace);
    free(par[k].trace);
    sinew_model_free(serial[k].m);
  }
}

// issue 19: taking a state does not change the run that continues from it, and a copy made
// from it continues as the original does, bit for bit (arm and cat, mid-movement)
static void get_state_is_read_only(void** state) {
  (void)state;
  const char* limbs[2] = {"limbs/planar_arm.xml", "limbs/cat_hindlimb.xml"};
  const char* tables[2] = {SINEW_ROOT "/limbs/planar_arm_excitation.csv", SINEW_ROOT "/limbs/cat_walk_excitation.csv"};
  for (int l = 0; l < 2; l++) {
    sinew_model* m = load_model(limbs[l]);
    sinew_error err;
    sinew_data *a = sinew_data_new(m, NULL, NULL, &err), *b = sinew_data_new(m, NULL, NULL, &err),
               *c = sinew_data_new(m, NULL, NULL, &err);
    assert_int_equal(sinew_load_excitation(a, tables[l], &err), 0);
    assert_int_equal(sinew_load_excitation(b, tables[l], &err), 0);
    assert_int_equal(sinew_load_excitation(c, tables[l], &err), 0);
    assert_int_equal(sinew_step(a, 700, &err), 0);
    assert_int_equal(sinew_step(b, 700, &err), 0);
    size_t n = sinew_state_size(a);
    char* buf = malloc(n);
    for (int k = 0; k < 3; k++) assert_int_equal(sinew_get_state(a, buf, n, &err), 0);  // a only
    assert_int_equal(sinew_set_state(c, buf, n, &err), 0);
    free(buf);
    int nj = sinew_model_count(m, SINEW_JOINT), nm = sinew_model_count(m, SINEW_MUSCLE);
    for (int k = 0; k < 300; k++) {
      assert_int_equal(sinew_step(a, 1, &err), 0);
      assert_int_equal(sinew_step(b, 1, &err), 0);
      assert_int_equal(sinew_step(c, 1, &err), 0);
      const int nc = sinew_model_count(m, SINEW_CONTACT), nb = sinew_model_count(m, SINEW_BODY);
      for (sinew_output o = SINEW_Q; o < SINEW_NOUTPUT; o++) {
        int len = o <= SINEW_QD ? nj : o <= SINEW_EXCITATION_USED ? nm : o == SINEW_CONTACT_FORCE ? 3 * nc
                  : o <= SINEW_CONTACT_ON ? nc : 3 * nb;
        const double *x = sinew_outputs(a, o), *y = sinew_outputs(b, o), *z = sinew_outputs(c, o);
        if (memcmp(x, y, sizeof(double) * (size_t)len) || memcmp(x, z, sizeof(double) * (size_t)len))
          fail_msg("%s: output %s differs %d steps after the state", limbs[l], sinew_output_name(o), k + 1);
      }
    }
    sinew_data_free(a);
    sinew_data_free(b);
    sinew_data_free(c);
    sinew_model_free(m);
  }
}

// a state of the cat refused by the arm, with a message naming both models; a state restores
// into a data of a second load of the same file (the model named by its parameters)
static void states_across_models(void** state) {
  (void)state;
  sinew_model *arm = load_model("limbs/planar_arm.xml"), *cat = load_model("limbs/cat_hindlimb.xml"),
              *arm2 = load_model("limbs/planar_arm.xml");
  sinew_error err;
  sinew_data *da = sinew_data_new(arm, NULL, NULL, &err), *dc = sinew_data_new(cat, NULL, NULL, &err),
             *da2 = sinew_data_new(arm2, NULL, NULL, &err);
  size_t nc = sinew_state_size(dc), na = sinew_state_size(da);
  char* buf = malloc(nc > na ? nc : na);
  assert_int_equal(sinew_get_state(dc, buf, nc, &err), 0);
  assert_int_equal(sinew_set_state(da, buf, nc, &err), -1);
  if (!strstr(err.msg, "of 'cat_hindlimb'") || !strstr(err.msg, "this data of 'planar_arm'"))
    fail_msg("%s", err.msg);
  assert_int_equal(sinew_step(da, 100, &err), 0);
  assert_int_equal(sinew_get_state(da, buf, na, &err), 0);
  assert_int_equal(sinew_set_state(da2, buf, na, &err), 0);
  assert_int_equal(sinew_step(da, 50, &err), 0);
  assert_int_equal(sinew_step(da2, 50, &err), 0);
  assert_int_equal(memcmp(sinew_outputs(da, SINEW_Q), sinew_outputs(da2, SINEW_Q), 2 * sizeof(double)), 0);
  free(buf);
  sinew_data_free(da);
  sinew_data_free(dc);
  sinew_data_free(da2);
  sinew_model_free(arm);
  sinew_model_free(cat);
  sinew_model_free(arm2);
}

// The muscle core's path is an argument (sinew_options' path), never the environment: a data
// starts on the path named, refuses an unknown one naming it, and a SINEW_VM_PATH in the
// process's environment changes nothing (the command reads it and passes it on)
static void path_is_an_option_not_the_environment(void** state) {
  (void)state;
  sinew_model* m = load_model("limbs/planar_arm.xml");
  sinew_error err;
  for (int k = 0; sinew_path_name(k); k++) {
    if (!sinew_path_available(k)) continue;
    sinew_options o = {.path = sinew_path_name(k)};
    sinew_data* d = sinew_data_new(m, NULL, &o, &err);
    assert_non_null(d);
    assert_string_equal(sinew_data_path(d), sinew_path_name(k));
    sinew_data_free(d);
  }
  sinew_options bad = {.path = "no-such-path"};
  assert_null(sinew_data_new(m, NULL, &bad, &err));
  assert_non_null(strstr(err.msg, "no-such-path"));
  sinew_data* d0 = sinew_data_new(m, NULL, NULL, &err);
  const char* own = sinew_data_path(d0);
  setenv("SINEW_VM_PATH", strcmp(own, "scalar") ? "scalar" : "no-such-path", 1);
  sinew_data* d1 = sinew_data_new(m, NULL, NULL, &err);
  unsetenv("SINEW_VM_PATH");
  assert_non_null(d1);
  assert_string_equal(sinew_data_path(d1), own);
  sinew_data_free(d0);
  sinew_data_free(d1);
  // the experiments pass it on: a hold on an unknown path is refused as the data is
  double q[2] = {0.0, 0.0}, u[6], tau[2];
  sinew_hold_options ho = {.path = "no-such-path"};
  assert_int_not_equal(sinew_hold(m, q, &ho, u, tau, NULL, &err), 0);
  assert_non_null(strstr(err.msg, "no-such-path"));
  sinew_model_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(get_state_is_read_only), cmocka_unit_test(states_across_models),
      cmocka_unit_test(path_is_an_option_not_the_environment),
      cmocka_unit_test(state_restores_bit_for_bit), cmocka_unit_test(data_are_independent),
      cmocka_unit_test(errors_come_back),           cmocka_unit_test(kinematic_drive_matches_geometry),
      cmocka_unit_test(reflex_resists_the_pulse),   cmocka_unit_test(threads_match_serial_runs),
      cmocka_unit_test(reset_rewinds_the_fusimotor_table), cmocka_unit_test(reflexes_without_other_afferents),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
