// cmd_muscle.c - sinew muscle: one musculotendon unit driven from a CSV table.
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "csv.h"
#include "muscle_load.h"
#include "muscle_run.h"
#include "stage.h"

static const char help[] =
    "usage: sinew muscle MUSCLE.xml --drive DRIVE.csv [--dt S] [--out-dt S] [--out OUT.csv]\n"
    "\n"
    "DRIVE.csv: column t [s], one activation input (u | fes_amp,fes_rate | fenv) and one\n"
    "length input (lmt: path [m] | lce: fascicle clamped [m]), linearly interpolated.\n"
    "  --dt S      integration step (default 0.001); drive rows inside a step split it\n"
    "  --out-dt S  output interval (default 0.001)\n"
    "  --out FILE  output CSV (default: stdout), written atomically\n";

static int tty_progress(double f) {
  fprintf(stderr, "\rsinew muscle: %3.0f%%", 100.0 * f);
  fflush(stderr);
  return cli_interrupted();
}

static int quiet_progress(double f) {
  (void)f;
  return cli_interrupted();
}

int cmd_muscle(int argc, char** argv) {
  cli_drive_args args = {.dt = 1e-3, .out_dt = 1e-3};
  int parsed = cli_parse_drive_args(argc, argv, help, &args);
  if (parsed) return parsed > 0 ? 0 : EXIT_BAD_INPUT;
  const char *drive_path = args.drive, *out_path = args.out;
  const double dt = args.dt, out_dt = args.out_dt;
  const int first = args.first;
  if (first != argc - 1 || !drive_path) {
    fputs(first == argc ? "sinew muscle: missing MUSCLE.xml\n" : !drive_path ? "sinew muscle: missing --drive\n"
                                                                        : "sinew muscle: one muscle file only\n", stderr);
    fputs(help, stderr);
    return EXIT_BAD_INPUT;
  }
  if (cli_check_steps("muscle", dt, out_dt, 0.0, 1, NULL, NULL)) return EXIT_BAD_INPUT;
  diag err = {0};
  fibre_table table;  // a few kB, on the stack: no state outlives the command
  vm_muscle_spec spec;
  char name[MUSCLE_NAME_MAX];
  if (muscle_file_load(argv[first], &table, &spec, name, &err)) {
    diag_print(&err);
    return EXIT_BAD_INPUT;
  }
  vm_error ve;
  vm_model* m = vm_model_new(table.type, table.ntype, &table.passive, &spec, 1, &ve);
  if (!m) {  // muscle_file_load already ran the same checks
    fprintf(stderr, "sinew: %s: %s\n", argv[first], ve.msg);
    return EXIT_BAD_INPUT;
  }
  csv_table drive;
  muscle_drive dr;
  int loaded = csv_load_poll(drive_path, &drive, cli_csv_poll(), &err);
  if (loaded) {
    vm_model_free(m);
    if (loaded == CSV_STOPPED) return cli_interrupted_exit("muscle");
    diag_print(&err);
    return EXIT_BAD_INPUT;
  }
  int status = 0;
  double span = 0;
  if (muscle_drive_resolve(&drive, m, 0, &dr, &err)) {
    diag_print(&err);
    status = EXIT_BAD_INPUT;
  } else {
    span = csv_at(&drive, drive.nrow - 1, dr.col_t) - csv_at(&drive, 0, dr.col_t);
    if (cli_check_steps("muscle", dt, out_dt, span, 1, NULL, NULL)) status = EXIT_BAD_INPUT;
  }
  out_stage* st = status ? NULL : out_stage_new();
  csv_writer w;
  if (status == 0 && (!st || csv_writer_open(&w, st, out_path, &err))) {
    // a signal while blocked opening a FIFO (EINTR) is the stop it asked for
    if (cli_interrupted()) {
      status = cli_interrupted_exit("muscle");
    } else {
      if (st) diag_print(&err);
      status = st ? EXIT_BAD_INPUT : EXIT_RUN_FAILED;
    }
  } else if (status == 0) {
    int tty = isatty(STDERR_FILENO);
    int rc = muscle_run(m, 0, name, &dr, dt, out_dt, cli_vm_path(), &w, &err, tty ? tty_progress : quiet_progress);
    if (tty) fputs(rc == 1 ? "\n" : "\r", stderr);
    if (rc == 2) {
      status = cli_interrupted_exit("muscle");
    } else if (rc) {
      diag_print(&err);
      status = EXIT_RUN_FAILED;
    } else if (csv_writer_close(&w, &err) || out_stage_commit(st, &err)) {
      diag_print(&err);
      status = EXIT_RUN_FAILED;
    } else if (out_path) {
      fprintf(stderr, "sinew muscle: %s: %.6g s simulated, F0 %.6g N, L_max %.6g L0 -> %s\n", name, span, m->f0[0],
              m->lmax[0], out_path);
    }
    csv_writer_close(&w, &err);
  }
  out_stage_free(st);
  csv_free(&drive);
  vm_model_free(m);
  return status;
}
