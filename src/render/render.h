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
// its fascicle length along the path [m] (lce cos(pennation)); the time stamp [s].
typedef struct render_scene {
  const limb_kin* kin;
  const limb_path* path;
  const double* activation;     // (nmuscle)
  const double* fascicle;       // (nmuscle)
  double time;
  int show_time;
} render_scene;

typedef struct render render;

// A renderer of width x height pixels (even sizes for movies). NULL with err on failure.
render* render_new(const limb_model* m, const render_camera* cam, int width, int height, diag* err);
void render_free(render* r);

// Draw the scene; the RGBA pixels (row 0 at the top) stay valid until the next frame.
const uint8_t* render_frame(render* r, const render_scene* scene);

// Project a world point to pixel coordinates (x right, y down) with the renderer's camera.
void render_project(const render* r, const double* world, double* px, double* py);

// The colour map of activation: perceptually ordered, dark blue at 0 to bright red at 1.
void render_activation_colour(double a, float* rgb);

// Draw text (digits, . - = ( ) /, and the letters a c e f g h i l m n o p r s t u I L T) into
// RGBA pixels at (x0, y0), top-left, glyphs 5x7 times scale.
void render_text(uint8_t* rgba, int w, int h, int x0, int y0, int scale, const char* text, const uint8_t* rgb);

// A line plot: panels of series against time, drawn into RGBA and written as PNG.
typedef struct plot_series {
  const double* t;              // (n)
  const double* y;              // (n)
  int n;
  uint8_t rgb[3];
  int width;                    // line width [px]
  const char* label;
} plot_series;

// Draw npanel panels stacked top to bottom (series[p] with nseries[p] each, y label ylabel[p])
// over the time range of the data, with axes and tick labels, as PNG into fp (a staged file;
// name is for messages).
int plot_write_png(FILE* fp, const char* name, int w, int h, int npanel, const plot_series* const* series,
                   const int* nseries, const char* const* ylabel, const char* xlabel, diag* err);

// Write RGBA pixels as PNG (zlib level 1, SUB filter: the encoder dominates a frame, and
// level 1 keeps it fast) to path, complete or not at all (stage.h). Return 0; -1 with err
// when path cannot be created (bad usage: exit 2); 1 with err when writing it failed (a full
// disk: exit 1, the run failed); stop (if not NULL) is asked before the file moves into place:
// nonzero leaves nothing and returns 2.
int render_write_png(const char* path, const uint8_t* rgba, int width, int height, int (*stop)(void), diag* err);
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
