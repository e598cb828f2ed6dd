// cmd_muscle.c - sinew muscle: one musculotendon unit driven from a CSV table.
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"

static const char help[] =
    "usage: sinew muscle MUSCLE.xml --drive DRIVE.csv [--dt S] [--out-dt S] [--out OUT.csv]\n"
    "\n"
    "DRIVE.csv: column t [s], one activation input (u | fes_amp,fes_rate | fenv) and one\n"
    "length input (lmt: path [m] | lce: fascicle clamped [m]), linearly interpolated.\n"
    "  --dt S      integration step (default 0.001); drive rows inside a step split it\n"
    "  --out-dt S  output interval (default 0.001)\n"
    "  --out FILE  output CSV (default: stdout), written atomically\n";

// the progress line, on a terminal; printed once the drive has loaded (fraction > 0)
typedef struct progress_line {
  int shown;
} progress_line;

static int tty_progress(double f, void* user) {
  progress_line* p = user;
  if (f > 0 || p->shown) {
    fprintf(stderr, "\rsinew muscle: %3.0f%%", 100.0 * f);
    fflush(stderr);
    p->shown = 1;
  }
  return cli_interrupted();
}

int cmd_muscle(int argc, char** argv) {
  cli_drive_args args = {.dt = 1e-3, .out_dt = 1e-3};
  int parsed = cli_parse_drive_args(argc, argv, help, &args);
  if (parsed) return parsed > 0 ? 0 : EXIT_BAD_INPUT;
  const int first = args.first;
  if (first != argc - 1 || !args.drive) {
    fputs(first == argc ? "sinew muscle: missing MUSCLE.xml\n" : !args.drive ? "sinew muscle: missing --drive\n"
                                                                        : "sinew muscle: one muscle file only\n", stderr);
    fputs(help, stderr);
    return EXIT_BAD_INPUT;
  }
  if (cli_check_steps("muscle", args.dt, args.out_dt, 0.0, 1, NULL, NULL)) return EXIT_BAD_INPUT;
  const int tty = isatty(STDERR_FILENO);
  progress_line line = {0};
  sinew_muscle_run_options o = {.muscle = argv[first], .drive = args.drive, .dt = args.dt, .out_dt = args.out_dt,
                                .out = args.out, .progress = tty ? tty_progress : cli_poll_interrupted, .user = &line,
                                .path = cli_vm_path_name()};
  sinew_muscle_run_result res;
  sinew_error err = {0};
  int rc = sinew_muscle_run(&o, &res, &err);
  if (line.shown) fputs(rc == 1 ? "\n" : "\r", stderr);
  // a failure after a signal (EINTR while blocked opening an output FIFO) is its stop
  if (rc == 3 || (rc && cli_interrupted())) return cli_interrupted_exit("muscle");
  if (rc) {
    cli_print_error(&err);
    return rc == 2 ? EXIT_BAD_INPUT : EXIT_RUN_FAILED;
  }
  if (args.out)
    fprintf(stderr, "sinew muscle: %s: %.6g s simulated, F0 %.6g N, L_max %.6g L0 -> %s\n", res.name, res.span, res.f0,
            res.lmax, args.out);
  return 0;
}
