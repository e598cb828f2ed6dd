// limb_inputs.c - excitation, fusimotor, joint-angle and spindle drive tables, checked once.
#include "sinew/units.h"
#include "limb_inputs.h"

#include <stdlib.h>
#include <string.h>

#define DEG SINEW_DEG

static int first_column_t(const csv_table* t, const char* path, diag* err) {
  int ct = csv_col(t, "t");
  if (ct != 0) return diag_set(err, path, 1, "%s column 't' (it must come first)", ct < 0 ? "missing" : "misplaced");
  return csv_check_increasing(t, 0, err);
}

int limb_excitation_load(limb_excitation* e, const char* path, const limb_model* m, const csv_poll* poll,
                        diag* err) {
  memset(e, 0, sizeof *e);
  int rc = csv_load_poll(path, &e->t, poll, err);
  if (rc) return rc;
  e->loaded = 1;
  if (first_column_t(&e->t, path, err)) return -1;
  e->muscle_of_col = calloc((size_t)e->t.ncol, sizeof(int));
  if (!e->muscle_of_col) return diag_set(err, path, 0, "out of memory");
  e->muscle_of_col[0] = -1;
  for (int c = 1; c < e->t.ncol; c++) {
    int i = limb_muscle(m, e->t.name[c]);
    if (i < 0) return diag_set(err, path, 1, "column '%s': %s has no muscle of that name", e->t.name[c], m->file);
    e->muscle_of_col[c] = i;
    if (csv_check_range(&e->t, c, 0.0, 1.0, err)) return -1;
  }
  return 0;
}

void limb_excitation_free(limb_excitation* e) {
  if (e->loaded) csv_free(&e->t);
  free(e->muscle_of_col);
  memset(e, 0, sizeof *e);
}

void limb_excitation_at(limb_excitation* e, double tt, double* value, double* rate, int nmuscle) {
  for (int i = 0; i < nmuscle; i++) {
    value[i] = 0.0;
    if (rate) rate[i] = 0.0;
  }
  if (!e->loaded) return;
  for (int c = 1; c < e->t.ncol; c++) {
    double slope, v = csv_interp(&e->t, 0, c, tt, &e->row, &slope);
    int i = e->muscle_of_col[c];
    value[i] = v;
    if (rate) rate[i] = slope;
  }
}

double limb_excitation_end(const limb_excitation* e) { return e->loaded ? csv_at(&e->t, e->t.nrow - 1, 0) : 0.0; }

int limb_fusimotor_load(limb_fusimotor* f, const char* path, const limb_model* m, const csv_poll* poll,
                        diag* err) {
  memset(f, 0, sizeof *f);
  int rc = csv_load_poll(path, &f->t, poll, err);
  if (rc) return rc;
  f->loaded = 1;
  if (first_column_t(&f->t, path, err)) return -1;
  f->muscle_of_col = calloc((size_t)f->t.ncol, sizeof(int));
  f->is_static = calloc((size_t)f->t.ncol, sizeof(int));
  if (!f->muscle_of_col || !f->is_static) return diag_set(err, path, 0, "out of memory");
  f->muscle_of_col[0] = -1;
  for (int c = 1; c < f->t.ncol; c++) {
    char name[CSV_NAME_MAX];
    snprintf(name, sizeof name, "%s", f->t.name[c]);
    char* dot = strrchr(name, '.');
    if (!dot || (strcmp(dot, ".gamma_dynamic") && strcmp(dot, ".gamma_static")))
      return diag_set(err, path, 1, "column '%s': expected <muscle>.gamma_dynamic or <muscle>.gamma_static", f->t.name[c]);
    f->is_static[c] = !strcmp(dot, ".gamma_static");
    *dot = '\0';
    int i = limb_muscle(m, name);
    if (i < 0) return diag_set(err, path, 1, "column '%s': %s has no muscle '%s'", f->t.name[c], m->file, name);
    f->muscle_of_col[c] = i;
    if (csv_check_range(&f->t, c, 0.0, 1000.0, err)) return -1;
  }
  return 0;
}

void limb_fusimotor_free(limb_fusimotor* f) {
  if (f->loaded) csv_free(&f->t);
  free(f->muscle_of_col);
  free(f->is_static);
  memset(f, 0, sizeof *f);
}

void limb_fusimotor_at(limb_fusimotor* f, double tt, double* gamma_dynamic, double* gamma_static) {
  if (!f->loaded) return;
  for (int c = 1; c < f->t.ncol; c++) {
    double slope, v = csv_interp(&f->t, 0, c, tt, &f->row, &slope);
    (f->is_static[c] ? gamma_static : gamma_dynamic)[f->muscle_of_col[c]] = v;
  }
}

int limb_kinematics_load(limb_kinematics* k, const char* path, const limb_model* m, const csv_poll* poll,
                        diag* err) {
  memset(k, 0, sizeof *k);
  int rc = csv_load_poll(path, &k->t, poll, err);
  if (rc) return rc;
  k->loaded = 1;
  if (first_column_t(&k->t, path, err)) return -1;
  // two layouts: <joint> columns in degrees (a table written by hand), or a run's
  // kinematics.csv, <joint>.q in radians (its <joint>.qd columns are read over: the rates are
  // the interpolation's, as for the other layout); one layout per file
  int rad = 0, deg = 0;
  for (int c = 1; c < k->t.ncol; c++) {
    const char* name = k->t.name[c];
    size_t len = strlen(name);
    char joint[LIMB_NAME_MAX];
    size_t jl = len > 3 && !strcmp(name + len - 3, ".qd") ? len - 3 : len > 2 && !strcmp(name + len - 2, ".q") ? len - 2 : 0;
    int suffix = jl > 0 && jl < sizeof joint;  // a name no joint can have is left to the check below
    if (suffix) {
      memcpy(joint, name, jl);
      joint[jl] = '\0';
    }
    if (suffix && limb_joint(m, joint) >= 0) rad = 1;
    else if (limb_joint(m, name) >= 0) deg = 1;
    else return diag_set(err, path, 1, "column '%s': %s has no joint of that name", name, m->file);
  }
  if (rad && deg)
    return diag_set(err, path, 1, "the table mixes <joint> columns (degrees) and <joint>.q columns (radians): use one");
  k->scale = rad ? 1.0 : DEG;
  k->col_of_joint = calloc((size_t)m->njoint + 1, sizeof(int));
  if (!k->col_of_joint) return diag_set(err, path, 0, "out of memory");
  for (int j = 0; j < m->njoint; j++) {
    char col[LIMB_NAME_MAX + 4];
    snprintf(col, sizeof col, rad ? "%s.q" : "%s", m->joint_name[j]);
    k->col_of_joint[j] = csv_col(&k->t, col);
    // a slide (a support's pelvis_x, pelvis_y) is in metres in either layout, and a table may
    // leave it out: it is then held at its initial value
    const int slide = m->joint_type[j] == LIMB_SLIDE;
    if (k->col_of_joint[j] < 0 && slide) continue;
    if (k->col_of_joint[j] < 0)
      return diag_set(err, path, 1, "missing column '%s' (every hinge needs one; slides are held at their init)", col);
    const double scale = slide ? 1.0 : k->scale;
    double lo = m->joint_lo[j] / scale, hi = m->joint_hi[j] / scale, slack = slide ? 1e-12 : rad ? 1e-9 * DEG : 1e-9;
    if (csv_check_range(&k->t, k->col_of_joint[j], lo - slack, hi + slack, err)) {
      size_t n = strlen(err->msg);
      snprintf(err->msg + n, sizeof err->msg - n,
               slide ? " (the joint's range, m)" : rad ? " (the joint's range, rad)" : " (the joint's range, deg)");
      return -1;
    }
  }
  if (k->t.nrow < 2) return diag_set(err, path, k->t.nrow ? k->t.line[0] : 1, "a replay needs at least two rows");
  return 0;
}

void limb_kinematics_free(limb_kinematics* k) {
  if (k->loaded) csv_free(&k->t);
  free(k->col_of_joint);
  memset(k, 0, sizeof *k);
}

void limb_kinematics_at(limb_kinematics* k, const limb_model* m, double tt, double* q, double* qd) {
  const csv_table* t = &k->t;
  while (k->row > 0 && csv_at(t, k->row, 0) > tt + 1e-12) k->row--;
  while (k->row + 2 < t->nrow && csv_at(t, k->row + 1, 0) <= tt + 1e-12) k->row++;
  double ta = csv_at(t, k->row, 0), tb = csv_at(t, k->row + 1, 0);
  for (int j = 0; j < m->njoint; j++) {
    if (k->col_of_joint[j] < 0) {  // a slide the table leaves out: held
      q[j] = m->joint_init[j];
      if (qd) qd[j] = 0.0;
      continue;
    }
    const double scale = m->joint_type[j] == LIMB_SLIDE ? 1.0 : k->scale;
    double a = csv_at(t, k->row, k->col_of_joint[j]) * scale, b = csv_at(t, k->row + 1, k->col_of_joint[j]) * scale;
    double rate = (b - a) / (tb - ta);
    q[j] = a + rate * (tt - ta);
    if (qd) qd[j] = rate;
  }
}

int limb_kinematics_line(const limb_kinematics* k) { return k->t.line[k->row]; }

int limb_perturb_load(limb_perturb* p, const char* path, const limb_model* m, const csv_poll* poll,
                        diag* err) {
  memset(p, 0, sizeof *p);
  int rc = csv_load_poll(path, &p->t, poll, err);
  if (rc) return rc;
  p->loaded = 1;
  if (first_column_t(&p->t, path, err)) return -1;
  p->joint_of_col = calloc((size_t)p->t.ncol, sizeof(int));
  if (!p->joint_of_col) return diag_set(err, path, 0, "out of memory");
  p->joint_of_col[0] = -1;
  for (int c = 1; c < p->t.ncol; c++) {
    char name[CSV_NAME_MAX];
    snprintf(name, sizeof name, "%s", p->t.name[c]);
    char* dot = strrchr(name, '.');
    if (!dot || strcmp(dot, ".torque"))
      return diag_set(err, path, 1, "column '%s': expected <joint>.torque [N m]", p->t.name[c]);
    *dot = '\0';
    int j = limb_joint(m, name);
    if (j < 0) return diag_set(err, path, 1, "column '%s': %s has no joint '%s'", p->t.name[c], m->file, name);
    p->joint_of_col[c] = j;
    // a bound that keeps the bodies finite: far beyond any limb's muscles
    if (csv_check_range(&p->t, c, -1e4, 1e4, err)) return -1;
  }
  return 0;
}

void limb_perturb_free(limb_perturb* p) {
  if (p->loaded) csv_free(&p->t);
  free(p->joint_of_col);
  memset(p, 0, sizeof *p);
}

void limb_perturb_at(limb_perturb* p, double tt, double* torque, int njoint) {
  for (int j = 0; j < njoint; j++) torque[j] = 0.0;
  if (!p->loaded) return;
  if (tt < csv_at(&p->t, 0, 0) || tt > csv_at(&p->t, p->t.nrow - 1, 0)) return;
  for (int c = 1; c < p->t.ncol; c++) {
    double slope;
    torque[p->joint_of_col[c]] = csv_interp(&p->t, 0, c, tt, &p->row, &slope);
  }
}

int spindle_drive_resolve(const csv_table* t, spindle_drive* d, diag* err) {
  static const char* const known[] = {"t", "l", "v", "a", "gamma_dynamic", "gamma_static"};
  memset(d, 0, sizeof *d);
  d->table = t;
  for (int k = 0; k < t->ncol; k++) {
    int ok = 0;
    for (size_t j = 0; j < sizeof known / sizeof known[0]; j++) ok |= !strcmp(t->name[k], known[j]);
    if (!ok) return diag_set(err, t->file, 1, "unknown column '%s' (t, l, v, a, gamma_dynamic, gamma_static)", t->name[k]);
  }
  d->col_t = csv_col(t, "t");
  d->col_l = csv_col(t, "l");
  d->col_v = csv_col(t, "v");
  d->col_a = csv_col(t, "a");
  d->col_gd = csv_col(t, "gamma_dynamic");
  d->col_gs = csv_col(t, "gamma_static");
  if (first_column_t(t, t->file, err)) return -1;
  if (d->col_l < 0) return diag_set(err, t->file, 1, "missing column 'l' (fascicle length in L0)");
  if ((d->col_v >= 0) != (d->col_a >= 0)) return diag_set(err, t->file, 1, "give both 'v' and 'a', or neither");
  if (csv_check_range(t, d->col_l, 0.5, 1.8, err)) return -1;
  if (d->col_v >= 0 && (csv_check_range(t, d->col_v, -1e3, 1e3, err) || csv_check_range(t, d->col_a, -1e6, 1e6, err)))
    return -1;
  if (d->col_gd >= 0 && csv_check_range(t, d->col_gd, 0.0, 1000.0, err)) return -1;
  if (d->col_gs >= 0 && csv_check_range(t, d->col_gs, 0.0, 1000.0, err)) return -1;
  return 0;
}
