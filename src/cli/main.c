// main.c - the sinew command: dispatch to subcommands.
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"

static const char usage[] =
    "usage: sinew <command> [options]\n"
    "\n"
    "Limbs driven by Virtual Muscle (Brown-Cheng-Loeb) musculotendon models.\n"
    "\n"
    "commands:\n"
    "  muscle MUSCLE.xml --drive DRIVE.csv [--dt S] [--out-dt S] [--out OUT.csv]\n"
    "        run one musculotendon unit from a drive file (excitation, path or fascicle length)\n"
    "  run LIMB.xml [--duration S] [--dt S] [--out-dt S] [--excitation EXC.csv] [--init J=DEG ...] [--out DIR]\n"
    "      [--movie] [--frames] [--fps N] [--size WxH] [--camera NAME]\n"
    "        simulate a limb (ODE) driven by its muscles; writes kinematics and muscle CSV and .sto\n"
    "  moment-arms LIMB.xml --joint J [--from DEG --to DEG --step DEG] [--set J2=DEG ...]\n"
    "        path lengths and moment arms over a joint's range, as CSV on stdout\n"
    "  replay LIMB.xml --kinematics JOINTS.csv [--excitation EXC.csv] [--fusimotor F.csv] [--out DIR]\n"
    "        prescribed joint angles -> fascicle kinematics, spindle and tendon organ afferents\n"
    "  spindle --drive DRIVE.csv [--dt S] [--out-dt S] [--out OUT.csv]\n"
    "        the Mileusnic 2006 spindle (Ia, II) driven by a fascicle-length table\n"
    "  still LIMB.xml [--set J=DEG ...] [--camera NAME] [--size WxH] --out FILE.png\n"
    "        render one pose off-screen to PNG\n"
    "  bench [muscle|arm|cat|render|spindle]\n"
    "        measure throughput; prints lines 'name value unit'\n"
    "\n"
    "Run 'sinew <command> --help' for a command's options. Exit status: 0 ok, 1 the run\n"
    "failed (numerical blow-up, write error), 2 bad input or usage.\n";

int cli_positive(const char* opt, const char* text, double* out) {
  char* end = NULL;
  double x = strtod(text, &end);
  if (end == text || *end != '\0' || !(x > 0.0) || x > 1e9) {
    fprintf(stderr, "sinew: %s must be a positive number, got '%s'\n", opt, text);
    return -1;
  }
  *out = x;
  return 0;
}

int cli_find_data(const char* rel, char* out, int size) {
  const char* roots[] = {".", SINEW_SOURCE_DIR, SINEW_DATA_DIR};
  for (size_t k = 0; k < sizeof roots / sizeof roots[0]; k++) {
    snprintf(out, (size_t)size, "%s/%s", roots[k], rel);
    if (access(out, R_OK) == 0) return 0;
  }
  snprintf(out, (size_t)size, "%s", rel);
  return -1;
}

int main(int argc, char** argv) {
  if (argc < 2) {
    fputs(usage, stderr);
    return EXIT_BAD_INPUT;
  }
  const char* cmd = argv[1];
  if (!strcmp(cmd, "--help") || !strcmp(cmd, "-h") || !strcmp(cmd, "help")) {
    fputs(usage, stdout);
    return 0;
  }
  if (!strcmp(cmd, "--version")) {
    printf("sinew %s\n", SINEW_VERSION);
    return 0;
  }
  if (!strcmp(cmd, "muscle")) return cmd_muscle(argc - 1, argv + 1);
  if (!strcmp(cmd, "bench")) return cmd_bench(argc - 1, argv + 1);
  if (!strcmp(cmd, "run")) return cmd_run(argc - 1, argv + 1);
  if (!strcmp(cmd, "moment-arms")) return cmd_moment_arms(argc - 1, argv + 1);
  if (!strcmp(cmd, "still")) return cmd_still(argc - 1, argv + 1);
  if (!strcmp(cmd, "spindle")) return cmd_spindle(argc - 1, argv + 1);
  if (!strcmp(cmd, "replay")) return cmd_replay(argc - 1, argv + 1);
  fprintf(stderr, "sinew: unknown command '%s'\n\n%s", cmd, usage);
  return EXIT_BAD_INPUT;
}
