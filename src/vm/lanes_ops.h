// lanes_ops.h - the lane operations that differ by instruction set, for the lane templates
// (vm_lanes.h, spindle_lanes.h, through vm_lanes_math.h): the one place that chooses an ISA's
// op header by the compiler's target and the width. Each header defines what its ISA does
// better; lanes_generic.h gives the rest in plain vector-extension C. Every version gives
// the same bits (a select is a select; x86's max is the expression it replaces).
//
// Not a standalone header: the includer defines VL_W, W, vd, vi, vu and VL (vm_lanes_math.h).
#ifndef SINEW_LANES_OPS_H_
#define SINEW_LANES_OPS_H_

#if defined(__AVX512F__) && VL_W == 8
#include "lanes_avx512.h"
#elif defined(__AVX2__) && (VL_W == 4 || VL_W == 2)
#include "lanes_avx2.h"
#elif defined(__SSE2__) && VL_W == 2
#include "lanes_sse2.h"
#elif VL_W == 1
#include "lanes_w1.h"
#endif
#include "lanes_generic.h"

#endif  // SINEW_LANES_OPS_H_
