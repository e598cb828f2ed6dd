// cmd_moment_arms.c - sinew moment-arms: path lengths and moment arms r = -dL/dq over a joint.
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

// the most rows one table may have (1e6: a millidegree over the widest range)
#define MAX_ROWS 1000000

static const char help[] =
    "usage: sinew moment-arms LIMB.xml --joint J [--from DEG --to DEG --step DEG] [--set J2=DEG ...]\n"
    "\n"
    "Prints CSV: angle_deg, then <muscle>.lmt [m] and <muscle>.r [m] (r = -dL/dq, analytic) for\n"
    "every muscle that spans J. The range defaults to the joint's; other joints stay at 0\n"
    "unless --set gives them a value (repeatable). Angles are the model's named coordinates.\n"
    "  --step DEG  default 1 (a slide's positions in metres, default step 0.01)\n";

int cmd_moment_arms(int argc, char** argv) {
  static const struct option opts[] = {{"joint", required_argument, 0, 'j'}, {"from", required_argument, 0, 'f'},
                                       {"to", required_argument, 0, 't'},    {"step", required_argument, 0, 's'},
                                       {"set", required_argument, 0, 'S'},   {"help", no_argument, 0, 'h'},
                                       {0, 0, 0, 0}};
  const char* joint = NULL;
  const char *from_s = NULL, *to_s = NULL, *step_s = NULL;
  double step = 1.0;
  const char* sets[64];
  int nset = 0;
  optind = 1;
  int c;
  while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
    switch (c) {
      case 'j': joint = optarg; break;
      case 'f': from_s = optarg; break;
      case 't': to_s = optarg; break;
      case 's':
        step_s = optarg;
        if (cli_positive("--step", optarg, &step)) return EXIT_BAD_INPUT;
        break;
      case 'S':
        if (nset == 64) { fputs("sinew moment-arms: at most 64 --set\n", stderr); return EXIT_BAD_INPUT; }
        sets[nset++] = optarg;
        break;
      case 'h': fputs(help, stdout); return 0;
      default: fputs(help, stderr); return EXIT_BAD_INPUT;
    }
  }
  if (optind != argc - 1 || !joint) {
    fputs(!joint ? "sinew moment-arms: missing --joint\n" : "sinew moment-arms: give one LIMB.xml\n", stderr);
    fputs(help, stderr);
    return EXIT_BAD_INPUT;
  }
  sinew_model* m = cli_load_limb(argv[optind]);
  if (!m) return EXIT_BAD_INPUT;
  int status = 0;
  const int nj = sinew_model_count(m, SINEW_JOINT), nm = sinew_model_count(m, SINEW_MUSCLE);
  double* q = calloc((size_t)nj + 2 * (size_t)nm + 1, sizeof *q);
  double *lmt = q + nj, *arm = lmt + nm;
  sinew_error err = {0};
  if (!q) {
    fputs("sinew moment-arms: out of memory\n", stderr);
    status = EXIT_RUN_FAILED;
    goto done;
  }
  int j = sinew_model_index(m, SINEW_JOINT, joint);
  if (j < 0) {
    fprintf(stderr, "sinew moment-arms: %s has no joint '%s'\n", argv[optind], joint);
    status = EXIT_BAD_INPUT;
    goto done;
  }
  for (int s = 0; s < nset; s++)
    if (cli_joint_angle(m, "--set", sets[s], q)) {
      status = EXIT_BAD_INPUT;
      goto done;
    }
  // a slide (a support's pelvis_x, pelvis_y) in metres, a hinge in degrees
  const int slide = sinew_joint_is_slide(m, j) == 1;
  const double unit = slide ? 1.0 : CLI_DEG;
  const char* uname = slide ? "m" : "deg";
  if (slide && !step_s) step = 0.01;
  double lo, hi;
  sinew_joint_range(m, j, &lo, &hi, NULL);
  lo /= unit;
  hi /= unit;
  double from = lo, to = hi;
  if ((from_s && cli_number("--from", from_s, lo - 1e-9, hi + 1e-9, &from)) ||
      (to_s && cli_number("--to", to_s, lo - 1e-9, hi + 1e-9, &to))) {
    fprintf(stderr, "sinew moment-arms: --from and --to are %s within %s's range [%.17g, %.17g]\n",
            slide ? "metres" : "degrees", joint, lo, hi);
    status = EXIT_BAD_INPUT;
    goto done;
  }
  if (from > to) {
    fprintf(stderr, "sinew moment-arms: --from %.17g must not be above --to %.17g\n", from, to);
    status = EXIT_BAD_INPUT;
    goto done;
  }
  // a bounded table: a tiny --step would otherwise print without end
  if ((to - from) / step > MAX_ROWS) {
    fprintf(stderr, "sinew moment-arms: --step %.17g %s gives %.3g rows from %.17g to %.17g %s; at most %d\n", step,
            uname, (to - from) / step + 1, from, to, uname, MAX_ROWS);
    status = EXIT_BAD_INPUT;
    goto done;
  }
  printf(slide ? "position_m" : "angle_deg");
  for (int i = 0; i < nm; i++)
    if (sinew_muscle_spans(m, i, j) == 1) {
      const char* name = sinew_model_name(m, SINEW_MUSCLE, i);
      printf(",%s.lmt,%s.r", name, name);
    }
  putchar('\n');
  long n = (long)((to - from) / step + 1e-9);
  for (long s = 0; s <= n; s++) {
    double deg = from + (double)s * step;
    q[j] = deg * unit;
    if (sinew_moment_arms_about(m, q, j, lmt, arm, &err)) {
      cli_print_error(&err);
      status = EXIT_RUN_FAILED;
      goto done;
    }
    char b[40];
    sinew_format_double(b, sizeof b, deg);
    fputs(b, stdout);
    for (int i = 0; i < nm; i++)
      if (sinew_muscle_spans(m, i, j) == 1) {
        sinew_format_double(b, sizeof b, lmt[i]);
        printf(",%s", b);
        sinew_format_double(b, sizeof b, arm[i]);
        printf(",%s", b);
      }
    putchar('\n');
  }
done:
  free(q);
  sinew_model_free(m);
  return status;
}
