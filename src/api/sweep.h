// sweep.h - the sweep table's reader alone (src/api/sweep.c), for the fuzz target.
#ifndef SINEW_SWEEP_H_
#define SINEW_SWEEP_H_

#include "diag.h"
#include "sinew/sinew.h"

// Read SWEEP.csv as sinew_sweep reads it, against model's joints, and free it: 0 with its
// runs and columns counted, or -1 with err.
int sweep_table_probe(const char* path, const sinew_model* model, int* nrow, int* ncol, diag* err);

#endif  // SINEW_SWEEP_H_
