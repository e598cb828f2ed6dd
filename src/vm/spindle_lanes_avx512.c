// spindle_lanes_avx512.c - the spindle lane step (spindle_lanes.h) for AVX-512: eight lanes (-mavx512f).
#define SL_W 8
#define SL_STEP spindle_lanes_avx512
#include "spindle_lanes.h"
