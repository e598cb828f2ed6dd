// test_controller.c - the locomotor controller (sinew_load_controller): its file's errors
// name file, line and field; drives follow their tables over time in phase; rules move the
// phase at the first instant their condition holds (joints, delayed afferents with the
// reflexes' delay, contacts, time); a phase's reflex loop is exactly a --reflex loop; the
// phase is part of the state and restarts with a reset; controller.csv records it; limb files
// that derive from another, and the belt and sled override keys.
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "limb.h"
#include "sinew/sinew.h"
#include "test_support.h"

#define DEG (3.14159265358979323846 / 180.0)

static int setup(void** state) {
  (void)state;
  return scratch_dir_make("controller");
}

static int teardown(void** state) {
  (void)state;
  return scratch_dir_remove();
}

static sinew_model* model(const char* limb) {
  sinew_error err;
  char path[512];
  snprintf(path, sizeof path, "%s/%s", SINEW_ROOT, limb);
  sinew_model* m = sinew_load(path, &err);
  if (!m) fail_msg("%s", err.msg);
  return m;
}

static sinew_data* data(const sinew_model* m) {
  sinew_error err;
  sinew_data* d = sinew_data_new(m, NULL, NULL, &err);
  if (!d) fail_msg("%s", err.msg);
  return d;
}

static const char* file(const char* name, const char* text) {
  static char path[160];
  snprintf(path, sizeof path, "%s/%s", scratch_dir, name);
  write_text(path, text);
  return path;
}

static void load(sinew_data* d, const char* path) {
  sinew_error err;
  if (sinew_load_controller(d, path, &err)) fail_msg("%s", err.msg);
}

// every bad file: -1, the message names the line and the field, and no controller is left
static void bad_files_name_line_and_field(void** state) {
  (void)state;
  sinew_model* m = model("limbs/planar_arm.xml");
  sinew_data* d = data(m);
  static const struct {
    const char* text;
    int line;
    const char* says;
  } bad[] = {
      {"<controller>\n</controller>\n", 1, "no <phase>"},
      {"<reflexes/>\n", 1, "must be <controller>"},
      {"<controller>\n<phase name=\"a\">\n<drive muscles=\"nope\" level=\"0.1\"/>\n</phase>\n</controller>\n", 3,
       "no muscle 'nope'"},
      {"<controller>\n<phase name=\"a\">\n<drive muscles=\"BIClong\" level=\"1.5\"/>\n</phase>\n</controller>\n", 3,
       "field 'level'"},
      {"<controller>\n<phase name=\"a\">\n<drive muscles=\"BIClong\" t=\"0 0.2 0.1\" u=\"0 1 0\"/>\n</phase>\n"
       "</controller>\n",
       3, "must increase"},
      {"<controller>\n<phase name=\"a\">\n<drive muscles=\"BIClong\" t=\"0 0.2\" u=\"0\"/>\n</phase>\n</controller>\n", 3,
       "1 values for 2 times"},
      {"<controller>\n<phase name=\"a\">\n<drive muscles=\"BIClong TRIlong BIClong\" level=\"0.2\"/>\n</phase>\n"
       "</controller>\n",
       3, "drives 'BIClong' twice"},
      {"<controller>\n<phase name=\"a\">\n<transition to=\"b\"><time above=\"1\"/></transition>\n</phase>\n"
       "</controller>\n",
       3, "no phase 'b'"},
      {"<controller>\n<phase name=\"a\">\n<transition to=\"a\">\n<joint name=\"r_elbow_flex\" above=\"1\" "
       "below=\"2\"/>\n</transition>\n</phase>\n</controller>\n",
       4, "exactly one of 'above' and 'below'"},
      {"<controller>\n<phase name=\"a\">\n<transition to=\"a\">\n<joint name=\"knee\" above=\"1\"/>\n</transition>\n"
       "</phase>\n</controller>\n",
       4, "no joint 'knee'"},
      {"<controller>\n<phase name=\"a\">\n<transition to=\"a\">\n<contact names=\"paw\" touching=\"1\"/>\n"
       "</transition>\n</phase>\n</controller>\n",
       4, "no contact 'paw'"},
      {"<controller>\n<phase name=\"a\">\n<transition to=\"a\">\n<afferent muscles=\"BIClong\" type=\"ic\" "
       "above=\"1\"/>\n</transition>\n</phase>\n</controller>\n",
       4, "'ic' is not ia, ii or ib"},
      {"<controller>\n<phase name=\"a\">\n<transition to=\"a\" when=\"xor\"><time above=\"1\"/></transition>\n</phase>\n"
       "</controller>\n",
       3, "field 'when'"},
      {"<controller>\n<phase name=\"a\">\n<transition to=\"a\"/>\n</phase>\n</controller>\n", 3, "no condition"},
      {"<controller>\n<phase name=\"a\"/>\n<phase name=\"a\"/>\n</controller>\n", 3, "a second phase 'a'"},
      {"<controller initial=\"z\">\n<phase name=\"a\"/>\n</controller>\n", 1, "field 'initial'"},
      {"<controller>\n<phase name=\"a\">\n<reflex from=\"BIClong\" afferent=\"ia\" to=\"BIClong\" gain=\"3\" "
       "delay=\"0.02\"/>\n</phase>\n</controller>\n",
       3, "gain"},
      {"<controller>\n<phase name=\"a\">\n<walk/>\n</phase>\n</controller>\n", 3, "unknown element <walk>"},
      {"<controller>\n<phase name=\"a\">\n<transition to=\"a\"><time above=\"1\"/></transition>\n</phase>\n"
       "</controller>\n",
       3, "moving to itself"},
      {"<controller>\n<phase name=\"a\">\n<transition to=\"b\">\n<afferent muscles=\"BIClong\" type=\"ia\" "
       "delay=\"-0.5\" above=\"1\"/>\n</transition>\n</phase>\n<phase name=\"b\"/>\n</controller>\n",
       4, "<afferent> field 'delay'"},
      {"<controller>\n<phase name=\"a\">\n<transition to=\"b\">\n<force muscles=\"BIClong\" below=\"1e9\"/>\n"
       "</transition>\n</phase>\n<phase name=\"b\"/>\n</controller>\n",
       4, "field 'below': 1e+09"},
  };
  for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
    char name[32];
    snprintf(name, sizeof name, "bad%zu.xml", k);
    const char* p = file(name, bad[k].text);
    sinew_error err = {0};
    if (sinew_load_controller(d, p, &err) != -1) fail_msg("bad file %zu was taken", k);
    if (!strstr(err.msg, bad[k].says)) fail_msg("bad file %zu: '%s' lacks '%s'", k, err.msg, bad[k].says);
    if (err.line != bad[k].line) fail_msg("bad file %zu: line %d, want %d (%s)", k, err.line, bad[k].line, err.msg);
    if (!strstr(err.file, name)) fail_msg("bad file %zu: the error names '%s'", k, err.file);
    assert_int_equal(sinew_controller_phase_count(d), 0);
    assert_int_equal(sinew_controller_phase(d), -1);
  }
  sinew_data_free(d);
  sinew_model_free(m);
}

// a table drive is linear in the time since the phase began (with its slope as the rate),
// held past its ends; muscles the controller drives get 0 in phases that do not drive them,
// and the others keep the excitation written
static void drives_follow_time_in_phase(void** state) {
  (void)state;
  sinew_model* m = model("limbs/planar_arm.xml");
  sinew_data* d = data(m);
  const char* p = file("drive.xml",
                       "<controller initial=\"a\">\n"
                       "  <phase name=\"a\">\n"
                       "    <drive muscles=\"BIClong BICshort\" t=\"0.01 0.05\" u=\"0.1 0.5\"/>\n"
                       "    <transition to=\"b\"><time above=\"0.08\"/></transition>\n"
                       "  </phase>\n"
                       "  <phase name=\"b\">\n"
                       "    <drive muscles=\"TRIlong\" level=\"0.3\"/>\n"
                       "  </phase>\n"
                       "</controller>\n");
  load(d, p);
  const sinew_model* mm = sinew_data_model(d);
  int bic = sinew_model_index(mm, SINEW_MUSCLE, "BIClong"), tri = sinew_model_index(mm, SINEW_MUSCLE, "TRIlong"),
      brachialis = sinew_model_index(mm, SINEW_MUSCLE, "BRA");
  sinew_inputs(d, SINEW_EXCITATION)[brachialis] = 0.25;
  sinew_error err;
  const double* used = sinew_outputs(d, SINEW_EXCITATION_USED);
  for (int k = 0; k < 120; k++) {
    double tau = k * 1e-3;
    int phase = sinew_controller_phase(d);
    assert_int_equal(phase, k <= 80 ? 0 : 1);  // time in a exceeds 0.08 s at step 81
    assert_int_equal(sinew_step(d, 1, &err), 0);
    double want_bic = phase == 1 ? 0.0 : tau <= 0.01 ? 0.1 : tau >= 0.05 ? 0.5 : 0.1 + (tau - 0.01) * 10.0;
    assert_near(used[bic], want_bic, 1e-12);
    assert_near(used[tri], phase == 1 ? 0.3 : 0.0, 0.0);
    assert_near(used[brachialis], 0.25, 0.0);
    // the rate is the table's slope inside its span
    if (phase == 0 && tau > 0.0105 && tau < 0.0495) assert_near(sinew_inputs(d, SINEW_EXCITATION_RATE)[bic], 10.0, 1e-9);
  }
  assert_near(sinew_controller_phase_time(d), (120 - 81) * 1e-3, 1e-12);
  assert_string_equal(sinew_controller_phase_name(d, 1), "b");
  // a reset restarts the initial phase at t = 0
  assert_int_equal(sinew_reset(d, NULL, &err), 0);
  assert_int_equal(sinew_controller_phase(d), 0);
  assert_near(sinew_controller_phase_time(d), 0.0, 0.0);
  sinew_data_free(d);
  sinew_model_free(m);
}

// a table's slope is the excitation rate from the phase's first step (the --excitation table's
// rule), after a transition too; removing the controller puts the muscles it drove back at 0
static void ramp_rate_at_onset_and_unload(void** state) {
  (void)state;
  sinew_model* m = model("limbs/planar_arm.xml");
  sinew_data* d = data(m);
  load(d, file("ramp.xml",
               "<controller>\n<phase name=\"a\"><drive muscles=\"BIClong\" t=\"0 0.1\" u=\"0 1\"/>\n"
               "<transition to=\"b\"><time above=\"0.0045\"/></transition></phase>\n"
               "<phase name=\"b\"><drive muscles=\"BIClong\" t=\"0 0.1\" u=\"0.5 0.6\"/></phase>\n</controller>\n"));
  int bic = sinew_model_index(m, SINEW_MUSCLE, "BIClong");
  sinew_error err;
  const double* rate = sinew_inputs(d, SINEW_EXCITATION_RATE);
  const double* used = sinew_outputs(d, SINEW_EXCITATION_USED);
  assert_int_equal(sinew_step(d, 1, &err), 0);
  assert_near(rate[bic], 10.0, 1e-12);  // the first step ramps
  assert_near(used[bic], 0.0, 0.0);
  assert_int_equal(sinew_step(d, 5, &err), 0);  // the sixth step is b's first
  assert_near(used[bic], 0.5, 0.0);
  assert_near(rate[bic], 1.0, 1e-12);
  assert_int_equal(sinew_load_controller(d, NULL, &err), 0);
  assert_near(sinew_inputs(d, SINEW_EXCITATION)[bic], 0.0, 0.0);
  assert_near(rate[bic], 0.0, 0.0);
  assert_int_equal(sinew_step(d, 1, &err), 0);
  assert_near(used[bic], 0.0, 0.0);
  sinew_data_free(d);
  sinew_model_free(m);
}

// a callback controller inside a step sees the phase that step runs in (one move per step)
static int record_phase(sinew_data* d, void* user) {
  int* seen = user;
  seen[seen[0] + 1] = sinew_controller_phase(d);
  seen[0]++;
  return 0;
}

static void callback_sees_the_step_phase(void** state) {
  (void)state;
  sinew_model* m = model("limbs/planar_arm.xml");
  sinew_data* d = data(m);
  load(d, file("chain.xml",
               "<controller>\n<phase name=\"a\"><transition to=\"b\"><time above=\"-1\"/></transition></phase>\n"
               "<phase name=\"b\"><transition to=\"c\"><time above=\"-1\"/></transition></phase>\n"
               "<phase name=\"c\"><transition to=\"a\"><time above=\"-1\"/></transition></phase>\n</controller>\n"));
  int seen[8] = {0};
  sinew_set_controller(d, record_phase, seen);
  sinew_error err;
  assert_int_equal(sinew_step(d, 6, &err), 0);
  const int want[6] = {1, 2, 0, 1, 2, 0};
  assert_int_equal(seen[0], 6);
  for (int k = 0; k < 6; k++) assert_int_equal(seen[k + 1], want[k]);
  sinew_data_free(d);
  sinew_model_free(m);
}

// all / any, summed forces, time below, touching="0"
static void conditions_combine(void** state) {
  (void)state;
  sinew_model* m = model("limbs/planar_arm.xml");
  sinew_data* ref = data(m);
  sinew_data* d = data(m);
  sinew_error err;
  const char* drive = "<drive muscles=\"BIClong BICshort\" level=\"0.5\"/>";
  char text[1024];
  snprintf(text, sizeof text, "<controller>\n<phase name=\"a\">%s</phase>\n</controller>\n", drive);
  load(ref, file("ref.xml", text));
  int b1 = sinew_model_index(m, SINEW_MUSCLE, "BIClong"), b2 = sinew_model_index(m, SINEW_MUSCLE, "BICshort");
  enum { N = 300 };
  static double fsum[N + 1];
  for (int k = 0; k <= N; k++) {
    const double* f = sinew_outputs(ref, SINEW_FORCE);
    fsum[k] = f[b1] + f[b2];
    if (k < N) assert_int_equal(sinew_step(ref, 1, &err), 0);
  }
  double thr = 0.5 * (fsum[0] + fsum[N]);
  assert_true(fsum[N] > fsum[0] + 1.0);
  // a -> b when the summed force passes thr OR the phase is older than 10 s (never here);
  // b -> c when 20 ms < time < 25 ms, both (AND)
  snprintf(text, sizeof text,
           "<controller>\n<phase name=\"a\">%s<transition to=\"b\" when=\"any\"><force muscles=\"BIClong BICshort\" "
           "above=\"%.17g\"/><time above=\"10\"/></transition></phase>\n"
           "<phase name=\"b\">%s<transition to=\"c\"><time above=\"0.0195\"/><time below=\"0.025\"/></transition>"
           "</phase>\n<phase name=\"c\">%s</phase>\n</controller>\n",
           drive, thr, drive, drive);
  load(d, file("any.xml", text));
  int first = -1;
  for (int k = 0; k <= N; k++) {
    if (first < 0 && fsum[k] > thr) first = k;
    int want = first < 0 ? 0 : k - first < 20 ? 1 : 2;
    assert_int_equal(sinew_controller_phase(d), want);
    assert_near(sinew_outputs(d, SINEW_FORCE)[b1] + sinew_outputs(d, SINEW_FORCE)[b2], fsum[k], 0.0);
    if (k < N) assert_int_equal(sinew_step(d, 1, &err), 0);
  }
  assert_true(first > 0 && first + 20 < N);
  sinew_data_free(d);
  sinew_data_free(ref);
  sinew_model_free(m);
  // touching="0": the cat starts in the air, so the rule holds at t = 0
  sinew_model* cat = model("limbs/cat_treadmill.xml");
  sinew_data* c = data(cat);
  load(c, file("air.xml", "<controller>\n<phase name=\"ground\"><transition to=\"air\"><contact names=\"mtp_pad "
                          "toe_pad\" touching=\"0\"/></transition></phase>\n<phase name=\"air\"/>\n</controller>\n"));
  assert_int_equal(sinew_controller_phase(c), 1);
  // a state of one controller does not restore under another of the same shape
  size_t n = sinew_state_size(c);
  char* snap = malloc(n);
  assert_int_equal(sinew_get_state(c, snap, n, &err), 0);
  load(c, file("air2.xml", "<controller>\n<phase name=\"ground\"><transition to=\"air\"><contact names=\"mtp_pad\" "
                           "touching=\"0\"/></transition></phase>\n<phase name=\"air\"/>\n</controller>\n"));
  assert_int_equal(sinew_state_size(c), n);
  assert_int_equal(sinew_set_state(c, snap, n, &err), -1);
  assert_non_null(strstr(err.msg, "another controller"));
  free(snap);
  sinew_data_free(c);
  sinew_model_free(cat);
}

// a joint rule moves at the first instant whose angle is past the threshold (the arm falls
// with its muscles quiet: the same motion with and without a controller that drives nothing)
static void joint_rule_moves_at_the_first_instant_past(void** state) {
  (void)state;
  sinew_model* m = model("limbs/planar_arm.xml");
  sinew_data* ref = data(m);
  sinew_data* d = data(m);
  int elbow = sinew_model_index(m, SINEW_JOINT, "r_elbow_flex");
  sinew_error err;
  double q0 = sinew_outputs(ref, SINEW_Q)[elbow];
  assert_int_equal(sinew_step(ref, 200, &err), 0);
  double q200 = sinew_outputs(ref, SINEW_Q)[elbow];
  assert_true(fabs(q200 - q0) > 0.05);  // it moves
  double thr = 0.5 * (q0 + q200);
  char text[512];
  snprintf(text, sizeof text,
           "<controller>\n<phase name=\"held\">\n<transition to=\"moved\">\n<joint name=\"r_elbow_flex\" %s=\"%.17g\"/>\n"
           "</transition>\n</phase>\n<phase name=\"moved\"/>\n</controller>\n",
           q200 > q0 ? "above" : "below", thr / DEG);
  load(d, file("joint.xml", text));
  assert_int_equal(sinew_reset(ref, NULL, &err), 0);
  int first = -1;
  for (int k = 0; k <= 200; k++) {
    double q = sinew_outputs(ref, SINEW_Q)[elbow];
    int past = q200 > q0 ? q > thr : q < thr;
    if (past && first < 0) first = k;
    assert_int_equal(sinew_controller_phase(d), first >= 0 ? 1 : 0);
    assert_near(sinew_outputs(d, SINEW_Q)[elbow], q, 0.0);
    if (k < 200) {
      assert_int_equal(sinew_step(ref, 1, &err), 0);
      assert_int_equal(sinew_step(d, 1, &err), 0);
    }
  }
  assert_true(first > 0);
  sinew_data_free(d);
  sinew_data_free(ref);
  sinew_model_free(m);
}

// an afferent rule reads the summed rates d = max(1, round(delay/dt)) steps back (the reflex
// delay), and a phase's reflex loop excites exactly as the same --reflex loop does
static void afferent_rule_and_loops_are_the_reflexes(void** state) {
  (void)state;
  sinew_model* m = model("limbs/planar_arm.xml");
  sinew_data* ref = data(m);
  sinew_data* d = data(m);
  sinew_error err;
  int bic = sinew_model_index(m, SINEW_MUSCLE, "BIClong"), tri = sinew_model_index(m, SINEW_MUSCLE, "TRIlong");
  const char* rx = file("rx.xml",
                        "<reflexes><reflex from=\"TRIlong\" afferent=\"ia\" to=\"TRIlong\" gain=\"0.004\" delay=\"0.02\" "
                        "threshold=\"5\"/></reflexes>\n");
  if (sinew_load_reflexes(ref, rx, &err)) fail_msg("%s", err.msg);
  // the reference's Ia history (reflex on): where their sum crosses 30 pps, 20 ms back
  enum { N = 400, D = 20 };
  static double ia_sum[N + 1];
  static double force[N + 1];
  for (int k = 0; k <= N; k++) {
    const double* ia = sinew_outputs(ref, SINEW_IA);
    ia_sum[k] = ia[bic] + ia[tri];
    force[k] = sinew_outputs(ref, SINEW_FORCE)[tri];
    sinew_inputs(ref, SINEW_EXCITATION)[bic] = 0.3;
    if (k < N) assert_int_equal(sinew_step(ref, 1, &err), 0);
  }
  double lo = 1e300, hi = -1e300;
  for (int k = 0; k <= N; k++) {
    if (ia_sum[k] < lo) lo = ia_sum[k];
    if (ia_sum[k] > hi) hi = ia_sum[k];
  }
  assert_true(hi - lo > 1.0);
  double thr = 0.5 * (ia_sum[0] + hi);  // crossed upwards after the start
  assert_true(hi > ia_sum[0] + 1.0);
  char text[1024];
  snprintf(text, sizeof text,
           "<controller>\n<phase name=\"a\">\n"
           "<reflex from=\"TRIlong\" afferent=\"ia\" to=\"TRIlong\" gain=\"0.004\" delay=\"0.02\" threshold=\"5\"/>\n"
           "<transition to=\"b\">\n<afferent muscles=\"BIClong TRIlong\" type=\"ia\" delay=\"0.02\" %s=\"%.17g\"/>\n"
           "</transition>\n</phase>\n"
           "<phase name=\"b\">\n"
           "<reflex from=\"TRIlong\" afferent=\"ia\" to=\"TRIlong\" gain=\"0.004\" delay=\"0.02\" threshold=\"5\"/>\n"
           "</phase>\n</controller>\n",
           "above", thr);
  load(d, file("aff.xml", text));
  int first = -1;
  for (int k = 0; k <= N; k++) {
    long j = k - D < 0 ? 0 : k - D;
    int past = ia_sum[j] > thr;
    if (past && first < 0) first = k;
    assert_int_equal(sinew_controller_phase(d), first >= 0 ? 1 : 0);
    // the loops of both phases are the reflex file's: the same force, bit for bit
    assert_near(sinew_outputs(d, SINEW_FORCE)[tri], force[k], 0.0);
    sinew_inputs(d, SINEW_EXCITATION)[bic] = 0.3;
    if (k < N) assert_int_equal(sinew_step(d, 1, &err), 0);
  }
  if (first <= D) fail_msg("first %d: ia %g -> %g (thr %g, range %g..%g)", first, ia_sum[0], ia_sum[N], thr, lo, hi);
  sinew_data_free(d);
  sinew_data_free(ref);
  sinew_model_free(m);
}

// on the ground: the swing ends at the first instant a pad touches; the phase, its onset and
// the delay lines are in the state, which restores bit for bit
static void contact_rule_and_state(void** state) {
  (void)state;
  sinew_model* m = model("limbs/cat_treadmill.xml");
  sinew_data* d = data(m);
  sinew_error err;
  load(d, file("touch.xml",
               "<controller initial=\"swing\">\n"
               "<phase name=\"swing\">\n<drive muscles=\"sol mg\" level=\"0.1\"/>\n"
               "<transition to=\"stance\"><contact names=\"mtp_pad toe_pad\" touching=\"1\"/></transition>\n</phase>\n"
               "<phase name=\"stance\">\n<drive muscles=\"sol mg lg plan\" level=\"0.2\"/>\n"
               "<reflex from=\"sol\" afferent=\"ib\" to=\"sol\" gain=\"0.0005\" delay=\"0.03\"/>\n"
               "<transition to=\"swing\"><time above=\"0.3\"/><afferent muscles=\"sol\" type=\"ib\" delay=\"0.03\" "
               "below=\"1e5\"/></transition>\n</phase>\n"
               "</controller>\n"));
  int nc = sinew_model_count(m, SINEW_CONTACT);
  assert_int_equal(nc, 2);
  const double* on = sinew_outputs(d, SINEW_CONTACT_ON);
  int touched = -1;
  for (int k = 0; k < 400 && touched < 0; k++) {
    int any = on[0] > 0.5 || on[1] > 0.5;
    assert_int_equal(sinew_controller_phase(d), any ? 1 : 0);
    if (any) touched = k;
    else assert_int_equal(sinew_step(d, 1, &err), 0);
  }
  assert_true(touched > 0);  // it starts 5 mm above the ground
  assert_int_equal(sinew_step(d, 150, &err), 0);
  size_t n = sinew_state_size(d);
  char* snap = malloc(n);
  assert_int_equal(sinew_get_state(d, snap, n, &err), 0);
  enum { AFTER = 600 };
  static int phase_a[AFTER];
  static double force_a[AFTER];
  int sol = sinew_model_index(m, SINEW_MUSCLE, "sol"), moves = 0;
  for (int k = 0; k < AFTER; k++) {
    phase_a[k] = sinew_controller_phase(d);
    force_a[k] = sinew_outputs(d, SINEW_FORCE)[sol];
    moves += k > 0 && phase_a[k] != phase_a[k - 1];
    assert_int_equal(sinew_step(d, 1, &err), 0);
  }
  assert_true(moves >= 1);  // the stance's time rule fired after the snapshot
  assert_int_equal(sinew_set_state(d, snap, n, &err), 0);
  for (int k = 0; k < AFTER; k++) {
    assert_int_equal(sinew_controller_phase(d), phase_a[k]);
    assert_near(sinew_outputs(d, SINEW_FORCE)[sol], force_a[k], 0.0);
    assert_int_equal(sinew_step(d, 1, &err), 0);
  }
  // a data without the controller refuses the state
  sinew_data* bare = data(m);
  assert_int_equal(sinew_set_state(bare, snap, n, &err), -1);
  free(snap);
  sinew_data_free(bare);
  sinew_data_free(d);
  sinew_model_free(m);
}

// sinew run --controller writes controller.csv: t, phase, phase_time, one row per instant
static void run_writes_controller_csv(void** state) {
  (void)state;
  const char* p = file("tick.xml",
                       "<controller>\n<phase name=\"a\"><transition to=\"b\"><time above=\"0.0195\"/></transition></phase>\n"
                       "<phase name=\"b\"><transition to=\"a\"><time above=\"0.0095\"/></transition></phase>\n"
                       "</controller>\n");
  char args[512];
  snprintf(args, sizeof args, "run limbs/planar_arm.xml --duration 0.1 --no-sto --controller %s --out %s/run", p,
           scratch_dir);
  assert_int_equal(run_sinew(args), 0);
  char path[256];
  snprintf(path, sizeof path, "%s/run/controller.csv", scratch_dir);
  csv_table t;
  diag e;
  if (csv_load(path, &t, &e)) fail_msg("%s", e.msg);
  assert_int_equal(t.ncol, 3);
  assert_string_equal(t.name[0], "t");
  assert_string_equal(t.name[1], "phase");
  assert_string_equal(t.name[2], "phase_time");
  assert_int_equal(t.nrow, 101);
  // a for 20 ms (rows 0..19), b for 10 (20..29), a again at row 30
  for (int r = 0; r < t.nrow; r++) {
    int cycle = r % 30;
    double want_phase = cycle < 20 ? 0 : 1, want_time = (cycle < 20 ? cycle : cycle - 20) * 1e-3;
    assert_near(t.value[r * 3 + 1], want_phase, 0.0);
    assert_near(t.value[r * 3 + 2], want_time, 1e-12);
  }
  csv_free(&t);
  // a bad file: exit 2, its line named, nothing written
  p = file("broken.xml", "<controller>\n<phase name=\"a\">\n<drive muscles=\"x\" level=\"0\"/>\n</phase>\n</controller>\n");
  snprintf(args, sizeof args, "run limbs/planar_arm.xml --duration 0.1 --controller %s --out %s/bad", p, scratch_dir);
  assert_int_equal(run_sinew(args), 2);
  assert_stderr_has("broken.xml:3");
  snprintf(path, sizeof path, "%s/bad", scratch_dir);
  assert_false(file_exists(path));
}

// a sweep's controller column: each row's run has its own controller (relative to SWEEP.csv)
static void sweep_takes_a_controller_column(void** state) {
  (void)state;
  file("slow.xml", "<controller>\n<phase name=\"a\"><transition to=\"b\"><time above=\"0.0295\"/></transition></phase>\n"
                   "<phase name=\"b\"/>\n</controller>\n");
  file("fast.xml", "<controller>\n<phase name=\"a\"><transition to=\"b\"><time above=\"0.0095\"/></transition></phase>\n"
                   "<phase name=\"b\"/>\n</controller>\n");
  const char* table = file("sweep.csv", "controller,BIClong.l0t\nslow.xml,0.2\nfast.xml,0.2\n");
  char args[512];
  snprintf(args, sizeof args, "sweep limbs/planar_arm.xml --params %s --duration 0.05 --no-sto --out %s/sweep", table,
           scratch_dir);
  assert_int_equal(run_sinew(args), 0);
  const int switch_row[2] = {30, 10};
  for (int r = 0; r < 2; r++) {
    char path[256];
    snprintf(path, sizeof path, "%s/sweep/run_%04d/controller.csv", scratch_dir, r);
    csv_table t;
    diag e;
    if (csv_load(path, &t, &e)) fail_msg("%s", e.msg);
    for (int k = 0; k < t.nrow; k++) assert_near(t.value[k * 3 + 1], k < switch_row[r] ? 0.0 : 1.0, 0.0);
    csv_free(&t);
  }
}

// limbs/cat_treadmill.xml derives from the ground limb: its sets are overrides, and the same
// keys given on the command line (belt.speed is ground.belt) make the same model
static void derived_limb_files(void** state) {
  (void)state;
  diag err;
  limb_model* tread = limb_load(SINEW_ROOT "/limbs/cat_treadmill.xml", &err);
  if (!tread) fail_msg("%s", err.msg);
  const char* keys[] = {"belt.speed", "pelvis_y.stiffness", "pelvis_y.damping"};
  const double values[] = {0.64, 1500, 30};
  limb_model* by_keys = limb_load_overrides(SINEW_ROOT "/limbs/cat_hindlimb_ground.xml", keys, values, 3, &err);
  if (!by_keys) fail_msg("%s", err.msg);
  assert_near(tread->ground_belt, 0.64, 0.0);
  int y = limb_joint(tread, "pelvis_y");
  assert_true(y >= 0);
  assert_near(tread->joint_stiffness[y], 1500.0, 0.0);
  assert_near(tread->joint_stiffness[y], by_keys->joint_stiffness[y], 0.0);
  assert_near(tread->joint_damping[y], by_keys->joint_damping[y], 0.0);
  assert_near(by_keys->ground_belt, tread->ground_belt, 0.0);
  limb_free(by_keys);
  // command-line overrides apply after the file's sets
  const char* belt[] = {"belt.speed"};
  const double v9[] = {0.9};
  limb_model* fast = limb_load_overrides(SINEW_ROOT "/limbs/cat_treadmill.xml", belt, v9, 1, &err);
  if (!fast) fail_msg("%s", err.msg);
  assert_near(fast->ground_belt, 0.9, 0.0);
  assert_near(fast->joint_stiffness[y], 1500.0, 0.0);
  limb_free(fast);
  limb_free(tread);
  // errors name the derived file and its line
  char base[300], path[300];
  snprintf(base, sizeof base, "%s/limbs/cat_hindlimb_ground.xml", SINEW_ROOT);
  snprintf(path, sizeof path, "%s/derived.xml", scratch_dir);
  char text[800];
  snprintf(text, sizeof text, "<limb base=\"%s\">\n  <set key=\"sol.nope\" value=\"1\"/>\n</limb>\n", base);
  write_text(path, text);
  assert_null(limb_load(path, &err));
  assert_int_equal(err.line, 2);
  assert_non_null(strstr(err.file, "derived.xml"));
  assert_non_null(strstr(err.msg, "no attribute 'nope'"));
  snprintf(text, sizeof text, "<limb base=\"%s\">\n  <set key=\"sol.l0\" value=\"0.04\"/>\n"
           "  <set key=\"belt.speed\" value=\"1e9\"/>\n</limb>\n", base);
  write_text(path, text);
  assert_null(limb_load(path, &err));
  assert_int_equal(err.line, 3);  // the <set> that put it out of range
  assert_non_null(strstr(err.file, "derived.xml"));
  assert_non_null(strstr(err.msg, "<set key=\"belt.speed\">"));
  assert_non_null(strstr(err.msg, "field 'belt'"));
  // a good derived file is named by itself
  snprintf(text, sizeof text, "<limb base=\"%s\">\n  <set key=\"belt.speed\" value=\"0.3\"/>\n</limb>\n", base);
  write_text(path, text);
  limb_model* own = limb_load(path, &err);
  if (!own) fail_msg("%s", err.msg);
  assert_string_equal(own->file, path);
  limb_free(own);
  snprintf(text, sizeof text, "<limb base=\"%s\">\n  <body name=\"x\"/>\n</limb>\n", base);
  write_text(path, text);
  assert_null(limb_load(path, &err));
  assert_int_equal(err.line, 2);
  assert_non_null(strstr(err.msg, "only <set key value/>"));
  char second[300];
  snprintf(second, sizeof second, "%s/second.xml", scratch_dir);
  snprintf(text, sizeof text, "<limb base=\"%s\"/>\n", path);
  write_text(second, text);
  snprintf(text, sizeof text, "<limb base=\"%s\"/>\n", base);
  write_text(path, text);
  assert_null(limb_load(second, &err));
  assert_non_null(strstr(err.msg, "a base of its own"));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(bad_files_name_line_and_field),
      cmocka_unit_test(drives_follow_time_in_phase),
      cmocka_unit_test(joint_rule_moves_at_the_first_instant_past),
      cmocka_unit_test(ramp_rate_at_onset_and_unload),
      cmocka_unit_test(callback_sees_the_step_phase),
      cmocka_unit_test(conditions_combine),
      cmocka_unit_test(afferent_rule_and_loops_are_the_reflexes),
      cmocka_unit_test(contact_rule_and_state),
      cmocka_unit_test(run_writes_controller_csv),
      cmocka_unit_test(sweep_takes_a_controller_column),
      cmocka_unit_test(derived_limb_files),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
