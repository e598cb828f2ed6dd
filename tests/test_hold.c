// test_hold.c - held postures (sinew_hold, sinew_reset_held, sinew run --hold, sinew hold)
// and the README's stretch-reflex experiment from a held elbow: the pose geometry against
// hand-computed values, the residual torque, 5 s of dynamics that stay at the pose, and the
// experiment's claims (baselines at the hold, causality of the reflex, the deflections).
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sinew/sinew.h"
#include "test_support.h"

#define DEG (3.14159265358979323846 / 180.0)

static sinew_model* load_model(const char* rel) {
  char p[512];
  snprintf(p, sizeof p, "%s/%s", SINEW_ROOT, rel);
  sinew_error err;
  sinew_model* m = sinew_load(p, &err);
  if (!m) fail_msg("%s:%d: %s", err.file, err.line, err.msg);
  return m;
}

// arm26's forearm (limbs/planar_arm.xml): mass 1.534315 kg, COM 0.181479 m down the forearm
// from the elbow. Elbow at 90 deg, shoulder at 0: the forearm is horizontal, so gravity's
// torque about the elbow is -m g d (extending) and the same about the shoulder (the humerus
// hangs straight below it, adding nothing).
static void gravity_torque_by_hand(void** state) {
  (void)state;
  sinew_model* m = load_model("limbs/planar_arm.xml");
  double q[2] = {0.0, 90 * DEG}, tau[2];
  sinew_error err;
  assert_int_equal(sinew_pose_geometry(m, q, NULL, NULL, tau, &err), 0);
  double forearm = -1.534315 * 9.8066 * 0.181479;
  // the forearm's origin sits 6.1 mm forward of the shoulder's vertical (the humerus runs to
  // (0.0061, -0.2904) m): its weight's arm about the shoulder is that much longer
  double humerus = 0.0;  // COM (0, -0.180496): straight below the shoulder
  assert_near(tau[1], forearm, 1e-12);
  assert_near(tau[0], forearm - 1.534315 * 9.8066 * 0.0061 + humerus, 1e-12);
  sinew_model_free(m);
}

// the API's moment arms are `sinew moment-arms`'s r column, pose by pose
static void moment_arms_equal_the_command(void** state) {
  (void)state;
  assert_int_equal(scratch_dir_make("hold-ma"), 0);
  sinew_model* m = load_model("limbs/planar_arm.xml");
  int nm = sinew_model_count(m, SINEW_MUSCLE);
  assert_int_equal(run_sinew("moment-arms limbs/planar_arm.xml --joint r_elbow_flex --set r_shoulder_elev=30 "
                             "--from 5 --to 125 --step 6"),
                   0);
  char p[128];
  snprintf(p, sizeof p, "%s/stdout", scratch_dir);
  csv_table t;
  diag e;
  assert_int_equal(csv_load(p, &t, &e), 0);
  assert_int_equal(t.nrow, 21);
  int compared = 0;
  for (int r = 0; r < t.nrow; r++) {
    double q[2] = {30 * DEG, csv_at(&t, r, 0) * DEG}, ma[64];
    sinew_error err;
    assert_int_equal(sinew_pose_geometry(m, q, NULL, ma, NULL, &err), 0);
    for (int i = 0; i < nm; i++) {
      char col[80];
      snprintf(col, sizeof col, "%s.r", sinew_model_name(m, SINEW_MUSCLE, i));
      int c = csv_col(&t, col);
      if (c < 0) continue;
      assert_near(ma[i * 2 + 1], csv_at(&t, r, c), 1e-12);
      compared++;
    }
  }
  assert_int_equal(compared, 21 * 6);
  csv_free(&t);
  sinew_model_free(m);
  scratch_dir_remove();
}

// A held run from q0: every joint within tol_deg of q0 and slower than tol_dps for 5 s.
static void assert_stays(sinew_data* d, const double* q0, int nj, double tol_deg, double tol_dps) {
  sinew_error err;
  const double* q = sinew_outputs(d, SINEW_Q);
  const double* qd = sinew_outputs(d, SINEW_QD);
  double dev = 0, vel = 0;
  for (int k = 0; k < 5000; k++) {
    if (sinew_step(d, 1, &err)) fail_msg("%s", err.msg);
    for (int j = 0; j < nj; j++) {
      dev = fmax(dev, fabs(q[j] - q0[j]) / DEG);
      vel = fmax(vel, fabs(qd[j]) / DEG);
    }
  }
  print_message("#   5 s held: largest deviation %.4g deg, largest rate %.4g deg/s\n", dev, vel);
  assert_true(dev < tol_deg);
  assert_true(vel < tol_dps);
}

static void hold_and_check(sinew_model* m, const double* q, double cocontraction, const double* ext) {
  int nj = sinew_model_count(m, SINEW_JOINT), nm = sinew_model_count(m, SINEW_MUSCLE);
  double u[64], res[16];
  sinew_hold_options o = {.cocontraction = cocontraction, .joint_torque = ext};
  sinew_hold_result hr;
  sinew_error err;
  int rc = sinew_hold(m, q, &o, u, res, &hr, &err);
  if (rc) fail_msg("%s", err.msg);
  print_message("# %s held (co-contraction %.2f): residual %.3g N m after %d solves\n", sinew_model_title(m),
                cocontraction, hr.max_residual, hr.iterations);
  assert_true(hr.max_residual < 1e-6);
  for (int j = 0; j < nj; j++) assert_true(fabs(res[j]) <= hr.max_residual);
  for (int i = 0; i < nm; i++) assert_true(u[i] >= cocontraction && u[i] <= 1.0);
  sinew_data* d = sinew_data_new(m, q, NULL, &err);
  assert_non_null(d);
  assert_int_equal(sinew_reset_held(d, q, u, &err), 0);
  // the held state: the inputs are the held excitations, the clock at 0, at rest
  for (int i = 0; i < nm; i++) assert_near(sinew_inputs(d, SINEW_EXCITATION)[i], u[i], 0.0);
  assert_near(sinew_time(d), 0.0, 0.0);
  if (ext) memcpy(sinew_inputs(d, SINEW_JOINT_TORQUE), ext, sizeof(double) * (size_t)nj);
  assert_stays(d, q, nj, 0.5, 0.5);
  sinew_data_free(d);
}

static void arm_holds_at_30_and_90(void** state) {
  (void)state;
  sinew_model* m = load_model("limbs/planar_arm.xml");
  double q30[2] = {0.0, 30 * DEG}, q90[2] = {0.0, 90 * DEG};
  hold_and_check(m, q30, 0.0, NULL);
  hold_and_check(m, q90, 0.0, NULL);
  hold_and_check(m, q90, 0.05, NULL);
  sinew_model_free(m);
}

// At elbow 120 deg the biceps heads are short (BIClong 0.64 L0, BICshort 0.56 L0: tens of
// newtons at most, on shoulder moment arms of 22.3 and 7.5 mm): with the shoulder at 0 they
// cannot balance the forearm's 2.4 N m about the shoulder, and sinew_hold says so (joint,
// residual). With the upper arm supported (an external shoulder torque), the elbow is held at
// 120 deg.
static void arm_at_120_needs_a_shoulder_support(void** state) {
  (void)state;
  sinew_model* m = load_model("limbs/planar_arm.xml");
  double q[2] = {0.0, 120 * DEG}, u[6], res[2];
  sinew_hold_result hr;
  sinew_error err;
  assert_int_equal(sinew_hold(m, q, NULL, u, res, &hr, &err), 1);
  assert_non_null(strstr(err.msg, "joint 'r_shoulder_elev' keeps a residual torque of -0.8747"));
  assert_near(res[0], -0.875, 0.01);
  double support[2] = {1.5, 0.0};
  hold_and_check(m, q, 0.0, support);
  sinew_model_free(m);
}

static void cat_holds_its_init_pose(void** state) {
  (void)state;
  sinew_model* m = load_model("limbs/cat_hindlimb.xml");
  int nj = sinew_model_count(m, SINEW_JOINT);
  double q[16];
  for (int j = 0; j < nj; j++) sinew_joint_range(m, j, NULL, NULL, &q[j]);
  hold_and_check(m, q, 0.0, NULL);
  sinew_model_free(m);
}

static void bad_hold_input(void** state) {
  (void)state;
  sinew_model* m = load_model("limbs/planar_arm.xml");
  double q[2] = {0.0, 140 * DEG}, u[6];
  sinew_error err;
  assert_int_equal(sinew_hold(m, q, NULL, u, NULL, NULL, &err), -1);
  assert_non_null(strstr(err.msg, "joint 'r_elbow_flex': angle"));
  q[1] = 90 * DEG;
  sinew_hold_options o = {.cocontraction = 1.0};
  assert_int_equal(sinew_hold(m, q, &o, u, NULL, NULL, &err), -1);
  assert_non_null(strstr(err.msg, "co-contraction 1 is outside [0, 1)"));
  sinew_model_free(m);
}

// sinew hold writes an excitation table of one row that sinew run takes
static void hold_command_writes_an_excitation_table(void** state) {
  (void)state;
  assert_int_equal(scratch_dir_make("hold-cmd"), 0);
  char args[512];
  snprintf(args, sizeof args,
           "hold limbs/planar_arm.xml --pose r_elbow_flex=90 --pose r_shoulder_elev=0 --cocontraction 0.05 --out %s/h.csv",
           scratch_dir);
  assert_int_equal(run_sinew(args), 0);
  char p[128];
  snprintf(p, sizeof p, "%s/h.csv", scratch_dir);
  csv_table t;
  diag e;
  assert_int_equal(csv_load(p, &t, &e), 0);
  assert_int_equal(t.nrow, 1);
  assert_near(csv_at(&t, 0, 0), 0.0, 0.0);
  sinew_model* m = load_model("limbs/planar_arm.xml");
  double q[2] = {0.0, 90 * DEG}, u[6];
  sinew_hold_options o = {.cocontraction = 0.05};
  sinew_error err;
  assert_int_equal(sinew_hold(m, q, &o, u, NULL, NULL, &err), 0);
  for (int i = 0; i < 6; i++) assert_near(csv_at(&t, 0, csv_col(&t, sinew_model_name(m, SINEW_MUSCLE, i))), u[i], 0.0);
  csv_free(&t);
  // the report names the residual and every muscle's held state
  snprintf(p, sizeof p, "%s/stdout", scratch_dir);
  char* out = slurp(p, NULL);
  assert_non_null(strstr(out, "muscle,excitation,force,lce_norm,activation,ia,ii,ib"));
  assert_non_null(strstr(out, "BIClong,"));
  free(out);
  // the table drives a run (from passive equilibrium, not held: the excitation file alone)
  snprintf(args, sizeof args, "run limbs/planar_arm.xml --excitation %s/h.csv --duration 0.05 --out %s/run", scratch_dir,
           scratch_dir);
  assert_int_equal(run_sinew(args), 0);
  // a pose out of reach: exit 1, nothing written
  snprintf(args, sizeof args, "hold limbs/planar_arm.xml --pose r_elbow_flex=120 --out %s/no.csv", scratch_dir);
  assert_int_equal(run_sinew(args), 1);
  assert_stderr_has("cannot be held");
  snprintf(p, sizeof p, "%s/no.csv", scratch_dir);
  assert_false(file_exists(p));
  // a hold with an excitation table is refused
  snprintf(args, sizeof args, "run limbs/planar_arm.xml --hold --excitation %s/h.csv --out %s/bad", scratch_dir,
           scratch_dir);
  assert_int_equal(run_sinew(args), 2);
  sinew_model_free(m);
  scratch_dir_remove();
}

// ---------------------------------------------------------------------------
// the README's stretch-reflex experiment

typedef struct {
  csv_table kin, mus, aff;
} run_files;

static void run_experiment(sinew_model* m, int reflex, int pulse, run_files* f) {
  char dir[128];
  snprintf(dir, sizeof dir, "%s/r%d%d", scratch_dir, reflex, pulse);
  double q0[2] = {0.0, 90 * DEG};
  sinew_run_options o = {.q0 = q0,
                         .hold = 1,
                         .cocontraction = 0.05,
                         .duration = 1.5,
                         .fusimotor = SINEW_ROOT "/limbs/planar_arm_fusimotor.csv",
                         .reflex = reflex ? SINEW_ROOT "/limbs/planar_arm_reflex.xml" : NULL,
                         .perturb = pulse ? SINEW_ROOT "/limbs/planar_arm_perturb.csv" : NULL,
                         .out_dir = dir};
  sinew_error err;
  if (sinew_run(m, &o, NULL, &err)) fail_msg("%s:%d: %s", err.file, err.line, err.msg);
  char p[192];
  diag e;
  snprintf(p, sizeof p, "%s/kinematics.csv", dir);
  assert_int_equal(csv_load(p, &f->kin, &e), 0);
  snprintf(p, sizeof p, "%s/muscles.csv", dir);
  assert_int_equal(csv_load(p, &f->mus, &e), 0);
  snprintf(p, sizeof p, "%s/afferents.csv", dir);
  assert_int_equal(csv_load(p, &f->aff, &e), 0);
}

static double deflection(const run_files* still, const run_files* pushed) {
  int c = csv_col(&still->kin, "r_elbow_flex.q");
  double worst = 0;
  for (int r = 0; r < still->kin.nrow; r++)
    worst = fmax(worst, fabs(csv_at(&still->kin, r, c) - csv_at(&pushed->kin, r, c)));
  return worst / DEG;
}

static void reflex_experiment_from_a_hold(void** state) {
  (void)state;
  assert_int_equal(scratch_dir_make("hold-reflex"), 0);
  sinew_model* m = load_model("limbs/planar_arm.xml");
  run_files f[2][2];
  for (int r = 0; r < 2; r++)
    for (int p = 0; p < 2; p++) run_experiment(m, r, p, &f[r][p]);
  const char* flexors[] = {"BIClong", "BICshort", "BRA"};
  // the flexors' Ia at the hold is below the reflex threshold (60 pps)
  for (int k = 0; k < 3; k++) {
    char col[64];
    snprintf(col, sizeof col, "%s.ia", flexors[k]);
    double ia = csv_at(&f[1][0].aff, 0, csv_col(&f[1][0].aff, col));
    print_message("# %s Ia at the hold: %.2f pps\n", flexors[k], ia);
    assert_true(ia > 20.0 && ia < 60.0);
  }
  // both no-pulse baselines stay within 1 deg of 90 deg until the pulse (and after)
  int ce = csv_col(&f[0][0].kin, "r_elbow_flex.q"), cs = csv_col(&f[0][0].kin, "r_shoulder_elev.q");
  for (int r = 0; r < 2; r++)
    for (int row = 0; row < f[r][0].kin.nrow; row++) {
      assert_true(fabs(csv_at(&f[r][0].kin, row, ce) - 90 * DEG) < 1 * DEG);
      assert_true(fabs(csv_at(&f[r][0].kin, row, cs)) < 1 * DEG);
    }
  // the reflex is silent at the hold: with and without it the no-pulse runs are the same
  for (int row = 0; row < f[0][0].kin.nrow; row++)
    assert_near(csv_at(&f[1][0].kin, row, ce), csv_at(&f[0][0].kin, row, ce), 0.0);
  // causality: the reflex targets' excitations equal the no-reflex run's until the pulse
  // onset (0.5 s) plus the loop delay (25 ms)
  double first = 1e9;
  for (int k = 0; k < 3; k++) {
    char col[64];
    snprintf(col, sizeof col, "%s.excitation", flexors[k]);
    int c = csv_col(&f[0][1].mus, col);
    for (int row = 0; row < f[0][1].mus.nrow; row++)
      if (csv_at(&f[0][1].mus, row, c) != csv_at(&f[1][1].mus, row, c)) {
        first = fmin(first, csv_at(&f[0][1].mus, row, 0));
        break;
      }
  }
  double without = deflection(&f[0][0], &f[0][1]), with = deflection(&f[1][0], &f[1][1]);
  print_message("# elbow deflection by the torque step: %.3f deg without the reflex, %.3f deg with it (ratio %.3f); "
                "the flexors' excitation first departs at t = %.3f s\n",
                without, with, with / without, first);
  assert_true(first >= 0.525 - 1e-9 && first < 0.6);
  assert_true(without > 5.0);
  assert_true(with < 0.6 * without);
  for (int r = 0; r < 2; r++)
    for (int p = 0; p < 2; p++) csv_free(&f[r][p].kin), csv_free(&f[r][p].mus), csv_free(&f[r][p].aff);
  sinew_model_free(m);
  scratch_dir_remove();
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(gravity_torque_by_hand),
      cmocka_unit_test(moment_arms_equal_the_command),
      cmocka_unit_test(arm_holds_at_30_and_90),
      cmocka_unit_test(arm_at_120_needs_a_shoulder_support),
      cmocka_unit_test(cat_holds_its_init_pose),
      cmocka_unit_test(bad_hold_input),
      cmocka_unit_test(hold_command_writes_an_excitation_table),
      cmocka_unit_test(reflex_experiment_from_a_hold),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
