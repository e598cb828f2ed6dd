// cmd_moment_arms.c - sinew moment-arms: path lengths and moment arms r = -dL/dq over a joint.
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "limb.h"

static const char help[] =
    "usage: sinew moment-arms LIMB.xml --joint J [--from DEG --to DEG --step DEG] [--set J2=DEG ...]\n"
    "\n"
    "Prints CSV: angle_deg, then <muscle>.lmt [m] and <muscle>.r [m] (r = -dL/dq, analytic) for\n"
    "every muscle that spans J. The range defaults to the joint's; other joints stay at 0\n"
    "unless --set gives them a value (repeatable). Angles are the model's named coordinates.\n"
    "  --step DEG  default 1\n";

int cmd_moment_arms(int argc, char** argv) {
  static const struct option opts[] = {{"joint", required_argument, 0, 'j'}, {"from", required_argument, 0, 'f'},
                                       {"to", required_argument, 0, 't'},    {"step", required_argument, 0, 's'},
                                       {"set", required_argument, 0, 'S'},   {"help", no_argument, 0, 'h'},
                                       {0, 0, 0, 0}};
  const char* joint = NULL;
  const char *from_s = NULL, *to_s = NULL;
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
      case 's': if (cli_positive("--step", optarg, &step)) return EXIT_BAD_INPUT; break;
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
  limb_model* m = cli_load_limb(argv[optind]);
  if (!m) return EXIT_BAD_INPUT;
  int status = 0;
  double* q = calloc((size_t)m->njoint, sizeof *q);
  double* qd = calloc((size_t)m->njoint, sizeof *qd);
  limb_kin* k = limb_kin_new(m);
  limb_path* p = limb_path_new(m);
  int j = limb_joint(m, joint);
  if (j < 0) {
    fprintf(stderr, "sinew moment-arms: %s has no joint '%s'\n", argv[optind], joint);
    status = EXIT_BAD_INPUT;
    goto done;
  }
  for (int s = 0; s < nset; s++)
    if (cli_joint_setting(m, "--set", sets[s], q)) {
      status = EXIT_BAD_INPUT;
      goto done;
    }
  double lo = m->joint_lo[j] / CLI_DEG, hi = m->joint_hi[j] / CLI_DEG;
  double from = lo, to = hi;
  char* end;
  if (from_s && (from = strtod(from_s, &end), *end || end == from_s)) { fputs("sinew moment-arms: --from takes degrees\n", stderr); status = EXIT_BAD_INPUT; goto done; }
  if (to_s && (to = strtod(to_s, &end), *end || end == to_s)) { fputs("sinew moment-arms: --to takes degrees\n", stderr); status = EXIT_BAD_INPUT; goto done; }
  if (from < lo - 1e-9 || to > hi + 1e-9 || from > to) {
    fprintf(stderr, "sinew moment-arms: --from %g --to %g must lie within %s's range [%g, %g] deg, from <= to\n", from, to,
            joint, lo, hi);
    status = EXIT_BAD_INPUT;
    goto done;
  }
  printf("angle_deg");
  for (int i = 0; i < m->nmuscle; i++)
    if (limb_spans(m, i, j)) printf(",%s.lmt,%s.r", m->muscle_name[i], m->muscle_name[i]);
  putchar('\n');
  qd[j] = 1.0;  // unit rate of J: the path velocity is dL/dq
  long n = (long)((to - from) / step + 1e-9);
  for (long s = 0; s <= n; s++) {
    double deg = from + (double)s * step;
    q[j] = deg * CLI_DEG;
    limb_forward(m, q, qd, k);
    limb_path_eval(m, k, p);
    printf("%.10g", deg);
    for (int i = 0; i < m->nmuscle; i++)
      if (limb_spans(m, i, j)) printf(",%.10g,%.10g", p->lmt[i], -p->vmt[i]);
    putchar('\n');
  }
done:
  free(q);
  free(qd);
  limb_kin_free(k);
  limb_path_free(p);
  limb_free(m);
  return status;
}
