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

#include "sinew/units.h"
#include "sinew/version.h"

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

// Fixed: the library is built with it, and sinew_error's size depends on it (a program
// built with another value would have the library write past its sinew_error).
#define SINEW_PATH_MAX 4096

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
// version

// The library's version ("MAJOR.MINOR.PATCH").
SINEW_API const char* sinew_version(void);
// 0 if a program built with headers of version major.minor, whose public structs have the n
// sizes in bytes listed in sinew_check_header's order, can use this library; else -1 with
// err saying what differs. Bindings that mirror the structs (Python's ctypes) call it too.
SINEW_API int sinew_abi_check(int major, int minor, int n, const size_t* sizes, sinew_error* err);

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

// SINEW_SITE: the named points of the limb file (<site name body pos/>: the hand, the paw).
typedef enum sinew_kind { SINEW_JOINT = 0, SINEW_MUSCLE = 1, SINEW_BODY = 2, SINEW_SITE = 3, SINEW_CONTACT = 4 } sinew_kind;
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
// 1 if joint j slides (its q in metres: a <support>'s pelvis_x and pelvis_y, a file's type="slide"),
// 0 for a hinge (q in radians), -1 if j is not a joint of m.
SINEW_API int sinew_joint_is_slide(const sinew_model* m, int j);

// Muscle i's parameters as loaded (SI): optimal fascicle length L0 [m], maximal isometric
// force F0 [N] (31.8 N/cm^2 x PCSA), tendon length at F0 L0T [m], longest path over the joint
// ranges lmt_max [m], pennation at L0 [rad], mass [kg]. 0, or -1 if i is out of range.
typedef struct sinew_muscle_params {
  double l0, f0, l0t, lmt_max, pennation, mass;
} sinew_muscle_params;
SINEW_API int sinew_muscle_get_params(const sinew_model* m, int i, sinew_muscle_params* p);
// Muscle i's fibre groups: their count (-1 if i is out of range), and group k's fibre-type
// name and share of the muscle's PCSA (0, or -1 if k is out of range).
SINEW_API int sinew_muscle_fibre_count(const sinew_model* m, int i);
SINEW_API int sinew_muscle_fibre(const sinew_model* m, int i, int k, const char** type, double* fraction);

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
  const char* path;             // the muscle core's path (sinew_path_name) its muscles and
                                // spindles step on; NULL or "": the fastest available. An
                                // unknown or unavailable one is an error. The library reads
                                // no environment: the command passes SINEW_VM_PATH here.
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
// Steps since the last reset whose base excitation input (SINEW_EXCITATION, before reflexes)
// lay outside [0, 1] for some muscle and was clamped into it: a clamp is documented, and
// counted here so that it is never silent (`sinew run` tables are checked at load instead).
SINEW_API long sinew_clamped_steps(const sinew_data* d);
SINEW_API double sinew_dt(const sinew_data* d);
// 1 after a step failed (until sinew_reset or sinew_set_state).
SINEW_API int sinew_failed(const sinew_data* d);

// The muscle core's implementations, its "paths" (the scalar step and SIMD lanes over
// muscles, <sinew/vm.h>), which give the same bits. Path k's name (NULL past the last), and
// 1 if this build and CPU run it.
SINEW_API const char* sinew_path_name(int k);
SINEW_API int sinew_path_available(int k);
// The path a data's muscles and spindles step on (sinew_options' path, else the fastest
// available), and a change of it between steps: 0, or -1 with err (nothing changed) if name
// is unknown or not available here.
SINEW_API const char* sinew_data_path(const sinew_data* d);
SINEW_API int sinew_set_path(sinew_data* d, const char* name, sinew_error* err);

// Every input and output, described once: X(ID, name, column, unit, kind, width, doc). The
// enums below, sinew_input_name / _unit, sinew_output_name / _unit, the recorder's columns and
// Python's properties (through sinew_output_info) all come from these tables. name: the
// lookups' and Python's; column: the column suffix(es) of the tables that hold it
// ("<muscle>.lce"; a comma list for x y z; "" where no table does); unit: as text, "1" for a
// dimensionless one (a slide's q and qd are m and m/s); kind: SINEW_JOINT, SINEW_MUSCLE,
// SINEW_CONTACT or SINEW_BODY, whose count sizes the array; width: values per one of them (x y
// z: ncontact x 3 or nbody x 3, row-major).
// The order is the ABI (the enums' values): append only.
//
// Inputs: writable arrays that the next step reads (and that keep their values until
// written again, or until a schedule or reflex of this data sets them at a step's start).
// SINEW_EXCITATION is held over the step; SINEW_EXCITATION_RATE is its slope across the step
// (0), limited so that the excitation u stays in [0, 1] over the step: to (1 - u)/dt where
// u + rate dt > 1, to -u/dt where u + rate dt < 0 (within 1e-12; 0 where u was clamped).
// SINEW_JOINT_TORQUE is positive along increasing q, within [-1e4, 1e4] N m (a perturbation
// table's range); on a slide (sinew_joint_is_slide) a force [N] along it.
#define SINEW_INPUT_TABLE(X)                                                                                       \
  X(SINEW_EXCITATION, "excitation", "excitation", "1", SINEW_MUSCLE, 1, "excitation, in [0, 1] (clamped)")      \
  X(SINEW_EXCITATION_RATE, "excitation_rate", "", "1/s", SINEW_MUSCLE, 1, "the excitation's slope over the step") \
  X(SINEW_GAMMA_DYNAMIC, "gamma_dynamic", "gamma_dynamic", "pps", SINEW_MUSCLE, 1,                               \
    "dynamic fusimotor drive, in [0, 1000]")                                                                     \
  X(SINEW_GAMMA_STATIC, "gamma_static", "gamma_static", "pps", SINEW_MUSCLE, 1,                                  \
    "static fusimotor drive, in [0, 1000]")                                                                      \
  X(SINEW_JOINT_TORQUE, "joint_torque", "torque", "N m", SINEW_JOINT, 1,                                         \
    "external torque about the hinge (a slide's force [N])")

// Outputs: arrays describing the instant sinew_time (all of one instant), updated in place
// by every step, reset and restore. The joint angles are read back from ODE's hinges, so at
// t = 0 they may differ from the angles given by rounding (1e-16 rad). SINEW_EXCITATION_USED
// is the excitation the last step used (after reflexes, clamped), its value at the step's
// start (with a rate, the step ramps from it); 0 before the first step. muscles.csv's
// <muscle>.excitation at t is instead the one the step from t uses (the recorder composes it:
// sinew_excitation_for_step). The ground contacts' outputs (a limb file's <contact> spheres
// and <ground>) are of the step that reached the instant, in the world frame, y up in a
// planar limb; a body's centre of pressure is its contact points weighted by normal force
// (unloaded, their mean).
#define SINEW_OUTPUT_TABLE(X)                                                                                     \
  X(SINEW_Q, "q", "q", "rad", SINEW_JOINT, 1, "joint angle (a slide's position [m])")                           \
  X(SINEW_QD, "qd", "qd", "rad/s", SINEW_JOINT, 1, "joint angular velocity (a slide's [m/s])")                 \
  X(SINEW_LMT, "lmt", "lmt", "m", SINEW_MUSCLE, 1, "path (musculotendon) length")                               \
  X(SINEW_VMT, "vmt", "vmt", "m/s", SINEW_MUSCLE, 1, "path lengthening velocity")                               \
  X(SINEW_LCE, "lce", "lce", "m", SINEW_MUSCLE, 1, "fascicle length")                                           \
  X(SINEW_VCE, "vce", "vce", "m/s", SINEW_MUSCLE, 1, "fascicle velocity")                                       \
  X(SINEW_ACE, "ace", "ace", "m/s^2", SINEW_MUSCLE, 1, "fascicle acceleration")                                 \
  X(SINEW_FORCE, "force", "force", "N", SINEW_MUSCLE, 1, "tendon force")                                        \
  X(SINEW_ACTIVATION, "activation", "activation", "1", SINEW_MUSCLE, 1, "the active state, sum of weight x Af") \
  X(SINEW_U_EFF, "u_eff", "u_eff", "1", SINEW_MUSCLE, 1, "filtered excitation")                                 \
  X(SINEW_IA, "ia", "ia", "pps", SINEW_MUSCLE, 1, "spindle primary rate")                                       \
  X(SINEW_II, "ii", "ii", "pps", SINEW_MUSCLE, 1, "spindle secondary rate")                                     \
  X(SINEW_IB, "ib", "ib", "pps", SINEW_MUSCLE, 1, "tendon organ rate")                                          \
  X(SINEW_POWER, "power", "power", "W", SINEW_MUSCLE, 1, "Tsianos 2012 energy rate")                            \
  X(SINEW_ENERGY, "energy", "energy", "J", SINEW_MUSCLE, 1, "the energy rate's integral since t = 0")           \
  X(SINEW_EXCITATION_USED, "excitation_used", "", "1", SINEW_MUSCLE, 1, "the excitation the last step used")    \
  X(SINEW_CONTACT_FORCE, "contact_force", "fx,fy,fz", "N", SINEW_CONTACT, 3, "the ground's force on the body")  \
  X(SINEW_CONTACT_DEPTH, "contact_depth", "depth", "m", SINEW_CONTACT, 1, "its depth in the ground, 0 off it")  \
  X(SINEW_CONTACT_ON, "contact_on", "on", "1", SINEW_CONTACT, 1, "1 touching the ground, else 0")               \
  X(SINEW_GRF, "grf", "grf_x,grf_y,grf_z", "N", SINEW_BODY, 3, "the body's contacts' summed force")            \
  X(SINEW_COP, "cop", "cop_x,cop_y,cop_z", "m", SINEW_BODY, 3, "its centre of pressure on the ground")

#define SINEW_ENUM_ITEM_(id, ...) id,
typedef enum sinew_input { SINEW_INPUT_TABLE(SINEW_ENUM_ITEM_) SINEW_NINPUT } sinew_input;
typedef enum sinew_output { SINEW_OUTPUT_TABLE(SINEW_ENUM_ITEM_) SINEW_NOUTPUT } sinew_output;
SINEW_API double* sinew_inputs(sinew_data* d, sinew_input which);
SINEW_API const double* sinew_outputs(const sinew_data* d, sinew_output which);
// The name of an output or input ("q", "lmt", ..., "excitation"), for recorders and bindings.
SINEW_API const char* sinew_output_name(sinew_output which);
SINEW_API const char* sinew_input_name(sinew_input which);
// Their units as text: "rad", "m/s", "N", "pps", "N m", ...; "1" for dimensionless ones.
SINEW_API const char* sinew_output_unit(sinew_output which);
SINEW_API const char* sinew_input_unit(sinew_input which);
// The tables themselves, for bindings that read them at load (Python): the count (SINEW_NINPUT,
// SINEW_NOUTPUT), and row i's fields as SINEW_INPUT_TABLE / SINEW_OUTPUT_TABLE give them (any
// pointer may be NULL; kind a sinew_kind). 0, or -1 if i is out of range (nothing written).
SINEW_API int sinew_input_count(void);
SINEW_API int sinew_input_info(int i, const char** name, const char** column, const char** unit, int* kind, int* width,
                               const char** doc);
SINEW_API int sinew_output_count(void);
SINEW_API int sinew_output_info(int i, const char** name, const char** column, const char** unit, int* kind,
                                int* width, const char** doc);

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
// The same loops given in memory instead of a file (n 0: none): from and to name muscles,
// afferent is "ia", "ii" or "ib", and the values are checked as a file's are. The model's
// reflex overrides ("reflex.<from>.<afferent>.<to>.<attr>", sinew_load_overrides) apply to
// file and list alike. 0, or -1 with err (no loops then).
typedef struct sinew_reflex {
  const char* from;
  const char* afferent;
  const char* to;
  double gain;                  // excitation per pps, in [-1, 1]
  double delay;                 // [s], in [0, 1]
  double threshold;             // [pps], in [0, 1000]
} sinew_reflex;
SINEW_API int sinew_set_reflexes(sinew_data* d, const sinew_reflex* loops, int n, sinew_error* err);
// The shortest reflex delay in steps (0 when there are none).
SINEW_API int sinew_reflex_min_delay(const sinew_data* d);

// A locomotor controller (XML, README "The stepping cat"): phases, each with an excitation
// pattern per muscle over the time since the phase began and reflex loops of its own (the
// reflex semantics above, on in that phase alone), and transition rules that read this
// data's own state (joint angles, delayed afferents, tendon forces, ground contacts, time in
// phase; combined with all/any). At each step's start, after the tables, the rules of the
// current phase are tried in file order against the instant (at most one move per step), the
// phase's pattern sets the base excitation of every muscle the controller drives (0 in the
// phases that do not drive it), then the callback controller runs. The model's reflex
// overrides do not reach its loops. Its phase and delay lines are part of the state (a state
// restores only into a data with the same controller). A load starts its initial phase at the
// data's current step; sinew_reset restarts it. Loading (a file, or NULL: none) first removes
// the current one and sets the base excitation of the muscles it drove to 0; a file that
// fails leaves none. A held start (sinew_reset_held) keeps its held excitations only for the
// muscles the controller does not drive. 0, or -1 with err naming the file, line and field.
SINEW_API int sinew_load_controller(sinew_data* d, const char* path, sinew_error* err);
// Its phases: their count (0 without a controller) and names (NULL out of range).
SINEW_API int sinew_controller_phase_count(const sinew_data* d);
SINEW_API const char* sinew_controller_phase_name(const sinew_data* d, int k);
// The phase the step from this instant runs in (its rules applied to the instant), and the
// time since that phase began [s] (0 at the instant it begins); -1 and NaN without one.
SINEW_API int sinew_controller_phase(const sinew_data* d);
SINEW_API double sinew_controller_phase_time(const sinew_data* d);

// ---------------------------------------------------------------------------
// state

// The whole state (joints, bodies, muscles, spindles, tendon organs, reflex delay lines,
// time) as bytes: restored into a data of the same model (in this process), stepping
// continues bit for bit as the original does after sinew_get_state, and taking a state does
// not change the data (the restore puts ODE's orientations back bit for bit). Inputs are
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
// The state in a file (staged: complete or not at all) and back: a file saved by one process
// restores into a data of a model loaded from the same limb file and overrides in another
// process of the same build. 0, or -1 with err (a file of another model or build is refused).
SINEW_API int sinew_state_save(sinew_data* d, const char* path, sinew_error* err);
SINEW_API int sinew_state_load(sinew_data* d, const char* path, sinew_error* err);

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

// The recorder's files, described once: X(ID, flag, name, doc); name is the file's stem and
// run.h5's group. SINEW_RECORD_STO writes the first two again as .sto (needs nrows).
// SINEW_RECORD_H5 writes DIR/run.h5 instead of the CSV files: a group per table, a float64
// dataset per column (its "unit" attribute), the run's inputs as the file's attributes
// (sinew_version, limb, ...); SINEW_RECORD_COMPRESS gzips its datasets (level 1, after a
// byte shuffle). SINEW_RECORD_CONTACTS is for a limb with ground contacts (t, per contact fx,
// fy [fz] [N], depth [m], on; per body with contacts grf_x, grf_y [grf_z] [N], cop_x [cop_z]
// [m]; nothing for other limbs), SINEW_RECORD_CONTROLLER for a data with a locomotor
// controller loaded when the recorder opens (t, phase: the index of the phase the step from
// t runs in, phase_time [s]; nothing else).
#define SINEW_RECORD_TABLE(X)                                                                                    \
  X(SINEW_RECORD_KINEMATICS, 1, "kinematics", "DIR/kinematics.csv: t, <joint>.q, <joint>.qd")                  \
  X(SINEW_RECORD_MUSCLES, 2, "muscles", "DIR/muscles.csv: t, per muscle excitation, lmt, ..., energy, af_<type>") \
  X(SINEW_RECORD_AFFERENTS, 4, "afferents", "DIR/afferents.csv: t, per muscle ia, ii, ib")                     \
  X(SINEW_RECORD_STO, 8, "sto", "kinematics and muscles again as OpenSim .sto")                                \
  X(SINEW_RECORD_H5, 16, "h5", "DIR/run.h5 instead of the CSV files")                                          \
  X(SINEW_RECORD_COMPRESS, 32, "compress", "run.h5's datasets gzipped")                                        \
  X(SINEW_RECORD_CONTACTS, 64, "contacts", "DIR/contacts.csv: the ground contacts, per contact and body")      \
  X(SINEW_RECORD_CONTROLLER, 128, "controller", "DIR/controller.csv: t, phase, phase_time")

#define SINEW_RECORD_ITEM_(id, flag, ...) id = flag,
typedef enum sinew_record { SINEW_RECORD_TABLE(SINEW_RECORD_ITEM_) } sinew_record;
// The table for bindings: its count, and row i's flag, name and doc (any pointer NULL). 0, or
// -1 if i is out of range.
SINEW_API int sinew_record_count(void);
SINEW_API int sinew_record_info(int i, int* flag, const char** name, const char** doc);

typedef struct sinew_recorder sinew_recorder;
// Stage the files of `what` in the folder dir (made if missing); nrows is the number of rows
// the .sto headers announce (with SINEW_RECORD_STO at least 1, and commit fails unless that
// many rows were written). NULL with err.
SINEW_API sinew_recorder* sinew_recorder_open(const sinew_data* d, const char* dir, int what, long nrows,
                                              sinew_error* err);
// The same, writing only the columns `outputs` names (NULL: all): a comma-separated list of
// fields ("q,qd,force,lce,ia,ib": that column of every joint or muscle), column names
// ("r_elbow_flex.q") or patterns with '*' ("BIClong.*"); t is always written, and a table
// none of whose columns is named is not written. A name that matches no column: NULL with
// err naming it, and nothing made.
SINEW_API sinew_recorder* sinew_recorder_open_outputs(const sinew_data* d, const char* dir, int what, long nrows,
                                                      const char* outputs, sinew_error* err);
// An attribute of run.h5 (the run's inputs: "excitation", "dt", ...); nothing for CSV files.
SINEW_API int sinew_recorder_attr(sinew_recorder* r, const char* key, const char* value, sinew_error* err);
SINEW_API int sinew_recorder_attr_num(sinew_recorder* r, const char* key, double value, sinew_error* err);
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
  int hold;                     // 1: start held at q0 (sinew_hold with cocontraction, then
                                // sinew_reset_held), the held excitations as the base (no
                                // excitation table); a pose that cannot be held: returns 1
  double cocontraction;         // the hold's floor on every excitation, in [0, 1)
  int format;                   // SINEW_FORMAT_CSV (0): the CSV files; SINEW_FORMAT_H5: DIR/run.h5
  int compress;                 // 1: gzip run.h5's datasets (SINEW_RECORD_COMPRESS)
  const char* outputs;          // the columns written (sinew_recorder_open_outputs), NULL: all
  int sto;                      // the .sto twins: 0 the format's default (with CSV yes, with
                                // HDF5 no), 1 always, -1 never
  // what frames show over the limb (movie or frames; sinew_renderer_overlay takes the same)
  int labels;                   // 1: the muscles' names beside them
  const char* panel;            // "r_elbow_flex.q,BIClong.force,...": a readout of these columns
                                // (as the CSVs name them) with a trace of each; NULL: none
  const char* show;             // "ia", "ii" or "ib": rings on the muscles following that rate
  const char* controller;       // a locomotor controller file (sinew_load_controller), or NULL:
                                // DIR/controller.csv (SINEW_RECORD_CONTROLLER) records its phase;
                                // with hold, the muscles it drives leave the held excitations
  const char* path;             // the muscle core's path, as sinew_options' (NULL: the fastest)
} sinew_run_options;
#define SINEW_FORMAT_CSV 0
#define SINEW_FORMAT_H5 1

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
  int movie, frames;            // DIR/movie.mp4, DIR/frames/NNNNNN.png of the prescribed
  int fps, width, height;       // motion, as sinew_run films (0: 30 fps, 640x480)
  const char* camera;           // a .cam file (required for movie or frames)
  int labels;                   // overlays as sinew_run_options' labels, panel and show
  const char* panel;
  const char* show;
  const char* path;             // the muscle core's path, as sinew_options' (NULL: the fastest)
} sinew_replay_options;
typedef struct sinew_replay_result {
  long rows;
  double span;
  int plotted[2];               // the plotted muscles
  double rigid_mean[2], rigid_max[2];  // |fascicle - rigid-tendon fascicle| [m], mean and max
  long frames;                  // frames drawn (movie or frames)
} sinew_replay_result;
SINEW_API int sinew_replay(const sinew_model* m, const sinew_replay_options* o, sinew_replay_result* res,
                           sinew_error* err);

// ---------------------------------------------------------------------------
// sweeps: many runs of one limb (`sinew sweep`)

typedef struct sinew_sweep_options {
  const char* limb;             // the limb file
  const char* params_csv;       // SWEEP.csv: a header of override keys (as sinew_load_overrides
                                // takes them) and the optional columns excitation, reflex,
                                // perturb, fusimotor, controller (file names; empty: the run
                                // options') and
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
  const char* summary;          // sweep.csv's metrics, comma-separated (NULL: "q_final,force_peak"):
                                // q_final, excursion (max - min of q) per joint [rad];
                                // force_peak, force_mean [N], ia_mean, ib_mean [pps] per muscle;
                                // over every instant of the run, gathered while it steps
} sinew_sweep_options;

typedef struct sinew_sweep_result {
  int runs, ok, failed;
  int first_failed;             // the first failed run (its error in err), when failed > 0
} sinew_sweep_result;

// Run every row of the table; DIR/sweep.csv gets one row per run: run, the row's parameters,
// its exit status (as `sinew run` would exit), then the summary's metrics (by default the final
// joint angles <joint>.q_final [rad] and peak tendon forces <muscle>.force_peak [N]). Each run is byte for byte what `sinew run`
// gives with the same options. 0 (even when runs failed: see res and sweep.csv), 2 bad
// input (the table, the limb), 3 stopped by poll.
SINEW_API int sinew_sweep(const sinew_sweep_options* o, sinew_sweep_result* res, sinew_error* err);

// ---------------------------------------------------------------------------
// geometry of a pose, without a data or a step

// At joint angles q (njoint, rad): every muscle's path length lmt [m] (nmuscle), its moment
// arms r_mj = -dl_mt/dq_j [m] (nmuscle x njoint, muscle-major: r[m * njoint + j]; what `sinew
// moment-arms` prints), and the gravity torque about each joint [N m] (njoint, positive along
// increasing q). Any output may be NULL. 0, or -1 with err.
SINEW_API int sinew_pose_geometry(const sinew_model* m, const double* q, double* lmt, double* moment_arm,
                                  double* gravity_torque, sinew_error* err);

// Where the bodies are at the data's instant: body b's origin [m] (3) and rotation (body to
// world, row-major 3 x 3) (9), either NULL; a point fixed on body b at local (body frame, m):
// its world position [m] and velocity [m/s] (either NULL). Body 0 is the fixed root; bodies
// are named by sinew_model_name(m, SINEW_BODY, b). 0, or -1 with err if b is out of range.
SINEW_API int sinew_body_pose(const sinew_data* d, int b, double* pos, double* R, sinew_error* err);
SINEW_API int sinew_point(const sinew_data* d, int b, const double* local, double* pos, double* vel,
                          sinew_error* err);
// The Jacobian of that point's world position with respect to q at joint angles q: 3 x njoint,
// row-major (jac[i * njoint + j] = d pos_i / d q_j) [m/rad]. 0, or -1 with err.
SINEW_API int sinew_point_jacobian(const sinew_model* m, const double* q, int b, const double* local, double* jac,
                                   sinew_error* err);
// Site s's world position [m] and velocity [m/s] at the data's instant (either NULL), its
// body and its place on it (local, body frame [m]; either NULL), and its Jacobian at joint
// angles q as sinew_point_jacobian gives it. 0, or -1 with err if s is out of range.
SINEW_API int sinew_site(const sinew_data* d, int s, double* pos, double* vel, sinew_error* err);
SINEW_API int sinew_site_frame(const sinew_model* m, int s, int* body, double* local);
SINEW_API int sinew_site_jacobian(const sinew_model* m, const double* q, int s, double* jac, sinew_error* err);
// The moment arms at the data's joint angles, as sinew_pose_geometry gives them.
SINEW_API int sinew_moment_arms(const sinew_data* d, double* moment_arm, sinew_error* err);

// ---------------------------------------------------------------------------
// held postures: the constant excitations that hold a pose, and a data started there

// The muscles' settling time at a held posture [s]: every muscle-core state (filtered
// excitation, firing rates, Af, sag, yield, fascicle) has settled to its steady state for the
// held excitations well within it (the slowest, yield's 200 ms, is not excited at rest).
#define SINEW_HOLD_SETTLE_S 2.0

typedef struct sinew_hold_options {
  double cocontraction;         // every muscle's excitation is at least this, in [0, 1) (0)
  const double* joint_torque;   // external torque held against, per joint [N m], positive
                                // along increasing q (NULL: none)
  double tolerance;             // largest residual joint torque accepted [N m] (0: 1e-6)
  double dt;                    // the muscle core's step while settling [s] (0: 1 ms); a
                                // data with another dt settles to the same state within 1e-9
  const char* path;             // the muscle core's path, as sinew_options' (NULL: the fastest)
} sinew_hold_options;

typedef struct sinew_hold_result {
  double max_residual;          // the largest |residual| over the joints [N m]
  int worst_joint;              // the joint it is at
  int iterations;               // linearised solves taken
} sinew_hold_result;

// Static optimisation with Virtual Muscle's own steady state: the constant excitations u
// (nmuscle, written to excitation) that hold the limb at q (njoint, rad) at rest against
// gravity and joint_torque, minimising the sum over muscles of the squared steady-state
// activation (sum of weight x Af, SINEW_ACTIVATION) subject to the joints' moment balance
//   sum_m r_mj(q) F_m(u_m) + tau_gravity_j(q) + tau_external_j = 0   for every joint j,
// with cocontraction <= u_m <= 1, where F_m(u) is the tendon force after the muscle has settled
// at its path length for SINEW_HOLD_SETTLE_S (sinew_reset_held) and r_mj = -dl_mt/dq_j. Solved
// by sequential quadratic programming on exact steady states (each linearisation from a
// settled force and its finite-difference slope; each box-bounded QP by semismooth Newton on
// its multipliers). residual (njoint, NULL: not wanted) gets each joint's residual torque
// [N m]. 0: held within the tolerance; 1: the pose cannot be held within [cocontraction, 1]
// (excitation and residual hold the best found; err names the joint and the residual); -1:
// bad input (err).
SINEW_API int sinew_hold(const sinew_model* m, const double* q, const sinew_hold_options* opt, double* excitation,
                         double* residual, sinew_hold_result* res, sinew_error* err);
// sinew_reset to q0 at rest, then every muscle settled at the constant excitation
// (nmuscle, in [0, 1]) for SINEW_HOLD_SETTLE_S with the bodies held still, the spindles and
// tendon organs at their static equilibrium for that state, energy 0, t = 0; SINEW_EXCITATION
// is set to excitation (rate 0) and the reflex history holds the held afferents. With
// sinew_hold's excitations the data then stays at q0. 0, or -1 with err.
SINEW_API int sinew_reset_held(sinew_data* d, const double* q0, const double* excitation, sinew_error* err);
// Write constant excitations (nmuscle) as an excitation table for sinew_load_excitation and
// `sinew run --excitation`: the header t,<muscle>..., then one row at t = 0 (a table holds
// its last row's values after its end). Staged: the file appears complete or not at all.
SINEW_API int sinew_write_excitation(const sinew_model* m, const double* excitation, const char* path,
                                     sinew_error* err);

// ---------------------------------------------------------------------------
// frames and movies of any data, drawn as `sinew run --movie` draws them

typedef struct sinew_renderer sinew_renderer;
// An off-screen renderer (OSMesa) of width x height pixels (16 to 8192 a side) with the
// camera file camera_file (renders/NAME.cam). NULL with err.
SINEW_API sinew_renderer* sinew_renderer_new(const sinew_model* m, const char* camera_file, int width, int height,
                                             sinew_error* err);
SINEW_API void sinew_renderer_free(sinew_renderer* r);  // NULL is a no-op
SINEW_API int sinew_renderer_size(const sinew_renderer* r, int* width, int* height);
// Draw the data's instant (bodies, muscles coloured by activation, fascicles, time stamp):
// RGBA pixels, row 0 at the top, width x height x 4 bytes owned by the renderer and valid
// until its next frame. NULL with err. sinew_render_png writes the frame as a PNG (staged).
SINEW_API const unsigned char* sinew_render(sinew_renderer* r, const sinew_data* d, sinew_error* err);
SINEW_API int sinew_render_png(sinew_renderer* r, const sinew_data* d, const char* path, sinew_error* err);
// What the renderer's frames show over the limb, as sinew_run_options' labels, panel and show
// (panel, show NULL: none). 0, or -1 with err naming an unknown column or rate (the renderer
// keeps its previous overlays then). A panel's traces hold the frames rendered since.
SINEW_API int sinew_renderer_overlay(sinew_renderer* r, int labels, const char* panel, const char* show,
                                     sinew_error* err);

typedef struct sinew_movie sinew_movie;
// An H.264 MP4 (yuv420p, even sizes) through ffmpeg, staged: the file appears at
// sinew_movie_close only if ffmpeg succeeded; sinew_movie_free before that removes it.
SINEW_API sinew_movie* sinew_movie_open(const char* path, int width, int height, int fps, sinew_error* err);
SINEW_API int sinew_movie_frame(sinew_movie* mv, const unsigned char* rgba, sinew_error* err);
SINEW_API int sinew_movie_close(sinew_movie* mv, sinew_error* err);
SINEW_API void sinew_movie_free(sinew_movie* mv);  // NULL is a no-op

// ---------------------------------------------------------------------------
// the commands' own experiments and checks: one muscle or one spindle driven by a table
// (`sinew muscle`, `sinew spindle`), one pose drawn (`sinew still`), moment arms about one
// joint (`sinew moment-arms`), and the bounds every run's time stepping shares. The runs
// return as sinew_run does: 0 done; 1 the run failed (err names the time and the muscle, or
// the write that failed); 2 bad input (err names the file, line and field; an output that
// cannot be created); 3 stopped by the caller. Nothing is written unless 0.

// Called now and then with the fraction of the run done, in [0, 1] (0 while its table
// loads), and the options' user pointer: nonzero stops the run (it returns 3).
typedef int (*sinew_progress)(double fraction, void* user);

typedef struct sinew_muscle_run_options {
  const char* muscle;           // MUSCLE.xml: one <muscle> (its fibre types from its fiber_types
                                // attribute, else fiber_types.xml beside it)
  const char* drive;            // DRIVE.csv: t [s] strictly increasing; one activation input, u
                                // [0, 1] | fes_amp [0, 1] with fes_rate [pps] | fenv [f0.5]; one
                                // length input, lmt (path) [m] | lce (fascicle clamped) [m];
                                // linear between rows, a row inside a step splitting it
  double dt, out_dt;            // step and output interval [s]; 0: 1 ms (sinew_check_steps' bounds)
  const char* out;              // the CSV (t, lmt, lce, vce, ace [SI], lce_norm, vce_norm, force
                                // [N], force_norm, per fibre group <type>.fenv, .feff, .af [.y]
                                // [.s], then u_eff with continuous recruitment), staged; NULL
                                // or "-": standard output, once complete
  sinew_progress progress;      // NULL: none
  void* user;
  const char* path;             // the muscle core's path, as sinew_options' (NULL: the fastest)
} sinew_muscle_run_options;

typedef struct sinew_muscle_run_result {
  char name[64];                // the muscle's name
  double span;                  // the time simulated: the drive's span of t [s]
  double f0;                    // its maximal isometric force F0 [N]
  double lmax;                  // its longest fascicle, L_max, as a multiple of L0 [1]
} sinew_muscle_run_result;

// `sinew muscle`: one musculotendon unit (the muscle core, <sinew/vm.h>) from the drive's
// first time to its last. res may be NULL.
SINEW_API int sinew_muscle_run(const sinew_muscle_run_options* o, sinew_muscle_run_result* res, sinew_error* err);

typedef struct sinew_spindle_run_options {
  const char* drive;            // DRIVE.csv: t [s]; l, the fascicle length [L0] in [0.5, 1.8];
                                // optional v [L0/s] and a [L0/s^2] (both or neither: without them,
                                // central differences of the interpolated l over +-5 ms);
                                // optional gamma_dynamic, gamma_static [pps] in [0, 1000] (0 when
                                // absent); linear between rows, a row inside a step splitting it
  double dt, out_dt;            // step and output interval [s]; 0: 1 ms
  const char* out;              // the CSV (t, l, v, a, ia, ii [pps], per fibre bag1, bag2, chain:
                                // act, tension [FU], x [L0], ap_pri, and ap_sec for bag2 and
                                // chain [pps]), staged; NULL or "-": standard output
  sinew_progress progress;      // NULL: none
  void* user;
} sinew_spindle_run_options;

typedef struct sinew_spindle_run_result {
  long rows;                    // rows written
  double span;                  // the time simulated [s]
} sinew_spindle_run_result;

// `sinew spindle`: the Mileusnic 2006 spindle of <sinew/spindle.h> (spindle_params_default),
// started at its static equilibrium at the first row. res may be NULL.
SINEW_API int sinew_spindle_run(const sinew_spindle_run_options* o, sinew_spindle_run_result* res, sinew_error* err);

typedef struct sinew_still_options {
  const double* q;              // joint angles [rad] (NULL: the model's init), each finite and in
                                // its joint's range
  const char* camera;           // the camera file (renders/NAME.cam)
  int width, height;            // pixels, 16 to 8192 a side (0: 640x480)
  const char* out;              // the PNG, staged
  int (*stop)(void* user);      // asked before the PNG moves into place: nonzero stops (3)
  void* user;
} sinew_still_options;

// `sinew still`: the limb at q, muscles at rest (activation 0, fascicles at passive
// equilibrium along their paths), drawn off-screen without a time stamp; 2 also for a camera
// file that cannot be read, 1 if the renderer cannot start.
SINEW_API int sinew_still(const sinew_model* m, const sinew_still_options* o, sinew_error* err);

// 1 if muscle i's path crosses joint j (has points on both sides of it), 0 if not, -1 if i or
// j is out of range.
SINEW_API int sinew_muscle_spans(const sinew_model* m, int i, int j);
// At joint angles q (njoint, rad): every muscle's path length lmt [m] (nmuscle) and its moment
// arm about joint j alone, r_i = -dlmt_i/dq_j [m] (nmuscle; about a slide, m per m), from the
// path velocity at a unit rate of j: one row of `sinew moment-arms` (sinew_pose_geometry gives
// every joint's). Either output may be NULL. 0, or -1 with err.
SINEW_API int sinew_moment_arms_about(const sinew_model* m, const double* q, int j, double* lmt, double* moment_arm,
                                      sinew_error* err);
// x as the CSV files write it, the shortest text that reads back to x (%g's layout), into buf
// (32 bytes always suffice). Returns the text's length; cut short, as snprintf, if size is less.
SINEW_API int sinew_format_double(char* buf, size_t size, double x);

// The bounds of every run's time stepping: dt in [1e-6, 1e-2] s, out_dt [s] not shorter
// than dt and (unless any_out_dt) a whole multiple of it, at most 1e9 steps over span [s].
// 0 with *nsteps and *out_every (steps per output row; either may be NULL) set, or -1 with
// err saying why (naming the options --dt and --out-dt).
SINEW_API int sinew_check_steps(double dt, double out_dt, double span, int any_out_dt, long* nsteps, long* out_every,
                                sinew_error* err);
// 1 if ffmpeg (movies) is on the PATH, else 0.
SINEW_API int sinew_have_ffmpeg(void);
// err on standard error as the sinew command prints it: "sinew: FILE:LINE: message" (the file
// and line where known).
SINEW_API void sinew_print_error(const sinew_error* err);
// the building blocks of sinew_run, sinew_replay and sinew_sweep, which use this header alone

// The model's identity: the 64-bit FNV-1a hash of its parsed parameters that a state names
// (the same in every process for one file and overrides); 0 for NULL.
SINEW_API unsigned long long sinew_model_hash(const sinew_model* m);
// The parameter overrides the model was loaded with (sinew_load_overrides), as given: their
// count, and override k's key with its value (NULL, value untouched, if k is out of range).
SINEW_API int sinew_model_override_count(const sinew_model* m);
SINEW_API const char* sinew_model_override(const sinew_model* m, int k, double* value);
// 1 if the limb is planar (every hinge about z, every body in z = 0: its contacts' and
// centres of pressure's z are left out of the tables), 0 if not, -1 for NULL.
SINEW_API int sinew_model_planar(const sinew_model* m);
// The body that ground contact k is fixed to (sinew_model_name(m, SINEW_BODY, b)), -1 if k is
// out of range.
SINEW_API int sinew_contact_body(const sinew_model* m, int k);
// The fascicle length [m] that muscle i would have at path length lmt [m] with a rigid tendon
// at its length at F0: (lmt - L0T) / cos(pennation at L0). NaN if i is out of range.
SINEW_API double sinew_muscle_rigid_fascicle(const sinew_model* m, int i, double lmt);

// Af per fibre group of the data's instant: the PCSA-weighted mean fraction of activation
// over the units of each group [-], muscle by muscle, groups in sinew_muscle_fibre's order
// (sum over the muscles of sinew_muscle_fibre_count values; muscles.csv's
// <muscle>.af_<type>). 0, or -1 if d or af is NULL.
SINEW_API int sinew_fibre_activation(const sinew_data* d, double* af);
// The excitation (nmuscle, in [0, 1]) and its rate [1/s] that the step from this instant will
// use: SINEW_EXCITATION after the excitation table and the controller's pattern, plus the
// reflexes, clamped and rate-limited as the step does (muscles.csv's <muscle>.excitation).
// Changes nothing.
SINEW_API void sinew_excitation_for_step(const sinew_data* d, double* excitation, double* rate);
// sinew_controller_phase and sinew_controller_phase_time at once (the rules tried once): the
// phase, with the time in it [s] in phase_time (-1 and NaN without a controller).
SINEW_API int sinew_controller_now(const sinew_data* d, double* phase_time);

// The tables of sinew_load_excitation, _fusimotor and _perturbation, with a stop asked now and
// then while a long file is read (stop NULL: never; nonzero stops the read). 0; -1 with err
// naming the file, line and field; 1 when stop asked (nothing loaded, err says so).
typedef enum sinew_table { SINEW_TABLE_EXCITATION = 0, SINEW_TABLE_FUSIMOTOR, SINEW_TABLE_PERTURBATION } sinew_table;
SINEW_API int sinew_load_table(sinew_data* d, sinew_table which, const char* path, int (*stop)(void* user),
                               void* user, sinew_error* err);
// The last time of the loaded excitation table [s], in the table's own time; NaN without one.
SINEW_API double sinew_excitation_end(const sinew_data* d);
// The tables' time origin t0 [s] (0): a data's tables are read at t0 + steps x dt, so a table
// whose time starts at t0 (a replay's) runs from the data's t = 0. Kept by sinew_reset; a
// fusimotor table loaded before the first step settles the spindles at its value at t0. 0, or
// -1 with err if t0 is not finite.
SINEW_API int sinew_set_table_origin(sinew_data* d, double t0, sinew_error* err);
SINEW_API double sinew_table_origin(const sinew_data* d);

// A joint-angle table (t [s], then <joint> columns in degrees or <joint>.q columns in
// radians, as `sinew replay --kinematics` takes it), read against m's joints. 0 with *out;
// -1 with err naming the file, line and field; 1 when stop asked (as sinew_load_table).
typedef struct sinew_kinematics sinew_kinematics;
SINEW_API int sinew_kinematics_load(const sinew_model* m, const char* path, int (*stop)(void* user), void* user,
                                    sinew_kinematics** out, sinew_error* err);
SINEW_API void sinew_kinematics_free(sinew_kinematics* k);  // NULL is a no-op
// Its first and last times [s]. 0, or -1 for NULL.
SINEW_API int sinew_kinematics_span(const sinew_kinematics* k, double* t0, double* t1);
// The joint angles q [rad, a slide's m] and rates qd [rad/s] (qd may be NULL) at time t, linear
// between rows (a slide the table leaves out: its init, at rest). 0, or -1 for NULL.
SINEW_API int sinew_kinematics_at(sinew_kinematics* k, double t, double* q, double* qd);
// The file line of the row that sinew_kinematics_at last used, for messages (0 for NULL).
SINEW_API int sinew_kinematics_line(const sinew_kinematics* k);

// Frames and a movie of a run stepped by the caller, as sinew_run films them: frames at
// t = k / fps (k = 0 .. duration x fps), each drawn from the state interpolated linearly
// between the two steps around it, staged with the recorder's files (DIR/movie.mp4 and
// DIR/frames/NNNNNN.png of the recorder's folder, moved into place at its commit). o gives
// movie, frames, fps, width, height, camera, labels, panel, show and poll (its other fields
// are not read); the first frame is drawn at the data's instant. Neither movie nor frames:
// the overlays are checked and *out is NULL. sinew_run's returns: 0; 1 failed; 2 bad input; 3
// stopped by poll.
typedef struct sinew_film sinew_film;
SINEW_API int sinew_film_open(const sinew_data* d, const sinew_run_options* o, double duration, sinew_recorder* rec,
                              sinew_film** out, sinew_error* err);
// After each step (the data's instant its end): the frames that fall in the step. 0, 1 failed
// (err), 3 stopped by poll.
SINEW_API int sinew_film_step(sinew_film* f, const sinew_data* d, sinew_error* err);
// The movie closed (ffmpeg waited for, its file checked): 0, or 1 with err. NULL: 0.
SINEW_API int sinew_film_finish(sinew_film* f, sinew_error* err);
// Frames drawn so far; 0 for NULL.
SINEW_API long sinew_film_frames(const sinew_film* f);
// NULL is a no-op; an unfinished movie's ffmpeg is stopped.
SINEW_API void sinew_film_free(sinew_film* f);

// importing OpenSim models

#define SINEW_IMPORT_PLANAR 1            // project onto the x-y plane (every hinge within 5 deg of z)
#define SINEW_IMPORT_SKIP_UNSUPPORTED 2  // leave out unsupported elements, listing them in the report
// Import an OpenSim 4.0 model (.osim, OpenSimDocument Version >= 40000) into the limb file
// out_path, and a Markdown report into report_path (NULL: none), staged and renamed together.
// fiber_types_csv (NULL: slow 0.5 / fast 0.5 for every muscle) is a CSV table
// "muscle,<fibre type>,..." of PCSA fractions, a row "*" the default. 0, or -1 with err naming
// the file, line and element (an unsupported element, a malformed value); nothing written then.
// With SINEW_IMPORT_PLANAR, a path whose moment arm about a joint is more than 2 mm from the
// 3-D model's over the joint's range is fitted to it (osim_import.c: a point and a circle
// made of a 3-D ellipsoid); the fit loads the models it writes, so the fibre-type file the
// output names (../muscles/fiber_types.xml beside it) must be there.
SINEW_API int sinew_import_osim(const char* osim_path, const char* out_path, int flags, const char* fiber_types_csv,
                                const char* report_path, sinew_error* err);
// The same with nrange coordinates' ranges set [rad]: range_coord[k] takes range_lo_hi[2 k]
// .. range_lo_hi[2 k + 1] (within +-179 deg) in place of the model's, for the output, the
// wraps' choice and the planar fit (limbs/planar_arm.xml: r_shoulder_elev -67.5 .. 90 deg,
// MyoSuite's). An unknown coordinate is an error.
SINEW_API int sinew_import_osim_ranges(const char* osim_path, const char* out_path, int flags, const char* fiber_types_csv,
                                       const char* report_path, const char* const* range_coord,
                                       const double* range_lo_hi, int nrange, sinew_error* err);

// ---------------------------------------------------------------------------
// Call once at start-up: 0 if these headers and the library loaded agree (version and the
// sizes of every public struct), else -1 with err. A mismatched build fails loudly here
// instead of writing past a struct later.
// The public structs, in the order their sizes go to sinew_abi_check: the one list that
// sinew_check_header, the library (version.c) and the Python package's mirrors follow.
#define SINEW_ABI_STRUCTS(X)                                                                          \
  X(sinew_error) X(sinew_options) X(sinew_run_options) X(sinew_run_result) X(sinew_replay_options)    \
  X(sinew_replay_result) X(sinew_sweep_options) X(sinew_sweep_result) X(sinew_hold_options)          \
  X(sinew_hold_result) X(sinew_muscle_params) X(sinew_reflex) X(sinew_muscle_run_options)            \
  X(sinew_muscle_run_result) X(sinew_spindle_run_options) X(sinew_spindle_run_result)                \
  X(sinew_still_options)
#define SINEW_ABI_SIZEOF_(s) sizeof(s),
static inline int sinew_check_header(sinew_error* err) {
  const size_t sizes[] = {SINEW_ABI_STRUCTS(SINEW_ABI_SIZEOF_)};
  return sinew_abi_check(SINEW_VERSION_MAJOR, SINEW_VERSION_MINOR, (int)(sizeof sizes / sizeof sizes[0]), sizes, err);
}

#ifdef __cplusplus
}
#endif

#endif  // SINEW_SINEW_H_
