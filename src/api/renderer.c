// renderer.c - frames and movies of any data (a Python- or controller-driven run), drawn
// exactly as `sinew run --movie` draws its frames (run.c's film_state and render.h).
#include <stdlib.h>
#include <string.h>

#include "api_internal.h"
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
