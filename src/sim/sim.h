// sim.h - a limb simulation: the ODE multibody world, the muscle core, and their coupling.
// The only module that includes ODE. One sim_step:
//   read body poses and velocities from ODE -> path lengths and velocities (analytic) ->
//   vm_step (tendon forces) -> forces along every path segment -> joint damping -> dWorldStep.
#ifndef SINEW_SIM_H_
#define SINEW_SIM_H_

#include "diag.h"
#include "limb.h"
#include "vm.h"

typedef struct sim sim;

// What the ground contacts of the instant report (the step that ended at it): per contact its
// force on the body [N] (world frame), depth [m] (0 when not touching), on (1 touching, else
// 0); per body (every body, 0 for those without contacts) the summed ground reaction [N] and
// the centre of pressure on the ground (the contacts' points weighted by their normal
// forces; unloaded, their mean) [m].
typedef struct sim_contacts_out {
  double* force;                // (ncontact x 3)
  double* depth;                // (ncontact)
  double* on;                   // (ncontact)
  double* grf;                  // (nbody x 3)
  double* cop;                  // (nbody x 3)
} sim_contacts_out;

typedef struct sim_options {
  double dt;                    // step [s]; 0 means 1 ms
  int muscles_off;              // 1: no muscle forces (passive mechanics checks)
  int no_damping;               // 1: ignore the joints' damping
  int no_afferents;             // 1: skip spindles, tendon organs and energetics
  int stops_always_armed;       // 1: ODE tests every hinge's stops at every step (the
                                // default arms them only near a stop; same results)
  int bodies_only;              // 1: step the bodies alone (no paths, muscles or loads;
                                // gravity, damping and stops): the bare ODE cost, for sinew bench
} sim_options;

// Build a simulation of m at coordinates q0 [rad] (njoint; NULL for the model's init values),
// at rest, with every muscle at passive equilibrium. NULL with err filled on failure.
sim* sim_new(const limb_model* m, const double* q0, const sim_options* opt, diag* err);
void sim_free(sim* s);  // sim_free(NULL) is a no-op

struct vm_afferents;

// Set muscle i's fusimotor drive [pps] for the next step (the limb file's values at start).
void sim_set_fusimotor(sim* s, int i, double gamma_dynamic, double gamma_static);
// Put the spindles at static equilibrium for the current drives (after setting them at t = 0).
void sim_reset_afferents(sim* s);
// Spindle Ia, II, tendon organ Ib, energy rate and energy of every muscle, this instant.
const struct vm_afferents* sim_afferents(const sim* s);

// Set muscle i's excitation for the next step: value at the step start and its rate [1/s].
void sim_set_excitation(sim* s, int i, double u, double rate);

// Advance by one step. Return 0, or 1 with err giving the time and the muscle or body whose
// state stopped being finite or ran away. No allocation, no I/O.
int sim_step(sim* s, diag* err);

double sim_time(const sim* s);
// Named coordinates q [rad] and rates [rad/s] of every joint (njoint each).
void sim_coords(const sim* s, double* q, double* qd);
// The muscle core's state (lengths, forces, activation) and the path geometry of this instant
// (as limb_path_update leaves it: lmt, vmt and the changing segments; for every point,
// limb_path_eval on sim_kin).
const vm_data* sim_muscles(const sim* s);
const limb_path* sim_path(const sim* s);
const limb_kin* sim_kin(const sim* s);
// Total mechanical energy [J]: the bodies' kinetic plus gravitational potential, the joint
// springs' ½ k (q - rest)² less the work of their constant forces (a support's lift), and the
// touching contacts' ½ k depth².
double sim_energy(const sim* s);
// The ground contacts' outputs of this instant (limb.h's ncontact; all NULL without contacts).
const sim_contacts_out* sim_contacts(const sim* s);

// Back to t = 0 at q0 (NULL: the model's init), at rest, as sim_new leaves a sim; the arrays
// that the accessors return stay where they are. 0, or -1 with err.
int sim_reset(sim* s, const double* q0, diag* err);
// Input: the external torque about each hinge [N m], positive along increasing q (njoint);
// the API keeps it within +-SIM_MAX_TORQUE (a perturbation table's range): ODE overflows to
// NaN under torques far beyond, and asserts.
#define SIM_MAX_TORQUE 1e4
double* sim_joint_torque(sim* s);
// This instant's joint coordinates and rates (njoint each).
const double* sim_q(const sim* s);
const double* sim_qd(const sim* s);
int sim_failed(const sim* s);
double sim_dt(const sim* s);
vm_data* sim_muscles_mut(sim* s);
struct vm_afferents* sim_afferents_mut(sim* s);
// Prescribe q [rad] and qd [rad/s] (NULL: 0) for this instant and make the sim kinematic:
// steps then advance the muscles and afferents on these paths, not the bodies. sim_reset
// makes it dynamic again.
int sim_set_kinematics(sim* s, const double* q, const double* qd, diag* err);
// With no_afferents: the muscles whose spindles, and those whose tendon organs, are stepped
// all the same (reflex sources). 0, or -1 when out of memory.
int sim_need_afferents(sim* s, const int* spindles, int nspindle, const int* organs, int norgan);
// The whole state as bytes; restored into a sim of the same model, stepping continues bit
// for bit as this sim does after the save (ODE renormalises the orientations it is given, so
// the save passes this sim through the same restore: its bodies move by at most an ulp).
// sim_save takes only a sim that has not failed. sim_restore checks every value first (the
// header consistent with this sim's dt, finite values, unit quaternions, flags 0 or 1): 0, or
// -1 with err and nothing changed. sim_state_steps: the steps a state records.
size_t sim_state_size(const sim* s);
void sim_save(sim* s, void* out);
int sim_restore(sim* s, const void* in, diag* err);
long sim_state_steps(const void* in);
// Settle the muscles at this instant's paths (the bodies held still) under constant
// excitations (nmuscle) for nsteps muscle-core steps, then the spindles and tendon organs at
// their static equilibrium, energy 0; time and bodies untouched. 0, or -1 with err.
int sim_settle_muscles(sim* s, const double* excitation, long nsteps, diag* err);

#endif  // SINEW_SIM_H_
