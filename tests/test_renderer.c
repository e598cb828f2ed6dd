// test_renderer.c - the public renderer draws a data's instant exactly as `sinew run
// --frames` draws the frame of that instant (the same PNG bytes), and a movie of a data's
// run through sinew_movie_* is staged like the command's.
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sinew/sinew.h"
#include "test_support.h"

static void frames_equal_the_command(void** state) {
  (void)state;
  assert_int_equal(scratch_dir_make("renderer"), 0);
  char args[512];
  snprintf(args, sizeof args,
           "run limbs/planar_arm.xml --excitation limbs/planar_arm_excitation.csv --duration 0.1 --frames --fps 30 --out %s/cli",
           scratch_dir);
  assert_int_equal(run_sinew(args), 0);
  sinew_error err;
  sinew_model* m = sinew_load(SINEW_ROOT "/limbs/planar_arm.xml", &err);
  assert_non_null(m);
  sinew_data* d = sinew_data_new(m, NULL, NULL, &err);
  assert_non_null(d);
  assert_int_equal(sinew_load_excitation(d, SINEW_ROOT "/limbs/planar_arm_excitation.csv", &err), 0);
  sinew_renderer* r = sinew_renderer_new(m, SINEW_ROOT "/renders/planar_arm.cam", 640, 480, &err);
  assert_non_null(r);
  // frame 0 (t = 0) and frame 3 (t = 0.1 s, step 100): instants on the step grid
  const long steps_at[2] = {0, 100};
  const int frame[2] = {0, 3};
  for (int k = 0; k < 2; k++) {
    assert_int_equal(sinew_step(d, (int)(steps_at[k] - sinew_steps(d)), &err), 0);
    char mine[160], theirs[160];
    snprintf(mine, sizeof mine, "%s/api_%d.png", scratch_dir, frame[k]);
    snprintf(theirs, sizeof theirs, "%s/cli/frames/%06d.png", scratch_dir, frame[k]);
    assert_int_equal(sinew_render_png(r, d, mine, &err), 0);
    size_t na, nb;
    char* a = slurp(mine, &na);
    char* b = slurp(theirs, &nb);
    assert_non_null(a);
    assert_non_null(b);
    assert_int_equal(na, nb);
    assert_int_equal(memcmp(a, b, na), 0);
    free(a);
    free(b);
  }
  // a renderer of another model's data is refused
  sinew_model* cat = sinew_load(SINEW_ROOT "/limbs/cat_hindlimb.xml", &err);
  sinew_data* dc = sinew_data_new(cat, NULL, NULL, &err);
  assert_null(sinew_render(r, dc, &err));
  assert_non_null(strstr(err.msg, "another model"));
  sinew_data_free(dc);
  sinew_model_free(cat);
  // a movie of the data, staged: complete with its index, or nothing
  char path[160];
  snprintf(path, sizeof path, "%s/api.mp4", scratch_dir);
  sinew_movie* mv = sinew_movie_open(path, 640, 480, 30, &err);
  assert_non_null(mv);
  for (int f = 0; f < 10; f++) {
    const unsigned char* px = sinew_render(r, d, &err);
    assert_non_null(px);
    assert_int_equal(sinew_movie_frame(mv, px, &err), 0);
    assert_int_equal(sinew_step(d, 33, &err), 0);
  }
  assert_false(file_exists(path));
  assert_int_equal(sinew_movie_close(mv, &err), 0);
  sinew_movie_free(mv);
  size_t n;
  char* bytes = slurp(path, &n);
  assert_non_null(bytes);
  assert_true(n > 1000);
  int moov = 0;  // the index ffmpeg writes last (an MP4 without it is unplayable)
  for (size_t i = 0; i + 4 <= n && !moov; i++) moov = !memcmp(bytes + i, "moov", 4);
  assert_true(moov);
  free(bytes);
  // an odd size is refused before ffmpeg starts
  assert_null(sinew_movie_open(path, 641, 480, 30, &err));
  assert_non_null(strstr(err.msg, "even size"));
  sinew_renderer_free(r);
  sinew_data_free(d);
  sinew_model_free(m);
  scratch_dir_remove();
}

static int same_bytes(const char* a_path, const char* b_path) {
  size_t na, nb;
  char* a = slurp(a_path, &na);
  char* b = slurp(b_path, &nb);
  int same = a && b && na == nb && !memcmp(a, b, na);
  free(a);
  free(b);
  return same;
}

// with --labels --panel --show: the public renderer given the same overlays draws the
// command's frames byte for byte (its panel traces the frames it drew: every frame here, on
// the step grid at 10 fps), and the same run twice gives the same bytes
static void overlays_equal_the_command(void** state) {
  (void)state;
  assert_int_equal(scratch_dir_make("renderer-ov"), 0);
  const char* ov = "--labels --panel r_elbow_flex.q,BIClong.force,BIClong.ia --show ia";
  char args[768];
  for (int k = 0; k < 2; k++) {
    snprintf(args, sizeof args,
             "run limbs/planar_arm.xml --excitation limbs/planar_arm_excitation.csv --duration 0.3 --frames --fps 10 %s "
             "--out %s/cli%d",
             ov, scratch_dir, k);
    assert_int_equal(run_sinew(args), 0);
  }
  sinew_error err;
  sinew_model* m = sinew_load(SINEW_ROOT "/limbs/planar_arm.xml", &err);
  assert_non_null(m);
  sinew_data* d = sinew_data_new(m, NULL, NULL, &err);
  assert_non_null(d);
  assert_int_equal(sinew_load_excitation(d, SINEW_ROOT "/limbs/planar_arm_excitation.csv", &err), 0);
  sinew_renderer* r = sinew_renderer_new(m, SINEW_ROOT "/renders/planar_arm.cam", 640, 480, &err);
  assert_non_null(r);
  // an unknown column is refused, naming it
  assert_int_equal(sinew_renderer_overlay(r, 1, "r_elbow_flex.q,BIClong.nope", NULL, &err), -1);
  assert_non_null(strstr(err.msg, "unknown column 'BIClong.nope'"));
  assert_int_equal(sinew_renderer_overlay(r, 1, "r_elbow_flex.q,BIClong.force,BIClong.ia", "ia", &err), 0);
  char mine[200], theirs[200], again[200];
  for (int f = 0; f <= 3; f++) {
    assert_int_equal(sinew_step(d, (int)(100 * f - sinew_steps(d)), &err), 0);
    snprintf(mine, sizeof mine, "%s/api_%d.png", scratch_dir, f);
    assert_int_equal(sinew_render_png(r, d, mine, &err), 0);
    snprintf(theirs, sizeof theirs, "%s/cli0/frames/%06d.png", scratch_dir, f);
    snprintf(again, sizeof again, "%s/cli1/frames/%06d.png", scratch_dir, f);
    assert_true(same_bytes(theirs, again));  // deterministic
    if (f == 0 || f == 3) assert_true(same_bytes(mine, theirs));
  }
  // the overlays are drawn: frame 3 with them differs from the default frame
  assert_int_equal(sinew_renderer_overlay(r, 0, NULL, NULL, &err), 0);
  snprintf(again, sizeof again, "%s/plain_3.png", scratch_dir);
  assert_int_equal(sinew_render_png(r, d, again, &err), 0);
  assert_false(same_bytes(mine, again));
  sinew_renderer_free(r);
  sinew_data_free(d);
  sinew_model_free(m);
  scratch_dir_remove();
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(frames_equal_the_command),
                                     cmocka_unit_test(overlays_equal_the_command)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
