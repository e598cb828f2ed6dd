// cmd_run.c - sinew run and sinew replay: option parsing, then the library's sinew_run and
// sinew_replay (src/api/run.c), which hold the loops.
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "sinew/sinew.h"

static const char help[] =
    "usage: sinew run LIMB.xml [--duration S] [--dt S] [--out-dt S] [--excitation EXC.csv]\n"
    "                 [--fusimotor F.csv] [--reflex REFLEX.xml] [--perturb PERTURB.csv]\n"
    "                 [--controller CTL.xml] [--init JOINT=DEG ...] [--hold [--cocontraction C]] [--out DIR]\n"
    "                 [--muscles-off] [--no-damping] [--movie] [--frames] [--fps N] [--size WxH] [--camera NAME]\n"
    "                 [--format csv|h5] [--compress] [--outputs LIST] [--sto|--no-sto]\n"
    "                 [--labels] [--panel COLS] [--show ia|ii|ib]\n"
    "\n"
    "Simulates the limb (ODE, gravity, joint limits) driven by its Virtual Muscle muscles and\n"
    "writes DIR/kinematics.csv, DIR/muscles.csv, DIR/afferents.csv, and the first two again as\n"
    "OpenSim .sto files.\n"
    "  --duration S     simulated time (default: the excitation file's span, else 1 s)\n"
    "  --dt S           step (default 0.001)\n"
    "  --out-dt S       output interval, a multiple of --dt (default: every step)\n"
    "  --excitation F   CSV: t, then one column per muscle with excitation 0..1 (others get 0)\n"
    "  --fusimotor F    CSV: t, then <muscle>.gamma_dynamic and <muscle>.gamma_static [pps]\n"
    "                   (muscles without columns keep the limb file's constant drive)\n"
    "  --reflex F       XML: <reflexes><reflex from=M afferent=ia|ii|ib to=M gain=G delay=S\n"
    "                   threshold=T/></reflexes>: spinal loops from afferents to excitations\n"
    "  --perturb F      CSV: t, then <joint>.torque [N m]: external torques about the hinges\n"
    "  --controller F   XML: a locomotor controller (phases with excitation patterns and reflexes,\n"
    "                   transition rules on joints, afferents, forces, contacts, time in\n"
    "                   phase); writes DIR/controller.csv (t, phase, phase_time)\n"
    "  --set-param K=V  override a limb-file parameter (repeatable): <muscle>.<attr>, ground.<attr>,\n"
    "                   <muscle>.fibers.<type>.<attr>, <joint>.<attr>, <body>.<attr>\n"
    "  --init J=DEG     initial joint angle (repeatable; default: the model's init values)\n"
    "  --hold           start at rest at the --init pose, held: the excitations that hold it\n"
    "                   (sinew hold's static optimisation) as the base, every muscle settled\n"
    "  --cocontraction C  the hold's floor on every excitation, in [0, 1) (default 0)\n"
    "  --out DIR        output folder (default: out)\n"
    "  --muscles-off    apply no muscle forces (passive mechanics)\n"
    "  --no-damping     ignore the joints' damping\n"
    "  --movie          also write DIR/movie.mp4 (H.264, yuv420p) through ffmpeg\n"
    "  --frames         also write DIR/frames/000000.png, ...\n"
    "  --fps N          frames per second of simulated time (default 30); frame k shows t = k/N\n"
    "  --size WxH       frame size (default 640x480; even for movies)\n"
    "  --camera NAME    renders/NAME.cam, or a .cam file (default: the limb's name)\n"
    "  --format csv|h5  the tables as CSV files (default) or one HDF5 file DIR/run.h5: a group per\n"
    "                   table, a float64 dataset per column with its unit, the run's inputs\n"
    "  --compress       gzip run.h5's datasets (level 1, byte-shuffled)\n"
    "  --outputs LIST   only these columns (t always): fields (q,qd,force,lce,ia,ib: that column\n"
    "                   of every joint or muscle), columns (r_elbow_flex.q), patterns (BIClong.*)\n"
    "  --sto, --no-sto  the OpenSim .sto twins (default: with csv, not with h5)\n"
    "  --labels         frames show each muscle's name beside it\n"
    "  --panel COLS     frames show a readout of these columns (as the CSVs name them, e.g.\n"
    "                   r_elbow_flex.q,BIClong.force,BIClong.ia) with a 3 s trace of each\n"
    "  --show ia|ii|ib  frames show that afferent's rate as rings on the muscles\n";

// a progress line on a terminal (at most four a second), and the signal flag
typedef struct {
  const char* what;
  int tty;
  double last;
} progress;

static double wall(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int poll_run(double t, double duration, void* user) {
  progress* p = user;
  if (p->tty) {
    double w = wall();
    if (w - p->last > 0.25) {
      fprintf(stderr, "\r%s: t = %.3f / %.3f s (%3.0f%%)", p->what, t, duration, 100.0 * t / duration);
      p->last = w;
    }
  }
  return cli_interrupted();
}

static void print_error(const sinew_error* e) { cli_print_error(e); }

static int exit_status(int rc, const char* cmd, const sinew_error* e) {
  if (isatty(STDERR_FILENO)) fputs("\r\033[K", stderr);
  // a failure after a signal (EINTR while blocked opening an output FIFO) is its stop
  if (rc == 3 || (rc && cli_interrupted())) return cli_interrupted_exit(cmd);
  if (rc) print_error(e);
  return rc == 1 ? EXIT_RUN_FAILED : rc == 2 ? EXIT_BAD_INPUT : 0;
}

// the frames' overlays (codes past any letter)
enum { OPT_LABELS = 1001, OPT_PANEL, OPT_SHOW, OPT_CONTROLLER };

// the options of sinew run, which sinew sweep takes too
#define RUN_OPTIONS                                                                      \
  {"duration", required_argument, 0, 'D'}, {"dt", required_argument, 0, 't'},           \
  {"out-dt", required_argument, 0, 'o'},   {"excitation", required_argument, 0, 'e'},    \
  {"init", required_argument, 0, 'i'},     {"out", required_argument, 0, 'O'},           \
  {"muscles-off", no_argument, 0, 'M'},    {"no-damping", no_argument, 0, 'N'},          \
  {"movie", no_argument, 0, 'V'},          {"frames", no_argument, 0, 'F'},              \
  {"fps", required_argument, 0, 'p'},      {"size", required_argument, 0, 'z'},          \
  {"camera", required_argument, 0, 'c'},   {"fusimotor", required_argument, 0, 'g'},     \
  {"reflex", required_argument, 0, 'r'},   {"perturb", required_argument, 0, 'P'},       \
  {"set-param", required_argument, 0, 'S'}, {"help", no_argument, 0, 'h'},        \
  {"hold", no_argument, 0, 'H'},           {"cocontraction", required_argument, 0, 'C'},   \
  {"format", required_argument, 0, 0x2e01}, {"compress", no_argument, 0, 0x2e02},            \
  {"outputs", required_argument, 0, 0x2e03}, {"sto", no_argument, 0, 0x2e04},                \
  {"no-sto", no_argument, 0, 0x2e05}, \
  {"labels", no_argument, 0, OPT_LABELS},  {"panel", required_argument, 0, OPT_PANEL},    \
  {"show", required_argument, 0, OPT_SHOW}, {"controller", required_argument, 0, OPT_CONTROLLER}

const struct option cli_run_long_options[] = {RUN_OPTIONS, {0, 0, 0, 0}};

void cli_run_args_init(cli_run_args* a) {
  memset(a, 0, sizeof *a);
  a->o = (sinew_run_options){.out_dir = "out", .fps = 30, .width = 640, .height = 480, .path = cli_vm_path_name()};
  a->duration = -1;
  a->dt = 1e-3;
  a->out_dt = -1;
}

int cli_run_arg(cli_run_args* a, int c, const char* arg) {
  switch (c) {
    case 'S': return cli_param(&a->params, arg) ? -1 : 0;
    case 'D': return cli_positive("--duration", arg, &a->duration) ? -1 : 0;
    case 't': return cli_positive("--dt", arg, &a->dt) ? -1 : 0;
    case 'o': return cli_positive("--out-dt", arg, &a->out_dt) ? -1 : 0;
    case 'e': a->o.excitation = arg; return 0;
    case 'i':
      if (a->ninit == 64) {
        fputs("sinew: at most 64 --init\n", stderr);
        return -1;
      }
      a->inits[a->ninit++] = arg;
      return 0;
    case 'O': a->o.out_dir = arg; return 0;
    case 'M': a->o.muscles_off = 1; return 0;
    case 'H': a->o.hold = 1; return 0;
    case 'C': return cli_number("--cocontraction", arg, 0.0, 1.0 - 1e-12, &a->o.cocontraction) ? -1 : 0;
    case 'N': a->o.no_damping = 1; return 0;
    case 'V': a->o.movie = 1; return 0;
    case 'F': a->o.frames = 1; return 0;
    case 'p': {
      char* end;
      long v = strtol(arg, &end, 10);
      if (end == arg || *end || v < 1 || v > 1000) {
        fprintf(stderr, "sinew: --fps takes 1..1000, got '%s'\n", arg);
        return -1;
      }
      a->o.fps = (int)v;
      return 0;
    }
    case 'z': return cli_parse_size(arg, &a->o.width, &a->o.height) ? -1 : 0;
    case 'c': a->camera = arg; return 0;
    case OPT_LABELS: a->o.labels = 1; return 0;
    case OPT_PANEL: a->o.panel = arg; return 0;
    case OPT_SHOW: a->o.show = arg; return 0;
    case OPT_CONTROLLER: a->o.controller = arg; return 0;
    case 'g': a->o.fusimotor = arg; return 0;
    case 'r': a->o.reflex = arg; return 0;
    case 'P': a->o.perturb = arg; return 0;
    case 0x2e01:
      if (strcmp(arg, "csv") && strcmp(arg, "h5")) {
        fprintf(stderr, "sinew: --format takes csv or h5, got '%s'\n", arg);
        return -1;
      }
      a->o.format = strcmp(arg, "h5") ? SINEW_FORMAT_CSV : SINEW_FORMAT_H5;
      return 0;
    case 0x2e02: a->o.compress = 1; return 0;
    case 0x2e03: a->o.outputs = arg; return 0;
    case 0x2e04: a->o.sto = 1; return 0;
    case 0x2e05: a->o.sto = -1; return 0;
    default: return 1;
  }
}

int cli_run_args_finish(cli_run_args* a, const char* cmd, const sinew_model* m) {
  if (a->out_dt < 0) a->out_dt = a->dt;
  if (cli_check_steps(cmd, a->dt, a->out_dt, 0.0, 0, NULL, NULL)) return -1;
  if (a->o.movie && (a->o.width % 2 || a->o.height % 2)) {
    fprintf(stderr, "sinew %s: --movie needs an even --size (H.264, yuv420p), got %dx%d\n", cmd, a->o.width, a->o.height);
    return -1;
  }
  int nj = sinew_model_count(m, SINEW_JOINT);
  a->q = calloc((size_t)nj + 1, sizeof *a->q);
  if (!a->q) {
    fprintf(stderr, "sinew %s: out of memory\n", cmd);
    return -1;
  }
  for (int j = 0; j < nj; j++) sinew_joint_range(m, j, NULL, NULL, &a->q[j]);
  for (int k = 0; k < a->ninit; k++)
    if (cli_joint_angle(m, "--init", a->inits[k], a->q)) return -1;
  if (a->duration > 0) {
    long nsteps;
    if (cli_check_steps(cmd, a->dt, a->out_dt, a->duration, 0, &nsteps, NULL)) return -1;
  }
  if (a->o.movie && !cli_have_ffmpeg()) {
    fprintf(stderr, "sinew %s: ffmpeg not found, so no movie: install it (apt-get install ffmpeg); writing frames/ instead\n",
            cmd);
    a->o.movie = 0;
    a->o.frames = 1;
  }
  if ((a->o.movie || a->o.frames) && cli_camera_file(sinew_model_title(m), a->camera, a->cam, sizeof a->cam)) return -1;
  a->o.camera = a->cam;
  a->o.duration = a->duration;
  a->o.dt = a->dt;
  a->o.out_dt = a->out_dt;
  a->o.q0 = a->q;
  return 0;
}

void cli_run_args_free(cli_run_args* a) {
  free(a->q);
  a->q = NULL;
}

int cmd_run(int argc, char** argv) {
  cli_run_args a;
  cli_run_args_init(&a);
  optind = 1;
  int c;
  while ((c = getopt_long(argc, argv, "h", cli_run_long_options, NULL)) != -1) {
    if (c == 'h') {
      fputs(help, stdout);
      return 0;
    }
    int rc = cli_run_arg(&a, c, optarg);
    if (rc) {
      if (rc > 0) fputs(help, stderr);
      return EXIT_BAD_INPUT;
    }
  }
  if (optind != argc - 1) {
    fputs("sinew run: give one LIMB.xml\n", stderr);
    fputs(help, stderr);
    return EXIT_BAD_INPUT;
  }
  sinew_error err = {0};
  sinew_model* m = sinew_load_overrides(argv[optind], a.params.key, a.params.value, a.params.n, &err);
  if (!m) {
    print_error(&err);
    return EXIT_BAD_INPUT;
  }
  int status = EXIT_BAD_INPUT;
  if (cli_run_args_finish(&a, "run", m)) goto done;
  progress pr = {"sinew run", isatty(STDERR_FILENO), wall()};
  a.o.poll = poll_run;
  a.o.user = &pr;
  sinew_run_result res;
  int rc = sinew_run(m, &a.o, &res, &err);
  status = exit_status(rc, "run", &err);
  if (rc == 0) {
    double sim_s = (double)res.steps * a.dt;
    fprintf(stderr, "sinew run: %s: %.4g s simulated in %.3g s (%.0f sim-s/wall-s), %d muscles, %ld rows",
            sinew_model_title(m), sim_s, res.wall_s, sim_s / (res.wall_s > 0 ? res.wall_s : 1e-9),
            sinew_model_count(m, SINEW_MUSCLE), res.rows);
    if (a.o.movie || a.o.frames)
      fprintf(stderr, ", %ld frames%s%s", res.frames, a.o.frames ? " (frames/)" : "", a.o.movie ? " (movie.mp4)" : "");
    fprintf(stderr, " -> %s/\n", a.o.out_dir);
  }
done:
  cli_run_args_free(&a);
  sinew_model_free(m);
  return status;
}

// ---------------------------------------------------------------------------
// sinew replay: prescribed joint angles -> paths -> musculotendon dynamics and afferents

static const char replay_help[] =
    "usage: sinew replay LIMB.xml --kinematics JOINTS.csv [--excitation EXC.csv] [--fusimotor F.csv]\n"
    "                    [--dt S] [--out-dt S] [--out DIR] [--movie] [--frames] [--fps N]\n"
    "                    [--size WxH] [--camera NAME] [--labels] [--panel COLS] [--show ia|ii|ib]\n"
    "\n"
    "JOINTS.csv: t [s], then one column per joint [deg, the model's named coordinates],\n"
    "linearly interpolated. sinew computes every path's length and velocity from them, runs each\n"
    "muscle's musculotendon dynamics with the given excitations (0 when none) and its spindle and\n"
    "tendon organ, and writes DIR/muscles.csv, DIR/afferents.csv and DIR/fascicles.png\n"
    "(path and fascicle lengths of sol and mg, or of the first two muscles, each on its own\n"
    "axes, their Ia, and fascicle against path).\n"
    "  --movie, --frames, --fps N, --size WxH, --camera NAME, --labels, --panel COLS,\n"
    "  --show ia|ii|ib: film the prescribed motion as sinew run does (DIR/movie.mp4, DIR/frames/)\n";

int cmd_replay(int argc, char** argv) {
  static const struct option opts[] = {
      {"kinematics", required_argument, 0, 'k'}, {"excitation", required_argument, 0, 'e'},
      {"fusimotor", required_argument, 0, 'g'},  {"dt", required_argument, 0, 't'},
      {"out-dt", required_argument, 0, 'o'},     {"out", required_argument, 0, 'O'},
      {"movie", no_argument, 0, 'V'},            {"frames", no_argument, 0, 'F'},
      {"fps", required_argument, 0, 'p'},        {"size", required_argument, 0, 'z'},
      {"camera", required_argument, 0, 'c'},     {"help", no_argument, 0, 'h'},
      {"labels", no_argument, 0, OPT_LABELS},    {"panel", required_argument, 0, OPT_PANEL},
      {"show", required_argument, 0, OPT_SHOW},
      {0, 0, 0, 0}};
  sinew_replay_options o = {.out_dir = "out", .fps = 30, .width = 640, .height = 480, .path = cli_vm_path_name()};
  const char* camera = NULL;
  char cam[4200];
  double dt = 1e-3, out_dt = -1;
  optind = 1;
  int c;
  while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
    switch (c) {
      case 'k': o.kinematics = optarg; break;
      case 'e': o.excitation = optarg; break;
      case 'g': o.fusimotor = optarg; break;
      case 't': if (cli_positive("--dt", optarg, &dt)) return EXIT_BAD_INPUT; break;
      case 'o': if (cli_positive("--out-dt", optarg, &out_dt)) return EXIT_BAD_INPUT; break;
      case 'O': o.out_dir = optarg; break;
      case 'V': o.movie = 1; break;
      case 'F': o.frames = 1; break;
      case 'p': {
        double fps;
        if (cli_number("--fps", optarg, 1, 1000, &fps) || fps != floor(fps)) {
          fputs("sinew replay: --fps takes a whole number in [1, 1000]\n", stderr);
          return EXIT_BAD_INPUT;
        }
        o.fps = (int)fps;
        break;
      }
      case 'z': if (cli_parse_size(optarg, &o.width, &o.height)) return EXIT_BAD_INPUT; break;
      case 'c': camera = optarg; break;
      case OPT_LABELS: o.labels = 1; break;
      case OPT_PANEL: o.panel = optarg; break;
      case OPT_SHOW: o.show = optarg; break;
      case 'h': fputs(replay_help, stdout); return 0;
      default: fputs(replay_help, stderr); return EXIT_BAD_INPUT;
    }
  }
  if (optind != argc - 1 || !o.kinematics) {
    fputs(!o.kinematics ? "sinew replay: missing --kinematics\n" : "sinew replay: give one LIMB.xml\n", stderr);
    fputs(replay_help, stderr);
    return EXIT_BAD_INPUT;
  }
  if (out_dt < 0) out_dt = dt;
  if (cli_check_steps("replay", dt, out_dt, 0.0, 0, NULL, NULL)) return EXIT_BAD_INPUT;
  sinew_error err = {0};
  sinew_model* m = sinew_load(argv[optind], &err);
  if (!m) {
    print_error(&err);
    return EXIT_BAD_INPUT;
  }
  o.dt = dt;
  o.out_dt = out_dt;
  if (o.movie && !cli_have_ffmpeg()) {
    fputs("sinew replay: ffmpeg not found, so no movie: install it (apt-get install ffmpeg); writing frames/ instead\n",
          stderr);
    o.movie = 0;
    o.frames = 1;
  }
  if ((o.movie || o.frames) && cli_camera_file(sinew_model_title(m), camera, cam, sizeof cam)) {
    sinew_model_free(m);
    return EXIT_BAD_INPUT;
  }
  o.camera = cam;
  progress pr = {"sinew replay", isatty(STDERR_FILENO), wall()};
  o.poll = poll_run;
  o.user = &pr;
  sinew_replay_result res;
  int rc = sinew_replay(m, &o, &res, &err);
  int status = exit_status(rc, "replay", &err);
  if (rc == 0) {
    for (int c2 = 0; c2 < 2; c2++) {
      int i = res.plotted[c2];
      fprintf(stderr, "sinew replay: %s: fascicle vs rigid tendon (lmt - l0t): mean |diff| %.2f mm, max %.2f mm\n",
              sinew_model_name(m, SINEW_MUSCLE, i), 1e3 * res.rigid_mean[c2], 1e3 * res.rigid_max[c2]);
    }
    fprintf(stderr, "sinew replay: %s: %.4g s replayed, %d muscles -> %s/ (muscles.csv, afferents.csv, fascicles.png%s)\n",
            sinew_model_title(m), res.span, sinew_model_count(m, SINEW_MUSCLE), o.out_dir,
            o.movie ? ", movie.mp4" : o.frames ? ", frames/" : "");
  }
  sinew_model_free(m);
  return status;
}
