// test_api_experiments.c - the public calls that sinew_run, sinew_replay, the recorder and the
// sweep are written with (sinew.h's "building blocks" section): each does what its comment
// says, against the library's own values where one exists; and the tables of inputs, outputs
// and recorder files (sinew.h's X-macros) give the names, units and columns of before.
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "sinew/sinew.h"
#include "test_support.h"

static sinew_model* load_model(const char* rel) {
  char path[1024];
  snprintf(path, sizeof path, "%s/%s", SINEW_ROOT, rel);
  sinew_error err;
  sinew_model* m = sinew_load(path, &err);
  if (!m) fail_msg("%s:%d: %s", err.file, err.line, err.msg);
  return m;
}

static sinew_data* new_data(const sinew_model* m) {
  sinew_error err;
  sinew_data* d = sinew_data_new(m, NULL, NULL, &err);
  if (!d) fail_msg("%s", err.msg);
  return d;
}

static void root_path(char* out, size_t n, const char* rel) { snprintf(out, n, "%s/%s", SINEW_ROOT, rel); }

static void model_identity_and_overrides(void** state) {
  (void)state;
  sinew_model* a = load_model("limbs/planar_arm.xml");
  sinew_model* b = load_model("limbs/planar_arm.xml");
  sinew_model* cat = load_model("limbs/cat_hindlimb.xml");
  assert_true(sinew_model_hash(a) != 0);
  assert_true(sinew_model_hash(a) == sinew_model_hash(b));  // the same file: the same identity
  assert_true(sinew_model_hash(a) != sinew_model_hash(cat));
  assert_true(sinew_model_hash(NULL) == 0);
  assert_int_equal(sinew_model_override_count(a), 0);
  assert_null(sinew_model_override(a, 0, NULL));

  char path[1024];
  root_path(path, sizeof path, "limbs/planar_arm.xml");
  const char* keys[] = {"BIClong.l0t", "r_elbow_flex.damping"};
  const double values[] = {0.21, 0.05};
  sinew_error err;
  sinew_model* o = sinew_load_overrides(path, keys, values, 2, &err);
  if (!o) fail_msg("%s", err.msg);
  assert_int_equal(sinew_model_override_count(o), 2);
  double v = -1;
  assert_string_equal(sinew_model_override(o, 1, &v), "r_elbow_flex.damping");
  assert_true(v == 0.05);
  assert_null(sinew_model_override(o, 2, &v));
  assert_null(sinew_model_override(o, -1, &v));
  assert_true(v == 0.05);  // untouched
  assert_true(sinew_model_hash(o) != sinew_model_hash(a));  // other parameters
  assert_int_equal(sinew_model_override_count(NULL), 0);
  sinew_model_free(o);
  sinew_model_free(a);
  sinew_model_free(b);
  sinew_model_free(cat);
}

static void model_geometry_queries(void** state) {
  (void)state;
  sinew_model* arm = load_model("limbs/planar_arm.xml");
  sinew_model* g = load_model("limbs/cat_hindlimb_ground.xml");
  assert_int_equal(sinew_model_planar(arm), 1);
  assert_int_equal(sinew_model_planar(NULL), -1);
  // the ground cat's pads: mtp_pad on the foot, toe_pad on the digits (the limb file's bodies)
  int k = sinew_model_index(g, SINEW_CONTACT, "mtp_pad");
  assert_true(k >= 0);
  assert_string_equal(sinew_model_name(g, SINEW_BODY, sinew_contact_body(g, k)), "foot");
  k = sinew_model_index(g, SINEW_CONTACT, "toe_pad");
  assert_string_equal(sinew_model_name(g, SINEW_BODY, sinew_contact_body(g, k)), "digits");
  assert_int_equal(sinew_contact_body(g, sinew_model_count(g, SINEW_CONTACT)), -1);
  assert_int_equal(sinew_contact_body(arm, 0), -1);  // no contacts
  // the rigid-tendon fascicle: (lmt - L0T) / cos(pennation)
  for (int i = 0; i < sinew_model_count(arm, SINEW_MUSCLE); i++) {
    sinew_muscle_params p;
    assert_int_equal(sinew_muscle_get_params(arm, i, &p), 0);
    double lmt = p.l0t + 0.9 * p.l0;
    assert_near(sinew_muscle_rigid_fascicle(arm, i, lmt), (lmt - p.l0t) / cos(p.pennation), 1e-15);
  }
  assert_true(isnan(sinew_muscle_rigid_fascicle(arm, -1, 0.3)));
  assert_true(isnan(sinew_muscle_rigid_fascicle(NULL, 0, 0.3)));
  sinew_model_free(arm);
  sinew_model_free(g);
}

// Af per group: in [0, 1], one value per fibre group, rising with the excitation
static void fibre_activation_per_group(void** state) {
  (void)state;
  sinew_model* m = load_model("limbs/planar_arm.xml");
  int nm = sinew_model_count(m, SINEW_MUSCLE), ng = 0;
  for (int i = 0; i < nm; i++) ng += sinew_muscle_fibre_count(m, i);
  assert_true(ng >= nm);
  sinew_data* d = new_data(m);
  double* rest = calloc((size_t)ng + 1, sizeof(double));
  double* on = calloc((size_t)ng + 1, sizeof(double));
  on[ng] = rest[ng] = 12345.0;  // a guard: nothing past the last group is written
  assert_int_equal(sinew_fibre_activation(d, rest), 0);
  double* e = sinew_inputs(d, SINEW_EXCITATION);
  for (int i = 0; i < nm; i++) e[i] = 1.0;
  sinew_error err;
  assert_int_equal(sinew_step(d, 300, &err), 0);
  assert_int_equal(sinew_fibre_activation(d, on), 0);
  for (int g = 0; g < ng; g++) {
    assert_true(rest[g] >= 0.0 && rest[g] <= 1.0);
    assert_true(on[g] >= 0.0 && on[g] <= 1.0);
    assert_true(on[g] > rest[g]);
  }
  assert_true(on[ng] == 12345.0);
  assert_int_equal(sinew_fibre_activation(d, NULL), -1);
  assert_int_equal(sinew_fibre_activation(NULL, on), -1);
  free(rest);
  free(on);
  sinew_data_free(d);
  sinew_model_free(m);
}

// what sinew_excitation_for_step says the step will use is what it used (SINEW_EXCITATION_USED)
static void excitation_for_step_is_the_step_s(void** state) {
  (void)state;
  sinew_model* m = load_model("limbs/planar_arm.xml");
  int nm = sinew_model_count(m, SINEW_MUSCLE);
  sinew_data* d = new_data(m);
  char path[1024];
  sinew_error err;
  root_path(path, sizeof path, "limbs/planar_arm_excitation.csv");
  assert_int_equal(sinew_load_excitation(d, path, &err), 0);
  root_path(path, sizeof path, "limbs/planar_arm_reflex.xml");
  assert_int_equal(sinew_load_reflexes(d, path, &err), 0);
  double* e = calloc(2 * (size_t)nm, sizeof(double));
  double* rate = e + nm;
  for (int k = 0; k < 800; k++) {
    sinew_excitation_for_step(d, e, rate);
    assert_int_equal(sinew_step(d, 1, &err), 0);
    assert_memory_equal(e, sinew_outputs(d, SINEW_EXCITATION_USED), sizeof(double) * (size_t)nm);
    for (int i = 0; i < nm; i++) assert_true(e[i] >= 0.0 && e[i] <= 1.0);
  }
  sinew_excitation_for_step(NULL, e, rate);  // a no-op
  free(e);
  sinew_data_free(d);
  sinew_model_free(m);
}

static void controller_now_is_phase_and_time(void** state) {
  (void)state;
  sinew_model* m = load_model("limbs/cat_treadmill.xml");
  sinew_data* d = new_data(m);
  double tau = 0;
  assert_int_equal(sinew_controller_now(d, &tau), -1);
  assert_true(isnan(tau));
  char path[1024];
  sinew_error err;
  root_path(path, sizeof path, "limbs/cat_stepping.xml");
  assert_int_equal(sinew_load_controller(d, path, &err), 0);
  for (int k = 0; k < 40; k++) {
    int p = sinew_controller_now(d, &tau);
    assert_true(p >= 0 && p < sinew_controller_phase_count(d));
    assert_int_equal(p, sinew_controller_phase(d));
    assert_true(tau == sinew_controller_phase_time(d));
    assert_int_equal(sinew_step(d, 25, &err), 0);
  }
  assert_int_equal(sinew_controller_now(d, NULL), sinew_controller_phase(d));
  assert_int_equal(sinew_controller_now(NULL, &tau), -1);
  sinew_data_free(d);
  sinew_model_free(m);
}

static int stop_now(void* user) {
  ++*(int*)user;
  return 1;
}

static void load_table_with_stop(void** state) {
  (void)state;
  sinew_model* m = load_model("limbs/planar_arm.xml");
  sinew_data* d = new_data(m);
  char path[1024];
  sinew_error err;
  root_path(path, sizeof path, "limbs/planar_arm_excitation.csv");
  assert_true(isnan(sinew_excitation_end(d)));
  int asked = 0;
  assert_int_equal(sinew_load_table(d, SINEW_TABLE_EXCITATION, path, stop_now, &asked, &err), 1);
  assert_true(asked > 0);
  assert_true(isnan(sinew_excitation_end(d)));  // nothing loaded
  assert_int_equal(sinew_load_table(d, SINEW_TABLE_EXCITATION, path, NULL, NULL, &err), 0);
  assert_near(sinew_excitation_end(d), 3.5, 0);  // the table's last row
  // a table of the wrong kind: the loader's error, naming the file
  assert_int_equal(sinew_load_table(d, SINEW_TABLE_FUSIMOTOR, path, NULL, NULL, &err), -1);
  assert_non_null(strstr(err.file, "planar_arm_excitation.csv"));
  root_path(path, sizeof path, "limbs/planar_arm_fusimotor.csv");
  assert_int_equal(sinew_load_table(d, SINEW_TABLE_FUSIMOTOR, path, NULL, NULL, &err), 0);
  root_path(path, sizeof path, "limbs/planar_arm_perturb.csv");
  assert_int_equal(sinew_load_table(d, SINEW_TABLE_PERTURBATION, path, NULL, NULL, &err), 0);
  assert_int_equal(sinew_load_table(d, (sinew_table)7, path, NULL, NULL, &err), -1);
  assert_non_null(strstr(err.msg, "unknown table"));
  assert_int_equal(sinew_load_table(NULL, SINEW_TABLE_EXCITATION, path, NULL, NULL, &err), -1);
  // NULL removes the table
  assert_int_equal(sinew_load_table(d, SINEW_TABLE_EXCITATION, NULL, NULL, NULL, &err), 0);
  assert_true(isnan(sinew_excitation_end(d)));
  sinew_data_free(d);
  sinew_model_free(m);
}

// a data with origin t0 reads its tables at t0 + steps x dt: at step 0 it asks what a data
// without one asks after t0 / dt steps
static void table_origin_shifts_the_tables(void** state) {
  (void)state;
  sinew_model* m = load_model("limbs/planar_arm.xml");
  int nm = sinew_model_count(m, SINEW_MUSCLE);
  sinew_data* a = new_data(m);
  sinew_data* b = new_data(m);
  char path[1024];
  sinew_error err;
  root_path(path, sizeof path, "limbs/planar_arm_excitation.csv");
  assert_int_equal(sinew_load_excitation(a, path, &err), 0);
  assert_int_equal(sinew_load_excitation(b, path, &err), 0);
  assert_true(sinew_table_origin(b) == 0.0);
  assert_int_equal(sinew_set_table_origin(b, NAN, &err), -1);
  assert_true(sinew_table_origin(b) == 0.0);
  const double t0 = (double)700 * sinew_dt(a);
  assert_int_equal(sinew_set_table_origin(b, t0, &err), 0);
  assert_true(sinew_table_origin(b) == t0);
  assert_int_equal(sinew_step(a, 700, &err), 0);
  double* ea = calloc(4 * (size_t)nm, sizeof(double));
  double *ra = ea + nm, *eb = ra + nm, *rb = eb + nm;
  sinew_excitation_for_step(a, ea, ra);
  sinew_excitation_for_step(b, eb, rb);
  assert_memory_equal(ea, eb, sizeof(double) * 2 * (size_t)nm);  // values and rates
  assert_int_equal(sinew_reset(b, NULL, &err), 0);
  assert_true(sinew_table_origin(b) == t0);  // kept by the reset
  assert_true(isnan(sinew_table_origin(NULL)));
  assert_int_equal(sinew_set_table_origin(NULL, 0.0, &err), -1);
  free(ea);
  sinew_data_free(a);
  sinew_data_free(b);
  sinew_model_free(m);
}

static void steps_check_bounds(void** state) {
  (void)state;
  long n = 0, every = 0;
  sinew_error err;
  assert_int_equal(sinew_check_steps(1e-3, 2e-3, 1.0, 0, &n, &every, &err), 0);
  assert_int_equal(n, 1000);
  assert_int_equal(every, 2);
  assert_int_equal(sinew_check_steps(1e-3, 1e-3, 1.0, 0, NULL, NULL, &err), 0);
  assert_int_equal(sinew_check_steps(0.1, 0.1, 1.0, 0, &n, &every, &err), -1);  // past 10 ms
  assert_non_null(strstr(err.msg, "--dt"));
  assert_int_equal(sinew_check_steps(1e-3, 1.5e-3, 1.0, 0, &n, &every, &err), -1);  // not a multiple
  assert_non_null(strstr(err.msg, "--out-dt"));
}

static void kinematics_table(void** state) {
  (void)state;
  sinew_model* m = load_model("limbs/cat_hindlimb.xml");
  int nj = sinew_model_count(m, SINEW_JOINT);
  char path[1024];
  sinew_error err;
  root_path(path, sizeof path, "limbs/cat_walk_kinematics.csv");
  sinew_kinematics* k = NULL;
  int asked = 0;
  assert_int_equal(sinew_kinematics_load(m, path, stop_now, &asked, &k, &err), 1);
  assert_null(k);
  assert_int_equal(sinew_kinematics_load(m, path, NULL, NULL, &k, &err), 0);
  assert_non_null(k);
  double t0 = -1, t1 = -1;
  assert_int_equal(sinew_kinematics_span(k, &t0, &t1), 0);
  assert_near(t0, 0.0, 0);
  assert_near(t1, 2.0, 1e-12);  // two 1 s cycles
  double* q = calloc(4 * (size_t)nj, sizeof(double));
  double *qd = q + nj, *qa = qd + nj, *qb = qa + nj;
  // the first row: hip_flexion -30.460 deg (the file's first data line)
  assert_int_equal(sinew_kinematics_at(k, 0.0, q, qd), 0);
  int hip = sinew_model_index(m, SINEW_JOINT, "hip_flexion");
  assert_true(hip >= 0);
  assert_near(q[hip], -30.460 * SINEW_PI / 180.0, 1e-12);
  assert_true(sinew_kinematics_line(k) > 1);
  // qd is the slope between rows: a centred difference inside one row span agrees
  sinew_kinematics_at(k, 0.5031, q, qd);
  sinew_kinematics_at(k, 0.5032, qa, NULL);
  sinew_kinematics_at(k, 0.5033, qb, NULL);
  for (int j = 0; j < nj; j++) assert_near(qd[j], (qb[j] - q[j]) / 2e-4, 1e-6 * (1 + fabs(qd[j])));
  assert_int_equal(sinew_kinematics_at(NULL, 0.0, q, qd), -1);
  assert_int_equal(sinew_kinematics_span(NULL, &t0, &t1), -1);
  assert_int_equal(sinew_kinematics_line(NULL), 0);
  sinew_kinematics_free(k);
  sinew_kinematics_free(NULL);
  // a bad table names its file
  root_path(path, sizeof path, "limbs/planar_arm_excitation.csv");
  assert_int_equal(sinew_kinematics_load(m, path, NULL, NULL, &k, &err), -1);
  assert_null(k);
  assert_non_null(strstr(err.file, "planar_arm_excitation.csv"));
  free(q);
  sinew_model_free(m);
}

// a film of a data the caller steps: frames at k / fps, staged with the recorder's files
static void film_of_a_stepped_data(void** state) {
  (void)state;
  assert_int_equal(scratch_dir_make("api-film"), 0);
  sinew_model* m = load_model("limbs/planar_arm.xml");
  sinew_data* d = new_data(m);
  sinew_error err;
  char dir[256], cam[1024], frame[512];
  snprintf(dir, sizeof dir, "%s/out", scratch_dir);
  root_path(cam, sizeof cam, "renders/planar_arm.cam");
  sinew_recorder* rec = sinew_recorder_open(d, dir, SINEW_RECORD_KINEMATICS, 0, &err);
  assert_non_null(rec);
  sinew_film* f = (sinew_film*)1;
  // neither movie nor frames: the overlays checked, no film
  sinew_run_options o = {.camera = cam, .show = "ia"};
  assert_int_equal(sinew_film_open(d, &o, 0.2, rec, &f, &err), 0);
  assert_null(f);
  o.show = "iz";
  assert_int_equal(sinew_film_open(d, &o, 0.2, rec, &f, &err), 2);
  assert_non_null(strstr(err.msg, "--show"));
  o = (sinew_run_options){.frames = 1, .fps = 20, .width = 64, .height = 48, .camera = cam};
  assert_int_equal(sinew_film_open(d, &o, 0.2, rec, &f, &err), 0);
  assert_non_null(f);
  assert_int_equal(sinew_film_frames(f), 1);  // t = 0
  for (int k = 0; k < 200; k++) {
    assert_int_equal(sinew_step(d, 1, &err), 0);
    assert_int_equal(sinew_film_step(f, d, &err), 0);
  }
  assert_int_equal(sinew_film_frames(f), 5);  // 0, 0.05, ..., 0.2 s
  assert_int_equal(sinew_film_finish(f, &err), 0);
  snprintf(frame, sizeof frame, "%s/frames/000004.png", dir);
  struct stat st;
  assert_int_not_equal(stat(frame, &st), 0);  // staged: not there before the commit
  sinew_recorder_row(rec, d);
  assert_int_equal(sinew_recorder_commit(rec, &err), 0);
  assert_int_equal(stat(frame, &st), 0);
  sinew_film_free(f);
  sinew_recorder_free(rec);
  // the NULLs
  assert_int_equal(sinew_film_step(NULL, d, &err), 0);
  assert_int_equal(sinew_film_finish(NULL, &err), 0);
  assert_int_equal(sinew_film_frames(NULL), 0);
  sinew_film_free(NULL);
  assert_int_equal(sinew_film_open(NULL, &o, 0.2, NULL, &f, &err), 2);
  sinew_data_free(d);
  sinew_model_free(m);
  assert_int_equal(scratch_dir_remove(), 0);
}

// ---------------------------------------------------------------------------
// the inputs' and outputs' tables (SINEW_INPUT_TABLE, SINEW_OUTPUT_TABLE, SINEW_RECORD_TABLE)

// the enums' values are ABI (Python indexes by them): what they were before the tables
_Static_assert(SINEW_EXCITATION == 0 && SINEW_EXCITATION_RATE == 1 && SINEW_GAMMA_DYNAMIC == 2 &&
                   SINEW_GAMMA_STATIC == 3 && SINEW_JOINT_TORQUE == 4 && SINEW_NINPUT == 5,
               "sinew_input's values");
_Static_assert(SINEW_Q == 0 && SINEW_QD == 1 && SINEW_LMT == 2 && SINEW_VMT == 3 && SINEW_LCE == 4 && SINEW_VCE == 5 &&
                   SINEW_ACE == 6 && SINEW_FORCE == 7 && SINEW_ACTIVATION == 8 && SINEW_U_EFF == 9 && SINEW_IA == 10 &&
                   SINEW_II == 11 && SINEW_IB == 12 && SINEW_POWER == 13 && SINEW_ENERGY == 14 &&
                   SINEW_EXCITATION_USED == 15 && SINEW_CONTACT_FORCE == 16 && SINEW_CONTACT_DEPTH == 17 &&
                   SINEW_CONTACT_ON == 18 && SINEW_GRF == 19 && SINEW_COP == 20 && SINEW_NOUTPUT == 21,
               "sinew_output's values");
_Static_assert(SINEW_RECORD_KINEMATICS == 1 && SINEW_RECORD_MUSCLES == 2 && SINEW_RECORD_AFFERENTS == 4 &&
                   SINEW_RECORD_STO == 8 && SINEW_RECORD_H5 == 16 && SINEW_RECORD_COMPRESS == 32 &&
                   SINEW_RECORD_CONTACTS == 64 && SINEW_RECORD_CONTROLLER == 128,
               "sinew_record's values");

// the names and units the lookups gave before the tables, and every row through every lookup
static void io_tables_round_trip(void** state) {
  (void)state;
  static const char* const out_names[] = {"q", "qd", "lmt", "vmt", "lce", "vce", "ace", "force",
                                          "activation", "u_eff", "ia", "ii", "ib", "power", "energy",
                                          "excitation_used", "contact_force", "contact_depth",
                                          "contact_on", "grf", "cop"};
  static const char* const out_units[] = {"rad", "rad/s", "m",   "m/s", "m",  "m/s", "m/s^2", "N",
                                          "1",   "1",     "pps", "pps", "pps", "W", "J",     "1",
                                          "N",   "m",     "1",   "N",   "m"};
  static const char* const in_names[] = {"excitation", "excitation_rate", "gamma_dynamic", "gamma_static",
                                         "joint_torque"};
  static const char* const in_units[] = {"1", "1/s", "pps", "pps", "N m"};
  assert_int_equal(sinew_output_count(), 21);
  assert_int_equal(sinew_input_count(), 5);
  for (int i = 0; i < sinew_output_count(); i++) {
    const char *name = NULL, *column = NULL, *unit = NULL, *doc = NULL;
    int kind = -1, width = 0;
    assert_int_equal(sinew_output_info(i, &name, &column, &unit, &kind, &width, &doc), 0);
    assert_string_equal(name, out_names[i]);
    assert_string_equal(unit, out_units[i]);
    assert_string_equal(sinew_output_name((sinew_output)i), name);
    assert_string_equal(sinew_output_unit((sinew_output)i), unit);
    assert_true(kind == SINEW_JOINT || kind == SINEW_MUSCLE || kind == SINEW_CONTACT || kind == SINEW_BODY);
    assert_true(width == 1 || width == 3);
    assert_non_null(column);
    assert_true(doc && doc[0]);
    assert_int_equal(kind, i <= SINEW_QD ? SINEW_JOINT : i <= SINEW_EXCITATION_USED ? SINEW_MUSCLE
                           : i <= SINEW_CONTACT_ON ? SINEW_CONTACT : SINEW_BODY);
  }
  for (int i = 0; i < sinew_input_count(); i++) {
    const char *name = NULL, *unit = NULL;
    int kind = -1;
    assert_int_equal(sinew_input_info(i, &name, NULL, &unit, &kind, NULL, NULL), 0);
    assert_string_equal(name, in_names[i]);
    assert_string_equal(unit, in_units[i]);
    assert_string_equal(sinew_input_name((sinew_input)i), name);
    assert_string_equal(sinew_input_unit((sinew_input)i), unit);
    assert_int_equal(kind, i == SINEW_JOINT_TORQUE ? SINEW_JOINT : SINEW_MUSCLE);
  }
  const char* name = "untouched";
  assert_int_equal(sinew_output_info(SINEW_NOUTPUT, &name, NULL, NULL, NULL, NULL, NULL), -1);
  assert_int_equal(sinew_input_info(-1, &name, NULL, NULL, NULL, NULL, NULL), -1);
  assert_string_equal(name, "untouched");
  assert_null(sinew_output_name(SINEW_NOUTPUT));
  assert_null(sinew_input_unit(SINEW_NINPUT));
  // the recorder's flags
  static const char* const rec_names[] = {"kinematics", "muscles", "afferents", "sto",
                                          "h5", "compress", "contacts", "controller"};
  assert_int_equal(sinew_record_count(), 8);
  for (int i = 0; i < sinew_record_count(); i++) {
    int flag = 0;
    const char* doc = NULL;
    assert_int_equal(sinew_record_info(i, &flag, &name, &doc), 0);
    assert_int_equal(flag, 1 << i);
    assert_string_equal(name, rec_names[i]);
    assert_true(doc && doc[0]);
  }
  assert_int_equal(sinew_record_info(8, NULL, NULL, NULL), -1);
}

// the first line of DIR/file
static char* header_of(const char* dir, const char* file) {
  char path[512];
  snprintf(path, sizeof path, "%s/%s", dir, file);
  char* text = slurp(path, NULL);
  if (!text) fail_msg("cannot read %s", path);
  text[strcspn(text, "\n")] = '\0';
  return text;
}

// the recorder's columns, named from the tables, are the ones it wrote before them
static void recorder_columns_unchanged(void** state) {
  (void)state;
  assert_int_equal(scratch_dir_make("api-columns"), 0);
  sinew_model* arm = load_model("limbs/planar_arm.xml");
  sinew_model* walk = load_model("limbs/cat_treadmill.xml");
  sinew_data* a = new_data(arm);
  sinew_data* w = new_data(walk);
  sinew_error err;
  char path[1024], dir_a[256], dir_w[256];
  root_path(path, sizeof path, "limbs/cat_stepping.xml");
  assert_int_equal(sinew_load_controller(w, path, &err), 0);
  snprintf(dir_a, sizeof dir_a, "%s/arm", scratch_dir);
  snprintf(dir_w, sizeof dir_w, "%s/walk", scratch_dir);
  int all = SINEW_RECORD_KINEMATICS | SINEW_RECORD_MUSCLES | SINEW_RECORD_AFFERENTS | SINEW_RECORD_CONTACTS |
            SINEW_RECORD_CONTROLLER;
  sinew_recorder* ra = sinew_recorder_open(a, dir_a, all, 0, &err);
  sinew_recorder* rw = sinew_recorder_open(w, dir_w, all, 0, &err);
  assert_non_null(ra);
  assert_non_null(rw);
  sinew_recorder_row(ra, a);
  sinew_recorder_row(rw, w);
  assert_int_equal(sinew_recorder_commit(ra, &err), 0);
  assert_int_equal(sinew_recorder_commit(rw, &err), 0);
  char* h = header_of(dir_a, "kinematics.csv");
  assert_string_equal(h, "t,r_shoulder_elev.q,r_shoulder_elev.qd,r_elbow_flex.q,r_elbow_flex.qd");
  free(h);
  h = header_of(dir_a, "muscles.csv");
  const char* tri = "t,TRIlong.excitation,TRIlong.lmt,TRIlong.vmt,TRIlong.lce,TRIlong.vce,TRIlong.ace,"
                    "TRIlong.lce_norm,TRIlong.vce_norm,TRIlong.force,TRIlong.force_norm,TRIlong.u_eff,"
                    "TRIlong.activation,TRIlong.power,TRIlong.energy,TRIlong.af_slow,TRIlong.af_fast,";
  assert_memory_equal(h, tri, strlen(tri));
  free(h);
  h = header_of(dir_a, "afferents.csv");
  assert_memory_equal(h, "t,TRIlong.ia,TRIlong.ii,TRIlong.ib,", strlen("t,TRIlong.ia,TRIlong.ii,TRIlong.ib,"));
  free(h);
  h = header_of(dir_w, "contacts.csv");
  assert_string_equal(h, "t,mtp_pad.fx,mtp_pad.fy,mtp_pad.depth,mtp_pad.on,toe_pad.fx,toe_pad.fy,toe_pad.depth,"
                         "toe_pad.on,foot.grf_x,foot.grf_y,foot.cop_x,digits.grf_x,digits.grf_y,digits.cop_x");
  free(h);
  h = header_of(dir_w, "controller.csv");
  assert_string_equal(h, "t,phase,phase_time");
  free(h);
  sinew_recorder_free(ra);
  sinew_recorder_free(rw);
  sinew_data_free(a);
  sinew_data_free(w);
  sinew_model_free(arm);
  sinew_model_free(walk);
  assert_int_equal(scratch_dir_remove(), 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(model_identity_and_overrides),
      cmocka_unit_test(model_geometry_queries),
      cmocka_unit_test(fibre_activation_per_group),
      cmocka_unit_test(excitation_for_step_is_the_step_s),
      cmocka_unit_test(controller_now_is_phase_and_time),
      cmocka_unit_test(load_table_with_stop),
      cmocka_unit_test(table_origin_shifts_the_tables),
      cmocka_unit_test(steps_check_bounds),
      cmocka_unit_test(kinematics_table),
      cmocka_unit_test(film_of_a_stepped_data),
      cmocka_unit_test(io_tables_round_trip),
      cmocka_unit_test(recorder_columns_unchanged),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
