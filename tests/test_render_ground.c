// test_render_ground.c - frames of a limb on the ground (limbs/cat_hindlimb_ground.xml): the
// ground line where the plane projects, force arrows at their scale only while a contact is
// on, belt marks that move with the belt and stand still without one, the scale's legend, and
// the same through sinew_render and sinew run --frames.
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "limb.h"
#include "render.h"
#include "sinew/sinew.h"
#include "test_support.h"

#define W 640
#define H 480
#define MODEL SINEW_ROOT "/limbs/cat_hindlimb_ground.xml"
#define CAMERA SINEW_ROOT "/renders/cat_hindlimb_ground.cam"

// render.c's colours, as 8-bit
static const int line_rgb[3] = {115, 110, 102};   // the ground's surface line (0.45 0.43 0.40)
static const int band_rgb[3] = {219, 214, 204};   // the band below it (0.86 0.84 0.80)
static const int mark_rgb[3] = {140, 135, 128};   // the belt marks (0.55 0.53 0.50)
static const int arrow_rgb[3] = {0, 140, 230};    // force arrows (0.00 0.55 0.90)

typedef struct {
  limb_model* m;
  render* r;
  limb_kin* kin;
  limb_path* path;
  double act[64], fas[64];
} ground_view;

static void view_open(ground_view* v, const char* file) {
  diag err;
  v->m = limb_load(file, &err);
  if (!v->m) fail_msg("%s: %s", file, err.msg);
  render_camera cam;
  assert_int_equal(render_camera_load(CAMERA, &cam, &err), 0);
  v->r = render_new(v->m, &cam, W, H, &err);
  assert_non_null(v->r);
  v->kin = limb_kin_new(v->m);
  v->path = limb_path_new(v->m);
  assert_true(v->m->nmuscle <= 64);
  limb_forward(v->m, v->m->joint_init, NULL, v->kin);
  limb_path_eval(v->m, v->kin, v->path);
  for (int i = 0; i < v->m->nmuscle; i++) v->act[i] = 0.2, v->fas[i] = 0.6 * v->path->lmt[i];
}

static void view_close(ground_view* v) {
  render_free(v->r);
  limb_kin_free(v->kin);
  limb_path_free(v->path);
  limb_free(v->m);
}

// a frame at time t with the contacts' forces and on (NULL: none), copied out
static uint8_t* view_frame(ground_view* v, double t, const double* force, const double* on) {
  render_scene sc = {.kin = v->kin, .path = v->path, .activation = v->act, .fascicle = v->fas, .time = t,
                     .contact_force = force, .contact_on = on};
  uint8_t* out = malloc(4 * (size_t)W * H);
  assert_non_null(out);
  memcpy(out, render_frame(v->r, &sc), 4 * (size_t)W * H);
  return out;
}

static int is_rgb(const uint8_t* px, int x, int y, const int* rgb, int tol) {
  if (x < 0 || y < 0 || x >= W || y >= H) return 0;
  const uint8_t* p = px + 4 * ((size_t)y * W + x);
  return abs(p[0] - rgb[0]) <= tol && abs(p[1] - rgb[1]) <= tol && abs(p[2] - rgb[2]) <= tol;
}

// any pixel of that colour within +-1 px of (x, y)
static int near_rgb(const uint8_t* px, double x, double y, const int* rgb, int tol) {
  for (int dy = -1; dy <= 1; dy++)
    for (int dx = -1; dx <= 1; dx++)
      if (is_rgb(px, (int)floor(x) + dx, (int)floor(y) + dy, rgb, tol)) return 1;
  return 0;
}

static void project(const ground_view* v, double x, double y, double* px, double* py) {
  double p[3] = {x, y, 0};
  render_project(v->r, p, px, py);
}

// the plane y = height is the surface line; below it the band, above it not
static void ground_line_where_the_plane_projects(void** state) {
  (void)state;
  ground_view v;
  view_open(&v, MODEL);
  assert_true(v.m->has_ground && v.m->planar);
  uint8_t* px = view_frame(&v, 0, NULL, NULL);
  double h = v.m->ground_height;
  // columns between belt marks (every 2 cm from x = 0) away from the paw (x -0.06 to 0.0)
  const double xs[] = {-0.11, -0.09, 0.05, 0.09, 0.13};
  for (size_t k = 0; k < sizeof xs / sizeof xs[0]; k++) {
    double x, y;
    project(&v, xs[k], h, &x, &y);
    assert_true(y > 380 && y < 440);  // the preset shows the ground low in the frame, not at its edge
    if (!near_rgb(px, x, y, line_rgb, 6)) fail_msg("no ground line at x %g m (%.1f, %.1f px)", xs[k], x, y);
    // the band below, down to the frame's bottom; background above
    for (int dy = 4; y + dy < H - 40; dy += 7)
      if (!is_rgb(px, (int)x, (int)(y + dy), band_rgb, 6)) fail_msg("no band %d px under the line at x %g m", dy, xs[k]);
    assert_false(is_rgb(px, (int)x, (int)(y - 5), band_rgb, 10));
    assert_false(is_rgb(px, (int)x, (int)(y - 5), line_rgb, 10));
  }
  // without forces (a still pose): no arrow, no disc filled, no legend
  for (size_t k = 0; k < (size_t)W * H; k++) {
    int rgb[3] = {px[4 * k], px[4 * k + 1], px[4 * k + 2]};
    if (abs(rgb[0] - arrow_rgb[0]) <= 30 && abs(rgb[1] - arrow_rgb[1]) <= 30 && abs(rgb[2] - arrow_rgb[2]) <= 30)
      fail_msg("the arrows' colour at (%zu, %zu) without forces", k % W, k / W);
  }
  free(px);
  view_close(&v);
}

// a touching contact's force is an arrow from its point on the ground, force_scale m/N long;
// off, there is none; the legend's bar is force_ref newtons at that scale
static void force_arrow_while_on(void** state) {
  (void)state;
  ground_view v;
  view_open(&v, MODEL);
  assert_near(render_force_scale(v.r), 0.01, 1e-12);  // 1 cm per N for the cat
  assert_near(render_force_ref(v.r), 5.0, 1e-12);
  int toe = -1;
  for (int c = 0; c < v.m->ncontact; c++)
    if (!strcmp(v.m->contact_name[c], "toe_pad")) toe = c;
  assert_true(toe >= 0 && v.m->ncontact == 2);
  // the toe pad's point on the ground
  const double* R = &v.kin->R[9 * v.m->contact_body[toe]];
  const double *xb = &v.kin->x[3 * v.m->contact_body[toe]], *lp = &v.m->contact_pos[3 * toe];
  double gx = xb[0] + R[0] * lp[0] + R[1] * lp[1] + R[2] * lp[2], gy = v.m->ground_height;
  double cy = xb[1] + R[3] * lp[0] + R[4] * lp[1] + R[5] * lp[2];  // the sphere's centre
  // 6 N up and backward (away from the limb, which leans forward over the paw)
  double force[6] = {0}, on[2] = {0, 0};
  force[3 * toe] = -3.6, force[3 * toe + 1] = 4.8;
  uint8_t* off = view_frame(&v, 0, force, on);
  on[toe] = 1;
  uint8_t* px = view_frame(&v, 0, force, on);
  double len = 6.0 * 0.01, ux = -0.6, uy = 0.8;
  for (int k = 3; k <= 8; k++) {  // along the shaft, from 30 % to 80 % of its length
    double x, y, f = 0.1 * k;
    project(&v, gx + f * len * ux, gy + f * len * uy, &x, &y);
    if (!near_rgb(px, x, y, arrow_rgb, 30)) fail_msg("no arrow at %d %% of its length (%.1f, %.1f px)", 10 * k, x, y);
    if (near_rgb(off, x, y, arrow_rgb, 60)) fail_msg("an arrow with the contact off (%.1f, %.1f px)", x, y);
  }
  double x, y;
  // the pad's disc: filled in the arrows' colour while on, white while off
  project(&v, gx, cy, &x, &y);
  assert_true(is_rgb(px, (int)x, (int)y, arrow_rgb, 30));
  assert_true(is_rgb(off, (int)x, (int)y, (const int[3]){255, 255, 255}, 12));
  // beyond the arrow's tip: nothing
  project(&v, gx + 1.3 * len * ux, gy + 1.3 * len * uy, &x, &y);
  assert_false(near_rgb(px, x, y, arrow_rgb, 60));
  // the legend: an arrow of 5 N at 1 cm/N at the bottom left (x from 12 px, y 464)
  int run = 0;
  for (int xx = 12; xx < 200; xx++)
    if (is_rgb(px, xx, 464, arrow_rgb, 30)) run++;
  double want = 5.0 * 0.01 * (H / 2) / 0.165;  // the preset's half-height, 0.165 m
  if (!(fabs(run - want) <= 4)) fail_msg("the legend's bar is %d px, want %.1f", run, want);
  for (int xx = 12; xx < 200; xx++) assert_int_equal(is_rgb(off, xx, 464, arrow_rgb, 30), is_rgb(px, xx, 464, arrow_rgb, 30));
  free(off);
  free(px);
  view_close(&v);
}

// the cat's file with a belt (its fibre types named from the source tree)
static void write_belt_model(const char* out, double belt) {
  size_t n;
  char* text = slurp(MODEL, &n);
  assert_non_null(text);
  FILE* fp = fopen(out, "w");
  assert_non_null(fp);
  const char* g = strstr(text, "<ground height=\"-0.25504\"/>");
  const char* f = strstr(text, "fiber_types=\"../muscles/fiber_types.xml\"");
  assert_non_null(g);
  assert_non_null(f);
  assert_true(f < g);
  fwrite(text, 1, (size_t)(f - text), fp);
  fprintf(fp, "fiber_types=\"%s/muscles/fiber_types.xml\"", SINEW_ROOT);
  const char* f_end = f + strlen("fiber_types=\"../muscles/fiber_types.xml\"");
  fwrite(f_end, 1, (size_t)(g - f_end), fp);
  fprintf(fp, "<ground height=\"-0.25504\" belt=\"%g\"/>", belt);
  const char* g_end = g + strlen("<ground height=\"-0.25504\"/>");
  fputs(g_end, fp);
  assert_int_equal(fclose(fp), 0);
  free(text);
}

// the marks (every 2 cm, from x = 0 at t = 0) have moved belt t along -x; a still belt's
// frames at two times have the same marks
static void belt_marks_move_with_the_belt(void** state) {
  (void)state;
  char file[128];
  snprintf(file, sizeof file, "%s/belt.xml", scratch_dir);
  write_belt_model(file, 0.5);
  ground_view v;
  view_open(&v, file);
  assert_near(v.m->ground_belt, 0.5, 1e-12);
  assert_near(render_mark_spacing(v.r), 0.02, 1e-12);
  const double t1 = 0.013;  // 6.5 mm: a third of the spacing
  uint8_t* a = view_frame(&v, 0, NULL, NULL);
  uint8_t* b = view_frame(&v, t1, NULL, NULL);
  int moved = 0;
  for (int k = 2; k <= 6; k++) {  // x 0.04 to 0.12 m: right of the paw
    double x0, x1, y;
    project(&v, 0.02 * k, v.m->ground_height, &x0, &y);
    project(&v, 0.02 * k - 0.5 * t1, v.m->ground_height, &x1, &y);
    double ym = y + 4;  // in the band, where every mark reaches
    if (!near_rgb(a, x0, ym, mark_rgb, 20)) fail_msg("no mark at x %g m at t = 0 (%.1f px)", 0.02 * k, x0);
    if (!near_rgb(b, x1, ym, mark_rgb, 20)) fail_msg("no mark at x %g m at t = %g s (%.1f px)", 0.02 * k - 0.5 * t1, t1, x1);
    if (near_rgb(b, x0, ym, mark_rgb, 20)) fail_msg("a mark still at x %g m at t = %g s", 0.02 * k, t1);
    moved++;
  }
  assert_int_equal(moved, 5);
  free(a);
  free(b);
  view_close(&v);
  // no belt: the same pixels at both times (no time stamp drawn)
  view_open(&v, MODEL);
  assert_near(v.m->ground_belt, 0.0, 0.0);
  a = view_frame(&v, 0, NULL, NULL);
  b = view_frame(&v, t1, NULL, NULL);
  assert_memory_equal(a, b, 4 * (size_t)W * H);
  free(a);
  free(b);
  view_close(&v);
  remove(file);
}

static uint8_t* read_png(const char* file) {
  png_image im = {.version = PNG_IMAGE_VERSION};
  if (!png_image_begin_read_from_file(&im, file)) fail_msg("%s: %s", file, im.message);
  im.format = PNG_FORMAT_RGBA;
  assert_int_equal(im.width, W);
  assert_int_equal(im.height, H);
  uint8_t* px = malloc(PNG_IMAGE_SIZE(im));
  assert_non_null(px);
  assert_true(png_image_finish_read(&im, NULL, px, 0, NULL));
  png_image_free(&im);
  return px;
}

// arrow-coloured pixels more than 20 px above the ground (its row: the preset's target at
// y = -0.13 m and half-height 0.165 m put y = -0.25504 m at row 421.9), away from the pads' discs
static int arrow_pixels(const uint8_t* px) {
  int n = 0;
  for (int y = 0; y < 400; y++)
    for (int x = 0; x < W; x++) n += is_rgb(px, x, y, arrow_rgb, 30);
  return n;
}

// sinew run --frames and sinew_render draw the same frame of the standing cat, with its
// contacts' arrows once it stands, and none at t = 0 (5 mm above the ground)
static void run_and_renderer_draw_the_contacts(void** state) {
  (void)state;
  char args[512];
  snprintf(args, sizeof args,
           "run limbs/cat_hindlimb_ground.xml --excitation limbs/cat_stand.csv --duration 0.5 --frames --fps 10 --out %s/cli",
           scratch_dir);
  assert_int_equal(run_sinew(args), 0);
  sinew_error err;
  sinew_model* m = sinew_load(MODEL, &err);
  assert_non_null(m);
  sinew_data* d = sinew_data_new(m, NULL, NULL, &err);
  assert_non_null(d);
  assert_int_equal(sinew_load_excitation(d, SINEW_ROOT "/limbs/cat_stand.csv", &err), 0);
  sinew_renderer* r = sinew_renderer_new(m, CAMERA, W, H, &err);
  assert_non_null(r);
  const int steps_at[2] = {0, 500}, frame[2] = {0, 5};
  for (int k = 0; k < 2; k++) {
    assert_int_equal(sinew_step(d, steps_at[k] - (int)sinew_steps(d), &err), 0);
    const double* on = sinew_outputs(d, SINEW_CONTACT_ON);
    assert_non_null(on);
    char theirs[160];
    snprintf(theirs, sizeof theirs, "%s/cli/frames/%06d.png", scratch_dir, frame[k]);
    uint8_t* cli = read_png(theirs);
    const unsigned char* mine = sinew_render(r, d, &err);
    assert_non_null(mine);
    assert_memory_equal(mine, cli, 4 * (size_t)W * H);
    int n = arrow_pixels(cli);
    print_message("# t = %g s: contacts on %g %g, %d arrow pixels\n", sinew_time(d), on[0], on[1], n);
    if (k == 0) {
      assert_true(on[0] == 0 && on[1] == 0);
      assert_int_equal(n, 0);
    } else {
      assert_true(on[0] == 1 || on[1] == 1);
      assert_true(n > 60);  // arrows of a few newtons: centimetres of 2.5 px shaft
    }
    free(cli);
  }
  sinew_renderer_free(r);
  sinew_data_free(d);
  sinew_model_free(m);
}

static int setup(void** state) {
  (void)state;
  return scratch_dir_make("render-ground");
}

static int teardown(void** state) {
  (void)state;
  return scratch_dir_remove();
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(ground_line_where_the_plane_projects),
      cmocka_unit_test(force_arrow_while_on),
      cmocka_unit_test(belt_marks_move_with_the_belt),
      cmocka_unit_test(run_and_renderer_draw_the_contacts),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
