// test_wrap_ellipsoid.c - the ellipsoid wrap (limb_kin.c) against the exact sphere wrap and a
// brute-force shortest path (a relaxed polyline over the surface), its onset, velocity and
// side; arm26's humeral-head ellipsoids imported.
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "limb.h"
#include "sinew/units.h"
#include "test_support.h"

#define PI SINEW_PI

static char dir_[128];

static int setup(void** state) {
  (void)state;
  if (scratch_dir_make("ellipsoid")) fail_msg("no scratch folder");
  char mus[160];
  snprintf(dir_, sizeof dir_, "%s/limbs", scratch_dir);
  snprintf(mus, sizeof mus, "%s/muscles", scratch_dir);
  if (mkdir(dir_, 0700) || symlink(SINEW_ROOT "/muscles", mus)) fail_msg("scratch tree");
  return 0;
}
static int teardown(void** state) {
  (void)state;
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -rf '%s' '%s/muscles'", dir_, scratch_dir);
  if (system(cmd)) return -1;
  return scratch_dir_remove();
}

// a limb with one ellipsoid wrap of semi-axes r along the rotated frame (xaxis, axis), side
static limb_model* ellipsoid_model(const double* r, const char* xaxis, const char* axis, const char* side) {
  char path[200];
  snprintf(path, sizeof path, "%s/e.xml", dir_);
  FILE* fp = fopen(path, "w");
  assert_non_null(fp);
  fprintf(fp,
          "<limb name=\"e\">\n<body name=\"base\" pos=\"0 0 0\">\n"
          "<wrap name=\"e\" type=\"ellipsoid\" center=\"0.001 -0.002 0.003\" axis=\"%s\" xaxis=\"%s\" radii=\"%.17g %.17g %.17g\"/>\n"
          "<body name=\"b\" pos=\"0 0 0\" mass=\"1\" com=\"0 0 0\" inertia=\"0.01 0.01 0.01\">\n"
          "<joint name=\"j\" axis=\"0 0 1\" range=\"-90 90\"/>\n</body>\n</body>\n"
          "<muscle name=\"m\" mass=\"0.01\" l0=\"0.05\" l0t=\"0.05\" pennation=\"0\" lmt_max=\"0.12\" recruitment=\"continuous\" ur=\"0.8\">\n"
          "<fibers type=\"slow\" fraction=\"1\"/>\n<path>\n"
          "<point body=\"base\" pos=\"0.05 0.05 0\"/>\n<wrap surface=\"e\" dir=\"%s\"/>\n"
          "<point body=\"b\" pos=\"-0.05 0.05 0\"/>\n</path>\n</muscle>\n</limb>\n",
          axis, xaxis, r[0], r[1], r[2], side);
  fclose(fp);
  diag err;
  limb_model* m = limb_load(path, &err);
  if (!m) fail_msg("%s:%d: %s", err.file, err.line, err.msg);
  return m;
}

static double seg(const limb_model* m, const double* a, const double* b, int* wr, double* ua, double* ub) {
  static const double R[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, x[3] = {0, 0, 0};
  double len, t1[3], t2[3], u1[3], u2[3];
  *wr = limb_wrap_segment(m, 0, R, x, a, b, &len, t1, t2, ua ? ua : u1, ub ? ub : u2);
  return len;
}

static double dist(const double* a, const double* b) { return sqrt(pow(a[0] - b[0], 2) + pow(a[1] - b[1], 2) + pow(a[2] - b[2], 2)); }

// a sphere: the exact wrap in the plane of a, b and the centre
static void test_sphere_exact(void** state) {
  (void)state;
  const double r[3] = {0.02, 0.02, 0.02}, c[3] = {0.001, -0.002, 0.003};
  limb_model* m = ellipsoid_model(r, "1 0 0", "0 0 1", "all");
  double worst = 0;
  for (int k = 0; k < 5; k++) {
    double a[3] = {0.06, -0.012 + 0.002 * k, 0.01}, b[3] = {-0.05, -0.01, -0.02 + 0.004 * k};
    int wr;
    double L = seg(m, a, b, &wr, NULL, NULL);
    assert_int_equal(wr, 1);
    double pa[3], pb[3];
    for (int i = 0; i < 3; i++) pa[i] = a[i] - c[i], pb[i] = b[i] - c[i];
    double la = sqrt(pa[0] * pa[0] + pa[1] * pa[1] + pa[2] * pa[2]), lb = sqrt(pb[0] * pb[0] + pb[1] * pb[1] + pb[2] * pb[2]);
    double th = acos((pa[0] * pb[0] + pa[1] * pb[1] + pa[2] * pb[2]) / (la * lb));
    double want = sqrt(la * la - r[0] * r[0]) + sqrt(lb * lb - r[0] * r[0]) + r[0] * (th - acos(r[0] / la) - acos(r[0] / lb));
    // the geodesic's RK4 steps of GEO_STEP_ANGLE (0.15 rad): about 2e-8 m; wraps are asked
    // to be within 1e-6 m
    assert_near(L, want, 1e-7);
    if (fabs(L - want) > worst) worst = fabs(L - want);
  }
  print_message("sphere: |L - exact| <= %.2e m\n", worst);
  limb_free(m);
}

// ---------------------------------------------------------------------------
// brute force: a polyline a -> p_1 .. p_K -> b, each p relaxed to the midpoint of its
// neighbours and, when inside, projected orthogonally onto the surface; refined by doubling
// K from a straight start; the lengths of the two finest Richardson-extrapolated

typedef struct { double c[3], E[9], r[3]; } ell;  // centre, frame rows, semi-axes

static void to_local(const ell* e, const double* p, double* q) {
  double d[3] = {p[0] - e->c[0], p[1] - e->c[1], p[2] - e->c[2]};
  for (int i = 0; i < 3; i++) q[i] = e->E[3 * i] * d[0] + e->E[3 * i + 1] * d[1] + e->E[3 * i + 2] * d[2];
}
// the nearest surface point to y (local) if y is inside: x_i = y_i r_i^2 / (r_i^2 + t)
static void project(const ell* e, double* y) {
  double F = 0;
  for (int i = 0; i < 3; i++) F += y[i] * y[i] / (e->r[i] * e->r[i]);
  if (F >= 1.0) return;
  // f(t) = sum (y_i r_i / (r_i^2 + t))^2 - 1 falls from +inf at -min r^2 to f(0) < 0: Newton
  // kept inside the bracket by bisection
  double rmin2 = fmin(e->r[0] * e->r[0], fmin(e->r[1] * e->r[1], e->r[2] * e->r[2]));
  double lo = -rmin2 * (1 - 1e-15), hi = 0.0, t = 0.0;
  for (int it = 0; it < 200; it++) {
    double f = -1, df = 0;
    for (int i = 0; i < 3; i++) {
      double r2 = e->r[i] * e->r[i], q = y[i] * e->r[i] / (r2 + t);
      f += q * q;
      df += -2 * q * q / (r2 + t);
    }
    if (f > 0) lo = t; else hi = t;
    double tn = t - f / df;
    if (!(tn > lo && tn < hi)) tn = 0.5 * (lo + hi);
    if (fabs(tn - t) < 1e-20) break;
    t = tn;
  }
  for (int i = 0; i < 3; i++) y[i] = y[i] * e->r[i] * e->r[i] / (e->r[i] * e->r[i] + t);
}
static double polyline(const ell* e, const double* a, const double* b, int K, double* p, int sweeps) {
  for (int s = 0; s < sweeps; s++)
    for (int k = 1; k <= K; k++) {
      double* q = &p[3 * k];
      for (int i = 0; i < 3; i++) q[i] = 0.5 * (p[3 * (k - 1) + i] + p[3 * (k + 1) + i]);
      project(e, q);
    }
  (void)a;
  (void)b;
  double L = 0;
  for (int k = 0; k <= K; k++) L += dist(&p[3 * k], &p[3 * (k + 1)]);
  return L;
}
static double brute(const ell* e, const double* a, const double* b) {
  int K = 8;
  double* p = malloc(sizeof(double) * 3 * (4096 + 2));
  double A[3], B[3];
  to_local(e, a, A);
  to_local(e, b, B);
  for (int k = 0; k <= K + 1; k++)
    for (int i = 0; i < 3; i++) p[3 * k + i] = A[i] + (B[i] - A[i]) * k / (K + 1);
  double Lprev = 0, L = 0;
  while (1) {
    // from the coarser level's shape only the short-wave error is left: O(K) sweeps
    L = polyline(e, A, B, K, p, K <= 8 ? 4000 : 8 * K);
    if (K >= 511) break;
    // double the points: midpoints between
    int K2 = 2 * K + 1;
    double* n = malloc(sizeof(double) * 3 * (K2 + 2));
    for (int k = 0; k <= K; k++) {
      for (int i = 0; i < 3; i++) {
        n[3 * (2 * k) + i] = p[3 * k + i];
        n[3 * (2 * k + 1) + i] = 0.5 * (p[3 * k + i] + p[3 * (k + 1) + i]);
      }
    }
    for (int i = 0; i < 3; i++) n[3 * (K2 + 1) + i] = p[3 * (K + 1) + i];
    memcpy(p, n, sizeof(double) * 3 * (K2 + 2));
    free(n);
    Lprev = L;
    K = K2;
  }
  free(p);
  // the polyline's error falls as 1 / K^2: one Richardson step over the last doubling
  return L + (L - Lprev) / 3.0;
}

static void test_ellipsoid_brute_force(void** state) {
  (void)state;
  // arm26's TRIlonghh size, turned: x along (1, 1, 0)/sqrt 2, z along z
  const double r[3] = {0.035, 0.02, 0.02};
  limb_model* m = ellipsoid_model(r, "0.70710678118654752 0.70710678118654752 0", "0 0 1", "all");
  ell e = {{0.001, -0.002, 0.003}, {0}, {r[0], r[1], r[2]}};
  for (int i = 0; i < 3; i++) {
    e.E[i] = m->wrap_e1[i];
    e.E[3 + i] = m->wrap_e2[i];
    e.E[6 + i] = m->wrap_axis[i];
  }
  double worst = 0;
  for (int k = 0; k < 3; k++) {
    double a[3] = {0.07, -0.02 + 0.005 * k, 0.015}, b[3] = {-0.06, 0.01, -0.02 + 0.01 * k};
    int wr;
    double L = seg(m, a, b, &wr, NULL, NULL);
    assert_int_equal(wr, 1);
    double want = brute(&e, a, b);
    assert_near(L, want, 1e-6);
    if (fabs(L - want) > worst) worst = fabs(L - want);
  }
  print_message("ellipsoid 35 x 20 x 20 mm: |L - brute force| <= %.2e m\n", worst);
  limb_free(m);
}

// the wrap of a segment whose ends lie at pa, pb from the centre (principal frame) of an
// ellipsoid of semi-axes r against the brute-force shortest path, to 1e-6 m
static void against_brute_force(const char* what, const double* r, const double* pa, const double* pb) {
  const double c[3] = {0.001, -0.002, 0.003};
  limb_model* m = ellipsoid_model(r, "1 0 0", "0 0 1", "all");
  ell e = {{c[0], c[1], c[2]}, {1, 0, 0, 0, 1, 0, 0, 0, 1}, {r[0], r[1], r[2]}};
  double a[3], b[3];
  for (int i = 0; i < 3; i++) a[i] = c[i] + pa[i], b[i] = c[i] + pb[i];
  int wr;
  double L = seg(m, a, b, &wr, NULL, NULL), want = brute(&e, a, b);
  assert_int_equal(wr, 1);
  assert_near(L, want, 1e-6);
  print_message("%s: L %.6f m, brute force %.6f m\n", what, L, want);
  limb_free(m);
}

// where Newton from the sphere's answer stalls: arm26's TRIlonghh (35 x 20 x 20 mm) with the
// ends of TRIlong's wrapped segment at a shoulder elevation of 114 deg (principal frame, from
// the centre). The other way round (185.1 mm) was taken before the continuation (geo_way).
static void test_ellipsoid_continuation(void** state) {
  (void)state;
  const double r[3] = {0.035, 0.02, 0.02},
               pa[3] = {-0.04137832614459331, 0.024779683603106027, -0.0052020038123474777},
               pb[3] = {0.055956683912619917, -0.09299958474029979, 0.028101887189919201};
  against_brute_force("continuation", r, pa, pb);
}

// a, b and the centre nearly in line: arm26's BIClonghh (25 x 20 x 20 mm) with the ends of
// BIClong's wrapped segment at -79 deg of shoulder elevation. Both ways in the plane of the
// three were 6.6 mm longer than the shortest path (78.1 and 79.1 mm), which runs in another
// plane through a and b; the turned planes (wrap_ellipsoid) find it.
static void test_ellipsoid_ends_in_line_with_centre(void** state) {
  (void)state;
  const double r[3] = {0.025, 0.02, 0.02},
               pa[3] = {0.0048395305631332951, 0.027732170962527149, 0.017179393768372308},
               pb[3] = {-0.0031765727153984505, -0.019423094189697031, -0.012231524757034398};
  against_brute_force("ends in line with the centre", r, pa, pb);
}

// an end inside or near the surface: the surface shrinks about its centre to pass just inside
// the end (ellipsoid_shrink), where OpenSim's goes straight and the length jumps by the
// wrap's excess over the chord (arm26's BIClong: its scapular point enters BIClonghh at
// 31.3 deg). Along a line of a from outside, through the surface, to deep inside: the length
// is continuous, the analytic dL/dx (-ua, with the shrink's size term) equals the length's
// central difference everywhere, and inside the segment still wraps, on the shrunk surface.
static void test_ellipsoid_end_inside(void** state) {
  (void)state;
  const double r[3] = {0.03, 0.02, 0.025};
  limb_model* m = ellipsoid_model(r, "1 0 0", "0 0 1", "all");
  // b fixed far out; a on a line along x that meets the surface at x = 0.02345 m (local)
  double b[3] = {-0.06, -0.002 + 0.012, 0.003 - 0.004};
  const double x_surface = 0.001 + 0.02345;
  double worst_step = 0.0, worst_grad = 0.0, L_prev = 0.0, x_prev = 0.0, fd_prev = 0.0;
  int n_shrunk = 0, n = 0;
  for (double x0 = x_surface + 0.004; x0 > x_surface - 0.012; x0 -= 5e-5, n++) {
    double a[3] = {x0, -0.002 + 0.012, 0.003 + 0.004}, ua[3], ub[3];
    int wr;
    const double L = seg(m, a, b, &wr, ua, ub);
    assert_true(wr >= 1);                       // wraps throughout, inside too
    assert_true(L - dist(a, b) > 1e-4);
    n_shrunk += wr == LIMB_WRAP_SHRUNK;
    if (x0 < x_surface) assert_int_equal(wr, LIMB_WRAP_SHRUNK);
    const double h = 1e-7;
    double ap[3] = {a[0] + h, a[1], a[2]}, am[3] = {a[0] - h, a[1], a[2]};
    int w2;
    const double fd = (seg(m, ap, b, &w2, NULL, NULL) - seg(m, am, b, &w2, NULL, NULL)) / (2 * h);
    // (the geodesic's steps of 0.15 rad leave the path up to 1.2e-5 short of the shortest in
    // slope, which the end directions assume: the same bound as outside)
    assert_near(-ua[0], fd, 5e-5);
    if (fabs(-ua[0] - fd) > worst_grad) worst_grad = fabs(-ua[0] - fd);
    if (n > 0) {
      // continuous, no jump: each step's change of length is the mean of the slopes at its
      // ends times the step, to second order (the blend's curvature leaves 5e-8 m; a jump
      // as OpenSim's would be the wrap's excess over the chord, millimetres here)
      const double step = L - L_prev, predicted = 0.5 * (fd + fd_prev) * (x0 - x_prev);
      assert_near(step, predicted, 2e-7);
      if (fabs(step - predicted) > worst_step) worst_step = fabs(step - predicted);
    }
    L_prev = L, x_prev = x0, fd_prev = fd;
  }
  assert_true(n_shrunk > n / 2);
  print_message("end inside: wraps the shrunk surface; |dL - slope dx| <= %.1e m per 0.05 mm; |dL/dx - difference| <= %.1e\n",
                worst_step, worst_grad);
  limb_free(m);
}

// the shrunk surface's size term in every component, for both ends, in a rotated frame on a
// moved wrap body: ends near or inside the surface on either side (each and both near), the
// analytic -dL/da and -dL/db (ua, ub) against central differences of the length
static void test_ellipsoid_shrunk_gradients(void** state) {
  (void)state;
  const double r[3] = {0.03, 0.02, 0.025};
  limb_model* m = ellipsoid_model(r, "0.6 0.8 0", "0 0 1", "all");
  const double th = 0.7, R[9] = {cos(th), -sin(th), 0, sin(th) * 0.8, cos(th) * 0.8, -0.6, sin(th) * 0.6, cos(th) * 0.6, 0.8},
               x[3] = {0.011, -0.023, 0.017};
  const double *c = &m->wrap_center[0], *E[3] = {&m->wrap_e1[0], &m->wrap_e2[0], &m->wrap_axis[0]};
  // an end at scaled radius rho in the direction (cos phi, sin phi, z) of the ellipsoid's frame
  static const double rho_a[] = {1.2, 1.04, 0.97, 0.6}, rho_b[] = {1.3, 1.03, 0.9};
  double worst = 0.0;
  int n = 0, shrunk = 0;
  for (size_t ia = 0; ia < sizeof rho_a / sizeof rho_a[0]; ia++)
    for (size_t ib = 0; ib < sizeof rho_b / sizeof rho_b[0]; ib++) {
      const double da[3] = {0.9, 0.3, 0.3}, db[3] = {-0.8, -0.2, -0.5};
      double a[3], b[3], la[3], lb[3];
      const double na = sqrt(da[0] * da[0] + da[1] * da[1] + da[2] * da[2]), nb = sqrt(db[0] * db[0] + db[1] * db[1] + db[2] * db[2]);
      for (int k = 0; k < 3; k++) {
        la[k] = c[k], lb[k] = c[k];
        for (int i = 0; i < 3; i++) {
          la[k] += rho_a[ia] * r[i] * da[i] / na * E[i][k];
          lb[k] += rho_b[ib] * r[i] * db[i] / nb * E[i][k];
        }
      }
      for (int k = 0; k < 3; k++) {
        a[k] = x[k] + R[3 * k] * la[0] + R[3 * k + 1] * la[1] + R[3 * k + 2] * la[2];
        b[k] = x[k] + R[3 * k] * lb[0] + R[3 * k + 1] * lb[1] + R[3 * k + 2] * lb[2];
      }
      double len, t1[3], t2[3], ua[3], ub[3], u1[3], u2[3];
      const int wr = limb_wrap_segment(m, 0, R, x, a, b, &len, t1, t2, ua, ub);
      assert_true(wr >= 1);  // the ends lie on opposite sides: it wraps, shrunk or not
      shrunk += wr == LIMB_WRAP_SHRUNK;
      if (rho_a[ia] < 1.0 || rho_b[ib] < 1.0) assert_int_equal(wr, LIMB_WRAP_SHRUNK);
      for (int end = 0; end < 2; end++)
        for (int k = 0; k < 3; k++) {
          const double h = 1e-7;
          double p[3], q[3], lp, lm;
          memcpy(p, end ? b : a, sizeof p);
          memcpy(q, end ? b : a, sizeof q);
          p[k] += h, q[k] -= h;
          limb_wrap_segment(m, 0, R, x, end ? a : p, end ? p : b, &lp, t1, t2, u1, u2);
          limb_wrap_segment(m, 0, R, x, end ? a : q, end ? q : b, &lm, t1, t2, u1, u2);
          const double fd = (lp - lm) / (2 * h), an = -(end ? ub : ua)[k];
          assert_near(an, fd, 5e-5);
          worst = fmax(worst, fabs(an - fd));
          n++;
        }
    }
  assert_true(shrunk >= 8);
  print_message("shrunk gradients: %d components, |-dL/d(end) - difference| <= %.1e (%d of 12 pairs shrunk)\n", n, worst,
                shrunk);
  limb_free(m);
}

// onset: the line just clear of the surface is straight, just cutting it wraps, and the
// length and its gradient (the moment arm's) agree across
static void test_ellipsoid_onset_and_velocity(void** state) {
  (void)state;
  const double r[3] = {0.03, 0.02, 0.025};
  limb_model* m = ellipsoid_model(r, "1 0 0", "0 0 1", "all");
  // a segment along x at height y over the ellipsoid (centre y -0.002): touching at y = 0.018
  double Ls[2], G[2];
  for (int k = 0; k < 2; k++) {
    double y = 0.018 + (k ? -1e-7 : 1e-7), a[3] = {0.06, y, 0.003}, b[3] = {-0.06, y, 0.003};
    int wr;
    double ua[3], ub[3];
    Ls[k] = seg(m, a, b, &wr, ua, ub);
    assert_int_equal(wr, k);
    // dL/dy moving both ends: -(ua + ub) . (0, 1, 0)
    G[k] = -(ua[1] + ub[1]);
  }
  assert_near(Ls[0], Ls[1], 1e-9);
  assert_near(G[0], G[1], 1e-4);
  print_message("onset: |dL| = %.2e m, |d(dL/dy)| = %.2e\n", fabs(Ls[0] - Ls[1]), fabs(G[0] - G[1]));
  // velocity: the analytic -(ub . vb) against a central difference as b moves, wrapped
  double a[3] = {0.06, 0.005, 0.01}, b[3] = {-0.05, 0.0, -0.01}, v[3] = {0.3, -0.7, 0.5}, ua[3], ub[3];
  int wr;
  seg(m, a, b, &wr, ua, ub);
  assert_int_equal(wr, 1);
  double an = -(ub[0] * v[0] + ub[1] * v[1] + ub[2] * v[2]), h = 1e-6, bp[3], bm[3];
  for (int i = 0; i < 3; i++) bp[i] = b[i] + h * v[i], bm[i] = b[i] - h * v[i];
  double fd = (seg(m, a, bp, &wr, NULL, NULL) - seg(m, a, bm, &wr, NULL, NULL)) / (2 * h);
  assert_near(an, fd, 1e-6);
  print_message("velocity: analytic %.9f, central difference %.9f m/s\n", an, fd);
  limb_free(m);
}

// a side: the way round through +z, or through -z, whichever is longer or shorter
static void test_ellipsoid_side(void** state) {
  (void)state;
  const double r[3] = {0.03, 0.02, 0.025};
  double a[3] = {0.06, 0.0, 0.004}, b[3] = {-0.06, 0.0, 0.008};
  double L[3], t1z[3];
  static const char* const sides[3] = {"all", "+z", "-z"};
  for (int k = 0; k < 3; k++) {
    limb_model* m = ellipsoid_model(r, "1 0 0", "0 0 1", sides[k]);
    static const double R[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, x[3] = {0, 0, 0};
    double t1[3], t2[3], ua[3], ub[3];
    assert_int_equal(limb_wrap_segment(m, 0, R, x, a, b, &L[k], t1, t2, ua, ub), 1);
    t1z[k] = t1[2] - 0.003;
    limb_free(m);
  }
  assert_true(t1z[1] > 0 && t1z[2] < 0);
  assert_near(L[0], fmin(L[1], L[2]), 1e-12);
}

// no side ('all'): the ways in turned planes are always tried, so the shortest way does not
// jump where a, b and the centre come near a line (|A x B| / |A||B| = 0.3, where the turned
// planes once began: a 35 x 20 x 20 mm ellipsoid's path jumped by 5.9 mm there). The ends
// sweep an arc; a shortest path's length moves no faster than its ends (1-Lipschitz in each)
static void test_ellipsoid_all_continuous(void** state) {
  (void)state;
  const double r[3] = {0.035, 0.02, 0.02}, c[3] = {0.001, -0.002, 0.003};
  limb_model* m = ellipsoid_model(r, "1 0 0", "0 0 1", "all");
  double prev = 0, worst = 0;
  const double dphi = 0.6 / 400;
  for (int k = 0; k <= 400; k++) {
    const double phi = 0.05 + dphi * k;
    double a[3] = {c[0] + 0.04 * sin(phi), c[1] + 0.04 * cos(phi), c[2] + 4e-5},
           b[3] = {c[0] + 0.04 * sin(phi), c[1] - 0.04 * cos(phi), c[2] - 4e-5};
    int wr;
    double L = seg(m, a, b, &wr, NULL, NULL);
    assert_int_equal(wr, 1);
    if (k) worst = fmax(worst, fabs(L - prev) / (2 * 0.04 * dphi));
    prev = L;
  }
  assert_true(worst <= 1.0 + 1e-6);
  print_message("all: |dL| / (|da| + |db|) <= %.4f over the sweep\n", worst);
  limb_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_sphere_exact),
      cmocka_unit_test(test_ellipsoid_brute_force),
      cmocka_unit_test(test_ellipsoid_continuation),
      cmocka_unit_test(test_ellipsoid_ends_in_line_with_centre),
      cmocka_unit_test(test_ellipsoid_all_continuous),
      cmocka_unit_test(test_ellipsoid_end_inside),
      cmocka_unit_test(test_ellipsoid_shrunk_gradients),
      cmocka_unit_test(test_ellipsoid_onset_and_velocity),
      cmocka_unit_test(test_ellipsoid_side),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
