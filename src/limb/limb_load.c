// limb_load.c - limb model files (XML, libxml2) into a compiled, immutable limb_model.
// The file is parsed into a spec (fixed-size tables, freed at the end), checked with file
// and line for every field, then compiled into one buffer that the model owns.
#include "sinew/units.h"
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "limb.h"
#include "muscle_load.h"
#include "xml_util.h"

#define MAX_BODIES 64
#define MAX_MUSCLES 128
#define MAX_POINTS 2048
#define MAX_WRAPS 64
#define MAX_SITES 256
#define MAX_CONTACTS 64
#define DEG SINEW_DEG

// one free axis of a <support>: its joint's values, in the model's units (m or rad)
typedef struct {
  double lo, hi, init, damping, stiffness, rest;
  int has_rest;
} support_axis;

typedef struct {
  char name[LIMB_NAME_MAX];
  int parent, line;
  double pos[3], mass, com[3], inertia[6];
  int shape;
  double size[3], from[3], to[3];
  // the joint that carries the body (every body but the root)
  char joint[LIMB_NAME_MAX];
  int joint_line;
  double axis[3], sign, offset, lo, hi, init, damping;
  int jtype;                    // limb_joint_type
  double stiffness, rest, force;
  int has_rest;
  double lift;                  // a support's lift: fraction of the weight the joint carries
  int has_support, support_line;  // the root: its <support> (expanded by expand_support)
  char support_axes[3];         // x, y, pitch
  support_axis support[3];      // x, y, pitch: each axis's joint, in the model's units
  double support_lift;
} body_spec;

typedef struct {
  char name[LIMB_NAME_MAX];
  int body, line;
  double pos[3], radius, stiffness, damping;
  int has_stiffness, has_damping;
} contact_spec;

typedef struct {
  char name[LIMB_NAME_MAX];
  int body, line;
  double center[3], axis[3], radius, length;  // length: INFINITY unless given
  int type;                     // limb_wrap_type
  double radii[3], xaxis[3];    // an ellipsoid's semi-axes and its frame's x axis
} wrap_spec;

typedef struct {
  char name[LIMB_NAME_MAX];
  int body, line;
  double pos[3];
} site_spec;

typedef struct {
  char name[LIMB_NAME_MAX];
  int line, has_lmt_max;
  vm_muscle_spec vm;
  int point_adr, point_num;
  double gamma_dynamic, gamma_static;
} muscle_spec;

typedef struct {
  char name[LIMB_NAME_MAX];
  int planar;
  double gravity[3];
  int nbody, nwrap, nmuscle, npoint, nsite;
  body_spec body[MAX_BODIES];
  wrap_spec wrap[MAX_WRAPS];
  site_spec site[MAX_SITES];
  muscle_spec muscle[MAX_MUSCLES];
  contact_spec contact[MAX_CONTACTS];
  int ncontact, has_ground, ground_line;
  int support_root;             // the supported root's index after expand_support (0: fixed root)
  double ground_height, ground_mu, ground_stiffness, ground_damping, ground_belt;
  int point_body[MAX_POINTS], point_wrap_surface[MAX_POINTS], point_wrap_dir[MAX_POINTS], point_line[MAX_POINTS];
  double point_pos[MAX_POINTS][3];
  fibre_table fibres;
} limb_spec;

// "x y z" into v[n]
static int read_vec(const xmlNode* node, const char* attr, int n, int required, double* v, const char* file, diag* err) {
  xmlChar* s = xmlGetProp((xmlNode*)node, (const xmlChar*)attr);
  if (!s) {
    if (required)
      return diag_set(err, file, xml_line(node), "<%s>: missing attribute '%s'", (const char*)node->name, attr);
    return 0;
  }
  const char* p = (const char*)s;
  int k = 0;
  for (; k < n; k++) {
    char* end;
    double x = strtod(p, &end);
    if (end == p || !isfinite(x)) break;
    v[k] = x;
    p = end;
  }
  while (*p && isspace((unsigned char)*p)) p++;
  int bad = k != n || *p;
  if (bad)
    diag_set(err, file, xml_line(node), "<%s>: attribute '%s' must be %d numbers, got '%s'", (const char*)node->name,
             attr, n, (const char*)s);
  xmlFree(s);
  return bad ? -1 : 1;
}

// Ranges checked at load, so that nothing reaches ODE that it would assert on (or that
// would overflow): every number finite, and
#define POS_MAX 100.0           // positions, COMs, path points, wrap centres, shape sizes [m]: within +-100
#define MASS_MIN 1e-6           // body mass [kg]: [1e-6, 1e4]
#define MASS_MAX 1e4
#define INERTIA_MIN 1e-12       // principal moments [kg m^2]: [1e-12, 1e8], obeying the triangle
#define INERTIA_MAX 1e8         //   inequality (a real body's), so positive definite
#define GRAVITY_MAX 1e3         // |gravity| [m/s^2]: at most 1e3
#define DAMPING_MAX 1e4         // joint damping [N m s/rad]: [0, 1e4]
#define RADIUS_MIN 1e-6         // wrap radius [m]: [1e-6, 100]
#define GAMMA_MAX 1000.0        // gamma_dynamic, gamma_static [pps]: [0, 1000], as the spindle's drive
#define STIFFNESS_MAX 1e6       // joint springs [N m/rad, N/m]: [0, 1e6]
#define CONTACT_RADIUS_MIN 1e-4 // contact spheres [m]: [1e-4, 1]
#define CONTACT_RADIUS_MAX 1.0
#define CONTACT_K_MIN 1.0       // contact stiffness [N/m]: [1, 1e7]
#define CONTACT_K_MAX 1e7
#define CONTACT_C_MAX 1e5       // contact damping [N s/m]: [0, 1e5]
#define BELT_MAX 20.0           // treadmill speed [m/s]: within +-20
#define PHI_MAX 179.0           // the hinge angle phi = sign q + offset over the range of q [deg]: within +-179

static const char* num(double x, char* buf) { return xml_num(x, buf, 32); }

// read_vec of 3 numbers that are a position or size in metres: each within +-POS_MAX
static int read_pos(const xmlNode* node, const char* attr, int required, double* v, const char* file, diag* err) {
  int got = read_vec(node, attr, 3, required, v, file, err);
  if (got <= 0) return got;
  for (int k = 0; k < 3; k++)
    if (!(fabs(v[k]) <= POS_MAX))
      return diag_set(err, file, xml_line(node), "<%s>: field '%s' must lie within +-%g m", (const char*)node->name,
                      attr, POS_MAX);
  return 1;
}

// eigenvalues of the symmetric matrix [[a, d, e], [d, b, f], [e, f, c]], ascending
// (the trigonometric solution of the characteristic cubic)
static void eig_sym3(double a, double b, double c, double d, double e, double f, double* w) {
  double p1 = d * d + e * e + f * f;
  double q = (a + b + c) / 3.0;
  if (p1 == 0.0) {
    w[0] = a, w[1] = b, w[2] = c;
  } else {
    double p2 = (a - q) * (a - q) + (b - q) * (b - q) + (c - q) * (c - q) + 2.0 * p1;
    double p = sqrt(p2 / 6.0);
    double B[6] = {(a - q) / p, (b - q) / p, (c - q) / p, d / p, e / p, f / p};
    double detB = B[0] * (B[1] * B[2] - B[5] * B[5]) - B[3] * (B[3] * B[2] - B[5] * B[4]) +
                  B[4] * (B[3] * B[5] - B[1] * B[4]);
    double r = fmax(-1.0, fmin(1.0, detB / 2.0));
    double phi = acos(r) / 3.0;
    w[2] = q + 2.0 * p * cos(phi);
    w[0] = q + 2.0 * p * cos(phi + 2.0943951023931954923);
    w[1] = 3.0 * q - w[0] - w[2];
  }
  for (int i = 0; i < 2; i++)  // sort
    for (int j = 0; j < 2 - i; j++)
      if (w[j] > w[j + 1]) {
        double t = w[j];
        w[j] = w[j + 1];
        w[j + 1] = t;
      }
}

static int check_inertia(const body_spec* b, const double* in, const char* file, diag* err) {
  for (int k = 0; k < 6; k++)
    if (!(fabs(in[k]) <= INERTIA_MAX))
      return diag_set(err, file, b->line, "body '%s': field 'inertia': every entry must be within +-%g kg m^2", b->name,
                      INERTIA_MAX);
  double w[3];
  eig_sym3(in[0], in[1], in[2], in[3], in[4], in[5], w);
  char x[32], y[32], z[32];
  snprintf(x, sizeof x, "%.6g", w[0]);
  snprintf(y, sizeof y, "%.6g", w[1]);
  snprintf(z, sizeof z, "%.6g", w[2]);
  if (!(w[0] >= INERTIA_MIN))
    return diag_set(err, file, b->line,
                    "body '%s': field 'inertia' must be positive definite with principal moments of at least %g kg m^2; "
                    "they are %s, %s, %s",
                    b->name, INERTIA_MIN, x, y, z);
  // a real body's principal moments obey the triangle inequality: I1 + I2 >= I3
  if (!(w[0] + w[1] >= w[2] * (1.0 - 1e-9)))
    return diag_set(err, file, b->line,
                    "body '%s': field 'inertia' is not a real body's: its principal moments %s, %s, %s break the triangle "
                    "inequality (the two smaller must add up to at least the largest)",
                    b->name, x, y, z);
  return 0;
}

static int find_body(const limb_spec* s, const char* name) {
  for (int b = 0; b < s->nbody; b++)
    if (!strcmp(s->body[b].name, name)) return b;
  return -1;
}

static int read_geom(const xmlNode* g, const char* file, body_spec* b, diag* err) {
  static const char* const allowed[] = {"type", "radius", "from", "to", "size", "pos", NULL};
  if (xml_check_attrs(g, allowed, file, err)) return -1;
  char type[16];
  if (xml_string(g, "type", 1, type, sizeof type, file, err) < 0) return -1;
  if (!strcmp(type, "capsule")) {
    b->shape = LIMB_SHAPE_CAPSULE;
    if (xml_double(g, "radius", 1, &b->size[0], file, err) < 0 || read_pos(g, "from", 1, b->from, file, err) < 0 ||
        read_pos(g, "to", 1, b->to, file, err) < 0)
      return -1;
  } else if (!strcmp(type, "box")) {
    b->shape = LIMB_SHAPE_BOX;
    if (read_pos(g, "size", 1, b->size, file, err) < 0 || read_pos(g, "pos", 0, b->from, file, err) < 0) return -1;
  } else if (!strcmp(type, "sphere")) {
    b->shape = LIMB_SHAPE_SPHERE;
    if (xml_double(g, "radius", 1, &b->size[0], file, err) < 0 || read_pos(g, "pos", 0, b->from, file, err) < 0)
      return -1;
  } else {
    return diag_set(err, file, xml_line(g), "<geom>: type must be capsule, box or sphere, got '%s'", type);
  }
  if (!(b->size[0] > 0 && b->size[0] <= POS_MAX) || (b->shape == LIMB_SHAPE_BOX && !(b->size[1] > 0 && b->size[2] > 0)))
    return diag_set(err, file, xml_line(g), "<geom>: field '%s' must be positive and at most %g m",
                    b->shape == LIMB_SHAPE_BOX ? "size" : "radius", POS_MAX);
  return 0;
}

// a range-checked optional number: 0 (absent or fine), -1 with err naming the field
static int read_in(const xmlNode* e, const char* attr, double* v, double lo, double hi, const char* what,
                   const char* unit, const char* file, diag* err) {
  int got = xml_double(e, attr, 0, v, file, err);
  if (got < 0) return -1;
  if (got > 0 && !(*v >= lo && *v <= hi)) {
    char x[32];
    return diag_set(err, file, xml_line(e), "%s: field '%s' must be in [%g, %g] %s, got %s", what, attr, lo, hi, unit,
                    num(*v, x));
  }
  return 0;
}

static int read_joint(const xmlNode* j, const char* file, const limb_spec* s, body_spec* b, diag* err) {
  static const char* const allowed[] = {"name", "type", "axis", "range", "init", "damping", "sign", "offset",
                                        "stiffness", "rest", NULL};
  if (xml_check_attrs(j, allowed, file, err)) return -1;
  if (b->joint[0]) return diag_set(err, file, xml_line(j), "body '%s' has more than one <joint>", b->name);
  if (xml_name(j, "name", 1, b->joint, LIMB_NAME_MAX, file, err) < 0) return -1;
  for (int k = 0; k < s->nbody; k++)
    if (&s->body[k] != b && !strcmp(s->body[k].joint, b->joint))
      return diag_set(err, file, xml_line(j), "joint '%s' is defined twice", b->joint);
  char type[16] = "hinge";
  if (xml_string(j, "type", 0, type, sizeof type, file, err) < 0) return -1;
  if (strcmp(type, "hinge") && strcmp(type, "slide"))
    return diag_set(err, file, xml_line(j), "joint '%s': type must be hinge or slide, got '%s'", b->joint, type);
  const int slide = !strcmp(type, "slide");
  // a slide's q is metres along its axis; a hinge's is degrees in the file
  const double unit = slide ? 1.0 : DEG;
  const char* uname = slide ? "m" : "deg";
  b->jtype = slide ? LIMB_SLIDE : LIMB_HINGE;
  b->joint_line = xml_line(j);
  b->sign = 1.0;
  if (read_vec(j, "axis", 3, 1, b->axis, file, err) < 0) return -1;
  double n = sqrt(b->axis[0] * b->axis[0] + b->axis[1] * b->axis[1] + b->axis[2] * b->axis[2]);
  if (!(n > 1e-9 && isfinite(n)))
    return diag_set(err, file, xml_line(j), "joint '%s': field 'axis' must be nonzero and finite in length", b->joint);
  for (int k = 0; k < 3; k++) b->axis[k] /= n;
  double range[2] = {0, 0};
  if (read_vec(j, "range", 2, 1, range, file, err) < 0) return -1;
  if (!(range[0] < range[1]))
    return diag_set(err, file, xml_line(j), "joint '%s': field 'range': lower limit %g %s is not below upper limit %g %s",
                    b->joint, range[0], uname, range[1], uname);
  if (!slide && (range[0] < -179.0 || range[1] > 179.0))
    return diag_set(err, file, xml_line(j), "joint '%s': field 'range' must lie within (-179, 179) deg", b->joint);
  if (slide && (range[0] < -POS_MAX || range[1] > POS_MAX))
    return diag_set(err, file, xml_line(j), "joint '%s': field 'range' must lie within +-%g m", b->joint, POS_MAX);
  b->lo = range[0] * unit;
  b->hi = range[1] * unit;
  double init = 0.5 * (range[0] + range[1]);
  if (range[0] <= 0.0 && range[1] >= 0.0) init = 0.0;
  if (xml_double(j, "init", 0, &init, file, err) < 0) return -1;
  if (!(init >= range[0] && init <= range[1]))
    return diag_set(err, file, xml_line(j), "joint '%s': field 'init' %g %s is outside the range", b->joint, init, uname);
  b->init = init * unit;
  if (xml_double(j, "damping", 0, &b->damping, file, err) < 0) return -1;
  if (!(b->damping >= 0 && b->damping <= DAMPING_MAX))
    return diag_set(err, file, xml_line(j), "joint '%s': field 'damping' must be in [0, %g] %s", b->joint, DAMPING_MAX,
                    slide ? "N s/m" : "N m s/rad");
  char what[LIMB_NAME_MAX + 16];
  snprintf(what, sizeof what, "joint '%s'", b->joint);
  if (read_in(j, "stiffness", &b->stiffness, 0.0, STIFFNESS_MAX, what, slide ? "N/m" : "N m/rad", file, err)) return -1;
  double rest = init;
  int got = xml_double(j, "rest", 0, &rest, file, err);
  if (got < 0) return -1;
  if (!(fabs(rest) <= (slide ? POS_MAX : 360.0)))
    return diag_set(err, file, xml_line(j), "joint '%s': field 'rest' must be within +-%g %s", b->joint,
                    slide ? POS_MAX : 360.0, uname);
  b->rest = rest * unit;
  b->has_rest = got > 0;
  if (xml_double(j, "sign", 0, &b->sign, file, err) < 0) return -1;
  if (b->sign != 1.0 && b->sign != -1.0) return diag_set(err, file, xml_line(j), "joint '%s': field 'sign' must be 1 or -1", b->joint);
  double off = 0;
  if (xml_double(j, "offset", 0, &off, file, err) < 0) return -1;
  if (slide && off != 0.0)
    return diag_set(err, file, xml_line(j), "joint '%s': field 'offset' is for hinges (a slide's q is its displacement)",
                    b->joint);
  // ODE's hinge angle (and its stops) is phi = sign q + offset, and lives in (-180, 180]: the
  // whole phi range must stay inside, as q's must, or the joint passes through its stops
  double phi_a = b->sign * range[0] + off, phi_b = b->sign * range[1] + off;
  if (!slide && !(fabs(phi_a) <= PHI_MAX && fabs(phi_b) <= PHI_MAX)) {
    char x[32], y[32];
    return diag_set(err, file, xml_line(j),
                    "joint '%s': field 'offset': the hinge angle sign*q + offset spans [%s, %s] deg over the range; it "
                    "must lie within +-%g deg",
                    b->joint, num(fmin(phi_a, phi_b), x), num(fmax(phi_a, phi_b), y), PHI_MAX);
  }
  b->offset = off * DEG;
  return 0;
}

// <support axes="x y [pitch]" .../> on the root body: the pelvis (or an arm's base) on a sled,
// free along the axes named, each a joint "<root>_<axis>" with its range, initial value,
// spring (stiffness about rest) and damper; lift is the fraction of the supported weight
// (the root and everything below it, with the carriages) that the vertical slide carries as a
// constant force, the share of the body the limb does not bear. Read into the root's spec;
// expand_support turns it into bodies and joints.
static int read_support(const xmlNode* e, const char* file, body_spec* b, int parent, diag* err) {
  static const char* const allowed[] = {
      "axes",        "lift",         "x_range",         "x_init",      "x_stiffness", "x_damping",
      "x_rest",      "y_range",     "y_init",       "y_stiffness",     "y_damping",   "y_rest",      "pitch_range",
      "pitch_init",  "pitch_stiffness", "pitch_damping", "pitch_rest", NULL};
  const int line = xml_line(e);
  if (parent >= 0)
    return diag_set(err, file, line, "body '%s': a <support> goes on the root body (it frees the root from the world)",
                    b->name);
  if (b->has_support) return diag_set(err, file, line, "body '%s' has more than one <support>", b->name);
  if (xml_check_attrs(e, allowed, file, err)) return -1;
  b->has_support = 1;
  b->support_line = line;
  char axes[64] = "x y";
  if (xml_string(e, "axes", 0, axes, sizeof axes, file, err) < 0) return -1;
  static const char* const names[3] = {"x", "y", "pitch"};
  char* save = NULL;
  for (char* tok = strtok_r(axes, " ,", &save); tok; tok = strtok_r(NULL, " ,", &save)) {
    int k = !strcmp(tok, "x") ? 0 : !strcmp(tok, "y") ? 1 : !strcmp(tok, "pitch") ? 2 : -1;
    if (k < 0) return diag_set(err, file, line, "<support>: field 'axes': unknown axis '%s' (x, y, pitch)", tok);
    if (b->support_axes[k]) return diag_set(err, file, line, "<support>: field 'axes': '%s' is named twice", tok);
    b->support_axes[k] = 1;
  }
  if (!b->support_axes[0] && !b->support_axes[1] && !b->support_axes[2])
    return diag_set(err, file, line, "<support>: field 'axes' names no axis (x, y, pitch)");
  if (read_in(e, "lift", &b->support_lift, 0.0, 1.0, "<support>", "(a fraction of the supported weight)", file, err))
    return -1;
  for (int k = 0; k < 3; k++) {
    support_axis* sp = &b->support[k];
    const int slide = k < 2;
    const double unit = slide ? 1.0 : DEG, lim = slide ? POS_MAX : 179.0;
    char attr[32];
    double range[2] = {slide ? -0.5 : -45.0, slide ? 0.5 : 45.0};
    snprintf(attr, sizeof attr, "%s_range", names[k]);
    if (read_vec(e, attr, 2, 0, range, file, err) < 0) return -1;
    if (!(range[0] < range[1] && range[0] >= -lim && range[1] <= lim))
      return diag_set(err, file, line, "<support>: field '%s' must be two increasing values within +-%g %s", attr, lim,
                      slide ? "m" : "deg");
    double init = range[0] <= 0.0 && range[1] >= 0.0 ? 0.0 : 0.5 * (range[0] + range[1]);
    snprintf(attr, sizeof attr, "%s_init", names[k]);
    if (xml_double(e, attr, 0, &init, file, err) < 0) return -1;
    if (!(init >= range[0] && init <= range[1]))
      return diag_set(err, file, line, "<support>: field '%s' is outside %s_range", attr, names[k]);
    double damping = 0, stiffness = 0, rest = init;
    snprintf(attr, sizeof attr, "%s_damping", names[k]);
    if (read_in(e, attr, &damping, 0.0, DAMPING_MAX, "<support>", slide ? "N s/m" : "N m s/rad", file, err)) return -1;
    snprintf(attr, sizeof attr, "%s_stiffness", names[k]);
    if (read_in(e, attr, &stiffness, 0.0, STIFFNESS_MAX, "<support>", slide ? "N/m" : "N m/rad", file, err)) return -1;
    snprintf(attr, sizeof attr, "%s_rest", names[k]);
    int got = xml_double(e, attr, 0, &rest, file, err);
    if (got < 0) return -1;
    if (!(fabs(rest) <= lim)) return diag_set(err, file, line, "<support>: field '%s' must be within +-%g", attr, lim);
    if (!b->support_axes[k] && (got > 0 || xmlHasProp((xmlNode*)e, (const xmlChar*)attr)))
      return diag_set(err, file, line, "<support>: field '%s' is for an axis that 'axes' does not free", attr);
    *sp = (support_axis){range[0] * unit, range[1] * unit, init * unit, damping, stiffness, rest * unit, got > 0};
  }
  return 0;
}

// <contact name body pos radius [stiffness damping]/>: a sphere on a body that meets the ground
static int read_contact(const xmlNode* e, const char* file, limb_spec* s, diag* err) {
  static const char* const allowed[] = {"name", "body", "pos", "radius", "stiffness", "damping", NULL};
  if (xml_check_attrs(e, allowed, file, err)) return -1;
  if (s->ncontact == MAX_CONTACTS) return diag_set(err, file, xml_line(e), "more than %d contacts", MAX_CONTACTS);
  contact_spec* c = &s->contact[s->ncontact];
  memset(c, 0, sizeof *c);
  c->line = xml_line(e);
  if (xml_name(e, "name", 1, c->name, LIMB_NAME_MAX, file, err) < 0) return -1;
  for (int k = 0; k < s->ncontact; k++)
    if (!strcmp(s->contact[k].name, c->name))
      return diag_set(err, file, c->line, "contact '%s' is defined twice (first on line %d)", c->name, s->contact[k].line);
  char bname[LIMB_NAME_MAX];
  if (xml_string(e, "body", 1, bname, sizeof bname, file, err) < 0) return -1;
  c->body = find_body(s, bname);
  if (c->body < 0) return diag_set(err, file, c->line, "contact '%s': field 'body': unknown body '%s'", c->name, bname);
  if (c->body > 0 && c->body < s->support_root)
    return diag_set(err, file, c->line, "contact '%s': the body '%s' is a support's massless carriage", c->name, bname);
  if (c->body == 0)
    return diag_set(err, file, c->line,
                    "contact '%s': the body '%s' is fixed (the root, without a <support>): a contact needs a moving body",
                    c->name, bname);
  if (read_pos(e, "pos", 1, c->pos, file, err) < 0) return -1;
  char what[LIMB_NAME_MAX + 16];
  snprintf(what, sizeof what, "contact '%s'", c->name);
  if (xml_double(e, "radius", 1, &c->radius, file, err) < 0) return -1;
  if (!(c->radius >= CONTACT_RADIUS_MIN && c->radius <= CONTACT_RADIUS_MAX)) {
    char x[32];
    return diag_set(err, file, c->line, "%s: field 'radius' must be in [%g, %g] m, got %s m", what, CONTACT_RADIUS_MIN,
                    CONTACT_RADIUS_MAX, num(c->radius, x));
  }
  c->has_stiffness = xmlHasProp((xmlNode*)e, (const xmlChar*)"stiffness") != NULL;
  c->has_damping = xmlHasProp((xmlNode*)e, (const xmlChar*)"damping") != NULL;
  if (read_in(e, "stiffness", &c->stiffness, CONTACT_K_MIN, CONTACT_K_MAX, what, "N/m", file, err) ||
      read_in(e, "damping", &c->damping, 0.0, CONTACT_C_MAX, what, "N s/m", file, err))
    return -1;
  s->ncontact++;
  return 0;
}

// <ground height mu stiffness damping belt/>: one static plane normal to gravity
static int read_ground(const xmlNode* e, const char* file, limb_spec* s, diag* err) {
  static const char* const allowed[] = {"height", "mu", "stiffness", "damping", "belt", NULL};
  if (xml_check_attrs(e, allowed, file, err)) return -1;
  if (s->has_ground)
    return diag_set(err, file, xml_line(e), "a limb has one <ground> (the first is on line %d)", s->ground_line);
  s->has_ground = 1;
  s->ground_line = xml_line(e);
  // defaults a user need not tune for a cat (limbs.md F.1, F.2): mu 0.8 (MuJoCo cat models;
  // cats need at most 0.27), and per sphere 2.5 kN/m, 15 N s/m, which sink a pad about 3 mm
  // under half the hindlimb's peak load (7.5 N on each of two spheres)
  s->ground_mu = 0.8;
  s->ground_stiffness = 2500.0;
  s->ground_damping = 15.0;
  if (read_in(e, "height", &s->ground_height, -POS_MAX, POS_MAX, "<ground>", "m", file, err) ||
      read_in(e, "mu", &s->ground_mu, 0.0, 10.0, "<ground>", "", file, err) ||
      read_in(e, "stiffness", &s->ground_stiffness, CONTACT_K_MIN, CONTACT_K_MAX, "<ground>", "N/m", file, err) ||
      read_in(e, "damping", &s->ground_damping, 0.0, CONTACT_C_MAX, "<ground>", "N s/m", file, err) ||
      read_in(e, "belt", &s->ground_belt, -BELT_MAX, BELT_MAX, "<ground>", "m/s", file, err))
    return -1;
  return 0;
}

static int read_wrap_surface(const xmlNode* w, const char* file, limb_spec* s, int body, diag* err) {
  static const char* const allowed[] = {"name", "type", "center", "axis", "radius", "length", "radii", "xaxis", NULL};
  if (xml_check_attrs(w, allowed, file, err)) return -1;
  if (s->nwrap == MAX_WRAPS) return diag_set(err, file, xml_line(w), "more than %d wrap surfaces", MAX_WRAPS);
  wrap_spec* ws = &s->wrap[s->nwrap];
  memset(ws, 0, sizeof *ws);
  ws->body = body;
  ws->line = xml_line(w);
  if (xml_name(w, "name", 1, ws->name, LIMB_NAME_MAX, file, err) < 0) return -1;
  for (int k = 0; k < s->nwrap; k++)
    if (!strcmp(s->wrap[k].name, ws->name)) return diag_set(err, file, ws->line, "wrap '%s' is defined twice", ws->name);
  char type[16];
  if (xml_string(w, "type", 1, type, sizeof type, file, err) < 0) return -1;
  ws->axis[2] = 1.0;
  ws->length = INFINITY;
  if (!strcmp(type, "circle")) {
    // a circle in the plane of a planar model: a cylinder about z
    if (read_pos(w, "center", 1, ws->center, file, err) < 0) return -1;
  } else if (!strcmp(type, "cylinder")) {
    if (read_pos(w, "center", 1, ws->center, file, err) < 0 || read_vec(w, "axis", 3, 1, ws->axis, file, err) < 0)
      return -1;
  } else if (!strcmp(type, "ellipsoid")) {
    // semi-axes radii along its frame's x (xaxis), y and z (axis)
    ws->type = LIMB_WRAP_ELLIPSOID;
    if (read_pos(w, "center", 1, ws->center, file, err) < 0 || read_vec(w, "axis", 3, 1, ws->axis, file, err) < 0 ||
        read_vec(w, "xaxis", 3, 1, ws->xaxis, file, err) < 0 || read_vec(w, "radii", 3, 1, ws->radii, file, err) < 0)
      return -1;
    for (int k = 0; k < 3; k++)
      if (!(ws->radii[k] >= RADIUS_MIN && ws->radii[k] <= POS_MAX))
        return diag_set(err, file, ws->line, "wrap '%s': field 'radii' must be in [%g, %g] m", ws->name, RADIUS_MIN, POS_MAX);
    double n = sqrt(ws->axis[0] * ws->axis[0] + ws->axis[1] * ws->axis[1] + ws->axis[2] * ws->axis[2]);
    double xn = sqrt(ws->xaxis[0] * ws->xaxis[0] + ws->xaxis[1] * ws->xaxis[1] + ws->xaxis[2] * ws->xaxis[2]);
    double d = (ws->axis[0] * ws->xaxis[0] + ws->axis[1] * ws->xaxis[1] + ws->axis[2] * ws->xaxis[2]) / (n * xn);
    if (!(n > 1e-9 && xn > 1e-9 && fabs(d) < 1e-6))
      return diag_set(err, file, ws->line, "wrap '%s': fields 'axis' and 'xaxis' must be nonzero and perpendicular", ws->name);
    for (int k = 0; k < 3; k++) ws->xaxis[k] /= xn;
    ws->radius = fmax(ws->radii[0], fmax(ws->radii[1], ws->radii[2]));
  } else {
    return diag_set(err, file, ws->line, "wrap '%s': type must be circle, cylinder or ellipsoid, got '%s'", ws->name, type);
  }
  double n = sqrt(ws->axis[0] * ws->axis[0] + ws->axis[1] * ws->axis[1] + ws->axis[2] * ws->axis[2]);
  if (!(n > 1e-9 && isfinite(n)))
    return diag_set(err, file, ws->line, "wrap '%s': field 'axis' must be nonzero and finite in length", ws->name);
  for (int k = 0; k < 3; k++) ws->axis[k] /= n;
  if (ws->type == LIMB_WRAP_ELLIPSOID) {
    s->nwrap++;
    return 0;
  }
  if (xml_double(w, "radius", 1, &ws->radius, file, err) < 0) return -1;
  if (!(ws->radius >= RADIUS_MIN && ws->radius <= POS_MAX))
    return diag_set(err, file, ws->line, "wrap '%s': field 'radius' must be in [%g, %g] m", ws->name, RADIUS_MIN, POS_MAX);
  // a finite cylinder (OpenSim's WrapCylinder length); a circle has no length
  int has_len = xml_double(w, "length", 0, &ws->length, file, err);
  if (has_len < 0) return -1;
  if (has_len && strcmp(type, "cylinder"))
    return diag_set(err, file, ws->line, "wrap '%s': field 'length' is for cylinders", ws->name);
  if (has_len && !(ws->length >= RADIUS_MIN && ws->length <= POS_MAX))
    return diag_set(err, file, ws->line, "wrap '%s': field 'length' must be in [%g, %g] m", ws->name, RADIUS_MIN, POS_MAX);
  s->nwrap++;
  return 0;
}

// <site name="..." pos="x y z"/>: a named point fixed on its body (the hand, the paw)
static int read_site(const xmlNode* e, const char* file, limb_spec* s, int body, diag* err) {
  static const char* const allowed[] = {"name", "pos", NULL};
  if (xml_check_attrs(e, allowed, file, err)) return -1;
  if (s->nsite == MAX_SITES) return diag_set(err, file, xml_line(e), "more than %d sites", MAX_SITES);
  for (const xmlNode* c = e->children; c; c = c->next)
    if (c->type == XML_ELEMENT_NODE)
      return diag_set(err, file, xml_line(c), "<site> takes no elements, got <%s>", (const char*)c->name);
  site_spec* st = &s->site[s->nsite];
  memset(st, 0, sizeof *st);
  st->body = body;
  st->line = xml_line(e);
  if (xml_name(e, "name", 1, st->name, LIMB_NAME_MAX, file, err) < 0) return -1;
  for (int k = 0; k < s->nsite; k++)
    if (!strcmp(s->site[k].name, st->name))
      return diag_set(err, file, st->line, "site '%s' is defined twice (first on line %d)", st->name, s->site[k].line);
  if (read_pos(e, "pos", 1, st->pos, file, err) < 0) return -1;
  s->nsite++;
  return 0;
}

static int read_body(const xmlNode* node, const char* file, limb_spec* s, int parent, diag* err) {
  static const char* const allowed[] = {"name", "pos", "mass", "com", "inertia", NULL};
  if (xml_check_attrs(node, allowed, file, err)) return -1;
  if (s->nbody == MAX_BODIES) return diag_set(err, file, xml_line(node), "more than %d bodies", MAX_BODIES);
  int me = s->nbody;
  body_spec* b = &s->body[me];
  memset(b, 0, sizeof *b);
  b->parent = parent;
  b->line = xml_line(node);
  if (xml_name(node, "name", 1, b->name, LIMB_NAME_MAX, file, err) < 0) return -1;
  if (find_body(s, b->name) >= 0) return diag_set(err, file, b->line, "body '%s' is defined twice", b->name);
  s->nbody++;
  if (read_pos(node, "pos", 0, b->pos, file, err) < 0) return -1;
  int supported = 0;  // a root on a <support> moves, and so has a mass
  for (const xmlNode* c = node->children; c; c = c->next)
    if (c->type == XML_ELEMENT_NODE && xml_is(c, "support")) supported = 1;
  if (parent >= 0 || supported) {
    if (xml_double(node, "mass", 1, &b->mass, file, err) < 0) return -1;
    char x[32];
    if (!(b->mass > 0))
      return diag_set(err, file, b->line, "body '%s': field 'mass' must be positive, got %s kg", b->name, num(b->mass, x));
    if (!(b->mass >= MASS_MIN && b->mass <= MASS_MAX))
      return diag_set(err, file, b->line, "body '%s': field 'mass' must be in [%g, %g] kg, got %s kg", b->name, MASS_MIN,
                      MASS_MAX, num(b->mass, x));
    if (read_pos(node, "com", 1, b->com, file, err) < 0) return -1;
    double in[6] = {0};
    int got = read_vec(node, "inertia", 6, 0, in, file, err);
    if (got == 0) {
      diag tmp;
      if (read_vec(node, "inertia", 3, 1, in, file, &tmp) < 0)
        return diag_set(err, file, b->line, "body '%s': field 'inertia' must be 3 (xx yy zz) or 6 numbers", b->name);
    } else if (got < 0) {
      diag tmp;
      if (read_vec(node, "inertia", 3, 1, in, file, &tmp) < 0) return -1;
      in[3] = in[4] = in[5] = 0;
    }
    if (check_inertia(b, in, file, err)) return -1;
    memcpy(b->inertia, in, sizeof in);
  } else if (xmlHasProp((xmlNode*)node, (const xmlChar*)"mass")) {
    return diag_set(err, file, b->line, "body '%s' is the fixed root: it takes no mass (unless on a <support>)", b->name);
  }
  for (const xmlNode* c = node->children; c; c = c->next) {
    if (c->type != XML_ELEMENT_NODE) continue;
    if (xml_is(c, "joint")) {
      if (parent < 0)
        return diag_set(err, file, xml_line(c), "the root body '%s' is fixed: it takes no <joint> (a <support> frees it)",
                        b->name);
      if (read_joint(c, file, s, b, err)) return -1;
    } else if (xml_is(c, "geom")) {
      if (read_geom(c, file, b, err)) return -1;
    } else if (xml_is(c, "wrap")) {
      if (read_wrap_surface(c, file, s, me, err)) return -1;
    } else if (xml_is(c, "site")) {
      if (read_site(c, file, s, me, err)) return -1;
    } else if (xml_is(c, "support")) {
      if (read_support(c, file, &s->body[me], parent, err)) return -1;
    } else if (xml_is(c, "body")) {
      if (read_body(c, file, s, me, err)) return -1;
      b = &s->body[me];
    } else {
      return diag_set(err, file, xml_line(c), "body '%s': unknown element <%s>", b->name, (const char*)c->name);
    }
  }
  if (parent >= 0 && !s->body[me].joint[0])
    return diag_set(err, file, s->body[me].line, "body '%s' needs a <joint> (hinge to its parent)", s->body[me].name);
  return 0;
}

static int read_path(const xmlNode* path, const char* file, limb_spec* s, muscle_spec* ms, diag* err) {
  ms->point_adr = s->npoint;
  int pending_wrap = -1, pending_dir = 0, pending_line = 0;
  for (const xmlNode* c = path->children; c; c = c->next) {
    if (c->type != XML_ELEMENT_NODE) continue;
    if (xml_is(c, "point")) {
      static const char* const allowed[] = {"body", "pos", NULL};
      if (xml_check_attrs(c, allowed, file, err)) return -1;
      if (s->npoint == MAX_POINTS) return diag_set(err, file, xml_line(c), "more than %d path points", MAX_POINTS);
      char bname[LIMB_NAME_MAX];
      if (xml_string(c, "body", 1, bname, sizeof bname, file, err) < 0) return -1;
      int b = find_body(s, bname);
      if (b < 0)
        return diag_set(err, file, xml_line(c), "muscle '%s': <point> field 'body': no body named '%s'", ms->name, bname);
      int k = s->npoint;
      if (read_pos(c, "pos", 1, s->point_pos[k], file, err) < 0) return -1;
      s->point_body[k] = b;
      s->point_line[k] = xml_line(c);
      s->point_wrap_surface[k] = -1;
      if (pending_wrap >= 0) {
        if (k == ms->point_adr) return diag_set(err, file, pending_line, "muscle '%s': a <wrap> must stand between two points", ms->name);
        s->point_wrap_surface[k - 1] = pending_wrap;
        s->point_wrap_dir[k - 1] = pending_dir;
        pending_wrap = -1;
      }
      s->npoint++;
    } else if (xml_is(c, "wrap")) {
      static const char* const allowed[] = {"surface", "dir", NULL};
      if (xml_check_attrs(c, allowed, file, err)) return -1;
      char wname[LIMB_NAME_MAX], dir[8];
      if (xml_string(c, "surface", 1, wname, sizeof wname, file, err) < 0 || xml_string(c, "dir", 1, dir, sizeof dir, file, err) < 0)
        return -1;
      pending_wrap = -1;
      for (int k = 0; k < s->nwrap; k++)
        if (!strcmp(s->wrap[k].name, wname)) pending_wrap = k;
      if (pending_wrap < 0) return diag_set(err, file, xml_line(c), "muscle '%s': <wrap> field 'surface': no wrap named '%s'", ms->name, wname);
      if (s->wrap[pending_wrap].type == LIMB_WRAP_ELLIPSOID) {
        // an ellipsoid's side: a half of its frame (OpenSim's quadrant), or all
        static const char* const sides[] = {"-z", "-y", "-x", "all", "+x", "+y", "+z"};
        pending_dir = 99;
        for (int k = 0; k < 7; k++)
          if (!strcmp(dir, sides[k])) pending_dir = k - 3;
        if (pending_dir == 99)
          return diag_set(err, file, xml_line(c), "muscle '%s': <wrap> field 'dir' of an ellipsoid must be all, +x, -x, +y, -y, +z or -z, got '%s'", ms->name, dir);
      } else if (!strcmp(dir, "ccw")) pending_dir = 1;
      else if (!strcmp(dir, "cw")) pending_dir = -1;
      else return diag_set(err, file, xml_line(c), "muscle '%s': <wrap> field 'dir' must be ccw or cw, got '%s'", ms->name, dir);
      pending_line = xml_line(c);
    } else {
      return diag_set(err, file, xml_line(c), "muscle '%s': unknown element <%s> in <path>", ms->name, (const char*)c->name);
    }
  }
  if (pending_wrap >= 0) return diag_set(err, file, pending_line, "muscle '%s': a <wrap> must stand between two points", ms->name);
  ms->point_num = s->npoint - ms->point_adr;
  if (ms->point_num < 2) return diag_set(err, file, xml_line(path), "muscle '%s': a path needs at least two points", ms->name);
  return 0;
}

static int read_muscle(const xmlNode* node, const char* file, limb_spec* s, diag* err) {
  if (s->nmuscle == MAX_MUSCLES) return diag_set(err, file, xml_line(node), "more than %d muscles", MAX_MUSCLES);
  muscle_spec* ms = &s->muscle[s->nmuscle];
  memset(ms, 0, sizeof *ms);
  ms->line = xml_line(node);
  // the muscle's own attributes, as in a muscle file, or a reference to one
  xmlChar* ref = xmlGetProp((xmlNode*)node, (const xmlChar*)"file");
  char name[MUSCLE_NAME_MAX];
  static const char* const extra[] = {"file", "gamma_dynamic", "gamma_static", NULL};
  if (ref) {
    char mpath[SINEW_PATH_MAX];
    int too_long = path_beside(file, (const char*)ref, mpath, sizeof mpath);
    xmlFree(ref);
    if (too_long)
      return diag_set(err, file, ms->line, "<muscle>: field 'file': the path is longer than %d characters", SINEW_PATH_MAX - 1);
    static const char* const allowed[] = {"name", "file", "gamma_dynamic", "gamma_static", NULL};
    if (xml_check_attrs(node, allowed, file, err)) return -1;
    if (xml_name(node, "name", 1, ms->name, LIMB_NAME_MAX, file, err) < 0) return -1;
    fibre_table own;
    if (muscle_file_load(mpath, &own, &ms->vm, name, err)) return -1;
    // the fibre types of the muscle file, matched by name in the limb's table
    for (int g = 0; g < ms->vm.ngroup; g++) {
      int t = fibre_table_find(&s->fibres, own.type[ms->vm.group[g].type].name);
      if (t < 0)
        return diag_set(err, file, ms->line, "muscle '%s': fibre type '%s' of %s is not in %s", ms->name,
                        own.type[ms->vm.group[g].type].name, mpath, s->fibres.file);
      ms->vm.group[g].type = t;
    }
    ms->has_lmt_max = 1;
  } else {
    // lmt_max may be left out here: it is then the longest path over the joint ranges
    static const char* const children[] = {"path", NULL};
    const muscle_xml_extras extras = {extra, children, 1};
    if (muscle_spec_from_xml(node, file, &s->fibres, &extras, &ms->vm, name, err)) return -1;
    ms->has_lmt_max = xmlHasProp((xmlNode*)node, (const xmlChar*)"lmt_max") != NULL;
    snprintf(ms->name, sizeof ms->name, "%s", name);
  }
  for (int k = 0; k < s->nmuscle; k++)
    if (!strcmp(s->muscle[k].name, ms->name)) return diag_set(err, file, ms->line, "muscle '%s' is defined twice", ms->name);
  if (xml_double(node, "gamma_dynamic", 0, &ms->gamma_dynamic, file, err) < 0) return -1;
  if (xml_double(node, "gamma_static", 0, &ms->gamma_static, file, err) < 0) return -1;
  const double gamma[2] = {ms->gamma_dynamic, ms->gamma_static};
  for (int k = 0; k < 2; k++)
    if (!(gamma[k] >= 0 && gamma[k] <= GAMMA_MAX)) {
      char x[32];
      return diag_set(err, file, ms->line, "muscle '%s': field '%s' must be in [0, %g] pps, got %s", ms->name,
                      k ? "gamma_static" : "gamma_dynamic", GAMMA_MAX, num(gamma[k], x));
    }
  const xmlNode* path = NULL;
  for (const xmlNode* c = node->children; c; c = c->next) {
    if (c->type != XML_ELEMENT_NODE || xml_is(c, "fibers")) continue;
    if (!xml_is(c, "path")) return diag_set(err, file, xml_line(c), "muscle '%s': unknown element <%s>", ms->name, (const char*)c->name);
    if (path) return diag_set(err, file, xml_line(c), "muscle '%s' has more than one <path>", ms->name);
    path = c;
  }
  if (!path) return diag_set(err, file, ms->line, "muscle '%s' needs a <path>", ms->name);
  if (read_path(path, file, s, ms, err)) return -1;
  s->nmuscle++;
  return 0;
}

// A supported root: body 0 becomes the world, and the root hangs from it on the chain of its
// free axes, x (a slide), y (a slide), pitch (a hinge about z), in that order, each joint but
// the last moving a light carriage ("<root>_carriage_<axis>": a sled's rails are not
// massless, and ODE needs a mass on every body). Everything already read that names a body
// by index moves with it.
static int expand_support(limb_spec* s, const char* file, diag* err) {
  body_spec root = s->body[0];
  static const char* const axis_name[3] = {"x", "y", "pitch"};
  int axes[3], nax = 0;
  for (int k = 0; k < 3; k++)
    if (root.support_axes[k]) axes[nax++] = k;
  if (s->nbody + nax > MAX_BODIES)
    return diag_set(err, file, root.support_line, "more than %d bodies with the support's carriages", MAX_BODIES);
  for (int a = 0; a < nax; a++) {
    char name[LIMB_NAME_MAX];
    snprintf(name, sizeof name, "%.40s_carriage_%s", root.name, axis_name[axes[a]]);
    const char* taken = find_body(s, "world") >= 0 ? "world" : find_body(s, name) >= 0 ? name : NULL;
    if (taken)
      return diag_set(err, file, root.support_line, "<support>: a body is already called '%s', the name of the sled's own",
                      taken);
  }
  memmove(&s->body[nax], &s->body[0], sizeof(body_spec) * (size_t)s->nbody);
  s->nbody += nax;
  for (int b = nax; b < s->nbody; b++)
    if (s->body[b].parent >= 0) s->body[b].parent += nax;
  for (int w = 0; w < s->nwrap; w++) s->wrap[w].body += nax;
  for (int k = 0; k < s->nsite; k++) s->site[k].body += nax;
  for (int k = 0; k < s->npoint; k++) s->point_body[k] += nax;
  for (int k = 0; k < s->ncontact; k++) s->contact[k].body += nax;
  body_spec* w = &s->body[0];
  memset(w, 0, sizeof *w);
  snprintf(w->name, sizeof w->name, "world");
  w->parent = -1;
  w->line = root.support_line;
  for (int a = 0; a < nax; a++) {
    int k = axes[a], b = a + 1;
    body_spec* c = &s->body[b];
    if (a < nax - 1) {  // a carriage: massless (ODE's planar joint holds the root: sim.c)
      memset(c, 0, sizeof *c);
      snprintf(c->name, sizeof c->name, "%.40s_carriage_%s", root.name, axis_name[k]);
      c->line = root.support_line;
      memcpy(c->pos, root.pos, sizeof c->pos);
      if (a > 0) memset(c->pos, 0, sizeof c->pos);
    } else if (a > 0) {
      memset(c->pos, 0, sizeof c->pos);  // the root itself, at the last carriage's origin
    }
    c->parent = b - 1;
    const support_axis* sp = &root.support[k];
    snprintf(c->joint, sizeof c->joint, "%.40s_%s", root.name, axis_name[k]);
    c->joint_line = root.support_line;
    c->jtype = k < 2 ? LIMB_SLIDE : LIMB_HINGE;
    c->axis[0] = k == 0, c->axis[1] = k == 1, c->axis[2] = k == 2;
    c->sign = 1.0;
    c->offset = 0.0;
    c->lo = sp->lo, c->hi = sp->hi, c->init = sp->init, c->damping = sp->damping, c->stiffness = sp->stiffness;
    c->rest = sp->rest;
    c->has_rest = sp->has_rest;
    c->lift = k == 1 ? root.support_lift : 0.0;
    c->has_support = 0;
  }
  s->support_root = nax;
  if (root.support_lift > 0.0 && !root.support_axes[1])
    return diag_set(err, file, root.support_line, "<support>: field 'lift' needs the vertical axis y in 'axes'");
  return 0;
}

// ---------------------------------------------------------------------------

typedef struct { char* p; size_t used; } arena;
static void* take(arena* a, size_t bytes) {
  size_t at = (a->used + 15) & ~(size_t)15;
  a->used = at + bytes;
  return a->p ? a->p + at : NULL;
}

static void layout(limb_model* m, arena* a, int nb, int nm, int np, int ns, int nc) {
  int nj = nb - 1 > 0 ? nb - 1 : 1;
#define TAKE(f, n) m->f = take(a, sizeof(*m->f) * (size_t)(n))
  TAKE(body_name, nb); TAKE(body_parent, nb); TAKE(body_pos, 3 * nb); TAKE(body_mass, nb); TAKE(body_com, 3 * nb);
  TAKE(body_inertia, 6 * nb); TAKE(body_shape, nb); TAKE(body_shape_size, 3 * nb); TAKE(body_shape_from, 3 * nb);
  TAKE(body_shape_to, 3 * nb);
  TAKE(joint_name, nj); TAKE(joint_axis, 3 * nj); TAKE(joint_sign, nj); TAKE(joint_offset, nj); TAKE(joint_lo, nj);
  TAKE(joint_hi, nj); TAKE(joint_init, nj); TAKE(joint_damping, nj);
  TAKE(joint_type, nj); TAKE(joint_stiffness, nj); TAKE(joint_rest, nj); TAKE(joint_force, nj);
  TAKE(contact_name, nc); TAKE(contact_body, nc); TAKE(contact_pos, 3 * nc); TAKE(contact_radius, nc);
  TAKE(contact_stiffness, nc); TAKE(contact_damping, nc); TAKE(body_ncontact, nb);
  TAKE(muscle_name, nm); TAKE(point_adr, nm); TAKE(point_num, nm); TAKE(gamma_dynamic, nm); TAKE(gamma_static, nm);
  TAKE(point_body, np); TAKE(point_pos, 3 * np); TAKE(point_wrap, np); TAKE(point_seg_len, np);
  TAKE(point_moving, np); TAKE(point_twin, np); TAKE(fixed_len, nm); TAKE(seg_adr, nm); TAKE(seg_num, nm);
  TAKE(seg_point, np); TAKE(moving_point, np);
  TAKE(wrap_name, np); TAKE(wrap_body, np); TAKE(wrap_center, 3 * np); TAKE(wrap_axis, 3 * np); TAKE(wrap_radius, np);
  TAKE(wrap_half_len, np); TAKE(wrap_e1, 3 * np); TAKE(wrap_e2, 3 * np);
  TAKE(wrap_dir, np); TAKE(wrap_type, np); TAKE(wrap_radii, 3 * np);
  TAKE(site_name, ns); TAKE(site_body, ns); TAKE(site_pos, 3 * ns);
#undef TAKE
}

// VM's L_path,max (virtual-muscle.md §4): the longest path of muscle i as each joint it spans
// sweeps its range (1 deg steps) with the other joints at their initial values. A full grid
// over several joints would include combinations a limb never reaches (limbs.md B.6), which
// for the cat's hamstrings put L_max past the slow fibres' n_f limit.
//
// Each joint's sweep is done once, for every muscle that spans the joint and needs its
// lmt_max (want[i]): the postures of a joint's sweep are the same for all of them, and
// limb_path_eval computes every muscle's path at each posture anyway. longest[i] is then
// the same maximum, over the same path lengths, as a sweep per muscle would find.
static void longest_paths(const limb_model* m, const int* want, limb_kin* k, limb_path* p, double* q,
                          double* longest) {
  for (int i = 0; i < m->nmuscle; i++) longest[i] = 0.0;
  int spans[MAX_MUSCLES];
  for (int j = 0; j < m->njoint; j++) {
    int any = 0;
    for (int i = 0; i < m->nmuscle; i++) {
      spans[i] = want[i] && limb_spans(m, i, j);
      any |= spans[i];
    }
    if (!any) continue;
    const double step = m->joint_type[j] == LIMB_SLIDE ? 1e-3 : DEG;  // 1 mm along a slide
    int steps = (int)ceil((m->joint_hi[j] - m->joint_lo[j]) / step);
    for (int s = 0; s <= steps; s++) {
      for (int jj = 0; jj < m->njoint; jj++) q[jj] = m->joint_init[jj];
      q[j] = fmin(m->joint_hi[j], m->joint_lo[j] + s * step);
      limb_forward(m, q, NULL, k);
      limb_path_eval(m, k, p);
      for (int i = 0; i < m->nmuscle; i++)
        if (spans[i]) longest[i] = fmax(longest[i], p->lmt[i]);
    }
  }
}

// segments from points a and b: same bodies, same points (bit for bit), and no wrap or
// wraps of the same surface on the same side (each wrapped segment has its own wrap entry)
static int same_segment(const limb_model* m, int a, int b) {
  for (int e = 0; e < 2; e++)
    if (m->point_body[a + e] != m->point_body[b + e] ||
        memcmp(&m->point_pos[3 * (a + e)], &m->point_pos[3 * (b + e)], 3 * sizeof(double)))
      return 0;
  int wa = m->point_wrap[a], wb = m->point_wrap[b];
  if (wa < 0 || wb < 0) return wa == wb;
  return !strcmp(m->wrap_name[wa], m->wrap_name[wb]) && m->wrap_dir[wa] == m->wrap_dir[wb];
}

static limb_model* compile(limb_spec* s, const char* file, diag* err) {
  int nb = s->nbody, nm = s->nmuscle, np = s->npoint;
  limb_model probe = {0};
  arena a = {0};
  const int nc = s->ncontact > 0 ? s->ncontact : 1;
  layout(&probe, &a, nb, nm > 0 ? nm : 1, np > 0 ? np : 1, s->nsite > 0 ? s->nsite : 1, nc);
  limb_model* m = calloc(1, sizeof *m);
  char* buf = calloc(1, a.used + 16);
  if (!m || !buf) {
    free(m);
    free(buf);
    diag_set(err, file, 0, "out of memory");
    return NULL;
  }
  a = (arena){buf, 0};
  layout(m, &a, nb, nm > 0 ? nm : 1, np > 0 ? np : 1, s->nsite > 0 ? s->nsite : 1, nc);
  m->buffer_ = buf;
  m->nsite = s->nsite;
  for (int k = 0; k < s->nsite; k++) {
    memcpy(m->site_name[k], s->site[k].name, LIMB_NAME_MAX);
    m->site_body[k] = s->site[k].body;
    memcpy(&m->site_pos[3 * k], s->site[k].pos, 3 * sizeof(double));
  }
  snprintf(m->name, sizeof m->name, "%s", s->name);
  snprintf(m->file, sizeof m->file, "%s", file);
  m->planar = s->planar;
  memcpy(m->gravity, s->gravity, sizeof m->gravity);
  m->nbody = nb;
  m->njoint = nb - 1;
  m->nmuscle = nm;
  m->npoint = np;
  for (int b = 0; b < nb; b++) {
    const body_spec* bs = &s->body[b];
    memcpy(m->body_name[b], bs->name, LIMB_NAME_MAX);
    m->body_parent[b] = bs->parent;
    memcpy(&m->body_pos[3 * b], bs->pos, 3 * sizeof(double));
    m->body_mass[b] = bs->mass;
    memcpy(&m->body_com[3 * b], bs->com, 3 * sizeof(double));
    memcpy(&m->body_inertia[6 * b], bs->inertia, 6 * sizeof(double));
    m->body_shape[b] = bs->shape;
    memcpy(&m->body_shape_size[3 * b], bs->size, 3 * sizeof(double));
    memcpy(&m->body_shape_from[3 * b], bs->from, 3 * sizeof(double));
    memcpy(&m->body_shape_to[3 * b], bs->to, 3 * sizeof(double));
    if (b > 0) {
      int j = b - 1;
      memcpy(m->joint_name[j], bs->joint, LIMB_NAME_MAX);
      memcpy(&m->joint_axis[3 * j], bs->axis, 3 * sizeof(double));
      m->joint_sign[j] = bs->sign;
      m->joint_offset[j] = bs->offset;
      m->joint_lo[j] = bs->lo;
      m->joint_hi[j] = bs->hi;
      m->joint_init[j] = bs->init;
      m->joint_damping[j] = bs->damping;
      m->joint_type[j] = bs->jtype;
      m->joint_stiffness[j] = bs->stiffness;
      m->joint_rest[j] = bs->has_rest ? bs->rest : bs->init;
      m->joint_force[j] = 0.0;
      if (bs->jtype == LIMB_SLIDE) m->nslide++;
    }
  }
  m->support_body = s->support_root;
  // a support's lift: the fraction of the weight of everything its vertical slide moves (the
  // subtree below it), as a constant force against gravity along the slide
  for (int j = 0; j < m->njoint; j++) {
    const body_spec* bs = &s->body[j + 1];
    if (!(bs->lift > 0.0)) continue;
    double mass = 0.0;
    for (int b = j + 1; b < nb; b++) {
      int up = b;
      while (up > j + 1) up = m->body_parent[up];
      if (up == j + 1) mass += m->body_mass[b];
    }
    const double* ax = &m->joint_axis[3 * j];
    m->joint_force[j] = -bs->lift * mass * (m->gravity[0] * ax[0] + m->gravity[1] * ax[1] + m->gravity[2] * ax[2]);
  }
  m->ncontact = s->ncontact;
  for (int k = 0; k < s->ncontact; k++) {
    const contact_spec* c = &s->contact[k];
    memcpy(m->contact_name[k], c->name, LIMB_NAME_MAX);
    m->contact_body[k] = c->body;
    memcpy(&m->contact_pos[3 * k], c->pos, sizeof c->pos);
    m->contact_radius[k] = c->radius;
    m->contact_stiffness[k] = c->has_stiffness ? c->stiffness : s->ground_stiffness;
    m->contact_damping[k] = c->has_damping ? c->damping : s->ground_damping;
    m->body_ncontact[c->body]++;
  }
  m->has_ground = s->has_ground;
  if (s->has_ground) {
    const double* g = m->gravity;
    double gn = sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    double* n = m->ground_normal;
    if (gn > 0) {
      for (int i = 0; i < 3; i++) n[i] = -g[i] / gn;
    } else {
      n[0] = 0, n[1] = 1, n[2] = 0;
    }
    double* w = m->ground_walk;
    w[0] = 1.0 - n[0] * n[0], w[1] = -n[0] * n[1], w[2] = -n[0] * n[2];
    double wn = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    if (wn < 1e-6) w[0] = 0, w[1] = 0, w[2] = 1, wn = 1;
    for (int i = 0; i < 3; i++) w[i] /= wn;
    m->ground_height = s->ground_height;
    m->ground_mu = s->ground_mu;
    m->ground_belt = s->ground_belt;
  }
  // every wrapped segment gets its own wrap entry: the surface, and this muscle's side
  int nw = 0;
  for (int k = 0; k < np; k++) {
    m->point_body[k] = s->point_body[k];
    memcpy(&m->point_pos[3 * k], s->point_pos[k], 3 * sizeof(double));
    m->point_wrap[k] = -1;
    int ws = s->point_wrap_surface[k];
    if (ws >= 0) {
      const wrap_spec* w = &s->wrap[ws];
      memcpy(m->wrap_name[nw], w->name, LIMB_NAME_MAX);
      m->wrap_body[nw] = w->body;
      memcpy(&m->wrap_center[3 * nw], w->center, 3 * sizeof(double));
      memcpy(&m->wrap_axis[3 * nw], w->axis, 3 * sizeof(double));
      m->wrap_radius[nw] = w->radius;
      m->wrap_half_len[nw] = 0.5 * w->length;
      // a frame about the axis: e1 from whichever of x, y is further from the axis
      const double* ax = w->axis;
      double t[3] = {fabs(ax[0]) < 0.9 ? 1.0 : 0.0, fabs(ax[0]) < 0.9 ? 0.0 : 1.0, 0.0};
      double dt = t[0] * ax[0] + t[1] * ax[1] + t[2] * ax[2], e1[3], e2[3];
      for (int i = 0; i < 3; i++) e1[i] = t[i] - dt * ax[i];
      double ne = sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
      for (int i = 0; i < 3; i++) e1[i] /= ne;
      e2[0] = ax[1] * e1[2] - ax[2] * e1[1];
      e2[1] = ax[2] * e1[0] - ax[0] * e1[2];
      e2[2] = ax[0] * e1[1] - ax[1] * e1[0];
      if (w->type == LIMB_WRAP_ELLIPSOID) {  // its own frame: x, then y = z x x
        memcpy(e1, w->xaxis, sizeof e1);
        e2[0] = ax[1] * e1[2] - ax[2] * e1[1];
        e2[1] = ax[2] * e1[0] - ax[0] * e1[2];
        e2[2] = ax[0] * e1[1] - ax[1] * e1[0];
      }
      m->wrap_type[nw] = w->type;
      memcpy(&m->wrap_radii[3 * nw], w->radii, 3 * sizeof(double));
      memcpy(&m->wrap_e1[3 * nw], e1, sizeof e1);
      memcpy(&m->wrap_e2[3 * nw], e2, sizeof e2);
      m->wrap_dir[nw] = s->point_wrap_dir[k];
      m->point_wrap[k] = nw++;
    }
  }
  m->nwrap = nw;
  for (int i = 0; i < nm; i++) {
    memcpy(m->muscle_name[i], s->muscle[i].name, LIMB_NAME_MAX);
    m->point_adr[i] = s->muscle[i].point_adr;
    m->point_num[i] = s->muscle[i].point_num;
    // segments fixed in one body: constant length, no velocity, forces that cancel
    int q0 = m->point_adr[i], q1 = q0 + m->point_num[i] - 1;
    for (int q = q0; q <= q1; q++) {
      m->point_seg_len[q] = -1.0;
      if (q < q1 && m->point_wrap[q] < 0 && m->point_body[q] == m->point_body[q + 1]) {
        const double *pa = &m->point_pos[3 * q], *pb = &m->point_pos[3 * (q + 1)];
        double dx = pb[0] - pa[0], dy = pb[1] - pa[1], dz = pb[2] - pa[2];
        m->point_seg_len[q] = sqrt(dx * dx + dy * dy + dz * dz);
      }
    }
    // a changing segment identical to one of an earlier muscle is computed once, there
    for (int q = q0; q <= q1; q++) m->point_twin[q] = -1;
    for (int q = q0; q < q1; q++) {
      if (m->point_seg_len[q] >= 0) continue;
      for (int e = 0; e < i && m->point_twin[q] < 0; e++)
        for (int t = m->point_adr[e]; t < m->point_adr[e] + m->point_num[e] - 1; t++)
          if (m->point_seg_len[t] < 0 && m->point_twin[t] < 0 && same_segment(m, t, q)) {
            m->point_twin[q] = t;
            break;
          }
    }
    for (int q = q0; q <= q1; q++) {
      m->point_moving[q] = (q < q1 && m->point_seg_len[q] < 0 && m->point_twin[q] < 0) ||
                           (q > q0 && m->point_seg_len[q - 1] < 0 && m->point_twin[q - 1] < 0);
      if (m->point_moving[q]) m->moving_point[m->nmoving++] = q;
    }
    m->fixed_len[i] = 0.0;
    m->seg_adr[i] = i > 0 ? m->seg_adr[i - 1] + m->seg_num[i - 1] : 0;
    m->seg_num[i] = 0;
    for (int q = q0; q < q1; q++) {
      if (m->point_seg_len[q] >= 0)
        m->fixed_len[i] += m->point_seg_len[q];
      else
        m->seg_point[m->seg_adr[i] + m->seg_num[i]++] = q;
    }
    m->gamma_dynamic[i] = s->muscle[i].gamma_dynamic;
    m->gamma_static[i] = s->muscle[i].gamma_static;
  }
  // lmt_max where the file leaves it out, then the muscle core's model
  if (nm > 0) {
    limb_kin* k = limb_kin_new(m);
    limb_path* p = limb_path_new(m);
    double q[MAX_BODIES], longest[MAX_MUSCLES];
    int want[MAX_MUSCLES];
    vm_muscle_spec* specs = calloc((size_t)nm, sizeof *specs);
    if (!k || !p || !specs) {
      limb_kin_free(k);
      limb_path_free(p);
      free(specs);
      limb_free(m);
      diag_set(err, file, 0, "out of memory");
      return NULL;
    }
    for (int i = 0; i < nm; i++) want[i] = !s->muscle[i].has_lmt_max;
    longest_paths(m, want, k, p, q, longest);
    for (int i = 0; i < nm; i++) {
      specs[i] = s->muscle[i].vm;
      if (want[i]) specs[i].lmt_max = longest[i];
    }
    limb_kin_free(k);
    limb_path_free(p);
    vm_error ve;
    m->vm = vm_model_new(s->fibres.type, s->fibres.ntype, &s->fibres.passive, specs, nm, &ve);
    free(specs);
    if (!m->vm) {
      int line = ve.muscle >= 0 ? s->muscle[ve.muscle].line : 0;
      diag_set(err, file, line, "muscle '%s': field '%s': %s%s", ve.muscle >= 0 ? s->muscle[ve.muscle].name : "?", ve.field,
               ve.msg, ve.muscle >= 0 && !s->muscle[ve.muscle].has_lmt_max && !strcmp(ve.field, "lmt_max")
                           ? " (lmt_max was computed as the longest path over the joint ranges; give it explicitly)"
                           : "");
      limb_free(m);
      return NULL;
    }
  }
  return m;
}

// a name is one body's, one joint's or one muscle's: an override key <name>.<attr> then
// names one element (each kind's own duplicates are refused where it is read)
static int unique_names(const limb_spec* s, const char* file, diag* err) {
  for (int b = 0; b < s->nbody; b++) {
    const body_spec* bs = &s->body[b];
    for (int k = 0; k < s->nbody; k++)
      if (s->body[k].joint[0] && !strcmp(bs->name, s->body[k].joint)) {
        int later = bs->line > s->body[k].joint_line;
        return diag_set(err, file, later ? bs->line : s->body[k].joint_line,
                        "%s '%s' has the name of the %s on line %d: bodies, joints and muscles need names of their own",
                        later ? "body" : "joint", bs->name, later ? "joint" : "body",
                        later ? s->body[k].joint_line : bs->line);
      }
  }
  for (int i = 0; i < s->nmuscle; i++) {
    const muscle_spec* ms = &s->muscle[i];
    for (int b = 0; b < s->nbody; b++) {
      const body_spec* bs = &s->body[b];
      const char* kind = !strcmp(ms->name, bs->name) ? "body" : bs->joint[0] && !strcmp(ms->name, bs->joint) ? "joint" : NULL;
      if (kind)
        return diag_set(err, file, ms->line,
                        "muscle '%s' has the name of the %s on line %d: bodies, joints and muscles need names of their own",
                        ms->name, kind, *kind == 'b' ? bs->line : bs->joint_line);
    }
  }
  for (int k = 0; k < s->nsite; k++) {
    const site_spec* st = &s->site[k];
    for (int b = 0; b < s->nbody; b++) {
      const body_spec* bs = &s->body[b];
      int line = !strcmp(st->name, bs->name) ? bs->line : bs->joint[0] && !strcmp(st->name, bs->joint) ? bs->joint_line : 0;
      if (line)
        return diag_set(err, file, st->line,
                        "site '%s' has the name of the body or joint on line %d: bodies, joints, muscles and sites "
                        "need names of their own",
                        st->name, line);
    }
    for (int i = 0; i < s->nmuscle; i++)
      if (!strcmp(st->name, s->muscle[i].name))
        return diag_set(err, file, st->line,
                        "site '%s' has the name of the muscle on line %d: bodies, joints, muscles and sites need "
                        "names of their own",
                        st->name, s->muscle[i].line);
  }
  return 0;
}

// the model of a parsed limb file (freed here)
static limb_model* load_doc(xmlDoc* doc, const char* path, diag* err) {
  limb_spec* s = calloc(1, sizeof *s);
  limb_model* m = NULL;
  if (!s) {
    diag_set(err, path, 0, "out of memory");
    xmlFreeDoc(doc);
    return NULL;
  }
  xmlNode* root = xmlDocGetRootElement(doc);
  int rc = 0;
  if (!xml_is(root, "limb")) {
    rc = diag_set(err, path, xml_line(root), "the root element must be <limb>, got <%s>", (const char*)root->name);
    goto done;
  }
  static const char* const allowed[] = {"name", "planar", "gravity", "fiber_types", NULL};
  if ((rc = xml_check_attrs(root, allowed, path, err))) goto done;
  if (xml_name(root, "name", 1, s->name, LIMB_NAME_MAX, path, err) < 0) { rc = -1; goto done; }
  char planar[8] = "false";
  if (xml_string(root, "planar", 0, planar, sizeof planar, path, err) < 0) { rc = -1; goto done; }
  if (strcmp(planar, "true") && strcmp(planar, "false")) {
    rc = diag_set(err, path, xml_line(root), "<limb>: field 'planar' must be true or false");
    goto done;
  }
  s->planar = !strcmp(planar, "true");
  s->gravity[1] = -9.8066;
  if (read_vec(root, "gravity", 3, 0, s->gravity, path, err) < 0) { rc = -1; goto done; }
  if (!(hypot(hypot(s->gravity[0], s->gravity[1]), s->gravity[2]) <= GRAVITY_MAX)) {
    rc = diag_set(err, path, xml_line(root), "<limb>: field 'gravity' must be at most %g m/s^2 in magnitude", GRAVITY_MAX);
    goto done;
  }
  char rel[SINEW_PATH_MAX] = "../muscles/fiber_types.xml", tpath[SINEW_PATH_MAX];
  if (xml_string(root, "fiber_types", 0, rel, sizeof rel, path, err) < 0) { rc = -1; goto done; }
  if (path_beside(path, rel, tpath, sizeof tpath)) {
    rc = diag_set(err, path, xml_line(root), "<limb>: field 'fiber_types': the path is longer than %d characters",
                  SINEW_PATH_MAX - 1);
    goto done;
  }
  if ((rc = fibre_table_load(tpath, &s->fibres, err))) goto done;
  int nroot = 0;
  for (xmlNode* c = root->children; c && rc == 0; c = c->next) {
    if (c->type != XML_ELEMENT_NODE) continue;
    if (xml_is(c, "body")) {
      if (nroot++) {
        rc = diag_set(err, path, xml_line(c), "a limb has one root <body> (the fixed base)");
        break;
      }
      rc = read_body(c, path, s, -1, err);
      if (rc == 0 && s->body[0].has_support) rc = expand_support(s, path, err);
    } else if (xml_is(c, "muscle")) {
      rc = read_muscle(c, path, s, err);
    } else if (xml_is(c, "contact")) {
      rc = read_contact(c, path, s, err);
    } else if (xml_is(c, "ground")) {
      rc = read_ground(c, path, s, err);
    } else {
      rc = diag_set(err, path, xml_line(c), "<limb>: unknown element <%s>", (const char*)c->name);
    }
  }
  if (rc || (rc = unique_names(s, path, err))) goto done;
  if (s->nbody < 2) {
    rc = diag_set(err, path, xml_line(root), "a limb needs a root <body> with at least one body on a joint");
    goto done;
  }
  if (s->support_root > 0 && !s->planar) {
    // the sled is ODE's planar joint (sim.c); a 3-D limb's support is not built yet
    rc = diag_set(err, path, s->body[s->support_root].support_line, "<support>: a support needs a planar limb");
    goto done;
  }
  if (s->ncontact > 0 && !s->has_ground) {
    rc = diag_set(err, path, s->contact[0].line, "contact '%s': contacts need a <ground> to touch", s->contact[0].name);
    goto done;
  }
  if (s->planar) {
    // planar: hinges about z, slides in the plane, body origins and COMs in the plane (points
    // may keep z offsets)
    for (int b = 0; b < s->nbody; b++) {
      body_spec* bs = &s->body[b];
      if (b > 0 && bs->jtype == LIMB_SLIDE) {
        if (fabs(bs->axis[2]) > 1e-9) {
          rc = diag_set(err, path, bs->joint_line, "joint '%s': a planar limb's slides move in the x-y plane", bs->joint);
          goto done;
        }
        bs->axis[2] = 0.0;
      } else if (b > 0 && (fabs(bs->axis[0]) > 1e-9 || fabs(bs->axis[1]) > 1e-9)) {
        rc = diag_set(err, path, bs->joint_line, "joint '%s': a planar limb's hinges turn about z", bs->joint);
        goto done;
      }
      if (b > 0 && bs->jtype == LIMB_HINGE) {  // exactly about z, so that every rotation is one about z (limb_path_update)
        bs->axis[2] = bs->axis[2] > 0.0 ? 1.0 : -1.0;
        bs->axis[0] = bs->axis[1] = 0.0;
      }
      if (bs->pos[2] != 0.0 || bs->com[2] != 0.0) {
        rc = diag_set(err, path, bs->line, "body '%s': a planar limb's bodies have pos and com at z = 0", bs->name);
        goto done;
      }
    }
  }
  m = compile(s, path, err);
done:
  free(s);
  xmlFreeDoc(doc);
  return m;
}

static xmlDoc* read_limb_file(const char* path, diag* err) {
  if (strlen(path) >= sizeof ((limb_model*)0)->file) {
    diag_set(err, path, 0, "the path is longer than %d characters", (int)sizeof ((limb_model*)0)->file - 1);
    return NULL;
  }
  return xml_read(path, err);
}

limb_model* limb_load(const char* path, diag* err) { return limb_load_overrides(path, NULL, NULL, 0, err); }

limb_model* limb_load_memory(const char* buf, size_t len, const char* path, diag* err) {
  if (strlen(path) >= sizeof ((limb_model*)0)->file) {
    diag_set(err, path, 0, "the path is longer than %d characters", (int)sizeof ((limb_model*)0)->file - 1);
    return NULL;
  }
  xmlDoc* doc = xml_read_memory(buf, len, path, err);
  return doc ? load_doc(doc, path, err) : NULL;
}

// ---------------------------------------------------------------------------
// parameter overrides: set in the parsed document, then read and checked as the file's own

// the element named name among the descendants of node called tag (depth first), or NULL
static xmlNode* find_named(xmlNode* node, const char* tag, const char* name) {
  for (xmlNode* c = node->children; c; c = c->next) {
    if (c->type != XML_ELEMENT_NODE) continue;
    if (xml_is(c, tag)) {
      xmlChar* v = xmlGetProp(c, (const xmlChar*)"name");
      int hit = v && !strcmp((const char*)v, name);
      xmlFree(v);
      if (hit) return c;
    }
    xmlNode* f = find_named(c, tag, name);
    if (f) return f;
  }
  return NULL;
}

static xmlNode* find_fibers(xmlNode* muscle, const char* type) {
  for (xmlNode* c = muscle->children; c; c = c->next) {
    if (c->type != XML_ELEMENT_NODE || !xml_is(c, "fibers")) continue;
    xmlChar* v = xmlGetProp(c, (const xmlChar*)"type");
    int hit = v && !strcmp((const char*)v, type);
    xmlFree(v);
    if (hit) return c;
  }
  return NULL;
}

// attributes that hold one number, which an override may set
static int scalar_attr(const char* tag, const char* attr) {
  static const char* const muscle[] = {"mass", "l0", "l0t", "lmt_max", "pennation", "ur", "gamma_dynamic",
                                       "gamma_static", NULL};
  static const char* const fibers[] = {"fraction", "units", "threshold", NULL};
  static const char* const joint[] = {"init", "damping", "sign", "offset", "stiffness", "rest", NULL};
  static const char* const body[] = {"mass", NULL};
  static const char* const ground[] = {"height", "mu", "stiffness", "damping", "belt", NULL};
  if (!strcmp(tag, "support")) return 1;  // support_override named an attribute that takes a number
  const char* const* list = !strcmp(tag, "muscle") ? muscle : !strcmp(tag, "fibers") ? fibers
                            : !strcmp(tag, "joint")  ? joint
                            : !strcmp(tag, "ground") ? ground
                                                     : body;
  for (int k = 0; list[k]; k++)
    if (!strcmp(list[k], attr)) return 1;
  return 0;
}

// a <muscle file="..."> takes its parameters from its muscle file, which overrides do not
// reach: say so (-1 with err), 0 for a muscle given in the limb file
static int muscle_in_file(xmlNode* mus, const char* key, const char* name, const char* path, diag* err) {
  xmlChar* ref = xmlGetProp(mus, (const xmlChar*)"file");
  if (!ref) return 0;
  diag_set(err, path, xml_line(mus),
           "override '%s': muscle '%s' takes its parameters from its muscle file '%s', which overrides do not "
           "change (only gamma_dynamic and gamma_static of such a muscle): edit that file or give the muscle's "
           "attributes in the limb file",
           key, name, (const char*)ref);
  xmlFree(ref);
  return -1;
}

// the root's <support> for "<root>_<axis>.<attr>" (the sled's joint pelvis_y, say: attr
// stiffness, damping, rest or init, set as y_<attr>) or "support.lift": 1 with the node and
// the support's attribute, else 0
static int support_override(xmlNode* root, const char* name, const char* attr, xmlNode** node, char* out) {
  for (xmlNode* b = root->children; b; b = b->next) {
    if (b->type != XML_ELEMENT_NODE || !xml_is(b, "body")) continue;
    xmlNode* sup = NULL;
    for (xmlNode* c = b->children; c && !sup; c = c->next)
      if (c->type == XML_ELEMENT_NODE && xml_is(c, "support")) sup = c;
    if (!sup) return 0;
    if (!strcmp(name, "support")) {
      if (strcmp(attr, "lift")) return 0;
      snprintf(out, 32, "lift");
      *node = sup;
      return 1;
    }
    xmlChar* bn = xmlGetProp(b, (const xmlChar*)"name");
    size_t n = bn ? strlen((const char*)bn) : 0;
    int hit = bn && !strncmp(name, (const char*)bn, n) && name[n] == '_' &&
              (!strcmp(name + n + 1, "x") || !strcmp(name + n + 1, "y") || !strcmp(name + n + 1, "pitch"));
    xmlFree(bn);
    static const char* const ok[] = {"stiffness", "damping", "rest", "init", NULL};
    int good = 0;
    for (int k = 0; ok[k]; k++) good |= !strcmp(attr, ok[k]);
    if (!hit || !good) return 0;
    snprintf(out, 32, "%s_%s", name + n + 1, attr);
    *node = sup;
    return 1;
  }
  return 0;
}

// apply "<name>.<attr>" or "<muscle>.fibers.<type>.<attr>" = value; the node it set in *set
static int apply_override(xmlNode* root, const char* key, double value, const char* path, xmlNode** set, diag* err) {
  char k[256];
  if (strlen(key) >= sizeof k) return diag_set(err, path, 0, "override '%.64s...': the key is too long", key);
  snprintf(k, sizeof k, "%s", key);
  if (!isfinite(value)) return diag_set(err, path, 0, "override '%s': the value is not a finite number", key);
  char* dot = strchr(k, '.');
  if (!dot || dot == k || !dot[1])
    return diag_set(err, path, 0, "override '%s': keys are <muscle>.<attribute>, <muscle>.fibers.<type>.<attribute>, "
                                  "<joint>.<attribute> or <body>.<attribute>", key);
  *dot = '\0';
  const char *name = k, *attr = dot + 1;
  xmlNode* node = NULL;
  const char* tag = NULL;
  char support_attr[32];
  if (!strncmp(attr, "fibers.", 7)) {
    char* d2 = strchr(attr + 7, '.');
    xmlNode* mus = find_named(root, "muscle", name);
    if (!mus) return diag_set(err, path, 0, "override '%s': the limb has no muscle '%s'", key, name);
    if (muscle_in_file(mus, key, name, path, err)) return -1;
    if (!d2 || d2 == attr + 7 || !d2[1])
      return diag_set(err, path, 0, "override '%s': a fibre key is <muscle>.fibers.<type>.<attribute>", key);
    *d2 = '\0';
    node = find_fibers(mus, attr + 7);
    if (!node) return diag_set(err, path, xml_line(mus), "override '%s': muscle '%s' has no <fibers type=\"%s\">", key, name, attr + 7);
    tag = "fibers";
    attr = d2 + 1;
  } else if (!strcmp(name, "ground") || (!strcmp(name, "belt") && !strcmp(attr, "speed"))) {
    // the limb's one <ground>: ground.belt, ground.mu, ...; belt.speed is ground.belt
    if (!strcmp(name, "belt")) attr = "belt";
    for (xmlNode* c = root->children; c && !node; c = c->next)
      if (c->type == XML_ELEMENT_NODE && xml_is(c, "ground")) node = c;
    if (!node) return diag_set(err, path, 0, "override '%s': the limb has no <ground>", key);
    tag = "ground";
  } else {
    static const char* const tags[] = {"muscle", "joint", "body"};
    for (int t = 0; t < 3 && !node; t++)
      if ((node = find_named(root, tags[t], name))) tag = tags[t];
    if (!node && support_override(root, name, attr, &node, support_attr)) {
      tag = "support";  // the sled's coordinate <root>_<axis>, or support.lift
      attr = support_attr;
    }
    if (!node) return diag_set(err, path, 0, "override '%s': the limb has no muscle, joint or body '%s'", key, name);
    if (!strcmp(tag, "muscle") && strcmp(attr, "gamma_dynamic") && strcmp(attr, "gamma_static") &&
        muscle_in_file(node, key, name, path, err))
      return -1;
  }
  if (!scalar_attr(tag, attr))
    return diag_set(err, path, xml_line(node), "override '%s': <%s> has no attribute '%s' that takes one number", key, tag,
                    attr);
  char v[40];
  snprintf(v, sizeof v, "%.17g", value);
  xmlSetProp(node, (const xmlChar*)attr, (const xmlChar*)v);
  *set = node;
  return 0;
}

int limb_reflex_value_check(int attr, double value, const char* file, int line, const char* what, diag* err) {
  static const char* const names[] = {"gain", "delay", "threshold"};
  static const double lo[] = {-1.0, 0.0, 0.0}, hi[] = {1.0, 1.0, 1000.0};
  static const char* const units[] = {"(excitation per pps)", "s", "pps"};
  // excitation per pps: a gain of 1 would saturate a muscle on a single pulse per second
  if (!(value >= lo[attr] && value <= hi[attr]))
    return diag_set(err, file, line, "%s field '%s': %.17g is outside [%g, %g] %s", what, names[attr], value, lo[attr],
                    hi[attr], units[attr]);
  return 0;
}

// "reflex.<from>.<afferent>.<to>.<attr>" against the model: its muscles, afferent, attribute
// and value; -1 with err naming the key
static int parse_reflex_override(const limb_model* m, const char* key, double value, limb_reflex_override* o,
                                 const char* path, diag* err) {
  // five dot-separated names (names hold no dots: xml_name_ok)
  char buf[5 * LIMB_NAME_MAX];
  const char* part[5];
  int np = 0;
  if (strlen(key) < sizeof buf) {
    strcpy(buf, key);
    for (char *p = buf, *dot; np < 5; p = dot + 1) {
      part[np++] = p;
      if (!(dot = strchr(p, '.'))) break;
      *dot = '\0';
      if (np == 5) np = 6;  // a sixth part
    }
  }
  for (int k = 0; k < np && k < 5; k++)
    if (!*part[k] || strlen(part[k]) >= LIMB_NAME_MAX) np = 0;
  if (np != 5 || strcmp(part[0], "reflex"))
    return diag_set(err, path, 0, "override '%s': a reflex key is reflex.<from>.<afferent>.<to>.<gain|delay|threshold>",
                    key);
  o->from = limb_muscle(m, part[1]);
  o->to = limb_muscle(m, part[3]);
  if (o->from < 0 || o->to < 0)
    return diag_set(err, path, 0, "override '%s': %s has no muscle '%s'", key, path, o->from < 0 ? part[1] : part[3]);
  static const char* const aff[] = {"ia", "ii", "ib"};
  static const char* const attrs[] = {"gain", "delay", "threshold"};
  o->afferent = o->attr = -1;
  for (int k = 0; k < 3; k++) {
    if (!strcmp(part[2], aff[k])) o->afferent = k;
    if (!strcmp(part[4], attrs[k])) o->attr = k;
  }
  if (o->afferent < 0) return diag_set(err, path, 0, "override '%s': '%s' is not ia, ii or ib", key, part[2]);
  if (o->attr < 0) return diag_set(err, path, 0, "override '%s': '%s' is not gain, delay or threshold", key, part[4]);
  char what[200];
  snprintf(what, sizeof what, "override '%s':", key);
  if (limb_reflex_value_check(o->attr, value, path, 0, what, err)) return -1;
  o->value = value;
  snprintf(o->key, sizeof o->key, "%s", key);
  return 0;
}

// A limb file that derives from another: <limb base="FILE.xml"> holding only
// <set key="K" value="V"/> elements, each an override (the keys of --set-param) of the base
// file, which is read in its place (paths inside it relative to it). The base may not derive
// from a third. *doc becomes the base's document with the sets applied and *path its path
// (the lines of later messages are its lines); a file without base is left as it is.
// what a derived file's <set> changed in the base: the base element's line, the <set>'s own
// line and key (for messages about a value it set out of range)
#define DERIVED_SETS_MAX 64
typedef struct {
  int base_line, set_line;
  char key[256];
} derived_set;

static int derive(xmlDoc** doc, char* base_path, const char** path, derived_set* ds, int* nds, diag* err) {
  xmlNode* root = xmlDocGetRootElement(*doc);
  if (!root || !xml_is(root, "limb") || !xmlHasProp(root, (const xmlChar*)"base")) return 0;
  static const char* const allowed[] = {"base", NULL};
  char rel[SINEW_PATH_MAX];
  if (xml_check_attrs(root, allowed, *path, err) ||
      xml_string(root, "base", 1, rel, sizeof rel, *path, err) < 0)
    return -1;
  if (path_beside(*path, rel, base_path, SINEW_PATH_MAX))
    return diag_set(err, *path, xml_line(root), "<limb>: field 'base': the path is longer than %d characters",
                    SINEW_PATH_MAX - 1);
  static const char* const set_attrs[] = {"key", "value", NULL};
  for (xmlNode* c = root->children; c; c = c->next) {
    if (c->type != XML_ELEMENT_NODE) continue;
    char key[256];
    double v;
    if (!xml_is(c, "set"))
      return diag_set(err, *path, xml_line(c), "a limb file with a base holds only <set key value/>, got <%s>",
                      (const char*)c->name);
    if (xml_check_attrs(c, set_attrs, *path, err) || xml_string(c, "key", 1, key, sizeof key, *path, err) < 0 ||
        xml_double(c, "value", 1, &v, *path, err) < 0)
      return -1;
    if (!strncmp(key, "reflex.", 7))
      return diag_set(err, *path, xml_line(c), "<set> field 'key': '%s': reflex keys belong on the command line", key);
  }
  xmlDoc* bdoc = read_limb_file(base_path, err);
  if (!bdoc) return -1;
  xmlNode* broot = xmlDocGetRootElement(bdoc);
  if (broot && xmlHasProp(broot, (const xmlChar*)"base")) {
    xmlFreeDoc(bdoc);
    return diag_set(err, *path, xml_line(root), "<limb>: field 'base': '%s' has a base of its own (one level only)",
                    base_path);
  }
  for (xmlNode* c = root->children; c; c = c->next) {
    if (c->type != XML_ELEMENT_NODE) continue;
    char key[256];
    double v;
    xml_string(c, "key", 1, key, sizeof key, *path, err);
    xml_double(c, "value", 1, &v, *path, err);
    xmlNode* set = NULL;
    if (!broot || apply_override(broot, key, v, base_path, &set, err) || *nds == DERIVED_SETS_MAX) {
      if (*nds == DERIVED_SETS_MAX) diag_set(err, *path, 0, "more than %d <set> elements", DERIVED_SETS_MAX);
      // the <set> that failed, named in the derived file
      char msg[sizeof err->msg];
      snprintf(msg, sizeof msg, "%s", broot ? err->msg : "the base file has no root element");
      xmlFreeDoc(bdoc);
      return diag_set(err, *path, xml_line(c), "<set>: %s (in base %s)", msg, base_path);
    }
    ds[*nds].base_line = set ? xml_line(set) : -1;
    ds[*nds].set_line = xml_line(c);
    snprintf(ds[*nds].key, sizeof ds[*nds].key, "%s", key);
    (*nds)++;
  }
  xmlFreeDoc(*doc);
  *doc = bdoc;
  *path = base_path;
  return 0;
}

limb_model* limb_load_overrides(const char* path, const char* const* keys, const double* values, int n, diag* err) {
  if (n < 0 || (n > 0 && (!keys || !values))) {
    diag_set(err, path, 0, n < 0 ? "a negative count of overrides" : "overrides without keys or values");
    return NULL;
  }
  for (int k = 0; k < n; k++)
    if (!keys[k]) {
      diag_set(err, path, 0, "override %d has no key", k + 1);
      return NULL;
    }
  xmlDoc* doc = read_limb_file(path, err);
  if (!doc) return NULL;
  char base_path[SINEW_PATH_MAX];
  const char* user_path = path;
  derived_set ds[DERIVED_SETS_MAX];
  int nds = 0;
  if (derive(&doc, base_path, &path, ds, &nds, err)) {
    xmlFreeDoc(doc);
    return NULL;
  }
  xmlNode* root = xmlDocGetRootElement(doc);
  xmlNode** set = calloc((size_t)(n > 0 ? n : 1), sizeof *set);
  if (!set) {
    xmlFreeDoc(doc);
    diag_set(err, path, 0, "out of memory");
    return NULL;
  }
  for (int k = 0; k < n; k++)
    if (!root || (strncmp(keys[k], "reflex.", 7) && apply_override(root, keys[k], values[k], path, &set[k], err))) {
      if (!root) diag_set(err, path, 1, "the file has no root element");
      free(set);
      xmlFreeDoc(doc);
      return NULL;
    }
  int lines[64];
  int nl = n < 64 ? n : 64;
  for (int k = 0; k < nl; k++) lines[k] = set[k] ? xml_line(set[k]) : -1;
  free(set);
  limb_model* m = load_doc(doc, path, err);
  // the reflex keys, against the loaded model's muscles
  int nrx = 0;
  for (int k = 0; m && k < n; k++) nrx += !strncmp(keys[k], "reflex.", 7);
  if (m && nrx) {
    m->reflex_override = calloc((size_t)nrx, sizeof *m->reflex_override);
    if (!m->reflex_override) {
      diag_set(err, path, 0, "out of memory");
      limb_free(m);
      return NULL;
    }
    for (int k = 0; k < n; k++)
      if (!strncmp(keys[k], "reflex.", 7) &&
          parse_reflex_override(m, keys[k], values[k], &m->reflex_override[m->nreflex_override++], path, err)) {
        limb_free(m);
        return NULL;
      }
  }
  if (!m) {
    // a bad overridden value: the loader named the line and field; say which key set it:
    // of the keys on that line, the last (it wins) that sets the field named, else the last
    int blame = -1;
    for (int pass = 0; pass < 2 && blame < 0 && !strcmp(err->file, path); pass++)
      for (int k = nl - 1; k >= 0 && blame < 0; k--) {
        if (lines[k] != err->line) continue;
        const char* attr = strrchr(keys[k], '.');
        char quoted[300];
        snprintf(quoted, sizeof quoted, "'%s'", attr ? attr + 1 : keys[k]);
        if (pass == 1 || strstr(err->msg, quoted)) blame = k;
      }
    if (blame >= 0) {
      size_t len = strlen(err->msg);
      snprintf(err->msg + len, sizeof err->msg - len, " (set by the override '%s')", keys[blame]);
    }
    // a value a derived file's <set> put out of range: named at that <set>
    int by = -1;
    for (int pass = 0; pass < 2 && by < 0 && blame < 0 && nds && !strcmp(err->file, path); pass++)
      for (int k = nds - 1; k >= 0 && by < 0; k--) {
        if (ds[k].base_line != err->line) continue;
        const char* attr = strrchr(ds[k].key, '.');
        char quoted[300];
        snprintf(quoted, sizeof quoted, "'%s'", attr ? attr + 1 : ds[k].key);
        if (pass == 1 || strstr(err->msg, quoted)) by = k;
      }
    if (by >= 0) {
      char msg[sizeof err->msg];
      snprintf(msg, sizeof msg, "%s", err->msg);
      int line = err->line;
      diag_set(err, user_path, ds[by].set_line, "<set key=\"%s\">: %s (%s:%d)", ds[by].key, msg, path, line);
    }
  }
  // a derived file's model is named by that file (its outputs, messages and run.h5 name it)
  if (m && user_path != path) snprintf(m->file, sizeof m->file, "%s", user_path);
  return m;
}

void limb_free(limb_model* m) {
  if (!m) return;
  free(m->reflex_override);
  vm_model_free(m->vm);
  free(m->buffer_);
  free(m);
}

static int find_name(char (*names)[LIMB_NAME_MAX], int n, const char* name) {
  for (int k = 0; k < n; k++)
    if (!strcmp(names[k], name)) return k;
  return -1;
}
int limb_joint(const limb_model* m, const char* name) { return find_name(m->joint_name, m->njoint, name); }
int limb_muscle(const limb_model* m, const char* name) { return find_name(m->muscle_name, m->nmuscle, name); }
int limb_body(const limb_model* m, const char* name) { return find_name(m->body_name, m->nbody, name); }
