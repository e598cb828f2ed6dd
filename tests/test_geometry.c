// test_geometry.c - where things are: the hand site against forward kinematics by hand from
// arm26's segment geometry, the site Jacobian against finite differences, body poses, the
// API's moment arms at the data's pose, and sites in limb files (names, errors).
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sinew/sinew.h"
#include "test_support.h"

#define DEG (3.14159265358979323846 / 180.0)

static sinew_model* arm(void) {
  sinew_error err;
  sinew_model* m = sinew_load(SINEW_ROOT "/limbs/planar_arm.xml", &err);
  if (!m) fail_msg("%s", err.msg);
  return m;
}

// limbs/planar_arm.xml: the shoulder at base (0, 0.8) + (-0.017545, -0.007); the elbow at
// (0.0061, -0.2904) in the humerus; the hand at (0.007, -0.261) in the forearm; both hinges
// about +z with phi = q
static void hand_by_hand(double qs, double qe, double* x, double* y) {
  double sx = -0.017545, sy = 0.8 - 0.007;
  double ex = sx + cos(qs) * 0.0061 - sin(qs) * -0.2904, ey = sy + sin(qs) * 0.0061 + cos(qs) * -0.2904;
  *x = ex + cos(qs + qe) * 0.007 - sin(qs + qe) * -0.261;
  *y = ey + sin(qs + qe) * 0.007 + cos(qs + qe) * -0.261;
}

static void hand_site_is_forward_kinematics(void** state) {
  (void)state;
  sinew_model* m = arm();
  int hand = sinew_model_index(m, SINEW_SITE, "hand");
  assert_int_equal(hand, 0);
  assert_int_equal(sinew_model_count(m, SINEW_SITE), 1);
  assert_string_equal(sinew_model_name(m, SINEW_SITE, 0), "hand");
  sinew_error err;
  const double poses[4][2] = {{0, 90}, {30, 45}, {-40, 120}, {80, 10}};
  for (int k = 0; k < 4; k++) {
    double q[2] = {poses[k][0] * DEG, poses[k][1] * DEG}, pos[3], vel[3], x, y;
    sinew_data* d = sinew_data_new(m, q, NULL, &err);
    assert_non_null(d);
    const double* qq = sinew_outputs(d, SINEW_Q);  // ODE's read-back (within 1e-16 rad)
    assert_int_equal(sinew_site(d, hand, pos, vel, &err), 0);
    hand_by_hand(qq[0], qq[1], &x, &y);
    assert_near(pos[0], x, 1e-12);
    assert_near(pos[1], y, 1e-12);
    assert_near(pos[2], 0.0, 1e-12);
    assert_near(vel[0], 0.0, 1e-12);  // at rest
    // the forearm's pose: origin at the elbow, rotated by qs + qe
    double o[3], R[9];
    assert_int_equal(sinew_body_pose(d, sinew_model_index(m, SINEW_BODY, "r_ulna_radius_hand"), o, R, &err), 0);
    assert_near(R[0], cos(qq[0] + qq[1]), 1e-12);
    assert_near(R[3], sin(qq[0] + qq[1]), 1e-12);
    // Jacobian against central differences of the hand by hand
    double J[6];
    assert_int_equal(sinew_site_jacobian(m, qq, hand, J, &err), 0);
    for (int j = 0; j < 2; j++) {
      double h = 1e-6, qp[2] = {qq[0], qq[1]}, qm[2] = {qq[0], qq[1]}, xp, yp, xm, ym;
      qp[j] += h;
      qm[j] -= h;
      hand_by_hand(qp[0], qp[1], &xp, &yp);
      hand_by_hand(qm[0], qm[1], &xm, &ym);
      assert_near(J[0 * 2 + j], (xp - xm) / (2 * h), 1e-6);
      assert_near(J[1 * 2 + j], (yp - ym) / (2 * h), 1e-6);
      assert_near(J[2 * 2 + j], 0.0, 1e-12);
    }
    // moving: the hand's velocity is J qd
    double qd[2] = {0.7, -1.3};
    assert_int_equal(sinew_set_kinematics(d, qq, qd, &err), 0);
    assert_int_equal(sinew_site(d, hand, NULL, vel, &err), 0);
    assert_near(vel[0], J[0] * qd[0] + J[1] * qd[1], 1e-12);
    assert_near(vel[1], J[2] * qd[0] + J[3] * qd[1], 1e-12);
    // the data's moment arms are the pose's
    double ma[12], mb[12];
    assert_int_equal(sinew_moment_arms(d, ma, &err), 0);
    assert_int_equal(sinew_pose_geometry(m, qq, NULL, mb, NULL, &err), 0);
    for (int i = 0; i < 12; i++) assert_near(ma[i], mb[i], 0.0);
    sinew_data_free(d);
  }
  // out of range
  sinew_data* d = sinew_data_new(m, NULL, NULL, &err);
  double p[3];
  assert_int_equal(sinew_site(d, 1, p, NULL, &err), -1);
  assert_non_null(strstr(err.msg, "site 1 is out of range"));
  assert_int_equal(sinew_body_pose(d, 3, p, NULL, &err), -1);
  sinew_data_free(d);
  sinew_model_free(m);
}

static void bad_sites(void** state) {
  (void)state;
  assert_int_equal(scratch_dir_make("geometry"), 0);
  char* xml = slurp(SINEW_ROOT "/limbs/planar_arm.xml", NULL);
  assert_non_null(xml);
  const char* site = "<site name=\"hand\" pos=\"0.007 -0.261 0\"/>";
  char* at = strstr(xml, site);
  assert_non_null(at);
  const char* variants[3] = {"<site name=\"hand\" pos=\"0.007 -0.261 0\"/><site name=\"hand\" pos=\"0 0 0\"/>",
                             "<site name=\"BRA\" pos=\"0 0 0\"/>", "<site name=\"tip\"/>"};
  const char* want[3] = {"site 'hand' is defined twice", "site 'BRA' has the name of the muscle",
                         "missing attribute 'pos'"};
  for (int k = 0; k < 3; k++) {
    size_t pre = (size_t)(at - xml), len = strlen(xml) + strlen(variants[k]) + 1;
    char* edited = malloc(len);
    memcpy(edited, xml, pre);
    strcpy(edited + pre, variants[k]);
    strcat(edited, at + strlen(site));
    // the fibre-type table by its absolute path: the copy lives elsewhere
    char* ft = strstr(edited, "../muscles/fiber_types.xml");
    assert_non_null(ft);
    char* fixed = malloc(len + strlen(SINEW_ROOT) + 8);
    memcpy(fixed, edited, (size_t)(ft - edited));
    sprintf(fixed + (ft - edited), "%s/muscles/fiber_types.xml%s", SINEW_ROOT, ft + strlen("../muscles/fiber_types.xml"));
    free(edited);
    edited = fixed;
    char path[160];
    snprintf(path, sizeof path, "%s/limbs_bad_site_%d.xml", scratch_dir, k);
    write_text(path, edited);
    free(edited);
    sinew_error err;
    sinew_model* m = sinew_load(path, &err);
    assert_null(m);
    if (!strstr(err.msg, want[k]) || err.line <= 0) fail_msg("%d: %s:%d: %s", k, err.file, err.line, err.msg);
  }
  free(xml);
  scratch_dir_remove();
}

// units and parameters through the API, and NULL arguments as errors
static void units_parameters_and_nulls(void** state) {
  (void)state;
  assert_string_equal(sinew_output_unit(SINEW_Q), "rad");
  assert_string_equal(sinew_output_unit(SINEW_FORCE), "N");
  assert_string_equal(sinew_output_unit(SINEW_ACE), "m/s^2");
  assert_string_equal(sinew_output_unit(SINEW_IB), "pps");
  assert_string_equal(sinew_output_unit(SINEW_ENERGY), "J");
  assert_string_equal(sinew_input_unit(SINEW_JOINT_TORQUE), "N m");
  assert_string_equal(sinew_input_unit(SINEW_EXCITATION_RATE), "1/s");
  assert_null(sinew_output_unit(SINEW_NOUTPUT));
  for (int o = 0; o < SINEW_NOUTPUT; o++) assert_non_null(sinew_output_unit((sinew_output)o));
  sinew_model* m = arm();
  int bra = sinew_model_index(m, SINEW_MUSCLE, "BRA");
  sinew_muscle_params mp;
  assert_int_equal(sinew_muscle_get_params(m, bra, &mp), 0);
  // limbs/planar_arm.xml: BRA mass 0.282356 kg, l0 0.0858 m; F0 = 31.8 N/cm^2 x mass / (1.06 g/cm^3 l0)
  assert_near(mp.l0, 0.0858, 1e-15);
  assert_near(mp.mass, 0.282356, 1e-15);
  assert_near(mp.f0, 31.8e4 * 0.282356 / (1060.0 * 0.0858), 1e-9);
  assert_int_equal(sinew_muscle_fibre_count(m, bra), 2);
  const char* type;
  double frac, sum = 0;
  for (int k = 0; k < 2; k++) {
    assert_int_equal(sinew_muscle_fibre(m, bra, k, &type, &frac), 0);
    assert_near(frac, 0.5, 1e-15);  // BRA: slow 0.5, fast 0.5
    sum += frac;
  }
  assert_near(sum, 1.0, 1e-15);
  assert_int_equal(sinew_muscle_fibre(m, bra, 2, &type, &frac), -1);
  assert_int_equal(sinew_muscle_fibre_count(m, 99), -1);
  sinew_error err;
  double q[2] = {0, 1}, u[6], jac[6];
  assert_int_equal(sinew_hold(NULL, q, NULL, u, NULL, NULL, &err), -1);
  assert_int_equal(sinew_hold(m, NULL, NULL, u, NULL, NULL, &err), -1);
  assert_int_equal(sinew_pose_geometry(m, NULL, NULL, NULL, NULL, &err), -1);
  assert_int_equal(sinew_point_jacobian(m, q, 2, NULL, jac, &err), -1);
  assert_int_equal(sinew_site(NULL, 0, NULL, NULL, &err), -1);
  assert_null(sinew_renderer_new(NULL, "x.cam", 64, 64, &err));
  assert_null(sinew_render(NULL, NULL, &err));
  assert_int_equal(sinew_state_save(NULL, "/tmp/x", &err), -1);
  assert_int_equal(sinew_reset_held(NULL, q, u, &err), -1);
  assert_int_equal(sinew_set_reflexes(NULL, NULL, 0, &err), -1);
  sinew_model_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(hand_site_is_forward_kinematics), cmocka_unit_test(bad_sites),
                                     cmocka_unit_test(units_parameters_and_nulls)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
