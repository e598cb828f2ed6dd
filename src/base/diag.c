// diag.c - the error record for bad input.
#include "diag.h"

#include <stdarg.h>
#include <stdio.h>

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

void diag_print(const diag* err) {
  if (err->file[0] && err->line > 0)
    fprintf(stderr, "sinew: %s:%d: %s\n", err->file, err->line, err->msg);
  else if (err->file[0])
    fprintf(stderr, "sinew: %s: %s\n", err->file, err->msg);
  else
    fprintf(stderr, "sinew: %s\n", err->msg);
}
