// vm_step_w1.c - the lane step (vm_lanes.h) at one lane: the scalar path, in every build.
#define VL_W 1
#define VL_STEP vm_step_w1
#define VL_SCRATCH vm_step_w1_scratch
#include "vm_lanes.h"
