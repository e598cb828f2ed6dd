// test_support.h - shared helpers for sinew's cmocka tests.
#ifndef SINEW_TEST_SUPPORT_H_
#define SINEW_TEST_SUPPORT_H_

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

// the helpers over the internal layers, for the tests that link them (SINEW_TEST_INTERNAL,
// tests/CMakeLists.txt); the others see the public headers alone
#ifdef SINEW_TEST_INTERNAL
#include "test_support_core.h"
#endif

// cmocka's assert_float_equal casts to float: compare doubles here
#define assert_near(a, b, tol)                                                         \
  do {                                                                                 \
    double a_ = (a), b_ = (b);                                                         \
    if (!(fabs(a_ - b_) <= (tol)))                                                     \
      fail_msg("%s = %.10g, want %.10g +- %g", #a, a_, b_, (double)(tol));             \
  } while (0)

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
