// test_reflex.c - reflex files: an empty <reflexes/> is no loops, misplaced elements are
// file:line errors, and the delay lines hold only the sources the loops read (bounded).
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sinew/sinew.h"
#include "sinew/units.h"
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

// the arm held at elbow 90 deg under the shipped experiment's fusimotor drive and reflexes
// (a file, a list or overrides), pushed by the shipped torque step: q and the excitations used
// after 800 steps
static void reflex_run(sinew_model* m, const char* file, const sinew_reflex* list, int n, double* out) {
  sinew_error err;
  double q[2] = {0.0, 90 * SINEW_DEG}, u[6];
  sinew_hold_options ho = {.cocontraction = 0.05};
  assert_int_equal(sinew_hold(m, q, &ho, u, NULL, NULL, &err), 0);
  sinew_data* d = sinew_data_new(m, q, NULL, &err);
  assert_non_null(d);
  assert_int_equal(sinew_load_fusimotor(d, SINEW_ROOT "/limbs/planar_arm_fusimotor.csv", &err), 0);
  assert_int_equal(sinew_load_perturbation(d, SINEW_ROOT "/limbs/planar_arm_perturb.csv", &err), 0);
  if (file && sinew_load_reflexes(d, file, &err)) fail_msg("%s", err.msg);
  if (list && sinew_set_reflexes(d, list, n, &err)) fail_msg("%s", err.msg);
  assert_int_equal(sinew_reset_held(d, q, u, &err), 0);
  assert_int_equal(sinew_step(d, 800, &err), 0);
  memcpy(out, sinew_outputs(d, SINEW_Q), 2 * sizeof(double));
  memcpy(out + 2, sinew_outputs(d, SINEW_EXCITATION_USED), 6 * sizeof(double));
  sinew_data_free(d);
}

// issue 19: reflex parameters are parameters: an override key equals an edited file, a list
// equals the file it lists
static void reflex_overrides_and_lists(void** state) {
  (void)state;
  sinew_error err;
  const char* edited = reflex_file("edited.xml",
                                   "<reflexes>\n"
                                   "  <reflex from=\"BIClong\" afferent=\"ia\" to=\"BIClong\" gain=\"0.006\" delay=\"0.03\" threshold=\"55\"/>\n"
                                   "  <reflex from=\"BICshort\" afferent=\"ia\" to=\"BICshort\" gain=\"0.004\" delay=\"0.025\" threshold=\"60\"/>\n"
                                   "  <reflex from=\"BRA\" afferent=\"ia\" to=\"BRA\" gain=\"0.004\" delay=\"0.025\" threshold=\"60\"/>\n"
                                   "</reflexes>\n");
  sinew_model* plain = sinew_load(SINEW_ROOT "/limbs/planar_arm.xml", &err);
  const char* keys[] = {"reflex.BIClong.ia.BIClong.gain", "reflex.BIClong.ia.BIClong.delay",
                        "reflex.BIClong.ia.BIClong.threshold"};
  double vals[] = {0.006, 0.03, 55};
  sinew_model* over = sinew_load_overrides(SINEW_ROOT "/limbs/planar_arm.xml", keys, vals, 3, &err);
  if (!over) fail_msg("%s", err.msg);
  double a[8], b[8], c[8], base[8];
  reflex_run(plain, edited, NULL, 0, a);
  reflex_run(over, SINEW_ROOT "/limbs/planar_arm_reflex.xml", NULL, 0, b);
  reflex_run(plain, SINEW_ROOT "/limbs/planar_arm_reflex.xml", NULL, 0, base);
  for (int k = 0; k < 8; k++) assert_near(b[k], a[k], 0.0);
  int differs = 0;
  for (int k = 0; k < 8; k++) differs |= a[k] != base[k];
  assert_true(differs);  // the overrides changed the run
  const sinew_reflex list[] = {{"BIClong", "ia", "BIClong", 0.006, 0.03, 55},
                               {"BICshort", "ia", "BICshort", 0.004, 0.025, 60},
                               {"BRA", "ia", "BRA", 0.004, 0.025, 60}};
  reflex_run(plain, NULL, list, 3, c);
  for (int k = 0; k < 8; k++) assert_near(c[k], a[k], 0.0);
  // an override that reaches no loop of the reflexes loaded
  sinew_data* d = sinew_data_new(over, NULL, NULL, &err);
  assert_int_equal(sinew_set_reflexes(d, list + 1, 2, &err), -1);
  assert_non_null(strstr(err.msg, "the override 'reflex.BIClong.ia.BIClong.gain' matches no reflex loop"));
  sinew_data_free(d);
  // list items are checked as a file's (on the plain model: the overrides would mend them)
  d = sinew_data_new(plain, NULL, NULL, &err);
  sinew_reflex bad = {"BIClong", "ia", "BIClong", 2.0, 0.025, 0};
  assert_int_equal(sinew_set_reflexes(d, &bad, 1, &err), -1);
  assert_non_null(strstr(err.msg, "reflex 0: field 'gain': 2 is outside [-1, 1]"));
  bad = (sinew_reflex){"BIClong", "ia", "Nope", 0.1, 0.025, 0};
  assert_int_equal(sinew_set_reflexes(d, &bad, 1, &err), -1);
  assert_non_null(strstr(err.msg, "has no muscle 'Nope'"));
  bad = (sinew_reflex){"BIClong", "iz", "BRA", 0.1, 0.025, 0};
  assert_int_equal(sinew_set_reflexes(d, &bad, 1, &err), -1);
  assert_non_null(strstr(err.msg, "afferent 'iz' is not ia, ii or ib"));
  sinew_data_free(d);
  // bad keys and values are refused at load, naming the key
  const char* badkeys[] = {"reflex.BIClong.ia.Nope.gain", "reflex.BIClong.iz.BIClong.gain", "reflex.BIClong.ia.BIClong.tau",
                           "reflex.BIClong.ia.BIClong", "reflex.BIClong.ia.BIClong.gain.x", "reflex.BIClong.ia.BIClong.delay"};
  const double badvals[] = {0.1, 0.1, 0.1, 0.1, 0.1, 1.5};
  const char* want[] = {"no muscle 'Nope'", "'iz' is not ia, ii or ib", "'tau' is not gain, delay or threshold",
                        "a reflex key is reflex.", "a reflex key is reflex.", "field 'delay': 1.5 is outside [0, 1]"};
  for (int k = 0; k < 6; k++) {
    assert_null(sinew_load_overrides(SINEW_ROOT "/limbs/planar_arm.xml", &badkeys[k], &badvals[k], 1, &err));
    if (!strstr(err.msg, want[k]) || !strstr(err.msg, badkeys[k])) fail_msg("%s: %s", badkeys[k], err.msg);
  }
  sinew_model_free(plain);
  sinew_model_free(over);
}

// --set-param reaches the reflexes of sinew run, and a run with a reflex override and no reflex
// file is refused
static void reflex_override_through_the_command(void** state) {
  (void)state;
  char args[1024], p[256];
  const char* edited = reflex_file("edited2.xml",
                                   "<reflexes>\n"
                                   "  <reflex from=\"BIClong\" afferent=\"ia\" to=\"BIClong\" gain=\"0.006\" delay=\"0.025\" threshold=\"60\"/>\n"
                                   "  <reflex from=\"BICshort\" afferent=\"ia\" to=\"BICshort\" gain=\"0.004\" delay=\"0.025\" threshold=\"60\"/>\n"
                                   "  <reflex from=\"BRA\" afferent=\"ia\" to=\"BRA\" gain=\"0.004\" delay=\"0.025\" threshold=\"60\"/>\n"
                                   "</reflexes>\n");
  const char* common = "run limbs/planar_arm.xml --hold --cocontraction 0.05 --fusimotor limbs/planar_arm_fusimotor.csv "
                       "--perturb limbs/planar_arm_perturb.csv --init r_elbow_flex=90 --duration 0.7";
  snprintf(args, sizeof args, "%s --reflex %s --out %s/file", common, edited, scratch_dir);
  assert_int_equal(run_sinew(args), 0);
  snprintf(args, sizeof args, "%s --reflex limbs/planar_arm_reflex.xml --set-param reflex.BIClong.ia.BIClong.gain=0.006 --out %s/key",
           common, scratch_dir);
  assert_int_equal(run_sinew(args), 0);
  snprintf(p, sizeof p, "%s/file/muscles.csv", scratch_dir);
  size_t na, nb;
  char* x = slurp(p, &na);
  snprintf(p, sizeof p, "%s/key/muscles.csv", scratch_dir);
  char* y = slurp(p, &nb);
  assert_true(x && y && na == nb && !memcmp(x, y, na));
  free(x);
  free(y);
  snprintf(args, sizeof args, "%s --set-param reflex.BIClong.ia.BIClong.gain=0.006 --out %s/none", common, scratch_dir);
  assert_int_equal(run_sinew(args), 2);
  assert_stderr_has("reflex.BIClong.ia.BIClong.gain");
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(empty_file_is_no_loops), cmocka_unit_test(nested_reflex_is_an_error),
                                     cmocka_unit_test(delay_lines_hold_only_the_sources_read),
                                     cmocka_unit_test(delay_lines_are_bounded),
                                     cmocka_unit_test(reflex_overrides_and_lists),
                                     cmocka_unit_test(reflex_override_through_the_command)};
  return cmocka_run_group_tests(tests, setup, teardown);
}
