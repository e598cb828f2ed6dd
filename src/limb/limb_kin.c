// limb_kin.c - forward kinematics, musculotendon paths over via points and cylinder wraps,
// their analytic lengthening velocities, and the forces they apply. No allocation per call.
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "limb.h"
#include "sinew/units.h"

// ---------------------------------------------------------------------------
// small 3-vector helpers

static inline void v3_sub(double* r, const double* a, const double* b) {
  r[0] = a[0] - b[0];
  r[1] = a[1] - b[1];
  r[2] = a[2] - b[2];
}
static inline double v3_dot(const double* a, const double* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static inline double v3_norm(const double* a) { return sqrt(v3_dot(a, a)); }
static inline void v3_cross(double* r, const double* a, const double* b) {
  double t0 = a[1] * b[2] - a[2] * b[1], t1 = a[2] * b[0] - a[0] * b[2], t2 = a[0] * b[1] - a[1] * b[0];
  r[0] = t0;
  r[1] = t1;
  r[2] = t2;
}
// r = M a (row-major 3x3), and r = M^T a
static inline void m3_mul(double* r, const double* M, const double* a) {
  double t0 = M[0] * a[0] + M[1] * a[1] + M[2] * a[2];
  double t1 = M[3] * a[0] + M[4] * a[1] + M[5] * a[2];
  double t2 = M[6] * a[0] + M[7] * a[1] + M[8] * a[2];
  r[0] = t0;
  r[1] = t1;
  r[2] = t2;
}
static inline void m3_tmul(double* r, const double* M, const double* a) {
  double t0 = M[0] * a[0] + M[3] * a[1] + M[6] * a[2];
  double t1 = M[1] * a[0] + M[4] * a[1] + M[7] * a[2];
  double t2 = M[2] * a[0] + M[5] * a[1] + M[8] * a[2];
  r[0] = t0;
  r[1] = t1;
  r[2] = t2;
}

// rotation by angle about a unit axis (Rodrigues), row-major
static void axis_angle(double* R, const double* n, double angle) {
  double c = cos(angle), s = sin(angle), t = 1.0 - c;
  double x = n[0], y = n[1], z = n[2];
  R[0] = t * x * x + c;     R[1] = t * x * y - s * z; R[2] = t * x * z + s * y;
  R[3] = t * x * y + s * z; R[4] = t * y * y + c;     R[5] = t * y * z - s * x;
  R[6] = t * x * z - s * y; R[7] = t * y * z + s * x; R[8] = t * z * z + c;
}

static void m3_mm(double* r, const double* A, const double* B) {
  double t[9];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) t[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
  memcpy(r, t, sizeof t);
}

// ---------------------------------------------------------------------------

limb_kin* limb_kin_new(const limb_model* m) {
  limb_kin* k = calloc(1, sizeof *k);
  double* buf = calloc((size_t)m->nbody * 18, sizeof(double));
  if (!k || !buf) {
    free(k);
    free(buf);
    return NULL;
  }
  k->R = buf;
  k->x = buf + 9 * m->nbody;
  k->v = buf + 12 * m->nbody;
  k->w = buf + 15 * m->nbody;
  for (int b = 0; b < m->nbody; b++) k->R[9 * b] = k->R[9 * b + 4] = k->R[9 * b + 8] = 1.0;
  return k;
}

void limb_kin_free(limb_kin* k) {
  if (!k) return;
  free(k->R);
  free(k);
}

// A slide: body b keeps its parent's rotation and moves along the axis (parent frame) by q:
// x_b = x_p + R_p (pos + a q), omega_b = omega_p, v_b = v_p + omega_p x R_p (pos + a q) + R_p a qd.
static void forward_slide(const limb_model* m, int b, const double* q, const double* qd, limb_kin* k) {
  const int p = m->body_parent[b], j = b - 1;
  const double* ax = &m->joint_axis[3 * j];
  const double d = m->joint_sign[j] * q[j], dd = qd ? m->joint_sign[j] * qd[j] : 0.0;
  double local[3], off[3], aw[3], wxr[3];
  for (int i = 0; i < 3; i++) local[i] = m->body_pos[3 * b + i] + ax[i] * d;
  memcpy(&k->R[9 * b], &k->R[9 * p], 9 * sizeof(double));
  m3_mul(off, &k->R[9 * p], local);
  m3_mul(aw, &k->R[9 * p], ax);
  v3_cross(wxr, &k->w[3 * p], off);
  for (int i = 0; i < 3; i++) {
    k->x[3 * b + i] = k->x[3 * p + i] + off[i];
    k->w[3 * b + i] = k->w[3 * p + i];
    k->v[3 * b + i] = k->v[3 * p + i] + wxr[i] + aw[i] * dd;
  }
}

// limb_forward of a planar limb. limb_load makes its hinges exactly about +z or -z and puts its
// body origins at z = 0, so every R is [c -s 0; s c 0; 0 0 r] and omega is (0, 0, w_z). The
// entries that are not zero take the general code's operations in its order, so they keep its
// bits; the products with the zero entries, which add nothing, are skipped (a third of the
// arithmetic). The zero entries are +0.
static void forward_planar(const limb_model* m, const double* q, const double* qd, limb_kin* k) {
  for (int b = 1; b < m->nbody; b++) {
    const int p = m->body_parent[b], j = b - 1;
    if (m->joint_type[j] == LIMB_SLIDE) {
      forward_slide(m, b, q, qd, k);
      continue;
    }
    const double z = m->joint_axis[3 * j + 2];
    const double phi = m->joint_sign[j] * q[j] + m->joint_offset[j];
    const double c = cos(phi), s = sin(phi), t = 1.0 - c;
    // axis_angle with n = (0, 0, z), z * z = 1: t x x + c = c, t x y -+ s z = 0 -+ s z, t z z + c
    const double j1 = 0.0 - s * z, j3 = 0.0 + s * z, j8 = t + c;
    const double* A = &k->R[9 * p];
    double* R = &k->R[9 * b];
    const double* P = &m->body_pos[3 * b];
    // m3_mm(R, A, Rj) and m3_mul(off, A, P) on the block form
    R[0] = A[0] * c + A[1] * j3;
    R[1] = A[0] * j1 + A[1] * c;
    R[3] = A[3] * c + A[4] * j3;
    R[4] = A[3] * j1 + A[4] * c;
    R[8] = A[8] * j8;
    R[2] = R[5] = R[6] = R[7] = 0.0;
    const double off0 = A[0] * P[0] + A[1] * P[1], off1 = A[3] * P[0] + A[4] * P[1];
    k->x[3 * b] = k->x[3 * p] + off0;
    k->x[3 * b + 1] = k->x[3 * p + 1] + off1;
    k->x[3 * b + 2] = k->x[3 * p + 2];
    const double phid = qd ? m->joint_sign[j] * qd[j] : 0.0, wz = k->w[3 * p + 2];
    k->w[3 * b] = k->w[3 * b + 1] = 0.0;
    k->w[3 * b + 2] = wz + A[8] * z * phid;
    k->v[3 * b] = k->v[3 * p] - wz * off1;
    k->v[3 * b + 1] = k->v[3 * p + 1] + wz * off0;
    k->v[3 * b + 2] = 0.0;
  }
}

void limb_forward(const limb_model* m, const double* q, const double* qd, limb_kin* k) {
  static const double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  memcpy(k->R, I, sizeof I);
  memcpy(k->x, m->body_pos, 3 * sizeof(double));
  memset(k->v, 0, 3 * sizeof(double));
  memset(k->w, 0, 3 * sizeof(double));
  if (m->planar) {
    forward_planar(m, q, qd, k);
    return;
  }
  for (int b = 1; b < m->nbody; b++) {
    int p = m->body_parent[b], j = b - 1;
    if (m->joint_type[j] == LIMB_SLIDE) {
      forward_slide(m, b, q, qd, k);
      continue;
    }
    const double* axis = &m->joint_axis[3 * j];
    double phi = m->joint_sign[j] * q[j] + m->joint_offset[j];
    double Rj[9], off[3];
    axis_angle(Rj, axis, phi);
    m3_mm(&k->R[9 * b], &k->R[9 * p], Rj);
    m3_mul(off, &k->R[9 * p], &m->body_pos[3 * b]);
    for (int c = 0; c < 3; c++) k->x[3 * b + c] = k->x[3 * p + c] + off[c];
    // omega_b = omega_p + R_p axis phidot; v_b = v_p + omega_p x (x_b - x_p)
    double phid = qd ? m->joint_sign[j] * qd[j] : 0.0, aw[3], wxr[3];
    m3_mul(aw, &k->R[9 * p], axis);
    v3_cross(wxr, &k->w[3 * p], off);
    for (int c = 0; c < 3; c++) {
      k->w[3 * b + c] = k->w[3 * p + c] + aw[c] * phid;
      k->v[3 * b + c] = k->v[3 * p + c] + wxr[c];
    }
  }
}

int limb_spans(const limb_model* m, int i, int j) {
  // body j + 1 and its descendants move with joint j (parents precede children)
  int child = j + 1, inside = 0, outside = 0;
  for (int k = m->point_adr[i]; k < m->point_adr[i] + m->point_num[i]; k++) {
    int b = m->point_body[k];
    while (b > child) b = m->body_parent[b];
    if (b == child) inside = 1; else outside = 1;
  }
  return inside && outside;
}

// ---------------------------------------------------------------------------
// paths

limb_path* limb_path_new(const limb_model* m) {
  limb_path* p = calloc(1, sizeof *p);
  size_t np = (size_t)m->npoint, nm = (size_t)m->nmuscle;
  double* buf = calloc(2 * nm + 20 * np, sizeof(double));
  int* ibuf = calloc(np + 1, sizeof(int));
  if (!p || !buf || !ibuf) {
    free(p);
    free(buf);
    free(ibuf);
    return NULL;
  }
  p->lmt = buf;
  p->vmt = buf + nm;
  p->p = buf + 2 * nm;
  p->u = p->p + 3 * np;
  p->u_end = p->u + 3 * np;
  p->t1 = p->u_end + 3 * np;
  p->t2 = p->t1 + 3 * np;
  p->pv = p->t2 + 3 * np;
  p->seg_len = p->pv + 3 * np;
  p->seg_vel = p->seg_len + np;
  p->wrapped = ibuf;
  return p;
}

void limb_path_free(limb_path* p) {
  if (!p) return;
  free(p->lmt);
  free(p->wrapped);
  free(p);
}

// ---------------------------------------------------------------------------
// Ellipsoid wraps: the exact shortest path from a to b over the ellipsoid, a straight line to
// a tangent point T1, a geodesic of the surface to T2, a straight line to b (the numerical
// geodesic the issue names, chosen over OpenSim's "hybrid" method, whose path is not a
// shortest path and jumps as its midpoint heuristics switch, and over Garner & Pandy 2000's
// obstacle set, which has no ellipsoid). The geodesic is shot from T1 along a -> T1 and
// integrated over its arc length s (RK4 in steps of GEO_STEP_ANGLE on the tightest curvature,
// x'' = -(x'^T H x' / |g|^2) g for F = sum x_i^2 / r_i^2 - 1, g = grad F / 2, H = hess F / 2:
// do Carmo 1976, section 4-4);
// Newton on (T1 on the surface: two, s: one) makes a -> T1 tangent and the geodesic's
// tangent at s pass through b. The start: the exact answer on the sphere the ellipsoid maps
// to under x_i / r_i (the great-circle wrap in the plane of a, b and the centre), mapped back.
// The segment wraps when the straight line cuts the ellipsoid; at onset the line touches it,
// s -> 0 and T1 = T2, so length and velocity are continuous there. The velocity needs only
// the end directions (changing_segment): dL/dt = -(ua . va + ub . vb) for a shortest path.
// Of the two ways round (either side of the plane of a, b and the centre; with a, b and the
// centre nearly in line, ways in turned planes too), the shortest is taken, or with a side
// (wrap_dir, OpenSim's quadrant) the shortest whose tangent points' midpoint lies on it.
// An end inside or near the surface shrinks it about its centre (ellipsoid_shrink), so that
// the length and its gradient stay continuous where OpenSim goes straight and jumps.
#define GEO_STEP_ANGLE 0.15     // the geodesic's step: this angle on the tightest curvature [rad]
#define GEO_MAX_STEPS 256       // and at most this many
#define GEO_ITER 30
#define GEO_HALVINGS 10         // a Newton step halved at most this often (a way that needs more
                                // is one Newton does not reach: those cost most of the time)
#define GEO_STAGES 4
#define GEO_WAYS 8              // the two ways round, and six in turned planes (wrap_ellipsoid)
#define GEO_TILT_SIN 0.3        // |A x B| / |A| |B| below which the turned planes are tried
#define GEO_SHRINK_GAP 0.02     // a shrunk surface passes this far (scaled) inside the end
#define GEO_SHRINK_BLEND 0.03   // half-width of the blend into shrinking (scaled)
#define GEO_SHRINK_MIN 0.05     // an end nearer the centre than this (scaled) goes straight

// The surface's scale for an end at scaled radius rho = |(x_i / r_i)|: 1 down to
// rho = 1 + GAP + BLEND, then a quadratic blend (C1) into rho - GAP, so that the end always
// lies outside the shrunk surface (the ellipsoid of radii s r_i). OpenSim's WrapEllipsoid
// goes straight when an end is inside; then the length jumps (arm26's BIClong by 1.0 and
// 1.4 mm where its scapular point enters BIClonghh). Here it is continuous, its gradient too.
static void ellipsoid_shrink(double rho, double* s, double* ds) {
  const double g = rho - GEO_SHRINK_GAP, h = GEO_SHRINK_BLEND;
  if (g >= 1.0 + h) {
    *s = 1.0, *ds = 0.0;
  } else if (g <= 1.0 - h) {
    *s = g, *ds = 1.0;
  } else {
    const double t = 1.0 + h - g;
    *s = 1.0 - t * t / (4.0 * h), *ds = t / (2.0 * h);
  }
}

// one RK4 step of length h of the geodesic equation (y = x, x')
static void geodesic_step(const double* ir2, double* y, double h) {
  double k[4][6], t[6];
  for (int st = 0; st < 4; st++) {
    const double c = st == 0 ? 0.0 : st == 3 ? h : 0.5 * h;
    for (int i = 0; i < 6; i++) t[i] = y[i] + (st ? c * k[st - 1][i] : 0.0);
    double g[3] = {t[0] * ir2[0], t[1] * ir2[1], t[2] * ir2[2]};
    double q = (t[3] * t[3] * ir2[0] + t[4] * t[4] * ir2[1] + t[5] * t[5] * ir2[2]) / v3_dot(g, g);
    for (int i = 0; i < 3; i++) {
      k[st][i] = t[3 + i];
      k[st][3 + i] = -q * g[i];
    }
  }
  for (int i = 0; i < 6; i++) y[i] += h / 6.0 * (k[0][i] + 2.0 * k[1][i] + 2.0 * k[2][i] + k[3][i]);
}

// the geodesic from x0 along unit v0 over arc length s; x, v at its end. Steps of at most
// hmax (an angle of GEO_STEP_ANGLE on the tightest curvature), then the rest: the end moves
// continuously with s (no jump as the number of steps changes), and a short arc costs a few
// steps, not the 64 a fixed count needed for half the girth
static void geodesic(const double* ir2, double hmax, const double* x0, const double* v0, double s, double* x, double* v) {
  double y[6] = {x0[0], x0[1], x0[2], v0[0], v0[1], v0[2]};
  if (!(s < 1e3)) s = NAN;  // a runaway Newton step (or NaN): no steps, a NaN end that fails it
  // a Newton step far out (geodesics laps round) in at most GEO_MAX_STEPS steps: never the
  // shortest, and not worth the time
  if (s > GEO_MAX_STEPS * hmax) hmax = s / GEO_MAX_STEPS;
  const int n = s == s ? (int)(s / hmax) : 0;
  for (int k = 0; k < n; k++) geodesic_step(ir2, y, hmax);
  const double rest = s - n * hmax;
  if (rest > 0.0) geodesic_step(ir2, y, rest);
  if (s != s) y[0] = NAN;
  memcpy(x, y, 3 * sizeof(double));
  memcpy(v, y + 3, 3 * sizeof(double));
}

static void unit_normal(const double* ir2, const double* x, double* n) {
  double g[3] = {x[0] * ir2[0], x[1] * ir2[1], x[2] * ir2[2]}, l = v3_norm(g);
  for (int i = 0; i < 3; i++) n[i] = g[i] / l;
}

typedef struct {
  const double *r, *ir2, *a, *b;
  double T0[3], ea[3], eb[3];   // T1 = r (T0 + alpha ea + beta eb) / |...| (scaled sphere)
  double hmax;                  // the geodesic's longest step (geodesic)
  double mid[3];                // the start's arc midpoint (the sphere's answer, mapped back)
} geo_problem;

// the residuals at (alpha, beta, s), and the path's points
static void geo_residual(const geo_problem* P, const double* u, double* res, double* T1, double* T2, double* len) {
  double ts[3];
  for (int i = 0; i < 3; i++) ts[i] = P->T0[i] + u[0] * P->ea[i] + u[1] * P->eb[i];
  double tl = v3_norm(ts);
  for (int i = 0; i < 3; i++) T1[i] = P->r[i] * ts[i] / tl;
  double n1[3], d[3], v0[3], X[3], V[3], nX[3], w[3], bX[3];
  unit_normal(P->ir2, T1, n1);
  v3_sub(d, T1, P->a);
  double dl = v3_norm(d), dn = v3_dot(d, n1);
  for (int i = 0; i < 3; i++) v0[i] = d[i] - dn * n1[i];
  double vl = v3_norm(v0);
  for (int i = 0; i < 3; i++) v0[i] /= vl;
  geodesic(P->ir2, P->hmax, T1, v0, u[2], X, V);
  unit_normal(P->ir2, X, nX);
  v3_sub(w, P->b, X);
  double wl = v3_norm(w);
  v3_cross(bX, V, nX);
  res[0] = dn / dl;
  res[1] = v3_dot(w, nX) / wl;
  res[2] = v3_dot(w, bX) / wl;
  memcpy(T2, X, 3 * sizeof(double));
  *len = dl + u[2] + wl;
}

// 3 x 3 solve by Cramer's rule; 0 if singular
static int solve3(const double* J, const double* r, double* x) {
  double det = J[0] * (J[4] * J[8] - J[5] * J[7]) - J[1] * (J[3] * J[8] - J[5] * J[6]) + J[2] * (J[3] * J[7] - J[4] * J[6]);
  if (!(fabs(det) > 1e-300)) return 0;
  for (int c = 0; c < 3; c++) {
    double M[9];
    memcpy(M, J, sizeof M);
    for (int i = 0; i < 3; i++) M[3 * i + c] = r[i];
    x[c] = (M[0] * (M[4] * M[8] - M[5] * M[7]) - M[1] * (M[3] * M[8] - M[5] * M[6]) + M[2] * (M[3] * M[7] - M[4] * M[6])) / det;
  }
  return 1;
}

// a wrapped segment's tangent points q1, q2 (body frame) in the world, body pose (R, x)
static void tangent_points_world(const double* R, const double* x, const double* q1, const double* q2, double* t1,
                                 double* t2) {
  m3_mul(t1, R, q1);
  m3_mul(t2, R, q2);
  for (int i = 0; i < 3; i++) {
    t1[i] += x[i];
    t2[i] += x[i];
  }
}

// a wrapped segment's unit vectors from its ends toward their tangent points
static void end_directions(const double* a, const double* b, const double* t1, const double* t2, double* ua,
                           double* ub) {
  double d1[3], d2[3];
  v3_sub(d1, t1, a);
  v3_sub(d2, t2, b);
  double n1 = v3_norm(d1), n2 = v3_norm(d2);
  double i1 = n1 > 0 ? 1.0 / n1 : 0.0, i2 = n2 > 0 ? 1.0 / n2 : 0.0;
  for (int i = 0; i < 3; i++) {
    ua[i] = d1[i] * i1;
    ub[i] = d2[i] * i2;
  }
}

// a segment that does not wrap: straight from a to b, its tangent points its ends
static void straight_segment(const double* a, const double* b, double* len, double* ua, double* ub, double* t1,
                             double* t2) {
  double d[3];
  v3_sub(d, b, a);
  *len = v3_norm(d);
  double inv = *len > 0 ? 1.0 / *len : 0.0;
  for (int i = 0; i < 3; i++) {
    ua[i] = d[i] * inv;
    ub[i] = -ua[i];
    t1[i] = a[i];
    t2[i] = b[i];
  }
}

// One way round (sense +-1 about n = A x B in the scaled space): the start, the exact answer
// on the sphere that x_i / r_i maps the ellipsoid to (P, and u = (alpha, beta, s))
static void geo_start(const double* r, const double* ir2, const double* a, const double* b, const double* A,
                      const double* B, const double* n, double sense, geo_problem* P, double* u) {
  double N[3] = {sense * n[0], sense * n[1], sense * n[2]}, la = v3_norm(A), lb = v3_norm(B), ah[3], bh[3], pa[3], pb[3];
  for (int i = 0; i < 3; i++) ah[i] = A[i] / la, bh[i] = B[i] / lb;
  v3_cross(pa, N, ah);
  v3_cross(pb, N, bh);
  // the tightest radius of curvature of the surface: min r^2 / max r
  const double rmin = fmin(r[0], fmin(r[1], r[2])), rmax = fmax(r[0], fmax(r[1], r[2]));
  *P = (geo_problem){r, ir2, a, b, {0}, {0}, {0}, GEO_STEP_ANGLE * rmin * rmin / rmax, {0}};
  double t2s[3];
  // the tangent points from A and B on the unit sphere: 1/|A| along A, sqrt(|A|^2 - 1)/|A| across
  const double ka = sqrt(la * la - 1.0) / la, kb = sqrt(lb * lb - 1.0) / lb;
  for (int i = 0; i < 3; i++) {
    P->T0[i] = A[i] / (la * la) + ka * pa[i];
    t2s[i] = B[i] / (lb * lb) - kb * pb[i];
  }
  // the arc from T1 to T2 about N, mapped back: its chords start s
  double c0 = v3_dot(P->T0, t2s), cr[3];
  v3_cross(cr, P->T0, t2s);
  double ang = atan2(v3_dot(cr, N), c0);
  if (ang < 0) ang += 2.0 * SINEW_PI;
  double prev[3] = {r[0] * P->T0[0], r[1] * P->T0[1], r[2] * P->T0[2]}, q[3];
  u[0] = u[1] = u[2] = 0.0;
  v3_cross(q, N, P->T0);
  for (int k = 1; k <= 16; k++) {
    double f = ang * k / 16, p[3];
    for (int i = 0; i < 3; i++) p[i] = r[i] * (cos(f) * P->T0[i] + sin(f) * q[i]);
    if (k == 8) memcpy(P->mid, p, sizeof p);
    double d[3];
    v3_sub(d, p, prev);
    u[2] += v3_norm(d);
    memcpy(prev, p, sizeof prev);
  }
  memcpy(P->ea, q, sizeof q);
  memcpy(P->eb, N, sizeof P->eb);
}

// the residuals' Jacobian at u by forward differences (three more shots)
static void geo_jacobian(const geo_problem* P, const double* u, const double* res, double* J) {
  const double* r = P->r;
  const double h[3] = {1e-7, 1e-7, 1e-7 * (r[0] + r[1] + r[2])};
  for (int c = 0; c < 3; c++) {
    double up[3] = {u[0], u[1], u[2]}, rp[3], t1[3], t2[3], l;
    up[c] += h[c];
    geo_residual(P, up, rp, t1, t2, &l);
    for (int i = 0; i < 3; i++) J[3 * i + c] = (rp[i] - res[i]) / h[c];
  }
}

static double norm1(const double* v) { return fabs(v[0]) + fabs(v[1]) + fabs(v[2]); }

// Newton from u on P: the shortest path's length and tangent points; 0 if it did not converge.
// The Jacobian by differences once, then Broyden's update from each step taken (one shot a
// step, not four), and by differences again where a step fails to lower the residual.
static int geo_solve(const geo_problem* P, double* u, double* len, double* T1, double* T2) {
  double res[3], J[9];
  geo_residual(P, u, res, T1, T2, len);
  double r0 = norm1(res);
  if (r0 < 1e-12) return 1;
  geo_jacobian(P, u, res, J);
  int fresh = 1;
  for (int it = 0; it < GEO_ITER; it++) {
    double du[3];
    int moved = 0;
    if (solve3(J, res, du)) {
      // damped: the step halved until the residual falls, so that Newton keeps to the
      // branch the sphere's answer starts it on instead of jumping to another geodesic
      double f = 1.0;
      for (int bt = 0; bt < GEO_HALVINGS && !moved; bt++, f *= 0.5) {
        double un[3] = {u[0] - f * du[0], u[1] - f * du[1], u[2] - f * du[2]}, rn[3], t1[3], t2[3], l;
        if (un[2] < 0.0) un[2] = 0.0;
        geo_residual(P, un, rn, t1, t2, &l);
        const double rl = norm1(rn);
        if (!(rl < r0)) continue;
        // Broyden: J += (dr - J du) du^T / |du|^2, du the step taken
        double st[3] = {un[0] - u[0], un[1] - u[1], un[2] - u[2]}, ss = v3_dot(st, st);
        for (int i = 0; i < 3 && ss > 0; i++) {
          const double e = (rn[i] - res[i]) - (J[3 * i] * st[0] + J[3 * i + 1] * st[1] + J[3 * i + 2] * st[2]);
          for (int c = 0; c < 3; c++) J[3 * i + c] += e * st[c] / ss;
        }
        memcpy(u, un, sizeof un);
        memcpy(res, rn, sizeof rn);
        memcpy(T1, t1, sizeof t1);
        memcpy(T2, t2, sizeof t2);
        *len = l;
        r0 = rl;
        moved = 1;
      }
    }
    if (moved) {
      if (r0 < 1e-12) return 1;
      fresh = 0;
      continue;
    }
    if (fresh) break;  // no step lowers the residual: as converged as the integration allows
    geo_jacobian(P, u, res, J);
    fresh = 1;
  }
  return r0 < 1e-9;
}

// the normal n = A x B / |A x B| of the plane of the scaled ends and the centre
static void geo_normal(const double* A, const double* B, double* n) {
  v3_cross(n, A, B);
  double nl = v3_norm(n);
  if (nl < 1e-12) {  // a, b and the centre in line: any plane through them
    double t[3] = {fabs(A[0]) < 0.9 ? 1.0 : 0.0, fabs(A[0]) < 0.9 ? 0.0 : 1.0, 0.0};
    v3_cross(n, A, t);
    nl = v3_norm(n);
  }
  for (int i = 0; i < 3; i++) n[i] /= nl;
}

// the scaled ends for semi-axes r, and their plane's normal
static void geo_scaled(const double* r, const double* pa, const double* pb, double* A, double* B, double* n) {
  for (int i = 0; i < 3; i++) {
    A[i] = pa[i] / r[i];
    B[i] = pb[i] / r[i];
  }
  geo_normal(A, B, n);
}

// One way round: Newton from the sphere's answer, and where that fails (the shooting's
// residual can stall far from the sphere on an elongated ellipsoid: arm26's 35 x 20 x 20 mm
// TRIlonghh at some shoulder angles, where the other way round was then taken, 26 mm longer),
// continuation: the way solved on ellipsoids from the sphere of the largest semi-axis (which the
// segment cuts too, the ends outside it) to this one in GEO_STAGES steps, each from the last's
// tangent point and arc; 0 if that fails as well.
static int geo_way(const double* r, const double* ir2, const double* a, const double* b, const double* A,
                   const double* B, const double* n, double sense, double* len, double* T1, double* T2) {
  geo_problem P;
  double u[3];
  geo_start(r, ir2, a, b, A, B, n, sense, &P, u);
  if (geo_solve(&P, u, len, T1, T2)) return 1;
  const double rho = fmax(r[0], fmax(r[1], r[2]));
  if (v3_dot(a, a) <= rho * rho || v3_dot(b, b) <= rho * rho) return 0;
  double T1prev[3] = {0}, s_prev = 0;
  for (int k = 0; k <= GEO_STAGES; k++) {
    const double lam = (double)k / GEO_STAGES;
    double rk[3], ir2k[3], Ak[3], Bk[3], nk[3], uk[3];
    for (int i = 0; i < 3; i++) {
      rk[i] = rho + lam * (r[i] - rho);
      ir2k[i] = 1.0 / (rk[i] * rk[i]);
    }
    geo_scaled(rk, a, b, Ak, Bk, nk);
    geo_problem Pk;
    geo_start(rk, ir2k, a, b, Ak, Bk, nk, sense, &Pk, uk);
    if (k > 0) {  // the last stage's answer in this one's coordinates
      double ts[3];
      for (int i = 0; i < 3; i++) ts[i] = T1prev[i] / rk[i];
      const double tt = v3_dot(ts, Pk.T0);
      if (!(tt > 1e-3)) return 0;  // the last answer a quarter-turn or more from this start
      uk[0] = v3_dot(ts, Pk.ea) / tt;
      uk[1] = v3_dot(ts, Pk.eb) * v3_dot(Pk.T0, Pk.T0) / tt;
      uk[2] = s_prev;
    }
    if (!geo_solve(&Pk, uk, len, T1, T2)) return 0;
    memcpy(T1prev, T1, sizeof T1prev);
    s_prev = uk[2];
  }
  return 1;
}

// u -= k grad(rho) for an end whose scaled radius rho = |(p_i / r_i)| sets the shrunk size:
// grad(rho) = R sum_i E_i p_i / (r_i^2 rho) in the world, p = p_scaled * scale in the frame E
static void subtract_size_term(const double* R, const double* const* E, const double* ir2, const double* p_scaled,
                               double scale, double rho, double k, double* u) {
  double g[3] = {0, 0, 0}, gw[3];
  for (int i = 0; i < 3; i++) {
    const double f = p_scaled[i] * scale * ir2[i] / rho;
    for (int j = 0; j < 3; j++) g[j] += f * E[i][j];
  }
  m3_mul(gw, R, g);
  for (int i = 0; i < 3; i++) u[i] -= k * gw[i];
}

static int wrap_ellipsoid(const limb_model* m, int w, const double* R, const double* x, const double* a,
                          const double* b, double* len, double* t1, double* t2, double* ua, double* ub) {
  const double* c = &m->wrap_center[3 * w];
  const double* E[3] = {&m->wrap_e1[3 * w], &m->wrap_e2[3 * w], &m->wrap_axis[3 * w]};
  const double* r = &m->wrap_radii[3 * w];
  const double ir2[3] = {1.0 / (r[0] * r[0]), 1.0 / (r[1] * r[1]), 1.0 / (r[2] * r[2])};
  double ra[3], rb[3], la[3], lb[3], pa[3], pb[3], A[3], B[3];
  v3_sub(ra, a, x);
  v3_sub(rb, b, x);
  m3_tmul(la, R, ra);
  m3_tmul(lb, R, rb);
  v3_sub(la, la, c);
  v3_sub(lb, lb, c);
  for (int i = 0; i < 3; i++) {
    pa[i] = v3_dot(la, E[i]);
    pb[i] = v3_dot(lb, E[i]);
    A[i] = pa[i] / r[i];
    B[i] = pb[i] / r[i];
  }
  // an end inside or near the surface: the surface of radii scale r_i instead, solved as the
  // ends scaled by 1 / scale on the given one (the shortest path scales with the surface)
  const double rho_a = v3_norm(A), rho_b = v3_norm(B);
  double sa, dsa, sb, dsb;
  ellipsoid_shrink(rho_a, &sa, &dsa);
  ellipsoid_shrink(rho_b, &sb, &dsb);
  const double scale = sa * sb;
  if (scale < 1.0) {
    if (rho_a < GEO_SHRINK_MIN || rho_b < GEO_SHRINK_MIN) {
      straight_segment(a, b, len, ua, ub, t1, t2);
      return 0;
    }
    for (int i = 0; i < 3; i++) {
      pa[i] /= scale, pb[i] /= scale;
      A[i] /= scale, B[i] /= scale;
    }
  }
  // does the straight segment cut the ellipsoid (the unit sphere, scaled)?
  double D[3];
  v3_sub(D, B, A);
  double dd = v3_dot(D, D), tmin = dd > 0 ? -v3_dot(A, D) / dd : 0.0;
  int wrapped = 0;
  if (v3_dot(A, A) > 1.0 && v3_dot(B, B) > 1.0 && tmin > 0.0 && tmin < 1.0) {
    double C[3] = {A[0] + tmin * D[0], A[1] + tmin * D[1], A[2] + tmin * D[2]};
    if (v3_dot(C, C) < 1.0) {
      double n[3];
      geo_normal(A, B, n);  // A, B scaled above
      double L[GEO_WAYS], T1[GEO_WAYS][3], T2[GEO_WAYS][3];
      int ok[GEO_WAYS] = {0}, nway = 2;
      const int side = m->wrap_dir[w], ax = abs(side) - 1;
      // with a side, the way whose start (the sphere's answer) lies further on it first, and
      // the other only if that one is not found on it or both starts lie on it: the other way
      // round the head is the long one, which Newton often fails to find (arm26's BIClonghh:
      // 1 in 9), at twice a found one's cost
      int first = 0, both_on_side = 0;
      if (side != 0) {
        geo_problem P0, P1;
        double u0[3];
        geo_start(r, ir2, pa, pb, A, B, n, 1.0, &P0, u0);
        geo_start(r, ir2, pa, pb, A, B, n, -1.0, &P1, u0);
        first = P1.mid[ax] * side > P0.mid[ax] * side;
        both_on_side = P0.mid[ax] * side > 0 && P1.mid[ax] * side > 0;  // then the shorter of the two
      }
      ok[first] = geo_way(r, ir2, pa, pb, A, B, n, first ? -1.0 : 1.0, &L[first], T1[first], T2[first]);
      const int other = 1 - first;
      if (side == 0 || both_on_side || !ok[first] || (T1[first][ax] + T2[first][ax]) * side <= 0)
        ok[other] = geo_way(r, ir2, pa, pb, A, B, n, other ? -1.0 : 1.0, &L[other], T1[other], T2[other]);
      // a, b and the centre nearly in line (scaled): the plane of the three turns fast with
      // the ends, and the shortest way may lie in another plane through a and b (round the
      // narrower girth: arm26's BIClonghh near -79 deg, where both ways in that plane are
      // 6.6 mm long). Ways in planes turned about the chord by multiples of 45 deg too: always
      // without a side, so that the set of ways does not change at the threshold (where the
      // shortest could jump, 5.9 mm on a 35 x 20 x 20 mm ellipsoid); with one, only near the
      // line, the side's way being the one sought and the cost four times
      const double nab = sqrt(v3_dot(A, A) * v3_dot(B, B));
      double cr[3];
      v3_cross(cr, A, B);
      if (side == 0 || v3_norm(cr) < GEO_TILT_SIN * nab) {
        double d[3], n2[3];
        v3_sub(d, B, A);
        const double dl = v3_norm(d);
        for (int i = 0; i < 3; i++) d[i] /= dl;
        v3_cross(n2, d, n);
        for (int k = 1; k < GEO_WAYS; k++) {
          if (k == 4) continue;  // -n: the second way
          const double f = SINEW_PI * k / 4.0, cf = cos(f), sf = sin(f);
          double N[3] = {cf * n[0] + sf * n2[0], cf * n[1] + sf * n2[1], cf * n[2] + sf * n2[2]}, u[3];
          geo_problem P;
          geo_start(r, ir2, pa, pb, A, B, N, 1.0, &P, u);
          ok[nway] = geo_solve(&P, u, &L[nway], T1[nway], T2[nway]);
          nway++;
        }
      }
      int pick = -1;
      for (int k = 0; k < nway; k++) {  // the shortest way, or the shortest on the side
        if (!ok[k]) continue;
        if (side != 0 && (T1[k][ax] + T2[k][ax]) * side <= 0) continue;
        if (pick < 0 || L[k] < L[pick]) pick = k;
      }
      for (int k = 0; k < nway && side != 0 && pick < 0; k++)
        if (ok[k] && (pick < 0 || L[k] < L[pick])) pick = k;
      if (pick >= 0) {
        wrapped = 1;
        *len = L[pick];
        double q1[3], q2[3];
        if (scale < 1.0) {
          *len *= scale;
          for (int i = 0; i < 3; i++) T1[pick][i] *= scale, T2[pick][i] *= scale;
        }
        for (int i = 0; i < 3; i++) {
          q1[i] = c[i] + T1[pick][0] * E[0][i] + T1[pick][1] * E[1][i] + T1[pick][2] * E[2][i];
          q2[i] = c[i] + T2[pick][0] * E[0][i] + T2[pick][1] * E[1][i] + T2[pick][2] * E[2][i];
        }
        tangent_points_world(R, x, q1, q2, t1, t2);
        end_directions(a, b, t1, t2, ua, ub);
        if (scale < 1.0) {
          // the size depends on the ends: -dL/da = ua - (dL/ds) ds/da. L is homogeneous of
          // degree 1 in (a - c, b - c, s), so (Euler) s dL/ds = L + ua . (a - c) + ub . (b - c)
          double cw[3], da[3], db[3];
          m3_mul(cw, R, c);
          for (int i = 0; i < 3; i++) {
            cw[i] += x[i];
            da[i] = a[i] - cw[i];
            db[i] = b[i] - cw[i];
          }
          const double dlds = (*len + v3_dot(ua, da) + v3_dot(ub, db)) / scale;
          // pa, pb were divided by scale above
          subtract_size_term(R, E, ir2, pa, scale, rho_a, dlds * dsa * sb, ua);
          subtract_size_term(R, E, ir2, pb, scale, rho_b, dlds * sa * dsb, ub);
          wrapped = LIMB_WRAP_SHRUNK;
        }
      }
    }
  }
  if (!wrapped) straight_segment(a, b, len, ua, ub, t1, t2);
  return wrapped;
}

// The shortest path from a to b around a cylinder, on a fixed side. In the cylinder's frame
// (axis n, e1 x e2 = n) each end has two tangent points on the circle; the side picks one per
// end, and the path wraps only if the arc between them, taken in the side's direction, is
// positive. At the onset the arc shrinks to zero and the tangent lines meet the chord, so
// length and its gradient are continuous (no jump when wrapping starts). Unrolled, the
// wrapped path is straight: length sqrt(L_plane^2 + dz^2), a helix on the cylinder.
// The tangent point from p (distance d from the axis) is (R/d)^2 p +- (R sqrt(d^2 - R^2)/d^2)
// perp(p): no trigonometry but one atan2 for the arc.
int limb_wrap_segment(const limb_model* m, int w, const double* R, const double* x, const double* a,
                      const double* b, double* len, double* t1, double* t2, double* ua, double* ub) {
  if (m->wrap_type && m->wrap_type[w] == LIMB_WRAP_ELLIPSOID) return wrap_ellipsoid(m, w, R, x, a, b, len, t1, t2, ua, ub);
  const double* n = &m->wrap_axis[3 * w];
  const double* e1 = &m->wrap_e1[3 * w];
  const double* e2 = &m->wrap_e2[3 * w];
  const double* c = &m->wrap_center[3 * w];
  const double rad = m->wrap_radius[w], r2 = rad * rad;
  // a circle in a planar limb (axis along z; e1, e2 in the plane; R turns about z) takes the
  // 2-D products, a third of the arithmetic of the general ones
  const int flat = m->planar && n[0] == 0.0 && n[1] == 0.0;
  double ax, ay, az, bx, by, bz;
  if (flat) {
    double rax = a[0] - x[0], ray = a[1] - x[1], rbx = b[0] - x[0], rby = b[1] - x[1];
    double lax = R[0] * rax + R[3] * ray - c[0], lay = R[1] * rax + R[4] * ray - c[1];
    double lbx = R[0] * rbx + R[3] * rby - c[0], lby = R[1] * rbx + R[4] * rby - c[1];
    ax = lax * e1[0] + lay * e1[1];
    ay = lax * e2[0] + lay * e2[1];
    az = n[2] * (a[2] - x[2] - c[2]);
    bx = lbx * e1[0] + lby * e1[1];
    by = lbx * e2[0] + lby * e2[1];
    bz = n[2] * (b[2] - x[2] - c[2]);
  } else {
    double ra[3], rb[3], la3[3], lb3[3];
    v3_sub(ra, a, x);
    v3_sub(rb, b, x);
    m3_tmul(la3, R, ra);
    m3_tmul(lb3, R, rb);
    v3_sub(la3, la3, c);
    v3_sub(lb3, lb3, c);
    ax = v3_dot(la3, e1), ay = v3_dot(la3, e2), az = v3_dot(la3, n);
    bx = v3_dot(lb3, e1), by = v3_dot(lb3, e2), bz = v3_dot(lb3, n);
  }
  double da2 = ax * ax + ay * ay, db2 = bx * bx + by * by;
  int wrapped = 0;
  if (da2 > r2 && db2 > r2) {
    double s = (double)m->wrap_dir[w];
    double lta = sqrt(da2 - r2), ltb = sqrt(db2 - r2);
    double ka = r2 / da2, ha = s * rad * lta / da2, kb = r2 / db2, hb = -s * rad * ltb / db2;
    double p1x = ka * ax - ha * ay, p1y = ka * ay + ha * ax;
    double p2x = kb * bx - hb * by, p2y = kb * by + hb * bx;
    // the arc is atan2(sy, cx); it is positive exactly when sy > 0 (or sy = +0 with cx < 0),
    // which is known without the atan2 (the costliest call of the segment)
    double sy = s * (p1x * p2y - p1y * p2x), cx = p1x * p2x + p1y * p2y;
    double arc = sy > 0.0 || (sy == 0.0 && !signbit(sy) && cx < 0.0) ? atan2(sy, cx) : 0.0;
    double lp = lta + rad * arc + ltb, dz = bz - az;
    double z1 = az + dz * lta / lp, z2 = az + dz * (lta + rad * arc) / lp;
    // a finite cylinder (OpenSim 4.0's WrapCylinder::wrapLine): no wrap when both tangent
    // points lie beyond its ends, on either side; an unbounded one has half length INFINITY
    const double hl = m->wrap_half_len[w];
    if (arc > 0.0 && !(fabs(z1) > hl && fabs(z2) > hl)) {
      wrapped = 1;
      *len = sqrt(lp * lp + dz * dz);
      if (flat) {
        double q1x = c[0] + p1x * e1[0] + p1y * e2[0], q1y = c[1] + p1x * e1[1] + p1y * e2[1];
        double q2x = c[0] + p2x * e1[0] + p2y * e2[0], q2y = c[1] + p2x * e1[1] + p2y * e2[1];
        t1[0] = R[0] * q1x + R[1] * q1y + x[0];
        t1[1] = R[3] * q1x + R[4] * q1y + x[1];
        t1[2] = c[2] + z1 * n[2] + x[2];
        t2[0] = R[0] * q2x + R[1] * q2y + x[0];
        t2[1] = R[3] * q2x + R[4] * q2y + x[1];
        t2[2] = c[2] + z2 * n[2] + x[2];
      } else {
        double q1[3], q2[3];
        for (int i = 0; i < 3; i++) {
          q1[i] = c[i] + p1x * e1[i] + p1y * e2[i] + z1 * n[i];
          q2[i] = c[i] + p2x * e1[i] + p2y * e2[i] + z2 * n[i];
        }
        tangent_points_world(R, x, q1, q2, t1, t2);
      }
      end_directions(a, b, t1, t2, ua, ub);
    }
  }
  if (!wrapped) straight_segment(a, b, len, ua, ub, t1, t2);
  return wrapped;
}

// velocity of the material point of body b at world point p
static inline void point_vel(const limb_kin* k, int b, const double* p, double* v) {
  double r[3], wr[3];
  v3_sub(r, p, &k->x[3 * b]);
  v3_cross(wr, &k->w[3 * b], r);
  for (int i = 0; i < 3; i++) v[i] = k->v[3 * b + i] + wr[i];
}

// World positions of the path points, every one (all) or only those that end a segment
// whose length changes; and those points' velocities.
static void place_points(const limb_model* m, const limb_kin* k, limb_path* p, int all) {
  const int n = all ? m->npoint : m->nmoving;
  if (m->planar) {
    // every hinge is exactly about z (limb_load), so R = [c -s 0; s c 0; 0 0 1] and omega =
    // (0, 0, w_z): a point's offset turns in the plane and keeps its z, and v_z = 0
    for (int e = 0; e < n; e++) {
      const int q = all ? e : m->moving_point[e];
      const int moving = m->point_moving[q];
      int b = m->point_body[q];
      const double *R = &k->R[9 * b], *P = &m->point_pos[3 * q], *x = &k->x[3 * b];
      double rx = R[0] * P[0] + R[1] * P[1], ry = R[3] * P[0] + R[4] * P[1];
      double* pq = &p->p[3 * q];
      pq[0] = x[0] + rx;
      pq[1] = x[1] + ry;
      pq[2] = x[2] + P[2];
      if (!moving) continue;
      const double wz = k->w[3 * b + 2];
      double* v = &p->pv[3 * q];
      v[0] = k->v[3 * b] - wz * ry;
      v[1] = k->v[3 * b + 1] + wz * rx;
      v[2] = 0.0;
    }
    return;
  }
  for (int e = 0; e < n; e++) {
    const int q = all ? e : m->moving_point[e];
    const int moving = m->point_moving[q];
    int b = m->point_body[q];
    double r[3], wr[3];
    m3_mul(r, &k->R[9 * b], &m->point_pos[3 * q]);
    for (int i = 0; i < 3; i++) p->p[3 * q + i] = k->x[3 * b + i] + r[i];
    if (!moving) continue;  // only ends of segments whose length changes move
    v3_cross(wr, &k->w[3 * b], r);
    for (int i = 0; i < 3; i++) p->pv[3 * q + i] = k->v[3 * b + i] + wr[i];
  }
}

static void path_segments(const limb_model* m, const limb_kin* k, limb_path* p, int all);

void limb_path_eval(const limb_model* m, const limb_kin* k, limb_path* p) {
  place_points(m, k, p, 1);
  path_segments(m, k, p, 1);
}

void limb_eval_unit_rate(const limb_model* m, const double* q, int j, double* qd, limb_kin* k, limb_path* p) {
  memset(qd, 0, (size_t)m->njoint * sizeof(double));
  qd[j] = 1.0;
  limb_forward(m, q, qd, k);
  limb_path_eval(m, k, p);
}

void limb_path_update(const limb_model* m, const limb_kin* k, limb_path* p) {
  place_points(m, k, p, 0);
  path_segments(m, k, p, 0);
}

// one changing segment from point q: its length and velocity into seg_len, seg_vel, with
// its unit vectors, tangent points and wrap state
static void changing_segment(const limb_model* m, const limb_kin* k, limb_path* p, int q) {
  const double *a = &p->p[3 * q], *b = &p->p[3 * (q + 1)];
  int w = m->point_wrap[q];
  double seg, *ua = &p->u[3 * q], *ub = &p->u_end[3 * q];
  double va[3], vb[3];
  memcpy(va, &p->pv[3 * q], sizeof va);
  memcpy(vb, &p->pv[3 * (q + 1)], sizeof vb);
  if (w >= 0) {
    int bw = m->wrap_body[w];
    p->wrapped[q] = limb_wrap_segment(m, w, &k->R[9 * bw], &k->x[3 * bw], a, b, &seg, &p->t1[3 * q], &p->t2[3 * q],
                                      ua, ub);
    // dL/dt: each end moves relative to the wrap body, along the straight part at that end
    double wa[3], wb[3];
    point_vel(k, bw, a, wa);
    point_vel(k, bw, b, wb);
    for (int c = 0; c < 3; c++) {
      va[c] -= wa[c];
      vb[c] -= wb[c];
    }
  } else {
    double d[3];
    v3_sub(d, b, a);
    seg = v3_norm(d);
    p->wrapped[q] = 0;
    double inv = seg > 0 ? 1.0 / seg : 0.0;
    for (int c = 0; c < 3; c++) {
      ua[c] = d[c] * inv;
      ub[c] = -ua[c];
    }
  }
  p->seg_len[q] = seg;
  p->seg_vel[q] = -(v3_dot(ua, va) + v3_dot(ub, vb));
}

// every muscle's length and velocity: its fixed length, then its changing segments in path
// order; a twin takes its twin's length and velocity, and (all) a copy of its unit vectors,
// tangent points and wrap state, for whoever reads them per segment
static void path_segments(const limb_model* m, const limb_kin* k, limb_path* p, int all) {
  for (int i = 0; i < m->nmuscle; i++) {
    double len = m->fixed_len[i], vel = 0.0;
    for (int e = m->seg_adr[i]; e < m->seg_adr[i] + m->seg_num[i]; e++) {
      const int q = m->seg_point[e], twin = m->point_twin[q];
      if (twin < 0) {
        changing_segment(m, k, p, q);
      } else if (all) {
        p->wrapped[q] = p->wrapped[twin];
        memcpy(&p->u[3 * q], &p->u[3 * twin], 3 * sizeof(double));
        memcpy(&p->u_end[3 * q], &p->u_end[3 * twin], 3 * sizeof(double));
        memcpy(&p->t1[3 * q], &p->t1[3 * twin], 3 * sizeof(double));
        memcpy(&p->t2[3 * q], &p->t2[3 * twin], 3 * sizeof(double));
      }
      const int s = twin < 0 ? q : twin;
      len += p->seg_len[s];
      vel += p->seg_vel[s];
    }
    p->lmt[i] = len;
    p->vmt[i] = vel;
    if (all)  // segments fixed in one body never wrap
      for (int q = m->point_adr[i]; q < m->point_adr[i] + m->point_num[i] - 1; q++)
        if (m->point_seg_len[q] >= 0.0) p->wrapped[q] = 0;
  }
}

// force f at world point at, as force and torque about ref[3 body]
static inline void add_load(const double* ref, double* load, int body, const double* f, const double* at) {
  if (body <= 0) return;
  double* L = &load[6 * body];
  const double* c = &ref[3 * body];
  double r[3] = {at[0] - c[0], at[1] - c[1], at[2] - c[2]};
  L[0] += f[0];
  L[1] += f[1];
  L[2] += f[2];
  L[3] += r[1] * f[2] - r[2] * f[1];
  L[4] += r[2] * f[0] - r[0] * f[2];
  L[5] += r[0] * f[1] - r[1] * f[0];
}

void limb_path_loads(const limb_model* m, const limb_path* p, const double* force, const double* ref, double* load) {
  for (int i = 0; i < m->nmuscle; i++) {
    double F = force[i];
    if (F == 0.0) continue;
    // the changing segments only: a segment fixed in one body pulls both ends of it equally
    for (int e = m->seg_adr[i]; e < m->seg_adr[i] + m->seg_num[i]; e++) {
      const int q = m->seg_point[e];
      const int s = m->point_twin[q] >= 0 ? m->point_twin[q] : q;  // where the segment's data is
      const double *ua = &p->u[3 * s], *ub = &p->u_end[3 * s];
      double fa[3] = {F * ua[0], F * ua[1], F * ua[2]}, fb[3] = {F * ub[0], F * ub[1], F * ub[2]};
      // tension pulls each end along its straight part; a wrap body takes the pull of both
      // straight parts at the tangent points (no moment about the axis: frictionless)
      add_load(ref, load, m->point_body[s], fa, &p->p[3 * s]);
      add_load(ref, load, m->point_body[s + 1], fb, &p->p[3 * (s + 1)]);
      if (p->wrapped[s]) {
        // along the straight parts, the pulls act on the lines through the tangent points;
        // a shrunk surface's size term does not, and the reactions then act at the ends
        // themselves, where the ends' velocities relative to the wrap body were taken
        int bw = m->wrap_body[m->point_wrap[s]], shrunk = p->wrapped[s] == LIMB_WRAP_SHRUNK;
        double ga[3] = {-fa[0], -fa[1], -fa[2]}, gb[3] = {-fb[0], -fb[1], -fb[2]};
        add_load(ref, load, bw, ga, shrunk ? &p->p[3 * s] : &p->t1[3 * s]);
        add_load(ref, load, bw, gb, shrunk ? &p->p[3 * (s + 1)] : &p->t2[3 * s]);
      }
    }
  }
}

void limb_rest_fascicles(const limb_model* m, const limb_path* p, double* fascicle) {
  for (int i = 0; i < m->nmuscle; i++) {
    double lce = vm_passive_lce(m->vm, i, p->lmt[i]);
    fascicle[i] = (lce > 0 ? lce : m->vm->l0[i]) * m->vm->cos_penn[i];
  }
}
