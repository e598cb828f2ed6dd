// spindle_lanes_avx2x8.c - the spindle lane step (spindle_lanes.h) at eight lanes as two AVX2
// vectors (-mavx2): the test-only path avx2x8, as wide as its muscle step.
#define SL_W 8
#define SL_STEP spindle_lanes_avx2x8
#include "spindle_lanes.h"
