// test_reflex.c - reflex files: an empty <reflexes/> is no loops, misplaced elements are
// file:line errors, and the delay lines hold only the sources the loops read (bounded).
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sinew/sinew.h"
#include "test_support.h"

static int setup(void** state) {
  (void)state;
  return scratch_dir_make("reflex");
}

static int teardown(void** state) {
  (void)state;
  return scratch_dir_remove();
}

static sinew_data* arm_data(sinew_model** m, double dt) {
  sinew_error err;
  *m = sinew_load(SINEW_ROOT "/limbs/planar_arm.xml", &err);
  assert_non_null(*m);
  sinew_options o = {.dt = dt};
  sinew_data* d = sinew_data_new(*m, NULL, &o, &err);
  if (!d) fail_msg("%s", err.msg);
  return d;
}

static const char* reflex_file(const char* name, const char* text) {
  static char path[128];
  snprintf(path, sizeof path, "%s/%s", scratch_dir, name);
  write_text(path, text);
  return path;
}

// issue 18.12: no <reflex> divided by a zero-length history (UBSan); it is no loops
static void empty_file_is_no_loops(void** state) {
  (void)state;
  sinew_model* m;
  sinew_data* d = arm_data(&m, 1e-3);
  sinew_error err;
  size_t bare = sinew_state_size(d);
  const char* p = reflex_file("empty.xml", "<reflexes/>\n");
  if (sinew_load_reflexes(d, p, &err)) fail_msg("%s", err.msg);
  assert_int_equal(sinew_reflex_min_delay(d), 0);
  assert_int_equal(sinew_state_size(d), bare);
  assert_int_equal(sinew_step(d, 10, &err), 0);
  assert_int_equal(sinew_reset(d, NULL, &err), 0);
  sinew_data_free(d);
  sinew_model_free(m);
}

// issue 18, low: a <reflex> inside a <reflex> was ignored
static void nested_reflex_is_an_error(void** state) {
  (void)state;
  sinew_model* m;
  sinew_data* d = arm_data(&m, 1e-3);
  sinew_error err = {0};
  const char* p = reflex_file("nested.xml",
                              "<reflexes>\n"
                              "  <reflex from=\"BIClong\" afferent=\"ia\" to=\"BIClong\" gain=\"0.004\" delay=\"0.025\">\n"
                              "    <reflex from=\"BRA\" afferent=\"ia\" to=\"BRA\" gain=\"0.004\" delay=\"0.025\"/>\n"
                              "  </reflex>\n"
                              "</reflexes>\n");
  assert_int_equal(sinew_load_reflexes(d, p, &err), -1);
  assert_string_equal(err.file, p);
  assert_int_equal(err.line, 3);
  if (!strstr(err.msg, "<reflex> takes no elements, got <reflex>")) fail_msg("%s", err.msg);
  assert_int_equal(sinew_reflex_min_delay(d), 0);  // nothing loaded
  sinew_data_free(d);
  sinew_model_free(m);
}

// issue 18.14: the delay lines held every muscle's three afferents for the longest delay
// (3 x 6 x 1001 values here); now one ring per source read, as long as its longest delay + 1
static void delay_lines_hold_only_the_sources_read(void** state) {
  (void)state;
  sinew_model* m;
  sinew_data* d = arm_data(&m, 1e-3);
  sinew_error err;
  size_t bare = sinew_state_size(d);
  // BIClong ia read twice (1 s and 0.5 s), BRA ib once (0.2 s): 1001 + 201 values
  const char* p = reflex_file("two.xml",
                              "<reflexes>\n"
                              "  <reflex from=\"BIClong\" afferent=\"ia\" to=\"BIClong\" gain=\"0.004\" delay=\"1\"/>\n"
                              "  <reflex from=\"BIClong\" afferent=\"ia\" to=\"BRA\" gain=\"0.004\" delay=\"0.5\"/>\n"
                              "  <reflex from=\"BRA\" afferent=\"ib\" to=\"BRA\" gain=\"-0.001\" delay=\"0.2\"/>\n"
                              "</reflexes>\n");
  if (sinew_load_reflexes(d, p, &err)) fail_msg("%s", err.msg);
  assert_int_equal(sinew_state_size(d) - bare, sizeof(double) * (1001 + 201));
  assert_int_equal(sinew_reflex_min_delay(d), 200);
  assert_int_equal(sinew_step(d, 50, &err), 0);
  // a state round trip keeps the lines
  size_t n = sinew_state_size(d);
  char* buf = malloc(n);
  assert_non_null(buf);
  assert_int_equal(sinew_get_state(d, buf, n, &err), 0);
  assert_int_equal(sinew_set_state(d, buf, n, &err), 0);
  free(buf);
  sinew_data_free(d);
  sinew_model_free(m);
}

// and bounded: 17 sources of 1 s at dt 1e-6 would be 17 million values (136 MB)
static void delay_lines_are_bounded(void** state) {
  (void)state;
  sinew_model* m;
  sinew_data* d = arm_data(&m, 1e-6);
  sinew_error err = {0};
  static const char* const mus[] = {"TRIlong", "TRIlat", "TRImed", "BIClong", "BICshort", "BRA"};
  static const char* const aff[] = {"ia", "ii", "ib"};
  char text[4096] = "<reflexes>\n";
  for (int k = 0; k < 17; k++) {
    size_t len = strlen(text);
    snprintf(text + len, sizeof text - len,
             "  <reflex from=\"%s\" afferent=\"%s\" to=\"BRA\" gain=\"0.001\" delay=\"1\"/>\n", mus[k % 6], aff[k / 6]);
  }
  strcat(text, "</reflexes>\n");
  const char* p = reflex_file("big.xml", text);
  assert_int_equal(sinew_load_reflexes(d, p, &err), -1);
  assert_string_equal(err.file, p);
  assert_int_equal(err.line, 1);
  if (!strstr(err.msg, "the reflex delay lines would hold 17000017 values") || !strstr(err.msg, "more than 16777216"))
    fail_msg("%s", err.msg);
  // 16 of them fit
  char* cut = text;
  for (int k = 0; k < 17; k++) cut = strchr(cut, '\n') + 1;
  strcpy(cut, "</reflexes>\n");
  p = reflex_file("fits.xml", text);
  if (sinew_load_reflexes(d, p, &err)) fail_msg("%s", err.msg);
  sinew_data_free(d);
  sinew_model_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(empty_file_is_no_loops), cmocka_unit_test(nested_reflex_is_an_error),
                                     cmocka_unit_test(delay_lines_hold_only_the_sources_read),
                                     cmocka_unit_test(delay_lines_are_bounded)};
  return cmocka_run_group_tests(tests, setup, teardown);
}
