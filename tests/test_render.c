// test_render.c - off-screen frames: size, colours at known pixels, activation colours,
// projection of body origins, and (through the CLI) frame counts, movies, atomic writes.
#include <math.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "limb.h"
#include "render.h"
#include "test_support.h"

#define DEG (3.14159265358979323846 / 180.0)
#define W 320
#define H 240

static limb_model* arm;
static render* rend;
static limb_kin* kin;
static limb_path* path;
static double act[8], fas[8];

static int setup(void** state) {
  (void)state;
  diag err;
  arm = limb_load(SINEW_ROOT "/limbs/planar_arm.xml", &err);
  if (!arm) return -1;
  render_camera cam;
  if (render_camera_load(SINEW_ROOT "/renders/planar_arm.cam", &cam, &err)) return -1;
  rend = render_new(arm, &cam, W, H, &err);
  kin = limb_kin_new(arm);
  path = limb_path_new(arm);
  double q[2] = {0.0, 90 * DEG};
  limb_forward(arm, q, NULL, kin);
  limb_path_eval(arm, kin, path);
  for (int i = 0; i < arm->nmuscle; i++) fas[i] = vm_passive_lce(arm->vm, i, path->lmt[i]) * arm->vm->cos_penn[i];
  return rend ? 0 : -1;
}

static int teardown(void** state) {
  (void)state;
  render_free(rend);
  limb_kin_free(kin);
  limb_path_free(path);
  limb_free(arm);
  return 0;
}

static const uint8_t* frame(double activation) {
  for (int i = 0; i < arm->nmuscle; i++) act[i] = activation;
  render_scene sc = {.kin = kin, .path = path, .activation = act, .fascicle = fas, .time = 0, .show_time = 0};
  return render_frame(rend, &sc);
}

static const uint8_t* pixel(const uint8_t* px, double x, double y) {
  int ix = (int)x, iy = (int)y;
  assert_true(ix >= 0 && iy >= 0 && ix < W && iy < H);
  return px + 4 * ((size_t)iy * W + ix);
}

// a frame with overlays, copied out (the renderer's buffer is the next frame's)
static uint8_t* overlay_frame(int show_time, int labels, const double* afferent, double t) {
  diag err;
  assert_int_equal(render_set_overlay(rend, labels, 0, NULL, NULL, afferent ? "Ia" : NULL, &err), 0);
  for (int i = 0; i < arm->nmuscle; i++) act[i] = 0.3;
  render_scene sc = {.kin = kin, .path = path, .activation = act, .fascicle = fas, .time = t, .show_time = show_time,
                     .afferent = afferent};
  uint8_t* out = malloc(4 * (size_t)W * H);
  assert_non_null(out);
  memcpy(out, render_frame(rend, &sc), 4 * (size_t)W * H);
  assert_int_equal(render_set_overlay(rend, 0, 0, NULL, NULL, NULL, &err), 0);
  return out;
}

// the colour bar (at 240 rows, half of the 480-row layout: x 7 to 14, y 30 to 85, 0 at the
// bottom) shows the activation map's own colours
static void colour_bar_shows_the_map(void** state) {
  (void)state;
  uint8_t* with = overlay_frame(1, 0, NULL, 1.25);
  uint8_t* without = overlay_frame(0, 0, NULL, 1.25);
  for (int k = 1; k <= 9; k += 4) {
    double a = k / 10.0, y = 30 + 55 * (1 - a);
    float c[3];
    render_activation_colour(a, c);
    const uint8_t* p = pixel(with, 10.5, y);
    printf("# bar at a = %.1f (y %.1f): %d %d %d, the map %.0f %.0f %.0f\n", a, y, p[0], p[1], p[2], 255 * c[0],
           255 * c[1], 255 * c[2]);
    for (int i = 0; i < 3; i++) assert_true(fabs(p[i] - 255.0 * c[i]) <= 6.0);
    const uint8_t* q = pixel(without, 10.5, y);
    assert_true(q[0] > 200 && q[1] > 200);  // the background there without it
  }
  // the time stamp: dark text pixels in its line, none without it
  int text = 0, none = 0;
  for (int y = 4; y < 18; y++)
    for (int x = 4; x < 80; x++) {
      text += pixel(with, x, y)[0] < 150;
      none += pixel(without, x, y)[0] < 150;
    }
  printf("# time stamp: %d ink pixels\n", text);
  assert_true(text > 20);
  assert_int_equal(none, 0);
  free(with);
  free(without);
}

// --labels changes the frame only where the labels and their leaders are, and no label
// covers another
static void labels_only_in_their_boxes(void** state) {
  (void)state;
  uint8_t* plain = overlay_frame(0, 0, NULL, 0);
  uint8_t* lab = overlay_frame(0, 1, NULL, 0);
  diag err;
  assert_int_equal(render_set_overlay(rend, 1, 0, NULL, NULL, NULL, &err), 0);
  free(overlay_frame(0, 1, NULL, 0));  // (overlay_frame resets the overlays: draw once more)
  assert_int_equal(render_set_overlay(rend, 1, 0, NULL, NULL, NULL, &err), 0);
  render_scene sc = {.kin = kin, .path = path, .activation = act, .fascicle = fas};
  render_frame(rend, &sc);
  const double* box = render_label_boxes(rend);
  assert_non_null(box);
  long changed = 0, outside = 0;
  for (int y = 0; y < H; y++)
    for (int x = 0; x < W; x++) {
      if (!memcmp(pixel(plain, x, y), pixel(lab, x, y), 4)) continue;
      changed++;
      int in = 0;
      for (int b = 0; b < 2 * arm->nmuscle && !in; b++) {
        const double* r = &box[4 * b];
        in = x >= r[0] - 1 && x <= r[2] + 1 && y >= r[1] - 1 && y <= r[3] + 1;
      }
      outside += !in;
    }
  printf("# labels: %ld pixels changed, %ld outside the boxes\n", changed, outside);
  assert_true(changed > 200);
  assert_int_equal(outside, 0);
  for (int i = 0; i < arm->nmuscle; i++)
    for (int j = i + 1; j < arm->nmuscle; j++) {
      const double *a = &box[8 * i], *b = &box[8 * j];
      int overlap = a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3];
      if (overlap) fail_msg("the labels of %s and %s overlap", arm->muscle_name[i], arm->muscle_name[j]);
    }
  assert_int_equal(render_set_overlay(rend, 0, 0, NULL, NULL, NULL, &err), 0);
  free(plain);
  free(lab);
}

// --show: rings of the ring colour around the muscles, larger and brighter with the rate
static void afferent_rings_follow_the_rate(void** state) {
  (void)state;
  double rate[8];
  int green[3];
  for (int k = 0; k < 3; k++) {
    for (int i = 0; i < arm->nmuscle; i++) rate[i] = 100.0 * k;
    uint8_t* px = overlay_frame(0, 0, rate, 0);
    green[k] = 0;
    for (int y = 0; y < H - 14; y++)  // above the legend's line
      for (int x = 0; x < W; x++) {
        const uint8_t* p = pixel(px, x, y);
        green[k] += p[1] > p[0] + 40 && p[1] > p[2] + 20;
      }
    free(px);
  }
  printf("# ring pixels at 0, 100, 200 pps: %d %d %d\n", green[0], green[1], green[2]);
  assert_int_equal(green[0], 0);
  assert_true(green[1] > 50 && green[2] > green[1]);
}

static void background_bodies_and_muscles(void** state) {
  (void)state;
  const uint8_t* px = frame(0.0);
  // not blank: many distinct colours
  int dark = 0, bone = 0;
  for (int k = 0; k < W * H; k++) {
    const uint8_t* p = px + 4 * k;
    dark += p[0] < 100 && p[2] > p[0];
    bone += p[0] > 180 && p[0] > p[2] + 25;
  }
  assert_true(dark > 30 && bone > 100);
  // background at a corner (off-white; grid lines are a shade darker)
  const uint8_t* bg = pixel(px, W - 3, H / 2 + 1);
  assert_true(bg[0] > 215 && bg[1] > 215 && bg[2] > 205);
  // the forearm capsule at its middle: bone colour (warm, light)
  int fore = limb_body(arm, "r_ulna_radius_hand");
  double mid[3], sx, sy;
  for (int c = 0; c < 3; c++) {
    const double* R = &kin->R[9 * fore];
    double local[3] = {0.0035, -0.1305, 0};
    mid[c] = kin->x[3 * fore + c] + R[3 * c] * local[0] + R[3 * c + 1] * local[1] + R[3 * c + 2] * local[2];
  }
  render_project(rend, mid, &sx, &sy);
  const uint8_t* b = pixel(px, sx, sy);
  printf("# forearm pixel (%.0f, %.0f): %d %d %d\n", sx, sy, b[0], b[1], b[2]);
  assert_true(b[0] > 150 && b[0] > b[2] + 20 && b[1] > b[2]);
}

// pixel at the middle of muscle i's drawn fascicle: the path point halfway along it
static void fascicle_pixel(int i, double* sx, double* sy) {
  int q0 = arm->point_adr[i], n = arm->point_num[i];
  double L = path->lmt[i], lt = L - fas[i], target = 0.25 * lt + 0.5 * fas[i], run = 0;
  for (int q = q0; q < q0 + n - 1; q++) {
    const double *a = &path->p[3 * q], *b = &path->p[3 * (q + 1)];
    double seg = sqrt(pow(b[0] - a[0], 2) + pow(b[1] - a[1], 2) + pow(b[2] - a[2], 2));
    if (run + seg >= target && !path->wrapped[q]) {
      double f = (target - run) / seg, p[3];
      for (int c = 0; c < 3; c++) p[c] = a[c] + f * (b[c] - a[c]);
      render_project(rend, p, sx, sy);
      return;
    }
    run += seg;
  }
  fail_msg("no straight segment at the fascicle's middle");
}

static void activation_changes_muscle_colour(void** state) {
  (void)state;
  int bra = limb_muscle(arm, "BICshort");
  double sx, sy;
  fascicle_pixel(bra, &sx, &sy);
  uint8_t rest[4], full[4];
  memcpy(rest, pixel(frame(0.0), sx, sy), 4);
  memcpy(full, pixel(frame(1.0), sx, sy), 4);
  printf("# BICshort fascicle pixel (%.0f, %.0f): rest %d %d %d, full %d %d %d\n", sx, sy, rest[0], rest[1], rest[2], full[0],
         full[1], full[2]);
  // rest: dark blue (blue dominates); full: bright red (red dominates, brighter)
  assert_true(rest[2] > rest[0] && rest[0] + rest[1] + rest[2] < 300);
  assert_true(full[0] > full[2] + 80 && full[0] > 150);
  float c0[3], c1[3];
  render_activation_colour(0.0, c0);
  render_activation_colour(1.0, c1);
  assert_true(c0[2] > c0[0] && c1[0] > c1[2]);
  // perceptually ordered: luminance rises monotonically with activation
  double prev = -1;
  for (int k = 0; k <= 20; k++) {
    float c[3];
    render_activation_colour(k / 20.0, c);
    double lum = 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
    assert_true(lum > prev);
    prev = lum;
  }
}

static void body_origin_projects_within_2px(void** state) {
  (void)state;
  const uint8_t* px = frame(0.0);
  int elbow_body = limb_body(arm, "r_ulna_radius_hand");
  double sx, sy;
  render_project(rend, &kin->x[3 * elbow_body], &sx, &sy);
  // the joint marker is a dark grey sphere at the body origin: its centroid
  double cx = 0, cy = 0;
  int n = 0;
  for (int y = (int)sy - 8; y <= (int)sy + 8; y++)
    for (int x = (int)sx - 8; x <= (int)sx + 8; x++) {
      if (x < 0 || y < 0 || x >= W || y >= H) continue;
      const uint8_t* p = px + 4 * ((size_t)y * W + x);
      if (p[0] < 90 && p[1] < 90 && p[2] < 100 && abs(p[0] - p[2]) < 30) {
        cx += x + 0.5;
        cy += y + 0.5;
        n++;
      }
    }
  assert_true(n > 4);
  cx /= n;
  cy /= n;
  printf("# elbow origin projected at (%.2f, %.2f), marker centroid (%.2f, %.2f), %d px\n", sx, sy, cx, cy, n);
  assert_true(fabs(cx - sx) <= 2.0 && fabs(cy - sy) <= 2.0);
}

// ---------------------------------------------------------------------------
// through the CLI

static int sh(const char* cmd) {
  int rc = system(cmd);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

static void png_size(const char* file, int* w, int* h) {
  FILE* fp = fopen(file, "rb");
  assert_non_null(fp);
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
  png_infop info = png_create_info_struct(png);
  png_init_io(png, fp);
  png_read_info(png, info);
  *w = (int)png_get_image_width(png, info);
  *h = (int)png_get_image_height(png, info);
  png_destroy_read_struct(&png, &info, NULL);
  fclose(fp);
}

// plots: a panel of y against another series' x (fascicle against path) puts the line where
// its values are, and the text is drawn (dark pixels in the axis label's strip)
static void plot_draws_series_against_x(void** state) {
  (void)state;
  double x[3] = {10, 20, 30}, t[3] = {0, 1, 2};
  plot_series a = {t, x, 3, {200, 30, 30}, 3, "mg path"};
  plot_series b = {x, x, 3, {30, 30, 200}, 3, "mg"};
  plot_panel pn[2] = {{&a, 1, "length (mm)", "t (s)", "Path", {0, 0, 0.5, 1}},
                      {&b, 1, "fascicle (mm)", "path (mm)", "Fascicle against path", {0.5, 0, 0.5, 1}}};
  char file[64];
  snprintf(file, sizeof file, "/tmp/sinew-plot-%d.png", (int)getpid());
  FILE* fp = fopen(file, "wb");
  assert_non_null(fp);
  diag err;
  assert_int_equal(plot_write_png(fp, file, 400, 300, 2, pn, &err), 0);
  assert_int_equal(fclose(fp), 0);
  png_image im = {.version = PNG_IMAGE_VERSION};
  assert_true(png_image_begin_read_from_file(&im, file));
  im.format = PNG_FORMAT_RGBA;
  uint8_t* px = malloc(PNG_IMAGE_SIZE(im));
  assert_non_null(px);
  assert_true(png_image_finish_read(&im, NULL, px, 0, NULL));
  assert_int_equal(im.width, 400);
  assert_int_equal(im.height, 300);
  // the second panel's plot area: x 270 to 388, y 30 to 256 (70 px left, 12 right, 30 top,
  // 44 below); y = x runs through its centre
  const uint8_t* c = px + 4 * ((size_t)143 * 400 + 329);
  printf("# centre of the x-y panel: %d %d %d\n", c[0], c[1], c[2]);
  assert_true(c[2] > 150 && c[0] < 100);
  int ink = 0;  // "path (mm)" under the second panel (its baseline at 292)
  for (int y = 280; y < 296; y++)
    for (int xx = 290; xx < 370; xx++) ink += px[4 * ((size_t)y * 400 + xx)] < 120;
  assert_true(ink > 20);
  free(px);
  png_image_free(&im);
  remove(file);
}

static void frames_movie_and_still(void** state) {
  (void)state;
  char cmd[2048], dir[64];
  snprintf(dir, sizeof dir, "/tmp/sinew-render-%d", (int)getpid());
  // with DISPLAY unset; 0.5 s at 30 fps: floor(0.5 * 30) + 1 = 16 frames
  snprintf(cmd, sizeof cmd,
           "cd '%s' && env -u DISPLAY '%s' run limbs/planar_arm.xml --duration 0.5 --excitation limbs/planar_arm_excitation.csv "
           "--frames --movie --size 160x120 --out %s/a 2>/dev/null",
           SINEW_ROOT, SINEW_BIN, dir);
  assert_int_equal(sh(cmd), 0);
  char p[256];
  for (int k = 0; k < 16; k++) {
    snprintf(p, sizeof p, "%s/a/frames/%06d.png", dir, k);
    assert_true(file_exists(p));
  }
  snprintf(p, sizeof p, "%s/a/frames/%06d.png", dir, 16);
  assert_false(file_exists(p));
  int w, h;
  snprintf(p, sizeof p, "%s/a/frames/%06d.png", dir, 15);
  png_size(p, &w, &h);
  assert_int_equal(w, 160);
  assert_int_equal(h, 120);
  snprintf(p, sizeof p, "%s/a/movie.mp4", dir);
  assert_true(file_exists(p));
  if (sh("command -v ffprobe >/dev/null 2>&1") == 0) {
    snprintf(cmd, sizeof cmd,
             "test \"$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames -of csv=p=0 %s)\" = 16", p);
    assert_int_equal(sh(cmd), 0);
    snprintf(cmd, sizeof cmd,
             "test \"$(ffprobe -v error -select_streams v:0 -show_entries stream=codec_name,pix_fmt -of csv=p=0 %s)\" = h264,yuv420p", p);
    assert_int_equal(sh(cmd), 0);
  }
  // a 1 s run at 24 fps: 25 frames
  snprintf(cmd, sizeof cmd, "cd '%s' && '%s' run limbs/cat_hindlimb.xml --duration 1 --fps 24 --frames --size 64x48 --out %s/b 2>/dev/null",
           SINEW_ROOT, SINEW_BIN, dir);
  assert_int_equal(sh(cmd), 0);
  snprintf(p, sizeof p, "%s/b/frames/%06d.png", dir, 24);
  assert_true(file_exists(p));
  snprintf(p, sizeof p, "%s/b/frames/%06d.png", dir, 25);
  assert_false(file_exists(p));
  // a movie cut short by a blow-up is not left behind, nor its temporary
  snprintf(cmd, sizeof cmd, "cd '%s' && '%s' run tests/data/runaway.xml --excitation tests/data/runaway_exc.csv --movie --camera planar_arm --size 64x48 --out %s/c 2>/dev/null",
           SINEW_ROOT, SINEW_BIN, dir);
  assert_int_equal(sh(cmd), 1);
  snprintf(p, sizeof p, "%s/c/movie.mp4", dir);
  assert_false(file_exists(p));
  snprintf(p, sizeof p, "%s/c/movie.mp4.tmp.mp4", dir);
  assert_false(file_exists(p));
  // an odd size cannot make a movie
  snprintf(cmd, sizeof cmd, "cd '%s' && '%s' run limbs/planar_arm.xml --duration 0.1 --movie --size 161x120 --out %s/d 2>/dev/null",
           SINEW_ROOT, SINEW_BIN, dir);
  assert_int_equal(sh(cmd), 2);
  // without ffmpeg on the PATH: the package is named and the frames are still written
  snprintf(cmd, sizeof cmd, "cd '%s' && PATH=/nonexistent '%s' run limbs/planar_arm.xml --duration 0.1 --movie --size 64x48 --out %s/e 2>%s/e.err",
           SINEW_ROOT, SINEW_BIN, dir, dir);
  assert_int_equal(sh(cmd), 0);
  snprintf(cmd, sizeof cmd, "grep -q 'apt-get install ffmpeg' %s/e.err && test -f %s/e/frames/000003.png", dir, dir);
  assert_int_equal(sh(cmd), 0);
  // a still
  snprintf(cmd, sizeof cmd, "cd '%s' && '%s' still limbs/planar_arm.xml --set r_elbow_flex=45 --size 100x80 --out %s/still.png",
           SINEW_ROOT, SINEW_BIN, dir);
  assert_int_equal(sh(cmd), 0);
  snprintf(p, sizeof p, "%s/still.png", dir);
  png_size(p, &w, &h);
  assert_int_equal(w, 100);
  assert_int_equal(h, 80);
  snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
  sh(cmd);
}

// --panel with a column the limb has not: exit 2 naming it, nothing written; --show with a
// rate that is none: the same
static void panel_refuses_unknown_columns(void** state) {
  (void)state;
  char cmd[2048], dir[64], p[128];
  snprintf(dir, sizeof dir, "/tmp/sinew-panel-%d", (int)getpid());
  const char* bad[2][2] = {{"--panel r_elbow_flex.q,BIClong.nope", "unknown column 'BIClong.nope'"},
                           {"--show ib2", "'ib2' is not a rate"}};
  for (int k = 0; k < 2; k++) {
    snprintf(cmd, sizeof cmd,
             "cd '%s' && '%s' run limbs/planar_arm.xml --duration 0.1 --frames --size 64x48 %s --out %s/a 2>%s.err",
             SINEW_ROOT, SINEW_BIN, bad[k][0], dir, dir);
    assert_int_equal(sh(cmd), 2);
    snprintf(cmd, sizeof cmd, "grep -q \"%s\" %s.err", bad[k][1], dir);
    assert_int_equal(sh(cmd), 0);
    snprintf(p, sizeof p, "%s/a", dir);
    assert_false(file_exists(p));
    // without frames too
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' run limbs/planar_arm.xml --duration 0.1 %s --out %s/a 2>%s.err",
             SINEW_ROOT, SINEW_BIN, bad[k][0], dir, dir);
    assert_int_equal(sh(cmd), 2);
    snprintf(cmd, sizeof cmd, "grep -q \"%s\" %s.err", bad[k][1], dir);
    assert_int_equal(sh(cmd), 0);
    assert_false(file_exists(p));
  }
  // a replay's too
  snprintf(cmd, sizeof cmd,
           "cd '%s' && '%s' replay limbs/cat_hindlimb.xml --kinematics limbs/cat_walk_kinematics.csv --frames --size 64x48 "
           "--panel hip_flexion.q,knee.q --out %s/b 2>%s.err",
           SINEW_ROOT, SINEW_BIN, dir, dir);
  assert_int_equal(sh(cmd), 2);
  snprintf(cmd, sizeof cmd, "grep -q \"unknown column 'knee.q'\" %s.err", dir);
  assert_int_equal(sh(cmd), 0);
  snprintf(p, sizeof p, "%s/b", dir);
  assert_false(file_exists(p));
  snprintf(cmd, sizeof cmd, "rm -rf %s %s.err", dir, dir);
  sh(cmd);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(background_bodies_and_muscles),
      cmocka_unit_test(activation_changes_muscle_colour),
      cmocka_unit_test(body_origin_projects_within_2px),
      cmocka_unit_test(frames_movie_and_still),
      cmocka_unit_test(colour_bar_shows_the_map),
      cmocka_unit_test(labels_only_in_their_boxes),
      cmocka_unit_test(afferent_rings_follow_the_rate),
      cmocka_unit_test(panel_refuses_unknown_columns),
      cmocka_unit_test(plot_draws_series_against_x),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
