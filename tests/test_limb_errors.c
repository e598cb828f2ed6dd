// test_limb_errors.c - bad limb files name the file, the line and the field.
#include <stdio.h>
#include <string.h>

#include "limb.h"
#include "test_support.h"

static void bad_limb(const char* file, int line, const char* what) {
  diag err = {0};
  limb_model* m = limb_load(file, &err);
  assert_null(m);
  assert_string_equal(err.file, file);
  if (err.line != line) fail_msg("%s: line %d, want %d (%s)", file, err.line, line, err.msg);
  if (!strstr(err.msg, what)) fail_msg("'%s' lacks '%s'", err.msg, what);
}

static void bad_limbs(void** state) {
  (void)state;
  bad_limb(TESTS_DATA "/bad_limb_body.xml", 20, "field 'body': no body named 'r_radius'");
  bad_limb(TESTS_DATA "/bad_limb_range.xml", 8, "field 'range': lower limit 40 deg is not below upper limit -20 deg");
  bad_limb(TESTS_DATA "/bad_limb_mass0.xml", 10, "field 'mass' must be positive, got 0 kg");
  bad_limb(TESTS_DATA "/bad_limb_massneg.xml", 7, "field 'mass' must be positive, got -1.8 kg");
  // the hinge angle sign q + offset over q's range, not only q's range (issue 9.5)
  bad_limb(TESTS_DATA "/bad_limb_offset.xml", 10,
           "joint 'r_elbow_flex': field 'offset': the hinge angle sign*q + offset spans [-280, -100] deg");
  // names are identifiers, unique within their kind (issue 9.6)
  bad_limb(TESTS_DATA "/bad_limb_name.xml", 6, "<body>: attribute 'name' must be a name of 1 to 63 letters");
  bad_limb(TESTS_DATA "/bad_limb_dupjoint.xml", 10, "joint 'r_shoulder_elev' is defined twice");
  // fusimotor drives in the spindle's range (issue 9.8)
  bad_limb(TESTS_DATA "/bad_limb_gamma.xml", 14, "muscle 'flexor': field 'gamma_dynamic' must be in [0, 1000] pps");
  // inertias a real body has; nothing ODE asserts on (issues 9.8, 9.14)
  bad_limb(TESTS_DATA "/bad_limb_inertia_tri.xml", 9, "field 'inertia' is not a real body's");
  bad_limb(TESTS_DATA "/bad_limb_inertia_pd.xml", 9, "field 'inertia' must be positive definite");
  bad_limb(TESTS_DATA "/bad_limb_inertia_tiny.xml", 9, "field 'inertia' must be positive definite");
  bad_limb(TESTS_DATA "/bad_limb_gravity.xml", 3, "<limb>: field 'gravity' must be at most 1000 m/s^2");
  bad_limb(TESTS_DATA "/bad_limb_com.xml", 9, "<body>: field 'com' must lie within +-100 m");
  bad_limb(TESTS_DATA "/bad_limb_mass_big.xml", 9, "field 'mass' must be in [1e-06, 10000] kg, got 1e+308 kg");
  bad_limb(TESTS_DATA "/bad_limb_damping.xml", 10, "joint 'r_elbow_flex': field 'damping' must be in [0, 10000]");
  bad_limb(TESTS_DATA "/bad_limb_axis.xml", 10, "joint 'r_elbow_flex': field 'axis' must be nonzero and finite");
  // the path itself (issue 9.17)
  bad_limb(TESTS_DATA "/no_such_limb.xml", 0, "cannot open: No such file or directory");
  bad_limb(TESTS_DATA, 0, "cannot open: it is a directory");
}

static void good_limbs(void** state) {
  (void)state;
  diag err;
  limb_model* m = limb_load(SINEW_ROOT "/limbs/planar_arm.xml", &err);
  assert_non_null(m);
  assert_int_equal(m->njoint, 2);
  assert_int_equal(m->nmuscle, 6);
  assert_string_equal(m->joint_name[0], "r_shoulder_elev");
  assert_string_equal(m->joint_name[1], "r_elbow_flex");
  // VM's F0 equals arm26's max isometric force (mass chosen so, limbs.md A.5)
  assert_near(m->vm->f0[limb_muscle(m, "TRIlong")], 798.52, 0.01);
  assert_near(m->vm->f0[limb_muscle(m, "BRA")], 987.26, 0.01);
  // lmt_max computed as the longest path: every L_max is a valid VM value
  for (int i = 0; i < m->nmuscle; i++) assert_true(m->vm->lmax[i] > 0.9 && m->vm->lmax[i] < 1.75);
  limb_free(m);
  m = limb_load(SINEW_ROOT "/limbs/cat_hindlimb.xml", &err);
  assert_non_null(m);
  assert_int_equal(m->nmuscle, 31);
  // (the file's masses have 7 decimals of kg: F0 to 1e-4 relative)
  // sol and mg: Spector et al. 1980's P0, calibrated for walking (issue 21; the file's comments)
  assert_near(m->vm->f0[limb_muscle(m, "sol")], 20.8, 2e-3);
  assert_near(m->vm->f0[limb_muscle(m, "mg")], 96.6, 9e-3);
  limb_free(m);
  // a limb muscle that takes its parameters from a muscle file (the VM4 example)
  m = limb_load(TESTS_DATA "/limb_muscle_file.xml", &err);
  if (!m) fail_msg("%s:%d: %s", err.file, err.line, err.msg);
  assert_int_equal(m->nmuscle, 1);
  assert_near(m->vm->f0[0], 661.7647, 1e-4);
  assert_near(m->vm->lmt_max[0], 0.318, 0.0);
  assert_near(m->gamma_static[0], 40.0, 0.0);
  assert_int_equal(m->vm->group_num[0], 2);
  limb_free(m);
}

// a two-body limb with one muscle, names given (written into the scratch folder)
static const char* clash_limb(const char* body, const char* joint, const char* muscle) {
  static char path[128];
  snprintf(path, sizeof path, "%s/clash.xml", scratch_dir);
  char text[2048];
  snprintf(text, sizeof text,
           "<limb name=\"clash\" planar=\"true\" fiber_types=\"%s/muscles/fiber_types.xml\">\n"
           "  <body name=\"base\">\n"
           "    <body name=\"%s\" pos=\"0 0 0\" mass=\"1\" com=\"0 -0.1 0\" inertia=\"0.01 0.01 0.01\">\n"
           "      <joint name=\"%s\" axis=\"0 0 1\" range=\"-90 90\"/>\n"
           "    </body>\n"
           "  </body>\n"
           "  <muscle name=\"%s\" mass=\"0.1\" l0=\"0.05\" l0t=\"0.02\" lmt_max=\"0.095\" pennation=\"0\" ur=\"0.6\"\n"
           "          recruitment=\"continuous\"><fibers type=\"slow\" fraction=\"0.5\"/><fibers type=\"fast\" fraction=\"0.5\"/>\n"
           "    <path><point body=\"base\" pos=\"0.02 -0.05 0\"/><point body=\"%s\" pos=\"0.03 -0.05 0\"/></path>\n"
           "  </muscle>\n"
           "</limb>\n",
           SINEW_ROOT, body, joint, muscle, body);
  write_text(path, text);
  return path;
}

// issue 18.7: a muscle and a body (or joint) of one name made --set-param NAME.attr go to the
// muscle silently; names are unique across kinds
static void names_are_unique_across_kinds(void** state) {
  (void)state;
  assert_int_equal(scratch_dir_make("limb_errors"), 0);
  diag err;
  limb_model* m = limb_load(clash_limb("arm", "elbow", "flexor"), &err);
  if (!m) fail_msg("%s:%d: %s", err.file, err.line, err.msg);
  limb_free(m);
  bad_limb(clash_limb("arm", "elbow", "arm"), 8, "muscle 'arm' has the name of the body on line 3");
  bad_limb(clash_limb("arm", "elbow", "elbow"), 8, "muscle 'elbow' has the name of the joint on line 4");
  bad_limb(clash_limb("arm", "arm", "flexor"), 4, "joint 'arm' has the name of the body on line 3");
  // the shipped limbs have names of their own
  static const char* const shipped[] = {SINEW_ROOT "/limbs/planar_arm.xml", SINEW_ROOT "/limbs/cat_hindlimb.xml"};
  for (int k = 0; k < 2; k++) {
    m = limb_load(shipped[k], &err);
    if (!m) fail_msg("%s:%d: %s", err.file, err.line, err.msg);
    limb_free(m);
  }
  assert_int_equal(scratch_dir_remove(), 0);
}

// the line on which the start tag that opens with `open` ends in file (libxml2 reports an
// element at the end of its start tag)
static int tag_end_line(const char* file, const char* open) {
  char* text = slurp(file, NULL);
  assert_non_null(text);
  char* at = strstr(text, open);
  assert_non_null(at);
  char* end = strchr(at, '>');
  int line = 1;
  for (char* c = text; c < end; c++) line += *c == '\n';
  free(text);
  return line;
}

static void bad_override(const char* file, const char* const* keys, const double* values, int n, int line,
                         const char* what) {
  diag err = {0};
  limb_model* m = limb_load_overrides(file, keys, values, n, &err);
  assert_null(m);
  if (err.line != line) fail_msg("line %d, want %d (%s)", err.line, line, err.msg);
  if (!strstr(err.msg, what)) fail_msg("'%s' lacks '%s'", err.msg, what);
}

// issue 18, low: two keys on one element blamed the first; a <muscle file> override was
// refused as an unknown attribute of the limb file
static void overrides_blame_their_own_key(void** state) {
  (void)state;
  const char* arm = SINEW_ROOT "/limbs/planar_arm.xml";
  const char* k1[] = {"BIClong.mass", "BIClong.l0"};
  const double v1[] = {0.3, 100};
  const int bic = tag_end_line(arm, "<muscle name=\"BIClong\"");
  bad_override(arm, k1, v1, 2, bic, "field 'l0': l0 must be in (0, 2] m, got 100 (set by the override 'BIClong.l0')");
  const char* k2[] = {"BIClong.l0", "BIClong.mass"};
  bad_override(arm, k2, v1 + 1, 1, bic, "(set by the override 'BIClong.l0')");
  const double v2[] = {100, 0.3};
  bad_override(arm, k2, v2, 2, bic, "(set by the override 'BIClong.l0')");
  const char* k3[] = {"flexor.mass"};
  const double v3[] = {0.3};
  bad_override(TESTS_DATA "/limb_muscle_file.xml", k3, v3, 1, 16,
               "override 'flexor.mass': muscle 'flexor' takes its parameters from its muscle file "
               "'../../muscles/vm4_example.xml', which overrides do not change");
  const char* k4[] = {"flexor.fibers.slow.fraction"};
  bad_override(TESTS_DATA "/limb_muscle_file.xml", k4, v3, 1, 16, "takes its parameters from its muscle file");
  // its gammas are the limb file's own
  const char* k5[] = {"flexor.gamma_static"};
  const double v5[] = {30};
  diag err;
  limb_model* m = limb_load_overrides(TESTS_DATA "/limb_muscle_file.xml", k5, v5, 1, &err);
  if (!m) fail_msg("%s", err.msg);
  assert_near(m->gamma_static[0], 30.0, 0.0);
  limb_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(bad_limbs), cmocka_unit_test(good_limbs),
                                     cmocka_unit_test(names_are_unique_across_kinds),
                                     cmocka_unit_test(overrides_blame_their_own_key)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
