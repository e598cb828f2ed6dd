// test_version.c - the headers and the library agree, and a mismatch is named, not silent.
#include <stdio.h>
#include <string.h>

#include "sinew/sinew.h"
#include "test_support.h"

static void header_matches_library(void** state) {
  (void)state;
  sinew_error err;
  assert_int_equal(sinew_check_header(&err), 0);
  char v[32];
  snprintf(v, sizeof v, "%d.%d.%d", SINEW_VERSION_MAJOR, SINEW_VERSION_MINOR, SINEW_VERSION_PATCH);
  assert_string_equal(sinew_version(), v);
  assert_string_equal(sinew_version(), SINEW_VERSION_STRING);
}

static void mismatches_are_named(void** state) {
  (void)state;
  sinew_error err;
  size_t sizes[] = {SINEW_ABI_STRUCTS(SINEW_ABI_SIZEOF_)};
  enum { NSTRUCT = sizeof sizes / sizeof sizes[0] };
  assert_int_equal(NSTRUCT, 17);  // every public struct, the commands' own (sinew_muscle_run_options ...) too
  assert_int_equal(sinew_abi_check(SINEW_VERSION_MAJOR, SINEW_VERSION_MINOR, NSTRUCT, sizes, &err), 0);
  // a program built with a larger SINEW_PATH_MAX (the override the header no longer has)
  sizes[0] += 4096;
  assert_int_equal(sinew_abi_check(SINEW_VERSION_MAJOR, SINEW_VERSION_MINOR, NSTRUCT, sizes, &err), -1);
  assert_non_null(strstr(err.msg, "struct sinew_error is"));
  sizes[0] -= 4096;
  assert_int_equal(sinew_abi_check(SINEW_VERSION_MAJOR + 1, SINEW_VERSION_MINOR, NSTRUCT, sizes, &err), -1);
  assert_non_null(strstr(err.msg, "rebuild the program"));
  assert_int_equal(sinew_abi_check(SINEW_VERSION_MAJOR, SINEW_VERSION_MINOR, NSTRUCT - 1, sizes, &err), -1);
  assert_non_null(strstr(err.msg, "public structs"));
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(header_matches_library), cmocka_unit_test(mismatches_are_named)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
