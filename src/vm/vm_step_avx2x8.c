// vm_step_avx2x8.c - the lane step (vm_lanes.h) for AVX2, eight lanes as two vectors each (more independent work per block; -mavx2).
#define VL_W 8
#define VL_STEP vm_step_avx2x8
#define VL_SCRATCH vm_step_avx2x8_scratch
#include "vm_lanes.h"
