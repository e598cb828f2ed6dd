// renderer.c - frames and movies of any data (a Python- or controller-driven run), drawn
// exactly as `sinew run --movie` draws its frames (film_state below and render.h); the films of
// sinew_run and sinew_replay (sinew_film) and the replay's figure.
#include <stdlib.h>
#include <string.h>

#include <errno.h>
#include <math.h>
#include <stdio.h>

#include "api_internal.h"
#include "experiments.h"
#include "recorder_stage.h"
#include "render.h"
#include "stage.h"

static diag* D(sinew_error* e) { return (diag*)e; }

struct sinew_renderer {
  const limb_model* m;
  render* r;
  limb_kin* kin;
  limb_path* path;
  double *q, *act, *fas, *aff, *cforce, *con;  // one block
  double panel[FILM_PANEL_MAX];
  film_overlay ov;
  int width, height;
};

sinew_renderer* sinew_renderer_new(const sinew_model* model, const char* camera_file, int width, int height,
                                   sinew_error* err) {
  if (!model) {
    diag_set(D(err), "", 0, "no model given (NULL)");
    return NULL;
  }
  const limb_model* m = model->limb;
  if (!camera_file) {
    diag_set(D(err), "", 0, "a renderer needs a camera file (renders/NAME.cam)");
    return NULL;
  }
  if (width < 16 || height < 16 || width > 8192 || height > 8192) {
    diag_set(D(err), "", 0, "frame size %dx%d: each side must lie in [16, 8192] pixels", width, height);
    return NULL;
  }
  render_camera cam;
  if (render_camera_load(camera_file, &cam, D(err))) return NULL;
  sinew_renderer* r = calloc(1, sizeof *r);
  if (!r) {
    diag_set(D(err), "", 0, "out of memory");
    return NULL;
  }
  r->m = m;
  r->width = width;
  r->height = height;
  r->kin = limb_kin_new(m);
  r->path = limb_path_new(m);
  r->q = calloc((size_t)(m->njoint + 1 + 3 * (m->nmuscle + 1) + 4 * m->ncontact), sizeof(double));
  if (!r->kin || !r->path || !r->q) {
    diag_set(D(err), "", 0, "out of memory");
    sinew_renderer_free(r);
    return NULL;
  }
  r->act = r->q + m->njoint + 1;
  r->fas = r->act + m->nmuscle + 1;
  r->aff = r->fas + m->nmuscle + 1;
  r->cforce = r->aff + m->nmuscle + 1;
  r->con = r->cforce + 3 * m->ncontact;
  r->ov.show = -1;
  r->r = render_new(m, &cam, width, height, D(err));
  if (!r->r) {
    sinew_renderer_free(r);
    return NULL;
  }
  return r;
}

void sinew_renderer_free(sinew_renderer* r) {
  if (!r) return;
  render_free(r->r);
  limb_kin_free(r->kin);
  limb_path_free(r->path);
  free(r->q);
  free(r);
}

const unsigned char* sinew_render(sinew_renderer* r, const sinew_data* d, sinew_error* err) {
  if (!r || !d) {
    diag_set(D(err), "", 0, "no %s given (NULL)", r ? "data" : "renderer");
    return NULL;
  }
  if (d->m != r->m) {
    diag_set(D(err), r->m->file, 0, "the data is of another model (%s) than the renderer's", d->m->file);
    return NULL;
  }
  film_state(r->m, d->s, r->q, r->act, r->fas);
  film_extras(r->m, d->s, &r->ov, r->panel, r->aff);
  film_contacts(r->m, d->s, r->cforce, r->con);
  limb_forward(r->m, r->q, NULL, r->kin);
  limb_path_eval(r->m, r->kin, r->path);
  render_scene sc = {.kin = r->kin, .path = r->path, .activation = r->act, .fascicle = r->fas, .time = sinew_time(d),
                     .show_time = 1, .panel = r->panel, .afferent = r->ov.show >= 0 ? r->aff : NULL,
                     .contact_force = r->m->ncontact > 0 ? r->cforce : NULL, .contact_on = r->m->ncontact > 0 ? r->con : NULL};
  return render_frame(r->r, &sc);
}

int sinew_renderer_overlay(sinew_renderer* r, int labels, const char* panel, const char* show, sinew_error* err) {
  if (!r) return diag_set(D(err), "", 0, "no renderer given (NULL)");
  film_overlay ov;
  if (film_overlay_parse(r->m, labels, panel, show, &ov, D(err))) return -1;
  if (film_overlay_apply(r->r, &ov, D(err))) return -1;
  r->ov = ov;
  return 0;
}

int sinew_renderer_size(const sinew_renderer* r, int* width, int* height) {
  if (!r) return -1;
  if (width) *width = r->width;
  if (height) *height = r->height;
  return 0;
}

int sinew_render_png(sinew_renderer* r, const sinew_data* d, const char* path, sinew_error* err) {
  if (!path) return diag_set(D(err), "", 0, "no path given (NULL)");
  const unsigned char* px = sinew_render(r, d, err);
  if (!px) return -1;
  return render_write_png(path, px, r->width, r->height, NULL, NULL, D(err));
}

// a movie staged as a file of its own: ffmpeg writes the temporary, renamed at the close
struct sinew_movie {
  out_stage* st;
  render_movie* mv;
  int width, height;
};

sinew_movie* sinew_movie_open(const char* path, int width, int height, int fps, sinew_error* err) {
  if (!path) {
    diag_set(D(err), "", 0, "no path given (NULL)");
    return NULL;
  }
  if (width < 16 || height < 16 || width > 8192 || height > 8192 || width % 2 || height % 2) {
    diag_set(D(err), path, 0, "a movie needs an even size (H.264, yuv420p) of 16 to 8192 pixels a side, got %dx%d",
             width, height);
    return NULL;
  }
  if (fps < 1 || fps > 1000) {
    diag_set(D(err), path, 0, "fps %d is outside [1, 1000]", fps);
    return NULL;
  }
  if (!render_have_ffmpeg()) {
    diag_set(D(err), path, 0, "ffmpeg not found: install it (apt-get install ffmpeg)");
    return NULL;
  }
  sinew_movie* mv = calloc(1, sizeof *mv);
  if (!mv || !(mv->st = out_stage_new())) {
    free(mv);
    diag_set(D(err), path, 0, "out of memory");
    return NULL;
  }
  mv->width = width;
  mv->height = height;
  const char* tmp = out_stage_external(mv->st, path, D(err));
  if (!tmp || !(mv->mv = render_movie_open(tmp, width, height, fps, D(err)))) {
    sinew_movie_free(mv);
    return NULL;
  }
  return mv;
}

int sinew_movie_frame(sinew_movie* mv, const unsigned char* rgba, sinew_error* err) {
  if (!mv || !rgba) return diag_set(D(err), "", 0, "no %s given (NULL)", mv ? "frame" : "movie");
  if (!mv->mv) return diag_set(D(err), "", 0, "the movie is closed");
  return render_movie_frame(mv->mv, rgba, D(err));
}

int sinew_movie_close(sinew_movie* mv, sinew_error* err) {
  if (!mv) return diag_set(D(err), "", 0, "no movie given (NULL)");
  if (!mv->mv) return diag_set(D(err), "", 0, "the movie is closed");
  render_movie* m = mv->mv;
  mv->mv = NULL;
  if (render_movie_finish(m, D(err))) return -1;
  return out_stage_commit(mv->st, D(err));
}

void sinew_movie_free(sinew_movie* mv) {
  if (!mv) return;
  render_movie_cancel(mv->mv);
  out_stage_free(mv->st);
  free(mv);
}

// ---------------------------------------------------------------------------
// the frames of runs and replays (film_state and the rest: api_internal.h)

// frames at t = k / fps: the state is interpolated linearly between the two steps around t
// (sinew_film: sinew_run's and sinew_replay's frames)
typedef struct filming {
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

// ---------------------------------------------------------------------------
// sinew_film: the filming above, of a data the caller steps

struct sinew_film {
  filming fm;
  const limb_model* m;
};

int sinew_film_open(const sinew_data* d, const sinew_run_options* o, double duration, sinew_recorder* rec,
                    sinew_film** out, sinew_error* err) {
  if (out) *out = NULL;
  if (!d || !o || !out || !rec)
    return diag_set(D(err), "", 0, "no %s given (NULL)", !d ? "data" : !o ? "options" : !rec ? "recorder" : "result"), 2;
  if (!o->movie && !o->frames) return film_start(NULL, d->m, d->s, o, duration, NULL, D(err));
  sinew_film* f = calloc(1, sizeof *f);
  if (!f) return diag_set(D(err), "", 0, "out of memory"), 1;
  f->m = d->m;
  sinew_run_options fo = *o;
  fo.out_dir = recorder_dir(rec);  // frames/ and movie.mp4 beside the recorder's files
  int rc = film_start(&f->fm, d->m, d->s, &fo, duration, recorder_stage(rec), D(err));
  if (rc) {
    sinew_film_free(f);
    return rc;
  }
  *out = f;
  return 0;
}

int sinew_film_step(sinew_film* f, const sinew_data* d, sinew_error* err) {
  if (!f) return 0;
  if (!d || d->m != f->m) return diag_set(D(err), "", 0, "the film is given %s", d ? "another model's data" : "no data"), 1;
  int rc = film_step(&f->fm, f->m, d->s, sinew_time(d), sinew_dt(d), D(err));
  return rc > 0 ? 3 : rc ? 1 : 0;
}

int sinew_film_finish(sinew_film* f, sinew_error* err) {
  if (!f || !f->fm.movie) return 0;
  return film_finish(&f->fm, D(err)) ? 1 : 0;
}

long sinew_film_frames(const sinew_film* f) { return f ? f->fm.next : 0; }

void sinew_film_free(sinew_film* f) {
  if (!f) return;
  film_free(&f->fm);  // stops ffmpeg first if the movie was not finished
  free(f);
}

// ---------------------------------------------------------------------------
// sinew_replay's figure (experiments.h)

// path and fascicle on their own axes (the path is the longer by the tendon: on shared axes the
// fascicles' excursion is flat), Ia below, and fascicle against path (the tendon's share of the
// stretch: slope 1/cos(penn) for a rigid tendon)
int replay_figure(FILE* fp, const char* path, const char* const name[2], long n, const double* t,
                  const double* const v[6], sinew_error* err) {
  if (!fp) return -1;
  char la[2][96], lb[2][96], lc[2][96];
  plot_series path_s[2], fas_s[2], ia_s[2], fvp_s[2];
  static const uint8_t col[2][3] = {{30, 90, 200}, {230, 110, 20}};
  for (int c2 = 0; c2 < 2; c2++) {
    snprintf(la[c2], sizeof la[c2], "%s path", name[c2]);
    snprintf(lb[c2], sizeof lb[c2], "%s fascicle", name[c2]);
    snprintf(lc[c2], sizeof lc[c2], "%s Ia", name[c2]);
    const uint8_t* c = col[c2];
    path_s[c2] = (plot_series){t, v[2 * c2], (int)n, {c[0], c[1], c[2]}, 2, la[c2]};
    fas_s[c2] = (plot_series){t, v[2 * c2 + 1], (int)n, {c[0], c[1], c[2]}, 2, lb[c2]};
    ia_s[c2] = (plot_series){t, v[4 + c2], (int)n, {c[0], c[1], c[2]}, 2, lc[c2]};
    fvp_s[c2] = (plot_series){v[2 * c2], v[2 * c2 + 1], (int)n, {c[0], c[1], c[2]}, 2, name[c2]};
  }
  const plot_panel panels[4] = {
      {path_s, 2, "path length (mm)", "t (s)", "Path (muscle-tendon) length", {0.0, 0.0, 0.6, 0.34}},
      {fas_s, 2, "fascicle length (mm)", "t (s)", "Fascicle length", {0.0, 0.34, 0.6, 0.33}},
      {ia_s, 2, "Ia rate (pps)", "t (s)", "Spindle primary (Ia)", {0.0, 0.67, 0.6, 0.33}},
      {fvp_s, 2, "fascicle length (mm)", "path length (mm)", "Fascicle against path", {0.6, 0.0, 0.4, 0.67}},
  };
  return plot_write_png(fp, path, 1100, 860, 4, panels, D(err));
}
