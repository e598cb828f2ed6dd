// cmd_spindle.c - sinew spindle: the Mileusnic 2006 spindle driven by a fascicle-length table.
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "cli.h"
#include "csv.h"
#include "limb_inputs.h"
#include "spindle.h"
#include "stage.h"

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
  if (cli_check_steps("spindle", dt, out_dt, 0.0, 1, NULL, NULL)) return EXIT_BAD_INPUT;
  diag err = {0};
  csv_table t;
  int loaded = csv_load_poll(drive_path, &t, cli_csv_poll(), &err);
  if (loaded) {
    if (loaded == CSV_STOPPED) return cli_interrupted_exit("spindle");
    diag_print(&err);
    return EXIT_BAD_INPUT;
  }
  spindle_drive dr;
  if (spindle_drive_resolve(&t, &dr, &err)) {
    diag_print(&err);
    csv_free(&t);
    return EXIT_BAD_INPUT;
  }
  const int cl = dr.col_l, cv = dr.col_v, ca = dr.col_a, cd = dr.col_gd, cs = dr.col_gs;
  const double t0 = csv_at(&t, 0, 0), t_end = csv_at(&t, t.nrow - 1, 0), hsm = 5e-3;
  if (cli_check_steps("spindle", dt, out_dt, t_end - t0, 1, NULL, NULL)) {
    csv_free(&t);
    return EXIT_BAD_INPUT;
  }
  int status = 0;
  out_stage* st = out_stage_new();
  csv_writer w;
  if (!st || csv_writer_open(&w, st, out_path, &err)) {
    // a signal while blocked opening a FIFO (EINTR) is the stop it asked for
    int rc = cli_interrupted() ? cli_interrupted_exit("spindle") : st ? EXIT_BAD_INPUT : EXIT_RUN_FAILED;
    if (st && !cli_interrupted()) diag_print(&err);
    out_stage_free(st);
    csv_free(&t);
    return rc;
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
  spindle_equilibrium(&p, csv_at(&t, 0, cl), cd >= 0 ? csv_at(&t, 0, cd) : 0, cs >= 0 ? csv_at(&t, 0, cs) : 0, &s, &o);
  // times are kept relative to t0 (tau), so that a drive in Unix-epoch seconds keeps its
  // step and row times apart; rows print t0 + tau
  const double span = t_end - t0;
  long nout = (long)floor(span / out_dt + 1e-9) + 1, kout = 0, kstep = 0;
  int r = 0, cursor = 0;  // r: the row segment of the step loop; cursor: for interpolation
  double tau = 0.0;
#define SAME(a, b) (fabs((a) - (b)) <= 1e-12 * (1 + fabs(a)))
  for (;;) {
    if (kout < nout && fabs(tau - (double)kout * out_dt) <= 1e-9 * (1 + tau)) {
      double tt = t0 + tau;
      double l = lerp_col(&t, cl, tt, &cursor), v, a;
      if (cv >= 0) {
        v = lerp_col(&t, cv, tt, &cursor);
        a = lerp_col(&t, ca, tt, &cursor);
      } else {
        double lp = lerp_col(&t, cl, tt + hsm, &cursor), lm = lerp_col(&t, cl, tt - hsm, &cursor);
        v = (lp - lm) / (2 * hsm);
        a = (lp - 2 * l + lm) / (hsm * hsm);
      }
      double row[6] = {t0 + (double)kout * out_dt, l, v, a, o.ia, o.ii};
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
    if ((kstep & 4095) == 0 && cli_interrupted()) {
      status = cli_interrupted_exit("spindle");
      break;
    }
    double next_step = (double)(kstep + 1) * dt, next_out = (double)kout * out_dt;
    while (r + 1 < t.nrow && csv_at(&t, r + 1, 0) - t0 <= tau + 1e-12) r++;
    double next_row = r + 1 < t.nrow ? csv_at(&t, r + 1, 0) - t0 : span;
    double tn = fmin(fmin(next_step, next_out), next_row);
    if (tn > tau) {
      spindle_step(&p, &s, lerp_col(&t, cl, t0 + tn, &cursor), lerp_col(&t, cd, t0 + tn, &cursor),
                   lerp_col(&t, cs, t0 + tn, &cursor), tn - tau, &o);
      tau = tn;
    }
    if (SAME(tau, next_step) || tau > next_step) kstep++;
    if (SAME(tau, next_out)) tau = next_out;
  }
#undef SAME
  if (status == 0 && (csv_writer_close(&w, &err) || out_stage_commit(st, &err))) {
    diag_print(&err);
    status = EXIT_RUN_FAILED;
  }
  csv_writer_close(&w, &err);
  out_stage_free(st);
  csv_free(&t);
  return status;
}
