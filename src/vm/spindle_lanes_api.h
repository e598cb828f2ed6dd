// spindle_lanes_api.h - the spindle lane steps (spindle_lanes.h), one per instruction set and
// width, that the path table (vm_paths.c) holds beside the muscle core's. Not installed.
#ifndef SINEW_SPINDLE_LANES_API_H_
#define SINEW_SPINDLE_LANES_API_H_

#include "spindle.h"
#include "vm_lanes_api.h"  // VM_HAVE_LANES, VM_HAVE_X86_LANES: the same builds have the same paths

// One call: the spindles of muscles idx[0..n) (idx NULL: 0..n), each stepped as spindle_step
// steps it, to L = lce[i] / l0[i] (l0 NULL: L = lce[i]) with drives gd[i], gs[i]. Results go
// to s[i], and to out[i], ia[i], ii[i] where those are not NULL.
typedef struct spindle_lane_args {
  const spindle_params* p;
  spindle_state* s;
  const double *lce, *l0, *gd, *gs;
  const int* idx;
  int n;
  double dt;
  spindle_out* out;
  double *ia, *ii;
} spindle_lane_args;

// one lane: spindle_step, and the potentials and rates of spindle_equilibrium (L [L0], the
// fibres' polar-region lengths x and activations f)
void spindle_lanes_w1(const spindle_lane_args* a);
void spindle_lanes_w1_outputs(const spindle_params* p, double L, const double* x, const double* f, spindle_out* out);
#if VM_HAVE_LANES
void spindle_lanes_w2(const spindle_lane_args* a);
#if VM_HAVE_X86_LANES
void spindle_lanes_avx2(const spindle_lane_args* a);
void spindle_lanes_avx2x2(const spindle_lane_args* a);
void spindle_lanes_avx2x8(const spindle_lane_args* a);
void spindle_lanes_avx512(const spindle_lane_args* a);
#endif
#endif

// spindle.c's scalar pieces, for the lanes whose case the lane step leaves to them: the
// general solve of one fibre (tiny or huge forces, dt <= 0, a != 0.3) and Eq. 1 for p != 2
double spindle_fibre_velocity_general(const spindle_params* p, double F0, double beta, double x0, double dt,
                                      double v_prev, double* y);
double spindle_drive_to_activation(double gamma, double freq, double p);

#endif  // SINEW_SPINDLE_LANES_API_H_
