// sweep.c - many runs of one limb: a table of parameter sets (overrides, tables, initial
// angles), one `sinew run` each into DIR/run_NNNN/, on several threads, and a summary table.
// Written against <sinew/sinew.h> alone for the model and the runs; the files through the
// output layer (src/out: csv.h, stage.h).
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <unistd.h>

#include "sinew/sinew.h"
#include "sinew/units.h"
#include "csv.h"
#include "experiments.h"
#include "stage.h"
#include "sweep.h"

#define SWEEP_MAX_COLS 512
#define SWEEP_MAX_ROWS 100000
#define SWEEP_NAME_MAX 64       // the limb's names are shorter (limb.h's LIMB_NAME_MAX)
#define SWEEP_LINE_MAX 65536

typedef enum { COL_OVERRIDE, COL_EXCITATION, COL_REFLEX, COL_PERTURB, COL_FUSIMOTOR, COL_CONTROLLER, COL_INIT } col_kind;
#define SWEEP_FILE_KINDS 5  // the columns that name files: excitation ... controller

typedef struct {
  int ncol, nrow;
  char** name;                  // column names                                      (ncol)
  col_kind* kind;               //                                                   (ncol)
  int* joint;                   // COL_INIT, and COL_OVERRIDE <joint>.init: the joint  (ncol)
  char** cell;                  // row-major text of every cell                     (nrow x ncol)
  double* value;                // numeric columns' values                           (nrow x ncol)
  int* line;                    // file line of each row                             (nrow)
  char* dir;                    // the table's folder: relative file names are resolved there
} sweep_table;

static void table_free(sweep_table* t) {
  if (t->cell)
    for (long k = 0; k < (long)t->nrow * t->ncol; k++) free(t->cell[k]);
  for (int c = 0; c < t->ncol && t->name; c++) free(t->name[c]);
  free(t->name);
  free(t->kind);
  free(t->joint);
  free(t->dir);
  free(t->cell);
  free(t->value);
  free(t->line);
  memset(t, 0, sizeof *t);
}

static char* trim(char* s) {
  while (*s == ' ' || *s == '\t') s++;
  size_t n = strlen(s);
  while (n && (s[n - 1] == ' ' || s[n - 1] == '\t' || s[n - 1] == '\r' || s[n - 1] == '\n')) s[--n] = '\0';
  return s;
}

// split line at commas into at most max fields (in place); the count
static int split(char* line, char** field, int max) {
  int n = 0;
  char* p = line;
  for (;;) {
    char* c = strchr(p, ',');
    if (c) *c = '\0';
    if (n < max) field[n] = trim(p);
    n++;
    if (!c) break;
    p = c + 1;
  }
  return n;
}

// SWEEP.csv: a header of override keys and the columns excitation, reflex, perturb,
// fusimotor, controller (file names, empty for none) and init.<joint> (degrees), then one row per run
static int table_load(const char* path, const sinew_model* model, sweep_table* t, diag* err) {
  memset(t, 0, sizeof *t);
  const char* slash = strrchr(path, '/');
  t->dir = slash ? strndup(path, (size_t)(slash - path + (slash == path))) : strdup(".");
  if (!t->dir) return diag_set(err, path, 0, "out of memory");
  FILE* fp = fopen(path, "r");
  if (!fp) return diag_set(err, path, 0, "cannot open: %s", strerror(errno));
  char* line = malloc(SWEEP_LINE_MAX);
  char** field = malloc(sizeof(char*) * SWEEP_MAX_COLS);
  int rc = 0, lineno = 0, cap = 0;
  if (!line || !field) rc = diag_set(err, path, 0, "out of memory");
  while (rc == 0 && fgets(line, SWEEP_LINE_MAX, fp)) {
    lineno++;
    size_t len = strlen(line);
    if (len == SWEEP_LINE_MAX - 1 && line[len - 1] != '\n') {
      rc = diag_set(err, path, lineno, "the line is longer than %d characters", SWEEP_LINE_MAX - 2);
      break;
    }
    char* s = line;
    if (lineno == 1 && !strncmp(s, "\xEF\xBB\xBF", 3)) s += 3;  // a UTF-8 byte-order mark
    char* tr = trim(s);
    // a blank line is a row of one empty cell in a one-column table (the command line's
    // file), and nothing in a wider one
    if (*tr == '#' || (!*tr && !(t->name && t->ncol == 1))) continue;
    int n = split(tr, field, SWEEP_MAX_COLS);
    if (n > SWEEP_MAX_COLS) {
      rc = diag_set(err, path, lineno, "more than %d columns", SWEEP_MAX_COLS);
      break;
    }
    if (!t->name) {  // the header
      t->ncol = n;
      t->name = calloc((size_t)n, sizeof(char*));
      t->kind = calloc((size_t)n, sizeof(col_kind));
      t->joint = calloc((size_t)n, sizeof(int));
      if (!t->name || !t->kind || !t->joint) {
        rc = diag_set(err, path, lineno, "out of memory");
        break;
      }
      for (int c = 0; c < n && rc == 0; c++) {
        if (!*field[c]) {
          rc = diag_set(err, path, lineno, "column %d has no name", c + 1);
          break;
        }
        for (int c2 = 0; c2 < c; c2++)
          if (!strcmp(field[c], t->name[c2])) rc = diag_set(err, path, lineno, "column '%s' appears twice", field[c]);
        t->name[c] = strdup(field[c]);
        if (!t->name[c]) rc = diag_set(err, path, lineno, "out of memory");
        const char* f = field[c];
        t->joint[c] = -1;
        if (!strcmp(f, "excitation")) t->kind[c] = COL_EXCITATION;
        else if (!strcmp(f, "reflex")) t->kind[c] = COL_REFLEX;
        else if (!strcmp(f, "perturb")) t->kind[c] = COL_PERTURB;
        else if (!strcmp(f, "fusimotor")) t->kind[c] = COL_FUSIMOTOR;
        else if (!strcmp(f, "controller")) t->kind[c] = COL_CONTROLLER;
        else if (!strncmp(f, "init.", 5)) {
          t->kind[c] = COL_INIT;
          t->joint[c] = sinew_model_index(model, SINEW_JOINT, f + 5);
          if (t->joint[c] < 0)
            rc = diag_set(err, path, lineno, "column '%s': %s has no joint '%s'", f, sinew_model_file(model), f + 5);
        } else {
          t->kind[c] = COL_OVERRIDE;  // checked when each run's model is loaded
          // <joint>.init: the row's initial angle of that joint (over --init's)
          size_t flen = strlen(f);
          if (flen > 5 && !strcmp(f + flen - 5, ".init") && flen - 5 < SWEEP_NAME_MAX) {
            char joint[SWEEP_NAME_MAX];
            memcpy(joint, f, flen - 5);
            joint[flen - 5] = '\0';
            t->joint[c] = sinew_model_index(model, SINEW_JOINT, joint);
          }
        }
      }
      continue;
    }
    if (n != t->ncol) {
      rc = diag_set(err, path, lineno, "%d fields, the header has %d", n, t->ncol);
      break;
    }
    if (t->nrow == SWEEP_MAX_ROWS) {
      rc = diag_set(err, path, lineno, "more than %d runs", SWEEP_MAX_ROWS);
      break;
    }
    if (t->nrow == cap) {
      int old_cap = cap;
      cap = cap ? 2 * cap : 16;
      char** cell = realloc(t->cell, sizeof(char*) * (size_t)cap * (size_t)t->ncol);
      // unfilled cells are NULL, so that table_free never frees a stray pointer
      if (cell)
        for (size_t k = (size_t)old_cap * (size_t)t->ncol; k < (size_t)cap * (size_t)t->ncol; k++) cell[k] = NULL;
      double* value = cell ? realloc(t->value, sizeof(double) * (size_t)cap * (size_t)t->ncol) : NULL;
      if (cell) t->cell = cell;
      if (value) t->value = value;
      int* ln = value ? realloc(t->line, sizeof(int) * (size_t)cap) : NULL;
      if (ln) t->line = ln;
      if (!cell || !value || !ln) {
        rc = diag_set(err, path, lineno, "out of memory");
        break;
      }
    }
    int r = t->nrow;
    t->nrow++;  // counted now, so that a failure below frees the cells filled so far
    t->line[r] = lineno;
    for (int c = 0; c < t->ncol; c++) {
      size_t k = (size_t)r * (size_t)t->ncol + (size_t)c;
      t->cell[k] = strdup(field[c]);
      t->value[k] = NAN;
      if (!t->cell[k]) {
        rc = diag_set(err, path, lineno, "out of memory");
        break;
      }
      if (t->kind[c] == COL_OVERRIDE || t->kind[c] == COL_INIT) {
        char* end;
        double v = strtod(field[c], &end);
        if (end == field[c] || *end || !isfinite(v)) {
          rc = diag_set(err, path, lineno, "column '%s': '%s' is not a finite number", t->name[c], field[c]);
          break;
        }
        t->value[k] = v;
      }
    }
  }
  if (rc == 0 && !t->name) rc = diag_set(err, path, 1, "the file has no header");
  if (rc == 0 && t->nrow == 0) rc = diag_set(err, path, lineno, "the file has no runs");
  free(line);
  free(field);
  fclose(fp);
  if (rc) table_free(t);
  return rc;
}

int sweep_table_probe(const char* path, const sinew_model* model, int* nrow, int* ncol, diag* err) {
  sweep_table t;
  if (table_load(path, model, &t, err)) return -1;
  *nrow = t.nrow;
  *ncol = t.ncol;
  table_free(&t);
  return 0;
}

// what one run needs and gives
typedef struct {
  int status;                   // 0, 1, 2 as sinew run's exit status (3: stopped)
  run_stats stats;              // over every instant of the run, gathered while it steps
  sinew_error err;
} run_outcome;

// the summary's metrics: name, per joint (1) or muscle (0), and value from a run's statistics
typedef enum { M_Q_FINAL, M_EXCURSION, M_FORCE_PEAK, M_FORCE_MEAN, M_IA_MEAN, M_IB_MEAN, M_COUNT } metric;
static const char* const metric_names[M_COUNT] = {"q_final",    "excursion", "force_peak",
                                                  "force_mean", "ia_mean",   "ib_mean"};
static const int metric_per_joint[M_COUNT] = {1, 1, 0, 0, 0, 0};

static double metric_value(const run_stats* st, metric k, int i) {
  double n = (double)(st->n > 0 ? st->n : 1);
  switch (k) {
    case M_Q_FINAL: return st->q_final[i];
    case M_EXCURSION: return st->q_max[i] - st->q_min[i];
    case M_FORCE_PEAK: return st->force_peak[i];
    case M_FORCE_MEAN: return st->force_sum[i] / n;
    case M_IA_MEAN: return st->ia_sum[i] / n;
    case M_IB_MEAN: return st->ib_sum[i] / n;
    default: return NAN;
  }
}

// "q_final,force_peak" (NULL: that default) into the metrics in order; -1 with err naming an
// unknown one
static int parse_summary(const char* list, metric* out, int* n, diag* err) {
  const char* s = list ? list : "q_final,force_peak";
  *n = 0;
  while (*s) {
    const char* comma = strchr(s, ',');
    size_t len = comma ? (size_t)(comma - s) : strlen(s);
    int k = 0;
    while (k < M_COUNT && (strlen(metric_names[k]) != len || strncmp(s, metric_names[k], len))) k++;
    if (k == M_COUNT || *n == M_COUNT)
      return diag_set(err, "", 0,
                      "sweep summary: %s '%.*s' (known: q_final, excursion, force_peak, force_mean, ia_mean, ib_mean, each "
                      "once)",
                      k == M_COUNT ? "unknown metric" : "too many metrics at", (int)len, s);
    for (int j = 0; j < *n; j++)
      if (out[j] == (metric)k) return diag_set(err, "", 0, "sweep summary: metric '%s' named twice", metric_names[k]);
    out[(*n)++] = (metric)k;
    s += len + (comma ? 1 : 0);
    if (comma && !*s) return diag_set(err, "", 0, "sweep summary: a metric list may not end with ','");
  }
  if (*n == 0) return diag_set(err, "", 0, "sweep summary: no metrics named");
  return 0;
}

typedef struct {
  const sinew_sweep_options* o;
  const sinew_model* model;     // the limb without overrides (names, counts)
  const sweep_table* t;
  run_outcome* out;
  metric metric[M_COUNT];       // the summary's metrics, in the order named
  int nmetric;
  pthread_mutex_t lock;
  int next, done, stop;
} sweep_ctx;

// inside every run: the sweep's own poll (under the lock: it may print), so that a signal
// stops the runs in progress too
static int run_poll(double t, double duration, void* user) {
  (void)t, (void)duration;
  sweep_ctx* c = user;
  pthread_mutex_lock(&c->lock);
  if (!c->stop && c->o->poll && c->o->poll(c->done, c->t->nrow, c->o->user)) c->stop = 1;
  int stop = c->stop;
  pthread_mutex_unlock(&c->lock);
  return stop;
}

// final angles and peak forces, read back from the run's own files
static void run_one(sweep_ctx* c, int r) {
  const sinew_sweep_options* o = c->o;
  const sweep_table* t = c->t;
  run_outcome* out = &c->out[r];
  int nj = sinew_model_count(c->model, SINEW_JOINT);
  // the keys: the sweep's own columns after the options' --set-param (a column wins)
  int nk = o->n_params;
  const char** keys = malloc(sizeof(char*) * (size_t)(o->n_params + t->ncol + 1));
  double* values = malloc(sizeof(double) * (size_t)(o->n_params + t->ncol + 1));
  double* q0 = calloc((size_t)nj + 1, sizeof(double));
  char* files[SWEEP_FILE_KINDS] = {NULL};  // the row's files, resolved (one column each kind)
  char dirname[32];
  snprintf(dirname, sizeof dirname, "run_%04d", r);
  char* dir = path_join(o->out_dir, dirname);
  if (!keys || !values || !q0 || !dir) {
    out->status = 1;
    diag_set((diag*)&out->err, "", 0, "out of memory");
    goto done;
  }
  for (int k = 0; k < o->n_params; k++) keys[k] = o->param_keys[k], values[k] = o->param_values[k];
  sinew_run_options ro = o->run;
  for (int col = 0; col < t->ncol; col++) {
    size_t cell = (size_t)r * (size_t)t->ncol + (size_t)col;
    const char* text = t->cell[cell];
    // a file named in the table: relative to the table's folder, as a reader of the table
    // would take it (the command line's own files stay relative to the working folder)
    const char* file = NULL;
    if (t->kind[col] != COL_OVERRIDE && t->kind[col] != COL_INIT && *text) {
      int k = 0;
      while (k < SWEEP_FILE_KINDS && files[k]) k++;
      files[k] = text[0] == '/' ? strdup(text) : path_join(t->dir, text);
      if (!files[k]) {
        out->status = 1;
        diag_set((diag*)&out->err, "", 0, "out of memory");
        goto done;
      }
      file = files[k];
    }
    switch (t->kind[col]) {
      case COL_OVERRIDE: keys[nk] = t->name[col], values[nk++] = t->value[cell]; break;
      case COL_EXCITATION: ro.excitation = file ? file : o->run.excitation; break;
      case COL_REFLEX: ro.reflex = file ? file : o->run.reflex; break;
      case COL_PERTURB: ro.perturb = file ? file : o->run.perturb; break;
      case COL_FUSIMOTOR: ro.fusimotor = file ? file : o->run.fusimotor; break;
      case COL_CONTROLLER: ro.controller = file ? file : o->run.controller; break;
      case COL_INIT: break;
    }
  }
  sinew_model* m = sinew_load_overrides(o->limb, keys, values, nk, &out->err);
  if (!m) {
    out->status = 2;
    goto done;
  }
  // the initial angles: the run options' (the command line's --init over the limb's init), a
  // row's <joint>.init over them, its init.<joint> over both
  for (int j = 0; j < nj; j++) q0[j] = o->run.q0 ? o->run.q0[j] : 0.0;
  if (!o->run.q0)
    for (int j = 0; j < nj; j++) sinew_joint_range(m, j, NULL, NULL, &q0[j]);
  for (int col = 0; col < t->ncol; col++)
    if (t->kind[col] == COL_OVERRIDE && t->joint[col] >= 0) sinew_joint_range(m, t->joint[col], NULL, NULL, &q0[t->joint[col]]);
  for (int col = 0; col < t->ncol; col++)
    if (t->kind[col] == COL_INIT) {
      // degrees to radians exactly as `sinew run --init` converts them
      double rad = t->value[(size_t)r * (size_t)t->ncol + (size_t)col] * SINEW_DEG, lo, hi;
      int j = t->joint[col];
      sinew_joint_range(m, j, &lo, &hi, NULL);
      if (!(rad >= lo - 1e-9 && rad <= hi + 1e-9)) {
        out->status = 2;
        diag_set((diag*)&out->err, o->params_csv, t->line[r], "column '%s': %.17g deg is outside the joint's range",
                 t->name[col], t->value[(size_t)r * (size_t)t->ncol + (size_t)col]);
        sinew_model_free(m);
        goto done;
      }
      q0[j] = rad;
    }
  ro.q0 = q0;
  ro.out_dir = dir;
  ro.poll = run_poll;
  ro.user = c;
  int rc = run_with_stats(m, &ro, NULL, &out->err, &out->stats);
  out->status = rc;
  sinew_model_free(m);
done:
  for (int k = 0; k < SWEEP_FILE_KINDS; k++) free(files[k]);
  free(keys);
  free(values);
  free(q0);
  free(dir);
}

static void* worker(void* arg) {
  sweep_ctx* c = arg;
  for (;;) {
    pthread_mutex_lock(&c->lock);
    int r = c->stop ? c->t->nrow : c->next++;
    pthread_mutex_unlock(&c->lock);
    if (r >= c->t->nrow) return NULL;
    run_one(c, r);
    pthread_mutex_lock(&c->lock);
    c->done++;
    if (!c->stop && c->o->poll && c->o->poll(c->done, c->t->nrow, c->o->user)) c->stop = 1;
    pthread_mutex_unlock(&c->lock);
  }
}

// DIR/sweep.csv: run, the sweep's columns as given, status, final angles, peak forces
static int write_summary(const sweep_ctx* c, diag* err) {
  const sweep_table* t = c->t;
  const sinew_model* m = c->model;
  int nj = sinew_model_count(m, SINEW_JOINT), nm = sinew_model_count(m, SINEW_MUSCLE);
  out_stage* st = out_stage_new();
  char* p = path_join(c->o->out_dir, "sweep.csv");
  FILE* fp = st && p ? out_stage_file(st, p, err) : NULL;
  if (!fp) {
    if (!st || !p) diag_set(err, c->o->out_dir, 0, "out of memory");
    out_stage_free(st);
    free(p);
    return -1;
  }
  fputs("run", fp);
  for (int col = 0; col < t->ncol; col++) fprintf(fp, ",%s", t->name[col]);
  fputs(",status", fp);
  for (int k = 0; k < c->nmetric; k++) {
    metric mk = c->metric[k];
    int per_joint = metric_per_joint[mk], n = per_joint ? nj : nm;
    for (int i = 0; i < n; i++)
      fprintf(fp, ",%s.%s", sinew_model_name(m, per_joint ? SINEW_JOINT : SINEW_MUSCLE, i), metric_names[mk]);
  }
  fputc('\n', fp);
  char b[40];
  for (int r = 0; r < t->nrow; r++) {
    const run_outcome* o = &c->out[r];
    fprintf(fp, "%d", r);
    for (int col = 0; col < t->ncol; col++) fprintf(fp, ",%s", t->cell[(size_t)r * (size_t)t->ncol + (size_t)col]);
    fprintf(fp, ",%d", o->status == 3 ? 130 : o->status);
    for (int k = 0; k < c->nmetric; k++) {
      metric mk = c->metric[k];
      int n = metric_per_joint[mk] ? nj : nm;
      for (int i = 0; i < n; i++) {
        csv_format_double(b, sizeof b, metric_value(&o->stats, mk, i));
        fprintf(fp, ",%s", o->status == 0 ? b : "nan");
      }
    }
    fputc('\n', fp);
  }
  int rc = out_stage_commit(st, err);
  out_stage_free(st);
  free(p);
  return rc;
}

// the options' own consistency (the runs' options are sinew_run's to check)
static int check_options(const sinew_sweep_options* o, diag* err) {
  if (!o) return diag_set(err, "", 0, "sinew_sweep: the options are NULL");
  if (!o->limb || !o->params_csv || !o->out_dir)
    return diag_set(err, "", 0, "sinew_sweep: the %s is NULL", !o->limb ? "limb" : !o->params_csv ? "params_csv" : "out_dir");
  if (o->n_params < 0 || o->n_params > SWEEP_MAX_COLS)
    return diag_set(err, "", 0, "sinew_sweep: n_params %d is outside [0, %d]", o->n_params, SWEEP_MAX_COLS);
  if (o->n_params > 0 && (!o->param_keys || !o->param_values))
    return diag_set(err, "", 0, "sinew_sweep: %d params but the %s are NULL", o->n_params,
                    !o->param_keys ? "param_keys" : "param_values");
  for (int k = 0; k < o->n_params; k++)
    if (!o->param_keys[k]) return diag_set(err, "", 0, "sinew_sweep: param_keys[%d] is NULL", k);
  if (o->jobs < 0 || o->jobs > 256) return diag_set(err, "", 0, "sinew_sweep: jobs %d is outside [0, 256]", o->jobs);
  return 0;
}

// one sweep at a time in a folder: an exclusive flock on the folder itself (nothing left
// behind), held until the sweep returns; the descriptor, or -1 with err
static int lock_folder(const char* dir, diag* err) {
  int fd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return diag_set(err, dir, 0, "cannot open the output folder: %s", strerror(errno));
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    if (errno == EWOULDBLOCK) diag_set(err, dir, 0, "another sweep is writing into this folder: give each sweep its own --out");
    else diag_set(err, dir, 0, "cannot lock the output folder: %s", strerror(errno));
    close(fd);
    return -1;
  }
  return fd;
}

int sinew_sweep(const sinew_sweep_options* o, sinew_sweep_result* res, sinew_error* e) {
  diag* err = (diag*)e;
  sinew_sweep_result rr = {0};
  if (res) *res = rr;
  if (check_options(o, err)) return 2;
  metric metrics[M_COUNT];
  int nmetric;
  if (parse_summary(o->summary, metrics, &nmetric, err)) return 2;
  sinew_model* model = sinew_load_overrides(o->limb, o->param_keys, o->param_values, o->n_params, e);
  if (!model) return 2;
  sweep_table t;
  if (table_load(o->params_csv, model, &t, err)) {
    sinew_model_free(model);
    return 2;
  }
  int status = 0, lock = -1;
  out_stage* folders = NULL;
  int nj = sinew_model_count(model, SINEW_JOINT), nm = sinew_model_count(model, SINEW_MUSCLE);
  sweep_ctx c = {.o = o, .model = model, .t = &t, .nmetric = nmetric};
  memcpy(c.metric, metrics, sizeof metrics);
  pthread_mutex_init(&c.lock, NULL);
  c.out = calloc((size_t)t.nrow, sizeof(run_outcome));
  const size_t per_run = 3 * (size_t)nj + 4 * (size_t)nm + 1;
  double* numbers = calloc((size_t)t.nrow * per_run, sizeof(double));
  if (!c.out || !numbers) {
    diag_set(err, "", 0, "out of memory");
    status = 1;
    goto done;
  }
  for (int r = 0; r < t.nrow; r++) {
    run_stats* st = &c.out[r].stats;
    st->q_final = numbers + (size_t)r * per_run;
    st->q_min = st->q_final + nj;
    st->q_max = st->q_min + nj;
    st->force_peak = st->q_max + nj;
    st->force_sum = st->force_peak + nm;
    st->ia_sum = st->force_sum + nm;
    st->ib_sum = st->ia_sum + nm;
  }
  // the folders made for the sweep go again if it stops or fails before its summary (each
  // only if empty: the runs done stay, complete)
  folders = out_stage_new();
  if (!folders || out_stage_make_dirs(folders, o->out_dir) != 0) {
    diag_set(err, o->out_dir, 0, "cannot create the output folder: %s", folders ? strerror(errno) : "out of memory");
    status = 2;
    goto done;
  }
  if ((lock = lock_folder(o->out_dir, err)) < 0) {
    status = 2;
    goto done;
  }
  int jobs = o->jobs > 0 ? o->jobs : 1;
  if (jobs > t.nrow) jobs = t.nrow;
  pthread_t th[256];
  if (jobs > 256) jobs = 256;
  int started = 0;
  for (int k = 1; k < jobs; k++)
    if (pthread_create(&th[started], NULL, worker, &c) == 0) started++;
  worker(&c);  // this thread works too
  for (int k = 0; k < started; k++) pthread_join(th[k], NULL);
  for (int r = 0; r < t.nrow; r++) {
    if (c.out[r].status == 0) rr.ok++;
    else rr.failed++;
  }
  rr.runs = t.nrow;
  if (c.stop) {
    status = 3;
    goto done;
  }
  if (write_summary(&c, err)) {
    status = 1;
    goto done;
  }
  out_stage_commit(folders, err);  // nothing staged but the folders: they stay
  // the first failure, for the caller's message (the others are in sweep.csv)
  for (int r = 0; r < t.nrow; r++)
    if (c.out[r].status) {
      if (e) *e = c.out[r].err;
      rr.first_failed = r;
      break;
    }
done:
  if (lock >= 0) close(lock);  // and the lock with it
  out_stage_free(folders);     // uncommitted: the folders made, where empty, removed
  pthread_mutex_destroy(&c.lock);
  free(c.out);
  free(numbers);
  table_free(&t);
  sinew_model_free(model);
  if (res) *res = rr;
  return status;
}
