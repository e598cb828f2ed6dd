// cmd_spindle.c - sinew spindle: the Mileusnic 2006 spindle driven by a fascicle-length table.
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "cli.h"
#include "csv.h"
#include "spindle.h"

static const char help[] =
    "usage: sinew spindle --drive DRIVE.csv [--dt S] [--out-dt S] [--out OUT.csv]\n"
    "\n"
    "DRIVE.csv: t [s], l (fascicle length, L0), optional v [L0/s] and a [L0/s^2], optional\n"
    "gamma_dynamic and gamma_static [pps] (0 when absent); linearly interpolated. Rows inside a\n"
    "step split it. Without v and a, they are taken from the interpolated l by central\n"
    "differences over +-5 ms. The spindle starts at its static equilibrium at the first row.\n"
    "OUT.csv: t,l,v,a,ia,ii, then per fibre (bag1, bag2, chain) act, tension, x (polar-region\n"
    "length), ap_pri, and ap_sec for bag2 and chain.\n";

// column c at time tt (0 for an absent column); *row is the caller's sweep cursor
static double lerp_col(const csv_table* t, int c, double tt, int* row) {
  if (c < 0) return 0.0;
  double slope;
  return csv_interp(t, 0, c, tt, row, &slope);
}

int cmd_spindle(int argc, char** argv) {
  cli_drive_args args = {.dt = 1e-3, .out_dt = 1e-3};
  int parsed = cli_parse_drive_args(argc, argv, help, &args);
  if (parsed) return parsed > 0 ? 0 : EXIT_BAD_INPUT;
  const char *drive_path = args.drive, *out_path = args.out;
  const double dt = args.dt, out_dt = args.out_dt;
  if (!drive_path || args.first != argc) {
    fputs("sinew spindle: missing --drive\n", stderr);
    fputs(help, stderr);
    return EXIT_BAD_INPUT;
  }
  if (dt > 0.01 || out_dt < dt * 0.999999) {
    fputs("sinew spindle: --dt must be at most 0.01 s and --out-dt at least --dt\n", stderr);
    return EXIT_BAD_INPUT;
  }
  diag err = {0};
  csv_table t;
  if (csv_load(drive_path, &t, &err)) {
    diag_print(&err);
    return EXIT_BAD_INPUT;
  }
  int status = 0;
  static const char* const known[] = {"t", "l", "v", "a", "gamma_dynamic", "gamma_static"};
  for (int k = 0; k < t.ncol && status == 0; k++) {
    int ok = 0;
    for (size_t j = 0; j < 6; j++) ok |= !strcmp(t.name[k], known[j]);
    if (!ok) status = diag_set(&err, t.file, 1, "unknown column '%s' (t, l, v, a, gamma_dynamic, gamma_static)", t.name[k]);
  }
  int ct = csv_col(&t, "t"), cl = csv_col(&t, "l"), cv = csv_col(&t, "v"), ca = csv_col(&t, "a");
  int cd = csv_col(&t, "gamma_dynamic"), cs = csv_col(&t, "gamma_static");
  if (status == 0 && ct != 0) status = diag_set(&err, t.file, 1, "%s column 't' (it must come first)", ct < 0 ? "missing" : "misplaced");
  if (status == 0 && cl < 0) status = diag_set(&err, t.file, 1, "missing column 'l' (fascicle length in L0)");
  if (status == 0 && (cv >= 0) != (ca >= 0)) status = diag_set(&err, t.file, 1, "give both 'v' and 'a', or neither");
  if (status == 0) status = csv_check_increasing(&t, 0, &err);
  if (status == 0) status = csv_check_range(&t, cl, 0.5, 1.8, &err);
  if (status == 0 && cd >= 0) status = csv_check_range(&t, cd, 0.0, 1000.0, &err);
  if (status == 0 && cs >= 0) status = csv_check_range(&t, cs, 0.0, 1000.0, &err);
  if (status) {
    diag_print(&err);
    csv_free(&t);
    return EXIT_BAD_INPUT;
  }
  csv_writer w;
  if (csv_writer_open(&w, out_path, &err)) {
    diag_print(&err);
    csv_free(&t);
    return EXIT_BAD_INPUT;
  }
  static const char* const fibre[] = {"bag1", "bag2", "chain"};
  static const char* const base[] = {"t", "l", "v", "a", "ia", "ii"};
  for (int k = 0; k < 6; k++) csv_header(&w, base[k]);
  char name[32];
  for (int f = 0; f < SPINDLE_NFIBRE; f++) {
    static const char* const fields[] = {"act", "tension", "x", "ap_pri", "ap_sec"};
    for (int k = 0; k < (f == SPINDLE_BAG1 ? 4 : 5); k++) {
      snprintf(name, sizeof name, "%s.%s", fibre[f], fields[k]);
      csv_header(&w, name);
    }
  }
  csv_end_row(&w);
  spindle_params p = spindle_params_default();
  spindle_state s;
  spindle_out o;
  const double t0 = csv_at(&t, 0, 0), t_end = csv_at(&t, t.nrow - 1, 0), hsm = 5e-3;
  spindle_equilibrium(&p, csv_at(&t, 0, cl), cd >= 0 ? csv_at(&t, 0, cd) : 0, cs >= 0 ? csv_at(&t, 0, cs) : 0, &s, &o);
  long nout = (long)floor((t_end - t0) / out_dt + 1e-9) + 1, kout = 0, kstep = 0;
  int r = 0, cursor = 0;  // r: the row segment of the step loop; cursor: for interpolation
  double tt = t0;
  for (;;) {
    if (kout < nout && fabs(tt - (t0 + (double)kout * out_dt)) <= 1e-9 * (1 + fabs(tt))) {
      double l = lerp_col(&t, cl, tt, &cursor), v, a;
      if (cv >= 0) {
        v = lerp_col(&t, cv, tt, &cursor);
        a = lerp_col(&t, ca, tt, &cursor);
      } else {
        double lp = lerp_col(&t, cl, tt + hsm, &cursor), lm = lerp_col(&t, cl, tt - hsm, &cursor);
        v = (lp - lm) / (2 * hsm);
        a = (lp - 2 * l + lm) / (hsm * hsm);
      }
      double row[6] = {tt, l, v, a, o.ia, o.ii};
      for (int k = 0; k < 6; k++) csv_value(&w, row[k]);
      for (int f = 0; f < SPINDLE_NFIBRE; f++) {
        double x = s.x[f];
        double vals[5] = {o.act[f], o.tension[f], x, o.ap_pri[f], o.ap_sec[f]};
        for (int k = 0; k < (f == SPINDLE_BAG1 ? 4 : 5); k++) csv_value(&w, vals[k]);
      }
      csv_end_row(&w);
      kout++;
    }
    if (kout >= nout) break;
    double next_step = t0 + (double)(kstep + 1) * dt, next_out = t0 + (double)kout * out_dt;
    while (r + 1 < t.nrow && csv_at(&t, r + 1, 0) <= tt + 1e-12) r++;
    double next_row = r + 1 < t.nrow ? csv_at(&t, r + 1, 0) : t_end;
    double tn = fmin(fmin(next_step, next_out), next_row);
    if (tn > tt) {
      spindle_step(&p, &s, lerp_col(&t, cl, tn, &cursor), lerp_col(&t, cd, tn, &cursor), lerp_col(&t, cs, tn, &cursor), tn - tt, &o);
      tt = tn;
    }
    if (fabs(tt - next_step) <= 1e-12 * (1 + fabs(tt)) || tt > next_step) kstep++;
    if (fabs(tt - next_out) <= 1e-12 * (1 + fabs(tt))) tt = next_out;
  }
  int bad = csv_writer_commit(&w, &err);
  if (bad) {
    diag_print(&err);
    status = EXIT_RUN_FAILED;
  }
  csv_free(&t);
  return status;
}
