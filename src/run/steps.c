// steps.c - the bounds of a run's time stepping (steps.h).
#include "steps.h"

#include <math.h>

int steps_check(double dt, double out_dt, double span, int any_out_dt, long* nsteps, long* out_every, diag* err) {
  if (!(dt >= STEP_DT_MIN && dt <= STEP_DT_MAX))
    return diag_set(err, "", 0, "the step (--dt) %.17g s is outside [%g, %g] s", dt, STEP_DT_MIN, STEP_DT_MAX);
  if (!(out_dt >= dt * (1 - 1e-9)))
    return diag_set(err, "", 0, "the output interval (--out-dt) %.17g s must not be shorter than the step (--dt) %.17g s",
                    out_dt, dt);
  double every = out_dt / dt;
  if (!any_out_dt && (every > (double)STEP_MAX_COUNT || fabs((double)lround(every) * dt - out_dt) > 1e-9 * out_dt))
    return diag_set(err, "", 0, "the output interval (--out-dt) %.17g s must be a whole multiple of the step (--dt) %.17g s",
                    out_dt, dt);
  double steps = span / dt;
  if (!(steps <= (double)STEP_MAX_COUNT))
    return diag_set(err, "", 0, "%.17g s at a step (--dt) of %.17g s is %.3g steps, more than the %ld a run may take",
                    span, dt, steps, STEP_MAX_COUNT);
  if (out_every) *out_every = lround(every);
  if (nsteps) *nsteps = lround(steps);
  return 0;
}
