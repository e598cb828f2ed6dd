// lanes_w1.h - the lane operations at one lane (the scalar path, vm_step_w1.c and
// spindle_lanes_w1.c): a mask is one lane, all ones or zero, so a select is a choice of one
// value, not a blend of bits through the integer registers (which cost the one-lane step 1.4x
// to 2.3x the time of the hand-written scalar step it replaced). The same bits as the
// generic ops (lanes_generic.h) wherever masks come from comparisons, as every mask here does.
#ifndef SINEW_LANES_W1_H_
#define SINEW_LANES_W1_H_

#define LANES_HAVE_SEL
VL vd vsel(vi mask, vd a, vd b) { return mask[0] ? a : b; }
#define LANES_HAVE_ANY
VL int vany(vi m) { return m[0] != 0; }
#define LANES_HAVE_COUNT
VL int vcount(vi m) { return m[0] != 0; }
#define LANES_HAVE_MAX_GT
VL vd vmax_gt(vd x, vd lo) { return x[0] > lo[0] ? x : lo; }

#endif  // SINEW_LANES_W1_H_
