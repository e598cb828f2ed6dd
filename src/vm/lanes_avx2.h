// lanes_avx2.h - lane operations of four lanes, or two, with AVX2 (lanes_ops.h;
// lanes_generic.h gives the rest): selects by blend, tests of the sign bits, and the cubic
// tables' rows loaded whole and transposed.
#ifndef SINEW_LANES_AVX2_H_
#define SINEW_LANES_AVX2_H_

#include <immintrin.h>

#if VL_W == 4
// one blend instruction instead of and/andnot/or (the mask's sign bits decide)
#define LANES_HAVE_SEL 1
VL vd vsel(vi mask, vd a, vd b) { return (vd)_mm256_blendv_pd((__m256d)b, (__m256d)a, (__m256d)mask); }
#define LANES_HAVE_ANY 1
VL int vany(vi m) { return _mm256_movemask_pd((__m256d)m) != 0; }
#define LANES_HAVE_SANY 1
VL int sany(vi m) { return _mm256_movemask_pd((__m256d)m) != 0; }
#define LANES_HAVE_COUNT 1
VL int vcount(vi m) { return __builtin_popcount((unsigned)_mm256_movemask_pd((__m256d)m)); }
// x86's max: x > lo ? x : lo exactly (lanes_sse2.h)
#define LANES_HAVE_MAX_GT 1
VL vd vmax_gt(vd x, vd lo) { return (vd)_mm256_max_pd((__m256d)x, (__m256d)lo); }

// each lane's interval is 4 adjacent doubles: one load per lane and a 4 x 4 transpose,
// where lane-by-lane loads would take 16 loads and as many inserts
#define LANES_HAVE_TABLE_ROW 1
VL void vtable_row(const double* const* tab, vi ok, vd u, vd* t, vd* c0, vd* c1, vd* c2, vd* c3) {
  u = vsel(ok, u, (vd){0.0, 0.0, 0.0, 0.0});
  const vd kd = (vd)_mm256_round_pd((__m256d)u, _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC);  // (int)u, for u >= 0
  *t = u - kd;
  const __m128i k = _mm256_cvttpd_epi32((__m256d)kd);
  const __m256d r0 = _mm256_loadu_pd(tab[0] + 4 * _mm_extract_epi32(k, 0));
  const __m256d r1 = _mm256_loadu_pd(tab[1] + 4 * _mm_extract_epi32(k, 1));
  const __m256d r2 = _mm256_loadu_pd(tab[2] + 4 * _mm_extract_epi32(k, 2));
  const __m256d r3 = _mm256_loadu_pd(tab[3] + 4 * _mm_extract_epi32(k, 3));
  const __m256d lo01 = _mm256_unpacklo_pd(r0, r1), hi01 = _mm256_unpackhi_pd(r0, r1);
  const __m256d lo23 = _mm256_unpacklo_pd(r2, r3), hi23 = _mm256_unpackhi_pd(r2, r3);
  *c0 = (vd)_mm256_permute2f128_pd(lo01, lo23, 0x20);
  *c1 = (vd)_mm256_permute2f128_pd(hi01, hi23, 0x20);
  *c2 = (vd)_mm256_permute2f128_pd(lo01, lo23, 0x31);
  *c3 = (vd)_mm256_permute2f128_pd(hi01, hi23, 0x31);
}
#else  // two lanes with AVX2's instructions (vm_step_avx2x2.c: the avx2 path's tail)
#include "lanes_sse2.h"
#define LANES_HAVE_SEL 1
VL vd vsel(vi mask, vd a, vd b) { return (vd)_mm_blendv_pd((__m128d)b, (__m128d)a, (__m128d)mask); }
#define LANES_HAVE_ANY 1
VL int vany(vi m) { return _mm_movemask_pd((__m128d)m) != 0; }

// two lanes: one 4-double load per lane, and the two interleaved
#define LANES_HAVE_TABLE_ROW 1
VL void vtable_row(const double* const* tab, vi ok, vd u, vd* t, vd* c0, vd* c1, vd* c2, vd* c3) {
  u = vsel(ok, u, (vd){0.0, 0.0});
  const vd kd = (vd)_mm_round_pd((__m128d)u, _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC);  // (int)u, for u >= 0
  *t = u - kd;
  const __m128i k = _mm_cvttpd_epi32((__m128d)kd);
  const __m256d r0 = _mm256_loadu_pd(tab[0] + 4 * _mm_cvtsi128_si32(k));
  const __m256d r1 = _mm256_loadu_pd(tab[1] + 4 * _mm_extract_epi32(k, 1));
  const __m256d lo = _mm256_unpacklo_pd(r0, r1), hi = _mm256_unpackhi_pd(r0, r1);
  *c0 = (vd)_mm256_castpd256_pd128(lo);
  *c1 = (vd)_mm256_castpd256_pd128(hi);
  *c2 = (vd)_mm256_extractf128_pd(lo, 1);
  *c3 = (vd)_mm256_extractf128_pd(hi, 1);
}
#endif

#endif  // SINEW_LANES_AVX2_H_
