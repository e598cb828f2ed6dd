// steps.h - the bounds of a run's time stepping, shared by the library's runs and the
// commands: at most 10 ms a step (the limb's stops and the activation dynamics are
// validated at that step), at least 1 us (nothing in the models acts faster than about
// 0.1 ms; finer steps only pile up rounding and step counts), at most 1e9 steps a run
// (about 40 minutes of the arm, and exact in a double).
#ifndef SINEW_STEPS_H_
#define SINEW_STEPS_H_

#include "diag.h"

#define STEP_DT_MIN 1e-6
#define STEP_DT_MAX 1e-2
#define STEP_MAX_COUNT 1000000000L

// Check dt, out_dt (not shorter than dt; a whole multiple of it unless any_out_dt) and the
// step count of span seconds. 0 with *nsteps and *out_every set (either may be NULL), or -1
// with err saying why (naming --dt and --out-dt, as the commands call them).
int steps_check(double dt, double out_dt, double span, int any_out_dt, long* nsteps, long* out_every, diag* err);

#endif  // SINEW_STEPS_H_
