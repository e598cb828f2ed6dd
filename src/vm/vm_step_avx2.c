// vm_step_avx2.c - the lane step (vm_lanes.h) for AVX2: four lanes (built with -mavx2, run only where the CPU has it),
// a last one or two muscles on two (vm_step_avx2x2.c).
#include "vm_lanes_api.h"
#define VL_W 4
#define VL_STEP vm_step_avx2
#define VL_SCRATCH vm_step_avx2_scratch
#define VL_TAIL_RANGE vm_step_avx2x2_range
#define VL_TAIL_SCRATCH vm_step_avx2x2_scratch
#include "vm_lanes.h"
