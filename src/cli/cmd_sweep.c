// cmd_sweep.c - sinew sweep: option parsing, then the library's sinew_sweep (src/api/sweep.c).
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "sinew/sinew.h"

static const char help[] =
    "usage: sinew sweep LIMB.xml --params SWEEP.csv [--jobs N] [--summary LIST] --out DIR\n"
    "                   [sinew run's options]\n"
    "\n"
    "One sinew run per row of SWEEP.csv, into DIR/run_0000/, DIR/run_0001/, ..., and\n"
    "DIR/sweep.csv with one row per run: its parameters, its exit status, the final joint\n"
    "angles <joint>.q_final [rad] and the peak tendon forces <muscle>.force_peak [N].\n"
    "SWEEP.csv: a header of override keys (<muscle>.<attr>, <muscle>.fibers.<type>.<attr>,\n"
    "<joint>.<attr>, <body>.<attr>) and the optional columns excitation, reflex, perturb,\n"
    "fusimotor (file names; empty: the command line's) and init.<joint> (deg); one row per run.\n"
    "A row's values win over the command line's (<joint>.init over --init, init.<joint> over\n"
    "both). One sweep at a time per DIR (a busy DIR: exit 2).\n"
    "  --jobs N   runs at once (default 1), each on its own thread\n"
    "  --summary LIST  sweep.csv's metrics, over every instant of each run (default\n"
    "             q_final,force_peak): q_final, excursion (max - min of q) per joint [rad];\n"
    "             force_peak, force_mean [N], ia_mean, ib_mean [pps] per muscle\n"
    "Every other option is sinew run's and applies to every run (see sinew run --help).\n";

// called under the sweep's lock, from whichever thread is running
typedef struct {
  int tty, shown;
} sweep_progress;

static int poll_sweep(int done, int total, void* user) {
  sweep_progress* p = user;
  if (p->tty && done != p->shown) {
    fprintf(stderr, "\rsinew sweep: %d / %d runs done", done, total);
    p->shown = done;
  }
  return cli_interrupted();
}

int cmd_sweep(int argc, char** argv) {
  enum { OPT_PARAMS = 1000, OPT_JOBS, OPT_SUMMARY };
  static const struct option extra[] = {{"params", required_argument, 0, OPT_PARAMS},
                                        {"jobs", required_argument, 0, OPT_JOBS},
                                        {"summary", required_argument, 0, OPT_SUMMARY}};
  // sinew run's table with --params, --jobs and --summary in front
  size_t nrun = 0;
  while (cli_run_long_options[nrun].name) nrun++;
  const size_t nextra = sizeof extra / sizeof extra[0];
  struct option* opts = calloc(nrun + nextra + 1, sizeof *opts);
  if (!opts) return EXIT_RUN_FAILED;
  memcpy(opts, extra, sizeof extra);
  memcpy(opts + nextra, cli_run_long_options, (nrun + 1) * sizeof *opts);
  cli_run_args a;
  cli_run_args_init(&a);
  const char* params = NULL;
  const char* summary = NULL;
  long jobs = 1;
  int status = EXIT_BAD_INPUT;
  optind = 1;
  int c;
  while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
    if (c == 'h') {
      fputs(help, stdout);
      free(opts);
      return 0;
    }
    if (c == OPT_PARAMS) {
      params = optarg;
      continue;
    }
    if (c == OPT_SUMMARY) {
      summary = optarg;
      continue;
    }
    if (c == OPT_JOBS) {
      char* end;
      jobs = strtol(optarg, &end, 10);
      if (end == optarg || *end || jobs < 1 || jobs > 256) {
        fprintf(stderr, "sinew sweep: --jobs takes 1..256, got '%s'\n", optarg);
        free(opts);
        return EXIT_BAD_INPUT;
      }
      continue;
    }
    int rc = cli_run_arg(&a, c, optarg);
    if (rc) {
      if (rc > 0) fputs(help, stderr);
      free(opts);
      return EXIT_BAD_INPUT;
    }
  }
  free(opts);
  if (optind != argc - 1 || !params) {
    fputs(!params ? "sinew sweep: missing --params SWEEP.csv\n" : "sinew sweep: give one LIMB.xml\n", stderr);
    fputs(help, stderr);
    return EXIT_BAD_INPUT;
  }
  sinew_error err = {0};
  sinew_model* m = sinew_load_overrides(argv[optind], a.params.key, a.params.value, a.params.n, &err);
  if (!m) {
    cli_print_error(&err);
    return EXIT_BAD_INPUT;
  }
  if (cli_run_args_finish(&a, "sweep", m)) goto done;
  sweep_progress pr = {isatty(STDERR_FILENO), -1};
  sinew_sweep_options so = {.limb = argv[optind], .params_csv = params, .out_dir = a.o.out_dir, .jobs = (int)jobs,
                            .param_keys = a.params.key, .param_values = a.params.value, .n_params = a.params.n,
                            .run = a.o, .poll = poll_sweep, .user = &pr};
  // the initial angles: the command line's --init where given (a row's <joint>.init and
  // init.<joint> win)
  so.run.q0 = a.ninit ? a.q : NULL;
  so.summary = summary;
  sinew_sweep_result res;
  int rc = sinew_sweep(&so, &res, &err);
  if (pr.tty) fputs("\r\033[K", stderr);
  if (rc == 3) {
    status = cli_interrupted_exit("sweep");
    fprintf(stderr, "sinew sweep: the runs finished before the signal are kept in %s/ (no sweep.csv)\n", a.o.out_dir);
  } else if (rc) {
    cli_print_error(&err);
    status = rc == 1 ? EXIT_RUN_FAILED : EXIT_BAD_INPUT;
  } else {
    fprintf(stderr, "sinew sweep: %d runs, %d done, %d failed -> %s/ (run_NNNN/, sweep.csv)\n", res.runs, res.ok,
            res.failed, a.o.out_dir);
    if (res.failed) {
      fprintf(stderr, "sinew sweep: run %d failed: ", res.first_failed);
      cli_print_error(&err);
    }
    status = res.failed ? EXIT_RUN_FAILED : 0;
  }
done:
  cli_run_args_free(&a);
  sinew_model_free(m);
  return status;
}
