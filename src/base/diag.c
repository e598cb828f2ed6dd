// diag.c - the error record for bad input.
#include "diag.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

int diag_set(diag* err, const char* file, int line, const char* fmt, ...) {
  if (!err) return -1;
  snprintf(err->file, sizeof err->file, "%s", file ? file : "");
  err->line = line;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(err->msg, sizeof err->msg, fmt, ap);
  va_end(ap);
  return -1;
}

const char* diag_num(double x, char* buf) {
  for (int digits = 6; digits <= 17; digits++) {
    snprintf(buf, DIAG_NUM_SIZE, "%.*g", digits, x);
    if (!isfinite(x) || strtod(buf, NULL) == x) break;
  }
  return buf;
}

void diag_print(const diag* err) {
  if (err->file[0] && err->line > 0)
    fprintf(stderr, "sinew: %s:%d: %s\n", err->file, err->line, err->msg);
  else if (err->file[0])
    fprintf(stderr, "sinew: %s: %s\n", err->file, err->msg);
  else
    fprintf(stderr, "sinew: %s\n", err->msg);
}
