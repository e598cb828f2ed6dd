// sinew/sinew.h - the sinew limb simulator as a library: load a limb, make data, set inputs,
// step, read the state of one instant, snapshot and restore, drive the limb kinematically,
// close loops (a controller callback per data, built-in reflexes), record outputs, and run
// whole experiments as `sinew run` and `sinew replay` do.
//
// Model (sinew_model) and data (sinew_data) are separate, as in MuJoCo: a model is immutable
// once loaded and may serve any number of data, in one thread or many; a data is one
// simulation's mutable state and belongs to one thread at a time. Nothing is global: there
// are no process-wide callbacks, no static scratch, and no call ends the process. Errors come
// back as -1 (or NULL) with a sinew_error naming the file, the line and the field for bad
// input, or the time and the muscle or body for a numerical failure.
//
// Preconditions that no call can check: a model outlives its data, recorders and runs; a
// pointer argument points to as many values as the model's count says. A NULL model, data,
// path or buffer where one is needed is an error (-1 or NULL with err), and a getter given
// NULL returns 0, NULL, -1 or NaN. One data is used by one thread at a time: a call that
// changes a data while another call is changing it (another thread's, or a controller's on
// its own data) fails with an error saying so, rather than racing.
//
// Units are SI at this boundary: m, s, N, kg, rad; afferent rates and fusimotor drives in
// pulses per second (pps); excitations in [0, 1]. Arrays are flat, in model order (joints,
// muscles or bodies as sinew_model_name lists them). The muscle core's own API (normalised
// units) is <sinew/vm.h>.
#ifndef SINEW_SINEW_H_
#define SINEW_SINEW_H_

#include <stddef.h>
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

#if defined(_WIN32)
#define SINEW_API __declspec(dllexport)
#elif defined(__GNUC__)
#define SINEW_API __attribute__((visibility("default")))
#else
#define SINEW_API
#endif

#ifndef SINEW_PATH_MAX
#define SINEW_PATH_MAX 4096
#endif

// What went wrong: bad input names its file and line (line 0: not tied to a line; file "":
// not tied to a file); a numerical failure names the time and the muscle or body in msg.
typedef struct sinew_error {
  char file[SINEW_PATH_MAX];
  int line;
  char msg[512];
} sinew_error;

typedef struct sinew_model sinew_model;
typedef struct sinew_data sinew_data;

// ---------------------------------------------------------------------------
// models

// Load a limb file (limbs/*.xml) into an immutable model. NULL with err on failure.
SINEW_API sinew_model* sinew_load(const char* path, sinew_error* err);
// The same, with parameter overrides applied as if they were in the file: keys
// "<muscle>.<attribute>", "<muscle>.fibers.<type>.<attribute>", "<joint>.<attribute>",
// "<body>.<attribute>" with the file's names and units; each is validated as the file's own
// value would be (an error names the key). n may be 0.
SINEW_API sinew_model* sinew_load_overrides(const char* path, const char* const* keys, const double* values, int n,
                                            sinew_error* err);
SINEW_API void sinew_model_free(sinew_model* m);  // NULL is a no-op

typedef enum sinew_kind { SINEW_JOINT = 0, SINEW_MUSCLE = 1, SINEW_BODY = 2 } sinew_kind;
SINEW_API int sinew_model_count(const sinew_model* m, sinew_kind kind);
// The name of joint, muscle or body i (NULL if out of range); the index of name, or -1.
SINEW_API const char* sinew_model_name(const sinew_model* m, sinew_kind kind, int i);
SINEW_API int sinew_model_index(const sinew_model* m, sinew_kind kind, const char* name);
// The limb's own name (<limb name="...">) and its file.
SINEW_API const char* sinew_model_title(const sinew_model* m);
SINEW_API const char* sinew_model_file(const sinew_model* m);
// The default step [s] (1 ms).
SINEW_API double sinew_model_dt(const sinew_model* m);
// Joint j's range and initial angle [rad, the model's named coordinate]; NaN for each if j
// is not a joint of m.
SINEW_API void sinew_joint_range(const sinew_model* m, int j, double* lo, double* hi, double* init);

// ---------------------------------------------------------------------------
// data: one simulation

typedef struct sinew_options {
  double dt;                    // step [s]; 0: the model's (1 ms). Within [1e-6, 1e-2]
                                // (anything else, NaN included, is an error).
  int muscles_off;              // 1: no muscle forces (passive mechanics)
  int no_damping;               // 1: ignore the joints' damping
  int no_afferents;             // 1: skip spindles, tendon organs and energetics (faster):
                                // ia, ii, ib, power, energy then keep their values of the
                                // last reset, except the reflexes' sources' ia, ii, ib
} sinew_options;

// A new simulation of m at joint angles q0 [rad] (NULL: the model's init), at rest, every
// muscle at passive equilibrium and every spindle at static equilibrium for the limb file's
// fusimotor drives. opt may be NULL. NULL with err on failure (an angle not finite or
// outside its joint's range, by more than 1e-9 rad, names the joint). A limb without
// muscles runs its passive mechanics (its muscle outputs are empty).
SINEW_API sinew_data* sinew_data_new(const sinew_model* m, const double* q0, const sinew_options* opt,
                                     sinew_error* err);
// NULL is a no-op. A controller that frees its own data: the free waits for the step to
// end, which then returns -1 (the data is gone: do not use it again).
SINEW_API void sinew_data_free(sinew_data* d);
// Back to t = 0 at q0 (NULL: the model's init), as sinew_data_new leaves a data; inputs back
// to their defaults, reflex delay lines and schedules rewound, a failure cleared.
SINEW_API int sinew_reset(sinew_data* d, const double* q0, sinew_error* err);
SINEW_API const sinew_model* sinew_data_model(const sinew_data* d);
SINEW_API double sinew_time(const sinew_data* d);
// Steps since the last reset (the time is steps x dt; tables and reflexes run on it).
SINEW_API long sinew_steps(const sinew_data* d);
SINEW_API double sinew_dt(const sinew_data* d);
// 1 after a step failed (until sinew_reset or sinew_set_state).
SINEW_API int sinew_failed(const sinew_data* d);

// The muscle core's implementations, its "paths" (the scalar step and SIMD lanes over
// muscles, <sinew/vm.h>), which give the same bits. Path k's name (NULL past the last), and
// 1 if this build and CPU run it.
SINEW_API const char* sinew_path_name(int k);
SINEW_API int sinew_path_available(int k);
// The path a data's muscles and spindles step on (the fastest available, or the one the
// environment variable SINEW_VM_PATH names), and a change of it between steps: 0, or -1
// with err (nothing changed) if name is unknown or not available here.
SINEW_API const char* sinew_data_path(const sinew_data* d);
SINEW_API int sinew_set_path(sinew_data* d, const char* name, sinew_error* err);

// Inputs: writable arrays that the next step reads (and that keep their values until
// written again, or until a schedule or reflex of this data sets them at a step's start).
typedef enum sinew_input {
  SINEW_EXCITATION = 0,         // per muscle, in [0, 1], held over the step (clamped)
  SINEW_EXCITATION_RATE,        // per muscle [1/s]: the excitation's slope across the step (0),
                                // limited so that the excitation u stays in [0, 1] over the
                                // step: to (1 - u)/dt where u + rate dt > 1, to -u/dt where
                                // u + rate dt < 0 (within 1e-12; 0 where u was clamped)
  SINEW_GAMMA_DYNAMIC,          // per muscle [pps], in [0, 1000]
  SINEW_GAMMA_STATIC,           // per muscle [pps]
  SINEW_JOINT_TORQUE,           // per joint [N m], about the hinge, positive along increasing q,
                                // within [-1e4, 1e4] N m (a perturbation table's range)
  SINEW_NINPUT
} sinew_input;
SINEW_API double* sinew_inputs(sinew_data* d, sinew_input which);

// Outputs: arrays describing the instant sinew_time (all of one instant), updated in place
// by every step, reset and restore. The joint angles are read back from ODE's hinges, so at
// t = 0 they may differ from the angles given by rounding (1e-16 rad).
typedef enum sinew_output {
  SINEW_Q = 0,                  // per joint [rad]
  SINEW_QD,                     // per joint [rad/s]
  SINEW_LMT,                    // per muscle: path length [m]
  SINEW_VMT,                    // path lengthening velocity [m/s]
  SINEW_LCE,                    // fascicle length [m]
  SINEW_VCE,                    // fascicle velocity [m/s]
  SINEW_ACE,                    // fascicle acceleration [m/s^2]
  SINEW_FORCE,                  // tendon force [N]
  SINEW_ACTIVATION,             // the active state, sum of weight x Af [-]
  SINEW_U_EFF,                  // filtered excitation [-]
  SINEW_IA,                     // spindle primary rate [pps]
  SINEW_II,                     // spindle secondary rate [pps]
  SINEW_IB,                     // tendon organ rate [pps]
  SINEW_POWER,                  // Tsianos 2012 energy rate [W]
  SINEW_ENERGY,                 // its integral since t = 0 [J]
  SINEW_EXCITATION_USED,        // the excitation the last step used (after reflexes, clamped);
                                // muscles.csv's <muscle>.excitation at t is instead the one the
                                // step from t uses (the recorder composes it)
  SINEW_NOUTPUT
} sinew_output;
SINEW_API const double* sinew_outputs(const sinew_data* d, sinew_output which);
// The name of an output or input ("q", "lmt", ..., "excitation"), for recorders and bindings.
SINEW_API const char* sinew_output_name(sinew_output which);
SINEW_API const char* sinew_input_name(sinew_input which);

// Advance n >= 0 steps. 0, or -1 with err naming the time and the muscle or body whose state
// stopped being finite or ran away (the data is then failed until reset or restore).
SINEW_API int sinew_step(sinew_data* d, int n, sinew_error* err);

// A controller: called once per step, after the data's schedules and reflexes have set the
// inputs and before the muscle core runs, with the outputs of the step's start instant
// readable; it may write any input. Nonzero stops the step with an error. One per data
// (NULL removes it), with its own user pointer: simulations never share it. It may not
// step, reset, restore or load into its own data (those calls fail: the data is busy), nor
// free the model.
typedef int (*sinew_controller)(sinew_data* d, void* user);
SINEW_API void sinew_set_controller(sinew_data* d, sinew_controller fn, void* user);

// ---------------------------------------------------------------------------
// schedules, reflexes and perturbations that a data applies at every step's start

// Excitation table (CSV: t, then one column per muscle, linear; while a table is loaded it
// sets SINEW_EXCITATION and its rate for every muscle at each step's start, 0 for muscles
// without a column, as `sinew run` does), fusimotor table (t, <muscle>.gamma_dynamic,
// <muscle>.gamma_static), perturbation table (t, <joint>.torque [N m]; 0 outside its span
// and for joints without a column). Times are the data's. NULL removes the table.
SINEW_API int sinew_load_excitation(sinew_data* d, const char* path, sinew_error* err);
SINEW_API int sinew_load_fusimotor(sinew_data* d, const char* path, sinew_error* err);
SINEW_API int sinew_load_perturbation(sinew_data* d, const char* path, sinew_error* err);
// Reflex loops (XML: <reflexes><reflex from to afferent gain delay threshold/></reflexes>).
// With d = max(1, round(delay/dt)) steps, the excitation used for the step from t_k is
// clamp(base(t_k) + sum gain * max(0, a_from(t_{k-d}) - threshold), 0, 1), where base is
// SINEW_EXCITATION after the schedule, a_from(t_j) the afferent rate after j steps, and
// a_from(t_j) = a_from(t_0) for j < 0. NULL removes the reflexes.
SINEW_API int sinew_load_reflexes(sinew_data* d, const char* path, sinew_error* err);
// The shortest reflex delay in steps (0 when there are none).
SINEW_API int sinew_reflex_min_delay(const sinew_data* d);

// ---------------------------------------------------------------------------
// state

// The whole state (joints, bodies, muscles, spindles, tendon organs, reflex delay lines,
// time) as bytes: restored into a data of the same model (in this process), stepping
// continues bit for bit as the original does after sinew_get_state. (ODE renormalises every
// orientation it is given; taking a state passes the data through the same rounding, which
// moves a body by at most an ulp, so that original and copies go on identically.) Inputs are
// part of it; callbacks and loaded tables are not. A state names its model by a 64-bit hash
// of the model's parameter values (the same for the same file loaded again), not by address.
// sinew_get_state refuses a failed data (its bodies may be anything). sinew_set_state checks
// every header field (magic, version, size, model, step count, reflex history length) and
// every value before any reaches ODE (finite; unit quaternions within 1e-9; the time that of
// the step count; angular rates short of a runaway; a kinematic state's angles in range):
// -1 with err, and the data unchanged, if one is wrong.
SINEW_API size_t sinew_state_size(const sinew_data* d);
SINEW_API int sinew_get_state(sinew_data* d, void* buf, size_t size, sinew_error* err);
SINEW_API int sinew_set_state(sinew_data* d, const void* buf, size_t size, sinew_error* err);

// ---------------------------------------------------------------------------
// kinematic drive: prescribed joint angles, no dynamics

// Put the limb at q [rad], qd [rad/s] (qd NULL: 0) for this instant (paths, lmt and vmt
// follow; an angle not finite or outside its joint's range is an error naming it) and make
// the data kinematic: later steps advance the muscles, spindles and tendon organs on these
// paths and the time, but not the bodies, until the next call. sinew_reset makes the data
// dynamic again.
SINEW_API int sinew_set_kinematics(sinew_data* d, const double* q, const double* qd, sinew_error* err);

// ---------------------------------------------------------------------------
// recorders: the CSV and OpenSim .sto files of `sinew run`, written all together or not at all

typedef enum sinew_record {
  SINEW_RECORD_KINEMATICS = 1,  // DIR/kinematics.csv (t, <joint>.q, <joint>.qd)
  SINEW_RECORD_MUSCLES = 2,     // DIR/muscles.csv (t, per muscle excitation, lmt, ..., energy, af_<type>)
  SINEW_RECORD_AFFERENTS = 4,   // DIR/afferents.csv (t, per muscle ia, ii, ib)
  SINEW_RECORD_STO = 8,         // the first two again as .sto (needs nrows)
} sinew_record;

typedef struct sinew_recorder sinew_recorder;
// Stage the files of `what` in the folder dir (made if missing); nrows is the number of rows
// the .sto headers announce (with SINEW_RECORD_STO at least 1, and commit fails unless that
// many rows were written). NULL with err.
SINEW_API sinew_recorder* sinew_recorder_open(const sinew_data* d, const char* dir, int what, long nrows,
                                              sinew_error* err);
// One row of every file: the data's instant. d is a data of the recorder's model (or of a
// model loaded from the same parameters); another makes the commit fail.
SINEW_API void sinew_recorder_row(sinew_recorder* r, const sinew_data* d);
// Stage one more file (a PNG, say) with the recorder's others: a stream owned by the
// recorder, moved into place with them. name is a file name in the recorder's folder (no
// '/', not "." or ".."). NULL with err.
SINEW_API FILE* sinew_recorder_extra(sinew_recorder* r, const char* name, sinew_error* err);
// Close and move everything into place. 0, or -1 with err (then nothing was moved).
SINEW_API int sinew_recorder_commit(sinew_recorder* r, sinew_error* err);
// Free; what was not committed is removed.
SINEW_API void sinew_recorder_free(sinew_recorder* r);

// ---------------------------------------------------------------------------
// whole experiments, as the commands run them

typedef struct sinew_run_options {
  double duration;              // [s]; <= 0: the excitation table's end, else 1 s
  double dt, out_dt;            // step and output interval [s]; 0: 1 ms, every step
  const double* q0;             // initial joint angles [rad]; NULL: the model's init
  const char* excitation;       // tables and reflexes as above, or NULL
  const char* fusimotor;
  const char* reflex;
  const char* perturb;
  const char* out_dir;          // where the outputs go (made if missing)
  int muscles_off, no_damping;
  int movie, frames;            // DIR/movie.mp4 (ffmpeg), DIR/frames/NNNNNN.png
  int fps, width, height;       // 0: 30 fps, 640x480
  const char* camera;           // a .cam file (required for movie or frames)
  // called now and then: nonzero stops the run (exit status 130 + ...: sinew_run returns 3)
  int (*poll)(double t, double duration, void* user);
  void* user;
} sinew_run_options;

typedef struct sinew_run_result {
  long rows, frames, steps;
  double wall_s;
  int movie;                    // 1 if a movie was written
} sinew_run_result;

// Run the limb under gravity with its muscles from t = 0 for the duration, writing what
// `sinew run` writes. 0 done; 1 the run failed (err names the time and the muscle or body);
// 2 bad input (err names the file, line and field); 3 stopped by poll. Nothing is left in
// out_dir unless 0.
SINEW_API int sinew_run(const sinew_model* m, const sinew_run_options* o, sinew_run_result* res, sinew_error* err);

// `sinew replay`: the joint-angle table kinematics (t, one column per joint [deg]) drives
// the limb kinematically; writes muscles.csv, afferents.csv and fascicles.png. Same returns.
typedef struct sinew_replay_options {
  const char* kinematics;
  const char* excitation;
  const char* fusimotor;
  double dt, out_dt;
  const char* out_dir;
  int (*poll)(double t, double duration, void* user);
  void* user;
} sinew_replay_options;
typedef struct sinew_replay_result {
  long rows;
  double span;
  int plotted[2];               // the plotted muscles
  double rigid_mean[2], rigid_max[2];  // |fascicle - rigid-tendon fascicle| [m], mean and max
} sinew_replay_result;
SINEW_API int sinew_replay(const sinew_model* m, const sinew_replay_options* o, sinew_replay_result* res,
                           sinew_error* err);

// ---------------------------------------------------------------------------
// sweeps: many runs of one limb (`sinew sweep`)

typedef struct sinew_sweep_options {
  const char* limb;             // the limb file
  const char* params_csv;       // SWEEP.csv: a header of override keys (as sinew_load_overrides
                                // takes them) and the optional columns excitation, reflex,
                                // perturb, fusimotor (file names; empty: the run options') and
                                // init.<joint> (deg); one row per run
  const char* out_dir;          // DIR/run_0000/ ... with each run's outputs, and DIR/sweep.csv
  int jobs;                     // runs at once, on threads (0: 1)
  const char* const* param_keys;  // overrides applied to every run before the row's own
  const double* param_values;
  int n_params;
  sinew_run_options run;        // the options every run shares (out_dir, poll: the sweep's)
  // called after each run with the count done: nonzero stops the sweep (returns 3)
  int (*poll)(int done, int total, void* user);
  void* user;
} sinew_sweep_options;

typedef struct sinew_sweep_result {
  int runs, ok, failed;
  int first_failed;             // the first failed run (its error in err), when failed > 0
} sinew_sweep_result;

// Run every row of the table; DIR/sweep.csv gets one row per run: run, the row's parameters,
// its exit status (as `sinew run` would exit), the final joint angles <joint>.q_final [rad]
// and peak tendon forces <muscle>.force_peak [N]. Each run is byte for byte what `sinew run`
// gives with the same options. 0 (even when runs failed: see res and sweep.csv), 2 bad
// input (the table, the limb), 3 stopped by poll.
SINEW_API int sinew_sweep(const sinew_sweep_options* o, sinew_sweep_result* res, sinew_error* err);

#ifdef __cplusplus
}
#endif

#endif  // SINEW_SINEW_H_
