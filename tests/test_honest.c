// test_honest.c - a run writes correct results or fails loudly and leaves nothing behind:
// rows of one instant, bounded afferents, bounded steps, finite options, no shell, exclusive
// temporaries, devices left alone, long paths, all-or-nothing commits, signals.
#define _DEFAULT_SOURCE  // wait4: a child's own peak resident size
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <grp.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "limb.h"
#include "stage.h"
#include "test_support.h"

static void sleep_ms(int ms) {
  struct timespec ts = {ms / 1000, (long)(ms % 1000) * 1000000L};
  nanosleep(&ts, NULL);
}

static int setup(void** state) {
  (void)state;
  return scratch_dir_make("honest");
}

static int teardown(void** state) {
  (void)state;
  return scratch_dir_remove();
}

// a ring of four: one call's arguments may hold three (replay's limb, table and folder), and
// C leaves their order of evaluation open (GCC right to left, clang left to right)
static char* scratch(const char* name) {
  static char p[4][4096];
  static int k;
  k = (k + 1) % 4;
  snprintf(p[k], sizeof p[k], "%s/%s", scratch_dir, name);
  return p[k];
}

static void load_csv(const char* path, csv_table* t) {
  diag err;
  if (csv_load(path, t, &err)) fail_msg("%s:%d: %s", err.file, err.line, err.msg);
}

// names of the entries of dir that are not "." or ".."; count returned, joined into list
static int dir_entries(const char* dir, char* list, size_t size) {
  DIR* d = opendir(dir);
  if (!d) return -1;
  int n = 0;
  list[0] = '\0';
  struct dirent* de;
  while ((de = readdir(d))) {
    if (!strcmp(de->d_name, ".") || !strcmp(de->d_name, "..")) continue;
    n++;
    strncat(list, de->d_name, size - strlen(list) - 2);
    strncat(list, " ", size - strlen(list) - 1);
  }
  closedir(d);
  return n;
}

// dir holds exactly the names in want (space-separated, any order) and nothing else
static void assert_dir_holds(const char* dir, const char* want) {
  char list[4096];
  int n = dir_entries(dir, list, sizeof list);
  int nwant = 0;
  char w[1024];
  snprintf(w, sizeof w, "%s", want);
  for (char* tok = strtok(w, " "); tok; tok = strtok(NULL, " ")) {
    nwant++;
    char pat[300];
    snprintf(pat, sizeof pat, "%s ", tok);
    if (!strstr(list, pat)) fail_msg("%s lacks %s (holds: %s)", dir, tok, list);
  }
  if (n != nwant) fail_msg("%s holds %d entries, want %d (%s): %s", dir, n, nwant, want, list);
}

// ---------------------------------------------------------------------------
// 2. every row of muscles.csv is the instant of its own kinematics.csv row

static void rows_are_one_instant(void** state) {
  (void)state;
  char args[1024];
  // flexion into the elbow's upper stop (130 deg), then extension: impacts included
  snprintf(args, sizeof args, "run limbs/planar_arm.xml --duration 1.6 --excitation limbs/planar_arm_excitation.csv --out %s",
           scratch("inst"));
  assert_int_equal(run_sinew(args), 0);
  diag err;
  limb_model* m = limb_load(SINEW_ROOT "/limbs/planar_arm.xml", &err);
  assert_non_null(m);
  csv_table kin, mus;
  load_csv(scratch("inst/kinematics.csv"), &kin);
  load_csv(scratch("inst/muscles.csv"), &mus);
  assert_int_equal(kin.nrow, mus.nrow);
  limb_kin* k = limb_kin_new(m);
  limb_path* p = limb_path_new(m);
  double q[8], qd[8], worst_l = 0, worst_v = 0, worst_v_rel = 0, t_l = 0, t_v = 0;
  int impacts = 0;
  int elbow = limb_joint(m, "r_elbow_flex");
  for (int r = 0; r < kin.nrow; r++) {
    assert_near(csv_at(&kin, r, 0), csv_at(&mus, r, 0), 0.0);
    for (int j = 0; j < m->njoint; j++) {
      char name[96];
      snprintf(name, sizeof name, "%s.q", m->joint_name[j]);
      q[j] = csv_at(&kin, r, csv_col(&kin, name));
      snprintf(name, sizeof name, "%s.qd", m->joint_name[j]);
      qd[j] = csv_at(&kin, r, csv_col(&kin, name));
    }
    // an impact: the elbow stops within a step while at its stop
    double before = csv_at(&kin, r > 0 ? r - 1 : 0, 1 + 2 * elbow + 1);
    if (r > 0 && fabs(before) > 0.5 && fabs(qd[elbow]) < 0.3 * fabs(before) &&
        (fabs(q[elbow] - m->joint_hi[elbow]) < 0.01 || fabs(q[elbow] - m->joint_lo[elbow]) < 0.01))
      impacts++;
    limb_forward(m, q, qd, k);
    limb_path_eval(m, k, p);
    for (int i = 0; i < m->nmuscle; i++) {
      char name[96];
      snprintf(name, sizeof name, "%s.lmt", m->muscle_name[i]);
      double dl = fabs(csv_at(&mus, r, csv_col(&mus, name)) - p->lmt[i]);
      snprintf(name, sizeof name, "%s.vmt", m->muscle_name[i]);
      double dv = fabs(csv_at(&mus, r, csv_col(&mus, name)) - p->vmt[i]);
      if (dl > worst_l) worst_l = dl, t_l = csv_at(&kin, r, 0);
      if (dv > worst_v) worst_v = dv, t_v = csv_at(&kin, r, 0);
      double rel = dv / (fabs(p->vmt[i]) + 1e-3);
      if (rel > worst_v_rel) worst_v_rel = rel;
    }
  }
  print_message("# %d rows, %d elbow-stop impacts: max |lmt - L(q)| %.3g m (t = %g s), max |vmt - dL/dq qd| %.3g m/s (t = %g s)\n",
                kin.nrow, impacts, worst_l, t_l, worst_v, t_v);
  assert_true(impacts >= 1);
  assert_true(worst_l <= 3e-5);    // ODE's joint drift
  assert_true(worst_v <= 1e-4);    // the same, differentiated
  csv_free(&kin);
  csv_free(&mus);
  limb_kin_free(k);
  limb_path_free(p);
  limb_free(m);
}

// ---------------------------------------------------------------------------
// 1. afferents finite and physiological in the shipped runs (spindle from a settled start)

static void assert_afferents_sane(const char* path, const char* what) {
  csv_table t;
  load_csv(path, &t);
  double worst = 0;
  for (int r = 0; r < t.nrow; r++)
    for (int c = 1; c < t.ncol; c++) {
      double v = csv_at(&t, r, c);
      if (!(v >= 0.0 && v <= 1000.0)) fail_msg("%s: %s = %g at t = %g", what, t.name[c], v, csv_at(&t, r, 0));
      if (v > worst) worst = v;
    }
  print_message("# %s: %d rows, every afferent in [0, %.1f] pps\n", what, t.nrow, worst);
  csv_free(&t);
}

// a copy of the planar arm with every muscle's fusimotor drive at gd, gs
static void arm_with_gamma(const char* path, double gd, double gs) {
  char* s = slurp(SINEW_ROOT "/limbs/planar_arm.xml", NULL);
  assert_non_null(s);
  FILE* fp = fopen(path, "w");
  assert_non_null(fp);
  for (char* c = s; *c; c++) {
    if (!strncmp(c, "fiber_types=\"../", 16)) {
      fprintf(fp, "fiber_types=\"%s/", SINEW_ROOT);
      c += 15;
      continue;
    }
    if (!strncmp(c, "<muscle ", 8)) {
      fprintf(fp, "<muscle gamma_dynamic=\"%g\" gamma_static=\"%g\" ", gd, gs);
      c += 7;
      continue;
    }
    fputc(*c, fp);
  }
  fclose(fp);
  free(s);
}

static void afferents_stay_physiological(void** state) {
  (void)state;
  char args[2048];
  snprintf(args, sizeof args, "run limbs/planar_arm.xml --excitation limbs/planar_arm_excitation.csv --out %s", scratch("qs"));
  assert_int_equal(run_sinew(args), 0);
  assert_afferents_sane(scratch("qs/afferents.csv"), "quick start");
  snprintf(args, sizeof args, "run limbs/cat_hindlimb.xml --duration 1 --out %s", scratch("cat"));
  assert_int_equal(run_sinew(args), 0);
  assert_afferents_sane(scratch("cat/afferents.csv"), "cat at rest");
  snprintf(args, sizeof args,
           "replay limbs/cat_hindlimb.xml --kinematics limbs/cat_walk_kinematics.csv --excitation "
           "limbs/cat_walk_excitation.csv --out %s",
           scratch("walk"));
  assert_int_equal(run_sinew(args), 0);
  assert_afferents_sane(scratch("walk/afferents.csv"), "cat walk replay");
  arm_with_gamma(scratch("arm_gamma.xml"), 70, 70);
  snprintf(args, sizeof args, "run %s --excitation limbs/planar_arm_excitation.csv --out %s", scratch("arm_gamma.xml"),
           scratch("qsg"));
  assert_int_equal(run_sinew(args), 0);
  assert_afferents_sane(scratch("qsg/afferents.csv"), "quick start, gamma 70/70");
}

// ---------------------------------------------------------------------------
// 3. and 19. bounded steps and rows

static void steps_are_bounded(void** state) {
  (void)state;
  char drive[1024], sdrive[1024], out[1024];
  snprintf(drive, sizeof drive, "%s", scratch("drive.csv"));
  snprintf(sdrive, sizeof sdrive, "%s", scratch("sdrive.csv"));
  snprintf(out, sizeof out, "%s", scratch("steps"));
  write_text(drive, "t,u,lmt\n0,0,0.29\n1,0,0.29\n");
  write_text(sdrive, "t,l\n0,1\n1,1\n");
  char cases[7][8192];
  const char* why[7] = {"--dt", "steps", "--dt", "--dt", "--dt", "--dt", "--duration"};
  snprintf(cases[0], sizeof cases[0], "run limbs/planar_arm.xml --dt 1e-300 --out %s", out);
  snprintf(cases[1], sizeof cases[1], "run limbs/planar_arm.xml --dt 1e-6 --duration 1e6 --out %s", out);
  snprintf(cases[2], sizeof cases[2], "replay limbs/cat_hindlimb.xml --kinematics limbs/cat_walk_kinematics.csv --dt 1e-300 --out %s", out);
  snprintf(cases[3], sizeof cases[3], "muscle muscles/vm4_example.xml --drive %s --dt 1e-300 --out %s/m.csv", drive, out);
  snprintf(cases[4], sizeof cases[4], "spindle --drive %s --dt 1e-300 --out %s/s.csv", sdrive, out);
  snprintf(cases[5], sizeof cases[5], "run limbs/planar_arm.xml --dt nan --out %s", out);
  snprintf(cases[6], sizeof cases[6], "run limbs/planar_arm.xml --duration inf --out %s", out);
  for (int k = 0; k < 7; k++) {
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    assert_int_equal(run_sinew(cases[k]), 2);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    assert_true((double)(t1.tv_sec - t0.tv_sec) < 5.0);  // refused, not run
    assert_stderr_has(why[k]);
    assert_false(file_exists(scratch("steps/kinematics.csv")));
  }
  // moment-arms with a tiny step: refused at once, not printed without end
  assert_int_equal(run_sinew("moment-arms limbs/planar_arm.xml --joint r_elbow_flex --step 1e-9"), 2);
  assert_stderr_has("rows");
  struct stat sb;
  assert_int_equal(stat(scratch("stdout"), &sb), 0);
  assert_int_equal(sb.st_size, 0);
}

// ---------------------------------------------------------------------------
// 4. NaN and infinity from the user

static void nan_is_refused(void** state) {
  (void)state;
  char args[1024];
  const char* cases[][2] = {
      {"moment-arms limbs/planar_arm.xml --joint r_elbow_flex --set r_shoulder_elev=nan", "finite"},
      {"moment-arms limbs/planar_arm.xml --joint r_elbow_flex --from nan", "finite"},
      {"moment-arms limbs/planar_arm.xml --joint r_elbow_flex --to inf", "finite"},
      {"still limbs/planar_arm.xml --set r_elbow_flex=nan --out %s/still.png", "finite"},
      {"run limbs/planar_arm.xml --init r_elbow_flex=nan --out %s/nan", "finite"},
      {"run limbs/planar_arm.xml --init r_elbow_flex=-inf --out %s/nan", "finite"},
  };
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
    snprintf(args, sizeof args, cases[k][0], scratch_dir);
    assert_int_equal(run_sinew(args), 2);
    assert_stderr_has(cases[k][1]);
  }
  assert_false(file_exists(scratch("still.png")));
  assert_false(file_exists(scratch("nan/kinematics.csv")));
}

// ---------------------------------------------------------------------------
// 7. values read back to the same double; t keeps its resolution in Unix-epoch seconds

static void values_round_trip(void** state) {
  (void)state;
  uint64_t x = 88172645463325252ull;
  for (int k = 0; k < 20000; k++) {
    x ^= x << 13, x ^= x >> 7, x ^= x << 17;
    double v;
    memcpy(&v, &x, sizeof v);
    if (!isfinite(v)) continue;
    char b[40];
    csv_format_double(b, sizeof b, v);
    if (strtod(b, NULL) != v) fail_msg("%s does not read back to %a", b, v);
  }
  char b[40];
  csv_format_double(b, sizeof b, 0.1);
  assert_string_equal(b, "0.1");
  // a drive in Unix-epoch seconds
  write_text(scratch("epoch.csv"), "t,u,lmt\n1765990000,0.5,0.29\n1765990000.5,0.5,0.29\n");
  char args[1024];
  snprintf(args, sizeof args, "muscle muscles/vm4_example.xml --drive %s --out %s", scratch("epoch.csv"), scratch("epoch_out.csv"));
  assert_int_equal(run_sinew(args), 0);
  csv_table t;
  load_csv(scratch("epoch_out.csv"), &t);
  assert_int_equal(t.nrow, 501);
  for (int r = 0; r < t.nrow; r++) assert_near(csv_at(&t, r, 0) - 1765990000.0, 1e-3 * r, 1e-6);
  // and the same run from t = 0 gives the same forces
  write_text(scratch("zero.csv"), "t,u,lmt\n0,0.5,0.29\n0.5,0.5,0.29\n");
  snprintf(args, sizeof args, "muscle muscles/vm4_example.xml --drive %s --out %s", scratch("zero.csv"), scratch("zero_out.csv"));
  assert_int_equal(run_sinew(args), 0);
  csv_table z;
  load_csv(scratch("zero_out.csv"), &z);
  int cf = csv_col(&t, "force");
  for (int r = 0; r < t.nrow; r++) assert_near(csv_at(&t, r, cf), csv_at(&z, r, cf), 1e-6 * (1 + fabs(csv_at(&z, r, cf))));
  csv_free(&t);
  csv_free(&z);
}

// ---------------------------------------------------------------------------
// 9. no shell: a quote in --out runs nothing

static void no_shell_for_ffmpeg(void** state) {
  (void)state;
  char args[2048];
  snprintf(args, sizeof args, "run limbs/planar_arm.xml --duration 0.2 --movie --size 64x48 --out \"%s/x'\\$(touch %s/PWNED)'y\"",
           scratch_dir, scratch_dir);
  assert_int_equal(run_sinew(args), 0);
  assert_false(file_exists(scratch("PWNED")));
  char p[1024];
  snprintf(p, sizeof p, "%s/x'$(touch %s/PWNED)'y/movie.mp4", scratch_dir, scratch_dir);
  struct stat sb;
  assert_int_equal(stat(p, &sb), 0);
  assert_true(sb.st_size > 1000);
}

// ---------------------------------------------------------------------------
// 10. temporaries are created exclusively: a planted link is never followed

static void temporaries_never_follow_links(void** state) {
  (void)state;
  write_text(scratch("victim"), "precious\n");
  // the stage's first temporary for out.csv in this process is out.csv.<pid>-0.tmp
  char planted[1024];
  snprintf(planted, sizeof planted, "%s/out.csv.%ld-0.tmp", scratch_dir, (long)getpid());
  assert_int_equal(symlink(scratch("victim"), planted), 0);
  out_stage* st = out_stage_new();
  diag err;
  FILE* fp = out_stage_file(st, scratch("out.csv"), &err);
  assert_non_null(fp);
  fputs("result\n", fp);
  assert_int_equal(out_stage_commit(st, &err), 0);
  out_stage_free(st);
  char* v = slurp(scratch("victim"), NULL);
  assert_string_equal(v, "precious\n");
  free(v);
  v = slurp(scratch("out.csv"), NULL);
  assert_string_equal(v, "result\n");
  free(v);
  struct stat sb;
  assert_int_equal(lstat(planted, &sb), 0);
  assert_true(S_ISLNK(sb.st_mode));  // left as it was
  // a target that is itself a link is replaced by the file, its target untouched
  assert_int_equal(symlink(scratch("victim"), scratch("link.csv")), 0);
  st = out_stage_new();
  fp = out_stage_file(st, scratch("link.csv"), &err);
  fputs("new\n", fp);
  assert_int_equal(out_stage_commit(st, &err), 0);
  out_stage_free(st);
  v = slurp(scratch("victim"), NULL);
  assert_string_equal(v, "precious\n");
  free(v);
}

// ---------------------------------------------------------------------------
// 11. a device or FIFO as the output is written into, never replaced

static void devices_are_not_replaced(void** state) {
  (void)state;
  char args[1024];
  write_text(scratch("sd.csv"), "t,l\n0,1\n0.1,1.05\n");
  snprintf(args, sizeof args, "spindle --drive %s --out /dev/null", scratch("sd.csv"));
  assert_int_equal(run_sinew(args), 0);
  struct stat sb;
  assert_int_equal(stat("/dev/null", &sb), 0);
  assert_true(S_ISCHR(sb.st_mode));
  // a FIFO gets the rows
  assert_int_equal(mkfifo(scratch("fifo.csv"), 0600), 0);
  snprintf(args, sizeof args, "cat '%s' > '%s' &", scratch("fifo.csv"), scratch("from_fifo.csv"));
  assert_int_equal(system(args), 0);
  snprintf(args, sizeof args, "spindle --drive %s --out %s", scratch("sd.csv"), scratch("fifo.csv"));
  assert_int_equal(run_sinew(args), 0);
  for (int k = 0; k < 50 && !(stat(scratch("from_fifo.csv"), &sb) == 0 && sb.st_size > 0); k++) sleep_ms(20);
  sleep_ms(50);
  assert_int_equal(lstat(scratch("fifo.csv"), &sb), 0);
  assert_true(S_ISFIFO(sb.st_mode));
  csv_table t;
  load_csv(scratch("from_fifo.csv"), &t);
  assert_int_equal(t.nrow, 101);
  csv_free(&t);
  // a full device is a write error (exit 1), not success
  snprintf(args, sizeof args, "spindle --drive %s --out /dev/full", scratch("sd.csv"));
  assert_int_equal(run_sinew(args), 1);
  assert_stderr_has("write failed");
}

// ---------------------------------------------------------------------------
// 12. long paths are kept whole

static void long_paths_are_whole(void** state) {
  (void)state;
  char dir[2048];
  snprintf(dir, sizeof dir, "%s", scratch_dir);
  for (int k = 0; k < 4; k++) {
    size_t n = strlen(dir);
    dir[n++] = '/';
    memset(dir + n, 'a' + k, 180);
    dir[n + 180] = '\0';
  }
  assert_true(strlen(dir) > 700);
  char args[4096];
  snprintf(args, sizeof args, "run limbs/planar_arm.xml --duration 0.05 --out %s", dir);
  assert_int_equal(run_sinew(args), 0);
  assert_dir_holds(dir, "kinematics.csv kinematics.sto muscles.csv muscles.sto afferents.csv");
  char p[4096];
  snprintf(p, sizeof p, "%s/kinematics.csv", dir);
  char* s = slurp(p, NULL);
  assert_true(!strncmp(s, "t,", 2));  // the CSV, not the .sto
  free(s);
}

// ---------------------------------------------------------------------------
// 13. replay of a limb without muscles

static void replay_without_muscles(void** state) {
  (void)state;
  char xml[2048];
  snprintf(xml, sizeof xml,
           "<limb name=\"bare\" planar=\"true\" gravity=\"0 -9.8 0\" fiber_types=\"%s/muscles/fiber_types.xml\">\n"
           "  <body name=\"base\" pos=\"0 0 0\">\n"
           "    <body name=\"arm\" pos=\"0 0 0\" mass=\"1\" com=\"0 -0.1 0\" inertia=\"0.01 0.001 0.01\">\n"
           "      <joint name=\"hinge\" axis=\"0 0 1\" range=\"-90 90\" init=\"0\"/>\n"
           "    </body>\n  </body>\n</limb>\n",
           SINEW_ROOT);
  write_text(scratch("bare.xml"), xml);
  write_text(scratch("bare_kin.csv"), "t,hinge\n0,0\n0.1,10\n");
  char args[1024];
  snprintf(args, sizeof args, "replay %s --kinematics %s --out %s", scratch("bare.xml"), scratch("bare_kin.csv"), scratch("bare"));
  assert_int_equal(run_sinew(args), 2);
  assert_stderr_has("has no muscles");
}

// ---------------------------------------------------------------------------
// 15. failed runs leave nothing: a full disk, a failing ffmpeg, a plot that cannot be written

static void full_disk_leaves_nothing(void** state) {
  (void)state;
  char mnt[1024];
  snprintf(mnt, sizeof mnt, "%s", scratch("small"));
  assert_int_equal(mkdir(mnt, 0777), 0);
  if (mount("tmpfs", mnt, "tmpfs", 0, "size=256k") != 0) {
    // unprivileged: nothing to test with (CI runs as root, where this holds)
    print_message("# no tmpfs (%s): full-disk case skipped\n", strerror(errno));
    skip();
  }
  write_text(scratch("small/kinematics.csv"), "old\n");
  char args[2][2048], list[2][4096], msg[2][4096];
  int rc[2];
  // the tables alone, then with a movie (ffmpeg meets the full disk first)
  snprintf(args[0], sizeof args[0], "run limbs/planar_arm.xml --excitation limbs/planar_arm_excitation.csv --out %s", mnt);
  snprintf(args[1], sizeof args[1], "run limbs/planar_arm.xml --excitation limbs/planar_arm_excitation.csv --movie --size 64x48 --out %s",
           mnt);
  for (int k = 0; k < 2; k++) {
    rc[k] = run_sinew(args[k]);
    dir_entries(mnt, list[k], sizeof list[k]);
    char* e = slurp(scratch("stderr"), NULL);
    snprintf(msg[k], sizeof msg[k], "%s", e ? e : "");
    free(e);
  }
  // the disk full to the last byte: sinew still fails its run (exit 1, as everywhere, not 2)
  // and the PNGs' messages name the file and the reason (issue 18)
  char filler[1100], still_msg[4096], replay_msg[4096];
  snprintf(filler, sizeof filler, "%s/filler", mnt);
  FILE* fp = fopen(filler, "w");
  assert_non_null(fp);
  static char zeros[4096];
  while (fwrite(zeros, 1, sizeof zeros, fp) == sizeof zeros) {}
  fclose(fp);
  snprintf(args[0], sizeof args[0], "still limbs/planar_arm.xml --out %s/s.png", mnt);
  int rc_still = run_sinew(args[0]);
  char* e = slurp(scratch("stderr"), NULL);
  snprintf(still_msg, sizeof still_msg, "%s", e ? e : "");
  free(e);
  snprintf(args[0], sizeof args[0], "replay limbs/cat_hindlimb.xml --kinematics limbs/cat_walk_kinematics.csv --out %s", mnt);
  int rc_replay = run_sinew(args[0]);
  e = slurp(scratch("stderr"), NULL);
  snprintf(replay_msg, sizeof replay_msg, "%s", e ? e : "");
  free(e);
  unlink(filler);
  char* old = slurp(scratch("small/kinematics.csv"), NULL);
  if (umount(mnt) != 0) umount2(mnt, MNT_DETACH);
  print_message("# full disk: still exit %d: %s# replay exit %d: %s", rc_still, still_msg, rc_replay, replay_msg);
  assert_int_equal(rc_still, 1);
  char want[1200];
  snprintf(want, sizeof want, "%s/s.png: write failed: No space left on device", mnt);
  assert_non_null(strstr(still_msg, want));
  assert_int_equal(rc_replay, 1);
  snprintf(want, sizeof want, "%s/fascicles.png: write failed: No space left on device", mnt);
  assert_non_null(strstr(replay_msg, want));
  print_message("# full disk: exit %d, %d; %s", rc[0], rc[1], msg[0]);
  for (int k = 0; k < 2; k++) {
    assert_int_equal(rc[k], 1);
    assert_string_equal(list[k], "kinematics.csv ");
  }
  assert_non_null(strstr(msg[0], "write failed: No space left on device"));
  assert_string_equal(old, "old\n");
  free(old);
}

static void failed_movie_leaves_nothing(void** state) {
  (void)state;
  // an ffmpeg that writes a file with no index and says it succeeded, as one whose
  // trailer write failed
  assert_int_equal(mkdir(scratch("fakebin"), 0777), 0);
  write_text(scratch("fakebin/ffmpeg"),
             "#!/bin/sh\nfor a; do out=\"$a\"; done\ncat > /dev/null\nprintf 'junkjunkjunk' > \"${out#file:}\"\nexit 0\n");
  chmod(scratch("fakebin/ffmpeg"), 0755);
  char args[2048];
  snprintf(args, sizeof args, "run limbs/planar_arm.xml --duration 0.2 --movie --frames --size 64x48 --out %s",
           scratch("mv"));
  char cmd[3072];
  snprintf(cmd, sizeof cmd, "cd '%s' && PATH='%s':\"$PATH\" '%s' %s 2>'%s/stderr'", SINEW_ROOT, scratch("fakebin"),
           SINEW_BIN, args, scratch_dir);
  int rc = system(cmd);
  assert_int_equal(WEXITSTATUS(rc), 1);
  assert_stderr_has("no 'moov'");
  assert_false(file_exists(scratch("mv")));  // the folder the run made goes with it
  // ffmpeg failing outright
  write_text(scratch("fakebin/ffmpeg"), "#!/bin/sh\ncat > /dev/null\nexit 3\n");
  rc = system(cmd);
  assert_int_equal(WEXITSTATUS(rc), 1);
  assert_stderr_has("exit status 3");
  assert_false(file_exists(scratch("mv")));
}

static void failed_runs_leave_no_frames(void** state) {
  (void)state;
  char args[1024];
  snprintf(args, sizeof args, "run tests/data/runaway.xml --excitation tests/data/runaway_exc.csv --frames --camera planar_arm --size 64x48 --out %s",
           scratch("boom"));
  assert_int_equal(run_sinew(args), 1);
  assert_false(file_exists(scratch("boom")));  // the folder the run made goes with it
  // a replay whose plot cannot be written keeps none of its CSVs
  assert_int_equal(mkdir(scratch("rp"), 0777), 0);
  assert_int_equal(mkdir(scratch("rp/fascicles.png"), 0777), 0);
  snprintf(args, sizeof args, "replay limbs/cat_hindlimb.xml --kinematics limbs/cat_walk_kinematics.csv --out %s", scratch("rp"));
  assert_int_not_equal(run_sinew(args), 0);
  assert_dir_holds(scratch("rp"), "fascicles.png");
  // frames replace an earlier frames folder only on success
  snprintf(args, sizeof args, "run limbs/planar_arm.xml --duration 0.1 --fps 20 --frames --size 64x48 --out %s", scratch("fr"));
  assert_int_equal(run_sinew(args), 0);
  assert_dir_holds(scratch("fr/frames"), "000000.png 000001.png 000002.png");
  assert_dir_holds(scratch("fr"), "frames kinematics.csv kinematics.sto muscles.csv muscles.sto afferents.csv");
}

// ---------------------------------------------------------------------------
// 16. SIGINT and SIGTERM: exit 130 / 143, no temporary, no partial output, earlier files kept

static void signal_cleans_up(int sig, const char* sub) {
  char dir[1024];
  snprintf(dir, sizeof dir, "%s", scratch(sub));
  assert_int_equal(mkdir(dir, 0777), 0);
  char keep[4096];
  snprintf(keep, sizeof keep, "%s/muscles.csv", dir);
  write_text(keep, "earlier\n");
  pid_t pid = fork();
  assert_true(pid >= 0);
  if (pid == 0) {
    if (chdir(SINEW_ROOT) != 0) _exit(99);
    int fd = open("/dev/null", O_WRONLY);
    dup2(fd, 2);
    execl(SINEW_BIN, "sinew", "run", "limbs/planar_arm.xml", "--duration", "60", "--movie", "--frames", "--size", "160x120",
          "--out", dir, (char*)NULL);
    _exit(98);
  }
  // until the run is under way (its temporaries exist)
  char list[4096];
  for (int k = 0; k < 200 && dir_entries(dir, list, sizeof list) < 4; k++) sleep_ms(20);
  sleep_ms(300);
  assert_true(dir_entries(dir, list, sizeof list) >= 4);
  kill(pid, sig);
  int status;
  assert_int_equal(waitpid(pid, &status, 0), pid);
  assert_true(WIFEXITED(status));
  assert_int_equal(WEXITSTATUS(status), 128 + sig);
  assert_dir_holds(dir, "muscles.csv");
  char* s = slurp(keep, NULL);
  assert_string_equal(s, "earlier\n");
  free(s);
}

static void signals_clean_up(void** state) {
  (void)state;
  signal_cleans_up(SIGINT, "sigint");
  signal_cleans_up(SIGTERM, "sigterm");
}

// ---------------------------------------------------------------------------
// 17. messages and exit codes of sinew still

static void still_messages(void** state) {
  (void)state;
  char args[8192];
  int n = snprintf(args, sizeof args, "still limbs/planar_arm.xml --out %s", scratch("s.png"));
  for (int k = 0; k < 65; k++) n += snprintf(args + n, sizeof args - (size_t)n, " --set r_elbow_flex=10");
  assert_int_equal(run_sinew(args), 2);
  assert_stderr_has("at most 64 --set");
  snprintf(args, sizeof args, "still limbs/planar_arm.xml --out /nonexistent-folder/s.png");
  assert_int_equal(run_sinew(args), 2);
  assert_stderr_has("/nonexistent-folder/s.png");
  // a value judged against a bound prints with the digits that tell them apart (%.6g gave
  // "lmt 0.318 m is outside the valid range [..., 0.318] m")
  write_text(scratch("past.csv"), "t,u,lmt\n0,0,0.3\n0.01,0,0.31800001\n0.02,0,0.31800001\n");
  snprintf(args, sizeof args, "muscle muscles/vm4_example.xml --drive %s --out %s", scratch("past.csv"), scratch("past_out.csv"));
  assert_int_equal(run_sinew(args), 1);
  assert_stderr_has("past.csv:3: t=0.01 s: muscle 'vm4_example': path length lmt 0.31800001 m is outside the valid range [");
  assert_stderr_has(", 0.318] m");
  // a size is WxH and nothing else (sscanf took both)
  const char* sizes[] = {"640x480abc", "16x16x16", "64x", "x48", " 64x48", "64x48 "};
  for (int k = 0; k < 6; k++) {
    snprintf(args, sizeof args, "still limbs/planar_arm.xml --size '%s' --out %s", sizes[k], scratch("s.png"));
    assert_int_equal(run_sinew(args), 2);
    char want[128];
    snprintf(want, sizeof want, "--size takes WxH (16..8192), got '%s'", sizes[k]);
    assert_stderr_has(want);
    assert_false(file_exists(scratch("s.png")));
  }
}

// ---------------------------------------------------------------------------
// 18. input tables are read with bounds: regular files only, the line and size limits
// enforced while reading, and a signal stops a long read (issue 18)

// whether process pid is sinew with its SIGINT and SIGTERM handlers installed (the SigCgt
// mask of /proc/PID/status: bit 1 << (sig - 1))
static int catches_stops(pid_t pid) {
  char path[64], line[256], comm[64] = "";
  snprintf(path, sizeof path, "/proc/%d/comm", (int)pid);
  FILE* fp = fopen(path, "r");
  if (!fp) return 0;
  if (!fgets(comm, sizeof comm, fp)) comm[0] = '\0';
  fclose(fp);
  if (strncmp(comm, "sinew", 5)) return 0;  // still the shell before its exec
  snprintf(path, sizeof path, "/proc/%d/status", (int)pid);
  if (!(fp = fopen(path, "r"))) return 0;
  unsigned long long caught = 0;
  while (fgets(line, sizeof line, fp))
    if (sscanf(line, "SigCgt: %llx", &caught) == 1) break;
  fclose(fp);
  const unsigned long long want = (1ull << (SIGINT - 1)) | (1ull << (SIGTERM - 1));
  return (caught & want) == want;
}

// `sinew args` from the source tree, stderr to scratch/stderr, killed after limit_s; its exit
// status (-1 if it did not exit), peak resident size [kB] and wall time [s]
static int run_measured(const char* args, double limit_s, long* rss_kb, double* wall_s, int sig, int sig_after_ms) {
  char cmd[20000];
  snprintf(cmd, sizeof cmd, "exec '%s' %s 2>'%s/stderr' >'%s/stdout'", SINEW_BIN, args, scratch_dir, scratch_dir);
  struct timespec t0, t1;
  clock_gettime(CLOCK_MONOTONIC, &t0);
  pid_t pid = fork();
  assert_true(pid >= 0);
  if (pid == 0) {
    if (chdir(SINEW_ROOT) != 0) _exit(99);
    execl("/bin/sh", "sh", "-c", cmd, (char*)NULL);
    _exit(98);
  }
  int status = 0, waited = 0, sent = 0;
  struct rusage ru;
  memset(&ru, 0, sizeof ru);
  for (int ms = 0; !waited; ms += 5) {
    // the signal once the time has come and sinew's handlers are in place (on a loaded
    // machine, or under ASan, starting alone can take longer than sig_after_ms)
    if (sig && !sent && ms >= sig_after_ms && catches_stops(pid)) sent = kill(pid, sig) == 0;
    if (ms > limit_s * 1000) kill(pid, SIGKILL);
    waited = wait4(pid, &status, WNOHANG, &ru) == pid;
    if (!waited) sleep_ms(5);
  }
  clock_gettime(CLOCK_MONOTONIC, &t1);
  if (rss_kb) *rss_kb = ru.ru_maxrss;
  if (wall_s) *wall_s = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

static void inputs_are_bounded(void** state) {
  (void)state;
  char fifo[1024];
  snprintf(fifo, sizeof fifo, "%s", scratch("in.fifo"));
  assert_int_equal(mkfifo(fifo, 0600), 0);
  const char* forms[] = {
      "run limbs/planar_arm.xml --duration 0.01 --excitation %s --out %s",
      "run limbs/planar_arm.xml --duration 0.01 --fusimotor %s --out %s",
      "run limbs/planar_arm.xml --duration 0.01 --perturb %s --out %s",
      "replay limbs/planar_arm.xml --kinematics %s --out %s",
      "muscle muscles/vm4_example.xml --drive %s --out %s",
      "spindle --drive %s --out %s",
  };
  const char* inputs[] = {"/dev/zero", fifo};
  char args[4096], want[1200];
  for (size_t f = 0; f < sizeof forms / sizeof forms[0]; f++)
    for (int k = 0; k < 2; k++) {
      snprintf(args, sizeof args, forms[f], inputs[k], scratch("bounded"));
      double wall;
      int rc = run_measured(args, 20, NULL, &wall, 0, 0);
      if (rc != 2) fail_msg("sinew %s: exit %d after %.1f s, want 2", args, rc, wall);
      snprintf(want, sizeof want, "%s: cannot open: not a regular file", inputs[k]);
      assert_stderr_has(want);
      assert_false(file_exists(scratch("bounded")));
    }
  // one 64 MB line: refused at the limit, with no more than the limit buffered
  char big[1024];
  snprintf(big, sizeof big, "%s", scratch("big.csv"));
  FILE* fp = fopen(big, "w");
  assert_non_null(fp);
  static char block[1 << 20];
  memset(block, '1', sizeof block);
  fputs("t,", fp);
  for (int k = 0; k < 64; k++) fwrite(block, 1, sizeof block, fp);
  assert_int_equal(fclose(fp), 0);
  write_text(scratch("small.csv"), "t,l\n0,x\n");
  long rss_small, rss_big;
  snprintf(args, sizeof args, "spindle --drive %s", scratch("small.csv"));
  assert_int_equal(run_measured(args, 60, &rss_small, NULL, 0, 0), 2);
  snprintf(args, sizeof args, "spindle --drive %s", big);
  assert_int_equal(run_measured(args, 60, &rss_big, NULL, 0, 0), 2);
  assert_stderr_has(":1: line longer than 4194304 characters");
  print_message("# a 64 MB line: peak %ld kB, a small file %ld kB\n", rss_big, rss_small);
  assert_true(rss_big - rss_small < 24 * 1024);
  // a long read stops on SIGINT and SIGTERM: 250 MB of well-formed rows
  fp = fopen(big, "w");
  assert_non_null(fp);
  fputs("t,BIClong\n", fp);
  const char* row = "0.000000000000000000000000000000000000000000000000000000000,0.50000000000000000000000000000000000000\n";
  size_t n = 0, len = strlen(row);
  for (; n + len <= sizeof block; n += len) memcpy(block + n, row, len);
  for (int k = 0; k < 250; k++) fwrite(block, 1, n, fp);
  assert_int_equal(fclose(fp), 0);
  const int sigs[2] = {SIGINT, SIGTERM};
  for (int k = 0; k < 2; k++) {
    snprintf(args, sizeof args, k ? "muscle muscles/vm4_example.xml --drive %s --out %s"
                                  : "run limbs/planar_arm.xml --excitation %s --out %s", big, scratch("stopped"));
    double wall;
    int rc = run_measured(args, 60, NULL, &wall, sigs[k], 300);
    print_message("# %s during a 250 MB read: exit %d after %.2f s\n", k ? "SIGTERM" : "SIGINT", rc, wall);
    assert_int_equal(rc, 128 + sigs[k]);
    assert_true(wall < 2.5);  // the whole read takes about 4 s in release
    assert_stderr_has(k ? "stopped by SIGTERM" : "stopped by SIGINT");
    assert_false(file_exists(scratch("stopped")));
  }
  unlink(big);
}

// ---------------------------------------------------------------------------
// 19. a degenerate camera is refused at load (it hung the render, deaf to signals), and a
// signal stops a run between frames, not only between blocks of steps (issue 18)

static void cameras_never_hang(void** state) {
  (void)state;
  const char* orthos[] = {"0", "1e-30", "1e-300"};
  char cam[1024], args[4096];
  snprintf(cam, sizeof cam, "%s", scratch("tiny.cam"));
  for (int k = 0; k < 3; k++) {
    char text[256];
    snprintf(text, sizeof text, "eye = 0.05 0.69 3.0\ntarget = 0.05 0.69 0\nup = 0 1 0\northo = %s\n", orthos[k]);
    write_text(cam, text);
    char want[1200];
    snprintf(want, sizeof want, "%s:4: field 'ortho' must be at least 0.001 m, got %s", cam, orthos[k]);
    snprintf(args, sizeof args, "still limbs/planar_arm.xml --camera %s --size 64x48 --out %s", cam, scratch("tiny.png"));
    double wall;
    assert_int_equal(run_measured(args, 20, NULL, &wall, 0, 0), 2);
    assert_stderr_has(want);
    assert_false(file_exists(scratch("tiny.png")));
    assert_int_equal(mkdir(scratch("tinyrun"), 0777), 0);
    snprintf(args, sizeof args, "run limbs/planar_arm.xml --duration 0.1 --frames --camera %s --size 64x48 --out %s", cam,
             scratch("tinyrun"));
    assert_int_equal(run_measured(args, 20, NULL, &wall, 0, 0), 2);
    assert_stderr_has(want);
    assert_dir_holds(scratch("tinyrun"), "");
    assert_int_equal(rmdir(scratch("tinyrun")), 0);
  }
}

// a sweep stopped before any run finished leaves none of the folders it made
static void stopped_sweep_leaves_no_folders(void** state) {
  (void)state;
  char p[1024], args[4096];
  snprintf(p, sizeof p, "%s/sw_int.csv", scratch_dir);
  write_text(p, "BIClong.mass\n0.25\n0.26\n");
  snprintf(args, sizeof args, "sweep limbs/planar_arm.xml --params %s --duration 300 --out %s/swint/a/b", p, scratch_dir);
  int rc = run_measured(args, 60, NULL, NULL, SIGINT, 700);
  assert_int_equal(rc, 130);
  snprintf(p, sizeof p, "%s/swint", scratch_dir);
  struct stat sb;
  assert_int_equal(stat(p, &sb), -1);
}

static void signal_stops_frames(void** state) {
  (void)state;
  // ten frames per step: between two of the loop's polls (256 steps) lie 2560 frames
  char args[4096];
  assert_int_equal(mkdir(scratch("manyframes"), 0777), 0);
  snprintf(args, sizeof args, "run limbs/planar_arm.xml --duration 100 --dt 0.01 --fps 1000 --frames --size 320x240 --out %s",
           scratch("manyframes"));
  double wall;
  int rc = run_measured(args, 60, NULL, &wall, SIGINT, 1500);
  print_message("# SIGINT among frames: exit %d after %.2f s\n", rc, wall);
  assert_int_equal(rc, 130);
  assert_true(wall < 1.5 + 4.0);  // a frame or a few after the signal (before: 2560 frames, 8 s in release)
  assert_dir_holds(scratch("manyframes"), "");
}

// ---------------------------------------------------------------------------
// 20. a commit is all or nothing even when a rename fails: the targets already replaced get
// their earlier bytes back (issue 18)

static void stage_write(out_stage* st, const char* path, const char* text) {
  diag err;
  FILE* fp = out_stage_file(st, path, &err);
  if (!fp) fail_msg("%s: %s", err.file, err.msg);
  fputs(text, fp);
}

static void commit_rolls_back(void** state) {
  (void)state;
  char d[1024];
  snprintf(d, sizeof d, "%s", scratch("roll"));
  assert_int_equal(mkdir(d, 0777), 0);
  char a[1100], b[1100], c[1100], fr[1100], inside[1200];
  snprintf(a, sizeof a, "%s/kinematics.csv", d);
  snprintf(b, sizeof b, "%s/kinematics.sto", d);
  snprintf(c, sizeof c, "%s/muscles.csv", d);
  snprintf(fr, sizeof fr, "%s/frames", d);
  write_text(a, "old kinematics\n");
  assert_int_equal(mkdir(fr, 0777), 0);
  snprintf(inside, sizeof inside, "%s/000000.png", fr);
  write_text(inside, "old frame\n");
  out_stage* st = out_stage_new();
  diag err;
  const char* tmp_frames = out_stage_dir(st, fr, &err);
  assert_non_null(tmp_frames);
  char newframe[1200];
  snprintf(newframe, sizeof newframe, "%s/000001.png", tmp_frames);
  write_text(newframe, "new frame\n");
  stage_write(st, a, "new kinematics\n");
  stage_write(st, b, "new sto\n");  // no earlier file: must not stay
  stage_write(st, c, "new muscles\n");
  // the last target turns into a full folder after staging: rename(2) refuses to replace it
  assert_int_equal(mkdir(c, 0777), 0);
  char keep[1200];
  snprintf(keep, sizeof keep, "%s/keep", c);
  write_text(keep, "x\n");
  assert_int_equal(out_stage_commit(st, &err), -1);
  assert_string_equal(err.file, c);
  if (!strstr(err.msg, "cannot move into place")) fail_msg("%s", err.msg);
  out_stage_free(st);
  char* s = slurp(a, NULL);
  assert_string_equal(s, "old kinematics\n");
  free(s);
  assert_false(file_exists(b));
  assert_dir_holds(fr, "000000.png");
  s = slurp(inside, NULL);
  assert_string_equal(s, "old frame\n");
  free(s);
  assert_dir_holds(c, "keep");
  assert_dir_holds(d, "kinematics.csv frames muscles.csv");
  // and when nothing is in the way, everything moves and no backup stays
  assert_int_equal(unlink(keep), 0);
  assert_int_equal(rmdir(c), 0);
  st = out_stage_new();
  stage_write(st, a, "new kinematics\n");
  stage_write(st, c, "new muscles\n");
  assert_int_equal(out_stage_commit(st, &err), 0);
  out_stage_free(st);
  s = slurp(a, NULL);
  assert_string_equal(s, "new kinematics\n");
  free(s);
  assert_dir_holds(d, "kinematics.csv frames muscles.csv");
}

// the case of the issue: an unprivileged user's run into a sticky shared folder that holds
// another user's muscles.csv (its rename over it is refused) keeps the earlier kinematics.csv
static void sticky_folder_rolls_back(void** state) {
  (void)state;
  if (geteuid() != 0) {
    print_message("# not root: no second user to test with\n");
    skip();
  }
  char d[1024];
  snprintf(d, sizeof d, "%s", scratch("shared"));
  assert_int_equal(mkdir(d, 0777), 0);
  assert_int_equal(chmod(d, 01777), 0);
  char mus[1100], kin[1100];
  snprintf(mus, sizeof mus, "%s/muscles.csv", d);
  snprintf(kin, sizeof kin, "%s/kinematics.csv", d);
  write_text(mus, "root's muscles\n");
  write_text(kin, "nobody's old kinematics\n");
  assert_int_equal(chown(kin, 65534, 65534), 0);
  pid_t pid = fork();
  assert_true(pid >= 0);
  if (pid == 0) {
    char err_path[1100];
    snprintf(err_path, sizeof err_path, "%s/stderr", scratch_dir);
    int fd = open(err_path, O_WRONLY | O_CREAT | O_TRUNC, 0666);
    if (fd < 0 || dup2(fd, 2) < 0 || chdir(SINEW_ROOT) != 0) _exit(99);
    if (setgroups(0, NULL) != 0 || setgid(65534) != 0 || setuid(65534) != 0) _exit(97);
    execl(SINEW_BIN, "sinew", "run", "limbs/planar_arm.xml", "--duration", "0.05", "--out", d, (char*)NULL);
    _exit(98);
  }
  int status;
  assert_int_equal(waitpid(pid, &status, 0), pid);
  assert_true(WIFEXITED(status));
  if (WEXITSTATUS(status) == 97) {
    print_message("# cannot become another user here\n");
    skip();
  }
  assert_int_equal(WEXITSTATUS(status), 1);
  assert_stderr_has("muscles.csv: cannot replace it: Operation not permitted");
  assert_dir_holds(d, "muscles.csv kinematics.csv");
  char* s = slurp(kin, NULL);
  assert_string_equal(s, "nobody's old kinematics\n");
  free(s);
  s = slurp(mus, NULL);
  assert_string_equal(s, "root's muscles\n");
  free(s);
}

// ---------------------------------------------------------------------------
// 21. failed runs remove the folders they made (only those); a name of 244-255 bytes is a
// valid output (its temporary is cut short, not past NAME_MAX); a signal while blocked
// opening an output FIFO is a stop (130), not bad input (issue 18)

static void failures_remove_their_folders(void** state) {
  (void)state;
  char args[16384];
  // a blow-up, and a missing camera, into folders that did not exist
  assert_int_equal(mkdir(scratch("mk"), 0777), 0);
  snprintf(args, sizeof args, "run tests/data/runaway.xml --excitation tests/data/runaway_exc.csv --out %s",
           scratch("mk/a/b/c"));
  assert_int_equal(run_sinew(args), 1);
  assert_dir_holds(scratch("mk"), "");
  snprintf(args, sizeof args, "run limbs/planar_arm.xml --duration 0.1 --frames --camera %s --out %s",
           scratch("none.cam"), scratch("mk/a/b"));
  assert_int_equal(run_sinew(args), 2);
  assert_stderr_has("none.cam");
  assert_dir_holds(scratch("mk"), "");
  // an --out past PATH_MAX: the 255-byte folders made before the limit are removed again
  char comp[256];
  memset(comp, 'd', 255);
  comp[255] = '\0';
  int n = snprintf(args, sizeof args, "run limbs/planar_arm.xml --duration 0.01 --out %s", scratch("mk"));
  for (int k = 0; k < 17; k++) n += snprintf(args + n, sizeof args - (size_t)n, "/%s", comp);
  assert_int_equal(run_measured(args, 60, NULL, NULL, 0, 0), 2);  // run_sinew's command is too short
  assert_dir_holds(scratch("mk"), "");
  // a folder that was there stays, empty or not
  snprintf(args, sizeof args, "run tests/data/runaway.xml --excitation tests/data/runaway_exc.csv --out %s", scratch("mk"));
  assert_int_equal(run_sinew(args), 1);
  assert_dir_holds(scratch("mk"), "");
  // a sweep's failed row leaves no run_NNNN folder (its run's stage made it)
  write_text(scratch("sweep_rows.csv"), "excitation\ntests/data/runaway_exc.csv\n");
  snprintf(args, sizeof args, "sweep tests/data/runaway.xml --params %s --duration 0.5 --out %s", scratch("sweep_rows.csv"),
           scratch("mk"));
  run_sinew(args);
  assert_dir_holds(scratch("mk"), "sweep.csv");
  unlink(scratch("mk/sweep.csv"));
  // names of 244 to 255 bytes
  char name[300];
  for (int len = 244; len <= 255; len += 11) {
    memset(name, 'p', (size_t)len - 4);
    memcpy(name + len - 4, ".png", 5);
    char out[1400];
    snprintf(out, sizeof out, "%s/%s", scratch("mk"), name);
    snprintf(args, sizeof args, "still limbs/planar_arm.xml --size 64x48 --out %s", out);
    if (run_sinew(args) != 0) fail_msg("a %d-byte name: %s", len, slurp(scratch("stderr"), NULL));
    assert_true(file_exists(out));
    unlink(out);
  }
  assert_dir_holds(scratch("mk"), "");
  // SIGINT while the open of an output FIFO waits for a reader
  char fifo[1100];
  snprintf(fifo, sizeof fifo, "%s/out.fifo", scratch("mk"));
  assert_int_equal(mkfifo(fifo, 0600), 0);
  write_text(scratch("sd2.csv"), "t,l\n0,1\n0.1,1.1\n");
  const char* forms[] = {"spindle --drive %s --out %s", "muscle muscles/vm4_example.xml --drive %s --out %s"};
  write_text(scratch("md2.csv"), "t,u,lmt\n0,0.1,0.293\n0.1,0.1,0.293\n");
  for (int k = 0; k < 2; k++) {
    snprintf(args, sizeof args, forms[k], scratch(k ? "md2.csv" : "sd2.csv"), fifo);
    double wall;
    int rc = run_measured(args, 20, NULL, &wall, SIGINT, 500);
    if (rc != 130) fail_msg("sinew %s: exit %d, want 130", args, rc);
    assert_stderr_has("stopped by SIGINT");
  }
  // and sinew run, its kinematics.csv a FIFO
  assert_int_equal(mkdir(scratch("fifodir"), 0777), 0);
  assert_int_equal(mkfifo(scratch("fifodir/kinematics.csv"), 0600), 0);
  snprintf(args, sizeof args, "run limbs/planar_arm.xml --duration 0.01 --out %s", scratch("fifodir"));
  assert_int_equal(run_measured(args, 20, NULL, NULL, SIGTERM, 500), 143);
  assert_stderr_has("stopped by SIGTERM");
  assert_dir_holds(scratch("fifodir"), "kinematics.csv");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(rows_are_one_instant),       cmocka_unit_test(afferents_stay_physiological),
      cmocka_unit_test(steps_are_bounded),          cmocka_unit_test(nan_is_refused),
      cmocka_unit_test(values_round_trip),          cmocka_unit_test(no_shell_for_ffmpeg),
      cmocka_unit_test(temporaries_never_follow_links), cmocka_unit_test(devices_are_not_replaced),
      cmocka_unit_test(long_paths_are_whole),       cmocka_unit_test(replay_without_muscles),
      cmocka_unit_test(full_disk_leaves_nothing),   cmocka_unit_test(failed_movie_leaves_nothing),
      cmocka_unit_test(failed_runs_leave_no_frames), cmocka_unit_test(signals_clean_up),
      cmocka_unit_test(still_messages),             cmocka_unit_test(inputs_are_bounded),
      cmocka_unit_test(cameras_never_hang),         cmocka_unit_test(signal_stops_frames),
      cmocka_unit_test(stopped_sweep_leaves_no_folders),
      cmocka_unit_test(commit_rolls_back),          cmocka_unit_test(sticky_folder_rolls_back),
      cmocka_unit_test(failures_remove_their_folders),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
