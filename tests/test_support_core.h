// test_support_core.h - the tests' helpers over the internal layers (test_support_core.c):
// the muscle file loader, drive tables, muscle_run. Included by test_support.h in the tests
// that link the layers (SINEW_TEST_INTERNAL).
#ifndef SINEW_TEST_SUPPORT_CORE_H_
#define SINEW_TEST_SUPPORT_CORE_H_

#include "csv.h"
#include "muscle_load.h"
#include "vm.h"

// the shipped fibre-type table and example muscle (muscles/)
void load_example(fibre_table* table, vm_muscle_spec* spec);

// the example muscle with one fibre type at fraction 1 ("slow" or "fast")
vm_muscle_spec single_type(const fibre_table* table, vm_muscle_spec spec, const char* type);

// spec with another recruitment mode: every type gets `units` motor units (0 = the core's
// default) and no recruitment threshold (thresholds belong to continuous recruitment)
vm_muscle_spec with_recruitment(vm_muscle_spec spec, vm_recruitment recruitment, int units);

vm_model* compile(const fibre_table* table, const vm_muscle_spec* spec);

// Muscle i of a many-muscle test model: mass, l0, l0t and lmt_max varying with i (so that a
// block of SIMD lanes holds different muscles), ur 0.6, continuous, no fibre groups yet.
vm_muscle_spec varied_muscle(int i);

// A drive table built in memory: columns named by a comma list, rows filled by the caller.
void table_make(csv_table* t, const char* columns, int nrow);
void table_set(csv_table* t, int row, const char* col, double v);

// Run muscle_run on a drive table and read the output back. Return 0 or the run's status.
int run_table(const vm_model* m, const csv_table* drive, double dt, double out_dt, csv_table* out);

#endif  // SINEW_TEST_SUPPORT_CORE_H_
