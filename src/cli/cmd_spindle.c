// cmd_spindle.c - sinew spindle: the Mileusnic 2006 spindle driven by a fascicle-length table.
#include <stdio.h>

#include "cli.h"

static const char help[] =
    "usage: sinew spindle --drive DRIVE.csv [--dt S] [--out-dt S] [--out OUT.csv]\n"
    "\n"
    "DRIVE.csv: t [s], l (fascicle length, L0), optional v [L0/s] and a [L0/s^2], optional\n"
    "gamma_dynamic and gamma_static [pps] (0 when absent); linearly interpolated. Rows inside a\n"
    "step split it. Without v and a, they are taken from the interpolated l by central\n"
    "differences over +-5 ms. The spindle starts at its static equilibrium at the first row.\n"
    "OUT.csv: t,l,v,a,ia,ii, then per fibre (bag1, bag2, chain) act, tension, x (polar-region\n"
    "length), ap_pri, and ap_sec for bag2 and chain.\n";

int cmd_spindle(int argc, char** argv) {
  cli_drive_args args = {.dt = 1e-3, .out_dt = 1e-3};
  int parsed = cli_parse_drive_args(argc, argv, help, &args);
  if (parsed) return parsed > 0 ? 0 : EXIT_BAD_INPUT;
  if (!args.drive || args.first != argc) {
    fputs("sinew spindle: missing --drive\n", stderr);
    fputs(help, stderr);
    return EXIT_BAD_INPUT;
  }
  if (cli_check_steps("spindle", args.dt, args.out_dt, 0.0, 1, NULL, NULL)) return EXIT_BAD_INPUT;
  sinew_spindle_run_options o = {.drive = args.drive, .dt = args.dt, .out_dt = args.out_dt, .out = args.out,
                                 .progress = cli_poll_interrupted};
  sinew_error err = {0};
  int rc = sinew_spindle_run(&o, NULL, &err);
  // a failure after a signal (EINTR while blocked opening an output FIFO) is its stop
  if (rc == 3 || (rc && cli_interrupted())) return cli_interrupted_exit("spindle");
  if (rc) {
    cli_print_error(&err);
    return rc == 2 ? EXIT_BAD_INPUT : EXIT_RUN_FAILED;
  }
  return 0;
}
