// csv_read.c - numeric CSV tables with file:line:column errors.
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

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

// Limits on what a table may hold, so that a damaged or hostile file is refused with a
// message instead of taking the machine's memory: columns, characters in one line, values.
#define CSV_MAX_COLS 10000
#define CSV_MAX_LINE (4L << 20)
#define CSV_MAX_VALUES (50L * 1000 * 1000)
// and bytes in the file (50 million values of ten characters)
#define CSV_FILE_MAX (512L << 20)

static int by_name(const void* a, const void* b, void* names) {
  char (*n)[CSV_NAME_MAX] = names;
  return strcmp(n[*(const int*)a], n[*(const int*)b]);
}

// merge sort of column indices by name (qsort has no context argument in C11)
static void sort_idx(int* idx, int* tmp, int n, void* names) {
  if (n < 2) return;
  int h = n / 2;
  sort_idx(idx, tmp, h, names);
  sort_idx(idx + h, tmp, n - h, names);
  int i = 0, j = h, k = 0;
  while (i < h && j < n) tmp[k++] = by_name(&idx[i], &idx[j], names) <= 0 ? idx[i++] : idx[j++];
  while (i < h) tmp[k++] = idx[i++];
  while (j < n) tmp[k++] = idx[j++];
  memcpy(idx, tmp, sizeof *idx * (size_t)n);
}

// the header row: names, none empty, none too long, no two alike (O(n log n))
static int read_header(char* s, csv_table* t, const char* path, int lineno, diag* err) {
  int n = 1;
  for (char* c = s; *c; c++) n += *c == ',';
  if (n > CSV_MAX_COLS) return diag_set(err, path, lineno, "the header has %d columns; at most %d are allowed", n, CSV_MAX_COLS);
  t->name = calloc((size_t)n, sizeof *t->name);
  if (!t->name) return diag_set(err, path, lineno, "out of memory");
  char* f = s;
  for (int k = 0; k < n; k++) {
    char* comma = strchr(f, ',');
    if (comma) *comma = '\0';
    char* name = trim(f);
    if (!*name) return diag_set(err, path, lineno, "column %d of the header has no name", k + 1);
    if (strlen(name) >= CSV_NAME_MAX)
      return diag_set(err, path, lineno, "column %d: name '%.20s...' is longer than %d characters", k + 1, name, CSV_NAME_MAX - 1);
    strcpy(t->name[k], name);
    f = comma ? comma + 1 : f + strlen(f);
  }
  int* idx = malloc(sizeof *idx * 2 * (size_t)n);
  if (!idx) return diag_set(err, path, lineno, "out of memory");
  for (int k = 0; k < n; k++) idx[k] = k;
  sort_idx(idx, idx + n, n, t->name);
  int dup = -1;
  for (int k = 1; k < n; k++)
    if (!strcmp(t->name[idx[k]], t->name[idx[k - 1]]) && (dup < 0 || idx[k] < dup))
      dup = idx[k] > idx[k - 1] ? idx[k] : idx[k - 1];
  free(idx);
  if (dup >= 0) return diag_set(err, path, lineno, "duplicate column '%s'", t->name[dup]);
  t->ncol = n;
  return 0;
}

// The file is read in blocks, a line assembled from them up to CSV_MAX_LINE characters, so
// that no more than that is ever buffered, whatever the file holds (one endless line, say).
#define CSV_BLOCK (64 << 10)

typedef struct {
  FILE* fp;
  const char* path;
  const csv_poll* poll;
  char* block;                  // CSV_BLOCK bytes read ahead
  size_t pos, end;
  char* line;                   // the line being assembled, NUL-terminated, no newline
  size_t len, cap;
  long long total;              // bytes read so far
  int stopped;
} line_reader;

// The next line into r->line: 1, 0 at the end of the file, -1 with err (CSV_STOPPED in
// r->stopped when the poll asked to stop).
static int next_line(line_reader* r, int lineno, diag* err) {
  r->len = 0;
  int any = 0;
  for (;;) {
    if (r->pos == r->end) {
      // between blocks: a signal stops a long read here
      if (r->poll && r->poll->stop && r->poll->stop(r->poll->user)) {
        r->stopped = 1;
        return diag_set(err, r->path, lineno, "stopped while reading the file");
      }
      r->end = fread(r->block, 1, CSV_BLOCK, r->fp);
      r->pos = 0;
      if (r->end == 0) {
        if (ferror(r->fp)) return diag_set(err, r->path, lineno, "read error: %s", strerror(errno));
        if (any) r->line[r->len] = '\0';  // a last line without a newline (any: r->line is allocated)
        return any;
      }
      r->total += (long long)r->end;
      if (r->total > CSV_FILE_MAX)
        return diag_set(err, r->path, lineno, "the file is larger than %ld MB", CSV_FILE_MAX >> 20);
    }
    any = 1;
    char* from = r->block + r->pos;
    char* nl = memchr(from, '\n', r->end - r->pos);
    size_t take = nl ? (size_t)(nl - from) : r->end - r->pos;
    if (r->len + take > CSV_MAX_LINE)
      return diag_set(err, r->path, lineno, "line longer than %ld characters", CSV_MAX_LINE);
    if (r->len + take + 1 > r->cap) {
      size_t cap = r->cap ? r->cap : 256;
      while (cap < r->len + take + 1) cap *= 2;
      if (cap > CSV_MAX_LINE + 1) cap = CSV_MAX_LINE + 1;
      char* q = realloc(r->line, cap);
      if (!q) return diag_set(err, r->path, lineno, "out of memory");
      r->line = q;
      r->cap = cap;
    }
    memcpy(r->line + r->len, from, take);
    r->len += take;
    r->pos += take;
    if (nl) {
      r->pos++;
      r->line[r->len] = '\0';
      return 1;
    }
  }
}

// Only regular files: a FIFO would block the open and a device (/dev/zero) never ends. The
// open file is checked again (fstat), so that a name swapped after the stat gains nothing.
static FILE* open_regular(const char* path, diag* err) {
  struct stat st;
  if (stat(path, &st) != 0) return diag_set(err, path, 0, "cannot open: %s", strerror(errno)), NULL;
  if (S_ISDIR(st.st_mode)) return diag_set(err, path, 0, "cannot open: it is a directory"), NULL;
  if (!S_ISREG(st.st_mode)) return diag_set(err, path, 0, "cannot open: not a regular file"), NULL;
  if (st.st_size > CSV_FILE_MAX) return diag_set(err, path, 0, "the file is larger than %ld MB", CSV_FILE_MAX >> 20), NULL;
  // O_NONBLOCK: should the name become a FIFO after the stat, the open does not wait for a writer
  int fd = open(path, O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) return diag_set(err, path, 0, "cannot open: %s", strerror(errno)), NULL;
  struct stat now;
  FILE* fp = NULL;
  if (fstat(fd, &now) != 0 || !S_ISREG(now.st_mode)) diag_set(err, path, 0, "cannot open: not a regular file");
  else if (!(fp = fdopen(fd, "r"))) diag_set(err, path, 0, "cannot open: %s", strerror(errno));
  if (!fp) close(fd);
  return fp;
}

int csv_load(const char* path, csv_table* t, diag* err) { return csv_load_poll(path, t, NULL, err); }

int csv_load_poll(const char* path, csv_table* t, const csv_poll* poll, diag* err) {
  memset(t, 0, sizeof *t);
  if (strlen(path) >= sizeof t->file)
    return diag_set(err, path, 0, "the path is longer than %d characters", (int)sizeof t->file - 1);
  snprintf(t->file, sizeof t->file, "%s", path);
  FILE* fp = open_regular(path, err);
  if (!fp) return -1;
  line_reader lr = {.fp = fp, .path = path, .poll = poll, .block = malloc(CSV_BLOCK)};
  size_t valcap = 0, linecap = 0;
  int lineno = 0, rc = 0, got;
  if (!lr.block) rc = diag_set(err, path, 0, "out of memory");
  while (rc == 0 && (got = next_line(&lr, lineno + 1, err)) != 0) {
    if (got < 0) {
      rc = -1;
      break;
    }
    lineno++;
    if (memchr(lr.line, '\0', lr.len)) { rc = diag_set(err, path, lineno, "a NUL byte in the line"); break; }
    char* s = lr.line;
    // a UTF-8 byte-order mark (spreadsheet exports) is not part of the first name
    if (lineno == 1 && !memcmp(s, "\xEF\xBB\xBF", 3)) s += 3;
    s = trim(s);
    if (*s == '\0' || *s == '#') continue;
    if (t->ncol == 0) {
      if ((rc = read_header(s, t, path, lineno, err))) break;
      continue;
    }
    if ((long)(t->nrow + 1) * t->ncol > CSV_MAX_VALUES) {
      rc = diag_set(err, path, lineno, "more than %ld values in the table", CSV_MAX_VALUES);
      break;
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
        rc = diag_set(err, path, lineno, "column '%s': '%.40s%s' is not a finite number", t->name[k], field,
                      strlen(field) > 40 ? "..." : "");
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
  free(lr.block);
  free(lr.line);
  fclose(fp);
  if (rc == 0 && t->ncol == 0) rc = diag_set(err, path, 0, "the file is empty: it needs a header row");
  if (rc == 0 && t->nrow == 0) rc = diag_set(err, path, lineno, "the file has a header but no rows");
  if (rc) csv_free(t);
  return rc && lr.stopped ? CSV_STOPPED : rc;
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
  for (int r = 1; r < t->nrow; r++) {
    double a = csv_at(t, r - 1, col), b = csv_at(t, r, col);
    char x[32], y[32], z[32], w[32];
    if (!(b > a))
      return diag_set(err, t->file, t->line[r], "column '%s': %s does not increase on the previous row's %s",
                      t->name[col], diag_num(b, x), diag_num(a, y));
    // rows closer than that are no segment a step could resolve, and their slopes overflow
    if (!(b - a >= CSV_MIN_SPACING))
      return diag_set(err, t->file, t->line[r],
                      "column '%s': %s is only %s after the previous row's %s; rows must be at least %s s apart (a "
                      "thousandth of the shortest step, 1e-6 s)",
                      t->name[col], diag_num(b, x), diag_num(b - a, z), diag_num(a, y), diag_num(CSV_MIN_SPACING, w));
  }
  return 0;
}

int csv_check_range(const csv_table* t, int col, double lo, double hi, diag* err) {
  for (int r = 0; r < t->nrow; r++) {
    double x = csv_at(t, r, col);
    if (!(x >= lo && x <= hi)) {
      char a[32], b[32], c[32];
      return diag_set(err, t->file, t->line[r], "column '%s': %s is outside [%s, %s]", t->name[col], diag_num(x, a),
                      diag_num(lo, b), diag_num(hi, c));
    }
  }
  return 0;
}
