// spindle_lanes_avx2x2.c - the spindle lane step (spindle_lanes.h) at two lanes built for AVX2
// (-mavx2): the test-only path avx2x2, as wide as its muscle step.
#define SL_W 2
#define SL_STEP spindle_lanes_avx2x2
#include "spindle_lanes.h"
