// spindle_reference.h - the plain reference spindle step (spindle_reference.c), the oracle
// that test_spindle_paths holds every path to, bit for bit. Tests only.
#ifndef SINEW_SPINDLE_REFERENCE_H_
#define SINEW_SPINDLE_REFERENCE_H_

#include "spindle.h"

// spindle_step's contract: advance s by dt to length L [L0] with drives gd, gs [pps]
void spindle_reference_step(const spindle_params* p, spindle_state* s, double L, double gd, double gs, double dt,
                            spindle_out* out);

#endif  // SINEW_SPINDLE_REFERENCE_H_
