// vm_step_avx2x2.c - the lane step (vm_lanes.h) at two lanes built for AVX2: the avx2 path's
// last one or two muscles (vm_step_avx2.c), and a path of its own for the tests.
#define VL_W 2
#define VL_STEP vm_step_avx2x2
#define VL_SCRATCH vm_step_avx2x2_scratch
#define VL_RANGE vm_step_avx2x2_range
#include "vm_lanes.h"
