// csv_write.c - result files, written to a temporary name and renamed when complete.
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "csv.h"

int csv_writer_open(csv_writer* w, const char* path, diag* err) {
  memset(w, 0, sizeof *w);
  w->sep = ',';
  w->sto_rows = -1;
  if (!path || !strcmp(path, "-")) {
    // stdout gets the rows only once the run is complete, like a renamed file
    w->fp = tmpfile();
    w->to_stdout = 1;
    if (!w->fp) return diag_set(err, "<stdout>", 0, "cannot create a temporary file: %s", strerror(errno));
    return 0;
  }
  snprintf(w->path, sizeof w->path, "%s", path);
  snprintf(w->tmp, sizeof w->tmp, "%s.tmp", path);
  w->fp = fopen(w->tmp, "w");
  if (!w->fp) return diag_set(err, path, 0, "cannot write '%s': %s", w->tmp, strerror(errno));
  return 0;
}

int csv_writer_open_sto(csv_writer* w, const char* path, const char* name, long nrows, diag* err) {
  if (csv_writer_open(w, path, err)) return -1;
  w->sep = '\t';
  w->sto_rows = nrows;
  snprintf(w->sto_name, sizeof w->sto_name, "%s", name);
  return 0;
}

void csv_header(csv_writer* w, const char* name) {
  if (w->sto_rows < 0) {
    fprintf(w->fp, w->ncol ? ",%s" : "%s", name);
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

void csv_value(csv_writer* w, double x) {
  // 10 significant digits: more than any quantity here is known to, and byte-stable
  if (w->col) fputc(w->sep, w->fp);
  if (fabs(x) < 1e-200) x = 0.0;  // subnormal leftovers (a slack tendon's force) print as 0
  fprintf(w->fp, "%.10g", x);
  w->col++;
}

void csv_end_row(csv_writer* w) {
  if (w->header) {
    fprintf(w->fp, "%s\nversion=1\nnRows=%ld\nnColumns=%d\ninDegrees=no\nendheader\n%s", w->sto_name, w->sto_rows,
            w->ncol, w->header);
    free(w->header);
    w->header = NULL;
  }
  if (fputc('\n', w->fp) == EOF) w->failed = 1;
  w->col = 0;
}

int csv_writer_commit(csv_writer* w, diag* err) {
  if (!w->fp) return 0;
  int bad = w->failed || ferror(w->fp);
  if (w->to_stdout) {
    char buf[1 << 16];
    size_t n;
    rewind(w->fp);
    while (!bad && (n = fread(buf, 1, sizeof buf, w->fp)) > 0) bad |= fwrite(buf, 1, n, stdout) != n;
    bad |= fflush(stdout) != 0;
    fclose(w->fp);
    w->fp = NULL;
    return bad ? diag_set(err, "<stdout>", 0, "write failed") : 0;
  }
  bad |= fclose(w->fp) != 0;
  w->fp = NULL;
  if (bad) {
    remove(w->tmp);
    return diag_set(err, w->path, 0, "write failed: %s", strerror(errno));
  }
  if (rename(w->tmp, w->path) != 0) {
    int e = errno;
    remove(w->tmp);
    return diag_set(err, w->path, 0, "cannot rename into place: %s", strerror(e));
  }
  w->tmp[0] = '\0';
  return 0;
}

void csv_writer_abort(csv_writer* w) {
  free(w->header);
  w->header = NULL;
  if (w->fp) fclose(w->fp);
  w->fp = NULL;
  if (w->tmp[0]) remove(w->tmp);
  w->tmp[0] = '\0';
}
