// lanes_sse2.h - lane operations of two lanes with SSE2 (lanes_ops.h; lanes_generic.h gives
// the rest): max and the sign-bit test in one instruction each.
#ifndef SINEW_LANES_SSE2_H_
#define SINEW_LANES_SSE2_H_

#include <immintrin.h>

// x86's max returns its second operand unless the first is greater (NaN included): exactly
// x > lo ? x : lo
#define LANES_HAVE_MAX_GT 1
VL vd vmax_gt(vd x, vd lo) { return (vd)_mm_max_pd((__m128d)x, (__m128d)lo); }
#define LANES_HAVE_SANY 1
VL int sany(vi m) { return _mm_movemask_pd((__m128d)m) != 0; }

#endif  // SINEW_LANES_SSE2_H_
