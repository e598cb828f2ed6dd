// experiments.h - what the library's experiments share beyond the public header (not
// installed): public types only, so that run.c, sweep.c and recorder.c, which include this
// and <sinew/sinew.h> alone of the library, see nothing of its internals.
#ifndef SINEW_EXPERIMENTS_H_
#define SINEW_EXPERIMENTS_H_

#include <stdarg.h>
#include <stdio.h>

#include "sinew/sinew.h"

// Fill err (if not NULL) as the library's errors are filled (file, line, one sentence) and
// return -1, so that callers can write `return exp_fail(...)`.
__attribute__((format(printf, 4, 5))) static inline int exp_fail(sinew_error* err, const char* file, int line,
                                                                 const char* fmt, ...) {
  if (!err) return -1;
  snprintf(err->file, sizeof err->file, "%s", file ? file : "");
  err->line = line;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(err->msg, sizeof err->msg, fmt, ap);
  va_end(ap);
  return -1;
}

// A run's statistics over every instant (t = 0 and after each step), for sweep summaries:
// caller-owned arrays (njoint or nmuscle each), n the instants counted.
typedef struct run_stats {
  double *q_final, *q_min, *q_max;              // per joint [rad]
  double *force_peak, *force_sum, *ia_sum, *ib_sum;  // per muscle [N, N, pps, pps]
  long n;
} run_stats;
// sinew_run, filling stats (NULL: none) while it steps (run.c).
int run_with_stats(const sinew_model* model, const sinew_run_options* o, sinew_run_result* res, sinew_error* e,
                   run_stats* stats);

// sinew_replay's DIR/fascicles.png (renderer.c, which draws with cairo) to fp, named path in
// messages: path and fascicle lengths [mm] of the two muscles named, each on its own axes, Ia
// [pps] below, and fascicle against path. The n instants t [s] and v[0..5]: muscle 0's path
// and fascicle, muscle 1's path and fascicle, their Ia. 0, or -1 with err.
int replay_figure(FILE* fp, const char* path, const char* const name[2], long n, const double* t,
                  const double* const v[6], sinew_error* err);

#endif  // SINEW_EXPERIMENTS_H_
