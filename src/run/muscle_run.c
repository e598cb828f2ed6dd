// muscle_run.c - drive one musculotendon unit from a table (sinew muscle).
#include "muscle_run.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static const char* const known_columns[] = {"t", "u", "fes_amp", "fes_rate", "fenv", "lmt", "lce", NULL};

int muscle_drive_resolve(const csv_table* t, const vm_model* m, int i, muscle_drive* d, diag* err) {
  memset(d, 0, sizeof *d);
  d->table = t;
  int header = 1;  // the header is the first non-comment line; rows carry their own lines
  for (int k = 0; k < t->ncol; k++) {
    int ok = 0;
    for (const char* const* p = known_columns; *p && !ok; p++) ok = !strcmp(*p, t->name[k]);
    if (!ok)
      return diag_set(err, t->file, header, "unknown column '%s' (expected t, one of u | fes_amp,fes_rate | fenv, and one of lmt | lce)",
                      t->name[k]);
  }
  d->col_t = csv_col(t, "t");
  if (d->col_t < 0) return diag_set(err, t->file, header, "missing column 't'");
  int cu = csv_col(t, "u"), ca = csv_col(t, "fes_amp"), cr = csv_col(t, "fes_rate"), cf = csv_col(t, "fenv");
  int nact = (cu >= 0) + (ca >= 0 || cr >= 0) + (cf >= 0);
  if (nact != 1)
    return diag_set(err, t->file, header, "%s activation column: give exactly one of 'u', 'fes_amp' with 'fes_rate', or 'fenv'",
                    nact ? "more than one" : "missing");
  if ((ca >= 0) != (cr >= 0))
    return diag_set(err, t->file, header, "missing column '%s': FES needs both 'fes_amp' and 'fes_rate'", ca >= 0 ? "fes_rate" : "fes_amp");
  int cl = csv_col(t, "lmt"), cc = csv_col(t, "lce");
  if ((cl >= 0) + (cc >= 0) != 1)
    return diag_set(err, t->file, header, "%s length column: give exactly one of 'lmt' (path) or 'lce' (fascicle clamped)",
                    cl >= 0 ? "more than one" : "missing");
  if (csv_check_increasing(t, d->col_t, err)) return -1;
  d->col_rate = -1;
  if (cu >= 0) {
    if (m->recruitment[i] == VM_RECRUIT_FES)
      return diag_set(err, t->file, header, "column 'u': this muscle has recruitment=\"fes\"; drive it with 'fes_amp' and 'fes_rate'");
    d->col_act = cu;
    d->drive = VM_DRIVE_EXCITATION;
    if (csv_check_range(t, cu, 0.0, 1.0, err)) return -1;
  } else if (ca >= 0) {
    if (m->recruitment[i] != VM_RECRUIT_FES)
      return diag_set(err, t->file, header, "column 'fes_amp': FES drive needs a muscle with recruitment=\"fes\"");
    d->col_act = ca;
    d->col_rate = cr;
    d->drive = VM_DRIVE_FES;
    if (csv_check_range(t, ca, 0.0, 1.0, err) || csv_check_range(t, cr, 0.0, 1000.0, err)) return -1;
  } else {
    d->col_act = cf;
    d->drive = VM_DRIVE_FENV;
    if (csv_check_range(t, cf, 0.0, 10.0, err)) return -1;
  }
  d->clamped = cc >= 0;
  d->col_len = d->clamped ? cc : cl;
  if (csv_check_range(t, d->col_len, 1e-9, 100.0, err)) return -1;
  return 0;
}

// value of column c at time tt in row segment r (t_r <= tt <= t_r+1), and its slope. Not
// csv_interp: the step loop owns the segment, so a step that ends on a row time (to rounding)
// keeps that row's segment instead of re-deciding it from tt.
// column c at tau seconds after the table's first time (base), inside row segment r: times
// relative to the first row keep a drive in Unix-epoch seconds at full resolution
static double lerp(const csv_table* t, int ct, int c, int r, double tau, double base, double* slope) {
  if (r + 1 >= t->nrow) {
    *slope = 0.0;
    return csv_at(t, t->nrow - 1, c);
  }
  double t0 = csv_at(t, r, ct) - base, t1 = csv_at(t, r + 1, ct) - base;
  double v0 = csv_at(t, r, c), v1 = csv_at(t, r + 1, c);
  *slope = (v1 - v0) / (t1 - t0);
  return v0 + *slope * (tau - t0);
}

// per fibre group: PCSA-weighted means over its units (a continuous muscle has one unit)
static void group_means(const vm_model* m, const vm_data* d, int g, double* out) {
  double w = 0, fenv = 0, feff = 0, af = 0, y = 0, s = 0;
  for (int u = m->group_unit_adr[g]; u < m->group_unit_adr[g] + m->group_unit_num[g]; u++) {
    double p = m->unit_pcsa[u];
    w += p;
    fenv += p * d->f_env[u];
    feff += p * d->f_eff[u];
    af += p * d->af[u];
    y += p * d->yield[u];
    s += p * d->sag[u];
  }
  out[0] = fenv / w;
  out[1] = feff / w;
  out[2] = af / w;
  out[3] = y / w;
  out[4] = s / w;
}

static int has_yield(const vm_fibre_type* t) { return t->cy != 0.0; }
static int has_sag(const vm_fibre_type* t) { return t->as1 != 1.0 || t->as2 != 1.0; }

static void write_header(const vm_model* m, int i, csv_writer* w) {
  static const char* const base[] = {"t", "lmt", "lce", "vce", "ace", "lce_norm", "vce_norm", "force", "force_norm"};
  for (size_t k = 0; k < sizeof base / sizeof base[0]; k++) csv_header(w, base[k]);
  char name[VM_NAME_MAX + 8];
  for (int g = m->group_adr[i]; g < m->group_adr[i] + m->group_num[i]; g++) {
    const vm_fibre_type* t = &m->type[m->group_type[g]];
    static const char* const field[] = {"fenv", "feff", "af", "y", "s"};
    for (int k = 0; k < 5; k++) {
      if ((k == 3 && !has_yield(t)) || (k == 4 && !has_sag(t))) continue;
      snprintf(name, sizeof name, "%s.%s", t->name, field[k]);
      csv_header(w, name);
    }
  }
  if (m->recruitment[i] == VM_RECRUIT_CONTINUOUS) csv_header(w, "u_eff");
  csv_end_row(w);
}

static void write_row(const vm_model* m, int i, const vm_data* d, double t, csv_writer* w, int clamped) {
  double l0 = m->l0[i];
  double lmt = clamped ? d->lce[i] * m->cos_penn[i] + vm_tendon_length(m, i, d->force[i] * m->cos_penn[i]) : d->lmt[i];
  double row[] = {t, lmt, d->lce[i], d->vce[i], d->ace[i], d->lce[i] / l0, d->vce[i] / l0, d->force[i], d->force[i] / m->f0[i]};
  for (size_t k = 0; k < sizeof row / sizeof row[0]; k++) csv_value(w, row[k]);
  for (int g = m->group_adr[i]; g < m->group_adr[i] + m->group_num[i]; g++) {
    const vm_fibre_type* ty = &m->type[m->group_type[g]];
    double v[5];
    group_means(m, d, g, v);
    for (int k = 0; k < 5; k++) {
      if ((k == 3 && !has_yield(ty)) || (k == 4 && !has_sag(ty))) continue;
      csv_value(w, v[k]);
    }
  }
  if (m->recruitment[i] == VM_RECRUIT_CONTINUOUS) csv_value(w, d->u_eff[i]);
  csv_end_row(w);
}

// event times (seconds since the first row) closer than this are one event (rounding of
// k dt against row times)
static int same_time(double a, double b) { return fabs(a - b) <= 1e-12 * (1.0 + fabs(a) + fabs(b)); }

int muscle_run(const vm_model* m, int i, const char* name, const muscle_drive* dr, double dt,
               double out_dt, int path, csv_writer* w, diag* err, int (*progress)(double, void*), void* user) {
  const csv_table* t = dr->table;
  vm_data* d = vm_data_new(m);
  if (!d) return diag_set(err, "", 0, "out of memory");
  if (path >= 0 && vm_data_set_path(m, d, path)) {
    vm_data_free(d);
    return diag_set(err, "", 0, "muscle-core path %d is not available", path);
  }
  const double t0 = csv_at(t, 0, dr->col_t), t_end = csv_at(t, t->nrow - 1, dr->col_t);
  const long nout = (long)floor((t_end - t0) / out_dt + 1e-9) + 1;
  const double l0 = m->l0[i];
  d->drive[i] = dr->drive;
  d->clamped[i] = dr->clamped;
  int rc = 0, r = 0;
  double slope;

  // inputs over the step starting tt seconds after the first row, inside row segment r
  // (every time in the loop is relative to t0; rows print t0 + tt)
  #define SET_INPUTS(tt)                                                                     \
    do {                                                                                     \
      d->excitation[i] = lerp(t, dr->col_t, dr->col_act, r, (tt), t0, &slope);                   \
      d->excitation_rate[i] = slope;                                                         \
      d->fes_rate[i] = dr->col_rate >= 0 ? lerp(t, dr->col_t, dr->col_rate, r, (tt), t0, &slope) : 0.0; \
      double len_ = lerp(t, dr->col_t, dr->col_len, r, (tt), t0, &slope);                        \
      if (dr->clamped) { d->lce[i] = len_; d->vce[i] = slope; }                              \
      else { d->lmt[i] = len_; d->vmt[i] = slope; }                                          \
    } while (0)

  write_header(m, i, w);
  // initial state: rest, passive equilibrium at the first row (VM convention)
  SET_INPUTS(0.0);
  vm_rest(m, d, i);
  if (!dr->clamped) {
    if (vm_equilibrate(m, d, i)) {
      rc = 1;
      diag_set(err, t->file, t->line[0], "t=%.15g s: muscle '%s': path length %.6g m has no passive equilibrium", t0, name, d->lmt[i]);
    }
  } else {
    d->force[i] = m->f0[i] * vm_pe1(&m->passive, d->lce[i] / l0, m->lmax[i], d->vce[i] / l0);
  }
  if (rc == 0) write_row(m, i, d, t0, w, dr->clamped);
  long kstep = 0, kout = 1;
  double tt = 0.0;
  const double span = t_end - t0;
  long total_steps = (long)ceil(span / dt), done_steps = 0;
  while (rc == 0 && kout < nout) {
    double next_step = (double)(kstep + 1) * dt;
    double next_out = (double)kout * out_dt;
    double next_row = r + 1 < t->nrow ? csv_at(t, r + 1, dr->col_t) - t0 : span;
    double tn = fmin(fmin(next_step, next_out), next_row);
    SET_INPUTS(tt);
    // the valid path range (issue contract): lce = 0.5 L0 passive up to lmt_max
    double len_now = dr->clamped ? d->lce[i] : d->lmt[i];
    double lo = dr->clamped ? 0.5 * l0 : m->lmt_min[i], hi = dr->clamped ? m->l_limit[i] * l0 : m->lmt_max[i];
    if (len_now < lo * (1 - 1e-9) || len_now > hi * (1 + 1e-9)) {
      char x[DIAG_NUM_SIZE], xl[DIAG_NUM_SIZE], xh[DIAG_NUM_SIZE];
      diag_set(err, t->file, t->line[r], "t=%.15g s: muscle '%s': %s %s m is outside the valid range [%s, %s] m",
               t0 + tt, name, dr->clamped ? "fascicle length lce" : "path length lmt", diag_num(len_now, x),
               diag_num(lo, xl), diag_num(hi, xh));
      rc = 1;
      break;
    }
    int bad = tn > tt ? vm_step(m, d, tn - tt) : 0;
    if (bad) {
      diag_set(err, t->file, t->line[r], "t=%.15g s: muscle '%s': numerical failure, fascicle length %.6g L0, force %.6g N",
               t0 + tn, name, d->lce[i] / l0, d->force[i]);
      rc = 1;
      break;
    }
    tt = tn;
    if (same_time(tt, next_step) || tt > next_step) {
      kstep++;
      done_steps++;
      if (progress && (done_steps & 0xfff) == 0 && progress((double)done_steps / (double)total_steps, user)) {
        rc = 2;
        break;
      }
    }
    if (same_time(tt, next_row) || tt > next_row) r++;
    if (same_time(tt, next_out) || tt > next_out) {
      write_row(m, i, d, t0 + next_out, w, dr->clamped);
      kout++;
    }
  }
  #undef SET_INPUTS
  vm_data_free(d);
  return rc;
}
