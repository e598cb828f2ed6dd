// run.c - whole experiments as the commands run them: sinew_run (a limb under gravity with
// its muscles, its tables and reflexes, recorded and optionally filmed) and sinew_replay (a
// limb driven by prescribed joint angles). The commands are option parsing plus these. Written
// against <sinew/sinew.h> alone, as any program of the library's would be.
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "sinew/sinew.h"
#include "experiments.h"  // public types only: the sweep's statistics, the replay's figure

static double wall(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

// --hold: the excitations that hold q0 (the model's init where NULL), and the data put at
// that held state; 0, 1 (the pose cannot be held) or 2 (bad input)
static int run_hold(const sinew_model* model, sinew_data* d, const sinew_run_options* o, sinew_error* e) {
  if (o->excitation) {
    exp_fail(e, o->excitation, 0, "a held run takes the held excitations as its base: no excitation table");
    return 2;
  }
  const int njoint = sinew_model_count(model, SINEW_JOINT), nmuscle = sinew_model_count(model, SINEW_MUSCLE);
  size_t nj = (size_t)(njoint > 0 ? njoint : 1), nm = (size_t)(nmuscle > 0 ? nmuscle : 1);
  double* q = malloc(sizeof(double) * (nj + nm));
  if (!q) {
    exp_fail(e, sinew_model_file(model), 0, "out of memory");
    return 2;
  }
  double* u = q + nj;
  for (int j = 0; j < njoint; j++) {
    if (o->q0) q[j] = o->q0[j];
    else sinew_joint_range(model, j, NULL, NULL, &q[j]);
  }
  sinew_hold_options ho = {.cocontraction = o->cocontraction, .dt = sinew_dt(d), .path = o->path};
  int rc = sinew_hold(model, q, &ho, u, NULL, NULL, e);
  int status = rc < 0 ? 2 : rc > 0 ? 1 : 0;
  if (!status && sinew_reset_held(d, q, u, e)) status = 1;
  free(q);
  return status;
}

// a table being read asks the run's poll whether to stop (at t = 0: the run has not started)
typedef struct {
  int (*poll)(double t, double duration, void* user);
  void* user;
  double duration;
} table_poll;

static int table_stop(void* user) {
  const table_poll* p = user;
  return p->poll && p->poll(0.0, p->duration, p->user);
}

// the run's statistics at one instant (sweep summaries: run_stats in experiments.h)
static void stats_update(run_stats* st, const sinew_data* d) {
  if (!st) return;
  const sinew_model* m = sinew_data_model(d);
  const int njoint = sinew_model_count(m, SINEW_JOINT), nmuscle = sinew_model_count(m, SINEW_MUSCLE);
  const double *q = sinew_outputs(d, SINEW_Q), *f = sinew_outputs(d, SINEW_FORCE), *ia = sinew_outputs(d, SINEW_IA),
               *ib = sinew_outputs(d, SINEW_IB);
  for (int j = 0; j < njoint; j++) {
    st->q_final[j] = q[j];
    if (st->n == 0 || q[j] < st->q_min[j]) st->q_min[j] = q[j];
    if (st->n == 0 || q[j] > st->q_max[j]) st->q_max[j] = q[j];
  }
  for (int i = 0; i < nmuscle; i++) {
    if (st->n == 0 || f[i] > st->force_peak[i]) st->force_peak[i] = f[i];
    if (st->n == 0) st->force_sum[i] = st->ia_sum[i] = st->ib_sum[i] = 0.0;
    st->force_sum[i] += f[i];
    st->ia_sum[i] += ia[i];
    st->ib_sum[i] += ib[i];
  }
  st->n++;
}

// run.h5 names the run's inputs and options, so that a reader needs nothing else
static void run_attrs(sinew_recorder* rec, const sinew_model* model, const sinew_run_options* o, double duration,
                      double dt, double out_dt) {
  const char* files[][2] = {{"excitation", o->excitation}, {"fusimotor", o->fusimotor},
                            {"reflex", o->reflex},         {"perturb", o->perturb},
                            {"controller", o->controller}};
  for (size_t k = 0; k < sizeof files / sizeof files[0]; k++) sinew_recorder_attr(rec, files[k][0], files[k][1], NULL);
  const struct {
    const char* key;
    double v;
  } nums[] = {{"duration", duration},     {"dt", dt},           {"out_dt", out_dt},
              {"muscles_off", o->muscles_off}, {"no_damping", o->no_damping}, {"hold", o->hold},
              {"cocontraction", o->cocontraction}, {"compress", o->compress}};
  for (size_t k = 0; k < sizeof nums / sizeof nums[0]; k++) sinew_recorder_attr_num(rec, nums[k].key, nums[k].v, NULL);
  char key[64 + 16];  // the limb's names are at most 63 characters (LIMB_NAME_MAX)
  for (int j = 0; j < sinew_model_count(model, SINEW_JOINT); j++) {  // the initial angles [rad]
    double init;
    sinew_joint_range(model, j, NULL, NULL, &init);
    snprintf(key, sizeof key, "init.%s", sinew_model_name(model, SINEW_JOINT, j));
    sinew_recorder_attr_num(rec, key, o->q0 ? o->q0[j] : init, NULL);
  }
  // the parameter overrides the model was loaded with (--set-param), each under its own key
  char okey[300];
  for (int k = 0; k < sinew_model_override_count(model); k++) {
    double v;
    const char* ok = sinew_model_override(model, k, &v);
    snprintf(okey, sizeof okey, "set_param.%s", ok);
    sinew_recorder_attr_num(rec, okey, v, NULL);
  }
}

int sinew_run(const sinew_model* model, const sinew_run_options* o, sinew_run_result* res, sinew_error* e) {
  return run_with_stats(model, o, res, e, NULL);
}

// the first parameter override that sets a reflex loop ("reflex.<from>.<afferent>.<to>.<attr>"),
// or NULL
static const char* reflex_override(const sinew_model* model) {
  for (int k = 0; k < sinew_model_override_count(model); k++) {
    const char* key = sinew_model_override(model, k, NULL);
    if (!strncmp(key, "reflex.", 7)) return key;
  }
  return NULL;
}

// a table loaded with the run's poll: 0, or the run's status (2 bad input, 3 stopped)
static int load_table(sinew_data* d, sinew_table which, const char* path, table_poll* tp, sinew_error* e) {
  int rc = sinew_load_table(d, which, path, table_stop, tp, e);
  return rc > 0 ? 3 : rc ? 2 : 0;
}

int run_with_stats(const sinew_model* model, const sinew_run_options* o, sinew_run_result* res, sinew_error* e,
                   run_stats* stats) {
  if (!model || !o) return exp_fail(e, "", 0, "no %s given (NULL)", model ? "options" : "model"), 2;
  double dt = o->dt > 0 ? o->dt : 1e-3, out_dt = o->out_dt > 0 ? o->out_dt : dt;
  sinew_run_result rr = {0};
  int status = 0;
  sinew_film* film = NULL;
  sinew_recorder* rec = NULL;
  sinew_options so = {.dt = dt, .muscles_off = o->muscles_off, .no_damping = o->no_damping, .path = o->path};
  sinew_data* d = sinew_data_new(model, o->q0, &so, e);
  if (!d) return 2;
  table_poll tp = {o->poll, o->user, o->duration > 0 ? o->duration : 1.0};
  status = load_table(d, SINEW_TABLE_EXCITATION, o->excitation, &tp, e);
  if (!status) status = load_table(d, SINEW_TABLE_FUSIMOTOR, o->fusimotor, &tp, e);
  if (!status && sinew_load_reflexes(d, o->reflex, e)) status = 2;
  if (!status && sinew_load_controller(d, o->controller, e)) status = 2;
  if (!status) status = load_table(d, SINEW_TABLE_PERTURBATION, o->perturb, &tp, e);
  if (status) goto done;
  const char* rx_key = reflex_override(model);
  if (rx_key && !o->reflex) {
    exp_fail(e, sinew_model_file(model), 0, "the override '%s' sets a reflex loop, but the run has no reflex file",
             rx_key);
    status = 2;
    goto done;
  }
  if (o->hold && (status = run_hold(model, d, o, e))) goto done;
  const double table_end = sinew_excitation_end(d);
  double duration = o->duration > 0 ? o->duration : !isnan(table_end) ? table_end : 1.0;
  long nsteps, every;
  if (!(duration > 0)) {
    exp_fail(e, o->excitation ? o->excitation : "", 0, "the duration must be positive (the table ends at t = 0)");
    status = 2;
    goto done;
  }
  if (sinew_check_steps(dt, out_dt, duration, 0, &nsteps, &every, e)) {
    status = 2;
    goto done;
  }
  long nrows = nsteps / every + 1;
  if (o->format != SINEW_FORMAT_CSV && o->format != SINEW_FORMAT_H5) {
    exp_fail(e, "", 0, "unknown output format %d (SINEW_FORMAT_CSV or SINEW_FORMAT_H5)", o->format);
    status = 2;
    goto done;
  }
  int h5 = o->format == SINEW_FORMAT_H5, sto = o->sto > 0 || (o->sto == 0 && !h5);
  rec = sinew_recorder_open_outputs(d, o->out_dir, SINEW_RECORD_KINEMATICS | SINEW_RECORD_MUSCLES |
                                                       SINEW_RECORD_AFFERENTS | SINEW_RECORD_CONTACTS | SINEW_RECORD_CONTROLLER |
                                                       (sto ? SINEW_RECORD_STO : 0) |
                                                       (h5 ? SINEW_RECORD_H5 : 0) |
                                                       (o->compress ? SINEW_RECORD_COMPRESS : 0),
                                    nrows, o->outputs, e);
  if (!rec) {
    status = 2;
    goto done;
  }
  if (h5) run_attrs(rec, model, o, duration, dt, out_dt);
  if ((status = sinew_film_open(d, o, duration, rec, &film, e))) goto done;
  double w0 = wall();
  sinew_recorder_row(rec, d);
  rr.rows = 1;
  if (stats) stats->n = 0;
  stats_update(stats, d);
  for (long k = 0; k < nsteps; k++) {
    if ((k & 255) == 0 && o->poll && o->poll((double)k * dt, duration, o->user)) {
      status = 3;
      goto done;
    }
    if (sinew_step(d, 1, e)) {
      status = 1;
      goto done;
    }
    stats_update(stats, d);
    if ((status = sinew_film_step(film, d, e))) goto done;
    if ((k + 1) % every == 0) {
      sinew_recorder_row(rec, d);
      rr.rows++;
    }
  }
  if (o->movie) {
    if (sinew_film_finish(film, e)) {
      status = 1;
      goto done;
    }
    rr.movie = 1;
  }
  // everything written: now, and only now, every output moves into place
  if (o->poll && o->poll(duration, duration, o->user)) {
    status = 3;
    goto done;
  }
  if (sinew_recorder_commit(rec, e)) {
    status = 1;
    goto done;
  }
  rr.frames = sinew_film_frames(film);
  rr.steps = nsteps;
  rr.wall_s = wall() - w0;
done:
  sinew_film_free(film);     // stops ffmpeg first if the run did not finish
  sinew_recorder_free(rec);  // removes every temporary that was not committed
  sinew_data_free(d);
  if (res) *res = rr;
  return status;
}

// ---------------------------------------------------------------------------
// replay

typedef struct {
  double* t;
  double* v[6];                 // lmt, lce of two muscles [mm]; Ia of both [pps]
  long n, cap;
} trace;

static int trace_push(trace* tr, double t, const double* v) {
  if (tr->n == tr->cap) {
    long cap = tr->cap ? 2 * tr->cap : 1024;
    double* nt = realloc(tr->t, sizeof(double) * (size_t)cap);
    if (!nt) return -1;
    tr->t = nt;
    for (int k = 0; k < 6; k++) {
      double* nv = realloc(tr->v[k], sizeof(double) * (size_t)cap);
      if (!nv) return -1;
      tr->v[k] = nv;
    }
    tr->cap = cap;
  }
  tr->t[tr->n] = t;
  for (int k = 0; k < 6; k++) tr->v[k][tr->n] = v[k];
  tr->n++;
  return 0;
}

static void trace_free(trace* tr) {
  free(tr->t);
  for (int k = 0; k < 6; k++) free(tr->v[k]);
}

// DIR/fascicles.png: the two muscles' traces (replay_figure, experiments.h)
static int replay_plot(const sinew_model* model, const trace* tr, const int* pm, sinew_recorder* rec,
                       const char* dir, sinew_error* e) {
  const char* names[2] = {sinew_model_name(model, SINEW_MUSCLE, pm[0]), sinew_model_name(model, SINEW_MUSCLE, pm[1])};
  const double* const v[6] = {tr->v[0], tr->v[1], tr->v[2], tr->v[3], tr->v[4], tr->v[5]};
  FILE* fp = sinew_recorder_extra(rec, "fascicles.png", e);
  if (!fp) return -1;
  // messages name the file by its path
  size_t n = strlen(dir) + sizeof "/fascicles.png";
  char* path = malloc(n);
  if (path) snprintf(path, n, "%s/fascicles.png", dir);
  int rc = replay_figure(fp, path ? path : "fascicles.png", names, tr->n, tr->t, v, e);
  free(path);
  return rc;
}

int sinew_replay(const sinew_model* model, const sinew_replay_options* o, sinew_replay_result* res, sinew_error* e) {
  if (!model || !o) return exp_fail(e, "", 0, "no %s given (NULL)", model ? "options" : "model"), 2;
  const int njoint = sinew_model_count(model, SINEW_JOINT), nmuscle = sinew_model_count(model, SINEW_MUSCLE);
  sinew_replay_result rr = {0};
  if (nmuscle == 0)
    return exp_fail(e, sinew_model_file(model), 0, "the limb has no muscles: there is nothing to replay"), 2;
  double dt = o->dt > 0 ? o->dt : 1e-3, out_dt = o->out_dt > 0 ? o->out_dt : dt;
  int status = 0;
  sinew_kinematics* kin = NULL;
  trace tr = {0};
  sinew_film* film = NULL;
  sinew_recorder* rec = NULL;
  sinew_data* d = NULL;
  int nj = njoint + 1;
  double* q = calloc(2 * (size_t)nj, sizeof(double));
  double* qd = q ? q + nj : NULL;
  if (!q) return exp_fail(e, "", 0, "out of memory"), 1;
  if (!o->kinematics) {
    exp_fail(e, "", 0, "a replay needs a joint-angle table");
    status = 2;
    goto done;
  }
  table_poll tp = {o->poll, o->user, 1.0};
  int rc = sinew_kinematics_load(model, o->kinematics, table_stop, &tp, &kin, e);
  if (rc) {
    status = rc > 0 ? 3 : 2;
    goto done;
  }
  double t0, t_end;
  sinew_kinematics_span(kin, &t0, &t_end);
  long nsteps, every;
  if (sinew_check_steps(dt, out_dt, t_end - t0, 0, &nsteps, &every, e)) {
    status = 2;
    goto done;
  }
  // the data starts at the table's first pose at rest, then moves kinematically; its own
  // time runs from 0, its tables' (the kinematics' too) from t0
  sinew_kinematics_at(kin, t0, q, qd);
  sinew_options so = {.dt = dt, .path = o->path};
  d = sinew_data_new(model, q, &so, e);
  if (!d || sinew_set_table_origin(d, t0, e)) {
    status = 2;
    goto done;
  }
  // before the first step a fusimotor table settles the spindles at its value at t0
  if ((status = load_table(d, SINEW_TABLE_EXCITATION, o->excitation, &tp, e))) goto done;
  if ((status = load_table(d, SINEW_TABLE_FUSIMOTOR, o->fusimotor, &tp, e))) goto done;
  if (sinew_set_kinematics(d, q, qd, e)) {
    status = 1;
    goto done;
  }
  rec = sinew_recorder_open(d, o->out_dir, SINEW_RECORD_MUSCLES | SINEW_RECORD_AFFERENTS, 0, e);
  if (!rec) {
    status = 2;
    goto done;
  }
  // frames and movie as sinew run films them, of the prescribed motion
  sinew_run_options fo = {.out_dir = o->out_dir, .movie = o->movie, .frames = o->frames, .fps = o->fps,
                          .width = o->width, .height = o->height, .camera = o->camera,
                          .labels = o->labels, .panel = o->panel, .show = o->show};
  if ((status = sinew_film_open(d, &fo, t_end - t0, rec, &film, e))) goto done;
  // the two muscles of the plot
  int pm[2] = {sinew_model_index(model, SINEW_MUSCLE, "sol"), sinew_model_index(model, SINEW_MUSCLE, "mg")};
  if (pm[0] < 0 || pm[1] < 0) {
    pm[0] = 0;
    pm[1] = nmuscle > 1 ? 1 : 0;
  }
  const double* lmt = sinew_outputs(d, SINEW_LMT);
  const double* lce = sinew_outputs(d, SINEW_LCE);
  const double* ia = sinew_outputs(d, SINEW_IA);
  for (long s = 0; s <= nsteps; s++) {
    double tt = t0 + (double)s * dt;
    if (s % every == 0) {
      sinew_recorder_row(rec, d);
      rr.rows++;
      double vals[6];
      for (int c2 = 0; c2 < 2; c2++) {
        int i = pm[c2];
        vals[2 * c2] = 1e3 * lmt[i];
        vals[2 * c2 + 1] = 1e3 * lce[i];
        vals[4 + c2] = ia[i];
        // the fascicle a rigid tendon would give: the path less the tendon at L0T
        double diff = fabs(lce[i] - sinew_muscle_rigid_fascicle(model, i, lmt[i]));
        rr.rigid_max[c2] = fmax(rr.rigid_max[c2], diff);
        rr.rigid_mean[c2] += diff;
      }
      if (trace_push(&tr, tt, vals)) {
        exp_fail(e, "", 0, "out of memory");
        status = 1;
        goto done;
      }
    }
    if (s == nsteps) break;
    if ((s & 255) == 0 && o->poll && o->poll(tt - t0, t_end - t0, o->user)) {
      status = 3;
      goto done;
    }
    if (sinew_step(d, 1, e)) {
      status = 1;
      if (e) {  // the table's row at the failure
        snprintf(e->file, sizeof e->file, "%s", o->kinematics);
        e->line = sinew_kinematics_line(kin);
      }
      goto done;
    }
    // the next instant
    sinew_kinematics_at(kin, t0 + (double)(s + 1) * dt, q, qd);
    if (sinew_set_kinematics(d, q, qd, e)) {
      status = 1;
      goto done;
    }
    if (sinew_film_step(film, d, e)) {
      status = 1;
      goto done;
    }
  }
  if (sinew_film_finish(film, e)) {
    status = 1;
    goto done;
  }
  if (replay_plot(model, &tr, pm, rec, o->out_dir, e)) {
    status = 1;
    goto done;
  }
  if (o->poll && o->poll(t_end - t0, t_end - t0, o->user)) {
    status = 3;
    goto done;
  }
  if (sinew_recorder_commit(rec, e)) {
    status = 1;
    goto done;
  }
  rr.span = t_end - t0;
  rr.plotted[0] = pm[0];
  rr.plotted[1] = pm[1];
  for (int c2 = 0; c2 < 2; c2++) rr.rigid_mean[c2] /= (double)(rr.rows > 0 ? rr.rows : 1);
  rr.frames = sinew_film_frames(film);
done:
  sinew_film_free(film);
  sinew_recorder_free(rec);
  trace_free(&tr);
  sinew_kinematics_free(kin);
  sinew_data_free(d);
  free(q);
  if (res) *res = rr;
  return status;
}
