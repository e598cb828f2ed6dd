// cli.h - the sinew command's subcommands. Each returns the process exit status:
// 0 ok, 1 the run failed (numerical blow-up, write error), 2 bad input or usage.
#ifndef SINEW_CLI_H_
#define SINEW_CLI_H_

#include <stddef.h>

#include "sinew/sinew.h"

#define EXIT_RUN_FAILED 1
#define CLI_DEG SINEW_DEG
#define EXIT_BAD_INPUT 2

int cmd_muscle(int argc, char** argv);
int cmd_bench(int argc, char** argv);
int cmd_run(int argc, char** argv);
int cmd_moment_arms(int argc, char** argv);
int cmd_still(int argc, char** argv);
int cmd_spindle(int argc, char** argv);
int cmd_replay(int argc, char** argv);
int cmd_sweep(int argc, char** argv);
int cmd_hold(int argc, char** argv);
int cmd_import_osim(int argc, char** argv);

// --size WxH; -1 with a message if malformed
int cli_parse_size(const char* text, int* w, int* h);
// Print a library error as "sinew: file:line: msg" (GCC style) to stderr.
void cli_print_error(const sinew_error* err);
// Load a limb file, printing the file:line error if it fails (NULL then).
sinew_model* cli_load_limb(const char* path);

// --set-param KEY=VALUE, collected (at most CLI_MAX_PARAMS; the strings are argv's)
#define CLI_MAX_PARAMS 256
typedef struct {
  int n;
  const char* key[CLI_MAX_PARAMS];
  double value[CLI_MAX_PARAMS];
  char keybuf[CLI_MAX_PARAMS][128];
} cli_params;
int cli_param(cli_params* p, const char* text);

// sinew run's options, which sinew sweep shares: the getopt table, one option at a time
// (0 taken, 1 not one of them, -1 bad, with a message), then the checks and conversions that
// need the model (steps, --init, ffmpeg, the camera file).
#include <getopt.h>
extern const struct option cli_run_long_options[];
typedef struct {
  sinew_run_options o;
  double duration, dt, out_dt;
  const char* inits[64];
  int ninit;
  const char* camera;
  char cam[4200];
  cli_params params;
  double* q;
} cli_run_args;
void cli_run_args_init(cli_run_args* a);
int cli_run_arg(cli_run_args* a, int c, const char* arg);
int cli_run_args_finish(cli_run_args* a, const char* cmd, const sinew_model* m);
void cli_run_args_free(cli_run_args* a);

// Parse "JOINT=DEG" (or JOINT=90deg, JOINT=1.571rad; a slide's metres) for option opt into
// q[joint] [rad]; print an error (unknown joint, angle outside the joint's range) and return
// -1 if it is bad.
int cli_joint_angle(const sinew_model* m, const char* opt, const char* text, double* q);
// The camera file for --camera NAME (NULL: the limb's name): renders/NAME.cam from the data
// folders, or NAME itself when it is a path or ends in .cam. -1 with a message if too long.
int cli_camera_file(const char* limb_name, const char* camera, char* out, size_t size);
// Is ffmpeg on the PATH?
int cli_have_ffmpeg(void);

// Parse a positive number for option opt; print an error and return -1 if malformed.
int cli_positive(const char* opt, const char* text, double* out);
// Parse a finite number in [lo, hi] for option opt; print an error and return -1 if it is
// malformed, not finite (nan, inf) or out of range.
int cli_number(const char* opt, const char* text, double lo, double hi, double* out);

// sinew_check_steps (the bounds every run shares) for the command cmd; print why and
// return -1 when they are out of bounds. *nsteps and *out_every
// get the step count and the steps per output row.
int cli_check_steps(const char* cmd, double dt, double out_dt, double span, int any_out_dt, long* nsteps,
                    long* out_every);

// SIGINT and SIGTERM set a flag that long loops poll (cli_interrupted), so that a run
// interrupted at the terminal or by a cluster's time limit removes its temporaries and
// exits 128 + the signal; SIGPIPE is ignored, so a closed pipe is a write error.
void cli_signals_install(void);
// The signal that asked to stop, or 0.
int cli_interrupted(void);
// Report an interruption and return its exit status (128 + signal).
int cli_interrupted_exit(const char* cmd);
// A run's progress (sinew_progress) that only asks for that flag.
int cli_poll_interrupted(double fraction, void* user);

// The options of the drive-table commands (sinew muscle, sinew spindle): --drive, --dt,
// --out-dt, --out, --help. dt and out_dt keep the caller's defaults unless given; first is
// the first argument that is not an option. Returns 0; 1 after printing help to stdout
// (exit 0); -1 after printing the error and help to stderr (exit 2).
typedef struct {
  const char* drive;
  const char* out;
  double dt, out_dt;
  int first;
} cli_drive_args;
int cli_parse_drive_args(int argc, char** argv, const char* help, cli_drive_args* a);

// The muscle core's path that SINEW_VM_PATH names (checked before any command), as a name
// for the API's options and as an index for the core's vm_data_set_path: NULL and -1 when
// unset (a data's own choice)
const char* cli_vm_path_name(void);
int cli_vm_path(void);

// Find a shipped data file (e.g. "muscles/vm4_example.xml"): as given, then in the source
// tree, then in the installed data directory. Writes the path found into out.
int cli_find_data(const char* rel, char* out, int size);

#endif  // SINEW_CLI_H_
