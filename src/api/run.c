// run.c - whole experiments as the commands run them: sinew_run (a limb under gravity with
// its muscles, its tables and reflexes, recorded and optionally filmed) and sinew_replay (a
// limb driven by prescribed joint angles). The commands are option parsing plus these.
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "api_internal.h"
#include "render.h"
#include "stage.h"
#include "steps.h"

out_stage* recorder_stage(sinew_recorder* r);

static double wall(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

// frames at t = k / fps: the state is interpolated linearly between the two steps around t
typedef struct {
  render* r;
  render_movie* movie;
  const char* frame_dir;        // the staged frames folder, or NULL
  int fps, w, h;
  long next, count;             // next frame index, frames in all
  limb_kin* kin;
  limb_path* path;
  double *q0, *q1, *a0, *a1, *f0, *f1, *q, *a, *f;  // previous/current step; interpolated
  film_overlay ov;
  double *p0, *p1, *p, *x0, *x1, *x;  // the panel's values and the afferent rates: the same
  double *c0, *c1, *c, *o0, *o1, *o;  // the contacts' forces (interpolated) and on (the nearer step's)
  double t0, t1;
  double duration;
  int (*poll)(double t, double duration, void* user);  // the run's, asked before each frame
  void* user;
} filming;

// the colour shows the neural activation: U_eff for continuous recruitment, else the
// recruited PCSA weighted by firing rate over f_max (VM's Af, the active state, also falls
// steeply at short fascicle lengths, which would hide what the muscle is being told to do)
void film_state(const limb_model* m, const sim* s, double* q, double* act, double* fas) {
  const vm_data* d = sim_muscles(s);
  const vm_model* vm = m->vm;
  sim_coords(s, q, NULL);
  for (int i = 0; i < m->nmuscle; i++) {
    double a = 0;
    if (vm->recruitment[i] == VM_RECRUIT_CONTINUOUS) a = d->u_eff[i];
    else
      for (int g = vm->group_adr[i]; g < vm->group_adr[i] + vm->group_num[i]; g++)
        for (int u = vm->group_unit_adr[g]; u < vm->group_unit_adr[g] + vm->group_unit_num[g]; u++)
          a += vm->unit_pcsa[u] * fmin(1.0, d->f_env[u] / 2.0);
    act[i] = a;
    fas[i] = d->lce[i] * vm->cos_penn[i];
  }
}

void film_contacts(const limb_model* m, const sim* s, double* force, double* on) {
  const sim_contacts_out* c = m->ncontact > 0 ? sim_contacts(s) : NULL;
  if (!c) return;
  memcpy(force, c->force, sizeof(double) * 3 * (size_t)m->ncontact);
  memcpy(on, c->on, sizeof(double) * (size_t)m->ncontact);
}

// the panel's muscle columns: the recorders' names and units
static const char* const film_field[] = {"lmt",  "vmt", "lce", "vce",   "ace",    "force",    "u_eff",
                                         "ia",   "ii",  "ib",  "power", "energy", "lce_norm", "force_norm"};
static const char* const film_unit[] = {"m", "m/s", "m", "m/s", "m/s^2", "N", "", "pps", "pps", "pps", "W", "J", "", ""};
enum { FIELD_IA = 7 };

int film_overlay_parse(const limb_model* m, int labels, const char* panel, const char* show, film_overlay* ov,
                       diag* err) {
  memset(ov, 0, sizeof *ov);
  ov->labels = labels;
  ov->show = -1;
  if (show) {
    static const char* const rates[3] = {"ia", "ii", "ib"};
    for (int k = 0; k < 3; k++)
      if (!strcmp(show, rates[k])) ov->show = k;
    if (ov->show < 0) return diag_set(err, "", 0, "--show: '%s' is not a rate (ia, ii or ib)", show), 2;
  }
  for (const char* c = panel; c && *c;) {
    const char* e = strchr(c, ',');
    size_t n = e ? (size_t)(e - c) : strlen(c);
    if (n == 0 || n >= sizeof ov->name[0])
      return diag_set(err, "", 0, "--panel: an empty or overlong column name in '%s'", panel), 2;
    if (ov->npanel == FILM_PANEL_MAX) return diag_set(err, "", 0, "--panel: more than %d columns", FILM_PANEL_MAX), 2;
    int k = ov->npanel;
    memcpy(ov->name[k], c, n);
    ov->name[k][n] = '\0';
    ov->joint[k] = ov->muscle[k] = ov->field[k] = -1;
    char* dot = strrchr(ov->name[k], '.');
    if (dot) {
      *dot = '\0';
      const char* f = dot + 1;
      if (!strcmp(f, "q") || !strcmp(f, "qd")) {
        for (int j = 0; j < m->njoint; j++)
          if (!strcmp(m->joint_name[j], ov->name[k])) ov->joint[k] = j;
        ov->field[k] = f[1] ? 1 : 0;
        const int slide = ov->joint[k] >= 0 && m->joint_type[ov->joint[k]] == LIMB_SLIDE;  // metres
        ov->unit[k] = f[1] ? (slide ? "m/s" : "rad/s") : (slide ? "m" : "rad");
      } else {
        ov->muscle[k] = limb_muscle(m, ov->name[k]);
        for (size_t g = 0; g < sizeof film_field / sizeof film_field[0]; g++)
          if (!strcmp(f, film_field[g])) ov->field[k] = (int)g, ov->unit[k] = film_unit[g];
      }
      *dot = '.';
    }
    if ((ov->joint[k] < 0 && ov->muscle[k] < 0) || ov->field[k] < 0)
      return diag_set(err, "", 0,
                      "--panel: unknown column '%s' (a <joint>.q or .qd, or a <muscle>.force, .lce, .ia, ... of %s)",
                      ov->name[k], m->name), 2;
    ov->npanel++;
    c = e ? e + 1 : c + n;
  }
  return 0;
}

void film_extras(const limb_model* m, const sim* s, const film_overlay* ov, double* panel, double* aff) {
  const vm_data* v = sim_muscles(s);
  const vm_afferents* a = sim_afferents(s);
  const limb_path* p = sim_path(s);
  for (int k = 0; k < ov->npanel; k++) {
    int i = ov->muscle[k], f = ov->field[k];
    double x = 0;
    if (ov->joint[k] >= 0) x = (f ? sim_qd(s) : sim_q(s))[ov->joint[k]];
    else if (v && f <= 1) x = f ? p->vmt[i] : p->lmt[i];
    else if (v && f <= 6) {
      const double* src[] = {v->lce, v->vce, v->ace, v->force, v->u_eff};
      x = src[f - 2][i];
    } else if (a && f <= 11) {
      const double* src[] = {a->ia, a->ii, a->ib, a->power, a->energy};
      x = src[f - FIELD_IA][i];
    } else if (v && f == 12) x = v->lce[i] / m->vm->l0[i];
    else if (v && f == 13) x = v->force[i] / m->vm->f0[i];
    panel[k] = x;
  }
  if (ov->show >= 0)
    for (int i = 0; i < m->nmuscle; i++) {
      const double* src = !a ? NULL : ov->show == 0 ? a->ia : ov->show == 1 ? a->ii : a->ib;
      aff[i] = src ? src[i] : 0.0;
    }
}

int film_overlay_apply(render* r, const film_overlay* ov, diag* err) {
  static const char* const rate_name[3] = {"Ia", "II", "Ib"};
  const char* names[FILM_PANEL_MAX];
  for (int k = 0; k < ov->npanel; k++) names[k] = ov->name[k];
  return render_set_overlay(r, ov->labels, ov->npanel, names, ov->unit, ov->show >= 0 ? rate_name[ov->show] : NULL, err);
}

// render every frame whose time lies in (t0, t1] (t0 included for the first): 0, -1 with err,
// or 1 when the poll asked to stop (a frame can take long: a signal is seen between frames)
static int film_until(filming* fm, const limb_model* m, diag* err) {
  while (fm->next < fm->count) {
    double t = (double)fm->next / fm->fps;
    if (t > fm->t1 + 1e-9) break;
    if (fm->poll && fm->poll(t, fm->duration, fm->user)) return 1;
    double w = fm->t1 > fm->t0 ? (t - fm->t0) / (fm->t1 - fm->t0) : 1.0;
    if (w < 0) w = 0;
    for (int j = 0; j < m->njoint; j++) fm->q[j] = fm->q0[j] + w * (fm->q1[j] - fm->q0[j]);
    for (int i = 0; i < m->nmuscle; i++) {
      fm->a[i] = fm->a0[i] + w * (fm->a1[i] - fm->a0[i]);
      fm->f[i] = fm->f0[i] + w * (fm->f1[i] - fm->f0[i]);
      fm->x[i] = fm->x0[i] + w * (fm->x1[i] - fm->x0[i]);
    }
    for (int k = 0; k < fm->ov.npanel; k++) fm->p[k] = fm->p0[k] + w * (fm->p1[k] - fm->p0[k]);
    for (int k = 0; k < 3 * m->ncontact; k++) fm->c[k] = fm->c0[k] + w * (fm->c1[k] - fm->c0[k]);
    for (int k = 0; k < m->ncontact; k++) fm->o[k] = w < 0.5 ? fm->o0[k] : fm->o1[k];
    limb_forward(m, fm->q, NULL, fm->kin);
    limb_path_eval(m, fm->kin, fm->path);
    render_scene sc = {.kin = fm->kin, .path = fm->path, .activation = fm->a, .fascicle = fm->f, .time = t, .show_time = 1,
                       .panel = fm->p, .afferent = fm->ov.show >= 0 ? fm->x : NULL,
                       .contact_force = m->ncontact > 0 ? fm->c : NULL, .contact_on = m->ncontact > 0 ? fm->o : NULL};
    const uint8_t* px = render_frame(fm->r, &sc);
    if (fm->frame_dir) {
      char name[32];
      snprintf(name, sizeof name, "%06ld.png", fm->next);
      // straight into the staged folder, which appears whole or not at all
      char* p = path_join(fm->frame_dir, name);
      FILE* fp = p ? fopen(p, "wb") : NULL;
      int rc = !fp ? diag_set(err, fm->frame_dir, 0, "cannot write a frame: %s", p ? strerror(errno) : "out of memory")
                   : render_write_png_fp(fp, p, px, fm->w, fm->h, err);
      if (fp && fclose(fp) != 0 && rc == 0) rc = diag_set(err, p, 0, "write failed: %s", strerror(errno));
      free(p);
      if (rc) return -1;
    }
    if (fm->movie && render_movie_frame(fm->movie, px, err)) return -1;
    fm->next++;
  }
  return 0;
}

// the movie's end: ffmpeg closed and waited for, its file checked; 0 or -1
static int film_finish(filming* fm, diag* err) {
  render_movie* mv = fm->movie;
  fm->movie = NULL;
  return render_movie_finish(mv, err);
}

static void film_free(filming* fm) {
  render_movie_cancel(fm->movie);
  fm->movie = NULL;
  render_free(fm->r);
  limb_kin_free(fm->kin);
  limb_path_free(fm->path);
  free(fm->q0);
  memset(fm, 0, sizeof *fm);
}

// the state at a step's end, and that state as the start of the next interval
static void film_capture(filming* fm, const limb_model* m, const sim* s) {
  film_state(m, s, fm->q1, fm->a1, fm->f1);
  film_extras(m, s, &fm->ov, fm->p1, fm->x1);
  film_contacts(m, s, fm->c1, fm->o1);
}

static void film_shift(filming* fm, const limb_model* m) {
  size_t nj = (size_t)m->njoint + 1, nm = (size_t)m->nmuscle + 1;
  memcpy(fm->q0, fm->q1, sizeof(double) * nj);
  memcpy(fm->a0, fm->a1, sizeof(double) * nm);
  memcpy(fm->f0, fm->f1, sizeof(double) * nm);
  memcpy(fm->x0, fm->x1, sizeof(double) * nm);
  memcpy(fm->p0, fm->p1, sizeof(double) * FILM_PANEL_MAX);
  memcpy(fm->c0, fm->c1, sizeof(double) * 3 * (size_t)m->ncontact);
  memcpy(fm->o0, fm->o1, sizeof(double) * (size_t)m->ncontact);
}

// frames and movie staged in st, the first frame drawn; the run's status on failure
static int film_open(filming* fm, const limb_model* m, const sim* s, const sinew_run_options* o, double duration,
                     out_stage* st, diag* err) {
  render_camera cam;
  if (!o->camera) return diag_set(err, "", 0, "a movie or frames need a camera file"), 2;
  if (render_camera_load(o->camera, &cam, err)) return 2;
  int w = o->width > 0 ? o->width : 640, h = o->height > 0 ? o->height : 480;
  if (o->movie && (w % 2 || h % 2)) return diag_set(err, "", 0, "a movie needs an even size (H.264, yuv420p), got %dx%d", w, h), 2;
  int nj = m->njoint + 1, nm = m->nmuscle + 1, nc = m->ncontact;
  if (film_overlay_parse(m, o->labels, o->panel, o->show, &fm->ov, err)) return 2;
  fm->r = render_new(m, &cam, w, h, err);
  if (!fm->r) return 1;
  if (film_overlay_apply(fm->r, &fm->ov, err)) return 1;
  fm->kin = limb_kin_new(m);
  fm->path = limb_path_new(m);
  fm->q0 = calloc((size_t)(3 * nj + 9 * nm + 3 * FILM_PANEL_MAX + 12 * nc), sizeof(double));
  if (!fm->kin || !fm->path || !fm->q0) return diag_set(err, "", 0, "out of memory"), 1;
  fm->fps = o->fps > 0 ? o->fps : 30;
  fm->duration = duration;
  fm->poll = o->poll;
  fm->user = o->user;
  fm->w = w;
  fm->h = h;
  fm->count = (long)floor(duration * fm->fps + 1e-9) + 1;
  fm->q1 = fm->q0 + nj;
  fm->q = fm->q1 + nj;
  fm->a0 = fm->q + nj;
  fm->a1 = fm->a0 + nm;
  fm->a = fm->a1 + nm;
  fm->f0 = fm->a + nm;
  fm->f1 = fm->f0 + nm;
  fm->f = fm->f1 + nm;
  fm->x0 = fm->f + nm;
  fm->x1 = fm->x0 + nm;
  fm->x = fm->x1 + nm;
  fm->p0 = fm->x + nm;
  fm->p1 = fm->p0 + FILM_PANEL_MAX;
  fm->p = fm->p1 + FILM_PANEL_MAX;
  fm->c0 = fm->p + FILM_PANEL_MAX;
  fm->c1 = fm->c0 + 3 * nc;
  fm->c = fm->c1 + 3 * nc;
  fm->o0 = fm->c + 3 * nc;
  fm->o1 = fm->o0 + nc;
  fm->o = fm->o1 + nc;
  if (o->frames) {
    char* p = path_join(o->out_dir, "frames");
    fm->frame_dir = p ? out_stage_dir(st, p, err) : NULL;
    free(p);
    if (!fm->frame_dir) return 2;
  }
  if (o->movie) {
    char* p = path_join(o->out_dir, "movie.mp4");
    const char* tmp = p ? out_stage_external(st, p, err) : NULL;
    free(p);
    if (!tmp) return 2;
    fm->movie = render_movie_open(tmp, w, h, fm->fps, err);
    if (!fm->movie) return 1;
  }
  film_capture(fm, m, s);
  fm->t0 = fm->t1 = 0.0;
  film_shift(fm, m);
  int rc = film_until(fm, m, err);
  return rc > 0 ? 3 : rc ? 1 : 0;
}

// film_open when there are frames to draw; else the overlays are still checked, so that a bad
// --panel or --show is the same usage error with or without them
static int film_start(filming* fm, const limb_model* m, const sim* s, const sinew_run_options* o, double duration,
                      out_stage* st, diag* err) {
  if (o->movie || o->frames) return film_open(fm, m, s, o, duration, st, err);
  film_overlay ov;
  return film_overlay_parse(m, o->labels, o->panel, o->show, &ov, err);
}

// after the step that ended at t1: draw the frames that fall in it
static int film_step(filming* fm, const limb_model* m, const sim* s, double t1, double dt, diag* err) {
  if ((double)fm->next / fm->fps <= t1 + 1e-9) {
    film_shift(fm, m);
    film_capture(fm, m, s);
    fm->t0 = fm->t1;
    fm->t1 = t1;
    return film_until(fm, m, err);
  }
  if ((double)(fm->next) / fm->fps <= t1 + dt + 1e-9) {
    // the next step holds a frame: keep this step's state as its start
    film_capture(fm, m, s);
    fm->t1 = t1;
  }
  return 0;
}

// --hold: the excitations that hold q0 (the model's init where NULL), and the data put at
// that held state; 0, 1 (the pose cannot be held) or 2 (bad input)
static int run_hold(const sinew_model* model, sinew_data* d, const sinew_run_options* o, sinew_error* e) {
  const limb_model* m = model->limb;
  if (o->excitation) {
    diag_set((diag*)e, o->excitation, 0, "a held run takes the held excitations as its base: no excitation table");
    return 2;
  }
  size_t nj = (size_t)(m->njoint > 0 ? m->njoint : 1), nm = (size_t)(m->nmuscle > 0 ? m->nmuscle : 1);
  double* q = malloc(sizeof(double) * (nj + nm));
  if (!q) {
    diag_set((diag*)e, m->file, 0, "out of memory");
    return 2;
  }
  double* u = q + nj;
  for (int j = 0; j < m->njoint; j++) q[j] = o->q0 ? o->q0[j] : m->joint_init[j];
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

// the run's statistics at one instant (sweep summaries: run_stats in api_internal.h)
static void stats_update(run_stats* st, const sinew_data* d) {
  if (!st) return;
  const limb_model* m = d->m;
  const double *q = sinew_outputs(d, SINEW_Q), *f = sinew_outputs(d, SINEW_FORCE), *ia = sinew_outputs(d, SINEW_IA),
               *ib = sinew_outputs(d, SINEW_IB);
  for (int j = 0; j < m->njoint; j++) {
    st->q_final[j] = q[j];
    if (st->n == 0 || q[j] < st->q_min[j]) st->q_min[j] = q[j];
    if (st->n == 0 || q[j] > st->q_max[j]) st->q_max[j] = q[j];
  }
  for (int i = 0; i < m->nmuscle; i++) {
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
  const limb_model* m = model->limb;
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
  char key[LIMB_NAME_MAX + 16];
  for (int j = 0; j < m->njoint; j++) {  // the initial angles [rad]
    snprintf(key, sizeof key, "init.%s", m->joint_name[j]);
    sinew_recorder_attr_num(rec, key, o->q0 ? o->q0[j] : m->joint_init[j], NULL);
  }
  // the parameter overrides the model was loaded with (--set-param), each under its own key
  char okey[300];
  for (int k = 0; k < model->noverride; k++) {
    snprintf(okey, sizeof okey, "set_param.%s", model->override_key[k]);
    sinew_recorder_attr_num(rec, okey, model->override_value[k], NULL);
  }
}

int sinew_run(const sinew_model* model, const sinew_run_options* o, sinew_run_result* res, sinew_error* e) {
  return run_with_stats(model, o, res, e, NULL);
}

int run_with_stats(const sinew_model* model, const sinew_run_options* o, sinew_run_result* res, sinew_error* e,
                   run_stats* stats) {
  diag* err = (diag*)e;
  if (!model || !o) return diag_set(err, "", 0, "no %s given (NULL)", model ? "options" : "model"), 2;
  const limb_model* m = model->limb;
  double dt = o->dt > 0 ? o->dt : 1e-3, out_dt = o->out_dt > 0 ? o->out_dt : dt;
  sinew_run_result rr = {0};
  int status = 0;
  filming fm = {0};
  sinew_recorder* rec = NULL;
  sinew_options so = {.dt = dt, .muscles_off = o->muscles_off, .no_damping = o->no_damping, .path = o->path};
  sinew_data* d = sinew_data_new(model, o->q0, &so, e);
  if (!d) return 2;
  table_poll tp = {o->poll, o->user, o->duration > 0 ? o->duration : 1.0};
  csv_poll cp = {table_stop, &tp};
  int rc = data_load_excitation(d, o->excitation, &cp, err);
  if (rc == 0) rc = data_load_fusimotor(d, o->fusimotor, &cp, err);
  if (rc == 0) rc = sinew_load_reflexes(d, o->reflex, e);
  if (rc == 0) rc = sinew_load_controller(d, o->controller, e);
  if (rc == 0) rc = data_load_perturbation(d, o->perturb, &cp, err);
  if (rc) {
    status = rc == CSV_STOPPED ? 3 : 2;
    goto done;
  }
  if (m->nreflex_override > 0 && !o->reflex) {
    diag_set(err, m->file, 0, "the override '%s' sets a reflex loop, but the run has no reflex file",
             m->reflex_override[0].key);
    status = 2;
    goto done;
  }
  if (o->hold && (status = run_hold(model, d, o, e))) goto done;
  double duration = o->duration > 0 ? o->duration : d->exc.loaded ? limb_excitation_end(&d->exc) : 1.0;
  long nsteps, every;
  if (!(duration > 0)) {
    diag_set(err, o->excitation ? o->excitation : "", 0, "the duration must be positive (the table ends at t = 0)");
    status = 2;
    goto done;
  }
  if (steps_check(dt, out_dt, duration, 0, &nsteps, &every, err)) {
    status = 2;
    goto done;
  }
  long nrows = nsteps / every + 1;
  if (o->format != SINEW_FORMAT_CSV && o->format != SINEW_FORMAT_H5) {
    diag_set(err, "", 0, "unknown output format %d (SINEW_FORMAT_CSV or SINEW_FORMAT_H5)", o->format);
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
  if ((status = film_start(&fm, m, d->s, o, duration, recorder_stage(rec), err))) goto done;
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
    int filmed = fm.r ? film_step(&fm, m, d->s, (double)(k + 1) * dt, dt, err) : 0;
    if (filmed) {
      status = filmed > 0 ? 3 : 1;
      goto done;
    }
    if ((k + 1) % every == 0) {
      sinew_recorder_row(rec, d);
      rr.rows++;
    }
  }
  if (fm.movie) {
    if (film_finish(&fm, err)) {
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
  rr.frames = fm.next;
  rr.steps = nsteps;
  rr.wall_s = wall() - w0;
done:
  film_free(&fm);           // stops ffmpeg first if the run did not finish
  sinew_recorder_free(rec); // removes every temporary that was not committed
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

// DIR/fascicles.png: path and fascicle lengths [mm] of the two muscles, each on its own axes
// (the path is the longer by the tendon: on shared axes the fascicles' excursion is flat),
// Ia below, and fascicle against path (the tendon's share of the stretch: slope 1/cos(penn)
// for a rigid tendon)
static int replay_plot(const limb_model* m, const trace* tr, const int* pm, sinew_recorder* rec, const char* dir,
                       diag* err) {
  char la[2][96], lb[2][96], lc[2][96];
  plot_series path_s[2], fas_s[2], ia_s[2], fvp_s[2];
  static const uint8_t col[2][3] = {{30, 90, 200}, {230, 110, 20}};
  for (int c2 = 0; c2 < 2; c2++) {
    snprintf(la[c2], sizeof la[c2], "%s path", m->muscle_name[pm[c2]]);
    snprintf(lb[c2], sizeof lb[c2], "%s fascicle", m->muscle_name[pm[c2]]);
    snprintf(lc[c2], sizeof lc[c2], "%s Ia", m->muscle_name[pm[c2]]);
    const uint8_t* c = col[c2];
    path_s[c2] = (plot_series){tr->t, tr->v[2 * c2], (int)tr->n, {c[0], c[1], c[2]}, 2, la[c2]};
    fas_s[c2] = (plot_series){tr->t, tr->v[2 * c2 + 1], (int)tr->n, {c[0], c[1], c[2]}, 2, lb[c2]};
    ia_s[c2] = (plot_series){tr->t, tr->v[4 + c2], (int)tr->n, {c[0], c[1], c[2]}, 2, lc[c2]};
    fvp_s[c2] = (plot_series){tr->v[2 * c2], tr->v[2 * c2 + 1], (int)tr->n, {c[0], c[1], c[2]}, 2, m->muscle_name[pm[c2]]};
  }
  const plot_panel panels[4] = {
      {path_s, 2, "path length (mm)", "t (s)", "Path (muscle-tendon) length", {0.0, 0.0, 0.6, 0.34}},
      {fas_s, 2, "fascicle length (mm)", "t (s)", "Fascicle length", {0.0, 0.34, 0.6, 0.33}},
      {ia_s, 2, "Ia rate (pps)", "t (s)", "Spindle primary (Ia)", {0.0, 0.67, 0.6, 0.33}},
      {fvp_s, 2, "fascicle length (mm)", "path length (mm)", "Fascicle against path", {0.6, 0.0, 0.4, 0.67}},
  };
  FILE* fp = sinew_recorder_extra(rec, "fascicles.png", (sinew_error*)err);
  char* path = path_join(dir, "fascicles.png");  // messages name the file by its path
  int rc = !fp ? -1 : plot_write_png(fp, path ? path : "fascicles.png", 1100, 860, 4, panels, err);
  free(path);
  return rc;
}

int sinew_replay(const sinew_model* model, const sinew_replay_options* o, sinew_replay_result* res, sinew_error* e) {
  diag* err = (diag*)e;
  if (!model || !o) return diag_set(err, "", 0, "no %s given (NULL)", model ? "options" : "model"), 2;
  const limb_model* m = model->limb;
  sinew_replay_result rr = {0};
  if (m->nmuscle == 0) return diag_set(err, m->file, 0, "the limb has no muscles: there is nothing to replay"), 2;
  double dt = o->dt > 0 ? o->dt : 1e-3, out_dt = o->out_dt > 0 ? o->out_dt : dt;
  int status = 0;
  limb_kinematics kin = {0};
  limb_excitation exc = {0};
  limb_fusimotor fus = {0};
  trace tr = {0};
  filming fm = {0};
  sinew_recorder* rec = NULL;
  sinew_data* d = NULL;
  int nj = m->njoint + 1;
  double* q = calloc(2 * (size_t)nj, sizeof(double));
  double* qd = q ? q + nj : NULL;
  if (!q) return diag_set(err, "", 0, "out of memory"), 1;
  if (!o->kinematics) {
    diag_set(err, "", 0, "a replay needs a joint-angle table");
    status = 2;
    goto done;
  }
  table_poll tp = {o->poll, o->user, 1.0};
  csv_poll cp = {table_stop, &tp};
  int rc = limb_kinematics_load(&kin, o->kinematics, m, &cp, err);
  if (rc) {
    status = rc == CSV_STOPPED ? 3 : 2;
    goto done;
  }
  const double t0 = csv_at(&kin.t, 0, 0), t_end = csv_at(&kin.t, kin.t.nrow - 1, 0);
  long nsteps, every;
  if (steps_check(dt, out_dt, t_end - t0, 0, &nsteps, &every, err)) {
    status = 2;
    goto done;
  }
  // the data starts at the table's first pose at rest, then moves kinematically; its own
  // time runs from 0, the table's from t0
  limb_kinematics_at(&kin, m, t0, q, qd);
  sinew_options so = {.dt = dt, .path = o->path};
  d = sinew_data_new(model, q, &so, e);
  if (!d) {
    status = 2;
    goto done;
  }
  // the tables run in the replay's time (from t0), so the replay applies them itself
  rc = o->excitation ? limb_excitation_load(&exc, o->excitation, m, &cp, err) : 0;
  if (rc == 0 && o->fusimotor) rc = limb_fusimotor_load(&fus, o->fusimotor, m, &cp, err);
  if (rc) {
    status = rc == CSV_STOPPED ? 3 : 2;
    goto done;
  }
  vm_afferents* aff = sim_afferents_mut(d->s);
  if (fus.loaded) {
    limb_fusimotor_at(&fus, t0, aff->gamma_dynamic, aff->gamma_static);
    sim_reset_afferents(d->s);
  }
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
  if ((status = film_start(&fm, m, d->s, &fo, t_end - t0, recorder_stage(rec), err))) goto done;
  // the two muscles of the plot
  int pm[2] = {limb_muscle(m, "sol"), limb_muscle(m, "mg")};
  if (pm[0] < 0 || pm[1] < 0) {
    pm[0] = 0;
    pm[1] = m->nmuscle > 1 ? 1 : 0;
  }
  const vm_data* v = sim_muscles(d->s);
  const limb_path* p = sim_path(d->s);
  double* base = sinew_inputs(d, SINEW_EXCITATION);
  double* base_rate = sinew_inputs(d, SINEW_EXCITATION_RATE);
  for (long s = 0; s <= nsteps; s++) {
    double tt = t0 + (double)s * dt;
    limb_excitation_at(&exc, tt, base, base_rate, m->nmuscle);
    if (s % every == 0) {
      sinew_recorder_row(rec, d);
      rr.rows++;
      double vals[6];
      for (int c2 = 0; c2 < 2; c2++) {
        int i = pm[c2];
        vals[2 * c2] = 1e3 * p->lmt[i];
        vals[2 * c2 + 1] = 1e3 * v->lce[i];
        vals[4 + c2] = aff->ia[i];
        // the fascicle a rigid tendon would give: the path less the tendon at L0T
        double rigid = (p->lmt[i] - m->vm->l0t[i]) / m->vm->cos_penn[i];
        double diff = fabs(v->lce[i] - rigid);
        rr.rigid_max[c2] = fmax(rr.rigid_max[c2], diff);
        rr.rigid_mean[c2] += diff;
      }
      if (trace_push(&tr, tt, vals)) {
        diag_set(err, "", 0, "out of memory");
    status = 1;
        goto done;
      }
    }
    if (s == nsteps) break;
    if ((s & 255) == 0 && o->poll && o->poll(tt - t0, t_end - t0, o->user)) {
      status = 3;
      goto done;
    }
    limb_fusimotor_at(&fus, tt + dt, aff->gamma_dynamic, aff->gamma_static);
    if (sinew_step(d, 1, e)) {
      status = 1;
      snprintf(err->file, sizeof err->file, "%s", o->kinematics);
      err->line = limb_kinematics_line(&kin);
      goto done;
    }
    // the next instant
    limb_kinematics_at(&kin, m, t0 + (double)(s + 1) * dt, q, qd);
    if (sinew_set_kinematics(d, q, qd, e)) {
      status = 1;
      goto done;
    }
    if (fm.r && film_step(&fm, m, d->s, (double)(s + 1) * dt, dt, err)) {
      status = 1;
      goto done;
    }
  }
  if (fm.movie && film_finish(&fm, err)) {
    status = 1;
    goto done;
  }
  if (replay_plot(m, &tr, pm, rec, o->out_dir, err)) {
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
  rr.frames = fm.next;
done:
  film_free(&fm);
  limb_excitation_free(&exc);
  limb_fusimotor_free(&fus);
  sinew_recorder_free(rec);
  trace_free(&tr);
  limb_kinematics_free(&kin);
  sinew_data_free(d);
  free(q);
  if (res) *res = rr;
  return status;
}
