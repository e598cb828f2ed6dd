// main.c - the sinew command: dispatch to subcommands.
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "sinew/vm.h"

static const char usage[] =
    "usage: sinew <command> [options]\n"
    "\n"
    "Limbs driven by Virtual Muscle (Brown-Cheng-Loeb) musculotendon models.\n"
    "\n"
    "commands:\n"
    "  muscle MUSCLE.xml --drive DRIVE.csv [--dt S] [--out-dt S] [--out OUT.csv]\n"
    "        run one musculotendon unit from a drive file (excitation, path or fascicle length)\n"
    "  run LIMB.xml [--duration S] [--dt S] [--out-dt S] [--excitation EXC.csv] [--init J=DEG ...] [--out DIR]\n"
    "      [--fusimotor F.csv] [--reflex REFLEX.xml] [--perturb PERTURB.csv] [--set-param KEY=VALUE ...]\n"
    "      [--movie] [--frames] [--fps N] [--size WxH] [--camera NAME]\n"
    "        simulate a limb (ODE) driven by its muscles; writes kinematics and muscle CSV and .sto\n"
    "  hold LIMB.xml --pose J=DEG ... --out FILE.csv [--cocontraction C] [--torque J=NM ...]\n"
    "        the constant excitations that hold a pose (static optimisation, VM steady state)\n"
    "  moment-arms LIMB.xml --joint J [--from DEG --to DEG --step DEG] [--set J2=DEG ...]\n"
    "        path lengths and moment arms over a joint's range, as CSV on stdout\n"
    "  replay LIMB.xml --kinematics JOINTS.csv [--excitation EXC.csv] [--fusimotor F.csv] [--out DIR]\n"
    "        prescribed joint angles -> fascicle kinematics, spindle and tendon organ afferents\n"
    "  sweep LIMB.xml --params SWEEP.csv [--jobs N] --out DIR [run's options]\n"
    "        one run per row of SWEEP.csv (overrides, tables, initial angles), on N threads\n"
    "  spindle --drive DRIVE.csv [--dt S] [--out-dt S] [--out OUT.csv]\n"
    "        the Mileusnic 2006 spindle (Ia, II) driven by a fascicle-length table\n"
    "  still LIMB.xml [--set J=DEG ...] [--camera NAME] [--size WxH] --out FILE.png\n"
    "        render one pose off-screen to PNG\n"
    "  import-osim MODEL.osim --out LIMB.xml [--planar] [--fiber-types F.csv] [--report R.md] [--skip-unsupported]\n"
    "              [--range COORD:LO:HI ...]\n"
    "        an OpenSim 4.0 model to a limb file (bodies, hinges, muscle paths, cylinder and ellipsoid wraps)\n"
    "  bench [muscle|arm|cat|render|spindle|output ...]\n"
    "        measure throughput (runs sinew-bench, beside sinew); prints lines 'name value unit'\n"
    "  paths\n"
    "        the muscle core's implementations (scalar, SIMD lanes) and which this CPU runs;\n"
    "        SINEW_VM_PATH=NAME forces one (every path gives the same bits)\n"
    "\n"
    "Run 'sinew <command> --help' for a command's options. Exit status: 0 ok, 1 the run\n"
    "failed (numerical blow-up, write error), 2 bad input or usage, 130/143 stopped by\n"
    "SIGINT/SIGTERM (nothing written).\n";

int cli_positive(const char* opt, const char* text, double* out) {
  char* end = NULL;
  double x = strtod(text, &end);
  if (end == text || *end != '\0' || !isfinite(x) || !(x > 0.0) || x > 1e9) {
    fprintf(stderr, "sinew: %s must be a positive number (at most 1e9), got '%s'\n", opt, text);
    return -1;
  }
  *out = x;
  return 0;
}

int cli_number(const char* opt, const char* text, double lo, double hi, double* out) {
  char* end = NULL;
  double x = strtod(text, &end);
  if (end == text || *end != '\0' || !isfinite(x)) {
    fprintf(stderr, "sinew: %s must be a finite number, got '%s'\n", opt, text);
    return -1;
  }
  if (!(x >= lo && x <= hi)) {
    fprintf(stderr, "sinew: %s = %s is outside [%.17g, %.17g]\n", opt, text, lo, hi);
    return -1;
  }
  *out = x;
  return 0;
}

int cli_check_steps(const char* cmd, double dt, double out_dt, double span, int any_out_dt, long* nsteps,
                    long* out_every) {
  sinew_error err;
  if (sinew_check_steps(dt, out_dt, span, any_out_dt, nsteps, out_every, &err) == 0) return 0;
  fprintf(stderr, "sinew %s: %s\n", cmd, err.msg);
  return -1;
}

// the one piece of process-wide state: what a signal handler may touch
static volatile sig_atomic_t stop_signal;

static void on_stop_signal(int sig) { stop_signal = sig; }

void cli_signals_install(void) {
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: a blocked write returns, and the loop sees the flag
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  signal(SIGPIPE, SIG_IGN);
}

int cli_interrupted(void) { return stop_signal; }

int cli_poll_interrupted(double fraction, void* user) {
  (void)fraction;
  (void)user;
  return stop_signal;
}

void cli_print_error(const sinew_error* err) { sinew_print_error(err); }

int cli_interrupted_exit(const char* cmd) {
  int sig = stop_signal;
  fprintf(stderr, "\nsinew %s: stopped by %s; the outputs in progress were removed\n", cmd,
          sig == SIGINT ? "SIGINT" : "SIGTERM");
  return 128 + sig;
}


// SINEW_VM_PATH, read and checked once here, before any command, and passed to the library as
// an argument (sinew_options' path and the experiments'; vm_data_set_path): the library
// reads no environment. Set once, read only after.
static const char* vm_path_env;
static int vm_path_env_index = -1;

const char* cli_vm_path_name(void) { return vm_path_env; }
int cli_vm_path(void) { return vm_path_env_index; }

static int check_vm_path(void) {
  const char* name = getenv("SINEW_VM_PATH");
  if (!name || !*name) return 0;
  int k = vm_path_find(name);
  if (k < 0) {
    fprintf(stderr, "sinew: SINEW_VM_PATH: unknown path '%s' (known:", name);
    for (int j = 0; j < vm_path_count(); j++) fprintf(stderr, " %s", vm_path_name(j));
    fprintf(stderr, ")\n");
    return -1;
  }
  if (!vm_path_available(k)) {
    fprintf(stderr, "sinew: SINEW_VM_PATH: path '%s' is not available on this CPU (see 'sinew paths')\n", name);
    return -1;
  }
  vm_path_env = name;
  vm_path_env_index = k;
  return 0;
}

static int cmd_paths(void) {
  for (int k = 0; k < vm_path_count(); k++)
    printf("%s %d %s\n", vm_path_name(k), vm_path_lanes(k), vm_path_available(k) ? "available" : "unavailable");
  // what vm_data_new picks, for one muscle, a few (2-7) and more
  printf("default_one_muscle %s\n", vm_path_name(vm_path_default(1)));
  printf("default_few_muscles %s\n", vm_path_name(vm_path_default(2)));
  printf("default %s\n", vm_path_name(vm_path_default(8)));
  const char* forced = getenv("SINEW_VM_PATH");
  if (forced && *forced) {
    int k = vm_path_find(forced);
    printf("SINEW_VM_PATH %s (%s)\n", forced, k < 0 ? "unknown: the other commands refuse it"
                                          : !vm_path_available(k) ? "not available: the other commands refuse it"
                                                                  : "every data steps on it");
  }
  return 0;
}

int main(int argc, char** argv) {
  if (argc < 2) {
    fputs(usage, stderr);
    return EXIT_BAD_INPUT;
  }
  const char* cmd = argv[1];
  cli_signals_install();
  if (!strcmp(cmd, "--help") || !strcmp(cmd, "-h") || !strcmp(cmd, "help")) {
    fputs(usage, stdout);
    return 0;
  }
  if (!strcmp(cmd, "--version")) {
    printf("sinew %s\n", SINEW_VERSION);
    return 0;
  }
  if (!strcmp(cmd, "paths")) return cmd_paths();
  if (check_vm_path()) return EXIT_BAD_INPUT;
  if (!strcmp(cmd, "muscle")) return cmd_muscle(argc - 1, argv + 1);
  if (!strcmp(cmd, "bench")) return cmd_bench(argc - 1, argv + 1);
  if (!strcmp(cmd, "run")) return cmd_run(argc - 1, argv + 1);
  if (!strcmp(cmd, "moment-arms")) return cmd_moment_arms(argc - 1, argv + 1);
  if (!strcmp(cmd, "still")) return cmd_still(argc - 1, argv + 1);
  if (!strcmp(cmd, "spindle")) return cmd_spindle(argc - 1, argv + 1);
  if (!strcmp(cmd, "replay")) return cmd_replay(argc - 1, argv + 1);
  if (!strcmp(cmd, "sweep")) return cmd_sweep(argc - 1, argv + 1);
  if (!strcmp(cmd, "hold")) return cmd_hold(argc - 1, argv + 1);
  if (!strcmp(cmd, "import-osim")) return cmd_import_osim(argc - 1, argv + 1);
  fprintf(stderr, "sinew: unknown command '%s'\n\n%s", cmd, usage);
  return EXIT_BAD_INPUT;
}
