// vm_step_w2.c - the lane step (vm_lanes.h) for SSE2 on x86-64, NEON on arm64: two lanes, the ISA's baseline.
#define VL_W 2
#define VL_STEP vm_step_w2
#define VL_SCRATCH vm_step_w2_scratch
#include "vm_lanes.h"
