// muscle_run.h - drive one musculotendon unit from a table (sinew muscle).
#ifndef SINEW_MUSCLE_RUN_H_
#define SINEW_MUSCLE_RUN_H_

#include "csv.h"
#include "diag.h"
#include "vm.h"

typedef struct muscle_drive {
  const csv_table* table;
  int col_t;                    // time [s]
  int col_act;                  // u, fes_amp or fenv
  int col_rate;                 // fes_rate [pps], or -1
  int col_len;                  // lmt or lce [m]
  int drive;                    // vm_drive
  int clamped;                  // 1 if col_len is lce
} muscle_drive;

// Resolve and check the columns of a drive table for muscle i of m (names, ranges, t).
// Return 0, or -1 with err naming file, line and column.
int muscle_drive_resolve(const csv_table* t, const vm_model* m, int i, muscle_drive* d, diag* err);

// Run muscle i from the drive's first to last time with step dt on the muscle core's path
// (vm_path_name; -1: the data's own choice), writing a row every out_dt. Rows of the drive inside a step split it, so corners land at their times.
// Return 0; 1 with err (time and muscle) on a numerical failure or a length out of range;
// 2 when progress (if not NULL), called now and then with the fraction done and user,
// returned nonzero to stop the run.
int muscle_run(const vm_model* m, int i, const char* name, const muscle_drive* d, double dt,
               double out_dt, int path, csv_writer* w, diag* err, int (*progress)(double, void*), void* user);

#endif  // SINEW_MUSCLE_RUN_H_
