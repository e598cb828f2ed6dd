// csv_write.c - result files, written to a temporary name and renamed when complete.
#include <errno.h>
#include <stdio.h>
#include <string.h>

#include "csv.h"

int csv_writer_open(csv_writer* w, const char* path, diag* err) {
  memset(w, 0, sizeof *w);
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

void csv_header(csv_writer* w, const char* name) {
  fprintf(w->fp, w->ncol ? ",%s" : "%s", name);
  w->ncol++;
}

void csv_value(csv_writer* w, double x) {
  // 10 significant digits: more than any quantity here is known to, and byte-stable
  fprintf(w->fp, w->col ? ",%.10g" : "%.10g", x);
  w->col++;
}

void csv_end_row(csv_writer* w) {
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
  if (w->fp) fclose(w->fp);
  w->fp = NULL;
  if (w->tmp[0]) remove(w->tmp);
  w->tmp[0] = '\0';
}
