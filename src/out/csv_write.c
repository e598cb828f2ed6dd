// csv_write.c - result tables, written through a stage (complete, or not at all).
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "csv.h"
#include "stage.h"

int csv_writer_open(csv_writer* w, out_stage* st, const char* path, diag* err) {
  memset(w, 0, sizeof *w);
  w->sep = ',';
  w->sto_rows = -1;
  w->fp = out_stage_file(st, path, err);
  if (!w->fp) return -1;
  w->path = strdup(path && strcmp(path, "-") ? path : "<stdout>");
  if (!w->path) {
    w->fp = NULL;
    return diag_set(err, path, 0, "out of memory");
  }
  return 0;
}

int csv_writer_open_sto(csv_writer* w, out_stage* st, const char* path, const char* name, long nrows, diag* err) {
  if (csv_writer_open(w, st, path, err)) return -1;
  w->sep = '\t';
  w->sto_rows = nrows;
  snprintf(w->sto_name, sizeof w->sto_name, "%s", name);
  return 0;
}

void csv_header(csv_writer* w, const char* name) {
  if (w->sto_rows < 0) {
    if (w->ncol) fputc(',', w->fp);
    fputs(name, w->fp);
  } else {
    // .sto: the preamble counts the columns, so names wait for the end of the header row
    size_t n = strlen(name) + 2;
    if (w->header_len + n >= w->header_cap) {
      size_t cap = w->header_cap ? 2 * w->header_cap : 1024;
      while (cap <= w->header_len + n) cap *= 2;
      char* h = realloc(w->header, cap);
      if (!h) {
        w->failed = 1;
        return;
      }
      w->header = h;
      w->header_cap = cap;
    }
    w->header_len += (size_t)sprintf(w->header + w->header_len, w->ncol ? "\t%s" : "%s", name);
  }
  w->ncol++;
}

int csv_format_double(char* buf, size_t size, double x) {
  // 17 significant digits always read back to the same double (IEEE 754 binary64); a shorter
  // form is tried only where the 17-digit one hints that it exists (its last digits close to a
  // round number: 0.1 prints as 0.1, not 0.10000000000000001), so that most values cost one
  // conversion. Every form written reads back exactly; a few could be a digit shorter.
  if (x == 0.0) return snprintf(buf, size, "0");
  int n = snprintf(buf, size, "%.17g", x);
  int nd = 0, started = 0, d16 = 0, d17 = 0;
  for (const char* c = buf; *c && *c != 'e'; c++) {
    if (*c < '0' || *c > '9') continue;
    if (*c != '0') started = 1;
    if (!started) continue;
    nd++;
    if (nd == 16) d16 = *c - '0';
    if (nd == 17) d17 = *c - '0';
  }
  if (nd < 17) return n;  // %g dropped trailing zeros: short already
  // a 15-digit form lies within half an ulp (at most 11 units of the 17th digit) of x
  int tail = 10 * d16 + d17;
  char alt[40];
  if (tail <= 11 || tail >= 89) {
    int m = snprintf(alt, sizeof alt, "%.15g", x);
    if (strtod(alt, NULL) == x && (size_t)m < size) {
      memcpy(buf, alt, (size_t)m + 1);
      return m;
    }
  }
  if (d17 <= 1 || d17 >= 9) {
    int m = snprintf(alt, sizeof alt, "%.16g", x);
    if (strtod(alt, NULL) == x && (size_t)m < size) {
      memcpy(buf, alt, (size_t)m + 1);
      return m;
    }
  }
  return n;
}

void csv_value(csv_writer* w, double x) {
  if (w->col) fputc(w->sep, w->fp);
  if (x == 0.0) x = 0.0;  // -0 prints as 0, so identical states give identical bytes
  char buf[40];
  csv_format_double(buf, sizeof buf, x);
  fputs(buf, w->fp);
  w->col++;
}

void csv_end_row(csv_writer* w) {
  if (w->header) {
    fprintf(w->fp, "%s\nversion=1\nnRows=%ld\nnColumns=%d\ninDegrees=no\nendheader\n%s", w->sto_name, w->sto_rows,
            w->ncol, w->header);
    free(w->header);
    w->header = NULL;
  }
  fputc('\n', w->fp);
  w->col = 0;
  // the reason, while errno still holds it (stdio keeps only the error flag)
  if (!w->write_errno && ferror(w->fp)) w->write_errno = errno ? errno : EIO;
}

int csv_writer_close(csv_writer* w, diag* err) {
  free(w->header);
  w->header = NULL;
  int bad = w->failed || (w->fp && ferror(w->fp));
  if (bad)
    diag_set(err, w->path ? w->path : "", 0, "write failed: %s",
             w->failed ? "out of memory" : w->write_errno ? strerror(w->write_errno) : out_stream_error(w->fp));
  w->fp = NULL;
  free(w->path);
  w->path = NULL;
  return bad ? -1 : 0;
}
