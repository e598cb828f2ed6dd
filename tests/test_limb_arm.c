// test_limb_arm.c - planar_arm geometry against limbs.md D.1, and path velocities.
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "limb.h"
#include "test_support.h"

static limb_model* arm;

static int setup(void** state) {
  (void)state;
  diag err;
  arm = limb_load(SINEW_ROOT "/limbs/planar_arm.xml", &err);
  if (!arm) fail_msg("%s:%d: %s", err.file, err.line, err.msg);
  return 0;
}

static int teardown(void** state) {
  (void)state;
  limb_free(arm);
  return 0;
}

#define DEG (3.14159265358979323846 / 180.0)

// lengths and analytic moment arms r = -dL/dq of every muscle at coordinates q
static void lengths_and_arms(const limb_model* m, const double* q, int joint, double* L, double* r) {
  limb_kin* k = limb_kin_new(m);
  limb_path* p = limb_path_new(m);
  double qd[8] = {0};
  qd[joint] = 1.0;
  limb_forward(m, q, qd, k);
  limb_path_eval(m, k, p);
  for (int i = 0; i < m->nmuscle; i++) {
    L[i] = p->lmt[i];
    r[i] = -p->vmt[i];
  }
  limb_kin_free(k);
  limb_path_free(p);
}

static void elbow_moment_arms_match_d1(void** state) {
  (void)state;
  // limbs.md D.1, 2-D columns [cm], shoulder 0, elbow 0..130 every 10 deg
  static const double r_tri[] = {-2.03, -2.33, -2.42, -2.41, -2.35, -2.25, -2.12, -1.97, -1.96, -1.96, -1.95, -1.93, -1.91, -1.88};
  static const double r_bic[] = {1.02, 1.61, 2.17, 2.71, 3.21, 3.68, 4.08, 4.43, 4.69, 4.85, 4.89, 4.77, 4.45, 3.88};
  static const double r_bra[] = {1.47, 1.41, 1.35, 1.30, 1.27, 1.41, 1.69, 1.93, 2.13, 2.29, 2.38, 2.41, 2.37, 2.24};
  static const double L[6][14] = {
      {27.62, 28.01, 28.43, 28.85, 29.27, 29.67, 30.05, 30.41, 30.75, 31.09, 31.43, 31.77, 32.11, 32.44},
      {16.33, 16.72, 17.13, 17.56, 17.97, 18.38, 18.76, 19.11, 19.46, 19.80, 20.14, 20.48, 20.82, 21.15},
      {15.41, 15.80, 16.21, 16.64, 17.05, 17.46, 17.84, 18.20, 18.54, 18.88, 19.22, 19.56, 19.90, 20.23},
      {40.77, 40.54, 40.21, 39.78, 39.26, 38.66, 37.98, 37.24, 36.44, 35.61, 34.75, 33.91, 33.10, 32.37},
      {33.68, 33.45, 33.12, 32.70, 32.18, 31.58, 30.90, 30.15, 29.36, 28.52, 27.67, 26.82, 26.02, 25.28},
      {14.69, 14.44, 14.20, 13.97, 13.75, 13.52, 13.25, 12.93, 12.58, 12.19, 11.78, 11.37, 10.95, 10.54}};
  static const char* const names[] = {"TRIlong", "TRIlat", "TRImed", "BIClong", "BICshort", "BRA"};
  int elbow = limb_joint(arm, "r_elbow_flex");
  assert_true(elbow >= 0 && limb_joint(arm, "r_shoulder_elev") >= 0);
  double worst_r = 0, worst_L = 0;
  for (int a = 0; a < 14; a++) {
    double q[2] = {0.0, 0.0}, len[6], r[6];
    q[elbow] = 10.0 * a * DEG;
    lengths_and_arms(arm, q, elbow, len, r);
    for (int k = 0; k < 6; k++) {
      int i = limb_muscle(arm, names[k]);
      assert_true(i >= 0);
      double want_r = (k < 3 ? r_tri : k < 5 ? r_bic : r_bra)[a] / 100.0;
      worst_r = fmax(worst_r, fabs(r[i] - want_r));
      worst_L = fmax(worst_L, fabs(len[i] - L[k][a] / 100.0));
      assert_near(r[i], want_r, 0.002);
      assert_near(len[i], L[k][a] / 100.0, 0.002);
    }
  }
  printf("# planar_arm vs D.1 (2-D): max |dr| %.3f mm, max |dL_MT| %.3f mm\n", 1e3 * worst_r, 1e3 * worst_L);
}

// path velocity from the limb's own kinematics: analytic against differenced lengths
static void path_velocity_is_analytic(void** state) {
  (void)state;
  limb_kin* k = limb_kin_new(arm);
  limb_path* p = limb_path_new(arm);
  double worst = 0;
  // a moving limb: both joints turning, through the elbow wrap onset of BRA and the triceps
  for (int s = 0; s < 40; s++) {
    double q[2] = {(-30.0 + 2.5 * s) * DEG, (5.0 + 3.0 * s) * DEG}, qd[2] = {0.7, -1.3};
    limb_forward(arm, q, qd, k);
    limb_path_eval(arm, k, p);
    double v[16], Lp[16], Lm[16];
    for (int i = 0; i < arm->nmuscle; i++) v[i] = p->vmt[i];
    const double h = 1e-7;
    double qp[2] = {q[0] + h * qd[0], q[1] + h * qd[1]}, qm[2] = {q[0] - h * qd[0], q[1] - h * qd[1]};
    limb_forward(arm, qp, NULL, k);
    limb_path_eval(arm, k, p);
    for (int i = 0; i < arm->nmuscle; i++) Lp[i] = p->lmt[i];
    limb_forward(arm, qm, NULL, k);
    limb_path_eval(arm, k, p);
    for (int i = 0; i < arm->nmuscle; i++) Lm[i] = p->lmt[i];
    for (int i = 0; i < arm->nmuscle; i++) {
      double fd = (Lp[i] - Lm[i]) / (2 * h);
      double rel = fabs(v[i] - fd) / fmax(fabs(fd), 1e-3);
      worst = fmax(worst, rel);
      if (rel > 1e-6) fail_msg("muscle %s at step %d: analytic %.10g, differenced %.10g", arm->muscle_name[i], s, v[i], fd);
    }
  }
  printf("# path velocity, analytic vs central difference: worst relative %.1e\n", worst);
  limb_kin_free(k);
  limb_path_free(p);
}

// The step's path (limb_path_update: changing points only, 2-D, shared segments computed
// once) against the full one: the triceps heads share their segment over the elbow and the
// biceps heads their distal one, and every length, velocity and load is the same to the bit.
static void step_path_matches_full_path(void** state) {
  (void)state;
  int twins = 0;
  for (int q = 0; q < arm->npoint; q++) twins += arm->point_twin[q] >= 0;
  int tri = arm->point_adr[limb_muscle(arm, "TRImed")], bic = arm->point_adr[limb_muscle(arm, "BICshort")];
  assert_int_equal(twins, 3);  // TRIlat's and TRImed's elbow segments, BICshort's distal one
  assert_true(arm->point_twin[tri + arm->point_num[limb_muscle(arm, "TRImed")] - 2] ==
              arm->point_adr[limb_muscle(arm, "TRIlong")] + arm->point_num[limb_muscle(arm, "TRIlong")] - 2);
  assert_true(arm->point_twin[bic + arm->point_num[limb_muscle(arm, "BICshort")] - 2] >= 0);
  limb_kin* k = limb_kin_new(arm);
  limb_path *full = limb_path_new(arm), *step = limb_path_new(arm);
  double force[16], ref[3 * 8] = {0}, load_full[6 * 8], load_step[6 * 8];
  for (int i = 0; i < arm->nmuscle; i++) force[i] = 100.0 + 10.0 * i;
  for (int b = 0; b < arm->nbody; b++) ref[3 * b] = 0.01 * b, ref[3 * b + 1] = -0.2 * b;
  for (int s = 0; s < 60; s++) {
    double q[2] = {(-60.0 + 2.5 * s) * DEG, (2.0 * s) * DEG}, qd[2] = {0.9 - 0.03 * s, -1.1 + 0.05 * s};
    limb_forward(arm, q, qd, k);
    limb_path_eval(arm, k, full);
    limb_path_update(arm, k, step);
    assert_memory_equal(full->lmt, step->lmt, sizeof(double) * (size_t)arm->nmuscle);
    assert_memory_equal(full->vmt, step->vmt, sizeof(double) * (size_t)arm->nmuscle);
    memset(load_full, 0, sizeof load_full);
    memset(load_step, 0, sizeof load_step);
    limb_path_loads(arm, full, force, ref, load_full);
    limb_path_loads(arm, step, force, ref, load_step);
    assert_memory_equal(load_full, load_step, sizeof(double) * 6 * (size_t)arm->nbody);
  }
  limb_kin_free(k);
  limb_path_free(full);
  limb_path_free(step);
}

// the planar limb's 2-D shortcuts (points, the elbow circle) against the general 3-D code on
// the same model, through postures on and off the wrap
static void planar_shortcuts_match_3d(void** state) {
  (void)state;
  limb_model general = *arm;  // the same arrays, read with the 3-D code
  general.planar = 0;
  limb_kin *k = limb_kin_new(arm), *k3 = limb_kin_new(arm);
  limb_path *flat = limb_path_new(arm), *full = limb_path_new(arm);
  double worst = 0.0;
  int kin_unequal = 0;
  for (int s = 0; s < 80; s++) {
    double q[2] = {(-60.0 + 1.8 * s) * DEG, (1.6 * s) * DEG}, qd[2] = {1.3, -0.7};
    limb_forward(arm, q, qd, k);
    // the planar forward kinematics is the general one, exactly (== leaves only signs of zero)
    limb_forward(&general, q, qd, k3);
    for (int c = 0; c < 9 * arm->nbody; c++) kin_unequal += k->R[c] != k3->R[c];
    for (int c = 0; c < 3 * arm->nbody; c++)
      kin_unequal += (k->x[c] != k3->x[c]) + (k->v[c] != k3->v[c]) + (k->w[c] != k3->w[c]);
    limb_path_update(arm, k, flat);
    limb_path_update(&general, k, full);
    for (int i = 0; i < arm->nmuscle; i++) {
      worst = fmax(worst, fabs(flat->lmt[i] - full->lmt[i]));
      worst = fmax(worst, fabs(flat->vmt[i] - full->vmt[i]));
    }
    for (int c = 0; c < 3 * arm->npoint; c++)
      if (arm->point_seg_len[c / 3] < 0 && arm->point_twin[c / 3] < 0 && c / 3 + 1 < arm->npoint) {
        worst = fmax(worst, fabs(flat->u[c] - full->u[c]));
        if (flat->wrapped[c / 3])
          worst = fmax(worst, fabs(flat->t1[c] - full->t1[c]) + fabs(flat->t2[c] - full->t2[c]));
      }
  }
  printf("# planar shortcuts against the 3-D code: worst difference %.2g; kinematics unequal in %d values\n", worst,
         kin_unequal);
  assert_true(worst < 1e-15);
  assert_int_equal(kin_unequal, 0);
  limb_kin_free(k);
  limb_kin_free(k3);
  limb_path_free(flat);
  limb_path_free(full);
}

// through the onset of wrapping the moment arm is continuous and equals -dL/dq
static void wrap_onset_is_smooth(void** state) {
  (void)state;
  int bra = limb_muscle(arm, "BRA"), tri = limb_muscle(arm, "TRIlat");
  assert_int_equal(limb_joint(arm, "r_elbow_flex"), 1);
  limb_kin* k = limb_kin_new(arm);
  limb_path* p = limb_path_new(arm);
  int was[2] = {-1, -1}, onsets = 0;
  double prev_r[2] = {0, 0}, worst_jump = 0, worst_fd = 0;
  const int musc[2] = {bra, tri};
  for (int s = 0; s <= 1300; s++) {  // elbow 0..130 deg in 0.1 deg steps
    double q[2] = {0, 0.1 * s * DEG}, qd[2] = {0, 1};
    limb_forward(arm, q, qd, k);
    limb_path_eval(arm, k, p);
    for (int c = 0; c < 2; c++) {
      int i = musc[c];
      double r = -p->vmt[i];
      int last = arm->point_adr[i] + arm->point_num[i] - 2;  // the wrapped segment
      int w = p->wrapped[last];
      if (was[c] >= 0 && w != was[c]) {
        onsets++;
        worst_jump = fmax(worst_jump, fabs(r - prev_r[c]));
      }
      was[c] = w;
      prev_r[c] = r;
      // finite difference of the length at this posture
      double h = 1e-6, qp[2] = {0, q[1] + h}, qm[2] = {0, q[1] - h};
      limb_kin* k2 = limb_kin_new(arm);
      limb_path* p2 = limb_path_new(arm);
      limb_forward(arm, qp, NULL, k2);
      limb_path_eval(arm, k2, p2);
      double Lp = p2->lmt[i];
      limb_forward(arm, qm, NULL, k2);
      limb_path_eval(arm, k2, p2);
      double fd = -(Lp - p2->lmt[i]) / (2 * h);
      worst_fd = fmax(worst_fd, fabs(fd - r));
      limb_kin_free(k2);
      limb_path_free(p2);
    }
  }
  printf("# wrap onsets crossed: %d; moment-arm change across an onset step %.2e m; |r - FD| max %.2e m\n", onsets,
         worst_jump, worst_fd);
  assert_true(onsets >= 2);         // BRA leaves its wrap (~45 deg), the triceps meet theirs (~75 deg)
  assert_true(worst_jump < 2e-4);   // 0.1 deg apart: the arm changes smoothly, no jump
  assert_true(worst_fd < 1e-8);
  limb_kin_free(k);
  limb_path_free(p);
}

// a cylinder wrap in 3-D: the unrolled path is straight, so L = sqrt(L_plane^2 + dz^2); and
// the unit vectors at both ends are the gradients of the length (so forces do no spurious work)
static void cylinder_wrap_is_a_helix(void** state) {
  (void)state;
  double axis[3] = {0, 0, 1}, e1[3] = {1, 0, 0}, e2[3] = {0, 1, 0}, center[3] = {0, 0, 0}, radius = 1.0;
  double half_len = INFINITY;  // unbounded
  int dir = 1, body = 0;
  limb_model m = {0};
  m.wrap_half_len = &half_len;
  m.wrap_axis = axis;
  m.wrap_e1 = e1;
  m.wrap_e2 = e2;
  m.wrap_center = center;
  m.wrap_radius = &radius;
  m.wrap_dir = &dir;
  m.wrap_body = &body;
  m.nwrap = 1;
  const double R[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, x[3] = {0, 0, 0};
  double a[3] = {2, 0, 0}, b[3] = {-2, 0, 1}, len, t1[3], t2[3], ua[3], ub[3];
  assert_int_equal(limb_wrap_segment(&m, 0, R, x, a, b, &len, t1, t2, ua, ub), 1);
  double lp = 2 * sqrt(3.0) + 3.14159265358979323846 / 3.0;  // two tangents and a 60 deg arc
  assert_near(len, sqrt(lp * lp + 1.0), 1e-12);
  assert_near(t1[0] * t1[0] + t1[1] * t1[1], 1.0, 1e-12);  // tangent points on the cylinder
  assert_near(t2[0] * t2[0] + t2[1] * t2[1], 1.0, 1e-12);
  // dL/da = -ua, dL/db = -ub (finite differences)
  const double h = 1e-7;
  for (int c = 0; c < 3; c++) {
    double ap[3] = {a[0], a[1], a[2]}, bp[3] = {b[0], b[1], b[2]}, lp1, lm1;
    ap[c] += h;
    limb_wrap_segment(&m, 0, R, x, ap, b, &lp1, t1, t2, ua, ub);
    ap[c] -= 2 * h;
    limb_wrap_segment(&m, 0, R, x, ap, b, &lm1, t1, t2, ua, ub);
    limb_wrap_segment(&m, 0, R, x, a, b, &len, t1, t2, ua, ub);
    assert_near((lp1 - lm1) / (2 * h), -ua[c], 1e-6);
    bp[c] += h;
    limb_wrap_segment(&m, 0, R, x, a, bp, &lp1, t1, t2, ua, ub);
    bp[c] -= 2 * h;
    limb_wrap_segment(&m, 0, R, x, a, bp, &lm1, t1, t2, ua, ub);
    limb_wrap_segment(&m, 0, R, x, a, b, &len, t1, t2, ua, ub);
    assert_near((lp1 - lm1) / (2 * h), -ub[c], 1e-6);
  }
  // a chord that passes the cylinder on the wrap's own side without touching it stays
  // straight; on the other side, the fixed-side rule (limbs.md A.4) makes it wrap round
  double b2[3] = {2, 3, 0};
  assert_int_equal(limb_wrap_segment(&m, 0, R, x, a, b2, &len, t1, t2, ua, ub), 0);
  assert_near(len, 3.0, 1e-12);
  dir = -1;
  assert_int_equal(limb_wrap_segment(&m, 0, R, x, a, b2, &len, t1, t2, ua, ub), 1);
  assert_true(len > 3.0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(elbow_moment_arms_match_d1),
      cmocka_unit_test(path_velocity_is_analytic),
      cmocka_unit_test(step_path_matches_full_path),
      cmocka_unit_test(planar_shortcuts_match_3d),
      cmocka_unit_test(wrap_onset_is_smooth),
      cmocka_unit_test(cylinder_wrap_is_a_helix),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
