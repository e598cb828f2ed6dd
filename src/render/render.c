// render.c - off-screen frames of a limb with OSMesa (Mesa's llvmpipe, fixed-function GL).
#include "sinew/units.h"
#include "render.h"

#include <GL/gl.h>
#include <GL/osmesa.h>
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "overlay.h"

#define PI SINEW_PI
#define SLICES 18                // around a cylinder or sphere
#define STACKS 10                // pole to pole on a sphere
#define MAX_POLY 512             // points of one muscle's drawn path
#define GRID_LINES 200           // of the background grid, each way (span / step is at most 80)

struct render {
  const limb_model* m;
  render_camera cam;
  int w, h;
  OSMesaContext ctx;
  uint8_t* pixels;               // GL's and cairo's: ARGB32 (native-endian BGRA), row 0 at the top
  uint8_t* rgba;                 // the frame handed out: RGBA, row 0 at the top     (w x h x 4)
  cairo_t* cr;                   // draws onto pixels
  double P[16], V[16];           // projection and view, column-major as GL keeps them
  double toward_eye[3];          // unit vector from the target to the eye
  double muscle_lift;            // muscles are drawn this far toward the eye [m]
  double tendon_r, scale;        // drawing radii scale with the limb's size
  double* fascicle_r;            // per muscle                                      (nmuscle)
  // unit meshes: a sphere, and a cylinder along z from 0 to 1, as triangles
  float* sphere;                 // x y z nx ny nz per vertex
  int nsphere;
  float* cylinder;
  int ncylinder;
  float* ball;                   // a coarse sphere for muscle joints and joint markers
  int nball;
  double poly[MAX_POLY][3];      // scratch for a muscle's path
  double cum[MAX_POLY];
  double px_per_m;               // of the view at the target
  double* anchor;                // per muscle: the fascicle's middle on screen [px] (2 nmuscle)
  double* label_box;             // per muscle: its label's and leader's boxes [px]  (8 nmuscle)
  // overlays (render_set_overlay)
  int labels, npanel;
  char pname[RENDER_PANEL_MAX][96], punit[RENDER_PANEL_MAX][16];
  char afferent[16];
  double* trace;                 // ring of (t, npanel values) per frame                (TRACE_CAP)
  int trace_head, trace_n;
  // the ground (has_ground): the force arrows' scale [m/N], the legend's force [N], the belt
  // marks' spacing [m]
  double force_scale, force_ref, mark_spacing;
  double limb_len;               // the summed offsets of the bodies' origins [m]
};

#define TRACE_CAP 4096           // frames of trace kept (PANEL_TRACE_S at up to 1000 fps)

// ---------------------------------------------------------------------------
// camera files

// the numbers after "key =": exactly n finite ones, within +-1e6, and nothing else
static int camera_numbers(const char* s, int n, double* v) {
  for (int k = 0; k < n; k++) {
    char* end;
    v[k] = strtod(s, &end);
    if (end == s || !isfinite(v[k]) || fabs(v[k]) > 1e6) return -1;
    s = end;
  }
  while (isspace((unsigned char)*s)) s++;
  return *s ? -1 : 0;
}

// A preset is small: lines longer than this are an error, not split (a fixed buffer would
// split them silently), and so is a file longer than CAMERA_FILE_MAX (only regular files are
// read, so that getline never holds more than that).
#define CAMERA_LINE_MAX 1024
#define CAMERA_FILE_MAX (64 << 10)

// The smallest view [m]: an orthographic half-height, or the eye's distance from the target.
// Below it the frame would show GL's single-precision rounding rather than a limb (the thinnest
// drawn part, a tendon, is about a millimetre), and the background grid's spacing, a tenth of
// the view, falls under the coordinates' resolution. With it and the +-1e6 bound on every
// number, no entry of the projection or view matrix exceeds 1e7.
#define CAMERA_VIEW_MIN 1e-3
// A view smaller than this fraction of the target's distance from the origin would be drawn
// at single precision's rounding too (2^-24 of the coordinates, against a pixel of the view).
#define CAMERA_VIEW_REL 1e-4

int render_camera_load(const char* path, render_camera* cam, diag* err) {
  memset(cam, 0, sizeof *cam);
  cam->up[1] = 1.0;
  cam->fov_deg = 40.0;
  struct stat st;
  if (stat(path, &st) != 0) return diag_set(err, path, 0, "cannot open the camera preset: %s", strerror(errno));
  if (S_ISDIR(st.st_mode)) return diag_set(err, path, 0, "cannot open the camera preset: it is a directory");
  if (!S_ISREG(st.st_mode)) return diag_set(err, path, 0, "cannot open the camera preset: not a regular file");
  if (st.st_size > CAMERA_FILE_MAX)
    return diag_set(err, path, 0, "the camera preset is larger than %d kB", CAMERA_FILE_MAX >> 10);
  FILE* fp = fopen(path, "r");
  if (!fp) return diag_set(err, path, 0, "cannot open the camera preset: %s", strerror(errno));
  if (fstat(fileno(fp), &st) != 0 || !S_ISREG(st.st_mode) || st.st_size > CAMERA_FILE_MAX) {
    fclose(fp);
    return diag_set(err, path, 0, "cannot open the camera preset: not a regular file of at most %d kB", CAMERA_FILE_MAX >> 10);
  }
  static const char* const keys[] = {"eye", "target", "up", "fov", "ortho"};
  char* line = NULL;
  size_t cap = 0;
  ssize_t len;
  long total = 0;
  int lineno = 0, seen[5] = {0}, rc = 0;
  while (rc == 0 && (len = getline(&line, &cap, fp)) >= 0) {
    lineno++;
    total += (long)len;
    if (len > CAMERA_LINE_MAX) {
      rc = diag_set(err, path, lineno, "line longer than %d characters", CAMERA_LINE_MAX);
      break;
    }
    if (total > CAMERA_FILE_MAX) {  // the file grew after the check
      rc = diag_set(err, path, lineno, "the camera preset is larger than %d kB", CAMERA_FILE_MAX >> 10);
      break;
    }
    if ((size_t)len != strlen(line)) {
      rc = diag_set(err, path, lineno, "a NUL byte in the line");
      break;
    }
    char* s = line;
    while (isspace((unsigned char)*s)) s++;
    if (*s == '#' || *s == '\0') continue;
    char* k = s;
    while (*s >= 'a' && *s <= 'z') s++;
    int nk = (int)(s - k), key = -1;
    for (int i = 0; i < 5; i++)
      if ((int)strlen(keys[i]) == nk && !strncmp(k, keys[i], (size_t)nk)) key = i;
    while (*s == ' ' || *s == '\t') s++;
    if (key < 0 || *s != '=') {
      char* e = k;
      while (*e && !isspace((unsigned char)*e) && *e != '=') e++;
      rc = diag_set(err, path, lineno, "unknown camera key '%.*s' (eye, target, up, fov, ortho)",
                    (int)(e - k > 40 ? 40 : e - k), k);
      break;
    }
    if (seen[key]) {
      rc = diag_set(err, path, lineno, "field '%s' is given twice", keys[key]);
      break;
    }
    seen[key] = lineno;
    int want = key < 3 ? 3 : 1;
    double v[3];
    if (camera_numbers(s + 1, want, v)) {
      rc = diag_set(err, path, lineno, "field '%s' takes %d finite number%s within +-1e6", keys[key], want,
                    want > 1 ? "s" : "");
      break;
    }
    if (key == 0) memcpy(cam->eye, v, sizeof v);
    else if (key == 1) memcpy(cam->target, v, sizeof v);
    else if (key == 2) memcpy(cam->up, v, sizeof v);
    else if (key == 3) cam->fov_deg = v[0];
    else cam->ortho = v[0];
  }
  free(line);
  fclose(fp);
  if (rc) return rc;
  if (!seen[0] || !seen[1]) return diag_set(err, path, lineno, "a camera needs eye and target");
  // each check names the line of the field it judges (the later of eye and target for both)
  int at_view = seen[0] > seen[1] ? seen[0] : seen[1];
  char a[32], b[32];
  if (seen[3] && !(cam->fov_deg >= 1 && cam->fov_deg <= 170))
    return diag_set(err, path, seen[3],
                    "field 'fov' must be in [1, 170] deg, got %s (narrower views lose the depth buffer's precision, "
                    "wider ones are no perspective)",
                    diag_num(cam->fov_deg, a));
  double tmax = fmax(fabs(cam->target[0]), fmax(fabs(cam->target[1]), fabs(cam->target[2])));
  double view_min = fmax(CAMERA_VIEW_MIN, CAMERA_VIEW_REL * tmax);
  if (seen[4] && !(cam->ortho >= view_min))
    return diag_set(err, path, seen[4],
                    "field 'ortho' must be at least %s m, got %s (%s; leave 'ortho' out for a perspective view)",
                    diag_num(view_min, b), diag_num(cam->ortho, a),
                    view_min > CAMERA_VIEW_MIN ? "1e-4 of the target's distance from the origin: GL draws in single precision"
                                               : "a smaller view shows rounding, not a limb");
  // the view direction and up must span a plane, or the view matrix is NaN
  double f[3], u[3], c[3];
  for (int i = 0; i < 3; i++) f[i] = cam->target[i] - cam->eye[i], u[i] = cam->up[i];
  c[0] = f[1] * u[2] - f[2] * u[1];
  c[1] = f[2] * u[0] - f[0] * u[2];
  c[2] = f[0] * u[1] - f[1] * u[0];
  double nf = sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]), nu = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
  if (!(nf > 0)) return diag_set(err, path, at_view, "fields 'eye' and 'target' must differ");
  if (!(nf >= view_min))
    return diag_set(err, path, at_view, "fields 'eye' and 'target' must be at least %s m apart, got %s m (a smaller "
                    "view shows rounding, not a limb)", diag_num(view_min, b), diag_num(nf, a));
  if (!(nu > 1e-12) || !(sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]) > 1e-6 * nf * nu))
    return diag_set(err, path, seen[2] ? seen[2] : at_view, "field 'up' must be nonzero and not along the view direction");
  return 0;
}

// ---------------------------------------------------------------------------
// matrices (column-major, as GL)

static void normalize(double* v) {
  double n = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  if (n > 0) for (int i = 0; i < 3; i++) v[i] /= n;
}

static void cross(double* r, const double* a, const double* b) {
  r[0] = a[1] * b[2] - a[2] * b[1];
  r[1] = a[2] * b[0] - a[0] * b[2];
  r[2] = a[0] * b[1] - a[1] * b[0];
}

static void look_at(double* M, const double* eye, const double* target, const double* up) {
  double f[3] = {target[0] - eye[0], target[1] - eye[1], target[2] - eye[2]}, s[3], u[3];
  normalize(f);
  cross(s, f, up);
  normalize(s);
  cross(u, s, f);
  memset(M, 0, 16 * sizeof(double));
  for (int i = 0; i < 3; i++) {
    M[4 * i + 0] = s[i];
    M[4 * i + 1] = u[i];
    M[4 * i + 2] = -f[i];
  }
  M[12] = -(s[0] * eye[0] + s[1] * eye[1] + s[2] * eye[2]);
  M[13] = -(u[0] * eye[0] + u[1] * eye[1] + u[2] * eye[2]);
  M[14] = f[0] * eye[0] + f[1] * eye[1] + f[2] * eye[2];
  M[15] = 1.0;
}

static void projection(double* P, const render_camera* c, double aspect, double dist) {
  memset(P, 0, 16 * sizeof(double));
  double n = 0.01 * dist, f = 10.0 * dist + 10.0;
  if (c->ortho > 0) {
    double t = c->ortho, r = t * aspect;
    P[0] = 1.0 / r;
    P[5] = 1.0 / t;
    P[10] = -2.0 / (f - n);
    P[14] = -(f + n) / (f - n);
    P[15] = 1.0;
  } else {
    double t = n * tan(0.5 * c->fov_deg * PI / 180.0), r = t * aspect;
    P[0] = n / r;
    P[5] = n / t;
    P[10] = -(f + n) / (f - n);
    P[11] = -1.0;
    P[14] = -2.0 * f * n / (f - n);
  }
}

static void mat_vec(const double* M, const double* v, double* out) {
  for (int i = 0; i < 4; i++) out[i] = M[i] * v[0] + M[4 + i] * v[1] + M[8 + i] * v[2] + M[12 + i] * v[3];
}

void render_project(const render* r, const double* world, double* px, double* py) {
  double p[4] = {world[0], world[1], world[2], 1.0}, e[4], c[4];
  mat_vec(r->V, p, e);
  mat_vec(r->P, e, c);
  *px = (c[0] / c[3] + 1.0) * 0.5 * r->w;
  *py = (1.0 - c[1] / c[3]) * 0.5 * r->h;
}

// ---------------------------------------------------------------------------
// meshes

static float* push_vertex(float* p, double x, double y, double z, double nx, double ny, double nz) {
  *p++ = (float)x; *p++ = (float)y; *p++ = (float)z;
  *p++ = (float)nx; *p++ = (float)ny; *p++ = (float)nz;
  return p;
}

static float* sphere_mesh(int slices, int stacks, int* count) {
  *count = slices * stacks * 6;
  float* v = malloc(sizeof(float) * 6 * (size_t)*count);
  if (!v) return NULL;
  float* p = v;
  for (int i = 0; i < stacks; i++) {
    double t0 = PI * i / stacks, t1 = PI * (i + 1) / stacks;
    for (int j = 0; j < slices; j++) {
      double p0 = 2 * PI * j / slices, p1 = 2 * PI * (j + 1) / slices;
      double q[4][3] = {{sin(t0) * cos(p0), sin(t0) * sin(p0), cos(t0)}, {sin(t1) * cos(p0), sin(t1) * sin(p0), cos(t1)},
                        {sin(t1) * cos(p1), sin(t1) * sin(p1), cos(t1)}, {sin(t0) * cos(p1), sin(t0) * sin(p1), cos(t0)}};
      static const int tri[6] = {0, 1, 2, 0, 2, 3};
      for (int k = 0; k < 6; k++) p = push_vertex(p, q[tri[k]][0], q[tri[k]][1], q[tri[k]][2], q[tri[k]][0], q[tri[k]][1], q[tri[k]][2]);
    }
  }
  return v;
}

static void build_meshes(render* r) {
  r->ball = sphere_mesh(10, 5, &r->nball);
  r->sphere = sphere_mesh(SLICES, STACKS, &r->nsphere);
  r->ncylinder = SLICES * 6;
  r->cylinder = malloc(sizeof(float) * 6 * (size_t)r->ncylinder);
  if (!r->sphere || !r->cylinder || !r->ball) return;
  float* p = r->cylinder;
  for (int j = 0; j < SLICES; j++) {
    double a0 = 2 * PI * j / SLICES, a1 = 2 * PI * (j + 1) / SLICES;
    double c0 = cos(a0), s0 = sin(a0), c1 = cos(a1), s1 = sin(a1);
    p = push_vertex(p, c0, s0, 0, c0, s0, 0);
    p = push_vertex(p, c1, s1, 0, c1, s1, 0);
    p = push_vertex(p, c1, s1, 1, c1, s1, 0);
    p = push_vertex(p, c0, s0, 0, c0, s0, 0);
    p = push_vertex(p, c1, s1, 1, c1, s1, 0);
    p = push_vertex(p, c0, s0, 1, c0, s0, 0);
  }
}

static void draw_mesh(const float* v, int n) {
  glVertexPointer(3, GL_FLOAT, 6 * sizeof(float), v);
  glNormalPointer(GL_FLOAT, 6 * sizeof(float), v + 3);
  glDrawArrays(GL_TRIANGLES, 0, n);
}

static void draw_sphere(const render* r, const double* c, double rad) {
  glPushMatrix();
  glTranslated(c[0], c[1], c[2]);
  glScaled(rad, rad, rad);
  draw_mesh(r->sphere, r->nsphere);
  glPopMatrix();
}

static void draw_ball(const render* r, const double* c, double rad) {
  glPushMatrix();
  glTranslated(c[0], c[1], c[2]);
  glScaled(rad, rad, rad);
  draw_mesh(r->ball, r->nball);
  glPopMatrix();
}

// a cylinder of radius rad from a to b (world or current frame)
static void draw_cylinder(const render* r, const double* a, const double* b, double rad) {
  double d[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  double len = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  if (len <= 0) return;
  double z[3] = {d[0] / len, d[1] / len, d[2] / len}, x[3], y[3];
  double t[3] = {fabs(z[0]) < 0.9 ? 1.0 : 0.0, fabs(z[0]) < 0.9 ? 0.0 : 1.0, 0.0};
  cross(x, t, z);
  normalize(x);
  cross(y, z, x);
  double M[16] = {x[0] * rad, x[1] * rad, x[2] * rad, 0, y[0] * rad, y[1] * rad, y[2] * rad, 0,
                  d[0], d[1], d[2], 0, a[0], a[1], a[2], 1};
  glPushMatrix();
  glMultMatrixd(M);
  draw_mesh(r->cylinder, r->ncylinder);
  glPopMatrix();
}

// ---------------------------------------------------------------------------

void render_activation_colour(double a, float* rgb) {
  // luminance rises monotonically: navy, violet, magenta-red, red, bright orange-red
  static const float stops[5][3] = {
      {0.08f, 0.10f, 0.42f}, {0.36f, 0.10f, 0.58f}, {0.68f, 0.12f, 0.46f}, {0.90f, 0.16f, 0.20f}, {1.00f, 0.42f, 0.16f}};
  a = a < 0 ? 0 : (a > 1 ? 1 : a);
  double x = a * 4.0;
  int k = (int)x;
  if (k > 3) k = 3;
  double f = x - k;
  for (int i = 0; i < 3; i++) rgb[i] = (float)((1 - f) * stops[k][i] + f * stops[k + 1][i]);
}

// the background grid's half-span and step [m] about the target
static void grid_extent(const render* r, double* span, double* step) {
  *span = r->cam.ortho > 0 ? r->cam.ortho * 2.2 * r->w / r->h : 2.0;
  *step = pow(10.0, floor(log10(*span / 4)));
}

// x rounded to the nearest of 1, 2 and 5 times a power of ten (in ratio)
static double nice_125(double x) {
  double e = floor(log10(x)), best = 0, err = INFINITY;
  for (int k = 0; k < 4; k++) {
    static const double mant[4] = {1, 2, 5, 10};
    double v = mant[k] * pow(10.0, e), d = fabs(log(v / x));
    if (d < err) err = d, best = v;
  }
  return best;
}

// the force arrows' scale from the model alone: its weight and its length (the summed offsets
// of its bodies' origins from their parents', the sled's carriages adding none)
static void force_scale(render* r) {
  const limb_model* m = r->m;
  double mass = 0, len = 0, g = sqrt(m->gravity[0] * m->gravity[0] + m->gravity[1] * m->gravity[1] + m->gravity[2] * m->gravity[2]);
  for (int b = 0; b < m->nbody; b++) {
    const double* p = &m->body_pos[3 * b];
    mass += m->body_mass[b];
    len += sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
  }
  double weight = mass * (g > 0 ? g : 9.80665);
  if (!(weight > 0)) weight = 1.0;
  if (!(len > 0)) len = 0.3;
  r->limb_len = len;
  r->force_scale = nice_125(len / 3.0 / weight);
  r->force_ref = nice_125(0.5 * weight);
}

double render_force_scale(const render* r) { return r->force_scale; }
double render_force_ref(const render* r) { return r->force_ref; }
double render_mark_spacing(const render* r) { return r->mark_spacing; }

render* render_new(const limb_model* m, const render_camera* cam, int width, int height, diag* err) {
  if (width < 16 || height < 16 || width > 8192 || height > 8192) {
    diag_set(err, "", 0, "frame size %dx%d is outside 16..8192", width, height);
    return NULL;
  }
  render* r = calloc(1, sizeof *r);
  if (!r) return NULL;
  r->m = m;
  r->cam = *cam;
  r->w = width;
  r->h = height;
  r->pixels = malloc((size_t)width * (size_t)height * 4);
  r->rgba = malloc((size_t)width * (size_t)height * 4);
  r->fascicle_r = calloc((size_t)m->nmuscle + 1, sizeof(double));
  r->anchor = calloc(2 * (size_t)m->nmuscle + 2, sizeof(double));
  r->label_box = calloc(8 * (size_t)m->nmuscle + 8, sizeof(double));
  build_meshes(r);
  // GL draws straight into cairo's pixel layout (ARGB32: a native-endian 32-bit word), so the
  // overlays need no conversion; one pass turns the result into RGBA
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
  r->ctx = OSMesaCreateContextExt(OSMESA_ARGB, 24, 0, 0, NULL);
#else
  r->ctx = OSMesaCreateContextExt(OSMESA_BGRA, 24, 0, 0, NULL);
#endif
  if (r->pixels) r->cr = ov_new(r->pixels, width, height);
  if (!r->pixels || !r->rgba || !r->cr || !r->fascicle_r || !r->anchor || !r->label_box || !r->sphere || !r->cylinder || !r->ball || !r->ctx ||
      !OSMesaMakeCurrent(r->ctx, r->pixels, GL_UNSIGNED_BYTE, width, height)) {
    diag_set(err, "", 0, "cannot create an OSMesa context of %dx%d", width, height);
    render_free(r);
    return NULL;
  }
  OSMesaPixelStore(OSMESA_Y_UP, 0);  // row 0 at the top, as PNG wants it
  double dist = sqrt(pow(cam->eye[0] - cam->target[0], 2) + pow(cam->eye[1] - cam->target[1], 2) +
                     pow(cam->eye[2] - cam->target[2], 2));
  look_at(r->V, cam->eye, cam->target, cam->up);
  projection(r->P, cam, (double)width / height, dist);
  for (int i = 0; i < 3; i++) r->toward_eye[i] = (cam->eye[i] - cam->target[i]) / (dist > 0 ? dist : 1);
  // sizes: muscles in front of the bones; fascicle tubes scale with sqrt(PCSA)
  double thick = 0.0;
  for (int b = 0; b < m->nbody; b++)
    if (m->body_shape[b] == LIMB_SHAPE_CAPSULE) thick = fmax(thick, m->body_shape_size[3 * b]);
  if (thick == 0) thick = 0.01;
  r->muscle_lift = 1.5 * thick;
  for (int i = 0; i < m->nmuscle; i++) r->fascicle_r[i] = fmax(0.3 * sqrt(m->vm->pcsa[i] / PI), 0.25 * thick);
  r->tendon_r = 0.18 * thick;
  r->scale = thick;
  double a[2], b[2], up[3] = {cam->target[0] + 0.01 * cam->up[0], cam->target[1] + 0.01 * cam->up[1],
                              cam->target[2] + 0.01 * cam->up[2]};
  render_project(r, cam->target, &a[0], &a[1]);
  render_project(r, up, &b[0], &b[1]);
  r->px_per_m = 100.0 * hypot(b[0] - a[0], b[1] - a[1]);
  if (m->has_ground) {
    double span, step;
    grid_extent(r, &span, &step);
    r->mark_spacing = step / RENDER_MARK_MAJOR;
    force_scale(r);
  }
  return r;
}

void render_free(render* r) {
  if (!r) return;
  if (r->ctx) {
    // unbind first: Mesa frees the context's framebuffer only when it is no longer current
    OSMesaMakeCurrent(NULL, NULL, 0, 0, 0);
    OSMesaDestroyContext(r->ctx);
  }
  ov_free(r->cr);
  free(r->pixels);
  free(r->rgba);
  free(r->trace);
  free(r->anchor);
  free(r->label_box);
  free(r->fascicle_r);
  free(r->sphere);
  free(r->cylinder);
  free(r->ball);
  free(r);
}

// world transform of body b as a GL matrix
static void body_matrix(const limb_kin* k, int b, double* M) {
  const double* R = &k->R[9 * b];
  double T[16] = {R[0], R[3], R[6], 0, R[1], R[4], R[7], 0, R[2], R[5], R[8], 0, k->x[3 * b], k->x[3 * b + 1], k->x[3 * b + 2], 1};
  memcpy(M, T, sizeof T);
}

// bodies b0 to b1 - 1 but skip (the root is drawn apart, last and translucent)
static void draw_bodies(render* r, const limb_kin* k, int b0, int b1, int skip) {
  const limb_model* m = r->m;
  for (int b = b0; b < b1; b++) {
    if (b == skip) continue;
    double M[16];
    body_matrix(k, b, M);
    glPushMatrix();
    glMultMatrixd(M);
    const double* sz = &m->body_shape_size[3 * b];
    const double* from = &m->body_shape_from[3 * b];
    switch (m->body_shape[b]) {
      case LIMB_SHAPE_CAPSULE:
        draw_cylinder(r, from, &m->body_shape_to[3 * b], sz[0]);
        draw_sphere(r, from, sz[0]);
        draw_sphere(r, &m->body_shape_to[3 * b], sz[0]);
        break;
      case LIMB_SHAPE_SPHERE:
        draw_sphere(r, from, sz[0]);
        break;
      case LIMB_SHAPE_BOX: {
        glPushMatrix();
        glTranslated(from[0], from[1], from[2]);
        glScaled(sz[0], sz[1], sz[2]);
        static const float f[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
        glBegin(GL_QUADS);
        for (int s = 0; s < 6; s++) {
          glNormal3fv(f[s]);
          int ax = f[s][0] != 0 ? 0 : (f[s][1] != 0 ? 1 : 2), u = (ax + 1) % 3, v = (ax + 2) % 3;
          float c[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
          for (int q = 0; q < 4; q++) {
            float p[3];
            p[ax] = f[s][ax];
            p[u] = c[q][0];
            p[v] = f[s][ax] > 0 ? c[q][1] : -c[q][1];
            glVertex3fv(p);
          }
        }
        glEnd();
        glPopMatrix();
        break;
      }
      default:
        break;
    }
    glPopMatrix();
  }
}

static void draw_joints(render* r, const limb_kin* k) {
  const limb_model* m = r->m;
  // joints: dark spheres at the hinges, in front of the bones
  glColor3f(0.22f, 0.22f, 0.25f);
  for (int b = 1; b < m->nbody; b++) {
    if (m->joint_type[b - 1] == LIMB_SLIDE) continue;  // a sled's carriage or root: no hinge there
    double c[3];
    for (int i = 0; i < 3; i++) c[i] = k->x[3 * b + i] + 0.5 * r->muscle_lift * r->toward_eye[i];
    draw_ball(r, c, 0.7 * r->scale);
  }
}

// the drawn path of muscle i: points, with wrap arcs sampled; returns the point count
static int muscle_polyline(render* r, const limb_kin* k, const limb_path* p, int i) {
  const limb_model* m = r->m;
  int n = 0;
  int q0 = m->point_adr[i], q1 = q0 + m->point_num[i] - 1;
  for (int q = q0; q <= q1 && n < MAX_POLY - 40; q++) {
    memcpy(r->poly[n++], &p->p[3 * q], 3 * sizeof(double));
    if (q < q1 && p->wrapped[q]) {
      int w = m->point_wrap[q], b = m->wrap_body[w];
      const double *R = &k->R[9 * b], *x = &k->x[3 * b], *c = &m->wrap_center[3 * w];
      const double *e1 = &m->wrap_e1[3 * w], *e2 = &m->wrap_e2[3 * w], *ax = &m->wrap_axis[3 * w];
      double loc[2][3];
      const double* t[2] = {&p->t1[3 * q], &p->t2[3 * q]};
      for (int e = 0; e < 2; e++) {
        double d[3] = {t[e][0] - x[0], t[e][1] - x[1], t[e][2] - x[2]};
        for (int j = 0; j < 3; j++) loc[e][j] = R[j] * d[0] + R[3 + j] * d[1] + R[6 + j] * d[2] - c[j];
      }
      double th[2], z[2];
      for (int e = 0; e < 2; e++) {
        double u = loc[e][0] * e1[0] + loc[e][1] * e1[1] + loc[e][2] * e1[2];
        double v = loc[e][0] * e2[0] + loc[e][1] * e2[1] + loc[e][2] * e2[2];
        th[e] = atan2(v, u);
        z[e] = loc[e][0] * ax[0] + loc[e][1] * ax[1] + loc[e][2] * ax[2];
      }
      double s = m->wrap_dir[w], arc = s * (th[1] - th[0]);
      arc = remainder(arc, 2 * PI);
      if (arc < 0) arc += 2 * PI;
      int steps = 2 + (int)(arc / (PI / 16));
      for (int j = 0; j <= steps && n < MAX_POLY - 2; j++) {
        double f = (double)j / steps, a = th[0] + s * arc * f, zz = z[0] + (z[1] - z[0]) * f;
        double lp[3];
        for (int c2 = 0; c2 < 3; c2++) lp[c2] = c[c2] + m->wrap_radius[w] * (cos(a) * e1[c2] + sin(a) * e2[c2]) + zz * ax[c2];
        for (int c2 = 0; c2 < 3; c2++) r->poly[n][c2] = x[c2] + R[3 * c2] * lp[0] + R[3 * c2 + 1] * lp[1] + R[3 * c2 + 2] * lp[2];
        n++;
      }
    }
  }
  return n;
}

static void draw_muscles(render* r, const render_scene* sc) {
  const limb_model* m = r->m;
  for (int i = 0; i < m->nmuscle; i++) {
    int n = muscle_polyline(r, sc->kin, sc->path, i);
    for (int j = 0; j < n; j++)
      for (int c = 0; c < 3; c++) r->poly[j][c] += r->muscle_lift * r->toward_eye[c];
    r->cum[0] = 0;
    for (int j = 1; j < n; j++) {
      double d[3] = {r->poly[j][0] - r->poly[j - 1][0], r->poly[j][1] - r->poly[j - 1][1], r->poly[j][2] - r->poly[j - 1][2]};
      r->cum[j] = r->cum[j - 1] + sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    }
    double total = r->cum[n - 1];
    // the fascicle portion, with the tendon's length split a quarter at the origin and three
    // quarters at the insertion
    double lf = fmin(fmax(sc->fascicle[i], 0.0), total), lt = total - lf;
    double f0 = 0.25 * lt, f1 = f0 + lf, mid = 0.5 * (f0 + f1);
    for (int j = 1; j < n; j++)
      if (r->cum[j] >= mid || j == n - 1) {
        double u = r->cum[j] > r->cum[j - 1] ? (mid - r->cum[j - 1]) / (r->cum[j] - r->cum[j - 1]) : 0.0, c3[3];
        for (int c = 0; c < 3; c++) c3[c] = r->poly[j - 1][c] + (r->poly[j][c] - r->poly[j - 1][c]) * u;
        render_project(r, c3, &r->anchor[2 * i], &r->anchor[2 * i + 1]);
        break;
      }
    float col[3];
    render_activation_colour(sc->activation[i], col);
    for (int j = 1; j < n; j++) {
      double a = r->cum[j - 1], b = r->cum[j];
      if (b <= a) continue;
      // split this segment at f0 and f1
      double cuts[4] = {a, fmin(fmax(f0, a), b), fmin(fmax(f1, a), b), b};
      for (int s = 0; s < 3; s++) {
        if (cuts[s + 1] <= cuts[s]) continue;
        double p0[3], p1[3];
        for (int c = 0; c < 3; c++) {
          p0[c] = r->poly[j - 1][c] + (r->poly[j][c] - r->poly[j - 1][c]) * (cuts[s] - a) / (b - a);
          p1[c] = r->poly[j - 1][c] + (r->poly[j][c] - r->poly[j - 1][c]) * (cuts[s + 1] - a) / (b - a);
        }
        if (s == 1) {
          glColor3fv(col);
          draw_cylinder(r, p0, p1, r->fascicle_r[i]);
          draw_ball(r, p1, r->fascicle_r[i]);
          if (cuts[s] == f0) draw_ball(r, p0, r->fascicle_r[i]);
        } else {
          glColor3f(0.80f, 0.78f, 0.70f);  // tendon: thin and pale
          draw_cylinder(r, p0, p1, r->tendon_r);
        }
      }
    }
  }
}

// ---------------------------------------------------------------------------
// the ground

static double dot3(const double* a, const double* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// contact c's sphere centre in the world
static void contact_centre(const render* r, const limb_kin* k, int c, double* p) {
  const limb_model* m = r->m;
  int b = m->contact_body[c];
  const double *R = &k->R[9 * b], *x = &k->x[3 * b], *l = &m->contact_pos[3 * c];
  for (int i = 0; i < 3; i++) p[i] = x[i] + R[3 * i] * l[0] + R[3 * i + 1] * l[1] + R[3 * i + 2] * l[2];
}

// p moved along the normal onto the ground plane
static void onto_ground(const limb_model* m, const double* p, double* g) {
  double d = dot3(m->ground_normal, p) - m->ground_height;
  for (int i = 0; i < 3; i++) g[i] = p[i] - d * m->ground_normal[i];
}

static void vertex_at(const double* o, double s, const double* u, double t, const double* v, const double* off) {
  glVertex3d(o[0] + s * u[0] + t * v[0] + off[0], o[1] + s * u[1] + t * v[1] + off[1], o[2] + s * u[2] + t * v[2] + off[2]);
}

// The ground under the target, span either way along the walking direction: in a planar model a
// band below a line, behind the limb as the grid is (at z = back); in 3-D a quad in the plane,
// 1.5 limb lengths either way (a perspective view's span, 2 m, would fill it with marks to the
// horizon). Marks across it every mark_spacing, moved by the belt (belt t along -walk) so
// that a still belt has still marks; every RENDER_MARK_MAJOR-th is long (in 3-D only those).
static void draw_ground(render* r, double t, double span, double back) {
  const limb_model* m = r->m;
  if (!m->planar) span = fmin(span, 1.5 * r->limb_len);
  const double *n = m->ground_normal, *w = m->ground_walk;
  double o[3], l[3];
  onto_ground(m, r->cam.target, o);
  cross(l, n, w);  // across the belt, in the plane
  double sp = r->mark_spacing, period = RENDER_MARK_MAJOR * sp;
  // the marks sit at k sp - shift along w from the plane's point nearest the world origin;
  // shift taken modulo the long marks' period keeps the numbers small over long runs
  double shift = fmod(m->ground_belt * t, period), s_o = dot3(o, w);
  long k0 = (long)ceil((s_o - span + shift) / sp), k1 = (long)floor((s_o + span + shift) / sp);
  if (k1 - k0 > 5 * GRID_LINES) k1 = k0 + 5 * GRID_LINES;
  glDisable(GL_LIGHTING);
  if (m->planar) {
    double band[3] = {0, 0, 0.9 * back}, mark[3] = {0, 0, 0.8 * back}, top[3] = {0, 0, 0.7 * back};
    glColor3f(0.86f, 0.84f, 0.80f);
    glBegin(GL_QUADS);
    vertex_at(o, -span, w, 0, n, band);
    vertex_at(o, span, w, 0, n, band);
    vertex_at(o, span, w, -span, n, band);
    vertex_at(o, -span, w, -span, n, band);
    glEnd();
    glColor3f(0.55f, 0.53f, 0.50f);
    for (int major = 0; major < 2; major++) {
      glLineWidth(major ? 2.0f : 1.0f);
      glBegin(GL_LINES);
      for (long k = k0; k <= k1; k++) {
        if ((k % RENDER_MARK_MAJOR == 0) != major) continue;
        double s = (double)k * sp - shift - s_o;
        vertex_at(o, s, w, 0, n, mark);
        vertex_at(o, s, w, -(major ? 0.8 : 0.35) * sp, n, mark);
      }
      glEnd();
    }
    glLineWidth(3.0f);
    glColor3f(0.45f, 0.43f, 0.40f);
    glBegin(GL_LINES);
    vertex_at(o, -span, w, 0, n, top);
    vertex_at(o, span, w, 0, n, top);
    glEnd();
  } else {
    double flat[3] = {0, 0, 0}, lift[3];
    for (int i = 0; i < 3; i++) lift[i] = 1e-3 * span * n[i];  // the marks just above the plane
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(1.0f, 1.0f);
    glColor3f(0.86f, 0.84f, 0.80f);
    glBegin(GL_QUADS);
    vertex_at(o, -span, w, -span, l, flat);
    vertex_at(o, span, w, -span, l, flat);
    vertex_at(o, span, w, span, l, flat);
    vertex_at(o, -span, w, span, l, flat);
    glEnd();
    glDisable(GL_POLYGON_OFFSET_FILL);
    glColor3f(0.55f, 0.53f, 0.50f);
    glLineWidth(2.0f);
    glBegin(GL_LINES);
    for (long k = k0; k <= k1; k++) {
      if (k % RENDER_MARK_MAJOR) continue;
      double s = (double)k * sp - shift - s_o;
      vertex_at(o, s, w, -span, l, lift);
      vertex_at(o, s, w, span, l, lift);
    }
    glEnd();
  }
  glLineWidth(1.0f);
}

// ---------------------------------------------------------------------------
// overlays (cairo, onto the GL frame)

int render_set_overlay(render* r, int labels, int npanel, const char* const* names, const char* const* units,
                       const char* afferent, diag* err) {
  if (npanel < 0 || npanel > RENDER_PANEL_MAX)
    return diag_set(err, "", 0, "a panel of %d columns: at most %d", npanel, RENDER_PANEL_MAX);
  r->labels = labels;
  r->npanel = npanel;
  for (int k = 0; k < npanel; k++) {
    snprintf(r->pname[k], sizeof r->pname[k], "%s", names[k]);
    snprintf(r->punit[k], sizeof r->punit[k], "%s", units && units[k] ? units[k] : "");
  }
  snprintf(r->afferent, sizeof r->afferent, "%s", afferent ? afferent : "");
  free(r->trace);
  r->trace = NULL;
  r->trace_n = r->trace_head = 0;
  if (npanel > 0 && !(r->trace = malloc(sizeof(double) * TRACE_CAP * (size_t)(npanel + 1))))
    return diag_set(err, "", 0, "out of memory");
  return 0;
}

static const double ink[3] = {0.12, 0.12, 0.12}, ink_soft[3] = {0.35, 0.35, 0.35};
// the ring colour: a green the activation map never reaches
static const double ring_rgb[3] = {0.05, 0.62, 0.35};
// the ground forces' arrows and touching contacts: a sky blue, away from both
static const double force_rgb[3] = {0.00, 0.55, 0.90};
#define RING_RATE_MAX 200.0      // [pps] the rate of the largest, brightest ring

// the activation bar: the map's own stops, so that its colours are the muscles'
static void draw_colour_bar(render* r, double u, double x, double y, double bw, double bh) {
  cairo_t* cr = r->cr;
  cairo_pattern_t* g = cairo_pattern_create_linear(0, y + bh, 0, y);
  for (int k = 0; k <= 4; k++) {
    float c[3];
    render_activation_colour(k / 4.0, c);
    cairo_pattern_add_color_stop_rgb(g, k / 4.0, c[0], c[1], c[2]);
  }
  cairo_rectangle(cr, x, y, bw, bh);
  cairo_set_source(cr, g);
  cairo_fill(cr);
  cairo_pattern_destroy(g);
  cairo_rectangle(cr, x - 0.5, y - 0.5, bw + 1, bh + 1);
  cairo_set_source_rgb(cr, ink_soft[0], ink_soft[1], ink_soft[2]);
  cairo_set_line_width(cr, 1);
  cairo_stroke(cr);
  ov_font(cr, 11 * u, 0);
  static const char* const tick[3] = {"0", "0.5", "1"};
  for (int k = 0; k < 3; k++) {
    double ty = y + bh - k * 0.5 * bh;
    cairo_move_to(cr, x + bw, ty + 0.5);
    cairo_line_to(cr, x + bw + 4 * u, ty + 0.5);
    cairo_stroke(cr);
    ov_text(cr, x + bw + 6 * u, ty + 4 * u, 0, tick[k], ink, 0);
  }
  ov_text(cr, x, y - 6 * u, 0, "activation", ink, 0);
}

// names beside the muscles, in two columns left and right of the limb, with leader lines;
// spaced a line apart so that none overlaps another
static void draw_labels(render* r, double u) {
  cairo_t* cr = r->cr;
  const limb_model* m = r->m;
  int n = m->nmuscle;
  if (n <= 0) return;
  double cx = 0, x_lo = INFINITY, x_hi = -INFINITY;
  for (int i = 0; i < n; i++) {
    cx += r->anchor[2 * i] / n;
    x_lo = fmin(x_lo, r->anchor[2 * i]);
    x_hi = fmax(x_hi, r->anchor[2 * i]);
  }
  ov_font(cr, 12 * u, 0);
  double line = 19 * u;  // a 12 px font's ascent and descent (14 px), the halo and a gap
  for (int side = 0; side < 2; side++) {
    // this side's muscles, top to bottom (insertion sort: a few dozen at most)
    int idx[256], k = 0;
    for (int i = 0; i < n && k < 256; i++)
      if ((r->anchor[2 * i] < cx || (r->anchor[2 * i] == cx && i % 2 == 0)) == (side == 0)) idx[k++] = i;
    for (int a = 1; a < k; a++)
      for (int b = a; b > 0 && r->anchor[2 * idx[b] + 1] < r->anchor[2 * idx[b - 1] + 1]; b--) {
        int t = idx[b];
        idx[b] = idx[b - 1];
        idx[b - 1] = t;
      }
    double y_prev = -INFINITY;
    double lx = side == 0 ? x_lo - 40 * u : x_hi + 40 * u;
    for (int a = 0; a < k; a++) {
      int i = idx[a];
      double ax = r->anchor[2 * i], ay = r->anchor[2 * i + 1];
      double ly = fmax(ay, y_prev + line);
      y_prev = ly;
      cairo_set_source_rgba(cr, ink_soft[0], ink_soft[1], ink_soft[2], 0.8);
      cairo_set_line_width(cr, 1);
      cairo_move_to(cr, ax, ay);
      cairo_line_to(cr, lx + (side == 0 ? 3 : -3) * u, ly - 4 * u);
      cairo_stroke(cr);
      double adv = ov_text(cr, lx, ly, side == 0 ? 1.0 : 0.0, m->muscle_name[i], ink, 3 * u);
      // what it covers: the text (its font's ascent and descent, and the halo) and the leader
      cairo_font_extents_t fe;
      cairo_font_extents(cr, &fe);
      double* b = &r->label_box[8 * i];
      b[0] = (side == 0 ? lx - adv : lx) - 2 * u;
      b[1] = ly - fe.ascent - 2 * u;
      b[2] = (side == 0 ? lx : lx + adv) + 2 * u;
      b[3] = ly + fe.descent + 2 * u;
      double ex = lx + (side == 0 ? 3 : -3) * u, ey = ly - 4 * u;
      b[4] = fmin(ax, ex) - 1;
      b[5] = fmin(ay, ey) - 1;
      b[6] = fmax(ax, ex) + 1;
      b[7] = fmax(ay, ey) + 1;
    }
  }
}

// afferent rings: radius and opacity follow the rate (0 to RING_RATE_MAX pps)
static void draw_rings(render* r, const render_scene* sc, double u) {
  cairo_t* cr = r->cr;
  for (int i = 0; i < r->m->nmuscle; i++) {
    double f = fmin(fmax(sc->afferent[i] / RING_RATE_MAX, 0.0), 1.0);
    if (f <= 0) continue;
    double rad = r->fascicle_r[i] * r->px_per_m + (3 + 14 * f) * u;
    cairo_new_path(cr);
    cairo_arc(cr, r->anchor[2 * i], r->anchor[2 * i + 1], rad, 0, 2 * PI);
    cairo_set_source_rgba(cr, ring_rgb[0], ring_rgb[1], ring_rgb[2], 0.25 + 0.75 * f);
    cairo_set_line_width(cr, (1.5 + 2.5 * f) * u);
    cairo_stroke(cr);
  }
}

static void draw_ring_legend(render* r, double u, double x, double y) {
  cairo_t* cr = r->cr;
  ov_font(cr, 11 * u, 0);
  char text[64];
  snprintf(text, sizeof text, "%s rate: ring 0 to %.0f pps", r->afferent, RING_RATE_MAX);
  cairo_new_path(cr);
  cairo_arc(cr, x + 6 * u, y - 4 * u, 6 * u, 0, 2 * PI);
  cairo_set_source_rgb(cr, ring_rgb[0], ring_rgb[1], ring_rgb[2]);
  cairo_set_line_width(cr, 2.5 * u);
  cairo_stroke(cr);
  ov_text(cr, x + 16 * u, y, 0, text, ink, 0);
}

// an arrow from (x0, y0) to (x1, y1): a shaft and a head of up to 9u, in the force colour
static void draw_arrow(cairo_t* cr, double x0, double y0, double x1, double y1, double u) {
  double dx = x1 - x0, dy = y1 - y0, len = hypot(dx, dy);
  if (!(len > 0.5)) return;
  double ux = dx / len, uy = dy / len, head = fmin(9 * u, 0.6 * len), half = 0.5 * head;
  cairo_set_source_rgb(cr, force_rgb[0], force_rgb[1], force_rgb[2]);
  cairo_set_line_width(cr, 2.5 * u);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  cairo_move_to(cr, x0, y0);
  cairo_line_to(cr, x1 - ux * 0.8 * head, y1 - uy * 0.8 * head);
  cairo_stroke(cr);
  cairo_move_to(cr, x1, y1);
  cairo_line_to(cr, x1 - ux * head - uy * half, y1 - uy * head + ux * half);
  cairo_line_to(cr, x1 - ux * head + uy * half, y1 - uy * head - ux * half);
  cairo_close_path(cr);
  cairo_fill(cr);
}

// the contact spheres as discs (filled while touching), and each touching contact's force as
// an arrow from its point on the ground, force_scale metres per newton
static void draw_contacts(render* r, const render_scene* sc, double u) {
  cairo_t* cr = r->cr;
  const limb_model* m = r->m;
  for (int c = 0; c < m->ncontact; c++) {
    double p[3], x, y;
    contact_centre(r, sc->kin, c, p);
    render_project(r, p, &x, &y);
    double rad = fmax(m->contact_radius[c] * r->px_per_m, 2.5 * u);
    int on = sc->contact_on && sc->contact_on[c] > 0.5;
    cairo_new_path(cr);
    cairo_arc(cr, x, y, rad, 0, 2 * PI);
    if (on) cairo_set_source_rgb(cr, force_rgb[0], force_rgb[1], force_rgb[2]);
    else cairo_set_source_rgba(cr, 1, 1, 1, 0.9);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, ink[0], ink[1], ink[2]);
    cairo_set_line_width(cr, 1.2 * u);
    cairo_stroke(cr);
  }
  if (!m->has_ground || !sc->contact_force || !sc->contact_on) return;
  for (int c = 0; c < m->ncontact; c++) {
    if (!(sc->contact_on[c] > 0.5)) continue;
    const double* f = &sc->contact_force[3 * c];
    double p[3], g[3], tip[3], x0, y0, x1, y1;
    contact_centre(r, sc->kin, c, p);
    onto_ground(m, p, g);
    for (int i = 0; i < 3; i++) tip[i] = g[i] + r->force_scale * f[i];
    render_project(r, g, &x0, &y0);
    render_project(r, tip, &x1, &y1);
    draw_arrow(cr, x0, y0, x1, y1, u);
  }
}

// the arrows' scale: a bar of force_ref newtons, at the bottom left (above the ring legend)
static void draw_force_legend(render* r, double u, double x, double y) {
  cairo_t* cr = r->cr;
  double len = r->force_ref * r->force_scale * r->px_per_m;
  draw_arrow(cr, x, y - 4 * u, x + len, y - 4 * u, u);
  char text[96], ref[24], scale[24];
  snprintf(ref, sizeof ref, "%g N", r->force_ref);
  double cm = 100 * r->force_scale;
  if (cm >= 0.1) snprintf(scale, sizeof scale, "%g cm/N", cm);
  else snprintf(scale, sizeof scale, "%g mm/kN", 1e6 * r->force_scale);
  snprintf(text, sizeof text, "ground force: arrow %s (%s)", ref, scale);
  ov_font(cr, 11 * u, 0);
  ov_text(cr, x + len + 6 * u, y, 0, text, ink, 3 * u);
}

// the panel: each column's name, value and trace over the last PANEL_TRACE_S seconds
static void draw_panel(render* r, const render_scene* sc, double u) {
  cairo_t* cr = r->cr;
  int np = r->npanel, stride = np + 1;
  // this frame into the trace; time going back (another run, a reset data) starts it again
  if (r->trace_n > 0) {
    int last = (r->trace_head + r->trace_n - 1) % TRACE_CAP;
    if (sc->time < r->trace[stride * last]) r->trace_n = 0;
  }
  int slot = (r->trace_head + r->trace_n) % TRACE_CAP;
  if (r->trace_n == TRACE_CAP) r->trace_head = (r->trace_head + 1) % TRACE_CAP;
  else r->trace_n++;
  r->trace[stride * slot] = sc->time;
  for (int k = 0; k < np; k++) r->trace[stride * slot + 1 + k] = sc->panel ? sc->panel[k] : 0.0;
  while (r->trace_n > 1 && r->trace[stride * r->trace_head] < sc->time - PANEL_TRACE_S - 1e-9) {
    r->trace_head = (r->trace_head + 1) % TRACE_CAP;
    r->trace_n--;
  }
  double pw = 190 * u, rh = 52 * u, x0 = r->w - pw - 8 * u, y0 = 8 * u;
  cairo_rectangle(cr, x0, y0, pw, rh * np + 18 * u);
  cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.75, 0.75, 0.73);
  cairo_set_line_width(cr, 1);
  cairo_stroke(cr);
  char text[160];
  for (int k = 0; k < np; k++) {
    double ry = y0 + 4 * u + k * rh;
    ov_font(cr, 11 * u, 0);
    ov_text(cr, x0 + 6 * u, ry + 12 * u, 0, r->pname[k], ink_soft, 0);
    double v = sc->panel ? sc->panel[k] : 0.0;
    snprintf(text, sizeof text, "%.4g %s", fabs(v) < 5e-324 ? 0.0 : v, r->punit[k]);
    ov_font(cr, 12 * u, 1);
    ov_text(cr, x0 + pw - 6 * u, ry + 12 * u, 1, text, ink, 0);
    // the trace: this column's range over the window, time to the right ending now
    double lo = INFINITY, hi = -INFINITY;
    for (int j = 0; j < r->trace_n; j++) {
      double y = r->trace[stride * ((r->trace_head + j) % TRACE_CAP) + 1 + k];
      lo = fmin(lo, y);
      hi = fmax(hi, y);
    }
    if (!(hi - lo > 1e-12 * fmax(1.0, fabs(hi)))) {
      lo -= 0.5;
      hi += 0.5;
    }
    double tx = x0 + 6 * u, tw = pw - 12 * u, ty = ry + 18 * u, th = rh - 24 * u;
    cairo_rectangle(cr, tx, ty, tw, th);
    cairo_set_source_rgb(cr, 0.95, 0.95, 0.93);
    cairo_fill(cr);
    for (int j = 0; j < r->trace_n; j++) {
      const double* e = &r->trace[stride * ((r->trace_head + j) % TRACE_CAP)];
      double x = tx + tw * (1.0 - (sc->time - e[0]) / PANEL_TRACE_S), y = ty + th * (hi - e[1 + k]) / (hi - lo);
      if (j) cairo_line_to(cr, x, y);
      else cairo_move_to(cr, x, y);
    }
    cairo_set_source_rgb(cr, 0.10, 0.30, 0.70);
    cairo_set_line_width(cr, 1.5 * u);
    cairo_stroke(cr);
  }
  ov_font(cr, 10 * u, 0);
  snprintf(text, sizeof text, "traces: the last %.0f s", PANEL_TRACE_S);
  ov_text(cr, x0 + 6 * u, y0 + rh * np + 14 * u, 0, text, ink_soft, 0);
}

const double* render_label_boxes(const render* r) { return r->labels ? r->label_box : NULL; }

static void draw_overlay(render* r, const render_scene* sc) {
  double u = r->h / 480.0;  // sizes are for 480 rows, and scale with the frame
  if (u < 0.5) u = 0.5;
  if (r->m->ncontact > 0) draw_contacts(r, sc, u);
  if (sc->afferent && r->afferent[0]) draw_rings(r, sc, u);
  if (r->labels) draw_labels(r, u);
  if (sc->show_time) {
    char text[48];
    snprintf(text, sizeof text, "t = %.3f s", sc->time);
    ov_font(r->cr, 18 * u, 0);
    ov_text(r->cr, 12 * u, 28 * u, 0, text, ink, 0);
    draw_colour_bar(r, u, 14 * u, 60 * u, 14 * u, 110 * u);
  }
  int rings = sc->afferent && r->afferent[0];
  if (rings) draw_ring_legend(r, u, 12 * u, r->h - 12 * u);
  // the arrows' scale where there are forces to draw (a still pose has none)
  if (r->m->has_ground && sc->contact_force) draw_force_legend(r, u, 12 * u, r->h - (rings ? 34 : 12) * u);
  if (r->npanel > 0) draw_panel(r, sc, u);
}

const uint8_t* render_frame(render* r, const render_scene* sc) {
  OSMesaMakeCurrent(r->ctx, r->pixels, GL_UNSIGNED_BYTE, r->w, r->h);
  glViewport(0, 0, r->w, r->h);
  glClearColor(0.96f, 0.96f, 0.94f, 1.0f);  // background
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glMatrixMode(GL_PROJECTION);
  glLoadMatrixd(r->P);
  glMatrixMode(GL_MODELVIEW);
  glLoadMatrixd(r->V);
  // a grid behind the plane, and a ground line across the bottom of the view
  glDisable(GL_LIGHTING);
  glEnable(GL_DEPTH_TEST);
  double span, step;
  grid_extent(r, &span, &step);
  const double* tg = r->cam.target;
  double back = -3.0 * r->muscle_lift;
  glLineWidth(1.0f);
  glColor3f(0.88f, 0.88f, 0.86f);
  glBegin(GL_LINES);
  // at most GRID_LINES lines each way: a step below the coordinates' resolution would
  // otherwise never move g (the camera loader refuses such views; this keeps a frame finite)
  int lines = 0;
  for (double g = floor((tg[0] - span) / step) * step; g <= tg[0] + span && lines < GRID_LINES; g += step, lines++) {
    glVertex3d(g, tg[1] - span, back);
    glVertex3d(g, tg[1] + span, back);
  }
  lines = 0;
  for (double g = floor((tg[1] - span) / step) * step; g <= tg[1] + span && lines < GRID_LINES; g += step, lines++) {
    glVertex3d(tg[0] - span, g, back);
    glVertex3d(tg[0] + span, g, back);
  }
  glEnd();
  if (r->m->has_ground) draw_ground(r, sc->time, span, back);
  else {
    // no ground in the model: a line across the bottom of the view stands for one
    glLineWidth(3.0f);
    glColor3f(0.45f, 0.43f, 0.40f);
    glBegin(GL_LINES);
    double gy = floor((tg[1] - (r->cam.ortho > 0 ? r->cam.ortho : 1.0) * 0.92) / step) * step;
    glVertex3d(tg[0] - span, gy, back);
    glVertex3d(tg[0] + span, gy, back);
    glEnd();
  }
  // lit solids
  glEnable(GL_LIGHTING);
  glEnable(GL_LIGHT0);
  glEnable(GL_NORMALIZE);
  glEnable(GL_COLOR_MATERIAL);
  glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  glShadeModel(GL_SMOOTH);
  glMatrixMode(GL_MODELVIEW);
  glPushMatrix();
  glLoadIdentity();
  const GLfloat light_dir[4] = {-0.4f, 0.6f, 1.0f, 0.0f}, amb[4] = {0.35f, 0.35f, 0.35f, 1}, dif[4] = {0.75f, 0.75f, 0.75f, 1};
  glLightfv(GL_LIGHT0, GL_POSITION, light_dir);
  glLightfv(GL_LIGHT0, GL_AMBIENT, amb);
  glLightfv(GL_LIGHT0, GL_DIFFUSE, dif);
  glPopMatrix();
  glEnableClientState(GL_VERTEX_ARRAY);
  glEnableClientState(GL_NORMAL_ARRAY);
  glColor3f(0.86f, 0.80f, 0.68f);  // bone
  int root = r->m->support_body;  // the fixed root, or the root on a sled (body 0 is then the world)
  draw_bodies(r, sc->kin, 1, r->m->nbody, root);
  draw_joints(r, sc->kin);
  draw_muscles(r, sc);
  // the root (a trunk, a pelvis: often a box around the shoulder or hip) last and translucent,
  // without writing depth: the muscles' origins and the proximal joint show through it
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_FALSE);  // alpha stays 1: cairo's pixels are premultiplied
  glDepthMask(GL_FALSE);
  glColor4f(0.86f, 0.80f, 0.68f, 0.35f);
  draw_bodies(r, sc->kin, root, r->m->nbody > root ? root + 1 : root, -1);
  glDepthMask(GL_TRUE);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glDisable(GL_BLEND);
  glDisableClientState(GL_VERTEX_ARRAY);
  glDisableClientState(GL_NORMAL_ARRAY);
  glFinish();
  cairo_surface_t* cs = cairo_get_target(r->cr);
  cairo_surface_mark_dirty(cs);
  cairo_save(r->cr);
  draw_overlay(r, sc);
  cairo_restore(r->cr);
  cairo_surface_flush(cs);
  // ARGB32 words to RGBA bytes, alpha opaque: whole words, so that the loop vectorises
  const uint32_t* src = (const uint32_t*)(const void*)r->pixels;
  uint32_t* dst = (uint32_t*)(void*)r->rgba;
  size_t n = (size_t)r->w * (size_t)r->h;
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
  for (size_t k = 0; k < n; k++) dst[k] = (src[k] << 8) | 0xffu;
#else
  for (size_t k = 0; k < n; k++) {
    uint32_t v = src[k];
    dst[k] = 0xff000000u | ((v & 0xffu) << 16) | (v & 0xff00u) | ((v >> 16) & 0xffu);
  }
#endif
  return r->rgba;
}
