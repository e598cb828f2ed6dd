// csv_read.c - numeric CSV tables with file:line:column errors.
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "csv.h"

static char* trim(char* s) {
  while (*s == ' ' || *s == '\t') s++;
  size_t n = strlen(s);
  while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\t' || s[n - 1] == '\r' || s[n - 1] == '\n')) s[--n] = '\0';
  return s;
}

static int grow(void** p, size_t* cap, size_t need, size_t elem) {
  if (need <= *cap) return 0;
  size_t n = *cap ? *cap : 64;
  while (n < need) n *= 2;
  void* q = realloc(*p, n * elem);
  if (!q) return -1;
  *p = q;
  *cap = n;
  return 0;
}

void csv_free(csv_table* t) {
  if (!t) return;
  free(t->name);
  free(t->value);
  free(t->line);
  memset(t, 0, sizeof *t);
}

int csv_load(const char* path, csv_table* t, diag* err) {
  memset(t, 0, sizeof *t);
  snprintf(t->file, sizeof t->file, "%s", path);
  FILE* fp = fopen(path, "r");
  if (!fp) return diag_set(err, path, 0, "cannot open: %s", strerror(errno));
  char* buf = NULL;
  size_t bufcap = 0, valcap = 0, linecap = 0;
  int lineno = 0, rc = 0;
  while (getline(&buf, &bufcap, fp) > 0) {
    lineno++;
    char* s = trim(buf);
    if (*s == '\0' || *s == '#') continue;
    if (t->ncol == 0) {
      // header: count fields, then copy names
      int n = 1;
      for (char* c = s; *c; c++) n += *c == ',';
      t->name = calloc((size_t)n, sizeof *t->name);
      if (!t->name) { rc = diag_set(err, path, lineno, "out of memory"); break; }
      char* f = s;
      for (int k = 0; k < n; k++) {
        char* comma = strchr(f, ',');
        if (comma) *comma = '\0';
        char* name = trim(f);
        if (!*name) { rc = diag_set(err, path, lineno, "column %d of the header has no name", k + 1); break; }
        if (strlen(name) >= CSV_NAME_MAX) { rc = diag_set(err, path, lineno, "column name '%.20s...' is too long", name); break; }
        for (int j = 0; j < k; j++)
          if (!strcmp(t->name[j], name)) { rc = diag_set(err, path, lineno, "duplicate column '%s'", name); break; }
        if (rc) break;
        strcpy(t->name[k], name);
        f = comma ? comma + 1 : f + strlen(f);
      }
      if (rc) break;
      t->ncol = n;
      continue;
    }
    if (grow((void**)&t->value, &valcap, (size_t)(t->nrow + 1) * (size_t)t->ncol, sizeof(double)) ||
        grow((void**)&t->line, &linecap, (size_t)t->nrow + 1, sizeof(int))) {
      rc = diag_set(err, path, lineno, "out of memory");
      break;
    }
    double* row = t->value + (size_t)t->nrow * t->ncol;
    char* f = s;
    int k = 0;
    for (; k < t->ncol; k++) {
      char* comma = strchr(f, ',');
      if (comma) *comma = '\0';
      char* field = trim(f);
      char* end = NULL;
      errno = 0;
      double x = strtod(field, &end);
      // an underflow (ERANGE with a tiny result) is a number; an overflow is not finite
      if (!*field || *end != '\0' || !isfinite(x)) {
        rc = diag_set(err, path, lineno, "column '%s': '%s' is not a finite number", t->name[k], field);
        break;
      }
      row[k] = x;
      if (!comma) { k++; break; }
      f = comma + 1;
      if (k == t->ncol - 1) { rc = diag_set(err, path, lineno, "more fields than the %d header columns", t->ncol); break; }
    }
    if (rc) break;
    if (k < t->ncol) { rc = diag_set(err, path, lineno, "%d fields, the header has %d columns", k, t->ncol); break; }
    t->line[t->nrow++] = lineno;
  }
  free(buf);
  fclose(fp);
  if (rc == 0 && t->ncol == 0) rc = diag_set(err, path, 0, "the file is empty: it needs a header row");
  if (rc == 0 && t->nrow == 0) rc = diag_set(err, path, lineno, "the file has a header but no rows");
  if (rc) csv_free(t);
  return rc;
}

int csv_col(const csv_table* t, const char* name) {
  for (int k = 0; k < t->ncol; k++)
    if (!strcmp(t->name[k], name)) return k;
  return -1;
}

double csv_interp(const csv_table* t, int ct, int c, double tt, int* row, double* slope) {
  int r = *row;
  if (r < 0 || r >= t->nrow) r = 0;
  while (r > 0 && tt < csv_at(t, r, ct)) r--;  // short steps back (central differences) stay cheap
  while (r + 1 < t->nrow && csv_at(t, r + 1, ct) <= tt) r++;
  *row = r;
  double t0 = csv_at(t, r, ct), v0 = csv_at(t, r, c);
  if (r + 1 >= t->nrow || tt < t0) {
    *slope = 0.0;
    return v0;
  }
  *slope = (csv_at(t, r + 1, c) - v0) / (csv_at(t, r + 1, ct) - t0);
  return v0 + *slope * (tt - t0);
}

int csv_check_increasing(const csv_table* t, int col, diag* err) {
  for (int r = 1; r < t->nrow; r++)
    if (!(csv_at(t, r, col) > csv_at(t, r - 1, col)))
      return diag_set(err, t->file, t->line[r], "column '%s': %g does not increase on the previous row's %g",
                      t->name[col], csv_at(t, r, col), csv_at(t, r - 1, col));
  return 0;
}

int csv_check_range(const csv_table* t, int col, double lo, double hi, diag* err) {
  for (int r = 0; r < t->nrow; r++) {
    double x = csv_at(t, r, col);
    if (!(x >= lo && x <= hi))
      return diag_set(err, t->file, t->line[r], "column '%s': %g is outside [%g, %g]", t->name[col], x, lo, hi);
  }
  return 0;
}
