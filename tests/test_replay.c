// test_replay.c - sinew replay on the cat walk example, sinew spindle, and the afferent and
// energy columns of sinew run.
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "test_support.h"

static int setup(void** state) {
  (void)state;
  return scratch_dir_make("replay");
}

static int teardown(void** state) {
  (void)state;
  return scratch_dir_remove();
}





static void cat_walk(void** state) {
  (void)state;
  char args[1024], p[256];
  snprintf(p, sizeof p, "%s/gamma.csv", scratch_dir);
  write_text(p, "t,sol.gamma_static,mg.gamma_static\n0,70,70\n2,70,70\n");
  snprintf(args, sizeof args,
           "replay limbs/cat_hindlimb.xml --kinematics limbs/cat_walk_kinematics.csv --excitation limbs/cat_walk_excitation.csv "
           "--fusimotor %s/gamma.csv --out %s/walk", scratch_dir, scratch_dir);
  assert_int_equal(run_sinew(args), 0);
  assert_stderr_has("sol: fascicle vs rigid tendon");
  csv_table m, a;
  diag err;
  snprintf(p, sizeof p, "%s/walk/muscles.csv", scratch_dir);
  assert_int_equal(csv_load(p, &m, &err), 0);
  snprintf(p, sizeof p, "%s/walk/afferents.csv", scratch_dir);
  assert_int_equal(csv_load(p, &a, &err), 0);
  assert_int_equal(m.nrow, 2001);
  assert_int_equal(a.nrow, 2001);
  int ia = csv_col(&a, "sol.ia");
  assert_true(ia > 0 && csv_col(&a, "sol.ii") == ia + 1 && csv_col(&a, "sol.ib") == ia + 2);
  assert_int_equal(a.ncol, 1 + 3 * 31);
  // l0t and cos(pennation) of sol and mg (limbs/cat_hindlimb.xml)
  static const char* const names[] = {"sol", "mg"};
  static const double l0t[] = {0.06271, 0.09888}, cosa[] = {0.99254615, 0.93358043};
  for (int k = 0; k < 2; k++) {
    char c1[32], c2[32], c3[32], c4[32];
    snprintf(c1, sizeof c1, "%s.lmt", names[k]);
    snprintf(c2, sizeof c2, "%s.lce", names[k]);
    snprintf(c3, sizeof c3, "%s.ia", names[k]);
    snprintf(c4, sizeof c4, "%s.energy", names[k]);
    int cl = csv_col(&m, c1), cf = csv_col(&m, c2), ci = csv_col(&a, c3), ce = csv_col(&m, c4);
    assert_true(cl > 0 && cf > 0 && ci > 0 && ce > 0);
    double worst = 0, min_ia = 1e9, prev_e = -1;
    for (int r = 0; r < m.nrow; r++) {
      double t = csv_at(&m, r, 0);
      double rigid = (csv_at(&m, r, cl) - l0t[k]) / cosa[k];
      worst = fmax(worst, fabs(csv_at(&m, r, cf) - rigid));
      double ph = fmod(t, 1.0);
      if (ph <= 0.6) min_ia = fmin(min_ia, csv_at(&a, r, ci));
      assert_true(csv_at(&m, r, ce) >= prev_e);  // energy never decreases
      prev_e = csv_at(&m, r, ce);
    }
    printf("# walk replay, %s: fascicle vs rigid tendon max %.2f mm; Ia in stance >= %.1f pps (gamma_static 70); energy %.3f J\n",
           names[k], 1e3 * worst, min_ia, prev_e);
    assert_true(worst > 1e-3);  // the tendon's compliance shows: more than 1 mm
    assert_true(min_ia > 0.0);  // Ia positive throughout stance
    assert_true(prev_e > 0.0);
  }
  csv_free(&m);
  csv_free(&a);
  snprintf(p, sizeof p, "%s/walk/fascicles.png", scratch_dir);
  FILE* fp = fopen(p, "rb");
  assert_non_null(fp);
  unsigned char sig[8];
  assert_int_equal(fread(sig, 1, 8, fp), 8);
  fclose(fp);
  assert_memory_equal(sig, "\x89PNG\r\n\x1a\n", 8);
}

static void replay_bad_input(void** state) {
  (void)state;
  char args[1024], p[256];
  static const struct { const char* text; const char* msg; } cases[] = {
      {"t,hip_flexion,knee_extension\n0,-60,-80\n1,-60,-80\n", "missing column 'ankle_extension'"},
      {"t,hip_flexion,knee_extension,ankle_extension,toe\n0,-60,-80,-70,0\n1,-60,-80,-70,0\n", "column 'toe'"},
      {"t,hip_flexion,knee_extension,ankle_extension\n0,-60,-80,-70\n0.5,-60,-80,-70\n0.4,-60,-80,-70\n", "kin.csv:4: column 't'"},
      {"t,hip_flexion,knee_extension,ankle_extension\n0,-60,-80,-70\n1,-60,-80,10\n", "kin.csv:3: column 'ankle_extension': 10 is outside"},
  };
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
    snprintf(p, sizeof p, "%s/kin.csv", scratch_dir);
    write_text(p, cases[k].text);
    snprintf(args, sizeof args, "replay limbs/cat_hindlimb.xml --kinematics %s --out %s/bad", p, scratch_dir);
    assert_int_equal(run_sinew(args), 2);
    assert_stderr_has(cases[k].msg);
    snprintf(p, sizeof p, "%s/bad/muscles.csv", scratch_dir);
    assert_false(file_exists(p));
    snprintf(p, sizeof p, "%s/bad/afferents.csv", scratch_dir);
    assert_false(file_exists(p));
  }
}

static void spindle_command(void** state) {
  (void)state;
  char args[1024], p[256];
  // gamma_static steps on at t = 0 from passive equilibrium; 0.95 -> 1.08 L0 at 0.66 L0/s
  snprintf(p, sizeof p, "%s/drive.csv", scratch_dir);
  write_text(p, "t,l,gamma_static\n0,0.95,0\n0.000001,0.95,70\n1,0.95,70\n1.196969697,1.08,70\n2.2,1.08,70\n");
  snprintf(args, sizeof args, "spindle --drive %s --out %s/sp.csv", p, scratch_dir);
  assert_int_equal(run_sinew(args), 0);
  csv_table t;
  diag err;
  snprintf(p, sizeof p, "%s/sp.csv", scratch_dir);
  assert_int_equal(csv_load(p, &t, &err), 0);
  static const char* const cols[] = {"t", "l", "v", "a", "ia", "ii"};
  for (int k = 0; k < 6; k++) assert_string_equal(t.name[k], cols[k]);
  assert_true(csv_col(&t, "bag1.tension") > 0 && csv_col(&t, "chain.ap_sec") > 0);
  assert_int_equal(t.nrow, 2201);
  double end = csv_at(&t, 1197, 4), after = csv_at(&t, 1697, 4);
  printf("# sinew spindle, gamma_static 70, 0.66 L0/s: Ia at the ramp end %.1f (ref 168.3), 0.5 s after %.1f (112.15)\n", end, after);
  assert_true(fabs(end - 168.3) <= 0.02 * 168.3);
  assert_true(fabs(after - 112.15) <= 2.25);
  assert_near(csv_at(&t, 0, 4), 0.0, 1e-9);  // passive equilibrium at 0.95 L0: Ia 0
  csv_free(&t);
  // bad input: a missing l column, and t not increasing
  write_text(p, "t,x\n0,1\n1,1\n");
  snprintf(args, sizeof args, "spindle --drive %s --out %s/sp2.csv", p, scratch_dir);
  assert_int_equal(run_sinew(args), 2);
  snprintf(p, sizeof p, "%s/sp2.csv", scratch_dir);
  assert_false(file_exists(p));
}

static void run_writes_afferents(void** state) {
  (void)state;
  char args[1024], p[256];
  snprintf(args, sizeof args, "run limbs/planar_arm.xml --duration 0.5 --out-dt 0.01 --excitation limbs/planar_arm_excitation.csv --out %s/run", scratch_dir);
  assert_int_equal(run_sinew(args), 0);
  csv_table t, m;
  diag err;
  snprintf(p, sizeof p, "%s/run/afferents.csv", scratch_dir);
  assert_int_equal(csv_load(p, &t, &err), 0);
  assert_int_equal(t.nrow, 51);
  assert_int_equal(t.ncol, 1 + 3 * 6);
  assert_string_equal(t.name[1], "TRIlong.ia");
  assert_string_equal(t.name[3], "TRIlong.ib");
  // Ib rises with BIClong's force as it is excited (0.1 s -> 0.4 s)
  int cb = csv_col(&t, "BIClong.ib");
  snprintf(p, sizeof p, "%s/run/muscles.csv", scratch_dir);
  assert_int_equal(csv_load(p, &m, &err), 0);
  int cf = csv_col(&m, "BIClong.force"), cp = csv_col(&m, "BIClong.power"), ce = csv_col(&m, "BIClong.energy");
  assert_true(cf > 0 && cp > 0 && ce > 0);
  assert_true(csv_at(&m, 30, cf) > csv_at(&m, 5, cf) && csv_at(&t, 30, cb) > csv_at(&t, 5, cb));
  for (int r = 1; r < m.nrow; r++) {
    assert_true(csv_at(&m, r, cp) >= 0.0);
    assert_true(csv_at(&m, r, ce) >= csv_at(&m, r - 1, ce));
  }
  csv_free(&t);
  csv_free(&m);
}

// replay films the prescribed motion: floor(span fps) + 1 frames, the muscles' files unchanged
// by filming (the same bytes as without frames)
static void replay_frames(void** state) {
  (void)state;
  char args[1024], p[256];
  snprintf(p, sizeof p, "%s/short.csv", scratch_dir);
  write_text(p, "t,hip_flexion,knee_extension,ankle_extension\n0,-30.46,-52.56,-58.16\n0.2,-25,-50,-55\n");
  for (int k = 0; k < 2; k++) {
    snprintf(args, sizeof args, "replay limbs/cat_hindlimb.xml --kinematics %s/short.csv --out %s/film%d %s", scratch_dir,
             scratch_dir, k, k ? "--frames --fps 20 --size 160x120" : "");
    assert_int_equal(run_sinew(args), 0);
  }
  // 0.2 s at 20 fps: frames at t = 0, 0.05, ..., 0.2
  for (int f = 0; f <= 4; f++) {
    snprintf(p, sizeof p, "%s/film1/frames/%06d.png", scratch_dir, f);
    assert_true(file_exists(p));
  }
  snprintf(p, sizeof p, "%s/film1/frames/000005.png", scratch_dir);
  assert_false(file_exists(p));
  char a[256], b[256];
  snprintf(a, sizeof a, "%s/film0/muscles.csv", scratch_dir);
  snprintf(b, sizeof b, "%s/film1/muscles.csv", scratch_dir);
  size_t na, nb;
  char *x = slurp(a, &na), *y = slurp(b, &nb);
  assert_non_null(x);
  assert_non_null(y);
  assert_true(na == nb && memcmp(x, y, na) == 0);
  free(x);
  free(y);
}

// issue 19: a run's kinematics.csv (radians, <joint>.q) replays directly: the replay's paths
// are the run's at every row; a table mixing the two layouts is refused
static void replay_of_a_run(void** state) {
  (void)state;
  char args[1024], p[256];
  snprintf(args, sizeof args, "run limbs/planar_arm.xml --excitation limbs/planar_arm_excitation.csv --duration 0.3 --out %s/r",
           scratch_dir);
  assert_int_equal(run_sinew(args), 0);
  snprintf(args, sizeof args, "replay limbs/planar_arm.xml --kinematics %s/r/kinematics.csv --out %s/rr", scratch_dir,
           scratch_dir);
  assert_int_equal(run_sinew(args), 0);
  csv_table a, b;
  diag err;
  snprintf(p, sizeof p, "%s/r/muscles.csv", scratch_dir);
  assert_int_equal(csv_load(p, &a, &err), 0);
  snprintf(p, sizeof p, "%s/rr/muscles.csv", scratch_dir);
  assert_int_equal(csv_load(p, &b, &err), 0);
  assert_int_equal(a.nrow, b.nrow);
  int compared = 0;
  for (int c = 0; c < a.ncol; c++) {
    size_t len = strlen(a.name[c]);
    if (len < 4 || strcmp(a.name[c] + len - 4, ".lmt")) continue;
    int cb = csv_col(&b, a.name[c]);
    assert_true(cb >= 0);
    for (int r = 0; r < a.nrow; r++) assert_near(csv_at(&b, r, cb), csv_at(&a, r, c), 1e-12);
    compared++;
  }
  assert_int_equal(compared, 6);
  csv_free(&a);
  csv_free(&b);
  snprintf(p, sizeof p, "%s/mixed.csv", scratch_dir);
  write_text(p, "t,r_shoulder_elev.q,r_elbow_flex\n0,0,90\n1,0,91\n");
  snprintf(args, sizeof args, "replay limbs/planar_arm.xml --kinematics %s/mixed.csv --out %s/mx", scratch_dir, scratch_dir);
  assert_int_equal(run_sinew(args), 2);
  assert_stderr_has("mixes <joint> columns (degrees) and <joint>.q columns (radians)");
  // a <name>.q column whose name is longer than any joint's (fuzz_limb_inputs: it overran the
  // name's buffer) is an unknown column
  char head[256] = "t,";
  for (int k = 0; k < 64; k++) strcat(head, "x");
  strcat(head, ".q,r_elbow_flex.q\n0,0,1\n1,0,1\n");
  snprintf(p, sizeof p, "%s/longq.csv", scratch_dir);
  write_text(p, head);
  snprintf(args, sizeof args, "replay limbs/planar_arm.xml --kinematics %s/longq.csv --out %s/lq", scratch_dir, scratch_dir);
  assert_int_equal(run_sinew(args), 2);
  assert_stderr_has("has no joint of that name");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(replay_of_a_run),
      cmocka_unit_test(replay_frames),
      cmocka_unit_test(cat_walk),
      cmocka_unit_test(replay_bad_input),
      cmocka_unit_test(spindle_command),
      cmocka_unit_test(run_writes_afferents),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
