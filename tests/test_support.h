// test_support.h - shared helpers for sinew's cmocka tests.
#ifndef SINEW_TEST_SUPPORT_H_
#define SINEW_TEST_SUPPORT_H_

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "csv.h"
#include "muscle_load.h"
#include "vm.h"

// cmocka's assert_float_equal casts to float: compare doubles here
#define assert_near(a, b, tol)                                                         \
  do {                                                                                 \
    double a_ = (a), b_ = (b);                                                         \
    if (!(fabs(a_ - b_) <= (tol)))                                                     \
      fail_msg("%s = %.10g, want %.10g +- %g", #a, a_, b_, (double)(tol));             \
  } while (0)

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

// A scratch folder /tmp/sinew-<tag>-<pid> for a test program: made (empty) by
// scratch_dir_make, removed by scratch_dir_remove; both return 0 on success.
extern char scratch_dir[64];
int scratch_dir_make(const char* tag);
int scratch_dir_remove(void);

// Run `sinew <args>` from the source tree with stdout and stderr to scratch_dir/stdout and
// scratch_dir/stderr; return its exit status.
int run_sinew(const char* args);

// A file's bytes, NUL-terminated (free it); NULL if unreadable. n may be NULL.
char* slurp(const char* path, size_t* n);

// Fail unless scratch_dir/stderr contains sub.
void assert_stderr_has(const char* sub);

// Does file exist?
int file_exists(const char* path);

// Write text to path (for bad-input fixtures made on the fly).
void write_text(const char* path, const char* text);

#endif  // SINEW_TEST_SUPPORT_H_
