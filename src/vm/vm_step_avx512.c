// vm_step_avx512.c - the lane step (vm_lanes.h) for AVX-512F: eight lanes (built with -mavx512f, run only where the CPU has it).
#define VL_W 8
#define VL_STEP vm_step_avx512
#define VL_SCRATCH vm_step_avx512_scratch
#include "vm_lanes.h"
