// vm.h - the Virtual Muscle core (Brown, Cheng & Loeb; VM 4.0, Song et al. 2008).
// C11 + libm only: no ODE, no rendering, no file loading, so any simulator can call it.
//
// Units at this boundary are SI (m, s, N, kg, rad). Inside, and in the curve functions
// below, the model works in its own normalised units, and every name says which:
//   L      fascicle length / L0                       [L0]
//   V      fascicle velocity / L0, negative shortens  [L0/s]
//   L_T    tendon length / L0T                        [L0T]
//   F      force / F0                                 [F0]
//   f_*    firing rates / f0.5 (rate giving half the maximal tetanic force) [f0.5]
// Equations are numbered by section of shared/reference/virtual-muscle.md ("VMref §n").
#ifndef SINEW_VM_H_
#define SINEW_VM_H_

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

// libsinew is built with hidden visibility (-fvisibility=hidden): the vm_ functions this header
// declares are its API, and the only ones a shared object that links it sees
#if defined(__GNUC__)
#pragma GCC visibility push(default)
#endif

#define VM_NAME_MAX 32          // longest fibre-type name, including the NUL
#define VM_MAX_GROUPS 4         // fibre types in one muscle
#define VM_MAX_UNITS 200        // motor units of one fibre type in one muscle
#define VM_UNIT_RUN 8           // muscles whose continuous units are interleaved (vm_model)

// ---------------------------------------------------------------------------
// parameters

// Coefficients of one fibre type (VMref §3, §4, §8). Time constants are in seconds.
typedef struct vm_fibre_type {
  char   name[VM_NAME_MAX];     // e.g. "slow", "fast"
  double omega, beta, rho;      // force-length FL, VMref §4
  double vmax, cv0, cv1;        // force-velocity, shortening [L0/s, -, -]
  double av0, av1, av2, bv;     // force-velocity, lengthening [-, -, -, L0/s]
  double af, nf0, nf1;          // activation-frequency Af, VMref §3
  double tf1, tf2, tf3, tf4;    // rise/fall time constants T_f1..T_f4 [s]
  double cy, vy, ty;            // yield: c_Y [-], V_Y [L0/s], T_Y [s]; cy = 0 means none
  double as1, as2, ts;          // sag: a_S1, a_S2 [-], T_S [s]; as1 = as2 = 1 means none
  double f05;                   // f0.5 [pps], converts stimulus rates (FES) to f0.5 units
  double e1, e2, e3, e4;        // Tsianos 2012 initial tetanic energy rate (e1 V^2 + e2 V + e3)
                                //   / (e4 - V) [W/kg], virtual-muscle.md §9; all 0: no energetics
  double erec;                  // recovery heat over initial heat r [-]
  int    rank;                  // recruitment rank: lower ranks are recruited first
} vm_fibre_type;

// Passive and tendon coefficients, shared by all fibre types (VMref §4, §8).
typedef struct vm_passive {
  double c1, k1, lr1, eta;      // PE1 parallel elastic, scaled by L_max; eta [F0/(L0/s)]
  double c2, k2, lr2;           // PE2 thick-filament compression
  double ct, kt, lrt;           // SE series-elastic tendon
} vm_passive;

typedef enum vm_recruitment {
  VM_RECRUIT_CONTINUOUS = 0,    // Song 2008 lumped natural recruitment (VM4 type 3)
  VM_RECRUIT_DISCRETE,          // N motor units per type, orderly (VM3 natural, VM4 type 2)
  VM_RECRUIT_FES                // intramuscular FES: amplitude recruits, rate given (VM3)
} vm_recruitment;

// One fibre type within a muscle, as a user specifies it.
typedef struct vm_group_spec {
  int    type;                  // index into the fibre-type table
  double fraction;              // share of the muscle's PCSA, (0, 1]
  int    units;                 // motor units (discrete, FES); 0 = default (10); continuous: 1
  double threshold;             // continuous only: recruitment threshold; < 0 = VMref §2.2 rule
} vm_group_spec;

// One musculotendon unit, as a user specifies it (SI units).
typedef struct vm_muscle_spec {
  double mass;                  // muscle mass [kg]
  double l0;                    // optimal fascicle length [m]
  double l0t;                   // tendon length at F0 [m]
  double lmt_max;               // longest anatomical path length [m]
  double pennation;             // fixed pennation angle [rad], [0, pi/3)
  double ur;                    // recruitment fraction at full excitation U_r, (0, 1]
  vm_recruitment recruitment;
  int    ngroup;
  vm_group_spec group[VM_MAX_GROUPS];
} vm_muscle_spec;

// Which field of a spec was wrong, for the caller to place in its file.
typedef struct vm_error {
  int  muscle;                  // index of the muscle, -1 if none
  int  group;                   // index of the fibre group, -1 if the muscle itself
  char field[32];               // the attribute name, as in the muscle file
  char msg[256];                // one sentence, no trailing newline
} vm_error;

// The compiled model: immutable after vm_model_new. Ragged data are flat arrays with
// address/count, MuJoCo-style: the groups of muscle i are group_adr[i] .. group_adr[i] +
// group_num[i] - 1, and the units of group g are group_unit_adr[g] .. group_unit_adr[g] +
// group_unit_num[g] - 1. A muscle's units are those of its groups, and are not contiguous
// in general: continuous muscles' lumped units are interleaved in runs of VM_UNIT_RUN
// muscles, group slot by group slot, so that SIMD lanes over muscles move a slot as one
// vector (within a run: every continuous muscle's first group, then every one's second, ...;
// then the run's other muscles' units, muscle by muscle). In index order, a muscle's units
// are still its groups' in group order.
typedef struct vm_model {
  int ntype;                    // fibre types in the table
  vm_fibre_type* type;          // (ntype)
  vm_passive passive;

  int nmuscle;
  double* mass;                 // muscle mass [kg]                                (nmuscle)
  double* l0;                   // optimal fascicle length [m]                      (nmuscle)
  double* l0t;                  // tendon length at F0 [m]                          (nmuscle)
  double* lmt_max;              // longest path length [m]                          (nmuscle)
  double* cos_penn;             // cos(pennation) [-]                               (nmuscle)
  double* ur;                   // U_r [-]                                          (nmuscle)
  int*    recruitment;          // vm_recruitment                                   (nmuscle)
  double* pcsa;                 // physiological cross-section [m^2], VMref §7      (nmuscle)
  double* f0;                   // maximal isometric force [N], 31.8 N/cm^2 * PCSA  (nmuscle)
  double* lmax;                 // L_max [L0]: passive fascicle at lmt_max, VMref §4 (nmuscle)
  double* m_eff;                // lumped fascicle mass, half the muscle [kg], §6   (nmuscle)
  double* lmt_min;              // path length with passive fascicle at 0.5 L0 [m]  (nmuscle)
  double* l_limit;              // longest fascicle before a runaway is reported [L0] (nmuscle)
  int*    group_adr;            // first fibre group of each muscle                 (nmuscle)
  int*    group_num;            //                                                  (nmuscle)
  int*    unit_num;             // motor units of each muscle, all groups           (nmuscle)

  int ngroup;                   // (muscle, fibre type) pairs
  int*    group_type;           // fibre type index                                 (ngroup)
  int*    group_muscle;         //                                                  (ngroup)
  double* group_fraction;       // share of the muscle PCSA                         (ngroup)
  int*    group_unit_adr;       // first unit of the group                          (ngroup)
  int*    group_unit_num;       //                                                  (ngroup)

  int nunit;                    // motor units (one lumped unit per group if continuous)
  int*    unit_group;           //                                                  (nunit)
  double* unit_pcsa;            // share of the muscle PCSA [-]                     (nunit)
  double* unit_threshold;       // recruitment threshold U_th [-]                   (nunit)
  double* unit_rate_slope;      // (f_max - f_min) / (1 - U_th): rate coding [f0.5]  (nunit)

  // tables for the step: per interval, the cubic through exact values and slopes at its
  // ends (cubic Hermite); a node sits at L = 1, FL's cusp for rho < 2
  double* fl_table;             // per type: FL over L = VM_TABLE_L0 + k / VM_TABLE_N (ntype x nodes x 4)
  double* pe1_table;            // PE1 over x = L/L_max, same nodes                 (nodes x 4)
  double* softplus_table;       // ln(1 + e^x) for the tendon, x in [-40, 40]       (nodes x 4)
  int table_nodes;

  void* buffer_;                // one allocation holds everything above
} vm_model;

// Default fibre types, VMref §8 "set A" (slow, fast), and passive coefficients.
vm_fibre_type vm_fibre_type_set_a(int fast);
vm_passive vm_passive_default(void);

// Check a fibre type's coefficients. Return 0, or -1 with err->field and err->msg set.
int vm_fibre_type_check(const vm_fibre_type* t, vm_error* err);

// Compile a model: validate every spec, derive F0, L_max, thresholds and unit sizes.
// Return the model, or NULL with *err filled and nothing left allocated. Nullable: err.
vm_model* vm_model_new(const vm_fibre_type* types, int ntype, const vm_passive* passive,
                       const vm_muscle_spec* specs, int nmuscle, vm_error* err);
void vm_model_free(vm_model* m);  // vm_model_free(NULL) is a no-op

// ---------------------------------------------------------------------------
// state

typedef enum vm_drive {
  VM_DRIVE_EXCITATION = 0,      // excitation U in [0, 1], recruited per the muscle's mode
  VM_DRIVE_FES,                 // excitation = FES amplitude in [0, 1]; fes_rate in pps
  VM_DRIVE_FENV                 // excitation = f_env [f0.5] for every unit, no recruitment;
                                //   force weights are the units' PCSA shares (validation)
} vm_drive;

// Inputs are values at the start of a step and their rates, constant across the step, so a
// piecewise-linear drive is integrated exactly when its corners fall on step boundaries.
typedef struct vm_data {
  // inputs                                                                      (nmuscle)
  int*    drive;                // vm_drive
  int*    clamped;              // 1: fascicle prescribed by lce/vce, 0: path by lmt/vmt
  double* excitation;           // U, FES amplitude or f_env at the step start
  double* excitation_rate;      // its rate across the step [1/s]
  double* fes_rate;             // FES stimulus rate [pps]
  double* lmt;                  // path length at the step start [m]
  double* vmt;                  // path lengthening velocity across the step [m/s]
  // mechanical state and outputs                                                (nmuscle)
  double* lce;                  // fascicle length [m] (input when clamped)
  double* vce;                  // fascicle velocity [m/s] (input when clamped)
  double* ace;                  // fascicle acceleration [m/s^2]
  double* force;                // tendon force [N]; fascicle force when clamped
  double* u_eff;                // filtered excitation, continuous recruitment [-]
  // motor-unit state and outputs                                                (nunit)
  double* f_env;                // firing-rate envelope [f0.5]
  double* f_int;                // intermediate firing rate [f0.5]
  double* f_eff;                // effective firing rate [f0.5]
  double* yield;                // yield Y [-] (1 for types without yield)
  double* sag;                  // sag S [-] (1 for types without sag)
  double* af;                   // activation-frequency Af [-]
  double* weight;               // force weight: PCSA share, or U_eff * W_i (continuous)
  double* af_slope_;            // scratch: dAf/dL within the step [1/L0]
  double* af_start_;            // scratch: Af at the step start [-]
  double* af_rate_;             // dAf/dt over the last step [1/s], predicts Af for T_f
  double* weight_start_;        // scratch: force weight at the step start [-]
  double* weight_ueff_;         // scratch: the U_eff that weight was computed from (NaN: none) (nmuscle)
  double* group_fl_;            // FL of each fibre group at the last step's mid-point (ngroup)
  double  decay_u_[3];          // scratch: the step these are for, exp(-h/T_U) rising, falling
  int     path_;                // the step's implementation (vm_data_path, vm_data_set_path)
  void*   lane_scratch_;        // scratch of the lane paths
  // bookkeeping
  int     newton_iters;         // Newton iterations in the last vm_step, all muscles
  long    floor_hits;           // steps at which a fascicle on a slack tendon was held at
                                // 0.4 L0 (VM has no force against its shortening there)
  void*   buffer_;
} vm_data;

// Allocate state for m, with all muscles at rest (activation zero, Y = 1, S = a_S1) and
// fascicles at L0; call vm_equilibrate before stepping. NULL if out of memory.
vm_data* vm_data_new(const vm_model* m);
void vm_data_free(vm_data* d);    // vm_data_free(NULL) is a no-op
// Put d back as vm_data_new leaves it (every muscle at rest, fascicles at L0).
void vm_data_init(const vm_model* m, vm_data* d);
// The state as bytes, for snapshots: vm_data_restore into a data of the same model makes the
// next vm_step give the bits the saved data's would (the scratch, not saved, holds nothing
// but constants keyed by the step size and what each step recomputes). vm_data_state_check:
// 0 if every value is finite, every drive and clamp flag valid and every fascicle length
// positive, else 1 + the first bad muscle's index.
size_t vm_data_state_size(const vm_model* m);
void vm_data_save(const vm_model* m, const vm_data* d, void* out);
void vm_data_restore(const vm_model* m, vm_data* d, const void* in);
int vm_data_state_check(const vm_model* m, const void* in);

// Reset muscle i's activation state to rest: U_eff = f = 0, Y = 1, S = a_S1 (VM convention).
void vm_rest(const vm_model* m, vm_data* d, int i);

// Put muscle i's fascicle at passive equilibrium with the tendon at its current lmt
// (vce = 0). Return 0, or -1 if lmt gives no equilibrium in the valid fascicle range.
int vm_equilibrate(const vm_model* m, vm_data* d, int i);

// Fascicle length [m] at passive equilibrium for path length lmt, or -1 if none.
double vm_passive_lce(const vm_model* m, int i, double lmt);

// Path length [m] at which a passive fascicle of length lce [m] is in equilibrium.
double vm_passive_lmt(const vm_model* m, int i, double lce);

// Advance every muscle by dt [s]. No allocation, no I/O. Return 0, or 1 + the index of
// the first muscle whose state is not finite or whose fascicle left (0.3, l_limit) L0, or
// -1 (nothing changed) if dt is not a positive finite number.
// A fascicle on a slack tendon is held at 0.4 L0 (counted in floor_hits).
int vm_step(const vm_model* m, vm_data* d, double dt);

// Paths: vm_step steps a block of muscles in one vector, one muscle per lane, compiled per
// instruction set and width: "scalar" (one lane), "sse2", "avx2", "avx512" on x86-64, "vec2"
// elsewhere. The same names step the spindles as wide (spindle_step_path, vm_afferents).
// Every path gives the same bits. vm_data_new picks the fastest available for the model;
// vm_data_set_path changes it (the core reads no environment: SINEW_VM_PATH is the
// command's and the Python package's, which pass it on).
int vm_path_count(void);
const char* vm_path_name(int k);        // NULL outside [0, vm_path_count())
int vm_path_available(int k);           // 1 if this build and this CPU can run path k
int vm_path_find(const char* name);     // its index, or -1
int vm_path_lanes(int k);               // muscles it steps at once (1: scalar), 0 outside the range
int vm_path_default(int nmuscle);       // the path vm_data_new picks
// The path d steps on, and a change of it from the next step on: 0, or -1 (nothing changed)
// if k is not available.
int vm_data_path(const vm_data* d);
int vm_data_set_path(const vm_model* m, vm_data* d, int k);

// Tendon length [m] that carries force [N] in muscle i (SE inverted; clamped runs).
double vm_tendon_length(const vm_model* m, int i, double force);

// ---------------------------------------------------------------------------
// static curves, normalised (VMref §4); exposed for validation and plotting

double vm_fl(const vm_fibre_type* t, double L);
double vm_fv(const vm_fibre_type* t, double L, double V);
double vm_af(const vm_fibre_type* t, double f_eff, double L, double Y, double S);
double vm_pe1(const vm_passive* p, double L, double lmax, double V);
double vm_pe2(const vm_passive* p, double L);
double vm_se(const vm_passive* p, double L_T);
double vm_tf(const vm_fibre_type* t, int rising, double L, double f_env, double Af);
double vm_yield_target(const vm_fibre_type* t, double V);
// L_max [L0] of VMref §4 for a muscle with these lengths [m].
double vm_lmax(const vm_passive* p, double l0, double l0t, double lmt_max);

#if defined(__GNUC__)
#pragma GCC visibility pop
#endif

#ifdef __cplusplus
}
#endif
#endif  // SINEW_VM_H_
