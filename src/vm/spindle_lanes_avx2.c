// spindle_lanes_avx2.c - the spindle lane step (spindle_lanes.h) for AVX2: four lanes (-mavx2).
#define SL_W 4
#define SL_STEP spindle_lanes_avx2
#include "spindle_lanes.h"
