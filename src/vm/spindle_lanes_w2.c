// spindle_lanes_w2.c - the spindle lane step (spindle_lanes.h) for SSE2 on x86-64, NEON on arm64: two lanes, the ISA's baseline.
#define SL_W 2
#define SL_STEP spindle_lanes_w2
#include "spindle_lanes.h"
