// lanes_generic.h - the lane operations in plain vector-extension C, for any width and ISA:
// each unless the ISA's op header (lanes_ops.h) defined it (LANES_HAVE_*).
//
//   vsel(m, a, b)   a where the mask m is set, else b
//   vany(m), sany(m)  1 if some lane of m is set (sany: where the ISA tests sign bits in one
//                   instruction; vany: any set bit)
//   vcount(m)       lanes set in m
//   vmax_gt(x, lo)  x > lo ? x : lo (lo where x is NaN)
//   vtable_row      each lane's interval of a cubic table (vm_lanes.h: table_eval)
#ifndef SINEW_LANES_GENERIC_H_
#define SINEW_LANES_GENERIC_H_

#include <stdint.h>

#ifndef LANES_HAVE_SEL
VL vd vsel(vi mask, vd a, vd b) { return (vd)(((vi)a & mask) | ((vi)b & ~mask)); }
#endif
#ifndef LANES_HAVE_ANY
VL int vany(vi m) {
  int64_t r = 0;
  for (int l = 0; l < W; l++) r |= m[l];
  return r != 0;
}
#endif
#ifndef LANES_HAVE_SANY
VL int sany(vi m) { return vany(m); }
#endif
#ifndef LANES_HAVE_COUNT
VL int vcount(vi m) {
  int n = 0;
  for (int l = 0; l < W; l++) n += m[l] != 0;
  return n;
}
#endif
#ifndef LANES_HAVE_MAX_GT
VL vd vmax_gt(vd x, vd lo) { return vsel(x > lo, x, lo); }
#endif
#ifndef LANES_HAVE_TABLE_ROW
// Lane l's interval k = (int)u[l] of the table tab[l] (nodes of 4 doubles: c0..c3), k = 0
// where ok[l] is clear; t = u - k, the fraction of the interval.
VL void vtable_row(const double* const* tab, vi ok, vd u, vd* t, vd* c0, vd* c1, vd* c2, vd* c3) {
  for (int l = 0; l < W; l++) {
    int k = ok[l] ? (int)u[l] : 0;
    (*t)[l] = u[l] - k;
    const double* c = tab[l] + 4 * k;
    (*c0)[l] = c[0];
    (*c1)[l] = c[1];
    (*c2)[l] = c[2];
    (*c3)[l] = c[3];
  }
}
#endif

#endif  // SINEW_LANES_GENERIC_H_
