// spindle_lanes_avx2x8.c - the spindle lane step (spindle_lanes.h) for AVX2, eight lanes as two vectors each (-mavx2).
#define SL_W 8
#define SL_STEP spindle_lanes_avx2x8
#include "spindle_lanes.h"
