// cmd_muscle.c - sinew muscle: one musculotendon unit driven from a CSV table.
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "csv.h"
#include "muscle_load.h"
#include "muscle_run.h"

static const char help[] =
    "usage: sinew muscle MUSCLE.xml --drive DRIVE.csv [--dt S] [--out-dt S] [--out OUT.csv]\n"
    "\n"
    "DRIVE.csv: column t [s], one activation input (u | fes_amp,fes_rate | fenv) and one\n"
    "length input (lmt: path [m] | lce: fascicle clamped [m]), linearly interpolated.\n"
    "  --dt S      integration step (default 0.001); drive rows inside a step split it\n"
    "  --out-dt S  output interval (default 0.001)\n"
    "  --out FILE  output CSV (default: stdout), written atomically\n";

static void progress(double f) {
  fprintf(stderr, "\rsinew muscle: %3.0f%%", 100.0 * f);
  fflush(stderr);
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
  if (dt > 0.1 || out_dt < dt * 0.999999) {
    fprintf(stderr, "sinew muscle: --dt must be at most 0.1 s and --out-dt at least --dt\n");
    return EXIT_BAD_INPUT;
  }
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
  if (csv_load(drive_path, &drive, &err)) {
    diag_print(&err);
    vm_model_free(m);
    return EXIT_BAD_INPUT;
  }
  if (muscle_drive_resolve(&drive, m, 0, &dr, &err)) {
    diag_print(&err);
    csv_free(&drive);
    vm_model_free(m);
    return EXIT_BAD_INPUT;
  }
  csv_writer w;
  int status = 0;
  if (csv_writer_open(&w, out_path, &err)) {
    diag_print(&err);
    status = EXIT_BAD_INPUT;
  } else {
    int tty = isatty(STDERR_FILENO);
    if (muscle_run(m, 0, name, &dr, dt, out_dt, &w, &err, tty ? progress : NULL)) {
      if (tty) fputc('\n', stderr);
      diag_print(&err);
      csv_writer_abort(&w);
      status = EXIT_RUN_FAILED;
    } else {
      if (tty) fputs("\r", stderr);
      if (csv_writer_commit(&w, &err)) {
        diag_print(&err);
        status = EXIT_RUN_FAILED;
      } else if (out_path) {
        fprintf(stderr, "sinew muscle: %s: %.6g s simulated, F0 %.6g N, L_max %.6g L0 -> %s\n", name,
                csv_at(&drive, drive.nrow - 1, dr.col_t) - csv_at(&drive, 0, dr.col_t), m->f0[0], m->lmax[0], out_path);
      }
    }
  }
  csv_free(&drive);
  vm_model_free(m);
  return status;
}
