// test_import_osim.c - sinew import-osim: arm26 against limbs.md D.1 and limbs/planar_arm.xml,
// refusals and malformed documents (file:line, nothing written), and the finite wrap
// cylinder against a brute-force shortest path.
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "limb.h"
#include "osim_import.h"
#include "sinew/units.h"
#include "test_support.h"

#define DEG SINEW_DEG
#define PI SINEW_PI

static char limbs_dir[128];

// a scratch tree <scratch>/limbs beside <scratch>/muscles -> the shipped muscles, so that the
// imported files' fiber_types="../muscles/fiber_types.xml" resolves
static int setup(void** state) {
  (void)state;
  if (scratch_dir_make("import")) fail_msg("no scratch folder");
  snprintf(limbs_dir, sizeof limbs_dir, "%s/limbs", scratch_dir);
  char mus[160];
  snprintf(mus, sizeof mus, "%s/muscles", scratch_dir);
  if (mkdir(limbs_dir, 0700) || symlink(SINEW_ROOT "/muscles", mus)) fail_msg("scratch tree");
  return 0;
}
static int teardown(void** state) {
  (void)state;
  char path[160];
  snprintf(path, sizeof path, "%s/muscles", scratch_dir);
  unlink(path);
  // remove what the tests left in limbs/
  char cmd[256];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", limbs_dir);
  if (system(cmd)) return -1;
  return scratch_dir_remove();
}

// a limb file that must load
static limb_model* load_or_fail(const char* path) {
  diag err;
  limb_model* m = limb_load(path, &err);
  if (!m) fail_msg("%s:%d: %s", err.file, err.line, err.msg);
  return m;
}

static limb_model* import_and_load(int flags, const char* name) {
  char out[200];
  snprintf(out, sizeof out, "%s/%s", limbs_dir, name);
  diag err;
  if (osim_import(SINEW_ROOT "/limbs/arm26.osim", out, flags | OSIM_SKIP_UNSUPPORTED, NULL, NULL, NULL, NULL, 0, &err))
    fail_msg("%s:%d: %s", err.file, err.line, err.msg);
  limb_model* m = load_or_fail(out);
  return m;
}

// analytic moment arms r = -dL/dq about joint j at q
static void arms(const limb_model* m, const double* q, int j, double* r) {
  limb_kin* k = limb_kin_new(m);
  limb_path* p = limb_path_new(m);
  double qd[8];
  limb_eval_unit_rate(m, q, j, qd, k, p);
  for (int i = 0; i < m->nmuscle; i++) r[i] = -p->vmt[i];
  limb_kin_free(k);
  limb_path_free(p);
}

// limbs.md D.1, elbow moment arms [cm], 3-D column, shoulder 0, elbow 0..130 deg by 10:
// TRI* (all three heads), BIC* (both heads), BRA
static const double d1_tri[14] = {-2.01, -2.32, -2.41, -2.41, -2.35, -2.25, -2.12,
                                  -1.97, -1.98, -1.99, -2.00, -1.99, -1.97, -1.94};
static const double d1_bic[14] = {0.94, 1.53, 2.10, 2.65, 3.16, 3.63, 4.05, 4.41, 4.69, 4.88, 4.94, 4.85, 4.56, 4.03};
static const double d1_bra[14] = {1.51, 1.43, 1.36, 1.30, 1.26, 1.39, 1.67, 1.91, 2.12, 2.27, 2.37, 2.40, 2.35, 2.23};

static void test_arm26_3d_elbow_against_d1(void** state) {
  (void)state;
  limb_model* m = import_and_load(0, "arm26_3d.xml");
  assert_int_equal(m->planar, 0);
  assert_int_equal(m->njoint, 2);
  assert_int_equal(m->nmuscle, 6);
  int el = limb_joint(m, "r_elbow_flex");
  assert_true(el >= 0);
  double worst[6] = {0};
  for (int a = 0; a < 14; a++) {
    double q[2] = {0, 0}, r[6];
    q[el] = 10.0 * a * DEG;
    arms(m, q, el, r);
    for (int i = 0; i < 6; i++) {
      const char* n = m->muscle_name[i];
      double want = (n[0] == 'T' ? d1_tri : n[0] == 'B' && n[1] == 'I' ? d1_bic : d1_bra)[a] * 0.01;
      assert_near(r[i], want, 1e-3);
      if (fabs(r[i] - want) > worst[i]) worst[i] = fabs(r[i] - want);
    }
  }
  for (int i = 0; i < 6; i++) print_message("%s elbow |r - D.1 3-D| <= %.4f mm\n", m->muscle_name[i], worst[i] * 1e3);
  limb_free(m);
}

// --planar (with the planar arm's shoulder range, as its header says) against
// limbs/planar_arm.xml: every muscle's moment arms about both joints, the elbow 0..130 at
// shoulder 0 and 60, the shoulder -67.5..90 at elbow 0 and 90, every 2.5 deg, within 0.5 mm.
// The shoulder's paths of TRIlong, BIClong and BICshort are the importer's fit to the 3-D
// model, which planar_arm.xml's equal to its 0.01 mm digits.
static void test_arm26_planar_against_planar_arm(void** state) {
  (void)state;
  char out[200], rep[200];
  snprintf(out, sizeof out, "%s/arm26_planar.xml", limbs_dir);
  snprintf(rep, sizeof rep, "%s/arm26_planar.md", limbs_dir);
  const char* coord[1] = {"r_shoulder_elev"};
  const double lo_hi[2] = {-67.5 * DEG, 90.0 * DEG};
  diag err;
  if (osim_import(SINEW_ROOT "/limbs/arm26.osim", out, OSIM_PLANAR | OSIM_SKIP_UNSUPPORTED, NULL, rep, coord, lo_hi, 1, &err))
    fail_msg("%s:%d: %s", err.file, err.line, err.msg);
  limb_model* m = load_or_fail(out);
  limb_model* ref = limb_load(SINEW_ROOT "/limbs/planar_arm.xml", &err);
  assert_non_null(ref);
  assert_int_equal(m->planar, 1);
  double worst[2] = {0, 0};
  int n = 0;
  for (int pass = 0; pass < 2; pass++) {
    int jm = limb_joint(m, pass ? "r_shoulder_elev" : "r_elbow_flex");
    int jr = limb_joint(ref, pass ? "r_shoulder_elev" : "r_elbow_flex");
    int other_m = limb_joint(m, pass ? "r_elbow_flex" : "r_shoulder_elev");
    int other_r = limb_joint(ref, pass ? "r_elbow_flex" : "r_shoulder_elev");
    for (int o = 0; o < 2; o++)
      for (double a = pass ? -67.5 : 0; a <= (pass ? 90 : 130) + 1e-9; a += 2.5) {
        double qm[2] = {0, 0}, qr[2] = {0, 0}, rm[6], rr[6];
        qm[jm] = qr[jr] = a * DEG;
        qm[other_m] = qr[other_r] = (o ? (pass ? 90.0 : 60.0) : 0.0) * DEG;
        arms(m, qm, jm, rm);
        arms(ref, qr, jr, rr);
        for (int i = 0; i < 6; i++) {
          int k = limb_muscle(ref, m->muscle_name[i]);
          assert_true(k >= 0);
          assert_near(rm[i], rr[k], 0.5e-3);
          worst[pass] = fmax(worst[pass], fabs(rm[i] - rr[k]));
          n++;
        }
      }
  }
  assert_true(n > 500);
  // the fit is in the report
  FILE* fp = fopen(rep, "r");
  assert_non_null(fp);
  char line[1024];
  int fitted = 0;
  while (fgets(line, sizeof line, fp)) fitted += strstr(line, "fitted about 'r_shoulder_elev'") != NULL;
  fclose(fp);
  assert_int_equal(fitted, 3);  // TRIlong, BIClong, BICshort; the elbow keeps its projection
  print_message("--planar vs planar_arm.xml: |dr| <= %.4f mm at the elbow, %.4f mm at the shoulder\n", worst[0] * 1e3,
                worst[1] * 1e3);
  limb_free(ref);
  limb_free(m);
}

// the imported 3-D arm's shoulder moment arms of the muscles over the humeral heads (TRIlong,
// BIClong), elbow 0: continuous over the shoulder's range, where BIClong's scapular point
// lies inside BIClonghh too (31.3 to 91.1 deg: the surface shrinks, where OpenSim's path goes
// straight and r jumps by 1.0 and 1.4 mm). Sampled every 0.5 deg, the five largest steps in r
// are each narrowed by halving (the half with the larger step kept) to 0.5 / 2^12 deg: a
// jump keeps its size there, a steep but continuous r falls to nothing. The analytic r
// agrees with the length's central difference at every sample.

static double lmt_at(const limb_model* m, int js, int i, double deg) {
  limb_kin* k = limb_kin_new(m);
  limb_path* p = limb_path_new(m);
  double q[2] = {0, 0};
  q[js] = deg * DEG;
  limb_forward(m, q, NULL, k);
  limb_path_eval(m, k, p);
  double l = p->lmt[i];
  limb_kin_free(k);
  limb_path_free(p);
  return l;
}

static double r_at(const limb_model* m, int js, int je, int i, double deg) {
  double q[2] = {0, 0}, r[6];
  q[js] = deg * DEG;
  q[je] = 0.0;
  arms(m, q, js, r);
  return r[i];
}

static void test_arm26_3d_shoulder_continuous(void** state) {
  (void)state;
  limb_model* m = load_or_fail(SINEW_ROOT "/limbs/arm26_3d.xml");
  const int js = limb_joint(m, "r_shoulder_elev"), je = limb_joint(m, "r_elbow_flex");
  static const char* const names[2] = {"TRIlong", "BIClong"};
  enum { N = 539 };  // -90 .. 179 by 0.5
  for (int k = 0; k < 2; k++) {
    const int i = limb_muscle(m, names[k]);
    assert_true(i >= 0);
    static double r[N];
    static int done[N];
    for (int a = 0; a < N; a++) r[a] = r_at(m, js, je, i, -90.0 + 0.5 * a), done[a] = 0;
    double worst_step = 0, worst_fine = 0, at = 0;
    for (int pick = 0; pick < 5; pick++) {
      int big = -1;
      for (int a = 0; a < N - 1; a++)
        if (!done[a] && (big < 0 || fabs(r[a + 1] - r[a]) > fabs(r[big + 1] - r[big]))) big = a;
      done[big] = 1;
      double lo = -90.0 + 0.5 * big, hi = lo + 0.5, rlo = r[big], rhi = r[big + 1];
      if (fabs(rhi - rlo) > worst_step) worst_step = fabs(rhi - rlo);
      for (int h = 0; h < 12; h++) {
        double mid = 0.5 * (lo + hi), rm = r_at(m, js, je, i, mid);
        if (fabs(rm - rlo) > fabs(rhi - rm)) hi = mid, rhi = rm;
        else lo = mid, rlo = rm;
      }
      if (fabs(rhi - rlo) > worst_fine) worst_fine = fabs(rhi - rlo), at = lo;
    }
    print_message("%s shoulder r: largest 0.5 deg step %.2f mm, at 1.2e-4 deg %.4f mm (near %.5f deg)\n", names[k],
                  worst_step * 1e3, worst_fine * 1e3, at);
    assert_true(worst_fine < 0.02e-3);
    // the analytic r (the end directions) against the length's central difference
    double worst_fd = 0;
    for (int a = 1; a < N - 1; a++) {
      const double deg = -90.0 + 0.5 * a, h = 1e-4;
      const double fd = -(lmt_at(m, js, i, deg + h) - lmt_at(m, js, i, deg - h)) / (2 * h * DEG);
      worst_fd = fmax(worst_fd, fabs(fd - r[a]));
    }
    print_message("%s: |r - (-dL/dq by differences)| <= %.2e m\n", names[k], worst_fd);
    assert_true(worst_fd < 1e-6);
  }
  // the heads engage: BIClong over its head with the arm at the side, TRIlong over its own
  // at 90 deg, and BIClong stays a flexor of the shoulder from -90 to 75 deg
  limb_kin* kin = limb_kin_new(m);
  limb_path* p = limb_path_new(m);
  double q[2] = {0, 0}, qd[2] = {0, 0};
  limb_forward(m, q, qd, kin);
  limb_path_eval(m, kin, p);
  int wrapped_bic = 0, wrapped_tri = 0;
  const int ib = limb_muscle(m, "BIClong"), it = limb_muscle(m, "TRIlong");
  for (int s = m->point_adr[ib]; s < (ib + 1 < m->nmuscle ? m->point_adr[ib + 1] : m->npoint); s++)
    if (m->point_wrap[s] >= 0 && p->wrapped[s]) wrapped_bic = 1;
  q[js] = 90.0 * DEG;
  limb_forward(m, q, qd, kin);
  limb_path_eval(m, kin, p);
  for (int s = m->point_adr[it]; s < (it + 1 < m->nmuscle ? m->point_adr[it + 1] : m->npoint); s++)
    if (m->point_wrap[s] >= 0 && !strcmp(m->wrap_name[m->point_wrap[s]], "TRIlonghh") && p->wrapped[s]) wrapped_tri = 1;
  assert_true(wrapped_bic);
  assert_true(wrapped_tri);
  // with its scapular point inside BIClonghh (60 deg), BIClong wraps the shrunk head
  q[js] = 60.0 * DEG;
  limb_forward(m, q, qd, kin);
  limb_path_eval(m, kin, p);
  int shrunk_bic = 0;
  for (int s = m->point_adr[ib]; s < m->point_adr[ib] + m->point_num[ib] - 1; s++)
    if (m->point_wrap[s] >= 0 && p->wrapped[s] == LIMB_WRAP_SHRUNK) shrunk_bic = 1;
  assert_true(shrunk_bic);
  for (double a = -90; a <= 75; a += 5) assert_true(r_at(m, js, je, ib, a) > 0.0);
  limb_kin_free(kin);
  limb_path_free(p);
  limb_free(m);
}

// the tendon's pull on the bodies does the work the path's velocity says: with every muscle
// at 1 N, the bodies' loads' power sum (f . v + tau . w, about each body's origin) is
// -sum vmt, over the shoulder's range with both joints moving. That holds the loads to the
// moment arms where the path wraps a shrunk head (BIClong, 31 to 91 deg), whose size term
// acts at the ends, not along the straight parts.
static void test_arm26_3d_loads_do_the_paths_work(void** state) {
  (void)state;
  limb_model* m = load_or_fail(SINEW_ROOT "/limbs/arm26_3d.xml");
  const int js = limb_joint(m, "r_shoulder_elev"), je = limb_joint(m, "r_elbow_flex");
  limb_kin* k = limb_kin_new(m);
  limb_path* p = limb_path_new(m);
  double* force = calloc((size_t)m->nmuscle, sizeof(double));
  double* load = calloc(6 * (size_t)m->nbody, sizeof(double));
  assert_non_null(force);
  assert_non_null(load);
  for (int i = 0; i < m->nmuscle; i++) force[i] = 1.0;
  double worst = 0.0;
  int shrunk = 0;
  for (double deg = -85.0; deg <= 175.0; deg += 2.5) {
    double q[2] = {0, 0}, qd[2] = {0, 0};
    q[js] = deg * DEG, q[je] = (30.0 + 0.3 * (deg + 85.0)) * DEG;
    qd[js] = 0.8, qd[je] = -1.3;
    limb_forward(m, q, qd, k);
    limb_path_eval(m, k, p);
    for (int s = 0; s < m->npoint; s++) shrunk += p->wrapped[s] == LIMB_WRAP_SHRUNK;
    memset(load, 0, 6 * (size_t)m->nbody * sizeof(double));
    limb_path_loads(m, p, force, k->x, load);
    double power = 0.0, want = 0.0;
    for (int b = 1; b < m->nbody; b++)
      for (int c = 0; c < 3; c++) power += load[6 * b + c] * k->v[3 * b + c] + load[6 * b + 3 + c] * k->w[3 * b + c];
    for (int i = 0; i < m->nmuscle; i++) want -= p->vmt[i];
    assert_near(power, want, 1e-12);
    worst = fmax(worst, fabs(power - want));
  }
  assert_true(shrunk > 0);
  print_message("loads' power against -sum vmt: |difference| <= %.1e W per N (%d shrunk segments)\n", worst, shrunk);
  free(force);
  free(load);
  limb_kin_free(k);
  limb_path_free(p);
  limb_free(m);
}

// the planar arm's shoulder moment arms of TRIlong, BIClong and BICshort (elbow 0, over the
// planar arm's shoulder range -67.5..90 by 0.25 deg, which holds the issue's -60..90) within
// 2 mm of the imported 3-D model's, humeral heads and all
static void test_planar_arm_shoulder_against_3d(void** state) {
  (void)state;
  limb_model* m3 = load_or_fail(SINEW_ROOT "/limbs/arm26_3d.xml");
  limb_model* m2 = load_or_fail(SINEW_ROOT "/limbs/planar_arm.xml");
  static const char* const names[3] = {"TRIlong", "BIClong", "BICshort"};
  double worst[3] = {0};
  for (double a = -67.5; a <= 90 + 1e-9; a += 0.25) {
    for (int k = 0; k < 3; k++) {
      double r3 = r_at(m3, limb_joint(m3, "r_shoulder_elev"), limb_joint(m3, "r_elbow_flex"), limb_muscle(m3, names[k]), a);
      double r2 = r_at(m2, limb_joint(m2, "r_shoulder_elev"), limb_joint(m2, "r_elbow_flex"), limb_muscle(m2, names[k]), a);
      assert_near(r2, r3, 2e-3);
      if (fabs(r2 - r3) > worst[k]) worst[k] = fabs(r2 - r3);
    }
  }
  for (int k = 0; k < 3; k++) print_message("%s shoulder: planar arm within %.3f mm of the 3-D model\n", names[k], worst[k] * 1e3);
  limb_free(m2);
  limb_free(m3);
}

// ---------------------------------------------------------------------------
// refusals and malformed documents

static const char* head = "<?xml version=\"1.0\"?>\n<OpenSimDocument Version=\"%s\">\n<Model name=\"t\">\n";
// a one-hinge model whose parts the tests replace: %1$s body mass, %2$s the joint's child
// socket, %3$s the muscle's second point's body, %4$s an extra element in ForceSet objects
static const char* body_fmt =
    "<Ground name=\"ground\"/>\n"
    "<BodySet><objects>\n"
    "<Body name=\"arm\"><mass>%s</mass><mass_center>0 -0.1 0</mass_center><inertia>0.01 0.01 0.01 0 0 0</inertia></Body>\n"
    "</objects></BodySet>\n"
    "<JointSet><objects>\n"
    "<PinJoint name=\"j\">\n"
    "<socket_parent_frame>g_off</socket_parent_frame>\n"
    "%s\n"
    "<coordinates><Coordinate name=\"q\"><range>-1 1</range></Coordinate></coordinates>\n"
    "<frames>\n"
    "<PhysicalOffsetFrame name=\"g_off\"><socket_parent>/ground</socket_parent><translation>0 1 0</translation></PhysicalOffsetFrame>\n"
    "<PhysicalOffsetFrame name=\"a_off\"><socket_parent>/bodyset/arm</socket_parent></PhysicalOffsetFrame>\n"
    "</frames>\n"
    "</PinJoint>\n"
    "</objects></JointSet>\n"
    "<ForceSet><objects>\n"
    "<Thelen2003Muscle name=\"m\">\n"
    "<GeometryPath><PathPointSet><objects>\n"
    "<PathPoint name=\"p1\"><socket_parent_frame>/ground</socket_parent_frame><location>0.02 1.0 0</location></PathPoint>\n"
    "<PathPoint name=\"p2\"><socket_parent_frame>%s</socket_parent_frame><location>0.02 -0.1 0</location></PathPoint>\n"
    "</objects></PathPointSet></GeometryPath>\n"
    "<max_isometric_force>100</max_isometric_force><optimal_fiber_length>0.05</optimal_fiber_length>\n"
    "<tendon_slack_length>0.04</tendon_slack_length>\n"
    "</Thelen2003Muscle>\n"
    "%s\n"
    "</objects></ForceSet>\n"
    "</Model>\n</OpenSimDocument>\n";

// write a test model into scratch/in.osim; import it to limbs/out.xml; the status
static int import_text(const char* version, const char* mass, const char* child_sock, const char* p2_body,
                       const char* extra, int flags, diag* err) {
  char in[200], out[200];
  snprintf(in, sizeof in, "%s/in.osim", scratch_dir);
  snprintf(out, sizeof out, "%s/out.xml", limbs_dir);
  unlink(out);
  FILE* fp = fopen(in, "w");
  assert_non_null(fp);
  fprintf(fp, head, version);
  fprintf(fp, body_fmt, mass, child_sock, p2_body, extra);
  fclose(fp);
  return osim_import(in, out, flags, NULL, NULL, NULL, NULL, 0, err);
}

static int out_exists(void) {
  char out[200];
  snprintf(out, sizeof out, "%s/out.xml", limbs_dir);
  return access(out, F_OK) == 0;
}

static const char* CHILD = "<socket_child_frame>a_off</socket_child_frame>";

static void test_minimal_model_imports(void** state) {
  (void)state;
  diag err;
  if (import_text("40000", "1.5", CHILD, "/bodyset/arm", "", 0, &err)) fail_msg("%s:%d: %s", err.file, err.line, err.msg);
  assert_true(out_exists());
  char out[200];
  snprintf(out, sizeof out, "%s/out.xml", limbs_dir);
  limb_model* m = load_or_fail(out);
  assert_int_equal(m->njoint, 1);
  assert_near(m->body_pos[3 * 1 + 1], 1.0, 1e-15);  // the joint centre at the ground offset
  assert_near(m->body_mass[1], 1.5, 1e-15);
  limb_free(m);
}

// each case: a broken model, the line the error must name, a word of the message
static void expect_error(int rc, const diag* err, int line, const char* word) {
  assert_int_equal(rc, -1);
  if (err->line != line || !strstr(err->msg, word))
    fail_msg("want line %d and '%s', got %s:%d: %s", line, word, err->file, err->line, err->msg);
  assert_true(strstr(err->file, "in.osim") != NULL);
  assert_false(out_exists());
}

static void test_malformed_documents(void** state) {
  (void)state;
  diag err;
  expect_error(import_text("30000", "1", CHILD, "/bodyset/arm", "", 0, &err), &err, 2, "upgrade");
  expect_error(import_text("40000", "-1", CHILD, "/bodyset/arm", "", 0, &err), &err, 6, "negative");
  expect_error(import_text("40000", "nan", CHILD, "/bodyset/arm", "", 0, &err), &err, 6, "finite");
  expect_error(import_text("40000", "1", "", "/bodyset/arm", "", 0, &err), &err, 9, "socket_child_frame");
  expect_error(import_text("40000", "1", CHILD, "/bodyset/forearm", "", 0, &err), &err, 23, "forearm");
  expect_error(import_text("40000", "1", "<socket_child_frame>nowhere</socket_child_frame>", "/bodyset/arm", "", 0, &err),
               &err, 11, "nowhere");
}

// a CustomJoint: a hinge from one LinearFunction rotation, and a SimmSpline translation
// refused at its line (skipped: the axis stays at 0)
static void test_custom_joint_and_spline(void** state) {
  (void)state;
  static const char* const joint_fmt =
      "<CustomJoint name=\"j\">\n"
      "<socket_parent_frame>g_off</socket_parent_frame>\n"
      "<socket_child_frame>a_off</socket_child_frame>\n"
      "<coordinates><Coordinate name=\"q\"><range>-1 1</range><default_value>0.5</default_value></Coordinate></coordinates>\n"
      "<SpatialTransform>\n"
      "<TransformAxis name=\"rotation1\"><coordinates>q</coordinates><axis>0.6 0 0.8</axis>"
      "<LinearFunction name=\"function\"><coefficients>-1 0</coefficients></LinearFunction></TransformAxis>\n"
      "<TransformAxis name=\"translation1\"><coordinates>q</coordinates><axis>1 0 0</axis>"
      "%s</TransformAxis>\n"
      "</SpatialTransform>\n"
      "<frames>\n"
      "<PhysicalOffsetFrame name=\"g_off\"><socket_parent>/ground</socket_parent><translation>0 1 0</translation></PhysicalOffsetFrame>\n"
      "<PhysicalOffsetFrame name=\"a_off\"><socket_parent>/bodyset/arm</socket_parent></PhysicalOffsetFrame>\n"
      "</frames>\n"
      "</CustomJoint>";
  const char* fns[2] = {"<Constant name=\"function\"><value>0</value></Constant>",
                        "<SimmSpline name=\"function\"><x>0 1</x><y>0 0.01</y></SimmSpline>"};
  for (int k = 0; k < 2; k++) {
    char joint[2048], doc[8192], in[200], out[200];
    snprintf(joint, sizeof joint, joint_fmt, fns[k]);
    // the one-hinge model with its PinJoint replaced
    char base[8192];
    snprintf(base, sizeof base, body_fmt, "1", CHILD, "/bodyset/arm", "");
    char* a = strstr(base, "<PinJoint");
    char* b = strstr(base, "</PinJoint>") + strlen("</PinJoint>");
    snprintf(doc, sizeof doc, head, "40000");
    size_t n = strlen(doc);
    snprintf(doc + n, sizeof doc - n, "%.*s%s%s", (int)(a - base), base, joint, b);
    snprintf(in, sizeof in, "%s/in.osim", scratch_dir);
    snprintf(out, sizeof out, "%s/out.xml", limbs_dir);
    unlink(out);
    write_text(in, doc);
    diag err;
    int rc = osim_import(in, out, 0, NULL, NULL, NULL, NULL, 0, &err);
    if (k == 0) {
      if (rc) fail_msg("%s:%d: %s", err.file, err.line, err.msg);
      limb_model* m = load_or_fail(out);
      assert_near(m->joint_axis[0], 0.6, 1e-15);
      assert_near(m->joint_axis[2], 0.8, 1e-15);
      assert_near(m->joint_sign[0], -1.0, 0);
      assert_near(m->joint_init[0], 0.5, 1e-8);
      limb_free(m);
    } else {
      expect_error(rc, &err, 15, "SimmSpline");
      if (osim_import(in, out, OSIM_SKIP_UNSUPPORTED, NULL, NULL, NULL, NULL, 0, &err)) fail_msg("%s:%d: %s", err.file, err.line, err.msg);
    }
  }
}

// each unsupported element refused by name with its line; --skip-unsupported lists it
static void test_unsupported_refused_and_skipped(void** state) {
  (void)state;
  static const char* const extra[] = {
      "<CoordinateActuator name=\"act\"/>",
      "<Thelen2003Muscle name=\"m2\"><GeometryPath><PathPointSet><objects>"
      "<ConditionalPathPoint name=\"c\"/></objects></PathPointSet></GeometryPath></Thelen2003Muscle>",
      "<Thelen2003Muscle name=\"m2\"><GeometryPath><PathPointSet><objects>"
      "<MovingPathPoint name=\"mv\"/></objects></PathPointSet></GeometryPath></Thelen2003Muscle>",
  };
  static const char* const tag[] = {"CoordinateActuator", "ConditionalPathPoint", "MovingPathPoint"};
  for (int k = 0; k < 3; k++) {
    diag err;
    expect_error(import_text("40000", "1", CHILD, "/bodyset/arm", extra[k], 0, &err), &err, 28, tag[k]);
  }
  // constraints and contact geometry, in their own sets after the forces
  diag err;
  char in[200], out[200], rep[200];
  snprintf(in, sizeof in, "%s/in.osim", scratch_dir);
  snprintf(out, sizeof out, "%s/out.xml", limbs_dir);
  snprintf(rep, sizeof rep, "%s/report.md", scratch_dir);
  FILE* fp = fopen(in, "w");
  fprintf(fp, head, "40000");
  fputs("<ConstraintSet><objects>\n<CoordinateCouplerConstraint name=\"cc\"/>\n</objects></ConstraintSet>\n", fp);
  fputs("<ContactGeometrySet><objects>\n<ContactSphere name=\"ball\"/>\n</objects></ContactGeometrySet>\n", fp);
  fprintf(fp, body_fmt, "1", CHILD, "/bodyset/arm", "");
  fclose(fp);
  assert_int_equal(osim_import(in, out, 0, NULL, NULL, NULL, NULL, 0, &err), -1);
  assert_int_equal(err.line, 5);
  assert_non_null(strstr(err.msg, "CoordinateCouplerConstraint"));
  assert_false(out_exists());
  if (osim_import(in, out, OSIM_SKIP_UNSUPPORTED, NULL, rep, NULL, NULL, 0, &err)) fail_msg("%s:%d: %s", err.file, err.line, err.msg);
  assert_true(out_exists());
  FILE* rp = fopen(rep, "r");
  assert_non_null(rp);
  char buf[8192];
  size_t n = fread(buf, 1, sizeof buf - 1, rp);
  buf[n] = '\0';
  fclose(rp);
  assert_non_null(strstr(buf, "in.osim:5: <CoordinateCouplerConstraint name='cc'>"));
  assert_non_null(strstr(buf, "in.osim:8: <ContactSphere name='ball'>"));
  unlink(rep);
}

// ---------------------------------------------------------------------------
// the finite cylinder against a brute-force shortest path

static limb_model* cylinder_model(double length) {
  char path[200];
  snprintf(path, sizeof path, "%s/cyl.xml", limbs_dir);
  FILE* fp = fopen(path, "w");
  assert_non_null(fp);
  fprintf(fp,
          "<limb name=\"cyl\">\n<body name=\"base\" pos=\"0 0 0\">\n"
          "<wrap name=\"c\" type=\"cylinder\" center=\"0 0 0\" axis=\"0 0 1\" radius=\"0.02\"%s/>\n"
          "<body name=\"b\" pos=\"0 0 0\" mass=\"1\" com=\"0 0 0\" inertia=\"0.01 0.01 0.01\">\n"
          "<joint name=\"j\" axis=\"0 0 1\" range=\"-90 90\"/>\n</body>\n</body>\n"
          "<muscle name=\"m\" mass=\"0.01\" l0=\"0.05\" l0t=\"0.05\" pennation=\"0\" lmt_max=\"0.12\" recruitment=\"continuous\" ur=\"0.8\">\n"
          "<fibers type=\"slow\" fraction=\"1\"/>\n<path>\n"
          "<point body=\"base\" pos=\"0.05 0.05 0\"/>\n<wrap surface=\"c\" dir=\"ccw\"/>\n"
          "<point body=\"b\" pos=\"-0.05 0.05 0\"/>\n</path>\n</muscle>\n</limb>\n",
          length > 0 ? (length == 0.05 ? " length=\"0.05\"" : " length=\"0.2\"") : "");
  fclose(fp);
  limb_model* m = load_or_fail(path);
  return m;
}

// The shortest path from a to b over the side s of the cylinder x^2 + y^2 = r^2 (axis z),
// by sampling: tangent angles t1, t2 on a grid, refined around the best, the path a ->
// P(t1) -> the arc of side s -> P(t2) -> b unrolled (its length is that of a straight line
// in the development: sqrt(L_plane^2 + dz^2)); a straight segment that clears the
// cylinder on side s (or any straight segment, when no wrapped path is shorter) is the
// answer when it is shorter and allowed.
// the signed angle from p to q seen from the axis
static double turn(const double* p, const double* q) { return atan2(p[0] * q[1] - p[1] * q[0], p[0] * q[0] + p[1] * q[1]); }
// does the straight segment p -> q enter the open disk of radius r (beyond rounding)?
static int cuts(const double* p, const double* q, double r) {
  double dx = q[0] - p[0], dy = q[1] - p[1], dd = dx * dx + dy * dy;
  double t = dd > 0 ? -(p[0] * dx + p[1] * dy) / dd : 0;
  t = t < 0 ? 0 : t > 1 ? 1 : t;
  return hypot(p[0] + t * dx, p[1] + t * dy) < r * (1 - 1e-9);
}
// the plane length of a -> P(t1) -> the arc of side s -> P(t2) -> b, INFINITY unless it is a
// path around side s: no straight part enters the disk, and it turns about the axis by
// the angle from a to b taken in the side's sense
static double plane_len(const double* a, const double* b, double r, int s, double t1, double t2) {
  double p1[2] = {r * cos(t1), r * sin(t1)}, p2[2] = {r * cos(t2), r * sin(t2)};
  if (cuts(a, p1, r) || cuts(p2, b, r)) return INFINITY;
  double arc = s * (t2 - t1);
  arc = fmod(arc, 2 * PI);
  if (arc < 0) arc += 2 * PI;
  double want = fmod(s * turn(a, b) + 2 * PI, 2 * PI);
  double got = s * (turn(a, p1) + turn(p2, b)) + arc;
  if (fabs(got - want) > 1e-9 && fabs(got - want - 2 * PI) > 1e-9) return INFINITY;
  return hypot(a[0] - p1[0], a[1] - p1[1]) + r * arc + hypot(b[0] - p2[0], b[1] - p2[1]);
}
static double brute_wrapped(const double* a, const double* b, double r, int s) {
  double best = INFINITY, bt1 = 0, bt2 = 0, span = PI;
  const int n = 400;
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) {
      double t1 = 2 * PI * i / n, t2 = 2 * PI * j / n, L = plane_len(a, b, r, s, t1, t2);
      if (L < best) best = L, bt1 = t1, bt2 = t2;
    }
  for (int it = 0; it < 40; it++) {  // refine: a 21 x 21 grid around the best, shrinking
    span = 4 * PI / n * pow(0.5, it);
    double c1 = bt1, c2 = bt2;
    for (int i = -10; i <= 10; i++)
      for (int j = -10; j <= 10; j++) {
        double t1 = c1 + span * i / 10, t2 = c2 + span * j / 10, L = plane_len(a, b, r, s, t1, t2);
        if (L < best) best = L, bt1 = t1, bt2 = t2;
      }
  }
  return hypot(best, b[2] - a[2]);
}

static double seg_len(const limb_model* m, const double* a, const double* b, int* wrapped) {
  static const double R[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, x[3] = {0, 0, 0};
  double len, t1[3], t2[3], ua[3], ub[3];
  *wrapped = limb_wrap_segment(m, 0, R, x, a, b, &len, t1, t2, ua, ub);
  return len;
}

static void test_cylinder_against_brute_force(void** state) {
  (void)state;
  limb_model* m = cylinder_model(0.2);  // 0.2 m long: the cases below stay within it
  assert_int_equal(m->nwrap, 1);
  assert_near(m->wrap_half_len[0], 0.1, 1e-15);
  const double r = 0.02;
  // a segment cut by the cylinder, with a rise along the axis (a helix), ccw
  double a[3] = {0.06, -0.03, -0.02}, b[3] = {-0.05, -0.01, 0.03};
  int wr;
  double L = seg_len(m, a, b, &wr);
  assert_int_equal(wr, 1);
  double want = brute_wrapped(a, b, r, m->wrap_dir[0]);
  assert_near(L, want, 1e-6);
  print_message("cylinder, helix: |L - brute force| = %.2e m\n", fabs(L - want));
  // the quadrant side: a segment passing on the other side is forced round the fixed side
  double a2[3] = {0.06, 0.03, 0.0}, b2[3] = {-0.06, 0.035, 0.01};
  L = seg_len(m, a2, b2, &wr);
  // ccw from a2 (first quadrant) to b2 (second) is the short way over +y: this segment
  // clears the cylinder on +y (closest approach y ~ 0.032 > r), so it stays straight
  assert_int_equal(wr, 0);
  assert_near(L, hypot(hypot(b2[0] - a2[0], b2[1] - a2[1]), b2[2] - a2[2]), 1e-15);
  // the same ends taken the other way: from b2 to a2 ccw goes round -y, the far side
  L = seg_len(m, b2, a2, &wr);
  assert_int_equal(wr, 1);
  want = brute_wrapped(b2, a2, r, m->wrap_dir[0]);
  assert_near(L, want, 1e-6);
  print_message("cylinder, forced side: |L - brute force| = %.2e m\n", fabs(L - want));
  // onset: the segment just touching the cylinder (closest approach r) wraps with zero arc,
  // and the length is continuous there: straight just outside, wrapped just inside
  double lo[2];
  for (int k = 0; k < 2; k++) {
    double y = r + (k ? -1e-9 : 1e-9);  // on +y, the side ccw takes from a3 to b3
    double a3[3] = {0.06, y, 0}, b3[3] = {-0.06, y, 0};
    lo[k] = seg_len(m, a3, b3, &wr);
    assert_int_equal(wr, k);
    // brute force on the wrapped side; the straight chord outside
    double bf = k ? brute_wrapped(a3, b3, r, m->wrap_dir[0]) : 0.12;
    assert_near(lo[k], bf, 1e-6);
  }
  assert_near(lo[0], lo[1], 1e-6);
  limb_free(m);
  // the ends: 50 mm long, a segment crossing the axis above the top end with both tangent
  // points beyond it goes straight; one tangent point within keeps the wrap
  m = cylinder_model(0.05);
  assert_near(m->wrap_half_len[0], 0.025, 1e-15);
  double a4[3] = {0.06, -0.03, 0.04}, b4[3] = {-0.05, -0.01, 0.05};
  L = seg_len(m, a4, b4, &wr);
  assert_int_equal(wr, 0);
  assert_near(L, sqrt(0.11 * 0.11 + 0.02 * 0.02 + 0.01 * 0.01), 1e-15);
  double a5[3] = {0.06, -0.03, 0.0}, b5[3] = {-0.05, -0.01, 0.04};  // tangent points z ~ 0.017, 0.03
  L = seg_len(m, a5, b5, &wr);
  assert_int_equal(wr, 1);
  want = brute_wrapped(a5, b5, r, m->wrap_dir[0]);
  assert_near(L, want, 1e-6);
  limb_free(m);
}


// --range: a coordinate the model lacks, an empty or reversed range, one past sinew's
// +-179 deg stops, or a malformed argument is exit 2 with nothing written; a good one sets
// the range (and the joint's stops) in the output
static void test_range_option(void** state) {
  (void)state;
  static const char* const bad[] = {"r_wrist:0:10", "r_shoulder_elev:90:-60", "r_shoulder_elev:10:10",
                                    "r_shoulder_elev:-60:200", "r_shoulder_elev:-60", "r_shoulder_elev:a:b",
                                    ":0:10", "r_shoulder_elev:0:nan", "r_shoulder_elev::90", "r_shoulder_elev:-60:"};
  char args[512], out[200];
  snprintf(out, sizeof out, "%s/ranged.xml", limbs_dir);
  for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
    snprintf(args, sizeof args, "import-osim limbs/arm26.osim --out %s --skip-unsupported --range %s", out, bad[k]);
    assert_int_equal(run_sinew(args), 2);
    assert_int_equal(access(out, F_OK), -1);
  }
  snprintf(args, sizeof args,
           "import-osim limbs/arm26.osim --out %s --skip-unsupported --range r_elbow_flex:0:90 --range r_elbow_flex:0:80", out);
  assert_int_equal(run_sinew(args), 2);  // twice
  assert_int_equal(access(out, F_OK), -1);
  snprintf(args, sizeof args, "import-osim limbs/arm26.osim --out %s --skip-unsupported --range r_elbow_flex:10:120", out);
  assert_int_equal(run_sinew(args), 0);
  limb_model* m = load_or_fail(out);
  const int j = limb_joint(m, "r_elbow_flex");
  assert_near(m->joint_lo[j], 10 * DEG, 1e-12);
  assert_near(m->joint_hi[j], 120 * DEG, 1e-12);
  limb_free(m);
  remove(out);
}

// the shipped import runs the quick start's excitation for 3.5 s with the planar arm's output
// files and columns, and the shipped file is what the importer writes today
static void test_shipped_arm26_3d_runs(void** state) {
  (void)state;
  char args[512], a[200], b[200];
  snprintf(args, sizeof args,
           "import-osim limbs/arm26.osim --out %s/arm26_3d.xml --fiber-types limbs/arm26_fiber_types.csv "
           "--skip-unsupported",
           limbs_dir);
  assert_int_equal(run_sinew(args), 0);
  snprintf(a, sizeof a, "%s/arm26_3d.xml", limbs_dir);
  char* fresh = slurp(a, NULL);
  char* shipped = slurp(SINEW_ROOT "/limbs/arm26_3d.xml", NULL);
  assert_non_null(fresh);
  assert_non_null(shipped);
  // the first comment line names the source path and the limb; the rest must agree
  assert_string_equal(strstr(fresh, "  Credits:"), strstr(shipped, "  Credits:"));
  free(fresh);
  free(shipped);
  static const char* const dirs[2] = {"run3d", "run2d"};
  static const char* const limbs[2] = {"limbs/arm26_3d.xml", "limbs/planar_arm.xml"};
  for (int k = 0; k < 2; k++) {
    snprintf(args, sizeof args, "run %s --excitation limbs/planar_arm_excitation.csv --duration 3.5 --out %s/%s", limbs[k],
             scratch_dir, dirs[k]);
    assert_int_equal(run_sinew(args), 0);
  }
  static const char* const files[] = {"kinematics.csv", "muscles.csv", "afferents.csv", "kinematics.sto", "muscles.sto"};
  for (int f = 0; f < 5; f++) {
    snprintf(a, sizeof a, "%s/run3d/%s", scratch_dir, files[f]);
    snprintf(b, sizeof b, "%s/run2d/%s", scratch_dir, files[f]);
    char *x = slurp(a, NULL), *y = slurp(b, NULL);
    assert_non_null(x);
    assert_non_null(y);
    if (f < 3) {  // the CSV headers
      *strchr(x, '\n') = '\0';
      *strchr(y, '\n') = '\0';
      assert_string_equal(x, y);
    }
    free(x);
    free(y);
  }
  snprintf(args, sizeof args, "rm -rf '%s/run3d' '%s/run2d'", scratch_dir, scratch_dir);
  assert_int_equal(system(args), 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_arm26_3d_elbow_against_d1),
      cmocka_unit_test(test_arm26_planar_against_planar_arm),
      cmocka_unit_test(test_arm26_3d_shoulder_continuous),
      cmocka_unit_test(test_arm26_3d_loads_do_the_paths_work),
      cmocka_unit_test(test_planar_arm_shoulder_against_3d),
      cmocka_unit_test(test_minimal_model_imports),
      cmocka_unit_test(test_malformed_documents),
      cmocka_unit_test(test_unsupported_refused_and_skipped),
      cmocka_unit_test(test_custom_joint_and_spline),
      cmocka_unit_test(test_cylinder_against_brute_force),
      cmocka_unit_test(test_shipped_arm26_3d_runs),
      cmocka_unit_test(test_range_option),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
