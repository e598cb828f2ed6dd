// vm_lanes_math.h - the lane helpers that the lane templates share (vm_lanes.h for the muscle
// core, spindle_lanes.h for the spindles): the ISA's op header (lanes_ops.h), broadcast, abs,
// clamp, and vm_exp and vm_log (vm_fastmath.h) over lanes, operation for operation, so every
// width keeps the same bits.
//
// Not a standalone header: the includer defines VL_W, W (= VL_W), the vector types vd
// (double), vi (int64_t) and vu (uint64_t) of W lanes, and VL (the helpers' storage class).
#ifndef SINEW_VM_LANES_MATH_H_
#define SINEW_VM_LANES_MATH_H_

#include <stdint.h>

#include "vm_fastmath.h"

#include "lanes_ops.h"  // vsel, vany, sany, vcount, vmax_gt, vtable_row: per instruction set

VL vd vbc(double x) {
  vd r;
  for (int l = 0; l < W; l++) r[l] = x;
  return r;
}
VL vd vabs(vd x) { return (vd)((vu)x & 0x7fffffffffffffffULL); }
// clamp of vm_step_shared.h, lane by lane: x < lo ? lo : (x > hi ? hi : x)
VL vd vclamp(vd x, vd lo, vd hi) { return vsel(x < lo, lo, vsel(x > hi, hi, x)); }

// vm_exp and vm_log (vm_fastmath.h) over lanes: the same operations, table loads per lane
VL vd vexp(vd x) {
  const vi tiny = x < -708.0;
  x = vsel(x > 709.0, vbc(709.0), x);
  const double shift = 0x1.8p52;
  vd kd = x * (64.0 / 0.6931471805599453) + shift;
  vi k = ((vi)kd & 0xfffffffffffffLL) - (int64_t)0x8000000000000LL;
  kd -= shift;
  vd r = (x - kd * (6.93147180369123816490e-01 / 64.0)) - kd * (1.90821492927058770002e-10 / 64.0);
  vd r2 = r * r;
  vd p = (1.0 + r) + r2 * ((0.5 + r * (1.0 / 6.0)) + r2 * (1.0 / 24.0 + r * (1.0 / 120.0)));
  vi j = k & (VM_FM_N - 1), e = (k - j) >> 6;  // k - j is a multiple of 64: the shift divides exactly
  vu t;
  for (int l = 0; l < W; l++) t[l] = vm_double_to_bits(vm_exp2_table[j[l]]);
  t += (vu)e << 52;
  return vsel(tiny, vbc(0.0), (vd)t * p);
}

VL vd vlog(vd x) {
  vu u = (vu)x;
  vi e = (vi)(u >> 52) - 1023;
  vu mant = u & 0xfffffffffffffULL;
  vi j = (vi)(mant >> (52 - 6));
  vd m = (vd)(mant | 0x3ff0000000000000ULL);
  vd invc, logc;
  for (int l = 0; l < W; l++) {
    invc[l] = vm_log_invc[j[l]];
    logc[l] = vm_log_logc[j[l]];
  }
  vd r = m * invc - 1.0;
  vd ed = __builtin_convertvector(e, vd);
  vd r2 = r * r, r4 = r2 * r2;
  vd l1p = r + r2 * (-0.5 + r * (1.0 / 3.0)) + r4 * ((-0.25 + r * 0.2) + r2 * (-1.0 / 6.0 + r * (1.0 / 7.0)));
  return ed * 6.93147180369123816490e-01 + (logc + ed * 1.90821492927058770002e-10 + l1p);
}

#endif  // SINEW_VM_LANES_MATH_H_
