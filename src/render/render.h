// render.h - off-screen frames of a limb (OSMesa: no display, no GPU), PNG files and an
// ffmpeg pipe for movies. The OSMesa context and its frame buffer belong to a render object.
#ifndef SINEW_RENDER_H_
#define SINEW_RENDER_H_

#include <stdint.h>
#include <stdio.h>

#include "diag.h"
#include "limb.h"

// A camera preset (renders/NAME.cam): eye, target and up in the world [m]; a perspective
// field of view [deg] or, when ortho > 0, an orthographic half-height of the view [m].
typedef struct render_camera {
  double eye[3], target[3], up[3];
  double fov_deg;
  double ortho;
} render_camera;

// Read a camera preset: lines "key = numbers" (eye, target, up, fov or ortho; # comments).
int render_camera_load(const char* path, render_camera* cam, diag* err);

// What one frame shows besides the bodies' poses: per muscle, its neural activation in [0, 1]
// (sinew run passes U_eff, the filtered excitation) and
// its fascicle length along the path [m] (lce cos(pennation)); the time stamp [s], which also
// places a treadmill belt's marks (they have moved ground_belt time along -ground_walk).
// A model with a ground shows it (a band under a line in planar models, a plane in 3-D) and
// its contact spheres (filled while on); each touching contact's reaction force is an arrow
// from its point on the ground, render_force_scale metres per newton, with a legend (a bar
// of render_force_ref newtons) at the bottom left when the scene has forces.
typedef struct render_scene {
  const limb_kin* kin;
  const limb_path* path;
  const double* activation;     // (nmuscle)
  const double* fascicle;       // (nmuscle)
  double time;
  int show_time;                // the time stamp and the activation colour bar
  const double* panel;          // (npanel of render_set_overlay) the panel's values, or NULL
  const double* afferent;       // (nmuscle) the rates [pps] shown as rings, or NULL
  const double* contact_force;  // (ncontact x 3) each contact's force on the limb [N, world], or NULL
  const double* contact_on;     // (ncontact) 1 touching, 0 not, or NULL: none touches
} render_scene;

typedef struct render render;

// A renderer of width x height pixels (even sizes for movies). NULL with err on failure.
render* render_new(const limb_model* m, const render_camera* cam, int width, int height, diag* err);
void render_free(render* r);

// What frames show over the limb besides the time stamp and colour bar: the muscles' names
// beside them (labels), a panel of npanel columns (names, units as the CSVs name them) with
// their values and the last PANEL_TRACE_S seconds of each as a trace (the trace restarts when
// time goes back), and afferent rings of the rate named afferent ("Ia", ...; NULL: none).
// 0, or -1 with err (out of memory, more than RENDER_PANEL_MAX columns).
#define RENDER_PANEL_MAX 8
#define PANEL_TRACE_S 3.0
int render_set_overlay(render* r, int labels, int npanel, const char* const* names, const char* const* units,
                       const char* afferent, diag* err);

// Where the last frame's labels went: per muscle, its text's box and its leader line's box,
// x0 y0 x1 y1 each [px] (8 nmuscle), or NULL without labels.
const double* render_label_boxes(const render* r);

// Draw the scene; the RGBA pixels (row 0 at the top) stay valid until the next frame.
const uint8_t* render_frame(render* r, const render_scene* scene);

// Project a world point to pixel coordinates (x right, y down) with the renderer's camera.
void render_project(const render* r, const double* world, double* px, double* py);

// The force arrows' scale [m/N] and the legend bar's force [N], fixed for the renderer's model
// (not per frame, so that frames compare): about a third of the limb's length for its whole
// weight, and half the weight, each rounded to 1, 2 or 5 times a power of ten. 0 without a ground.
double render_force_scale(const render* r);
double render_force_ref(const render* r);
// The belt marks' spacing along the walking direction [m]: a fifth of the background grid's
// step. Every RENDER_MARK_MAJOR-th mark is long: at a belt's speed the short ones alias from
// frame to frame (0.5 m/s moves 17 mm a frame at 30 fps), the long ones' period does not.
#define RENDER_MARK_MAJOR 5
double render_mark_spacing(const render* r);

// The colour map of activation: perceptually ordered, dark blue at 0 to bright red at 1.
void render_activation_colour(double a, float* rgb);

// A line plot: panels of series (against time, or against the series' x when given), drawn
// with cairo and written as PNG.
typedef struct plot_series {
  const double* t;              // (n) the x values
  const double* y;              // (n)
  int n;
  uint8_t rgb[3];
  int width;                    // line width [px]
  const char* label;
} plot_series;

// One panel: its series, y label, x label, title; a rectangle of the figure in fractions of
// its width and height (x, y of the top-left corner, w, h).
typedef struct plot_panel {
  const plot_series* series;
  int nseries;
  const char *ylabel, *xlabel, *title;
  double box[4];
} plot_panel;

// Draw the panels (axes, ticks, labels and legends in DejaVu Sans) as PNG of w x h into fp
// (a staged file; name is for messages). 0 or -1 with err.
int plot_write_png(FILE* fp, const char* name, int w, int h, int npanel, const plot_panel* panels, diag* err);

// Write RGBA pixels as PNG (zlib level 1, SUB filter: the encoder dominates a frame, and
// level 1 keeps it fast) to path, complete or not at all (stage.h). Return 0; -1 with err
// when path cannot be created (bad usage: exit 2); 1 with err when writing it failed (a full
// disk: exit 1, the run failed); stop (if not NULL) is asked before the file moves into place:
// nonzero (given user) leaves nothing and returns 2.
int render_write_png(const char* path, const uint8_t* rgba, int width, int height, int (*stop)(void*), void* user,
                     diag* err);
// The same into an open stream (a staged file); name is for messages.
int render_write_png_fp(FILE* fp, const char* name, const uint8_t* rgba, int width, int height, diag* err);

// A movie: frames piped as raw RGBA into ffmpeg (H.264, yuv420p, MP4), started with an
// argument vector (no shell) in its own process group, writing to file_path (a staged
// temporary: stage.h moves it into place once everything else has succeeded).
typedef struct render_movie render_movie;
// Is ffmpeg on the PATH?
int render_have_ffmpeg(void);
render_movie* render_movie_open(const char* file_path, int width, int height, int fps, diag* err);
int render_movie_frame(render_movie* mv, const uint8_t* rgba, diag* err);
// Close ffmpeg's input, wait for it, and check both its exit status and the file it wrote
// (an MP4 with its 'moov' index: ffmpeg can fail writing the trailer). Frees mv. 0 or -1.
int render_movie_finish(render_movie* mv, diag* err);
// Stop ffmpeg at once and free mv (the caller removes the file). NULL is a no-op.
void render_movie_cancel(render_movie* mv);

#endif  // SINEW_RENDER_H_
