// test_sweep.c - sinew sweep: every run equals the same sinew run byte for byte, with
// --jobs 2; sweep.csv has one row per run; a bad row fails alone.
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "sinew/sinew.h"
#include "test_support.h"

static int setup(void** state) {
  (void)state;
  return scratch_dir_make("sweep");
}

static int teardown(void** state) {
  (void)state;
  return scratch_dir_remove();
}

static const char* const cat_muscles =
    "psoas,sart,rf,vl,vm,vi,bfa,bfp,sm,st,grac,gmax,sol,mg,lg,plan,ta,edl,fhl,fdl,adf,adl,gmed,gmin,pb,pec,pl,pt,pyr,qf,tp";

// one excitation table of amplitude a: every muscle at a constant a
static void excitation_file(const char* path, double a) {
  FILE* fp = fopen(path, "w");
  assert_non_null(fp);
  fprintf(fp, "t,%s\n", cat_muscles);
  for (int r = 0; r < 2; r++) {
    fprintf(fp, "%g", 2.0 * r);
    for (int i = 0; i < 31; i++) fprintf(fp, ",%g", a);
    fputc('\n', fp);
  }
  fclose(fp);
}

static int same_file(const char* a, const char* b) {
  size_t na, nb;
  char *sa = slurp(a, &na), *sb = slurp(b, &nb);
  int same = sa && sb && na == nb && !memcmp(sa, sb, na);
  free(sa);
  free(sb);
  return same;
}

static void sweep_equals_single_runs(void** state) {
  (void)state;
  char p[1024], q[1024], args[4096];
  snprintf(p, sizeof p, "%s/sweep.csv", scratch_dir);
  FILE* fp = fopen(p, "w");
  assert_non_null(fp);
  fprintf(fp, "excitation,sol.l0t,init.knee_extension\n");
  const double amp[8] = {0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7};
  for (int k = 0; k < 8; k++) {
    snprintf(q, sizeof q, "%s/exc_%d.csv", scratch_dir, k);
    excitation_file(q, amp[k]);
    fprintf(fp, "%s,%.17g,%d\n", q, 0.06 + 0.001 * k, -80 + 5 * (k % 4));
  }
  fprintf(fp, "%s/exc_0.csv,-1,-80\n", scratch_dir);  // a bad override: that run alone fails
  fclose(fp);
  // rows every 10 ms: the files stay small, the comparison as strict
  snprintf(args, sizeof args, "sweep limbs/cat_hindlimb.xml --params %s/sweep.csv --jobs 2 --out-dt 0.01 --out %s/sw",
           scratch_dir, scratch_dir);
  assert_int_equal(run_sinew(args), 1);  // one run failed
  assert_stderr_has("run 8 failed");
  assert_stderr_has("sol.l0t");
  static const char* const files[] = {"kinematics.csv", "muscles.csv", "afferents.csv", "kinematics.sto", "muscles.sto"};
  for (int k = 0; k < 8; k++) {
    snprintf(args, sizeof args,
             "run limbs/cat_hindlimb.xml --excitation %s/exc_%d.csv --set-param sol.l0t=%.17g --init knee_extension=%d "
             "--out-dt 0.01 --out %s/single_%d",
             scratch_dir, k, 0.06 + 0.001 * k, -80 + 5 * (k % 4), scratch_dir, k);
    assert_int_equal(run_sinew(args), 0);
    for (int f = 0; f < 5; f++) {
      snprintf(p, sizeof p, "%s/sw/run_%04d/%s", scratch_dir, k, files[f]);
      snprintf(q, sizeof q, "%s/single_%d/%s", scratch_dir, k, files[f]);
      if (!same_file(p, q)) fail_msg("%s differs from %s", p, q);
    }
  }
  snprintf(p, sizeof p, "%s/sw/run_0008/kinematics.csv", scratch_dir);
  assert_false(file_exists(p));
  // the summary
  snprintf(p, sizeof p, "%s/sw/sweep.csv", scratch_dir);
  char* s = slurp(p, NULL);
  assert_non_null(s);
  assert_non_null(strstr(s, "run,excitation,sol.l0t,init.knee_extension,status,hip_flexion.q_final,"));
  assert_non_null(strstr(s, ",sol.force_peak"));
  int lines = 0;
  for (char* c = s; *c; c++) lines += *c == '\n';
  assert_int_equal(lines, 10);
  char* last = strstr(s, "\n8,");
  assert_non_null(last);
  assert_non_null(strstr(last, ",-1,-80,2,nan"));
  free(s);
  // the final angles it lists are the runs' last rows
  csv_table k0;
  diag err;
  snprintf(q, sizeof q, "%s/single_0/kinematics.csv", scratch_dir);
  assert_int_equal(csv_load(q, &k0, &err), 0);
  double knee = csv_at(&k0, k0.nrow - 1, csv_col(&k0, "knee_extension.q"));
  char want[64];
  csv_format_double(want, sizeof want, knee);
  csv_free(&k0);
  s = slurp(p, NULL);
  char* row0 = strstr(s, "\n0,");
  assert_non_null(row0);
  assert_non_null(strstr(row0, want));
  print_message("# 9 rows, 8 cat runs of 2 s byte-identical to single sinew run calls; run 8 (sol.l0t = -1) failed alone; "
                "run 0 final knee %.6f rad\n", knee);
  free(s);
}

// an override gives the bytes of an edited copy of the limb file; bad keys and values name the key
static void override_equals_edited_file(void** state) {
  (void)state;
  char* xml = slurp(SINEW_ROOT "/limbs/planar_arm.xml", NULL);
  assert_non_null(xml);
  char* at = strstr(xml, "<muscle name=\"BIClong\"");
  assert_non_null(at);
  char* l0t = strstr(at, " l0t=\"");
  assert_non_null(l0t);
  char* end = strchr(l0t + 6, '"');
  char path[1024];
  snprintf(path, sizeof path, "%s/edited.xml", scratch_dir);
  FILE* fp = fopen(path, "w");
  assert_non_null(fp);
  // the copy lives in the scratch folder: its fibre table by absolute path
  char* ft = strstr(xml, "fiber_types=\"../muscles/fiber_types.xml\"");
  assert_non_null(ft);
  fwrite(xml, 1, (size_t)(ft - xml), fp);
  fprintf(fp, "fiber_types=\"%s/muscles/fiber_types.xml\"", SINEW_ROOT);
  const char* after_ft = ft + strlen("fiber_types=\"../muscles/fiber_types.xml\"");
  fwrite(after_ft, 1, (size_t)(l0t - after_ft), fp);
  fputs(" l0t=\"0.21\"", fp);
  fputs(end + 1, fp);
  fclose(fp);
  free(xml);
  char args[2048];
  snprintf(args, sizeof args, "run limbs/planar_arm.xml --duration 0.5 --set-param BIClong.l0t=0.21 --out %s/ov", scratch_dir);
  assert_int_equal(run_sinew(args), 0);
  snprintf(args, sizeof args, "run %s --duration 0.5 --out %s/ed", path, scratch_dir);
  assert_int_equal(run_sinew(args), 0);
  static const char* const files[] = {"kinematics.csv", "muscles.csv", "afferents.csv", "kinematics.sto", "muscles.sto"};
  for (int f = 0; f < 5; f++) {
    char a[1024], b[1024];
    snprintf(a, sizeof a, "%s/ov/%s", scratch_dir, files[f]);
    snprintf(b, sizeof b, "%s/ed/%s", scratch_dir, files[f]);
    if (!same_file(a, b)) fail_msg("%s differs from %s", a, b);
  }
  const char* bad[][2] = {{"BIClong.l0t=-1", "(set by the override 'BIClong.l0t')"},
                          {"BIClong.nosuch=1", "override 'BIClong.nosuch'"},
                          {"nosuch.l0=1", "override 'nosuch.l0': the limb has no muscle, joint or body 'nosuch'"},
                          {"BIClong.fibers.medium.fraction=0.5", "override 'BIClong.fibers.medium.fraction'"},
                          {"r_elbow_flex.damping=-3", "(set by the override 'r_elbow_flex.damping')"},
                          {"BIClong.l0t=nan", "not a finite number"}};
  for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
    snprintf(args, sizeof args, "run limbs/planar_arm.xml --duration 0.1 --set-param %s --out %s/bad", bad[k][0], scratch_dir);
    assert_int_equal(run_sinew(args), 2);
    assert_stderr_has(bad[k][1]);
  }
}

// a malformed cell is bad input naming its line and column, not a crash (the table's cells
// past the bad one were once freed unset)
static void bad_cells_are_bad_input(void** state) {
  (void)state;
  char p[1024], args[2048];
  snprintf(p, sizeof p, "%s/bad.csv", scratch_dir);
  write_text(p, "BIClong.mass,BRA.mass,TRIlong.mass,TRIlat.mass\n0.2,0.2,0.2,0.2\nabc,1,2,3\n");
  snprintf(args, sizeof args, "sweep limbs/planar_arm.xml --params %s --duration 0.01 --out %s/bad", p, scratch_dir);
  assert_int_equal(run_sinew(args), 2);
  assert_stderr_has("bad.csv:3: column 'BIClong.mass': 'abc' is not a finite number");
  write_text(p, "BIClong.mass,BRA.mass\n0.2\n");
  assert_int_equal(run_sinew(args), 2);
  assert_stderr_has("bad.csv:2: 1 fields, the header has 2");
}

static const char* const run_files[] = {"kinematics.csv", "muscles.csv", "afferents.csv", "kinematics.sto", "muscles.sto"};

static void assert_same_run(const char* a_dir, const char* b_dir) {
  for (int f = 0; f < 5; f++) {
    char a[1024], b[1024];
    snprintf(a, sizeof a, "%s/%s", a_dir, run_files[f]);
    snprintf(b, sizeof b, "%s/%s", b_dir, run_files[f]);
    if (!same_file(a, b)) fail_msg("%s differs from %s", a, b);
  }
}

// issue 18.5: with --init on the command line, a row's <joint>.init was dropped (the
// shoulder at 0 instead of 30 deg); the row's value wins, as for the other columns
static void row_init_override_wins_over_init(void** state) {
  (void)state;
  char p[1024], args[4096], a[1024], b[1024];
  snprintf(p, sizeof p, "%s/init.csv", scratch_dir);
  write_text(p, "r_shoulder_elev.init,BIClong.l0t\n30,0.27\n-10,0.26\n");
  snprintf(args, sizeof args,
           "sweep limbs/planar_arm.xml --params %s --init r_elbow_flex=20 --init r_shoulder_elev=5 --duration 0.2 --out %s/si",
           p, scratch_dir);
  assert_int_equal(run_sinew(args), 0);
  static const char* const shoulder[] = {"30", "-10"}, *const l0t[] = {"0.27", "0.26"};
  for (int r = 0; r < 2; r++) {
    snprintf(args, sizeof args,
             "run limbs/planar_arm.xml --set-param r_shoulder_elev.init=%s --set-param BIClong.l0t=%s --init r_elbow_flex=20 "
             "--duration 0.2 --out %s/ri_%d",
             shoulder[r], l0t[r], scratch_dir, r);
    assert_int_equal(run_sinew(args), 0);
    snprintf(a, sizeof a, "%s/si/run_%04d", scratch_dir, r);
    snprintf(b, sizeof b, "%s/ri_%d", scratch_dir, r);
    assert_same_run(a, b);
  }
  // init.<joint> over both
  write_text(p, "r_shoulder_elev.init,init.r_shoulder_elev\n30,45\n");
  snprintf(args, sizeof args, "sweep limbs/planar_arm.xml --params %s --init r_elbow_flex=20 --duration 0.2 --out %s/sj", p,
           scratch_dir);
  assert_int_equal(run_sinew(args), 0);
  snprintf(args, sizeof args,
           "run limbs/planar_arm.xml --set-param r_shoulder_elev.init=30 --init r_shoulder_elev=45 --init r_elbow_flex=20 "
           "--duration 0.2 --out %s/rj",
           scratch_dir);
  assert_int_equal(run_sinew(args), 0);
  snprintf(a, sizeof a, "%s/sj/run_0000", scratch_dir);
  snprintf(b, sizeof b, "%s/rj", scratch_dir);
  assert_same_run(a, b);
}

// issue 18, low: a blank row of a one-column table was dropped; it is a run with the
// command line's file
static void blank_row_runs_the_command_line(void** state) {
  (void)state;
  char p[1024], args[4096], a[1024], b[1024];
  snprintf(p, sizeof p, "%s/blank.csv", scratch_dir);
  snprintf(args, sizeof args, "excitation\n%s/limbs/planar_arm_tonic.csv\n\n# a comment is not a row\n", SINEW_ROOT);
  write_text(p, args);
  snprintf(args, sizeof args,
           "sweep limbs/planar_arm.xml --params %s --excitation limbs/planar_arm_excitation.csv --duration 0.2 --out %s/sb", p,
           scratch_dir);
  assert_int_equal(run_sinew(args), 0);
  assert_stderr_has("2 runs, 2 done, 0 failed");
  snprintf(args, sizeof args, "run limbs/planar_arm.xml --excitation limbs/planar_arm_excitation.csv --duration 0.2 --out %s/rb",
           scratch_dir);
  assert_int_equal(run_sinew(args), 0);
  snprintf(a, sizeof a, "%s/sb/run_0001", scratch_dir);
  snprintf(b, sizeof b, "%s/rb", scratch_dir);
  assert_same_run(a, b);
}

// issue 19: a file named in SWEEP.csv is found beside the table, wherever the sweep runs from
static void table_files_resolve_beside_the_table(void** state) {
  (void)state;
  char p[1024], args[4096], a[1024], b[1024];
  snprintf(p, sizeof p, "%s/sub", scratch_dir);
  assert_int_equal(mkdir(p, 0755), 0);
  snprintf(p, sizeof p, "%s/sub/exc.csv", scratch_dir);
  write_text(p, "t,BIClong,BRA\n0,0.1,0.2\n0.2,0.4,0.1\n");
  snprintf(p, sizeof p, "%s/sub/rel.csv", scratch_dir);
  write_text(p, "excitation\nexc.csv\n");
  snprintf(args, sizeof args, "sweep limbs/planar_arm.xml --params %s --duration 0.2 --out %s/rel", p, scratch_dir);
  assert_int_equal(run_sinew(args), 0);
  snprintf(args, sizeof args, "run limbs/planar_arm.xml --excitation %s/sub/exc.csv --duration 0.2 --out %s/relrun",
           scratch_dir, scratch_dir);
  assert_int_equal(run_sinew(args), 0);
  snprintf(a, sizeof a, "%s/rel/run_0000", scratch_dir);
  snprintf(b, sizeof b, "%s/relrun", scratch_dir);
  assert_same_run(a, b);
  // sweep.csv keeps the name as the table wrote it
  snprintf(p, sizeof p, "%s/rel/sweep.csv", scratch_dir);
  char* text = slurp(p, NULL);
  assert_non_null(text);
  assert_non_null(strstr(text, "\n0,exc.csv,0,"));
  free(text);
}

// issue 22: the summary's metrics are computed while each run steps, and equal what the
// run's own files say (every step written); an unknown metric is bad input, nothing written
static void summary_metrics_equal_the_files(void** state) {
  (void)state;
  char p[1024], args[4096];
  snprintf(p, sizeof p, "%s/summ.csv", scratch_dir);
  write_text(p, "BIClong.mass\n0.24\n0.26\n");
  snprintf(args, sizeof args,
           "sweep limbs/planar_arm.xml --params %s --excitation limbs/planar_arm_excitation.csv --duration 0.4 "
           "--summary force_mean,q_final,excursion,ia_mean,ib_mean,force_peak --out %s/summ",
           p, scratch_dir);
  assert_int_equal(run_sinew(args), 0);
  csv_table sw, k, mu, af;
  diag err;
  snprintf(p, sizeof p, "%s/summ/sweep.csv", scratch_dir);
  assert_int_equal(csv_load(p, &sw, &err), 0);
  assert_int_equal(sw.nrow, 2);
  assert_true(csv_col(&sw, "BIClong.force_mean") < csv_col(&sw, "r_elbow_flex.q_final"));  // in the order named
  int compared = 0;
  for (int r = 0; r < 2; r++) {
    snprintf(p, sizeof p, "%s/summ/run_%04d/kinematics.csv", scratch_dir, r);
    assert_int_equal(csv_load(p, &k, &err), 0);
    snprintf(p, sizeof p, "%s/summ/run_%04d/muscles.csv", scratch_dir, r);
    assert_int_equal(csv_load(p, &mu, &err), 0);
    snprintf(p, sizeof p, "%s/summ/run_%04d/afferents.csv", scratch_dir, r);
    assert_int_equal(csv_load(p, &af, &err), 0);
    const char* joints[2] = {"r_shoulder_elev", "r_elbow_flex"};
    for (int j = 0; j < 2; j++) {
      char col[96];
      snprintf(col, sizeof col, "%s.q", joints[j]);
      int c = csv_col(&k, col);
      double lo = INFINITY, hi = -INFINITY;
      for (int row = 0; row < k.nrow; row++) lo = fmin(lo, csv_at(&k, row, c)), hi = fmax(hi, csv_at(&k, row, c));
      snprintf(col, sizeof col, "%s.q_final", joints[j]);
      assert_near(csv_at(&sw, r, csv_col(&sw, col)), csv_at(&k, k.nrow - 1, c), 0.0);
      snprintf(col, sizeof col, "%s.excursion", joints[j]);
      assert_near(csv_at(&sw, r, csv_col(&sw, col)), hi - lo, 0.0);
      compared += 2;
    }
    const char* muscles[3] = {"BIClong", "BRA", "TRIlong"};
    for (int i = 0; i < 3; i++) {
      char col[96];
      snprintf(col, sizeof col, "%s.force", muscles[i]);
      int cf = csv_col(&mu, col);
      snprintf(col, sizeof col, "%s.ia", muscles[i]);
      int ca = csv_col(&af, col);
      snprintf(col, sizeof col, "%s.ib", muscles[i]);
      int cb = csv_col(&af, col);
      double fs = 0, fp = -INFINITY, as = 0, bs = 0;
      for (int row = 0; row < mu.nrow; row++) {
        fs += csv_at(&mu, row, cf);
        fp = fmax(fp, csv_at(&mu, row, cf));
        as += csv_at(&af, row, ca);
        bs += csv_at(&af, row, cb);
      }
      snprintf(col, sizeof col, "%s.force_mean", muscles[i]);
      assert_near(csv_at(&sw, r, csv_col(&sw, col)), fs / mu.nrow, 1e-12 * fabs(fs / mu.nrow));
      snprintf(col, sizeof col, "%s.force_peak", muscles[i]);
      assert_near(csv_at(&sw, r, csv_col(&sw, col)), fp, 0.0);
      snprintf(col, sizeof col, "%s.ia_mean", muscles[i]);
      assert_near(csv_at(&sw, r, csv_col(&sw, col)), as / af.nrow, 1e-12 * fabs(as / af.nrow) + 1e-300);
      snprintf(col, sizeof col, "%s.ib_mean", muscles[i]);
      assert_near(csv_at(&sw, r, csv_col(&sw, col)), bs / af.nrow, 1e-12 * fabs(bs / af.nrow) + 1e-300);
      compared += 4;
    }
    csv_free(&k), csv_free(&mu), csv_free(&af);
  }
  csv_free(&sw);
  assert_int_equal(compared, 2 * (4 + 12));
  snprintf(p, sizeof p, "%s/summ.csv", scratch_dir);
  snprintf(args, sizeof args, "sweep limbs/planar_arm.xml --params %s --summary q_final,nope --out %s/summ_bad", p,
           scratch_dir);
  assert_int_equal(run_sinew(args), 2);
  assert_stderr_has("unknown metric 'nope'");
  snprintf(p, sizeof p, "%s/summ_bad", scratch_dir);
  assert_false(file_exists(p));
}

// issue 18.13: two sweeps into one folder both ran, and sweep.csv described the other's
// runs; a sweep holds the folder, and a second one is bad input naming it
static void one_sweep_per_folder(void** state) {
  (void)state;
  char dir[512], p[1024], args[4096];
  snprintf(dir, sizeof dir, "%s/busy", scratch_dir);
  assert_int_equal(mkdir(dir, 0755), 0);
  int fd = open(dir, O_RDONLY | O_DIRECTORY);
  assert_true(fd >= 0);
  assert_int_equal(flock(fd, LOCK_EX | LOCK_NB), 0);  // as a running sweep holds it
  snprintf(p, sizeof p, "%s/one.csv", scratch_dir);
  write_text(p, "BIClong.mass\n0.25\n");
  snprintf(args, sizeof args, "sweep limbs/planar_arm.xml --params %s --duration 0.05 --out %s", p, dir);
  assert_int_equal(run_sinew(args), 2);
  assert_stderr_has("busy: another sweep is writing into this folder");
  snprintf(p, sizeof p, "%s/sweep.csv", dir);
  assert_false(file_exists(p));
  snprintf(p, sizeof p, "%s/run_0000", dir);
  assert_false(file_exists(p));
  close(fd);  // the first sweep ends: the folder is free again
  snprintf(p, sizeof p, "%s/one.csv", scratch_dir);
  snprintf(args, sizeof args, "sweep limbs/planar_arm.xml --params %s --duration 0.05 --out %s", p, dir);
  assert_int_equal(run_sinew(args), 0);
}

// issue 18, low: n_params = -3 corrupted the heap; the options are checked
static void sweep_options_are_checked(void** state) {
  (void)state;
  char p[1024], dir[1024];
  snprintf(p, sizeof p, "%s/opt.csv", scratch_dir);
  write_text(p, "BIClong.mass\n0.25\n");
  snprintf(dir, sizeof dir, "%s/opt", scratch_dir);
  sinew_sweep_options o = {.limb = SINEW_ROOT "/limbs/planar_arm.xml", .params_csv = p, .out_dir = dir, .n_params = -3};
  o.run.duration = 0.01;
  sinew_sweep_result res;
  sinew_error err = {0};
  assert_int_equal(sinew_sweep(&o, &res, &err), 2);
  if (!strstr(err.msg, "n_params -3 is outside [0, 512]")) fail_msg("%s", err.msg);
  assert_int_equal(res.runs, 0);
  o.n_params = 2;
  assert_int_equal(sinew_sweep(&o, &res, &err), 2);
  if (!strstr(err.msg, "2 params but the param_keys are NULL")) fail_msg("%s", err.msg);
  o.n_params = 0;
  o.params_csv = NULL;
  assert_int_equal(sinew_sweep(&o, &res, &err), 2);
  if (!strstr(err.msg, "the params_csv is NULL")) fail_msg("%s", err.msg);
  assert_int_equal(sinew_sweep(NULL, &res, &err), 2);
  if (!strstr(err.msg, "the options are NULL")) fail_msg("%s", err.msg);
  assert_false(file_exists(dir));
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(sweep_equals_single_runs), cmocka_unit_test(bad_cells_are_bad_input),
                                     cmocka_unit_test(override_equals_edited_file),
                                     cmocka_unit_test(row_init_override_wins_over_init),
                                     cmocka_unit_test(blank_row_runs_the_command_line), cmocka_unit_test(one_sweep_per_folder),
                                     cmocka_unit_test(sweep_options_are_checked),
                                     cmocka_unit_test(table_files_resolve_beside_the_table),
                                     cmocka_unit_test(summary_metrics_equal_the_files)};
  return cmocka_run_group_tests(tests, setup, teardown);
}
