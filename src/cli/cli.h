// cli.h - the sinew command's subcommands. Each returns the process exit status:
// 0 ok, 1 the run failed (numerical blow-up, write error), 2 bad input or usage.
#ifndef SINEW_CLI_H_
#define SINEW_CLI_H_

#include "limb.h"

#define EXIT_RUN_FAILED 1
#define CLI_DEG (3.14159265358979323846 / 180.0)
#define EXIT_BAD_INPUT 2

int cmd_muscle(int argc, char** argv);
int cmd_bench(int argc, char** argv);
int cmd_run(int argc, char** argv);
int cmd_moment_arms(int argc, char** argv);
int cmd_still(int argc, char** argv);
int cmd_spindle(int argc, char** argv);
int cmd_replay(int argc, char** argv);

// --size WxH; -1 with a message if malformed
int cli_parse_size(const char* text, int* w, int* h);
// The camera preset renders/NAME.cam (NAME NULL: the limb's name), or a .cam path.
struct render_camera;
int cli_load_camera(const limb_model* m, const char* name, struct render_camera* cam);
// Muscles at rest for drawing: activation 0, fascicles at passive equilibrium (along path).
struct limb_path;
void cli_scene_at_rest(const limb_model* m, const limb_kin* k, const struct limb_path* p, double* activation,
                       double* fascicle);

// Load a limb file, printing the file:line error if it fails (NULL then).
limb_model* cli_load_limb(const char* path);

// Parse "JOINT=DEG" for option opt into q[joint] [rad]; print an error (unknown joint, angle
// outside the joint's range) and return -1 if it is bad.
int cli_joint_setting(const limb_model* m, const char* opt, const char* text, double* q);

// Parse a positive number for option opt; print an error and return -1 if malformed.
int cli_positive(const char* opt, const char* text, double* out);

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

// Find a shipped data file (e.g. "muscles/vm4_example.xml"): as given, then in the source
// tree, then in the installed data directory. Writes the path found into out.
int cli_find_data(const char* rel, char* out, int size);

#endif  // SINEW_CLI_H_
