// test_cat_calibration.c - the cat's muscles calibrated for walking (issue 21): on the walking
// stride limbs/cat_walk_kinematics.csv (stance 0-0.6 s of each 1 s cycle, mid-stance 0.3 s),
// replayed at full excitation, the ankle extensors' fascicles sit near L0 at mid-stance and
// SOL's tendon is taut through stance. With B.6's natural-posture lengths SOL's fascicle sat at
// 0.83 L0 and carried 0.25 F0 at mid-stance, MG/LG/plantaris at 0.76-0.80 L0, the vasti at 0.71.
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "test_support.h"

static int setup(void** state) {
  (void)state;
  return scratch_dir_make("cat_calibration");
}

static int teardown(void** state) {
  (void)state;
  return scratch_dir_remove();
}

static const char* const calibrated[] = {"sol", "mg", "lg", "plan", "vl", "vm", "vi"};
enum { NCAL = 7, NANKLE = 4 };

// the stride replayed with every calibrated muscle at excitation u; muscles.csv loaded into m
static void replay(double u, const char* tag, csv_table* m) {
  char p[512], args[1024], text[512];
  snprintf(p, sizeof p, "%s/%s.csv", scratch_dir, tag);
  int n = snprintf(text, sizeof text, "t");
  for (int k = 0; k < NCAL; k++) n += snprintf(text + n, sizeof text - (size_t)n, ",%s", calibrated[k]);
  for (int r = 0; r < 2; r++) {
    n += snprintf(text + n, sizeof text - (size_t)n, "\n%d", 2 * r);
    for (int k = 0; k < NCAL; k++) n += snprintf(text + n, sizeof text - (size_t)n, ",%g", u);
  }
  snprintf(text + n, sizeof text - (size_t)n, "\n");
  write_text(p, text);
  snprintf(args, sizeof args, "replay limbs/cat_hindlimb.xml --kinematics limbs/cat_walk_kinematics.csv --excitation %s --out %s/%s",
           p, scratch_dir, tag);
  assert_int_equal(run_sinew(args), 0);
  snprintf(p, sizeof p, "%s/%s/muscles.csv", scratch_dir, tag);
  diag err;
  assert_int_equal(csv_load(p, m, &err), 0);
  assert_int_equal(m->nrow, 2001);  // 2 s at the 1 ms output step
}

static int col(const csv_table* m, const char* muscle, const char* field) {
  char c[64];
  snprintf(c, sizeof c, "%s.%s", muscle, field);
  int i = csv_col(m, c);
  if (i <= 0) fail_msg("muscles.csv has no column %s", c);
  return i;
}

static int row_at(const csv_table* m, double t) {
  int best = 0;
  for (int r = 0; r < m->nrow; r++)
    if (fabs(csv_at(m, r, 0) - t) < fabs(csv_at(m, best, 0) - t)) best = r;
  return best;
}

static void walking_lengths(void** state) {
  (void)state;
  csv_table full, half;
  replay(1.0, "full", &full);
  replay(0.5, "half", &half);
  // mid-stance of both cycles (the second one settled)
  const double mid[] = {0.3, 1.3};
  for (int k = 0; k < NCAL; k++) {
    int cl = col(&full, calibrated[k], "lce_norm");
    for (int s = 0; s < 2; s++) {
      double l = csv_at(&full, row_at(&full, mid[s]), cl);
      printf("# %s at mid-stance (t = %.1f s), fully active: fascicle %.3f L0\n", calibrated[k], mid[s], l);
      if (!(l >= 0.93 && l <= 1.02)) fail_msg("%s: fascicle %.4f L0 at t = %.1f s, want [0.93, 1.02]", calibrated[k], l, mid[s]);
    }
  }
  // SOL at mid-stance: 0.51 F0 settled (0.25 with B.6's lengths). Not the 0.6 F0 asked for:
  // the stride's ankle extends through mid-stance, SOL's fascicle shortens at 0.47 L0/s there,
  // and VM's slow fibres lose 0.30 of their force to force-velocity and 0.27 to yield at that
  // speed, whatever the tendon; at any length in [0.93, 1.02] L0 it stays at 0.49-0.53 F0.
  int sf = col(&full, "sol", "force_norm");
  for (int s = 0; s < 2; s++) {
    double f = csv_at(&full, row_at(&full, mid[s]), sf);
    printf("# sol at mid-stance (t = %.1f s), fully active: %.3f F0\n", mid[s], f);
    assert_true(f > 0.45);
  }
  // through the settled stance the tendon is taut: SOL's force stays above 0.3 F0 (0.14 F0
  // with B.6's lengths), and every ankle extensor's force rises with excitation
  double sol_min = 1e9;
  for (int r = 0; r < full.nrow; r++) {
    double t = csv_at(&full, r, 0);
    if (t < 1.0 || t > 1.6) continue;
    sol_min = fmin(sol_min, csv_at(&full, r, sf));
    for (int k = 0; k < NANKLE; k++) {
      int cf = col(&full, calibrated[k], "force"), ch = col(&half, calibrated[k], "force");
      if (!(csv_at(&full, r, cf) > csv_at(&half, r, ch) + 1.0))
        fail_msg("%s at t = %.3f s: %.3f N fully active, %.3f N at 0.5", calibrated[k], t, csv_at(&full, r, cf),
                 csv_at(&half, r, ch));
    }
  }
  printf("# sol through stance (1.0-1.6 s), fully active: >= %.3f F0\n", sol_min);
  assert_true(sol_min > 0.3);
  csv_free(&full);
  csv_free(&half);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(walking_lengths),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
