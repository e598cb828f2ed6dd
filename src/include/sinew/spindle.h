// spindle.h - proprioceptors driven by the muscle core: the Mileusnic et al. 2006 muscle
// spindle (Ia, II), the Lin & Crago 2002 Golgi tendon organ (Ib), and the Tsianos et al.
// 2012 energy rate. C11 + libm only. Equations: shared/reference/spindle.md ("SPref §n")
// and virtual-muscle.md §9.
//
// Units at this boundary: fascicle length L in L0 of the host muscle, velocity in L0/s;
// fusimotor drive in pps (pulses per second); afferent rates in pps; tendon force in N.
#ifndef SINEW_SPINDLE_H_
#define SINEW_SPINDLE_H_

#include "vm.h"

#ifdef __cplusplus
extern "C" {
#endif

// libsinew is built with hidden visibility (-fvisibility=hidden): the spindle_, gto_ and
// vm_afferents functions this header declares are its API, the only ones a shared object
// that links it sees
#if defined(__GNUC__)
#pragma GCC visibility push(default)
#endif

typedef enum spindle_fibre { SPINDLE_BAG1 = 0, SPINDLE_BAG2, SPINDLE_CHAIN, SPINDLE_NFIBRE } spindle_fibre;

// Table 1 of Mileusnic et al. 2006, as reconstructed in SPref §6 (cat spindle).
typedef struct spindle_params {
  double k_sr, k_pr, m;            // SR and PR stiffness [FU/L0], intrafusal mass (unused: massless variant)
  double beta0[SPINDLE_NFIBRE];    // passive damping [FU/(L0/s)]
  double beta_act[SPINDLE_NFIBRE]; // damping from fusimotor drive (beta1 bag1; beta2 bag2, chain)
  double gamma_act[SPINDLE_NFIBRE];// force from fusimotor drive [FU] (Gamma1 bag1; Gamma2 bag2, chain)
  double c_l, c_s, r, a;           // F-V asymmetry, zero-force length [L0], velocity exponent
  double l0_sr, l0_pr, ln_sr, ln_pr; // rest and threshold lengths [L0]
  double g_pri[SPINDLE_NFIBRE];    // SR stretch to primary rate [pps/L0]
  double g_sec[SPINDLE_NFIBRE];    // to secondary rate [pps/L0] (bag2, chain)
  double x_sec, l_sec;             // secondary ending fraction on the SR; its rest length [L0]
  double freq[SPINDLE_NFIBRE], p;  // drive-to-activation constants [pps], power
  double tau[SPINDLE_NFIBRE];      // activation time constants [s] (bag1, bag2; chain: none)
  double occlusion;                // S, partial occlusion of the primary ending
} spindle_params;

spindle_params spindle_params_default(void);

// One spindle's state.
typedef struct spindle_state {
  double f_dyn, f_stat;            // filtered fusimotor activations of bag1, bag2 [-]
  double decay_dt, decay_dyn, decay_stat;  // exp(-dt/tau) of both, for the last dt
  double x[SPINDLE_NFIBRE];        // polar-region length of each fibre [L0]
  double v[SPINDLE_NFIBRE];        // its velocity over the last step [L0/s]
  double z[SPINDLE_NFIBRE];        // the last solve's unknown: |v|^(1/10) (a = 0.3), else |v|^a
} spindle_state;

// Outputs of one step.
typedef struct spindle_out {
  double ia, ii;                   // primary and secondary rates [pps]
  double tension[SPINDLE_NFIBRE];  // fibre tension [FU]
  double ap_pri[SPINDLE_NFIBRE];   // primary potentials, clipped at 0 [pps]
  double ap_sec[SPINDLE_NFIBRE];   // secondary potentials (bag2, chain), clipped at 0 [pps]
  double act[SPINDLE_NFIBRE];      // fusimotor activation of each fibre [-]
} spindle_out;

// Static equilibrium at length L with fusimotor drive gd, gs [pps] settled (SPref §7).
void spindle_equilibrium(const spindle_params* p, double L, double gd, double gs, spindle_state* s, spindle_out* out);

// Advance by dt [s] to length L (the fascicle at the step's end) with drive gd, gs [pps].
// The massless implicit variant of SPref §8: each fibre's force balance is solved exactly
// for the polar-region velocity at the step's end (backward Euler), so 1 ms steps are
// stable and the |v|^0.3 viscosity cannot chatter. No allocation, no I/O.
void spindle_step(const spindle_params* p, spindle_state* s, double L, double gd, double gs, double dt, spindle_out* out);

// spindle_step of n spindles s[0..n), spindle i to L[i] with drives gd[i], gs[i], by the
// implementation of the muscle core's path k (vm_path_name), in vector lanes across spindles
// as wide as the path steps muscles ("scalar": one by one). Every path gives the same bits. out[i] if out
// is not NULL. Return 0, or -1 (nothing done) if k is not available.
int spindle_step_path(const spindle_params* p, int path, int n, spindle_state* s, const double* L, const double* gd,
                      const double* gs, double dt, spindle_out* out);

// ---------------------------------------------------------------------------
// Golgi tendon organ, Lin & Crago 2002 (SPref §12): r = G1 ln(F/G2 + 1), G1 = 60 pps,
// G2 = 4 N, then H(s) = (1.7 s^2 + 2.58 s + 0.4)/(s^2 + 2.2 s + 0.4), unit DC gain (the
// form of MyoGen and bc/Documents; the 40x gain of another port would double-count G1).
typedef struct gto_state {
  double z1, z2;                   // the filter's state (transposed direct form II)
  double y;                        // last output, Ib [pps]
  double dt, n0, n1, n2, d1, d2;   // the Tustin coefficients for the step dt
} gto_state;

// Put the filter at steady state for tendon force F [N].
void gto_init(gto_state* g, double force);
// Advance by dt with tendon force F [N] at the step's end; return Ib [pps] (>= 0).
double gto_step(gto_state* g, double force, double dt);

// ---------------------------------------------------------------------------
// Energy rate, Tsianos et al. 2012 (virtual-muscle.md §9, UNCONFIRMED transcription):
// activation, cross-bridge and recovery heat per fibre type, weighted by each unit's
// recruited share, times the muscle mass. Returns W for muscle i in its current state.
double vm_energy_rate(const vm_model* m, const vm_data* d, int i);
// The same per kg for one fibre type at (Af, L, V): initial (activation + cross-bridge) and
// total (with recovery) rates [W/kg]. Exposed for tests.
void vm_energy_rate_per_kg(const vm_fibre_type* t, double af, double fl, double V, double* initial, double* total);

// ---------------------------------------------------------------------------
// Afferents and energetics of every muscle of a model, stepped after vm_step.

typedef struct vm_afferents {
  int n;                          // muscles
  spindle_params params;
  spindle_state* spindle;         //                                                  (n)
  gto_state* gto;                 //                                                  (n)
  double* gamma_dynamic;          // input: fusimotor drive [pps]                    (n)
  double* gamma_static;           //                                                  (n)
  double* ia;                     // output: spindle primary rate [pps]              (n)
  double* ii;                     // output: spindle secondary rate [pps]            (n)
  double* ib;                     // output: tendon organ rate [pps]                 (n)
  double* power;                  // output: Tsianos 2012 energy rate [W]            (n)
  double* energy;                 // output: its integral since the start [J]        (n)
  int path;                       // the spindles' implementation, an index of vm_path_name:
                                  //   read-only (vm_afferents_set_path changes it)
  void* buffer_;
} vm_afferents;

// Allocate for m (drives 0); NULL if out of memory. vm_afferents_free(NULL) is a no-op.
// The spindles' path is vm_path_default(nmuscle), as vm_data_new picks the muscle core's.
vm_afferents* vm_afferents_new(const vm_model* m);
// Step the spindles by path k from the next step on (every path gives the same bits).
// Return 0, or -1 (nothing changed) if k is not available.
int vm_afferents_set_path(vm_afferents* a, int k);
void vm_afferents_free(vm_afferents* a);
// The state as bytes (spindles, tendon organs, drives, outputs), for snapshots.
size_t vm_afferents_state_size(const vm_afferents* a);
void vm_afferents_save(const vm_afferents* a, void* out);
void vm_afferents_restore(vm_afferents* a, const void* in);
// 0 if every value of such bytes is finite, else 1 + the first bad muscle's index.
int vm_afferents_state_check(const vm_afferents* a, const void* in);
// Spindles at static equilibrium at the current fascicle lengths and drives, tendon organs
// at steady state for the current forces, energy 0.
void vm_afferents_init(vm_afferents* a, const vm_model* m, const vm_data* d);
// Advance by dt with the state vm_step just produced. No allocation, no I/O.
void vm_afferents_step(vm_afferents* a, const vm_model* m, const vm_data* d, double dt);
// The spindles (Ia, II) of the nspindle muscles listed and the tendon organs (Ib) of the
// norgan listed only, no energetics: what reflex loops need when the other afferents are not
// wanted. The same results for those as vm_afferents_step gives. Each list names a muscle at
// most once (the lane paths step a list's spindles side by side).
void vm_afferents_step_some(vm_afferents* a, const vm_model* m, const vm_data* d, double dt, const int* spindles,
                            int nspindle, const int* organs, int norgan);

#if defined(__GNUC__)
#pragma GCC visibility pop
#endif

#ifdef __cplusplus
}
#endif

#endif  // SINEW_SPINDLE_H_
