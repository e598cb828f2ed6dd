// osim_import.c - OpenSim 4.0 (.osim) models to sinew limb files (osim_import.h).
//
// Frames. sinew's body frames are parallel to their parent's at zero hinge angle (limb.h),
// OpenSim's are not (PhysicalOffsetFrame orientations). The importer takes the reference
// pose (every hinge angle 0, where each joint's parent and child frames coincide) and gives
// every sinew body a frame parallel to the world's there, with its origin at its joint's
// centre; every body-fixed quantity (points, COM, inertia, wraps, hinge axes) is rotated
// into it. A WeldJoint's child is merged into its parent (masses, COMs and inertias summed
// by the parallel-axis theorem); bodies welded to ground become the fixed root.
//
// Muscles (limbs.md A.5; the same rules made limbs/planar_arm.xml):
//   l0 = optimal_fiber_length; pennation = pennation_angle_at_optimal;
//   l0t = 1.05 tendon_slack_length (VM's L0T is the tendon length at F0, Lts the slack
//   length; 1.05 is VM's tendon strain at F0, Brown, Scott & Loeb 1996);
//   mass = F0 / (31.8 N/cm^2) * L0 * 1.06 g/cm^3, so that VM's F0 (specific tension times
//   PCSA = mass / (density L0)) equals max_isometric_force;
//   fibre-type PCSA fractions from the user's table, or slow 0.5 / fast 0.5.
// Wraps: an OpenSim PathWrap acts on whichever segment of its range the path crosses the
// surface with; a sinew wrap belongs to one segment and wraps on a fixed side (limb_kin.c).
// The importer samples the coordinates over their ranges and picks the segment that
// engages at the most poses, and the side: for quadrant "all" the side the shorter way
// takes at most of those poses, for a named quadrant the side whose arc passes through it.
#include "osim_import.h"

#include <ctype.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <libxml/tree.h>

#include "limb.h"
#include "stage.h"
#include "xml_util.h"
#include "sinew/units.h"

#define NAME_MAX_ 64
#define MAX_BODIES 64
#define MAX_JOINTS 64
#define MAX_WRAPS 64
#define MAX_MUSCLES 256
#define MAX_MPOINTS 32          // path points per muscle
#define MAX_MWRAPS 8            // path wraps per muscle
#define MAX_NOTES 256
#define MAX_TYPES 8             // fibre types in a --fiber-types table
#define PLANAR_TOL_DEG 5.0      // --planar: the most a hinge axis may deviate from z
#define PLANAR_WRAP_DEG 15.0    // and a cylinder that becomes a circle (arm26's TRI: 8 deg, limbs.md A.4)
#define RANGE_MAX_DEG 179.0     // sinew's hinge range (limb_load: ODE's hinge angle)
#define SPEC_TENSION 31.8e4     // VM's specific tension [N/m^2] (31.8 N/cm^2; limbs.md A.5)
#define DENSITY 1060.0          // muscle density [kg/m^3] (1.06 g/cm^3)
#define TENDON_AT_F0 1.05       // L0T / Lts (limbs.md A.5)
#define GRID 13                 // poses per coordinate when choosing wrap segments and sides
#define FIT_TOL 2e-3            // --planar: a path whose moment arm is further than this [m]
                                // from the 3-D model's over a joint's range is fitted to it
                                // (arm26's elbow, 0.3-1.5 mm off, keeps its projection: limbs.md
                                // D.1's 2-D column; its shoulder is 2.7-36 mm off)
#define FIT_SAMPLES 61          // poses over the joint's range the fit compares at
#define FIT_FINE 631            // and the report's check
#define FIT_ITER 600            // Nelder-Mead iterations per start
#define FIT_RESTARTS 4          // restarts from a start's best, with half the steps each
#define FIT_STARTS 4            // starts of a circle's fit (the best of a grid)
#define FIT_GRID_STEP 6e-3      // the grid's step of the circle's centre [m]
#define FIT_MAX 64              // fitted (muscle, joint) pairs checked again at the end
#define FIT_RADIUS_MIN 2e-3     // the smallest circle the fit may make [m]

typedef struct { double R[9], t[3]; } xform;  // p_outer = R p_inner + t

enum { J_WELD, J_PIN, J_CUSTOM };
enum { W_CYL, W_ELL };

typedef struct {
  char name[NAME_MAX_], sname[NAME_MAX_];
  int line;
  double mass, com[3], inertia[6];
  const xmlNode* node;
  int joint;                    // the joint that moves it; -1 for ground
  int have;                     // X known
  xform X;                      // pose in the world at the reference pose
  int sbody;
} obody;

typedef struct {
  char name[NAME_MAX_];
  int line, type, parent, child;
  xform F, M;                   // parent frame in the parent body, child frame in the child
  double axis[3];               // hinge axis in F
  char coord[NAME_MAX_];
  double sign, offset, lo, hi, def;
  int clamped;
} ojoint;

typedef struct {
  char name[NAME_MAX_];
  int line, body, qaxis, qsign;  // quadrant: axis 0 x, 1 y; sign 0 for "all"
  xform X;                       // in the body
  double radius, length;
  int type;                      // W_CYL or W_ELL
  int from_ellipsoid;            // --planar: a circle made of an ellipsoid
  double dims[3];                // an ellipsoid's semi-axes
  int sbody;
  double c[3], Rw[9];            // centre and wrap frame in the sinew body (columns x, y, z)
} owrap;

typedef struct {
  char name[NAME_MAX_];
  char kind[40];
  int line;
  double f0, l0, lts, alpha;
  int np, pbody[MAX_MPOINTS];
  double ppos[MAX_MPOINTS][3];   // in the OpenSim body, then in the sinew body
  int nw, wrap[MAX_MWRAPS], wr0[MAX_MWRAPS], wr1[MAX_MWRAPS], wline[MAX_MWRAPS];
  int seg_wrap[MAX_MPOINTS], seg_dir[MAX_MPOINTS];
  double frac[MAX_TYPES];
  int frac_from_table;
} omuscle;

typedef struct {
  char name[NAME_MAX_];
  int parent, joint;             // sinew parent; the ojoint that moves it (-1 for the root)
  double o[3];                   // origin in the world at the reference pose
  double axis[3];                // hinge axis (world at the reference pose)
  double mass, mc[3], I[6];      // mass, first moment, inertia about the world origin... (see merge)
  double Ic[6], com[3];          // about the COM, world axes
  double tip[3];                 // drawing: the capsule's end
} sbody_t;

typedef struct {
  char name[NAME_MAX_];
  int sbody;
  double pos[3];
} osite;

typedef struct {
  const char* file;
  diag* err;
  int flags;
  double gravity[3];
  char credits[2048], publications[2048], model_name[NAME_MAX_];
  int nbody;
  obody body[MAX_BODIES];
  int njoint;
  ojoint joint[MAX_JOINTS];
  int nwrap;
  owrap wrap[MAX_WRAPS];
  int nmuscle;
  omuscle* muscle;               // (MAX_MUSCLES)
  int nsb;
  sbody_t sb[MAX_BODIES];
  int sb_joint_order[MAX_BODIES];
  int nsite;
  osite site[MAX_BODIES * 4];
  int nnote;
  char note[MAX_NOTES][400];     // the report's list of skipped and changed things
  int nskip;
  char type_name[MAX_TYPES][NAME_MAX_];
  double default_frac[MAX_TYPES];
  int ntype;
  const char* const* range_coord;  // the caller's ranges (osim_import)
  const double* range_lo_hi;
  int nrange;
} imp;

// ---------------------------------------------------------------------------
// small helpers

static void note(imp* s, const char* fmt, ...) __attribute__((format(printf, 2, 3)));
static void note(imp* s, const char* fmt, ...) {
  if (s->nnote == MAX_NOTES) return;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(s->note[s->nnote++], sizeof s->note[0], fmt, ap);
  va_end(ap);
}

static const xmlNode* child(const xmlNode* n, const char* name) {
  for (const xmlNode* c = n ? n->children : NULL; c; c = c->next)
    if (c->type == XML_ELEMENT_NODE && !strcmp((const char*)c->name, name)) return c;
  return NULL;
}

static const xmlNode* first_elem(const xmlNode* n) {
  for (const xmlNode* c = n ? n->children : NULL; c; c = c->next)
    if (c->type == XML_ELEMENT_NODE) return c;
  return NULL;
}

static const xmlNode* next_elem(const xmlNode* n) {
  for (const xmlNode* c = n->next; c; c = c->next)
    if (c->type == XML_ELEMENT_NODE) return c;
  return NULL;
}

// the text of element n, trimmed, into out
static void text_of(const xmlNode* n, char* out, size_t size) {
  out[0] = '\0';
  if (!n) return;
  xmlChar* t = xmlNodeGetContent((xmlNode*)n);
  if (!t) return;
  const char* a = (const char*)t;
  while (*a && isspace((unsigned char)*a)) a++;
  size_t len = strlen(a);
  while (len > 0 && isspace((unsigned char)a[len - 1])) len--;
  if (len >= size) len = size - 1;
  memcpy(out, a, len);
  out[len] = '\0';
  xmlFree(t);
}

static void name_of(const xmlNode* n, char* out, size_t size) {
  out[0] = '\0';
  xmlChar* v = xmlGetProp((xmlNode*)n, (const xmlChar*)"name");
  if (v) {
    snprintf(out, size, "%s", (const char*)v);
    xmlFree(v);
  }
}

// n numbers from child element tag of e (required): -1 with err at the line
static int read_nums(imp* s, const xmlNode* e, const char* tag, int n, double* v, const char* what) {
  const xmlNode* c = child(e, tag);
  if (!c) return diag_set(s->err, s->file, xml_line(e), "%s: missing <%s>", what, tag);
  char buf[1024];
  text_of(c, buf, sizeof buf);
  const char* p = buf;
  for (int k = 0; k < n; k++) {
    char* end = NULL;
    double x = strtod(p, &end);
    if (end == p) return diag_set(s->err, s->file, xml_line(c), "%s: <%s> needs %d numbers", what, tag, n);
    if (!isfinite(x)) return diag_set(s->err, s->file, xml_line(c), "%s: <%s> must be finite", what, tag);
    v[k] = x;
    p = end;
  }
  while (*p && isspace((unsigned char)*p)) p++;
  if (*p) return diag_set(s->err, s->file, xml_line(c), "%s: <%s> needs %d numbers, got more or '%s'", what, tag, n, p);
  return 0;
}

// an optional number: keep *v when absent
static int read_opt(imp* s, const xmlNode* e, const char* tag, int n, double* v, const char* what) {
  return child(e, tag) ? read_nums(s, e, tag, n, v, what) : 0;
}

static void m3_mm(double* r, const double* A, const double* B) {
  double t[9];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) t[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
  memcpy(r, t, sizeof t);
}
static void m3_v(double* r, const double* M, const double* a) {
  double t[3];
  for (int i = 0; i < 3; i++) t[i] = M[3 * i] * a[0] + M[3 * i + 1] * a[1] + M[3 * i + 2] * a[2];
  memcpy(r, t, sizeof t);
}
static void m3_tv(double* r, const double* M, const double* a) {
  double t[3];
  for (int i = 0; i < 3; i++) t[i] = M[i] * a[0] + M[3 + i] * a[1] + M[6 + i] * a[2];
  memcpy(r, t, sizeof t);
}
static void xf_point(double* r, const xform* X, const double* p) {
  double t[3];
  m3_v(t, X->R, p);
  for (int i = 0; i < 3; i++) r[i] = t[i] + X->t[i];
}
// A B
static void xf_mul(xform* r, const xform* A, const xform* B) {
  xform t;
  m3_mm(t.R, A->R, B->R);
  xf_point(t.t, A, B->t);
  *r = t;
}
static void xf_inv(xform* r, const xform* A) {
  xform t;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) t.R[3 * i + j] = A->R[3 * j + i];
  m3_v(t.t, t.R, A->t);
  for (int i = 0; i < 3; i++) t.t[i] = -t.t[i];
  *r = t;
}
static void xf_identity(xform* X) {
  memset(X, 0, sizeof *X);
  X->R[0] = X->R[4] = X->R[8] = 1.0;
}
// OpenSim's body-fixed X-Y-Z rotation (xyz_body_rotation, PhysicalOffsetFrame orientation):
// R = Rx(a) Ry(b) Rz(c)
static void rot_xyz(double* R, const double* e) {
  double ca = cos(e[0]), sa = sin(e[0]), cb = cos(e[1]), sb = sin(e[1]), cc = cos(e[2]), sc = sin(e[2]);
  double Rx[9] = {1, 0, 0, 0, ca, -sa, 0, sa, ca}, Ry[9] = {cb, 0, sb, 0, 1, 0, -sb, 0, cb},
         Rz[9] = {cc, -sc, 0, sc, cc, 0, 0, 0, 1};
  m3_mm(R, Rx, Ry);
  m3_mm(R, R, Rz);
}
// rotation by angle about unit axis n (Rodrigues)
static void axis_angle(double* R, const double* n, double a) {
  double c = cos(a), s = sin(a), t = 1.0 - c, x = n[0], y = n[1], z = n[2];
  double M[9] = {t * x * x + c,     t * x * y - s * z, t * x * z + s * y, t * x * y + s * z, t * y * y + c,
                 t * y * z - s * x, t * x * z - s * y, t * y * z + s * x, t * z * z + c};
  memcpy(R, M, sizeof M);
}
static double v3_norm(const double* a) { return sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

// sinew names are identifiers ([A-Za-z_][A-Za-z0-9_]*): anything else becomes '_'
static void sanitize(imp* s, const char* what, const char* in, char* out) {
  size_t n = strlen(in);
  if (n > NAME_MAX_ - 2) n = NAME_MAX_ - 2;
  size_t k = 0;
  if (n == 0 || isdigit((unsigned char)in[0])) out[k++] = '_';
  for (size_t i = 0; i < n; i++) out[k++] = isalnum((unsigned char)in[i]) || in[i] == '_' ? in[i] : '_';
  out[k] = '\0';
  if (strcmp(in, out)) note(s, "%s '%s' is named '%s' (sinew names are identifiers)", what, in, out);
}

// ---------------------------------------------------------------------------
// what sinew cannot model: refused by name with its line, or listed in the report

static int unsupported(imp* s, const xmlNode* e, const char* why) {
  char nm[NAME_MAX_];
  name_of(e, nm, sizeof nm);
  if (!(s->flags & OSIM_SKIP_UNSUPPORTED))
    return diag_set(s->err, s->file, xml_line(e),
                    "<%s name='%s'> is not supported by sinew's importer (%s); --skip-unsupported leaves it out and "
                    "lists it in the report",
                    (const char*)e->name, nm, why);
  note(s, "skipped: %s:%d: <%s name='%s'> (%s)", s->file, xml_line(e), (const char*)e->name, nm, why);
  s->nskip++;
  return 0;
}

static int is_muscle(const char* t) {
  return !strcmp(t, "Thelen2003Muscle") || !strcmp(t, "Millard2012EquilibriumMuscle");
}

// the elements no set below reads (constraints, contact geometry, conditional and moving
// path points, forces other than the two muscle models), anywhere in the model
static int scan_unsupported(imp* s, const xmlNode* n) {
  for (const xmlNode* c = first_elem(n); c; c = next_elem(c)) {
    const char* t = (const char*)c->name;
    if (!strcmp(t, "ConditionalPathPoint") || !strcmp(t, "MovingPathPoint")) {
      if (unsupported(s, c, "a path point that moves or switches with a coordinate")) return -1;
      continue;
    }
    if (!strcmp(t, "ConstraintSet") || !strcmp(t, "ContactGeometrySet")) {
      const xmlNode* objs = child(c, "objects");
      for (const xmlNode* o = first_elem(objs); o; o = next_elem(o))
        if (unsupported(s, o, !strcmp(t, "ConstraintSet") ? "a constraint" : "contact geometry")) return -1;
      continue;
    }
    if (!strcmp(t, "ForceSet")) {
      const xmlNode* objs = child(c, "objects");
      for (const xmlNode* o = first_elem(objs); o; o = next_elem(o)) {
        if (is_muscle((const char*)o->name)) {
          if (scan_unsupported(s, o)) return -1;
        } else if (unsupported(s, o, "a force element other than Thelen2003Muscle and Millard2012EquilibriumMuscle")) {
          return -1;
        }
      }
      continue;
    }
    if (scan_unsupported(s, c)) return -1;
  }
  return 0;
}

// ---------------------------------------------------------------------------
// bodies, frames, joints

static int find_body(const imp* s, const char* name) {
  for (int b = 0; b < s->nbody; b++)
    if (!strcmp(s->body[b].name, name)) return b;
  return -1;
}

// a frame reference ("/bodyset/NAME", "/ground", "NAME", or the name of one of the owning
// joint's frames): the body and the frame's pose in it
static int resolve_frame(imp* s, const char* ref, const xmlNode* frames, int line, int depth, int* body, xform* X) {
  if (depth > 4) return diag_set(s->err, s->file, line, "frame '%s': offset frames nest too deep", ref);
  const char* name = ref;
  if (!strncmp(name, "/bodyset/", 9)) name += 9;
  else if (!strncmp(name, "../", 3)) name += 3;
  else if (name[0] == '/') name += 1;
  // a joint's own offset frame
  for (const xmlNode* f = first_elem(frames); f; f = next_elem(f)) {
    char fn[NAME_MAX_];
    name_of(f, fn, sizeof fn);
    if (strcmp(fn, ref)) continue;
    if (strcmp((const char*)f->name, "PhysicalOffsetFrame"))
      return diag_set(s->err, s->file, xml_line(f), "frame '%s': <%s> is not supported (PhysicalOffsetFrame only)", fn,
                      (const char*)f->name);
    char parent[256];
    const xmlNode* sp = child(f, "socket_parent");
    text_of(sp, parent, sizeof parent);
    if (!parent[0]) return diag_set(s->err, s->file, xml_line(f), "frame '%s': missing <socket_parent>", fn);
    xform P, O;
    if (resolve_frame(s, parent, NULL, xml_line(sp), depth + 1, body, &P)) return -1;
    double tr[3] = {0, 0, 0}, ori[3] = {0, 0, 0};
    char what[256];
    snprintf(what, sizeof what, "frame '%s'", fn);
    if (read_opt(s, f, "translation", 3, tr, what) || read_opt(s, f, "orientation", 3, ori, what)) return -1;
    rot_xyz(O.R, ori);
    memcpy(O.t, tr, sizeof tr);
    xf_mul(X, &P, &O);
    return 0;
  }
  int b = find_body(s, name);
  if (b < 0) return diag_set(s->err, s->file, line, "frame '%s': no body or frame of that name", ref);
  *body = b;
  xf_identity(X);
  return 0;
}

static int read_body(imp* s, const xmlNode* e, int ground) {
  if (s->nbody == MAX_BODIES) return diag_set(s->err, s->file, xml_line(e), "more than %d bodies", MAX_BODIES);
  obody* b = &s->body[s->nbody];
  memset(b, 0, sizeof *b);
  name_of(e, b->name, sizeof b->name);
  if (!b->name[0]) return diag_set(s->err, s->file, xml_line(e), "<%s> needs a name", (const char*)e->name);
  if (find_body(s, b->name) >= 0) return diag_set(s->err, s->file, xml_line(e), "body '%s' is defined twice", b->name);
  b->line = xml_line(e);
  b->node = e;
  b->joint = -1;
  b->sbody = -1;
  if (!ground) {
    char what[256];
    snprintf(what, sizeof what, "body '%s'", b->name);
    if (read_nums(s, e, "mass", 1, &b->mass, what) || read_opt(s, e, "mass_center", 3, b->com, what) ||
        read_opt(s, e, "inertia", 6, b->inertia, what))
      return -1;
    if (b->mass < 0)
      return diag_set(s->err, s->file, xml_line(child(e, "mass")), "body '%s': <mass> must not be negative", b->name);
    for (int k = 0; k < 3; k++)
      if (b->inertia[k] < 0)
        return diag_set(s->err, s->file, xml_line(child(e, "inertia")), "body '%s': <inertia> moments must not be negative",
                        b->name);
  }
  sanitize(s, "body", b->name, b->sname);
  s->nbody++;
  return 0;
}

static int read_coordinate(imp* s, const xmlNode* jn, ojoint* j, const char* cname, const xmlNode* at) {
  const xmlNode* coords = child(jn, "coordinates");
  for (const xmlNode* c = first_elem(coords); c; c = next_elem(c)) {
    char nm[NAME_MAX_];
    name_of(c, nm, sizeof nm);
    if (cname && strcmp(nm, cname)) continue;
    char what[256];
    snprintf(what, sizeof what, "coordinate '%s'", nm);
    double range[2] = {-SINEW_PI, SINEW_PI}, def = 0;
    if (read_opt(s, c, "range", 2, range, what) || read_opt(s, c, "default_value", 1, &def, what)) return -1;
    if (!(range[0] < range[1]))
      return diag_set(s->err, s->file, xml_line(c), "coordinate '%s': <range> lower limit is not below the upper", nm);
    char cl[16];
    text_of(child(c, "clamped"), cl, sizeof cl);
    sanitize(s, "coordinate", nm, j->coord);
    j->lo = range[0];
    j->hi = range[1];
    j->def = def;
    j->clamped = !strcmp(cl, "true");
    return 0;
  }
  return diag_set(s->err, s->file, xml_line(at), "joint '%s': no <Coordinate name='%s'>", j->name, cname ? cname : "");
}

// CustomJoint: exactly one rotation driven by LinearFunction (slope +-1) of a coordinate,
// every other axis Constant 0 (or a skipped function): a hinge about that axis in F
static int read_custom(imp* s, const xmlNode* jn, ojoint* j) {
  const xmlNode* st = child(jn, "SpatialTransform");
  if (!st) return diag_set(s->err, s->file, xml_line(jn), "joint '%s': missing <SpatialTransform>", j->name);
  int nlin = 0;
  for (const xmlNode* ta = first_elem(st); ta; ta = next_elem(ta)) {
    if (strcmp((const char*)ta->name, "TransformAxis")) continue;
    char an[NAME_MAX_];
    name_of(ta, an, sizeof an);
    const int rotation = !strncmp(an, "rotation", 8);
    const xmlNode* fn = NULL;
    for (const xmlNode* c = first_elem(ta); c; c = next_elem(c))
      if (strcmp((const char*)c->name, "axis") && strcmp((const char*)c->name, "coordinates")) fn = c;
    if (!fn) continue;  // no function: the axis does not move
    const char* ft = (const char*)fn->name;
    if (!strcmp(ft, "Constant")) {
      double v = 0;
      char what[256];
      snprintf(what, sizeof what, "joint '%s' %s", j->name, an);
      if (read_nums(s, fn, "value", 1, &v, what)) return -1;
      if (v != 0.0)
        return diag_set(s->err, s->file, xml_line(fn),
                        "joint '%s' %s: a nonzero Constant is not supported (fold it into the joint's frames)", j->name, an);
      continue;
    }
    if (strcmp(ft, "LinearFunction")) {
      if (unsupported(s, fn, "a TransformAxis function other than LinearFunction and Constant; skipped, the axis stays at 0"))
        return -1;
      continue;
    }
    if (!rotation)
      return diag_set(s->err, s->file, xml_line(fn), "joint '%s' %s: a translation driven by a coordinate is not supported",
                      j->name, an);
    if (nlin++)
      return diag_set(s->err, s->file, xml_line(fn), "joint '%s': more than one rotation moves (sinew's joints are hinges)",
                      j->name);
    double cf[2];
    char what[256];
    snprintf(what, sizeof what, "joint '%s' %s", j->name, an);
    if (read_nums(s, fn, "coefficients", 2, cf, what) || read_nums(s, ta, "axis", 3, j->axis, what)) return -1;
    if (cf[0] != 1.0 && cf[0] != -1.0)
      return diag_set(s->err, s->file, xml_line(fn), "joint '%s' %s: LinearFunction slope must be 1 or -1", j->name, an);
    double n = v3_norm(j->axis);
    if (!(n > 1e-9)) return diag_set(s->err, s->file, xml_line(ta), "joint '%s' %s: <axis> is zero", j->name, an);
    for (int k = 0; k < 3; k++) j->axis[k] /= n;
    j->sign = cf[0];
    j->offset = cf[1];
    char cname[NAME_MAX_];
    text_of(child(ta, "coordinates"), cname, sizeof cname);
    if (!cname[0]) return diag_set(s->err, s->file, xml_line(ta), "joint '%s' %s: no <coordinates>", j->name, an);
    if (read_coordinate(s, jn, j, cname, ta)) return -1;
  }
  if (nlin == 0)
    return diag_set(s->err, s->file, xml_line(jn), "joint '%s': no rotation moves (weld it with a WeldJoint)", j->name);
  return 0;
}

static int read_joint(imp* s, const xmlNode* jn) {
  const char* t = (const char*)jn->name;
  int type = !strcmp(t, "WeldJoint") ? J_WELD : !strcmp(t, "PinJoint") ? J_PIN : !strcmp(t, "CustomJoint") ? J_CUSTOM : -1;
  if (type < 0) {
    char nm[NAME_MAX_];
    name_of(jn, nm, sizeof nm);
    return diag_set(s->err, s->file, xml_line(jn),
                    "<%s name='%s'> is not supported (WeldJoint, PinJoint and CustomJoint as a hinge only)", t, nm);
  }
  if (s->njoint == MAX_JOINTS) return diag_set(s->err, s->file, xml_line(jn), "more than %d joints", MAX_JOINTS);
  ojoint* j = &s->joint[s->njoint];
  memset(j, 0, sizeof *j);
  name_of(jn, j->name, sizeof j->name);
  j->line = xml_line(jn);
  j->type = type;
  j->sign = 1.0;
  const xmlNode* frames = child(jn, "frames");
  const char* socks[2] = {"socket_parent_frame", "socket_child_frame"};
  int body[2];
  xform X[2];
  for (int k = 0; k < 2; k++) {
    const xmlNode* sk = child(jn, socks[k]);
    char ref[256];
    text_of(sk, ref, sizeof ref);
    if (!ref[0]) return diag_set(s->err, s->file, xml_line(sk ? sk : jn), "joint '%s': missing <%s>", j->name, socks[k]);
    if (resolve_frame(s, ref, frames, xml_line(sk), 0, &body[k], &X[k])) return -1;
  }
  j->parent = body[0];
  j->child = body[1];
  j->F = X[0];
  j->M = X[1];
  if (j->child == 0) return diag_set(s->err, s->file, j->line, "joint '%s': ground cannot be a joint's child", j->name);
  if (j->parent == j->child) return diag_set(s->err, s->file, j->line, "joint '%s' joins body '%s' to itself", j->name, s->body[j->child].name);
  if (s->body[j->child].joint >= 0)
    return diag_set(s->err, s->file, j->line, "joint '%s': body '%s' already has joint '%s'", j->name,
                    s->body[j->child].name, s->joint[s->body[j->child].joint].name);
  if (type == J_PIN) {
    j->axis[2] = 1.0;  // PinJoint turns about the common z of its frames
    if (read_coordinate(s, jn, j, NULL, jn)) return -1;
  } else if (type == J_CUSTOM) {
    if (read_custom(s, jn, j)) return -1;
  }
  s->body[j->child].joint = s->njoint;
  s->njoint++;
  return 0;
}

// ---------------------------------------------------------------------------
// wraps and muscles

static int find_wrap(const imp* s, const char* name) {
  for (int w = 0; w < s->nwrap; w++)
    if (!strcmp(s->wrap[w].name, name)) return w;
  return -1;
}

static int read_wraps(imp* s, int b) {
  const xmlNode* set = child(s->body[b].node, "WrapObjectSet");
  for (const xmlNode* w = first_elem(child(set, "objects")); w; w = next_elem(w)) {
    const char* t = (const char*)w->name;
    const int ell = !strcmp(t, "WrapEllipsoid");
    if (strcmp(t, "WrapCylinder") && !ell) {
      if (unsupported(s, w, "a wrap surface other than WrapCylinder and WrapEllipsoid; paths that use it go straight")) return -1;
      continue;
    }
    if (s->nwrap == MAX_WRAPS) return diag_set(s->err, s->file, xml_line(w), "more than %d wrap objects", MAX_WRAPS);
    owrap* o = &s->wrap[s->nwrap];
    memset(o, 0, sizeof *o);
    name_of(w, o->name, sizeof o->name);
    o->line = xml_line(w);
    o->body = b;
    if (find_wrap(s, o->name) >= 0) return diag_set(s->err, s->file, o->line, "wrap '%s' is defined twice", o->name);
    char what[256];
    snprintf(what, sizeof what, "wrap '%s'", o->name);
    double rot[3] = {0, 0, 0}, tr[3] = {0, 0, 0};
    o->length = 1.0;  // OpenSim's default
    o->type = ell ? W_ELL : W_CYL;
    if (read_opt(s, w, "xyz_body_rotation", 3, rot, what) || read_opt(s, w, "translation", 3, tr, what)) return -1;
    if (ell) {
      if (read_nums(s, w, "dimensions", 3, o->dims, what)) return -1;
      for (int k = 0; k < 3; k++)
        if (!(o->dims[k] > 0))
          return diag_set(s->err, s->file, xml_line(child(w, "dimensions")), "wrap '%s': <dimensions> must be positive", o->name);
      o->radius = fmax(o->dims[0], fmax(o->dims[1], o->dims[2]));
    } else if (read_nums(s, w, "radius", 1, &o->radius, what) || read_opt(s, w, "length", 1, &o->length, what)) {
      return -1;
    }
    if (!(o->radius > 0)) return diag_set(s->err, s->file, xml_line(child(w, "radius")), "wrap '%s': <radius> must be positive", o->name);
    if (!(o->length > 0)) return diag_set(s->err, s->file, xml_line(child(w, "length")), "wrap '%s': <length> must be positive", o->name);
    rot_xyz(o->X.R, rot);
    memcpy(o->X.t, tr, sizeof tr);
    char q[16] = "all";
    if (child(w, "quadrant")) text_of(child(w, "quadrant"), q, sizeof q);
    const char* qs = q;
    o->qsign = 1;
    if (*qs == '-') o->qsign = -1, qs++;
    else if (*qs == '+') qs++;
    if (!strcmp(q, "all")) o->qsign = 0;
    else if (!strcmp(qs, "x")) o->qaxis = 0;
    else if (!strcmp(qs, "y")) o->qaxis = 1;
    else if (!strcmp(qs, "z") && ell) o->qaxis = 2;
    else
      return diag_set(s->err, s->file, xml_line(child(w, "quadrant")), "wrap '%s': <quadrant> must be all, x, -x, y or -y%s, got '%s'",
                      o->name, ell ? ", z or -z" : "", q);
    char act[16] = "true";
    if (child(w, "active")) text_of(child(w, "active"), act, sizeof act);
    if (!strcmp(act, "false")) {
      note(s, "wrap '%s' is inactive in the model: left out", o->name);
      continue;
    }
    s->nwrap++;
  }
  return 0;
}

static int read_muscle(imp* s, const xmlNode* e) {
  if (s->nmuscle == MAX_MUSCLES) return diag_set(s->err, s->file, xml_line(e), "more than %d muscles", MAX_MUSCLES);
  omuscle* m = &s->muscle[s->nmuscle];
  memset(m, 0, sizeof *m);
  char raw[NAME_MAX_];
  name_of(e, raw, sizeof raw);
  sanitize(s, "muscle", raw, m->name);
  snprintf(m->kind, sizeof m->kind, "%s", (const char*)e->name);
  m->line = xml_line(e);
  for (int k = 0; k < s->nmuscle; k++)
    if (!strcmp(s->muscle[k].name, m->name)) return diag_set(s->err, s->file, m->line, "muscle '%s' is defined twice", m->name);
  char what[256];
  snprintf(what, sizeof what, "muscle '%s'", m->name);
  if (read_nums(s, e, "max_isometric_force", 1, &m->f0, what) || read_nums(s, e, "optimal_fiber_length", 1, &m->l0, what) ||
      read_nums(s, e, "tendon_slack_length", 1, &m->lts, what) || read_opt(s, e, "pennation_angle_at_optimal", 1, &m->alpha, what))
    return -1;
  if (!(m->f0 > 0)) return diag_set(s->err, s->file, xml_line(child(e, "max_isometric_force")), "%s: <max_isometric_force> must be positive", what);
  if (!(m->l0 > 0)) return diag_set(s->err, s->file, xml_line(child(e, "optimal_fiber_length")), "%s: <optimal_fiber_length> must be positive", what);
  if (!(m->lts > 0)) return diag_set(s->err, s->file, xml_line(child(e, "tendon_slack_length")), "%s: <tendon_slack_length> must be positive", what);
  if (!(m->alpha >= 0 && m->alpha < 1.5)) return diag_set(s->err, s->file, xml_line(child(e, "pennation_angle_at_optimal")), "%s: <pennation_angle_at_optimal> must be in [0, 1.5) rad", what);
  const xmlNode* gp = child(e, "GeometryPath");
  if (!gp) return diag_set(s->err, s->file, m->line, "%s: missing <GeometryPath>", what);
  const xmlNode* pts = child(child(gp, "PathPointSet"), "objects");
  for (const xmlNode* p = first_elem(pts); p; p = next_elem(p)) {
    if (strcmp((const char*)p->name, "PathPoint")) continue;  // the others were refused or skipped
    if (m->np == MAX_MPOINTS) return diag_set(s->err, s->file, xml_line(p), "%s: more than %d path points", what, MAX_MPOINTS);
    const xmlNode* sk = child(p, "socket_parent_frame");
    char ref[256];
    text_of(sk, ref, sizeof ref);
    if (!ref[0]) return diag_set(s->err, s->file, xml_line(p), "%s: path point without <socket_parent_frame>", what);
    xform X;
    int b;
    if (resolve_frame(s, ref, NULL, xml_line(sk), 0, &b, &X)) return -1;
    double loc[3];
    if (read_nums(s, p, "location", 3, loc, what)) return -1;
    xf_point(m->ppos[m->np], &X, loc);
    m->pbody[m->np++] = b;
  }
  if (m->np < 2) return diag_set(s->err, s->file, xml_line(gp), "%s: a path needs at least two points", what);
  for (const xmlNode* w = first_elem(child(child(gp, "PathWrapSet"), "objects")); w; w = next_elem(w)) {
    if (strcmp((const char*)w->name, "PathWrap")) continue;
    char wo[NAME_MAX_];
    text_of(child(w, "wrap_object"), wo, sizeof wo);
    int k = find_wrap(s, wo);
    if (k < 0) {
      if (s->flags & OSIM_SKIP_UNSUPPORTED) {
        note(s, "muscle '%s': path wrap over '%s' left out (no supported wrap object of that name)", m->name, wo);
        continue;
      }
      return diag_set(s->err, s->file, xml_line(w), "%s: <wrap_object> '%s' is no WrapCylinder or WrapEllipsoid of the model", what, wo);
    }
    double range[2] = {-1, -1};
    if (read_opt(s, w, "range", 2, range, what)) return -1;
    if (m->nw == MAX_MWRAPS) return diag_set(s->err, s->file, xml_line(w), "%s: more than %d path wraps", what, MAX_MWRAPS);
    int r0 = (int)range[0], r1 = (int)range[1];
    if (r0 < 1 || r1 < 1) r0 = 1, r1 = m->np;  // OpenSim: -1 -1 is the whole path
    if (r0 > r1 || r1 > m->np)
      return diag_set(s->err, s->file, xml_line(child(w, "range")), "%s: path wrap <range> %d %d is outside its %d points", what, r0, r1, m->np);
    m->wrap[m->nw] = k;
    m->wr0[m->nw] = r0 - 1;
    m->wr1[m->nw] = r1 - 1;
    m->wline[m->nw] = xml_line(w);
    m->nw++;
  }
  s->nmuscle++;
  return 0;
}

// ---------------------------------------------------------------------------
// the reference pose, sinew bodies, and the change of frames

static int place_bodies(imp* s) {
  xf_identity(&s->body[0].X);
  s->body[0].have = 1;
  for (int pass = 0; pass < s->nbody; pass++) {
    for (int b = 1; b < s->nbody; b++) {
      obody* o = &s->body[b];
      if (o->have) continue;
      if (o->joint < 0) return diag_set(s->err, s->file, o->line, "body '%s' has no joint", o->name);
      const ojoint* j = &s->joint[o->joint];
      if (!s->body[j->parent].have) continue;
      // X_G_B = X_G_P X_P_F X_F_M(0) X_M_B, X_F_M(0) = I
      xform Mi, t;
      xf_inv(&Mi, &j->M);
      xf_mul(&t, &s->body[j->parent].X, &j->F);
      xf_mul(&o->X, &t, &Mi);
      o->have = 1;
    }
  }
  for (int b = 1; b < s->nbody; b++)
    if (!s->body[b].have)
      return diag_set(s->err, s->file, s->body[b].line, "body '%s' is not connected to ground (a loop of joints?)",
                      s->body[b].name);
  return 0;
}

// add body b's mass to sinew body sb (COM and inertia in world axes at the reference pose)
static void add_mass(sbody_t* sb, const obody* b) {
  if (!(b->mass > 0)) return;
  double c[3], Rt[9], Ib[9] = {b->inertia[0], b->inertia[3], b->inertia[4], b->inertia[3], b->inertia[1],
                               b->inertia[5], b->inertia[4], b->inertia[5], b->inertia[2]};
  xf_point(c, &b->X, b->com);
  // I_w = R I_b R^T, then about the world origin by the parallel-axis theorem; summed there
  double T[9], Iw[9];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) Rt[3 * i + j] = b->X.R[3 * j + i];
  m3_mm(T, b->X.R, Ib);
  m3_mm(Iw, T, Rt);
  const double m = b->mass, cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
  sb->I[0] += Iw[0] + m * (cc - c[0] * c[0]);
  sb->I[1] += Iw[4] + m * (cc - c[1] * c[1]);
  sb->I[2] += Iw[8] + m * (cc - c[2] * c[2]);
  sb->I[3] += Iw[1] - m * c[0] * c[1];
  sb->I[4] += Iw[2] - m * c[0] * c[2];
  sb->I[5] += Iw[5] - m * c[1] * c[2];
  sb->mass += m;
  for (int k = 0; k < 3; k++) sb->mc[k] += m * c[k];
}

static int build_sbodies(imp* s) {
  // the root: ground and whatever is welded to it, named after the first body welded there
  sbody_t* r = &s->sb[0];
  memset(r, 0, sizeof *r);
  snprintf(r->name, sizeof r->name, "%s", s->body[0].sname);
  r->parent = -1;
  r->joint = -1;
  s->body[0].sbody = 0;
  s->nsb = 1;
  int named = 0;
  for (int pass = 0; pass < s->nbody; pass++) {
    for (int b = 1; b < s->nbody; b++) {
      obody* o = &s->body[b];
      if (o->sbody >= 0) continue;
      const ojoint* j = &s->joint[o->joint];
      int ps = s->body[j->parent].sbody;
      if (ps < 0) continue;
      if (j->type == J_WELD) {
        o->sbody = ps;
        if (ps == 0 && !named) {
          // the root takes the welded body's name and origin
          named = 1;
          snprintf(r->name, sizeof r->name, "%s", o->sname);
          memcpy(r->o, o->X.t, sizeof r->o);
        } else {
          note(s, "body '%s' is welded to '%s' (joint '%s'): merged into it", o->name, s->body[j->parent].name, j->name);
        }
        continue;
      }
      sbody_t* n = &s->sb[s->nsb];
      memset(n, 0, sizeof *n);
      snprintf(n->name, sizeof n->name, "%s", o->sname);
      n->parent = ps;
      n->joint = o->joint;
      // the joint centre: the origin of F in the world
      xform F;
      xf_mul(&F, &s->body[j->parent].X, &j->F);
      memcpy(n->o, F.t, sizeof n->o);
      m3_v(n->axis, F.R, j->axis);
      double an = v3_norm(n->axis);
      for (int k = 0; k < 3; k++) n->axis[k] /= an;
      o->sbody = s->nsb++;
    }
  }
  for (int b = 1; b < s->nbody; b++) add_mass(&s->sb[s->body[b].sbody], &s->body[b]);
  if (s->sb[0].mass > 0) note(s, "the fixed root '%s' carries %g kg that no joint moves: left out", s->sb[0].name, s->sb[0].mass);
  for (int k = 1; k < s->nsb; k++) {
    sbody_t* b = &s->sb[k];
    if (!(b->mass > 0))
      return diag_set(s->err, s->file, s->joint[b->joint].line,
                      "body '%s' (with what is welded to it) has no mass; sinew needs a mass on every moving body", b->name);
    for (int i = 0; i < 3; i++) b->com[i] = b->mc[i] / b->mass;
    // back from the world origin to the COM
    const double* c = b->com;
    const double m = b->mass, cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
    b->Ic[0] = b->I[0] - m * (cc - c[0] * c[0]);
    b->Ic[1] = b->I[1] - m * (cc - c[1] * c[1]);
    b->Ic[2] = b->I[2] - m * (cc - c[2] * c[2]);
    b->Ic[3] = b->I[3] + m * c[0] * c[1];
    b->Ic[4] = b->I[4] + m * c[0] * c[2];
    b->Ic[5] = b->I[5] + m * c[1] * c[2];
    for (int i = 0; i < 3; i++) b->com[i] -= b->o[i];  // into the sinew frame
  }
  return 0;
}

// a point fixed in OpenSim body b, in its sinew body's frame
static void to_sinew(const imp* s, int b, const double* p, double* out) {
  // R p + (t - o): a body whose origin is its sinew body's keeps the file's digits
  double w[3];
  m3_v(w, s->body[b].X.R, p);
  const double* o = s->sb[s->body[b].sbody].o;
  for (int k = 0; k < 3; k++) out[k] = w[k] + (s->body[b].X.t[k] - o[k]);
}

// ---------------------------------------------------------------------------
// --planar: every hinge within PLANAR_TOL_DEG of z; drop z in every sinew frame

static int project_planar(imp* s) {
  for (int k = 1; k < s->nsb; k++) {
    sbody_t* b = &s->sb[k];
    double dev = acos(fmin(1.0, fabs(b->axis[2]))) / SINEW_DEG;
    note(s, "--planar: joint '%s' axis (%.4f, %.4f, %.4f) is %.2f deg from %sz", s->joint[b->joint].coord, b->axis[0],
         b->axis[1], b->axis[2], dev, b->axis[2] < 0 ? "-" : "+");
    if (dev > PLANAR_TOL_DEG)
      return diag_set(s->err, s->file, s->joint[b->joint].line,
                      "--planar: joint '%s' turns about an axis %.2f deg from z (at most %g)", s->joint[b->joint].name, dev,
                      PLANAR_TOL_DEG);
    b->axis[0] = b->axis[1] = 0.0;
    b->axis[2] = b->axis[2] < 0 ? -1.0 : 1.0;
    b->com[2] = 0.0;
  }
  // the origins: each body's offset from its parent loses its z
  for (int k = 0; k < s->nsb; k++) s->sb[k].o[2] = 0.0;
  for (int i = 0; i < s->nmuscle; i++)
    for (int p = 0; p < s->muscle[i].np; p++) s->muscle[i].ppos[p][2] = 0.0;
  for (int k = 0; k < s->nsite; k++) s->site[k].pos[2] = 0.0;
  for (int w = 0; w < s->nwrap; w++) {
    owrap* o = &s->wrap[w];
    if (o->type == W_ELL) {
      // its section by the plane through its centre: the ellipse x^T Q2 x = 1, Q2 the x-y
      // block of Rw diag(1 / d^2) Rw^T; the circle of the same area, det(Q2)^(-1/4), where
      // the fit (planar_fit) starts
      double Q[4] = {0, 0, 0, 0};
      for (int a = 0; a < 2; a++)
        for (int b = 0; b < 2; b++)
          for (int k = 0; k < 3; k++) Q[2 * a + b] += o->Rw[3 * a + k] * o->Rw[3 * b + k] / (o->dims[k] * o->dims[k]);
      o->type = W_CYL;
      o->from_ellipsoid = 1;
      o->radius = pow(Q[0] * Q[3] - Q[1] * Q[2], -0.25);
      o->length = INFINITY;
      o->qsign = 0;  // the side: the fit's
      static const double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
      memcpy(o->Rw, I, sizeof I);
      o->c[2] = 0.0;
      note(s, "--planar: ellipsoid '%s' becomes a circle (its central section's, r %.2f mm, where the fit starts)", o->name,
           o->radius * 1e3);
      continue;
    }
    double z[3] = {o->Rw[2], o->Rw[5], o->Rw[8]};
    double dev = acos(fmin(1.0, fabs(z[2]))) / SINEW_DEG;
    if (dev > PLANAR_WRAP_DEG) {
      note(s, "--planar: wrap '%s' axis is %.2f deg from z: left out (no circle in the plane)", o->name, dev);
      o->radius = -1.0;
      continue;
    }
    note(s, "--planar: wrap '%s' becomes a circle (axis %.2f deg from z)", o->name, dev);
    // a frame about +-z keeping the quadrant's direction in the plane
    double sz = z[2] < 0 ? -1.0 : 1.0, x[3] = {o->Rw[0], o->Rw[3], 0.0}, xn = hypot(x[0], x[1]);
    if (xn < 1e-9) x[0] = 1, x[1] = 0, xn = 1;
    x[0] /= xn, x[1] /= xn;
    double y[3] = {-sz * x[1], sz * x[0], 0.0};
    double R[9] = {x[0], y[0], 0, x[1], y[1], 0, 0, 0, sz};
    memcpy(o->Rw, R, sizeof R);
    o->c[2] = 0.0;
  }
  return 0;
}

// ---------------------------------------------------------------------------
// poses: the sinew model's forward kinematics (frames parallel to the world at 0)

typedef struct { double R[MAX_BODIES][9], x[MAX_BODIES][3]; } pose;

static void forward(const imp* s, const double* q, pose* P) {
  static const double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  memcpy(P->R[0], I, sizeof I);
  memcpy(P->x[0], s->sb[0].o, 3 * sizeof(double));
  for (int k = 1; k < s->nsb; k++) {
    const sbody_t* b = &s->sb[k];
    const ojoint* j = &s->joint[b->joint];
    double Rj[9], off[3], pos[3];
    axis_angle(Rj, b->axis, j->sign * q[k] + j->offset);
    m3_mm(P->R[k], P->R[b->parent], Rj);
    for (int i = 0; i < 3; i++) pos[i] = b->o[i] - s->sb[b->parent].o[i];
    m3_v(off, P->R[b->parent], pos);
    for (int i = 0; i < 3; i++) P->x[k][i] = P->x[b->parent][i] + off[i];
  }
}

// The wrap decision at one pose for the segment a -> b (world): does it engage, and on which
// side (+1 counter-clockwise about the wrap axis)? Quadrant all: the straight line cuts the
// cylinder between its ends, and the side is the shorter way's. A named quadrant: the side
// whose arc from a to b passes through the quadrant's direction, and it engages when the
// fixed-side rule of limb_kin.c would wrap.
static int wrap_decide(const owrap* o, const pose* P, const double* a, const double* b, int* dir) {
  double la[3], lb[3], wa[3], wb[3];
  const double* R = P->R[o->sbody];
  const double* x = P->x[o->sbody];
  double d[3];
  for (int i = 0; i < 3; i++) d[i] = a[i] - x[i];
  m3_tv(la, R, d);
  for (int i = 0; i < 3; i++) d[i] = b[i] - x[i];
  m3_tv(lb, R, d);
  for (int i = 0; i < 3; i++) la[i] -= o->c[i], lb[i] -= o->c[i];
  m3_tv(wa, o->Rw, la);
  m3_tv(wb, o->Rw, lb);
  if (o->type == W_ELL) {
    // limb_kin.c's rule: the straight segment cuts the ellipsoid; the side is the quadrant's
    double A[3], D[3], dd = 0, ad = 0, aa = 0;
    for (int i = 0; i < 3; i++) {
      A[i] = wa[i] / o->dims[i];
      D[i] = wb[i] / o->dims[i] - A[i];
      dd += D[i] * D[i], ad += A[i] * D[i], aa += A[i] * A[i];
    }
    double t = dd > 0 ? -ad / dd : 0, bb = 0, cc = 0;
    for (int i = 0; i < 3; i++) {
      bb += (A[i] + D[i]) * (A[i] + D[i]);
      cc += (A[i] + t * D[i]) * (A[i] + t * D[i]);
    }
    *dir = o->qsign * (o->qaxis + 1);
    return aa > 1 && bb > 1 && t > 0 && t < 1 && cc < 1;
  }
  const double r = o->radius, half = 0.5 * o->length;
  const double ra2 = wa[0] * wa[0] + wa[1] * wa[1], rb2 = wb[0] * wb[0] + wb[1] * wb[1];
  if (ra2 <= r * r || rb2 <= r * r) return 0;
  const double cr = wa[0] * wb[1] - wa[1] * wb[0];
  if (o->qsign == 0) {
    double dx = wb[0] - wa[0], dy = wb[1] - wa[1], dd = dx * dx + dy * dy;
    if (!(dd > 0)) return 0;
    double t = -(wa[0] * dx + wa[1] * dy) / dd;
    if (!(t > 0 && t < 1)) return 0;
    double px = wa[0] + t * dx, py = wa[1] + t * dy, pz = wa[2] + t * (wb[2] - wa[2]);
    if (px * px + py * py >= r * r || fabs(pz) > half) return 0;
    *dir = cr >= 0 ? 1 : -1;
    return 1;
  }
  double qa = atan2(wa[1], wa[0]), qb = atan2(wb[1], wb[0]), qq = o->qaxis == 0 ? (o->qsign > 0 ? 0.0 : SINEW_PI)
                                                                                 : (o->qsign > 0 ? 0.5 * SINEW_PI : -0.5 * SINEW_PI);
  double d1 = fmod(qq - qa + 4 * SINEW_PI, 2 * SINEW_PI), d2 = fmod(qb - qa + 4 * SINEW_PI, 2 * SINEW_PI);
  const int sd = d1 < d2 ? 1 : -1;
  // limb_wrap_segment's rule: tangent points on the side, wrapped if the arc is positive
  double lta = sqrt(ra2 - r * r), ltb = sqrt(rb2 - r * r);
  double ka = r * r / ra2, ha = sd * r * lta / ra2, kb = r * r / rb2, hb = -sd * r * ltb / rb2;
  double p1x = ka * wa[0] - ha * wa[1], p1y = ka * wa[1] + ha * wa[0];
  double p2x = kb * wb[0] - hb * wb[1], p2y = kb * wb[1] + hb * wb[0];
  double arc = atan2(sd * (p1x * p2y - p1y * p2x), p1x * p2x + p1y * p2y);
  if (!(arc > 0)) return 0;
  double lp = lta + r * arc + ltb, dz = wb[2] - wa[2];
  double z1 = wa[2] + dz * lta / lp, z2 = wa[2] + dz * (lta + r * arc) / lp;
  if (fabs(z1) > half && fabs(z2) > half) return 0;
  *dir = sd;
  return 1;
}

// the poses: every coordinate over its range on GRID values (all combinations for up to
// three hinges, one at a time with the others at their defaults beyond that)
static int npose(const imp* s) {
  int n = s->nsb - 1;
  if (n <= 0) return 1;
  if (n <= 3) {
    int t = 1;
    for (int k = 0; k < n; k++) t *= GRID;
    return t;
  }
  return n * GRID;
}
static void pose_q(const imp* s, int idx, double* q) {
  int n = s->nsb - 1;
  for (int k = 1; k < s->nsb; k++) q[k] = s->joint[s->sb[k].joint].def;
  for (int k = 1; k < s->nsb; k++) {
    const ojoint* j = &s->joint[s->sb[k].joint];
    int g;
    if (n <= 3) {
      g = idx % GRID;
      idx /= GRID;
    } else {
      if (idx / GRID != k - 1) continue;
      g = idx % GRID;
    }
    q[k] = j->lo + (j->hi - j->lo) * g / (GRID - 1);
  }
}

static void world_point(const imp* s, const pose* P, int sbody, const double* p, double* w) {
  (void)s;
  m3_v(w, P->R[sbody], p);
  for (int i = 0; i < 3; i++) w[i] += P->x[sbody][i];
}

static int assign_wraps(imp* s, int* sbody_of_point_tmp) {
  (void)sbody_of_point_tmp;
  const int np = npose(s);
  pose* P = malloc(sizeof *P);
  if (!P) return diag_set(s->err, s->file, 0, "out of memory");
  for (int i = 0; i < s->nmuscle; i++) {
    omuscle* m = &s->muscle[i];
    for (int p = 0; p < m->np; p++) m->seg_wrap[p] = -1;
    for (int k = 0; k < m->nw; k++) {
      const owrap* o = &s->wrap[m->wrap[k]];
      if (o->radius < 0) continue;  // left out by --planar
      int best = -1, best_n = 0, best_dir = 0;
      for (int p = m->wr0[k]; p < m->wr1[k]; p++) {
        int ba = s->body[m->pbody[p]].sbody, bb = s->body[m->pbody[p + 1]].sbody;
        if (ba == bb && ba == o->sbody) continue;  // fixed relative to the surface
        int n = 0, ccw = 0;
        for (int e = 0; e < np; e++) {
          double q[MAX_BODIES], a[3], b[3];
          pose_q(s, e, q);
          forward(s, q, P);
          world_point(s, P, ba, m->ppos[p], a);
          world_point(s, P, bb, m->ppos[p + 1], b);
          int dir = 0;
          if (wrap_decide(o, P, a, b, &dir)) {
            n++;
            ccw += dir > 0;
          }
        }
        if (n > best_n) best = p, best_n = n, best_dir = o->type == W_ELL ? o->qsign * (o->qaxis + 1) : 2 * ccw >= n ? 1 : -1;
      }
      if (best < 0) {
        note(s, "muscle '%s': wrap '%s' never engages over the coordinates' ranges: left out", m->name, o->name);
        continue;
      }
      if (m->seg_wrap[best] >= 0) {
        note(s, "muscle '%s': wrap '%s' would share segment %d-%d with wrap '%s' (sinew wraps one surface per segment): left out",
             m->name, o->name, best + 1, best + 2, s->wrap[m->seg_wrap[best]].name);
        continue;
      }
      m->seg_wrap[best] = m->wrap[k];
      m->seg_dir[best] = best_dir;
      note(s, "muscle '%s': wrap '%s' (quadrant %s) on segment P%d-P%d, %s, engaged at %d of %d sampled poses", m->name,
           o->name, o->qsign == 0 ? "all" : o->qaxis == 0 ? (o->qsign > 0 ? "x" : "-x") : o->qaxis == 1 ? (o->qsign > 0 ? "y" : "-y") : (o->qsign > 0 ? "z" : "-z"),
           best + 1, best + 2, o->type == W_ELL ? "the quadrant's side" : best_dir > 0 ? "ccw" : "cw", best_n, np);
    }
  }
  free(P);
  return 0;
}

// ---------------------------------------------------------------------------
// the fibre-type table: CSV "muscle,<type>,...", a row "*" for the default

static int read_fibre_table(imp* s, const char* path) {
  s->ntype = 2;
  snprintf(s->type_name[0], NAME_MAX_, "slow");
  snprintf(s->type_name[1], NAME_MAX_, "fast");
  s->default_frac[0] = s->default_frac[1] = 0.5;
  if (!path) return 0;
  FILE* fp = fopen(path, "r");
  if (!fp) return diag_set(s->err, path, 0, "cannot open the fibre-type table");
  char line[1024];
  int ln = 0, rc = 0, header = 0;
  while (fgets(line, sizeof line, fp)) {
    ln++;
    line[strcspn(line, "\r\n")] = '\0';
    if (!line[0] || line[0] == '#') continue;
    char* fields[MAX_TYPES + 2];
    int nf = 0;
    for (char* tok = line; tok && nf < MAX_TYPES + 2; nf++) {
      fields[nf] = tok;
      char* c = strchr(tok, ',');
      if (c) *c++ = '\0';
      tok = c;
    }
    if (!header) {
      header = 1;
      if (strcmp(fields[0], "muscle") || nf < 2 || nf > MAX_TYPES + 1) {
        rc = diag_set(s->err, path, ln, "the header must be muscle,<fibre type>,... (1 to %d types)", MAX_TYPES);
        break;
      }
      s->ntype = nf - 1;
      for (int k = 1; k < nf; k++) {
        if (!xml_name_ok(fields[k])) {
          rc = diag_set(s->err, path, ln, "column %d: '%s' is not a fibre-type name", k + 1, fields[k]);
          break;
        }
        snprintf(s->type_name[k - 1], NAME_MAX_, "%s", fields[k]);
        s->default_frac[k - 1] = k == 1 ? 1.0 : 0.0;
      }
      if (rc) break;
      continue;
    }
    if (nf != s->ntype + 1) {
      rc = diag_set(s->err, path, ln, "%d fields, the header has %d", nf, s->ntype + 1);
      break;
    }
    double f[MAX_TYPES], sum = 0;
    for (int k = 0; k < s->ntype; k++) {
      char* end = NULL;
      f[k] = strtod(fields[k + 1], &end);
      if (end == fields[k + 1] || *end || !(f[k] >= 0 && f[k] <= 1)) {
        rc = diag_set(s->err, path, ln, "field '%s': a fraction in [0, 1], got '%s'", s->type_name[k], fields[k + 1]);
        break;
      }
      sum += f[k];
    }
    if (rc) break;
    if (fabs(sum - 1.0) > 1e-6) {
      rc = diag_set(s->err, path, ln, "the fractions add up to %g, not 1", sum);
      break;
    }
    if (!strcmp(fields[0], "*")) {
      memcpy(s->default_frac, f, sizeof f);
      continue;
    }
    int hit = 0;
    for (int i = 0; i < s->nmuscle; i++)
      if (!strcmp(s->muscle[i].name, fields[0])) {
        memcpy(s->muscle[i].frac, f, sizeof f);
        s->muscle[i].frac_from_table = 1;
        hit = 1;
      }
    if (!hit) {
      rc = diag_set(s->err, path, ln, "no muscle '%s' in the model", fields[0]);
      break;
    }
  }
  fclose(fp);
  if (rc == 0 && !header) rc = diag_set(s->err, path, 0, "the fibre-type table is empty");
  return rc;
}

// ---------------------------------------------------------------------------
// writing

static const char* num(double x, char* buf) { return xml_num(x == 0.0 ? 0.0 : x, buf, 32); }

static void write_vec(FILE* fp, const double* v) {
  char a[32], b[32], c[32];
  fprintf(fp, "%s %s %s", num(v[0], a), num(v[1], b), num(v[2], c));
}

// XML comments may not hold "--"
static void comment_text(FILE* fp, const char* t) {
  for (; *t; t++) {
    fputc(*t, fp);
    if (t[0] == '-' && t[1] == '-') fputc(' ', fp);
  }
}

// radians to degrees, rounded to 1e-6 deg: the files' radians are rounded (-1.57079633), and
// their last digits would otherwise show as -90.0000001836389
static double deg6(double rad) { return round(rad / SINEW_DEG * 1e6) / 1e6; }

static void write_body(imp* s, FILE* fp, int k, int depth) {
  const sbody_t* b = &s->sb[k];
  char ind[64];
  int n = 2 * (depth + 1) < 60 ? 2 * (depth + 1) : 60;
  memset(ind, ' ', (size_t)n);
  ind[n] = '\0';
  double pos[3];
  for (int i = 0; i < 3; i++) pos[i] = b->parent < 0 ? b->o[i] : b->o[i] - s->sb[b->parent].o[i];
  char x[32], y[32], z[32];
  fprintf(fp, "%s<body name=\"%s\" pos=\"", ind, b->name);
  write_vec(fp, pos);
  fputc('"', fp);
  if (k > 0) {
    fprintf(fp, " mass=\"%s\" com=\"", num(b->mass, x));
    write_vec(fp, b->com);
    fprintf(fp, "\"\n%s      inertia=\"%s %s %s", ind, num(b->Ic[0], x), num(b->Ic[1], y), num(b->Ic[2], z));
    if (b->Ic[3] != 0 || b->Ic[4] != 0 || b->Ic[5] != 0) fprintf(fp, " %s %s %s", num(b->Ic[3], x), num(b->Ic[4], y), num(b->Ic[5], z));
    fputc('"', fp);
  }
  fputs(">\n", fp);
  if (k > 0) {
    const ojoint* j = &s->joint[b->joint];
    double lo = deg6(j->lo), hi = deg6(j->hi), def = deg6(j->def);
    fprintf(fp, "%s  <joint name=\"%s\" axis=\"", ind, j->coord);
    write_vec(fp, b->axis);
    fprintf(fp, "\" range=\"%s %s\" init=\"%s\" damping=\"0.05\"", num(lo, x), num(hi, y), num(def, z));
    if (j->sign != 1.0) fputs(" sign=\"-1\"", fp);
    if (j->offset != 0.0) fprintf(fp, " offset=\"%s\"", num(j->offset / SINEW_DEG, x));
    fputs("/>\n", fp);
    fprintf(fp, "%s  <geom type=\"capsule\" from=\"0 0 0\" to=\"", ind);
    write_vec(fp, b->tip);
    fputs("\" radius=\"0.02\"/>\n", fp);
  }
  for (int w = 0; w < s->nwrap; w++) {
    const owrap* o = &s->wrap[w];
    if (o->sbody != k || o->radius < 0) continue;
    int used = 0;
    for (int i = 0; i < s->nmuscle; i++)
      for (int p = 0; p < s->muscle[i].np; p++) used |= s->muscle[i].seg_wrap[p] == w;
    if (!used) continue;
    if (o->type == W_ELL) {
      double ax[3] = {o->Rw[2], o->Rw[5], o->Rw[8]}, xa[3] = {o->Rw[0], o->Rw[3], o->Rw[6]};
      fprintf(fp, "%s  <wrap name=\"%s\" type=\"ellipsoid\" center=\"", ind, o->name);
      write_vec(fp, o->c);
      fputs("\" radii=\"", fp);
      write_vec(fp, o->dims);
      fputs("\" axis=\"", fp);
      write_vec(fp, ax);
      fputs("\" xaxis=\"", fp);
      write_vec(fp, xa);
      fputs("\"/>\n", fp);
    } else if (s->flags & OSIM_PLANAR) {
      fprintf(fp, "%s  <wrap name=\"%s\" type=\"circle\" center=\"", ind, o->name);
      write_vec(fp, o->c);
      fprintf(fp, "\" radius=\"%s\"/>\n", num(o->radius, x));
    } else {
      double ax[3] = {o->Rw[2], o->Rw[5], o->Rw[8]};
      fprintf(fp, "%s  <wrap name=\"%s\" type=\"cylinder\" center=\"", ind, o->name);
      write_vec(fp, o->c);
      fputs("\" axis=\"", fp);
      write_vec(fp, ax);
      fprintf(fp, "\" radius=\"%s\" length=\"%s\"/>\n", num(o->radius, x), num(o->length, y));
    }
  }
  for (int t = 0; t < s->nsite; t++) {
    if (s->site[t].sbody != k) continue;
    fprintf(fp, "%s  <site name=\"%s\" pos=\"", ind, s->site[t].name);
    write_vec(fp, s->site[t].pos);
    fputs("\"/>\n", fp);
  }
  for (int c = 1; c < s->nsb; c++)
    if (s->sb[c].parent == k) write_body(s, fp, c, depth + 1);
  fprintf(fp, "%s</body>\n", ind);
}

static double muscle_mass(const omuscle* m) { return m->f0 / SPEC_TENSION * m->l0 * DENSITY; }

static void write_limb(imp* s, FILE* fp, const char* limb_name) {
  char a[32], b[32], c[32], d[32];
  fputs("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!--\n", fp);
  fprintf(fp, "  %s: imported by sinew import-osim from %s (OpenSim model '%s')%s.\n", limb_name, s->file, s->model_name,
          s->flags & OSIM_PLANAR ? ", projected on the x-y plane (planar)" : "");
  fputs("  Credits: ", fp);
  comment_text(fp, s->credits);
  fputs("\n  Publications: ", fp);
  comment_text(fp, s->publications);
  fputs("\n\n"
        "  Frames: every body's frame is parallel to the world's with all hinge angles 0 (OpenSim's\n"
        "  reference pose), its origin at its joint's centre; bodies welded to their parent are merged\n"
        "  into it. Joints keep OpenSim's coordinate names, ranges (within +-179 deg) and defaults;\n"
        "  damping 0.05 N m s/rad is sinew's choice (OpenSim has none). Capsules are drawn from each\n"
        "  joint to the next joint, or to twice the COM on a last body.\n"
        "  Muscles, Virtual Muscle parameters (limbs.md A.5):\n"
        "  - mass = F0 / (31.8 N/cm^2) * L0 * 1.06 g/cm^3, so that VM's F0 equals max_isometric_force;\n"
        "  - l0 = optimal_fiber_length; pennation = pennation_angle_at_optimal;\n"
        "  - l0t = 1.05 * tendon_slack_length (VM's L0T is the tendon length at F0);\n"
        "  - lmt_max is left out: sinew computes it as the longest path over the joint ranges;\n"
        "  - fibre-type PCSA fractions from the fiber-types table given, else slow 0.5 / fast 0.5;\n"
        "    continuous recruitment, U_r = 0.8.\n"
        "  Wraps: each OpenSim path wrap acts on the one segment it engages most over the coordinates'\n"
        "  ranges, on a fixed side (quadrant all: the shorter way's; x, y: the side through it).\n",
        fp);
  for (int k = 0; k < s->nnote; k++) {
    fputs("  * ", fp);
    comment_text(fp, s->note[k]);
    fputc('\n', fp);
  }
  fputs("-->\n", fp);
  fprintf(fp, "<limb name=\"%s\"%s gravity=\"", limb_name, s->flags & OSIM_PLANAR ? " planar=\"true\"" : "");
  write_vec(fp, s->gravity);
  fputs("\" fiber_types=\"../muscles/fiber_types.xml\">\n", fp);
  write_body(s, fp, 0, 0);
  for (int i = 0; i < s->nmuscle; i++) {
    const omuscle* m = &s->muscle[i];
    fprintf(fp, "  <!-- %s (%s, line %d): F0 %s N, L0 %s m, Lts %s m, pennation %s rad -->\n", m->name, m->kind, m->line,
            num(m->f0, a), num(m->l0, b), num(m->lts, c), num(m->alpha, d));
    fprintf(fp, "  <muscle name=\"%s\" mass=\"%.6f\" l0=\"%s\" l0t=\"%s\" pennation=\"%s\"\n", m->name, muscle_mass(m),
            num(m->l0, a), num(TENDON_AT_F0 * m->lts, b), num(m->alpha, c));
    fputs("          recruitment=\"continuous\" ur=\"0.8\">\n", fp);
    const double* f = m->frac_from_table ? m->frac : s->default_frac;
    for (int t = 0; t < s->ntype; t++)
      if (f[t] > 0) fprintf(fp, "    <fibers type=\"%s\" fraction=\"%s\"/>\n", s->type_name[t], num(f[t], a));
    fputs("    <path>\n", fp);
    for (int p = 0; p < m->np; p++) {
      fprintf(fp, "      <point body=\"%s\" pos=\"", s->sb[s->body[m->pbody[p]].sbody].name);
      write_vec(fp, m->ppos[p]);
      fputs("\"/>\n", fp);
      if (p + 1 < m->np && m->seg_wrap[p] >= 0) {
        int dir = m->seg_dir[p];
        if (s->flags & OSIM_PLANAR) dir *= s->wrap[m->seg_wrap[p]].Rw[8] < 0 ? -1 : 1;
        static const char* const sides[] = {"-z", "-y", "-x", "all", "+x", "+y", "+z"};
        fprintf(fp, "      <wrap surface=\"%s\" dir=\"%s\"/>\n", s->wrap[m->seg_wrap[p]].name,
                s->wrap[m->seg_wrap[p]].type == W_ELL ? sides[m->seg_dir[p] + 3] : dir > 0 ? "ccw" : "cw");
      }
    }
    fputs("    </path>\n  </muscle>\n", fp);
  }
  fputs("</limb>\n", fp);
}

static void write_report(imp* s, FILE* fp, const char* out) {
  char a[32], b[32], c[32], d[32], e[32], f[32];
  fprintf(fp, "# sinew import-osim report\n\nSource: `%s` (OpenSim model '%s'). Output: `%s`%s.\n\n", s->file,
          s->model_name, out, s->flags & OSIM_PLANAR ? " (planar)" : " (3-D)");
  fputs("## Joints\n\n| coordinate | joint | type | axis (world, reference pose) | range (deg) | default (deg) | clamped |\n"
        "|---|---|---|---|---|---|---|\n", fp);
  for (int k = 1; k < s->nsb; k++) {
    const ojoint* j = &s->joint[s->sb[k].joint];
    const double* ax = s->sb[k].axis;
    fprintf(fp, "| %s | %s | %s | (%.6f, %.6f, %.6f) | %s .. %s | %s | %s |\n", j->coord, j->name,
            j->type == J_PIN ? "PinJoint" : "CustomJoint", ax[0], ax[1], ax[2], num(deg6(j->lo), a), num(deg6(j->hi), b),
            num(deg6(j->def), c), j->clamped ? "yes" : "no (sinew's range is a stop)");
  }
  fputs("\n## Muscles (Virtual Muscle mapping, limbs.md A.5)\n\n"
        "| muscle | model | F0 (N) | L0 (m) | Lts (m) | pennation (rad) | mass (kg) | l0t = 1.05 Lts (m) | fibre fractions |\n"
        "|---|---|---|---|---|---|---|---|---|\n", fp);
  for (int i = 0; i < s->nmuscle; i++) {
    const omuscle* m = &s->muscle[i];
    fprintf(fp, "| %s | %s | %s | %s | %s | %s | %.6f | %s | ", m->name, m->kind, num(m->f0, a), num(m->l0, b),
            num(m->lts, c), num(m->alpha, d), muscle_mass(m), num(TENDON_AT_F0 * m->lts, e));
    const double* fr = m->frac_from_table ? m->frac : s->default_frac;
    for (int t = 0; t < s->ntype; t++) fprintf(fp, "%s%s %s", t ? ", " : "", s->type_name[t], num(fr[t], f));
    fprintf(fp, " (%s) |\n", m->frac_from_table ? "table" : "default");
  }
  fprintf(fp, "\nSpecific tension %g N/cm^2, density %g g/cm^3; the default fibre split is", SPEC_TENSION * 1e-4,
          DENSITY * 1e-3);
  for (int t = 0; t < s->ntype; t++) fprintf(fp, "%s %s %s", t ? "," : "", s->type_name[t], num(s->default_frac[t], a));
  fputs(".\n\n## Notes, wraps and skipped elements\n\n", fp);
  if (!s->nnote) fputs("None.\n", fp);
  for (int k = 0; k < s->nnote; k++) fprintf(fp, "- %s\n", s->note[k]);
  fprintf(fp, "\n%d element(s) skipped (--skip-unsupported).\n", s->nskip);
}

// ---------------------------------------------------------------------------

static int import_doc(imp* s, xmlDoc* doc) {
  const xmlNode* root = xmlDocGetRootElement(doc);
  if (!root || strcmp((const char*)root->name, "OpenSimDocument"))
    return diag_set(s->err, s->file, root ? xml_line(root) : 0, "not an OpenSim document (no <OpenSimDocument>)");
  xmlChar* v = xmlGetProp((xmlNode*)root, (const xmlChar*)"Version");
  long version = v ? strtol((const char*)v, NULL, 10) : 0;
  if (v) xmlFree(v);
  if (version < 40000)
    return diag_set(s->err, s->file, xml_line(root),
                    "OpenSimDocument Version %ld is older than 40000 (OpenSim 4.0): open and save the file with OpenSim 4 "
                    "to upgrade it",
                    version);
  const xmlNode* model = child(root, "Model");
  if (!model) return diag_set(s->err, s->file, xml_line(root), "no <Model>");
  name_of(model, s->model_name, sizeof s->model_name);
  text_of(child(model, "credits"), s->credits, sizeof s->credits);
  text_of(child(model, "publications"), s->publications, sizeof s->publications);
  s->gravity[1] = -9.80665;
  if (read_opt(s, model, "gravity", 3, s->gravity, "<Model>")) return -1;
  char units[32] = "meters";
  if (child(model, "length_units")) text_of(child(model, "length_units"), units, sizeof units);
  if (strcmp(units, "meters"))
    return diag_set(s->err, s->file, xml_line(child(model, "length_units")), "<length_units> must be meters, got '%s'", units);
  if (scan_unsupported(s, model)) return -1;
  const xmlNode* ground = child(model, "Ground");
  if (ground) {
    if (read_body(s, ground, 1)) return -1;
  } else {
    memset(&s->body[0], 0, sizeof s->body[0]);
    snprintf(s->body[0].name, NAME_MAX_, "ground");
    snprintf(s->body[0].sname, NAME_MAX_, "ground");
    s->body[0].joint = -1;
    s->nbody = 1;
  }
  const xmlNode* bodies = child(child(model, "BodySet"), "objects");
  for (const xmlNode* b = first_elem(bodies); b; b = next_elem(b)) {
    if (strcmp((const char*)b->name, "Body")) return diag_set(s->err, s->file, xml_line(b), "<BodySet> holds <%s>, not <Body>", (const char*)b->name);
    if (read_body(s, b, 0)) return -1;
  }
  if (s->nbody < 2) return diag_set(s->err, s->file, xml_line(model), "the model has no <Body>");
  for (const xmlNode* j = first_elem(child(child(model, "JointSet"), "objects")); j; j = next_elem(j))
    if (read_joint(s, j)) return -1;
  for (int b = 1; b < s->nbody; b++)
    if (read_wraps(s, b)) return -1;
  for (const xmlNode* f = first_elem(child(child(model, "ForceSet"), "objects")); f; f = next_elem(f))
    if (is_muscle((const char*)f->name) && read_muscle(s, f)) return -1;
  if (s->nmuscle == 0) return diag_set(s->err, s->file, xml_line(model), "the model has no Thelen2003Muscle or Millard2012EquilibriumMuscle");
  // markers become sites
  for (const xmlNode* mk = first_elem(child(child(model, "MarkerSet"), "objects")); mk; mk = next_elem(mk)) {
    if (strcmp((const char*)mk->name, "Marker") || s->nsite == (int)(sizeof s->site / sizeof s->site[0])) continue;
    char raw[NAME_MAX_], ref[256];
    name_of(mk, raw, sizeof raw);
    const xmlNode* sk = child(mk, "socket_parent_frame");
    text_of(sk, ref, sizeof ref);
    if (!ref[0]) return diag_set(s->err, s->file, xml_line(mk), "marker '%s': missing <socket_parent_frame>", raw);
    int b;
    xform X;
    double loc[3];
    char what[256];
    snprintf(what, sizeof what, "marker '%s'", raw);
    if (resolve_frame(s, ref, NULL, xml_line(sk), 0, &b, &X) || read_nums(s, mk, "location", 3, loc, what)) return -1;
    osite* st = &s->site[s->nsite++];
    sanitize(s, "marker", raw, st->name);
    xf_point(st->pos, &X, loc);
    st->sbody = b;  // an OpenSim body for now
  }
  if (place_bodies(s) || build_sbodies(s)) return -1;
  // into sinew frames: points, sites, wraps, drawing tips
  for (int i = 0; i < s->nmuscle; i++)
    for (int p = 0; p < s->muscle[i].np; p++) {
      double t[3];
      to_sinew(s, s->muscle[i].pbody[p], s->muscle[i].ppos[p], t);
      memcpy(s->muscle[i].ppos[p], t, sizeof t);
    }
  for (int k = 0; k < s->nsite; k++) {
    double t[3];
    to_sinew(s, s->site[k].sbody, s->site[k].pos, t);
    memcpy(s->site[k].pos, t, sizeof t);
    s->site[k].sbody = s->body[s->site[k].sbody].sbody;
  }
  for (int w = 0; w < s->nwrap; w++) {
    owrap* o = &s->wrap[w];
    o->sbody = s->body[o->body].sbody;
    to_sinew(s, o->body, o->X.t, o->c);
    m3_mm(o->Rw, s->body[o->body].X.R, o->X.R);
  }
  for (int k = 1; k < s->nsb; k++) {
    sbody_t* b = &s->sb[k];
    int kid = 0;
    for (int c = 1; c < s->nsb; c++)
      if (s->sb[c].parent == k && !kid) {
        kid = 1;
        for (int i = 0; i < 3; i++) b->tip[i] = s->sb[c].o[i] - b->o[i];
      }
    if (!kid)
      for (int i = 0; i < 3; i++) b->tip[i] = 2.0 * b->com[i];
  }
  for (int k = 1; k < s->nsb; k++) {
    ojoint* j = &s->joint[s->sb[k].joint];
    double lo = fmax(j->lo, -RANGE_MAX_DEG * SINEW_DEG), hi = fmin(j->hi, RANGE_MAX_DEG * SINEW_DEG);
    if (lo != j->lo || hi != j->hi) {
      char x[32], y[32];
      note(s, "coordinate '%s': range %s .. %s deg narrowed to within +-%g deg (sinew's hinge stops)", j->coord,
           num(deg6(j->lo), x), num(deg6(j->hi), y), RANGE_MAX_DEG);
      j->lo = lo, j->hi = hi;
      j->def = fmin(fmax(j->def, lo), hi);
    }
  }
  // the caller's ranges
  for (int r = 0; r < s->nrange; r++) {
    const double lo = s->range_lo_hi[2 * r], hi = s->range_lo_hi[2 * r + 1];
    int found = 0;
    for (int r2 = 0; r2 < r; r2++)
      if (!strcmp(s->range_coord[r], s->range_coord[r2]))
        return diag_set(s->err, s->file, 0, "range of '%s' given twice", s->range_coord[r]);
    for (int k = 1; k < s->nsb; k++) {
      ojoint* j = &s->joint[s->sb[k].joint];
      if (strcmp(j->coord, s->range_coord[r])) continue;
      found = 1;
      if (!(lo < hi && lo >= -RANGE_MAX_DEG * SINEW_DEG && hi <= RANGE_MAX_DEG * SINEW_DEG))
        return diag_set(s->err, s->file, 0, "range of '%s': %g .. %g deg must be increasing and within +-%g deg",
                        s->range_coord[r], lo / SINEW_DEG, hi / SINEW_DEG, RANGE_MAX_DEG);
      char x[32], y[32], a[32], b[32];
      note(s, "coordinate '%s': range %s .. %s deg, as asked (the model's: %s .. %s deg)", j->coord, num(deg6(lo), x),
           num(deg6(hi), y), num(deg6(j->lo), a), num(deg6(j->hi), b));
      j->lo = lo, j->hi = hi;
      j->def = fmin(fmax(j->def, lo), hi);
    }
    if (!found) return diag_set(s->err, s->file, 0, "range of '%s': the model has no such coordinate", s->range_coord[r]);
  }
  if ((s->flags & OSIM_PLANAR) && project_planar(s)) return -1;
  if (s->flags & OSIM_PLANAR)
    for (int k = 1; k < s->nsb; k++) s->sb[k].tip[2] = 0.0;
  return assign_wraps(s, NULL);
}

// ---------------------------------------------------------------------------
// --planar's fit. A plain projection keeps each point's (x, y), which is exact where a path
// stays in the plane (arm26's elbow: within 0.05 mm of the 3-D model) but not where it
// leaves it or wraps a 3-D surface (arm26's shoulder: TRIlong, BIClong and BICshort 4-16 mm
// off, their humeral heads being ellipsoids). For every muscle and joint where the projected
// moment arm is further than FIT_TOL from the 3-D model's over the joint's range (the other
// joints at their defaults), the path is fitted to it: the point on the parent's side of the
// segment that crosses the joint moves in the plane, and if that segment wraps an ellipsoid
// in 3-D, the circle made of it (centre, radius, and either side) too, by Nelder-Mead (Lagarias
// et al. 1998's coefficients) on the largest difference plus 0.3 times the rms one. Only
// moment arms are fitted: a point that ends a segment fixed in its body changes that
// segment's length by a constant, which the muscle's moment arms do not see.

typedef struct {
  limb_model *m3, *mp;           // the 3-D model; the planar one, whose point and wrap the fit moves
  limb_kin *k, *k3;              // their kinematics and paths
  limb_path *p, *p3;
  int muscle, joint, point, wrap;  // in mp: muscle, joint, the moved point, the circle's wrap (-1: none)
  double q[MAX_JOINTS], qj[FIT_SAMPLES], target[FIT_SAMPLES];
  double qf[FIT_FINE], rt[FIT_FINE], rf[FIT_FINE];  // the report's check
  int nfit, fit_muscle[FIT_MAX], fit_joint[FIT_MAX], fit_joint3[FIT_MAX];  // what was fitted
  double fit_within[FIT_MAX];
} fit_problem;

// the largest |a - b| (INFINITY if any is NaN)
static double max_diff(const double* a, const double* b, int n) {
  double big = 0.0;
  for (int e = 0; e < n; e++) {
    const double d = fabs(a[e] - b[e]);
    if (d != d) return INFINITY;
    if (d > big) big = d;
  }
  return big;
}

// moment arms r = -dL/dq of muscle i about joint j at the poses qj (the other joints at q)
static void moment_arms(const limb_model* m, limb_kin* k, limb_path* p, const double* q0, int i, int j, const double* qj,
                        int n, double* r) {
  double q[MAX_JOINTS], qd[MAX_JOINTS];
  memcpy(q, q0, (size_t)m->njoint * sizeof(double));
  for (int e = 0; e < n; e++) {
    q[j] = qj[e];
    limb_eval_unit_rate(m, q, j, qd, k, p);
    r[e] = -p->vmt[i];
  }
}

// puts x into the planar model (the point; the circle's centre and radius) and returns the
// objective, *worst the largest difference; INFINITY for a circle under FIT_RADIUS_MIN or a
// NaN anywhere
static double fit_error(fit_problem* F, const double* x, double* worst) {
  limb_model* m = F->mp;
  double* P = &m->point_pos[3 * F->point];
  P[0] = x[0], P[1] = x[1];
  if (F->wrap >= 0) {
    m->wrap_center[3 * F->wrap] = x[2], m->wrap_center[3 * F->wrap + 1] = x[3];
    m->wrap_radius[F->wrap] = x[4];
    if (!(x[4] >= FIT_RADIUS_MIN)) {
      if (worst) *worst = INFINITY;
      return INFINITY;
    }
  }
  double r[FIT_SAMPLES], sq = 0.0;
  moment_arms(m, F->k, F->p, F->q, F->muscle, F->joint, F->qj, FIT_SAMPLES, r);
  const double big = max_diff(r, F->target, FIT_SAMPLES);
  for (int e = 0; e < FIT_SAMPLES; e++) sq += (r[e] - F->target[e]) * (r[e] - F->target[e]);
  if (worst) *worst = big;
  return big + 0.3 * sqrt(sq / FIT_SAMPLES);
}

// Nelder-Mead from x (n <= 5 parameters, initial steps h), x left at the best vertex
static double nelder_mead(fit_problem* F, double* x, int n, double h) {
  double v[6][5], f[6];
  for (int a = 0; a <= n; a++) {
    memcpy(v[a], x, (size_t)n * sizeof(double));
    if (a > 0) v[a][a - 1] += h;
    f[a] = fit_error(F, v[a], NULL);
  }
  for (int it = 0; it < FIT_ITER; it++) {
    for (int a = 1; a <= n; a++)  // sorted, best first (insertion: stable, deterministic)
      for (int b = a; b > 0 && f[b] < f[b - 1]; b--) {
        double t = f[b];
        f[b] = f[b - 1], f[b - 1] = t;
        for (int c = 0; c < n; c++) t = v[b][c], v[b][c] = v[b - 1][c], v[b - 1][c] = t;
      }
    double cen[5] = {0}, xr[5], xe[5], xc[5];
    for (int a = 0; a < n; a++)
      for (int c = 0; c < n; c++) cen[c] += v[a][c] / n;
    for (int c = 0; c < n; c++) xr[c] = 2 * cen[c] - v[n][c];
    const double fr = fit_error(F, xr, NULL);
    if (fr < f[0]) {
      for (int c = 0; c < n; c++) xe[c] = 3 * cen[c] - 2 * v[n][c];
      const double fe = fit_error(F, xe, NULL);
      memcpy(v[n], fe < fr ? xe : xr, (size_t)n * sizeof(double));
      f[n] = fe < fr ? fe : fr;
    } else if (fr < f[n - 1]) {
      memcpy(v[n], xr, (size_t)n * sizeof(double));
      f[n] = fr;
    } else {
      for (int c = 0; c < n; c++) xc[c] = 0.5 * (cen[c] + v[n][c]);
      const double fc = fit_error(F, xc, NULL);
      if (fc < f[n]) {
        memcpy(v[n], xc, (size_t)n * sizeof(double));
        f[n] = fc;
      } else {
        for (int a = 1; a <= n; a++) {
          for (int c = 0; c < n; c++) v[a][c] = 0.5 * (v[0][c] + v[a][c]);
          f[a] = fit_error(F, v[a], NULL);
        }
      }
    }
  }
  int best = 0;
  for (int a = 1; a <= n; a++)
    if (f[a] < f[best]) best = a;
  memcpy(x, v[best], (size_t)n * sizeof(double));
  return f[best];
}

// the 3-D model's moment arms of muscle i about joint j3 on the report's finer grid over the
// planar model's joint j (F->qf, F->rt)
static void fine_target(fit_problem* F, int i, int j, int j3) {
  const limb_model* mp = F->mp;
  for (int e = 0; e < FIT_FINE; e++) F->qf[e] = mp->joint_lo[j] + (mp->joint_hi[j] - mp->joint_lo[j]) * e / (FIT_FINE - 1);
  moment_arms(F->m3, F->k3, F->p3, F->q, i, j3, F->qf, FIT_FINE, F->rt);
}

// the planar model's largest difference from fine_target's, as it stands
static double fine_error(fit_problem* F, int i, int j) {
  moment_arms(F->mp, F->k, F->p, F->q, i, j, F->qf, FIT_FINE, F->rf);
  return max_diff(F->rf, F->rt, FIT_FINE);
}

// the circle's side and body, if the fit has a circle
static void put_side(fit_problem* F, int dir, int body) {
  if (F->wrap < 0) return;
  F->mp->wrap_dir[F->wrap] = dir;
  F->mp->wrap_body[F->wrap] = body;
}

// Nelder-Mead from x, then restarts from its best with half the steps each while they gain
// (a simplex collapsed early rarely sits at the minimum)
static double nelder_mead_restarts(fit_problem* F, double* x, int n) {
  double fv = nelder_mead(F, x, n, 2e-3);
  for (int r = 1; r <= FIT_RESTARTS; r++) {
    const double fr = nelder_mead(F, x, n, 2e-3 / (1 << r));
    if (!(fr < fv - 1e-9)) return fmin(fv, fr);
    fv = fr;
  }
  return fv;
}

// The best FIT_STARTS of a grid round a circle at (cx, cy) (centre +-2 FIT_GRID_STEP, radius
// 0.5-1.25 times x0's, either side), sorted, best first; the point as in x0. Returns how many.
static int grid_starts(fit_problem* F, const double* x0, double cx, double cy, double (*start_x)[5], int* start_dir) {
  static const double radius_factor[4] = {0.5, 0.75, 1.0, 1.25};
  double start_f[FIT_STARTS];
  int nstart = 0;
  for (int dir = -1; dir <= 1; dir += 2)
    for (int gx = -2; gx <= 2; gx++)
      for (int gy = -2; gy <= 2; gy++)
        for (int gr = 0; gr < 4; gr++) {
          double x[5] = {x0[0], x0[1], cx + gx * FIT_GRID_STEP, cy + gy * FIT_GRID_STEP, x0[4] * radius_factor[gr]};
          F->mp->wrap_dir[F->wrap] = dir;
          const double fv = fit_error(F, x, NULL);
          int at = nstart < FIT_STARTS ? nstart++ : FIT_STARTS;  // insertion into the sorted list
          for (; at > 0 && !(start_f[at - 1] <= fv); at--)
            if (at < FIT_STARTS) {
              memcpy(start_x[at], start_x[at - 1], sizeof x);
              start_f[at] = start_f[at - 1], start_dir[at] = start_dir[at - 1];
            }
          if (at < FIT_STARTS) {
            memcpy(start_x[at], x, sizeof x);
            start_f[at] = fv, start_dir[at] = dir;
          }
        }
  return nstart;
}

// is sinew body b in the subtree of body top?
static int in_subtree(const imp* s, int b, int top) {
  for (; b >= 0; b = s->sb[b].parent)
    if (b == top) return 1;
  return 0;
}

// the importer's body of the loaded model's body b (by name)
static int sbody_of_limb_body(const imp* s, const limb_model* m, int b) {
  for (int k = 0; k < s->nsb; k++)
    if (!strcmp(s->sb[k].name, m->body_name[b])) return k;
  return 0;
}

// a limb document of s in memory (malloc'd, *len bytes), or NULL
static char* limb_document(imp* s, const char* name, size_t* len) {
  char* buf = NULL;
  FILE* fp = open_memstream(&buf, len);
  if (!fp) return NULL;
  write_limb(s, fp, name);
  if (fclose(fp)) {
    free(buf);
    return NULL;
  }
  return buf;
}

static limb_model* load_document(imp* s, const char* name, const char* out_path, diag* err) {
  size_t len = 0;
  char* buf = limb_document(s, name, &len);
  if (!buf) {
    diag_set(err, out_path, 0, "out of memory");
    return NULL;
  }
  limb_model* m = limb_load_memory(buf, len, out_path, err);
  free(buf);
  return m;
}

// s is planar, s3 the same model in 3-D; both have their wraps assigned
static int planar_fit(imp* s, imp* s3, const char* name, const char* out_path) {
  // a segment that wraps an ellipsoid in 3-D wraps its circle here (which the plane's own
  // engagement test might not choose), when it has no other wrap
  for (int i = 0; i < s->nmuscle; i++)
    for (int p = 0; p + 1 < s->muscle[i].np; p++) {
      const int w = s3->muscle[i].seg_wrap[p];
      int elsewhere = 0;  // the planar paths' own choice put it on another segment
      for (int p2 = 0; p2 + 1 < s->muscle[i].np; p2++) elsewhere |= p2 != p && s->muscle[i].seg_wrap[p2] == w;
      if (w >= 0 && s->wrap[w].from_ellipsoid && s->muscle[i].seg_wrap[p] < 0 && !elsewhere) {
        s->muscle[i].seg_wrap[p] = w;
        s->muscle[i].seg_dir[p] = 1;
      }
    }
  int rc = -1;
  fit_problem* F = calloc(1, sizeof *F);
  if (!F) return diag_set(s->err, out_path, 0, "out of memory");
  diag e3, ep;
  F->m3 = load_document(s3, name, out_path, &e3);
  F->mp = load_document(s, name, out_path, &ep);
  if (!F->m3 || !F->mp) {
    const diag* e = F->m3 ? &ep : &e3;
    diag_set(s->err, e->file, e->line,
             "--planar's fit loads the models it writes, and could not: %s (the output names its fibre types "
             "../muscles/fiber_types.xml beside it: write it where that file is, as limbs/ is)",
             e->msg);
    goto done;
  }
  limb_model *mp = F->mp, *m3 = F->m3;
  F->k3 = limb_kin_new(m3);
  F->p3 = limb_path_new(m3);
  F->k = limb_kin_new(mp);
  F->p = limb_path_new(mp);
  if (!F->k3 || !F->p3 || !F->k || !F->p) {
    diag_set(s->err, out_path, 0, "out of memory");
    goto done;
  }
  for (int kb = 1; kb < s->nsb; kb++) {
    const ojoint* jo = &s->joint[s->sb[kb].joint];
    const int j = limb_joint(mp, jo->coord), j3 = limb_joint(m3, jo->coord);
    if (j < 0 || j3 < 0 || mp->njoint != m3->njoint || mp->njoint > MAX_JOINTS) continue;
    for (int e = 0; e < FIT_SAMPLES; e++) F->qj[e] = mp->joint_lo[j] + (mp->joint_hi[j] - mp->joint_lo[j]) * e / (FIT_SAMPLES - 1);
    for (int i = 0; i < s->nmuscle; i++) {
      omuscle* om = &s->muscle[i];
      int cross = -1;
      for (int p = 0; p + 1 < om->np && cross < 0; p++) {
        const int a = s->body[om->pbody[p]].sbody, b = s->body[om->pbody[p + 1]].sbody;
        if (in_subtree(s, a, kb) != in_subtree(s, b, kb)) cross = p;
      }
      if (cross < 0) continue;
      const int prox = in_subtree(s, s->body[om->pbody[cross]].sbody, kb) ? cross + 1 : cross;
      const int q = mp->point_adr[i] + prox;
      // a point another muscle's segment shares (point_twin) would move that muscle too
      int shared = 0;  // (the segments q - 1 and q, by their first points)
      for (int t = 0; t < mp->npoint; t++) {
        const int u = mp->point_twin[t];
        if (u >= 0 && (t == q - 1 || t == q || u == q - 1 || u == q)) shared = 1;
      }
      for (int a = 0; a < mp->njoint; a++) F->q[a] = mp->joint_init[a];
      moment_arms(m3, F->k3, F->p3, F->q, i, j3, F->qj, FIT_SAMPLES, F->target);
      F->muscle = i, F->joint = j, F->point = q, F->wrap = -1;
      const int ow = om->seg_wrap[cross];
      int circle = ow >= 0 && s->wrap[ow].from_ellipsoid;
      if (circle) {
        int users = 0;  // a circle fitted to one muscle moves no other's
        for (int i2 = 0; i2 < s->nmuscle; i2++)
          for (int p = 0; p + 1 < s->muscle[i2].np; p++) users += s->muscle[i2].seg_wrap[p] == ow;
        if (users == 1) F->wrap = mp->point_wrap[mp->point_adr[i] + cross];
        circle = F->wrap >= 0;
      }
      double x0[5] = {mp->point_pos[3 * q], mp->point_pos[3 * q + 1], 0, 0, 0}, before = 0.0;
      if (circle) {
        x0[2] = mp->wrap_center[3 * F->wrap], x0[3] = mp->wrap_center[3 * F->wrap + 1], x0[4] = mp->wrap_radius[F->wrap];
        mp->wrap_dir[F->wrap] = om->seg_dir[cross];
      }
      fit_error(F, x0, &before);
      if (!(before > FIT_TOL)) continue;
      if (shared) {
        note(s, "--planar: muscle '%s' about '%s' is %.2f mm from the 3-D model but its point P%d is shared: not fitted",
             om->name, jo->coord, before * 1e3, prox + 1);
        continue;
      }
      // The starts: the projection; with a circle, the best FIT_STARTS of a grid round the
      // section (centre +-2 FIT_GRID_STEP, radius 0.5-1.25 times, either side), as Nelder-Mead
      // finds the nearest minimum only. The circle stays on the surface's body unless it comes
      // no nearer than FIT_TOL there; then the body of the point on the parent's side is tried
      // too (arm26's BIClonghh, on the humerus in 3-D: 6.1 mm there, 1.7 mm on the scapula).
      double best_x[5], best_f = fit_error(F, x0, NULL);
      memcpy(best_x, x0, sizeof best_x);
      const int own_body = circle ? mp->wrap_body[F->wrap] : -1, prox_body = mp->point_body[q], n = circle ? 5 : 2;
      int best_dir = circle ? mp->wrap_dir[F->wrap] : 0, best_body = own_body;
      for (int bi = 0; bi < (circle && prox_body != own_body ? 2 : 1); bi++) {
        if (bi == 1) {
          double worst = 0.0;
          put_side(F, best_dir, best_body);
          fit_error(F, best_x, &worst);
          if (worst <= FIT_TOL) break;
        }
        double start_x[FIT_STARTS][5];
        int start_dir[FIT_STARTS], nstart = 1;
        memcpy(start_x[0], x0, sizeof x0);
        start_dir[0] = best_dir;
        const int body = bi ? prox_body : own_body;
        if (circle) {
          // the section's centre in that body's frame (frames are parallel at q = 0)
          const sbody_t *bo = &s->sb[s->wrap[ow].sbody], *bn = &s->sb[sbody_of_limb_body(s, mp, body)];
          mp->wrap_body[F->wrap] = body;
          nstart = grid_starts(F, x0, x0[2] + bo->o[0] - bn->o[0], x0[3] + bo->o[1] - bn->o[1], start_x, start_dir);
        }
        for (int st = 0; st < nstart; st++) {
          double x[5];
          memcpy(x, start_x[st], sizeof x);
          put_side(F, start_dir[st], body);
          const double fv = nelder_mead_restarts(F, x, n);
          if (fv < best_f) {
            best_f = fv;
            memcpy(best_x, x, sizeof x);
            if (circle) best_dir = start_dir[st], best_body = body;
          }
        }
      }
      put_side(F, best_dir, best_body);
      double after = 0.0;
      fit_error(F, best_x, &after);
      // the report's figures on a finer grid: the fit's, then the projection's, then the fit back
      fine_target(F, i, j, j3);
      const double fine_after = fine_error(F, i, j);
      put_side(F, om->seg_dir[cross], own_body);
      fit_error(F, x0, NULL);
      const double fine_before = fine_error(F, i, j);
      put_side(F, best_dir, best_body);
      fit_error(F, best_x, NULL);
      if (!(after < before)) {
        put_side(F, om->seg_dir[cross], own_body);
        fit_error(F, x0, NULL);
        note(s, "--planar: muscle '%s' about '%s': %.2f mm from the 3-D model; the fit found nothing closer", om->name,
             jo->coord, before * 1e3);
        continue;
      }
      // into the importer's model, which is written
      om->ppos[prox][0] = best_x[0], om->ppos[prox][1] = best_x[1];
      char what[320] = "";
      if (circle) {
        owrap* o = &s->wrap[ow];
        o->sbody = sbody_of_limb_body(s, mp, best_body);
        o->c[0] = best_x[2], o->c[1] = best_x[3], o->radius = best_x[4];
        om->seg_dir[cross] = best_dir;
        snprintf(what, sizeof what, ", circle '%s' at (%.2f, %.2f) mm in '%s', r %.2f mm, %s", o->name, o->c[0] * 1e3,
                 o->c[1] * 1e3, s->sb[o->sbody].name, o->radius * 1e3, best_dir > 0 ? "ccw" : "cw");
      }
      note(s, "--planar: muscle '%s' fitted about '%s' to the 3-D model's moment arms: P%d at (%.2f, %.2f) mm%s; "
           "within %.3f mm over the joint's range (the projection: %.3f mm)", om->name, jo->coord, prox + 1, best_x[0] * 1e3,
           best_x[1] * 1e3, what, fine_after * 1e3, fine_before * 1e3);
      if (F->nfit < FIT_MAX) {
        F->fit_muscle[F->nfit] = i, F->fit_joint[F->nfit] = j, F->fit_joint3[F->nfit] = j3;
        F->fit_within[F->nfit++] = fine_after;
      }
    }
  }
  // a later joint's fit can move a point of an earlier one's path: each fitted moment arm
  // checked again on the final model, and said if it changed
  for (int a = 0; a < mp->njoint; a++) F->q[a] = mp->joint_init[a];
  for (int f = 0; f < F->nfit; f++) {
    const int i = F->fit_muscle[f], j = F->fit_joint[f];
    fine_target(F, i, j, F->fit_joint3[f]);
    const double now = fine_error(F, i, j);
    if (!(fabs(now - F->fit_within[f]) <= 1e-9))
      note(s, "--planar: muscle '%s' about '%s': within %.3f mm of the 3-D model after the later fits", mp->muscle_name[i],
           mp->joint_name[j], now * 1e3);
  }
  rc = 0;
done:
  limb_kin_free(F->k);
  limb_path_free(F->p);
  limb_kin_free(F->k3);
  limb_path_free(F->p3);
  limb_free(F->m3);
  limb_free(F->mp);
  free(F);
  return rc;
}

// the limb's name: the output file's base name, as an identifier
static void limb_name_from(const char* out, char* name) {
  const char* base = strrchr(out, '/');
  base = base ? base + 1 : out;
  char tmp[NAME_MAX_];
  snprintf(tmp, sizeof tmp, "%s", base);
  char* dot = strrchr(tmp, '.');
  if (dot) *dot = '\0';
  size_t k = 0;
  if (!tmp[0] || isdigit((unsigned char)tmp[0])) name[k++] = '_';
  for (size_t i = 0; tmp[i] && k < NAME_MAX_ - 1; i++) name[k++] = isalnum((unsigned char)tmp[i]) ? tmp[i] : '_';
  name[k] = '\0';
}

int osim_import(const char* osim_path, const char* out_path, int flags, const char* fiber_types_csv,
                const char* report_path, const char* const* range_coord, const double* range_lo_hi, int nrange,
                diag* err) {
  imp* s = calloc(1, sizeof *s);
  omuscle* muscles = calloc(MAX_MUSCLES, sizeof *muscles);
  if (!s || !muscles) {
    free(s);
    free(muscles);
    return diag_set(err, osim_path, 0, "out of memory");
  }
  s->file = osim_path;
  s->err = err;
  s->flags = flags;
  s->muscle = muscles;
  s->range_coord = range_coord, s->range_lo_hi = range_lo_hi, s->nrange = nrange;
  int rc = -1;
  xmlDoc* doc = xml_read(osim_path, err);
  out_stage* st = NULL;
  imp* s3 = NULL;
  omuscle* muscles3 = NULL;
  if (!doc) goto done;
  if (import_doc(s, doc)) goto done;
  if (read_fibre_table(s, fiber_types_csv)) goto done;
  char name[NAME_MAX_];
  limb_name_from(out_path, name);
  if (flags & OSIM_PLANAR) {
    // the same model in 3-D, whose moment arms the planar paths are fitted to
    s3 = calloc(1, sizeof *s3);
    muscles3 = calloc(MAX_MUSCLES, sizeof *muscles3);
    if (!s3 || !muscles3) {
      diag_set(err, osim_path, 0, "out of memory");
      goto done;
    }
    s3->file = osim_path;
    s3->err = err;
    s3->flags = flags & ~OSIM_PLANAR;
    s3->muscle = muscles3;
    s3->range_coord = range_coord, s3->range_lo_hi = range_lo_hi, s3->nrange = nrange;
    if (import_doc(s3, doc) || read_fibre_table(s3, fiber_types_csv) || planar_fit(s, s3, name, out_path)) goto done;
  }
  st = out_stage_new();
  if (!st) {
    diag_set(err, out_path, 0, "out of memory");
    goto done;
  }
  FILE* fp = out_stage_file(st, out_path, err);
  if (!fp) goto done;
  write_limb(s, fp, name);
  if (report_path) {
    FILE* rp = out_stage_file(st, report_path, err);
    if (!rp) goto done;
    write_report(s, rp, out_path);
  }
  if (out_stage_commit(st, err)) goto done;
  rc = 0;
done:
  out_stage_free(st);
  if (doc) xmlFreeDoc(doc);
  free(muscles3);
  free(s3);
  free(muscles);
  free(s);
  return rc;
}
