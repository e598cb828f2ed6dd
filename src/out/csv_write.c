// csv_write.c - result tables, written through a stage (complete, or not at all).
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "csv.h"
#include "dtoa.h"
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
  // the shortest text that reads back to x (dtoa.h: Ryu's digits in %g's layout)
  if (size >= DTOA_MAX) return dtoa_shortest(x, buf);
  char tmp[DTOA_MAX];
  int n = dtoa_shortest(x, tmp);
  if (size > 0) {
    size_t k = (size_t)n < size - 1 ? (size_t)n : size - 1;  // cut short, as snprintf would
    memcpy(buf, tmp, k);
    buf[k] = '\0';
  }
  return n;
}

// a row is formatted into the writer's buffer and written whole at its end: one stdio call
// per row instead of two per value
static int row_room(csv_writer* w, size_t need) {
  if (w->row_len + need <= w->row_cap) return 1;
  size_t cap = w->row_cap ? 2 * w->row_cap : 4096;
  while (cap < w->row_len + need) cap *= 2;
  char* r = realloc(w->row, cap);
  if (!r) {
    w->failed = 1;
    return 0;
  }
  w->row = r;
  w->row_cap = cap;
  return 1;
}

void csv_value(csv_writer* w, double x) {
  if (!row_room(w, DTOA_MAX + 1)) return;
  if (w->col) w->row[w->row_len++] = w->sep;
  if (x == 0.0) x = 0.0;  // -0 prints as 0, so identical states give identical bytes
  w->row_len += (size_t)dtoa_shortest(x, w->row + w->row_len);
  w->col++;
}

void csv_copy_row(csv_writer* dst, const csv_writer* src) {
  if (!row_room(dst, src->row_len + 1)) return;
  char* out = dst->row + dst->row_len;
  if (dst->col) *out++ = dst->sep, dst->row_len++;
  for (size_t k = 0; k < src->row_len; k++) out[k] = src->row[k] == src->sep ? dst->sep : src->row[k];
  dst->row_len += src->row_len;
  dst->col += src->col;
}

void csv_end_row(csv_writer* w) {
  if (w->header) {
    fprintf(w->fp, "%s\nversion=1\nnRows=%ld\nnColumns=%d\ninDegrees=no\nendheader\n%s", w->sto_name, w->sto_rows,
            w->ncol, w->header);
    free(w->header);
    w->header = NULL;
  }
  if (row_room(w, 1)) {
    w->row[w->row_len++] = '\n';
    fwrite(w->row, 1, w->row_len, w->fp);
  }
  w->row_len = 0;
  w->col = 0;
  // the reason, while errno still holds it (stdio keeps only the error flag)
  if (!w->write_errno && ferror(w->fp)) w->write_errno = errno ? errno : EIO;
}

int csv_writer_close(csv_writer* w, diag* err) {
  free(w->header);
  w->header = NULL;
  free(w->row);
  w->row = NULL;
  w->row_len = w->row_cap = 0;
  int bad = w->failed || (w->fp && ferror(w->fp));
  if (bad)
    diag_set(err, w->path ? w->path : "", 0, "write failed: %s",
             w->failed ? "out of memory" : w->write_errno ? strerror(w->write_errno) : out_stream_error(w->fp));
  w->fp = NULL;
  free(w->path);
  w->path = NULL;
  return bad ? -1 : 0;
}
