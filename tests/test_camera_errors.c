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
  assert_int_equal(scratch_dir_remove(), 0);
  render_camera cam;
  diag err = {0};
  assert_int_equal(render_camera_load(SINEW_ROOT "/renders/planar_arm.cam", &cam, &err), 0);
  assert_near(cam.ortho, 0.48, 0.0);
  assert_int_equal(render_camera_load(SINEW_ROOT "/renders", &cam, &err), -1);
  if (!strstr(err.msg, "it is a directory")) fail_msg("%s", err.msg);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(cameras)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
