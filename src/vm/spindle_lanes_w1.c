// spindle_lanes_w1.c - the spindle lane step (spindle_lanes.h) at one lane: spindle_step, and
// the potentials and rates of spindle_equilibrium.
#define SL_W 1
#define SL_STEP spindle_lanes_w1
#define SL_OUTPUTS spindle_lanes_w1_outputs
#include "spindle_lanes.h"
