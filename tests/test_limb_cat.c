// test_limb_cat.c - cat_hindlimb (the 2-D model of limbs.md B.7) against the 3-D model.
#include <stdio.h>
#include <string.h>

#include "limb.h"
#include "sinew/units.h"
#include "test_support.h"

#define DEG SINEW_DEG

// limbs.md B.7 "2-D validation table": moment arms [cm], 3-D and 2-D, at the natural posture
// (N) and three sweeps: A ankle_extension -28, K knee_extension -121.2, H hip_flexion -80.5
static const struct { const char* muscle; const char* joint; double r3d[4], r2d[4]; } table[] = {
    {"psoas", "hip_flexion", {0.269, 0.269, 0.269, 0.149}, {0.290, 0.290, 0.290, 0.161}},
    {"sart", "hip_flexion", {2.047, 2.047, 2.047, 1.757}, {2.214, 2.214, 2.214, 1.893}},
    {"rf", "hip_flexion", {0.268, 0.268, 0.268, 0.063}, {0.279, 0.279, 0.279, 0.070}},
    {"rf", "knee_extension", {1.039, 1.039, 0.617, 1.039}, {1.040, 1.040, 0.618, 1.040}},
    {"vl", "knee_extension", {0.906, 0.906, 0.524, 0.906}, {0.937, 0.937, 0.536, 0.937}},
    {"vm", "knee_extension", {0.992, 0.992, 0.652, 0.992}, {1.000, 1.000, 0.655, 1.000}},
    {"vi", "knee_extension", {0.952, 0.952, 0.556, 0.952}, {0.965, 0.965, 0.561, 0.965}},
    {"bfa", "hip_flexion", {-3.005, -3.005, -3.005, -3.163}, {-3.132, -3.132, -3.132, -3.330}},
    {"bfp", "hip_flexion", {-3.068, -3.068, -3.029, -3.047}, {-3.264, -3.264, -3.250, -3.294}},
    {"bfp", "knee_extension", {-3.147, -3.147, -2.920, -3.132}, {-3.159, -3.159, -2.941, -3.161}},
    {"sm", "hip_flexion", {-2.900, -2.900, -2.875, -2.940}, {-2.931, -2.931, -2.901, -2.997}},
    {"sm", "knee_extension", {-0.499, -0.499, -0.097, -0.498}, {-0.500, -0.500, -0.098, -0.497}},
    {"st", "hip_flexion", {-3.692, -3.692, -3.659, -3.550}, {-3.724, -3.724, -3.665, -3.620}},
    {"st", "knee_extension", {-3.553, -3.553, -2.470, -3.561}, {-3.577, -3.577, -2.515, -3.577}},
    {"grac", "hip_flexion", {-2.834, -2.834, -2.819, -2.511}, {-2.935, -2.935, -2.925, -2.642}},
    {"grac", "knee_extension", {-2.807, -2.807, -3.159, -2.760}, {-2.816, -2.816, -3.156, -2.776}},
    {"gmax", "hip_flexion", {-0.361, -0.361, -0.361, -0.300}, {-0.361, -0.361, -0.361, -0.300}},
    {"sol", "ankle_extension", {1.356, 1.012, 1.356, 1.356}, {1.366, 1.008, 1.366, 1.366}},
    {"mg", "knee_extension", {-0.892, -0.888, -0.735, -0.892}, {-0.894, -0.890, -0.721, -0.894}},
    {"mg", "ankle_extension", {1.566, 1.061, 1.564, 1.566}, {1.572, 1.006, 1.571, 1.572}},
    {"lg", "knee_extension", {-0.835, -0.815, -0.843, -0.835}, {-0.848, -0.830, -0.843, -0.848}},
    {"lg", "ankle_extension", {1.506, 0.856, 1.506, 1.506}, {1.509, 0.835, 1.509, 1.509}},
    {"plan", "knee_extension", {-0.883, -0.877, -0.891, -0.883}, {-0.898, -0.893, -0.892, -0.898}},
    {"plan", "ankle_extension", {1.566, 1.399, 1.566, 1.566}, {1.579, 1.390, 1.579, 1.579}},
    {"ta", "ankle_extension", {-1.477, -0.763, -1.477, -1.477}, {-1.487, -0.765, -1.487, -1.487}},
    {"edl", "knee_extension", {0.273, 0.273, 0.124, 0.273}, {0.273, 0.273, 0.124, 0.273}},
    {"edl", "ankle_extension", {-1.207, -0.969, -1.207, -1.207}, {-1.280, -0.988, -1.280, -1.280}},
    {"fhl", "ankle_extension", {0.255, 0.484, 0.255, 0.255}, {0.261, 0.488, 0.261, 0.261}},
    {"fdl", "ankle_extension", {0.179, 0.167, 0.179, 0.179}, {0.182, 0.170, 0.182, 0.182}}};

// every moment arm of the table in a model file with the cat's hip, knee and ankle (the other
// joints at their initial values)
static void check_moment_arms(const char* file) {
  diag err;
  limb_model* m = limb_load(file, &err);
  if (!m) fail_msg("%s:%d: %s", err.file, err.line, err.msg);
  static const char* const needed[] = {"psoas", "sart", "rf", "vl", "vm", "vi", "bfa", "bfp", "sm", "st",
                                       "grac", "gmax", "sol", "mg", "lg", "plan", "ta", "edl", "fhl", "fdl"};
  for (size_t k = 0; k < sizeof needed / sizeof needed[0]; k++) assert_true(limb_muscle(m, needed[k]) >= 0);
  int hip = limb_joint(m, "hip_flexion"), knee = limb_joint(m, "knee_extension"), ankle = limb_joint(m, "ankle_extension");
  assert_true(hip >= 0 && knee >= 0 && ankle >= 0);
  limb_kin* k = limb_kin_new(m);
  limb_path* p = limb_path_new(m);
  double worst_rel = 0, worst_2d = 0;
  int n = 0;
  for (size_t row = 0; row < sizeof table / sizeof table[0]; row++) {
    int i = limb_muscle(m, table[row].muscle), j = limb_joint(m, table[row].joint);
    assert_true(i >= 0 && j >= 0);
    for (int pose = 0; pose < 4; pose++) {
      double q[16], qd[16] = {0};
      for (int jj = 0; jj < m->njoint; jj++) q[jj] = m->joint_init[jj];
      q[hip] = -60.49 * DEG;
      q[knee] = -82.0 * DEG;
      q[ankle] = -78.0 * DEG;
      if (pose == 1) q[ankle] = -28.0 * DEG;
      if (pose == 2) q[knee] = -121.2 * DEG;
      if (pose == 3) q[hip] = -80.5 * DEG;
      qd[j] = 1.0;
      limb_forward(m, q, qd, k);
      limb_path_eval(m, k, p);
      double r = -p->vmt[i] * 100.0, r3 = table[row].r3d[pose], r2 = table[row].r2d[pose];
      // within 10 % of the 3-D model, or 1 mm where the 3-D value is small
      double tol = fmax(0.10 * fabs(r3), 0.1);
      if (fabs(r - r3) > tol)
        fail_msg("%s at %s, posture %d: r = %.3f cm, 3-D %.3f cm", table[row].muscle, table[row].joint, pose, r, r3);
      if (fabs(r3) >= 0.5) worst_rel = fmax(worst_rel, fabs(r - r3) / fabs(r3));
      // and the recipe itself: B.7's 2-D values to its stated 0.002 cm (+ rounding)
      worst_2d = fmax(worst_2d, fabs(r - r2));
      assert_near(r, r2, 0.0051);
      n++;
    }
  }
  printf("# %s: %d moment arms; worst vs 3-D %.1f %% (|r3D| >= 0.5 cm); worst vs B.7's 2-D %.4f cm\n", m->name, n,
         100 * worst_rel, worst_2d);
  // natural posture of B.7 item 7: knee (26.6, -120.2), ankle (-69.5, -185.4) mm in the pelvis
  double q[16];
  for (int jj = 0; jj < m->njoint; jj++) q[jj] = m->joint_init[jj];
  if (m->support_body > 0) q[limb_joint(m, "pelvis_y")] = 0.0;  // the pelvis at the world's origin
  q[hip] = -60.49 * DEG;
  q[knee] = -82.0 * DEG;
  q[ankle] = -78.0 * DEG;
  limb_forward(m, q, NULL, k);
  int shank = limb_body(m, "shank"), foot = limb_body(m, "foot");
  if (m->support_body > 0) q[limb_joint(m, "pelvis_x")] = 0.0;
  assert_near(k->x[3 * shank] * 1e3, 26.6, 0.1);
  assert_near(k->x[3 * shank + 1] * 1e3, -120.2, 0.1);
  assert_near(k->x[3 * foot] * 1e3, -69.5, 0.1);
  assert_near(k->x[3 * foot + 1] * 1e3, -185.4, 0.1);
  limb_kin_free(k);
  limb_path_free(p);
  limb_free(m);
}

static void moment_arms_match_3d(void** state) {
  (void)state;
  check_moment_arms(SINEW_ROOT "/limbs/cat_hindlimb.xml");
}

// The cat on the ground (issue 20): the digits' flexors and extensor (FDL, FHL, EDL) now reach
// the digits over the MTP, and their ankle moment arms, like every other, stay the fixed cat's:
// within the same bounds of the 3-D model (Sohn 2013's file). The MTP's own: the flexors 5 mm
// (their wrap), plantarflexing the digits; EDL dorsiflexing.
static void ground_cat_keeps_the_moment_arms(void** state) {
  (void)state;
  check_moment_arms(SINEW_ROOT "/limbs/cat_hindlimb_ground.xml");
  diag err;
  limb_model* m = limb_load(SINEW_ROOT "/limbs/cat_hindlimb_ground.xml", &err);
  assert_non_null(m);
  int mtp = limb_joint(m, "mtp_extension");
  assert_true(mtp >= 0 && m->joint_type[mtp] == LIMB_HINGE);
  assert_true(m->joint_type[limb_joint(m, "pelvis_x")] == LIMB_SLIDE && m->joint_type[limb_joint(m, "pelvis_y")] == LIMB_SLIDE);
  assert_int_equal(m->support_body, limb_body(m, "pelvis"));
  limb_kin* k = limb_kin_new(m);
  limb_path* p = limb_path_new(m);
  double q[16], qd[16] = {0};
  for (int j = 0; j < m->njoint; j++) q[j] = m->joint_init[j];
  qd[mtp] = 1.0;
  limb_forward(m, q, qd, k);
  limb_path_eval(m, k, p);
  assert_near(-p->vmt[limb_muscle(m, "fhl")], -0.005, 1e-4);
  assert_near(-p->vmt[limb_muscle(m, "fdl")], -0.005, 1e-4);
  assert_true(-p->vmt[limb_muscle(m, "edl")] > 0.003);
  // the digits level at the natural posture: both pads at the same height
  int foot = limb_body(m, "foot"), digits = limb_body(m, "digits");
  double toe_y = k->x[3 * digits + 1] + k->R[9 * digits + 3] * 0.020;
  assert_near(toe_y, k->x[3 * digits + 1], 1e-5);
  assert_near(k->x[3 * digits + 1], k->x[3 * foot + 1] + k->R[9 * foot + 3] * 0.07183, 1e-12);
  limb_kin_free(k);
  limb_path_free(p);
  limb_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(moment_arms_match_3d), cmocka_unit_test(ground_cat_keeps_the_moment_arms)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
