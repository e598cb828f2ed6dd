// version.c - the library's version and the check that a program's headers match it.
#include <stdio.h>

#include "api_internal.h"

const char* sinew_version(void) { return SINEW_VERSION_STRING; }

int sinew_abi_check(int major, int minor, int n, const size_t* sizes, sinew_error* err) {
  diag* e = (diag*)err;
  if (major != SINEW_VERSION_MAJOR || minor != SINEW_VERSION_MINOR)
    return diag_set(e, "", 0, "sinew headers %d.%d against library %s: rebuild the program with this library's headers",
                    major, minor, SINEW_VERSION_STRING);
  const size_t mine[] = {SINEW_ABI_STRUCTS(SINEW_ABI_SIZEOF_)};
#define SINEW_ABI_NAME_(s) #s,
  static const char* const names[] = {SINEW_ABI_STRUCTS(SINEW_ABI_NAME_)};
#undef SINEW_ABI_NAME_
  int count = (int)(sizeof mine / sizeof mine[0]);
  if (n != count || !sizes)
    return diag_set(e, "", 0, "sinew library %s has %d public structs, the program's headers %d: rebuild the program",
                    SINEW_VERSION_STRING, count, n);
  for (int k = 0; k < count; k++)
    if (sizes[k] != mine[k])
      return diag_set(e, "", 0, "struct %s is %zu bytes in the program's headers and %zu in sinew library %s: rebuild",
                      names[k], sizes[k], mine[k], SINEW_VERSION_STRING);
  return 0;
}
