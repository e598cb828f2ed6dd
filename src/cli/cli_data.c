// cli_data.c - where the shipped data files are found, for the sinew command and sinew-bench.
#include <stdio.h>
#include <unistd.h>

#include "cli.h"

int cli_find_data(const char* rel, char* out, int size) {
  const char* roots[] = {".", SINEW_SOURCE_DIR, SINEW_DATA_DIR};
  for (size_t k = 0; k < sizeof roots / sizeof roots[0]; k++) {
    snprintf(out, (size_t)size, "%s/%s", roots[k], rel);
    if (access(out, R_OK) == 0) return 0;
  }
  snprintf(out, (size_t)size, "%s", rel);
  return -1;
}
