// drive_run.c - the drive-table experiments of the public API: one musculotendon unit
// (sinew_muscle_run, `sinew muscle`) and one spindle (sinew_spindle_run, `sinew spindle`)
// driven by a CSV table, their outputs staged (complete or not at all).
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sinew/sinew.h"

#include "csv.h"
#include "diag.h"
#include "limb_inputs.h"
#include "muscle_load.h"
#include "muscle_run.h"
#include "sinew/spindle.h"
#include "stage.h"
#include "steps.h"
#include "vm.h"

static diag* D(sinew_error* e) { return (diag*)e; }

// the table reads poll the caller's progress with 0 done (csv_load_poll's stop)
typedef struct load_poll {
  sinew_progress progress;
  void* user;
} load_poll;

static int load_stop(void* user) {
  const load_poll* p = user;
  return p->progress(0.0, p->user);
}

// Load a drive table, polling progress: 0; 2 bad input; 3 stopped.
static int load_drive(const char* path, csv_table* t, sinew_progress progress, void* user, sinew_error* err) {
  load_poll lp = {progress, user};
  csv_poll poll = {load_stop, &lp};
  int rc = csv_load_poll(path, t, progress ? &poll : NULL, D(err));
  return rc == 0 ? 0 : rc == CSV_STOPPED ? 3 : 2;
}

// Stage out (NULL or "-": stdout) for a CSV: 0; 2 cannot be created (bad usage); 1 no memory.
static int open_out(out_stage** st, csv_writer* w, const char* out, sinew_error* err) {
  *st = out_stage_new();
  if (!*st) return diag_set(D(err), "", 0, "out of memory"), 1;
  return csv_writer_open(w, *st, out, D(err)) ? 2 : 0;
}

// Close the writer and move the file into place: 0, or 1 with err.
static int commit_out(out_stage* st, csv_writer* w, sinew_error* err) {
  return csv_writer_close(w, D(err)) || out_stage_commit(st, D(err)) ? 1 : 0;
}

// the steps over a drive's span within every run's bounds, else -1 with err naming the drive
// (its span is at fault)
static int span_check(double dt, double out_dt, double span, const char* drive, sinew_error* err) {
  if (!steps_check(dt, out_dt, span, 1, NULL, NULL, D(err))) return 0;
  if (err) snprintf(err->file, sizeof err->file, "%s", drive);
  return -1;
}

int sinew_muscle_run(const sinew_muscle_run_options* o, sinew_muscle_run_result* res, sinew_error* err) {
  if (res) memset(res, 0, sizeof *res);
  if (!o || !o->muscle || !o->drive)
    return diag_set(D(err), "", 0, "muscle run: no %s given (NULL)", !o ? "options" : !o->muscle ? "muscle file" : "drive table"), 2;
  const double dt = o->dt == 0 ? 1e-3 : o->dt, out_dt = o->out_dt == 0 ? 1e-3 : o->out_dt;  // NaN, < 0: refused
  if (steps_check(dt, out_dt, 0.0, 1, NULL, NULL, D(err))) return 2;
  int path = o->path && *o->path ? vm_path_find(o->path) : -1;
  if (o->path && *o->path && (path < 0 || !vm_path_available(path)))
    return diag_set(D(err), o->muscle, 0, "muscle-core path '%s' is %s", o->path,
                    path < 0 ? "unknown" : "not available on this CPU"), 2;
  fibre_table table;  // a few kB, on the stack: no state outlives the run
  vm_muscle_spec spec;
  char name[MUSCLE_NAME_MAX];
  if (muscle_file_load(o->muscle, &table, &spec, name, D(err))) return 2;
  vm_error ve;
  vm_model* m = vm_model_new(table.type, table.ntype, &table.passive, &spec, 1, &ve);
  if (!m)  // muscle_file_load already ran the same checks
    return diag_set(D(err), o->muscle, 0, "%s", ve.msg), 2;
  csv_table drive;
  int rc = load_drive(o->drive, &drive, o->progress, o->user, err);
  if (rc) {
    vm_model_free(m);
    return rc;
  }
  muscle_drive dr;
  double span = 0;
  if (muscle_drive_resolve(&drive, m, 0, &dr, D(err))) {
    rc = 2;
  } else {
    span = csv_at(&drive, drive.nrow - 1, dr.col_t) - csv_at(&drive, 0, dr.col_t);
    if (span_check(dt, out_dt, span, o->drive, err)) rc = 2;
  }
  out_stage* st = NULL;
  csv_writer w;
  if (rc == 0) rc = open_out(&st, &w, o->out, err);
  if (rc == 0) {
    int run = muscle_run(m, 0, name, &dr, dt, out_dt, path, &w, D(err), o->progress, o->user);
    rc = run == 2 ? 3 : run ? 1 : commit_out(st, &w, err);
    csv_writer_close(&w, NULL);
    if (rc == 0 && res) {
      snprintf(res->name, sizeof res->name, "%s", name);
      res->span = span;
      res->f0 = m->f0[0];
      res->lmax = m->lmax[0];
    }
  }
  out_stage_free(st);
  csv_free(&drive);
  vm_model_free(m);
  return rc;
}

// column c at time tt (0 for an absent column); *row is the caller's sweep cursor
static double lerp_col(const csv_table* t, int c, double tt, int* row) {
  if (c < 0) return 0.0;
  double slope;
  return csv_interp(t, 0, c, tt, row, &slope);
}

static void spindle_header(csv_writer* w) {
  static const char* const fibre[] = {"bag1", "bag2", "chain"};
  static const char* const base[] = {"t", "l", "v", "a", "ia", "ii"};
  for (int k = 0; k < 6; k++) csv_header(w, base[k]);
  char name[32];
  for (int f = 0; f < SPINDLE_NFIBRE; f++) {
    static const char* const fields[] = {"act", "tension", "x", "ap_pri", "ap_sec"};
    for (int k = 0; k < (f == SPINDLE_BAG1 ? 4 : 5); k++) {
      snprintf(name, sizeof name, "%s.%s", fibre[f], fields[k]);
      csv_header(w, name);
    }
  }
  csv_end_row(w);
}

// The time loop: steps of dt split at the drive's rows and the output times, a row every
// out_dt. 0, or 3 stopped by progress.
static int spindle_loop(const csv_table* t, const spindle_drive* dr, double dt, double out_dt, csv_writer* w,
                        sinew_progress progress, void* user, long* rows) {
  const int cl = dr->col_l, cv = dr->col_v, ca = dr->col_a, cd = dr->col_gd, cs = dr->col_gs;
  const double t0 = csv_at(t, 0, 0), t_end = csv_at(t, t->nrow - 1, 0), hsm = 5e-3;
  spindle_params p = spindle_params_default();
  spindle_state s;
  spindle_out o;
  spindle_equilibrium(&p, csv_at(t, 0, cl), cd >= 0 ? csv_at(t, 0, cd) : 0, cs >= 0 ? csv_at(t, 0, cs) : 0, &s, &o);
  // times are kept relative to t0 (tau), so that a drive in Unix-epoch seconds keeps its
  // step and row times apart; rows print t0 + tau
  const double span = t_end - t0;
  const long nout = (long)floor(span / out_dt + 1e-9) + 1, nstep_est = (long)(span / dt) + 1;
  long kout = 0, kstep = 0;
  int r = 0, cursor = 0, rc = 0;  // r: the row segment of the step loop; cursor: for interpolation
  double tau = 0.0;
#define SAME(a, b) (fabs((a) - (b)) <= 1e-12 * (1 + fabs(a)))
  for (;;) {
    if (kout < nout && fabs(tau - (double)kout * out_dt) <= 1e-9 * (1 + tau)) {
      double tt = t0 + tau;
      double l = lerp_col(t, cl, tt, &cursor), v, a;
      if (cv >= 0) {
        v = lerp_col(t, cv, tt, &cursor);
        a = lerp_col(t, ca, tt, &cursor);
      } else {  // central differences of the interpolated length
        double lp = lerp_col(t, cl, tt + hsm, &cursor), lm = lerp_col(t, cl, tt - hsm, &cursor);
        v = (lp - lm) / (2 * hsm);
        a = (lp - 2 * l + lm) / (hsm * hsm);
      }
      double row[6] = {t0 + (double)kout * out_dt, l, v, a, o.ia, o.ii};
      for (int k = 0; k < 6; k++) csv_value(w, row[k]);
      for (int f = 0; f < SPINDLE_NFIBRE; f++) {
        double vals[5] = {o.act[f], o.tension[f], s.x[f], o.ap_pri[f], o.ap_sec[f]};
        for (int k = 0; k < (f == SPINDLE_BAG1 ? 4 : 5); k++) csv_value(w, vals[k]);
      }
      csv_end_row(w);
      kout++;
    }
    if (kout >= nout) break;
    if (progress && (kstep & 4095) == 0 && progress(fmin(1.0, (double)kstep / (double)nstep_est), user)) {
      rc = 3;
      break;
    }
    double next_step = (double)(kstep + 1) * dt, next_out = (double)kout * out_dt;
    while (r + 1 < t->nrow && csv_at(t, r + 1, 0) - t0 <= tau + 1e-12) r++;
    double next_row = r + 1 < t->nrow ? csv_at(t, r + 1, 0) - t0 : span;
    double tn = fmin(fmin(next_step, next_out), next_row);
    if (tn > tau) {
      spindle_step(&p, &s, lerp_col(t, cl, t0 + tn, &cursor), lerp_col(t, cd, t0 + tn, &cursor),
                   lerp_col(t, cs, t0 + tn, &cursor), tn - tau, &o);
      tau = tn;
    }
    if (SAME(tau, next_step) || tau > next_step) kstep++;
    if (SAME(tau, next_out)) tau = next_out;
  }
#undef SAME
  *rows = kout;
  return rc;
}

int sinew_spindle_run(const sinew_spindle_run_options* o, sinew_spindle_run_result* res, sinew_error* err) {
  if (res) memset(res, 0, sizeof *res);
  if (!o || !o->drive) return diag_set(D(err), "", 0, "spindle run: no %s given (NULL)", o ? "drive table" : "options"), 2;
  const double dt = o->dt == 0 ? 1e-3 : o->dt, out_dt = o->out_dt == 0 ? 1e-3 : o->out_dt;  // NaN, < 0: refused
  if (steps_check(dt, out_dt, 0.0, 1, NULL, NULL, D(err))) return 2;
  csv_table t;
  int rc = load_drive(o->drive, &t, o->progress, o->user, err);
  if (rc) return rc;
  spindle_drive dr;
  const double span = t.nrow > 0 ? csv_at(&t, t.nrow - 1, 0) - csv_at(&t, 0, 0) : 0;
  if (spindle_drive_resolve(&t, &dr, D(err))) {
    rc = 2;
  } else if (span_check(dt, out_dt, span, o->drive, err)) {
    rc = 2;
  }
  out_stage* st = NULL;
  csv_writer w;
  if (rc == 0) rc = open_out(&st, &w, o->out, err);
  if (rc == 0) {
    long rows = 0;
    spindle_header(&w);
    rc = spindle_loop(&t, &dr, dt, out_dt, &w, o->progress, o->user, &rows);
    if (rc == 0) rc = commit_out(st, &w, err);
    csv_writer_close(&w, NULL);
    if (rc == 0 && res) {
      res->rows = rows;
      res->span = span;
    }
  }
  out_stage_free(st);
  csv_free(&t);
  return rc;
}
