// test_camera_errors.c - bad camera presets name the file, the line and the field.
#include <string.h>

#include "render.h"
#include "test_support.h"

static void bad_camera(const char* text, int line, const char* what) {
  char path[128];
  snprintf(path, sizeof path, "%s/view.cam", scratch_dir);
  write_text(path, text);
  render_camera cam;
  diag err = {0};
  assert_int_equal(render_camera_load(path, &cam, &err), -1);
  assert_string_equal(err.file, path);
  if (err.line != line) fail_msg("line %d, want %d (%s)", err.line, line, err.msg);
  if (!strstr(err.msg, what)) fail_msg("'%s' lacks '%s'", err.msg, what);
}

static void bad_camera_path(const char* path, const char* what) {
  render_camera cam;
  diag err = {0};
  assert_int_equal(render_camera_load(path, &cam, &err), -1);
  assert_string_equal(err.file, path);
  if (!strstr(err.msg, what)) fail_msg("'%s' lacks '%s'", err.msg, what);
}

static void cameras(void** state) {
  (void)state;
  assert_int_equal(scratch_dir_make("camera"), 0);
  // a line with no key was read through an uninitialised key (valgrind)
  bad_camera("eye = 0 0 1\n= 3\n", 2, "unknown camera key ''");
  bad_camera("eye = 0 0 1\ntarget = 0 0 0\nfov = 1e999\n", 3, "field 'fov' takes 1 finite number");
  bad_camera("eye = 0 0 inf\ntarget = 0 0 0\n", 1, "field 'eye' takes 3 finite numbers");
  bad_camera("eye = 0 0 1 junk\ntarget = 0 0 0\n", 1, "field 'eye' takes 3 finite numbers");
  bad_camera("eye = 0 0 1\ntarget = 0 0 1\n", 2, "fields 'eye' and 'target' must differ");
  bad_camera("eye = 0 0 1\ntarget = 0 0 0\nup = 0 0 2\n", 3, "field 'up' must be nonzero and not along the view");
  bad_camera("eye = 0 0 1\neye = 0 0 2\n", 2, "field 'eye' is given twice");
  // degenerate projections are refused at load, on the field's line (issue 18: an ortho of
  // 1e-30 hung the grid loop; 0 silently meant perspective)
  bad_camera("eye = 0 0 1\northo = 0\ntarget = 0 0 0\n", 2, "field 'ortho' must be at least 0.001 m, got 0");
  bad_camera("eye = 0 0 1\northo = 0\ntarget = 0 0 0\n", 2, "leave 'ortho' out for a perspective view");
  bad_camera("eye = 0 0 1\ntarget = 0 0 0\northo = 1e-30\n", 3, "field 'ortho' must be at least 0.001 m, got 1e-30");
  bad_camera("eye = 0 0 1\ntarget = 0 0 0\northo = 1e-300\n", 3, "got 1e-300 (a smaller view shows rounding");
  bad_camera("eye = 0 0 1\ntarget = 0 0 0\northo = 0.00099999999999999991\n", 3, "got 0.0009999999999999998");
  bad_camera("eye = 0 0 1\ntarget = 0 0 0\northo = -0.5\n", 3, "field 'ortho' must be at least");
  // far from the origin, single precision sets the smallest view
  bad_camera("eye = 5e5 0 1\ntarget = 5e5 0 0\northo = 1\n", 3, "at least 50 m, got 1 (1e-4 of the target's distance");
  bad_camera("eye = 0 0 1e-4\ntarget = 0 0 0\n", 2, "fields 'eye' and 'target' must be at least 0.001 m apart");
  bad_camera("eye = 0 0 1\ntarget = 0 0 0\nfov = 0.5\n", 3, "field 'fov' must be in [1, 170] deg, got 0.5");
  bad_camera("eye = 0 0 1\nfov = 175\ntarget = 0 0 0\n", 2, "field 'fov' must be in [1, 170] deg, got 175");
  bad_camera("up = 0 0 1\neye = 0 0 1\ntarget = 0 0 0\n", 1, "field 'up' must be nonzero and not along the view");
  bad_camera("eye = 0 0 1\ntarget = 0 0 0\northo = 1e7\n", 3, "field 'ortho' takes 1 finite number within +-1e6");
  // only regular files, and small ones
  bad_camera_path("/dev/zero", "cannot open the camera preset: not a regular file");
  {
    char path[128];
    snprintf(path, sizeof path, "%s/huge.cam", scratch_dir);
    FILE* fp = fopen(path, "w");
    assert_non_null(fp);
    for (int k = 0; k < 10000; k++) fputs("# a comment line\n", fp);
    assert_int_equal(fclose(fp), 0);
    bad_camera_path(path, "the camera preset is larger than 64 kB");
  }
  assert_int_equal(scratch_dir_remove(), 0);
  render_camera cam;
  diag err = {0};
  assert_int_equal(render_camera_load(SINEW_ROOT "/renders/planar_arm.cam", &cam, &err), 0);
  assert_near(cam.ortho, 0.38, 0.0);  // the preset reframed (issue 22)
  assert_int_equal(render_camera_load(SINEW_ROOT "/renders", &cam, &err), -1);
  if (!strstr(err.msg, "it is a directory")) fail_msg("%s", err.msg);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(cameras)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
