// lanes_avx512.h - lane operations of eight lanes with AVX-512F (lanes_ops.h; lanes_generic.h
// gives the rest): max and the any-lane test in one instruction each.
#ifndef SINEW_LANES_AVX512_H_
#define SINEW_LANES_AVX512_H_

#include <immintrin.h>

// x86's max: x > lo ? x : lo exactly (lanes_sse2.h)
#define LANES_HAVE_MAX_GT 1
VL vd vmax_gt(vd x, vd lo) { return (vd)_mm512_max_pd((__m512d)x, (__m512d)lo); }
#define LANES_HAVE_SANY 1
VL int sany(vi m) { return _mm512_test_epi64_mask((__m512i)m, (__m512i)m) != 0; }

#endif  // SINEW_LANES_AVX512_H_
