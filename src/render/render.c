// render.c - off-screen frames of a limb with OSMesa (Mesa's llvmpipe, fixed-function GL).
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

#define PI 3.14159265358979323846
#define SLICES 18                // around a cylinder or sphere
#define STACKS 10                // pole to pole on a sphere
#define MAX_POLY 512             // points of one muscle's drawn path
#define GRID_LINES 200           // of the background grid, each way (span / step is at most 80)

struct render {
  const limb_model* m;
  render_camera cam;
  int w, h;
  OSMesaContext ctx;
  uint8_t* pixels;               // RGBA, row 0 at the top                          (w x h x 4)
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
};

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
  r->fascicle_r = calloc((size_t)m->nmuscle + 1, sizeof(double));
  build_meshes(r);
  r->ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, NULL);
  if (!r->pixels || !r->fascicle_r || !r->sphere || !r->cylinder || !r->ball || !r->ctx ||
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
  return r;
}

void render_free(render* r) {
  if (!r) return;
  if (r->ctx) {
    // unbind first: Mesa frees the context's framebuffer only when it is no longer current
    OSMesaMakeCurrent(NULL, NULL, 0, 0, 0);
    OSMesaDestroyContext(r->ctx);
  }
  free(r->pixels);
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

static void draw_bodies(render* r, const limb_kin* k) {
  const limb_model* m = r->m;
  glColor3f(0.86f, 0.80f, 0.68f);  // bone
  for (int b = 0; b < m->nbody; b++) {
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
  // joints: dark spheres at the hinges, in front of the bones
  glColor3f(0.22f, 0.22f, 0.25f);
  for (int b = 1; b < m->nbody; b++) {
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
    double f0 = 0.25 * lt, f1 = f0 + lf;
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
  double span = r->cam.ortho > 0 ? r->cam.ortho * 2.2 * r->w / r->h : 2.0;
  double step = pow(10.0, floor(log10(span / 4)));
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
  glLineWidth(3.0f);
  glColor3f(0.45f, 0.43f, 0.40f);
  glBegin(GL_LINES);
  double gy = floor((tg[1] - (r->cam.ortho > 0 ? r->cam.ortho : 1.0) * 0.92) / step) * step;
  glVertex3d(tg[0] - span, gy, back);
  glVertex3d(tg[0] + span, gy, back);
  glEnd();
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
  draw_bodies(r, sc->kin);
  draw_muscles(r, sc);
  glDisableClientState(GL_VERTEX_ARRAY);
  glDisableClientState(GL_NORMAL_ARRAY);
  glFinish();
  if (sc->show_time) {
    char text[32];
    snprintf(text, sizeof text, "t = %.3f s", sc->time);
    int scale = r->h >= 360 ? 2 : 1;
    static const uint8_t ink[3] = {30, 30, 30};
    render_text(r->pixels, r->w, r->h, 8 * scale, 8 * scale, scale, text, ink);
  }
  return r->pixels;
}
