// vm_step_avx2.c - the lane step (vm_lanes.h) for AVX2: four lanes (built with -mavx2, run only where the CPU has it).
#define VL_W 4
#define VL_STEP vm_step_avx2
#define VL_SCRATCH vm_step_avx2_scratch
#include "vm_lanes.h"
