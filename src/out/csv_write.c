// csv_write.c - result tables, written through a stage (complete, or not at all).
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "csv.h"
#include "dtoa.h"
#include "stage.h"
#include "writer_thread.h"

int csv_writer_open(csv_writer* w, out_stage* st, const char* path, diag* err) {
  memset(w, 0, sizeof *w);
  w->sep = ',';
  w->sto_rows = -1;
  w->slot = -1;
  w->twin_cols = -1;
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
  w->in_header = 1;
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
        w->failed = "out of memory";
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

static csv_block* block_new(int cap) {
  csv_block* b = calloc(1, sizeof *b);
  if (!b) return NULL;
  b->cap = cap;
  b->val = malloc(sizeof *b->val * (size_t)cap);
  b->row = malloc(sizeof *b->row * (size_t)cap);
  if (!b->val || !b->row) {
    free(b->val);
    free(b->row);
    free(b);
    return NULL;
  }
  return b;
}

static void block_free(csv_block* b) {
  if (!b) return;
  free(b->val);
  free(b->row);
  free(b);
}

// room for twice the values (a row longer than a block); 0, or -1
static int block_grow(csv_block* b) {
  int cap = 2 * b->cap;
  double* v = realloc(b->val, sizeof *v * (size_t)cap);
  if (v) b->val = v;
  csv_row_end* r = v ? realloc(b->row, sizeof *r * (size_t)cap) : NULL;
  if (r) b->row = r;
  if (!v || !r) return -1;
  b->cap = cap;
  return 0;
}

// a row could not be kept: the close says why, and csv_value no longer fills a block
static void fail(csv_writer* w, const char* why) {
  if (!w->failed) w->failed = why;
  w->fill = NULL;
}

// the block being filled (-1: none yet)
static void set_slot(csv_writer* w, int slot) {
  w->slot = slot;
  w->fill = slot >= 0 && !w->failed ? w->block[slot] : NULL;
}

// room for the text of at most cap values (each at most DTOA_MAX - 1 characters and a
// separator) and as many line ends, with DTOA_ROOM to spare for the last value, and as much
// for the twin's if there is one; 0, or -1
static int text_room(csv_writer* w, int cap, int twin) {
  size_t need = (size_t)cap * (DTOA_MAX + 1) + DTOA_ROOM;
  if (need > w->text_cap) {
    char* t = realloc(w->text, need);
    if (!t) return -1;
    w->text = t;
    w->text_cap = need;
  }
  if (twin && need > w->twin_cap) {
    char* t = realloc(w->twin_text, need);
    if (!t) return -1;
    w->twin_text = t;
    w->twin_cap = need;
  }
  return 0;
}

static void write_all(FILE* fp, const char* text, size_t n, int* write_errno) {
  // the reason, while errno still holds it (stdio keeps only the error flag)
  if (n && fwrite(text, 1, n, fp) != n && !*write_errno) *write_errno = errno ? errno : EIO;
}

// on the writer's thread (or the caller's): the rows of a block as text, to the file and to
// the twin's; after a failed write nothing more is formatted (the stage will be aborted)
static void block_work(void* ctx, int slot) {
  csv_writer* w = ctx;
  const csv_block* b = w->block[slot];
  csv_writer* twin = b->twin;
  if (w->write_errno || w->thread_failed || (twin && twin->write_errno)) return;
  if (text_room(w, b->cap, twin != NULL)) {
    w->thread_failed = 1;
    return;
  }
  char *p = w->text, *tp = w->twin_text;
  const char sep = w->sep;
  int v = 0;
  for (int r = 0; r < b->nrow; r++) {
    const int end = (int)b->row[r].end, ntwin = b->row[r].twin;
    char *start = p, *twin_end = ntwin == 0 ? p : NULL;
    for (int c = 0; v < end; v++) {
      if (c) *p++ = sep;
      p += dtoa_shortest_room(b->val[v], p);
      if (++c == ntwin) twin_end = p;
    }
    *p++ = '\n';
    if (twin && twin_end) {
      // the same text with the twin's separator: no value contains either
      const char tsep = twin->sep;
      for (const char* s = start; s < twin_end; s++) *tp++ = *s == sep ? tsep : *s;
      *tp++ = '\n';
    }
  }
  write_all(w->fp, w->text, (size_t)(p - w->text), &w->write_errno);
  if (twin) write_all(twin->fp, w->twin_text, (size_t)(tp - w->twin_text), &twin->write_errno);
}

// the block to fill next, with the ring made at the first row; 0, or -1 (w->failed says why)
static int rows_start(csv_writer* w) {
  if (!w->thread) {
    // a FIFO or a device is written on the caller's thread: a write that blocks there is the
    // caller's to interrupt (a stop signal), not a thread's that nothing would wake
    struct stat sb;
    int regular = fstat(fileno(w->fp), &sb) == 0 && S_ISREG(sb.st_mode);
    w->thread = out_thread_new(CSV_NSLOT, w->sync || !regular, block_work, w);
    for (int k = 0; k < CSV_NSLOT && w->thread; k++)
      if (!(w->block[k] = block_new(CSV_ROW_BLOCK))) break;
    if (!w->thread || !w->block[CSV_NSLOT - 1]) {
      fail(w, "out of memory");
      return -1;
    }
  }
  int slot = out_thread_slot(w->thread, 0);
  w->block[slot]->nval = w->block[slot]->nrow = 0;
  set_slot(w, slot);
  return 0;
}

// the whole rows of the block being filled to the thread, the row in progress carried to the
// next block; 0, or -1
static int submit_rows(csv_writer* w) {
  csv_block* b = w->block[w->slot];
  const int row0 = b->nrow ? (int)b->row[b->nrow - 1].end : 0;
  const int next_slot = out_thread_slot(w->thread, 1);
  csv_block* next = w->block[next_slot];
  next->nval = b->nval - row0;
  next->nrow = 0;
  while (next->nval >= next->cap)  // a row that grew the block it started in
    if (block_grow(next)) {
      fail(w, "out of memory");
      return -1;
    }
  memcpy(next->val, b->val + row0, sizeof *b->val * (size_t)next->nval);
  b->nval = row0;
  b->twin = w->twin;
  out_thread_submit(w->thread);
  set_slot(w, next_slot);
  return 0;
}

// the block being filled is full of values: its rows go, or if the row in progress fills
// it alone, it grows; 0, or -1
static int block_full(csv_writer* w) {
  csv_block* b = w->block[w->slot];
  if (b->nrow) return submit_rows(w);
  if (block_grow(b)) {
    fail(w, "out of memory");
    return -1;
  }
  return 0;
}

void csv_value_slow(csv_writer* w, double x) {
  if (!w->fp || w->failed) return;
  if (w->twin_of) {
    fail(w, "a twin's row took a value of its own");
    return;
  }
  if (w->slot < 0 && rows_start(w)) return;
  if (w->block[w->slot]->nval == w->block[w->slot]->cap && block_full(w)) return;
  csv_block* b = w->block[w->slot];
  if (x == 0.0) x = 0.0;  // -0 prints as 0, so identical states give identical bytes
  b->val[b->nval++] = x;
  w->col++;
}

void csv_copy_row(csv_writer* dst, csv_writer* src) {
  if (!dst->fp || !src->fp || dst->failed) return;
  if (dst->col || dst->own_rows || (dst->twin_of && dst->twin_of != src) || (src->twin && src->twin != dst) ||
      src->twin_of) {
    fail(dst, "a row copied into a table that has rows or values of its own");
    return;
  }
  dst->twin_of = src;
  dst->twin_cols = 0;  // its row is a copy
  src->twin = dst;
  src->twin_cols = src->col;
}

void csv_end_row(csv_writer* w) {
  if (!w->fp) return;
  if (w->in_header || w->header) {
    // the header row, on the caller's thread: no row has been kept yet
    if (w->header) {
      fprintf(w->fp, "%s\nversion=1\nnRows=%ld\nnColumns=%d\ninDegrees=no\nendheader\n%s", w->sto_name, w->sto_rows,
              w->ncol, w->header);
      free(w->header);
      w->header = NULL;
    }
    fputc('\n', w->fp);
    w->in_header = 0;
    w->col = 0;
    return;
  }
  w->col = 0;
  if (w->twin_of) {  // a twin's rows are written by the writer it copies
    if (w->twin_cols < 0) fail(w, "a twin's row was not copied");
    w->twin_cols = -1;
    return;
  }
  if (w->failed) return;
  if (w->slot < 0 && rows_start(w)) return;
  csv_block* b = w->block[w->slot];
  b->row[b->nrow++] = (csv_row_end){(unsigned)b->nval, w->twin_cols};
  w->twin_cols = -1;
  w->own_rows = 1;
  if (b->nval == b->cap || b->nrow == b->cap) {
    b->twin = w->twin;
    out_thread_submit(w->thread);
    set_slot(w, -1);  // the next row takes the next block
  }
}

void csv_writer_sync(csv_writer* w, int sync) { w->sync = sync; }

// every row kept written, and the thread joined: after it, the thread's fields are ours
static void rows_finish(csv_writer* w) {
  if (!w->thread) return;
  if (w->slot >= 0 && w->block[w->slot]->nrow > 0) submit_rows(w);
  out_thread_join(w->thread);
}

int csv_writer_close(csv_writer* w, diag* err) {
  if (w->twin_of) {  // the twin's rows are the other writer's to write
    rows_finish(w->twin_of);
    w->twin_of->twin = NULL;
    w->twin_of = NULL;
  }
  rows_finish(w);
  if (w->twin) {
    w->twin->twin_of = NULL;
    w->twin = NULL;
  }
  out_thread_free(w->thread);
  w->thread = NULL;
  w->fill = NULL;  // csv_value on a closed writer does nothing
  w->slot = -1;
  for (int k = 0; k < CSV_NSLOT; k++) {
    block_free(w->block[k]);
    w->block[k] = NULL;
  }
  free(w->header);
  w->header = NULL;
  free(w->text);
  free(w->twin_text);
  w->text = w->twin_text = NULL;
  w->text_cap = w->twin_cap = 0;
  const char* failed = w->failed ? w->failed : w->thread_failed ? "out of memory" : NULL;
  int bad = failed || w->write_errno || (w->fp && ferror(w->fp));
  if (bad)
    diag_set(err, w->path ? w->path : "", 0, "write failed: %s",
             failed ? failed : w->write_errno ? strerror(w->write_errno) : out_stream_error(w->fp));
  w->fp = NULL;
  free(w->path);
  w->path = NULL;
  return bad ? -1 : 0;
}
