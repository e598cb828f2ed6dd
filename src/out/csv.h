// csv.h - numeric CSV tables in (drives, excitations) and out (results, written atomically).
#ifndef SINEW_CSV_H_
#define SINEW_CSV_H_

#include <stdio.h>

#include "diag.h"

#define CSV_NAME_MAX 96

typedef struct csv_table {
  int ncol, nrow;
  char (*name)[CSV_NAME_MAX];   // column names                                   (ncol)
  double* value;                // row-major values                              (nrow x ncol)
  int* line;                    // file line of each row, for messages           (nrow)
  char file[SINEW_PATH_MAX];
} csv_table;

// Read a CSV file with a header row and numeric fields. Blank lines and lines starting
// with '#' are skipped. Return 0, or -1 with err naming the file, line and column. Only a
// regular file is read (a FIFO or a device is refused), of at most 512 MB, lines of at most
// 4 MiB characters, 5e7 values: past a limit the read stops there, having buffered no more.
int csv_load(const char* path, csv_table* t, diag* err);
// The same, asking poll (if not NULL) between blocks of the file whether to stop: then
// CSV_STOPPED (err says so) and nothing loaded. A signal's flag, so that a long read ends.
typedef struct csv_poll {
  int (*stop)(void* user);      // nonzero: stop
  void* user;
} csv_poll;
#define CSV_STOPPED 1
int csv_load_poll(const char* path, csv_table* t, const csv_poll* poll, diag* err);
void csv_free(csv_table* t);

// Index of the column called name, or -1.
int csv_col(const csv_table* t, const char* name);
static inline double csv_at(const csv_table* t, int row, int col) { return t->value[(size_t)row * t->ncol + col]; }

// Column c at time tt, linear between rows (times in column ct, increasing), held at the
// end rows outside them; *slope gets the segment's rate (0 outside). *row is a cursor that
// makes sweeps cheap; any tt works (the cursor walks back when tt goes back).
double csv_interp(const csv_table* t, int ct, int c, double tt, int* row, double* slope);

// Fail unless column col (a time [s]) increases by at least CSV_MIN_SPACING from row to row.
#define CSV_MIN_SPACING 1e-9
int csv_check_increasing(const csv_table* t, int col, diag* err);
// Fail unless every value of column col is in [lo, hi].
int csv_check_range(const csv_table* t, int col, double lo, double hi, diag* err);

// A result table written through a stage (stage.h), so that it appears complete or not at
// all: CSV, or an OpenSim storage file (.sto). Values are written with the fewest digits that
// read back to the same double (at most 17), so nothing is lost in a round trip.
//
// The header row is written at once; the rows after it are kept as doubles, in blocks of
// CSV_ROW_BLOCK values, and each full block is formatted and written on the writer's own thread
// (writer_thread.h) while the caller goes on: a run's writing overlaps its steps. A writer
// to anything but a regular file (a FIFO, a device) formats on the caller's thread, so that
// a blocked write is the caller's to interrupt. Either way the same function formats the same
// blocks in the same order: the bytes never depend on the thread.
#define CSV_ROW_BLOCK 8192
#define CSV_NSLOT 4
struct out_stage;
struct out_thread;
struct csv_writer;
// a block: the values of whole rows, and where each row ends; a row in progress is always
// whole in the block being filled (carried to the next one when it fills up)
typedef struct {
  unsigned end;                 // the index after the row's last value
  int twin;                     // its first values copied to the twin, or -1
} csv_row_end;
typedef struct csv_block {
  int nval, nrow, cap;          // values and rows kept, and room for cap of each
  struct csv_writer* twin;      // the twin when the block was handed over (the thread's copy)
  double* val;                  //                                              (cap)
  csv_row_end* row;             //                                              (cap)
} csv_block;
typedef struct csv_writer {
  FILE* fp;                     // owned by the stage
  char* path;                   // for messages
  int ncol, col;
  const char* failed;           // why a row could not be kept (out of memory, a misuse), or NULL
  char sep;                     // ',' for CSV, '\t' for OpenSim .sto
  long sto_rows;                // .sto: the nRows of the header; -1 for CSV
  char* header;                 // .sto: the column names, held until the header row ends
  size_t header_len, header_cap;
  char sto_name[64];
  int in_header, sync;          // the header row is being named; format on the caller's thread
  // the rows, as values in blocks (the caller's side)
  struct out_thread* thread;
  csv_block* block[CSV_NSLOT];
  int slot;                     // the block being filled, or -1 before the first row
  csv_block* fill;              // that block while csv_value may add to it at once, else NULL
  int twin_cols;                // values of the row so far copied to the twin (-1: none); on a
                                // twin, 0 once its row is a copy
  struct csv_writer* twin;      // the writer that gets copies of these rows (csv_copy_row)
  struct csv_writer* twin_of;   // the writer whose rows these are copies of
  int own_rows;                 // rows of its own written (a twin takes none)
  // the thread's side, read by the caller only after a join
  char* text;                   // a block's rows as text
  char* twin_text;              // and with the twin's separator
  size_t text_cap, twin_cap;
  int write_errno;              // why the first failed write failed (0: none seen)
  int thread_failed;            // the thread ran out of memory
} csv_writer;

// Stage path ("-" for stdout) in st and write a CSV table to it. 0, or -1 with err.
int csv_writer_open(csv_writer* w, struct out_stage* st, const char* path, diag* err);
// An OpenSim storage file (.sto): a header naming `name` and nrows, then tab-separated rows,
// the first column being time.
int csv_writer_open_sto(csv_writer* w, struct out_stage* st, const char* path, const char* name, long nrows,
                        diag* err);
// Format on the caller's thread (sync nonzero) or on the writer's own (the default for a
// regular file). Before the first row.
void csv_writer_sync(csv_writer* w, int sync);
void csv_header(csv_writer* w, const char* name);   // one column name at a time
void csv_value_slow(csv_writer* w, double x);
static inline void csv_value(csv_writer* w, double x) {  // one value at a time
  // inline: a run's rows are hundreds of values each, and most only go into the block
  csv_block* b = w->fill;
  if (b && b->nval < b->cap) {
    b->val[b->nval++] = x == 0.0 ? 0.0 : x;  // -0 prints as 0: identical states, identical bytes
    w->col++;
  } else {
    csv_value_slow(w, x);
  }
}
// dst's row is src's row so far, with dst's separator, each value formatted once (by src's
// writer, which writes both files): the .sto twin of a CSV row. dst takes no values or rows
// of its own once it is a twin (that is a misuse, which its close reports), and every row of
// dst is one of src's; call it for each row, then end both rows.
void csv_copy_row(csv_writer* dst, csv_writer* src);
void csv_end_row(csv_writer* w);
// Write what is kept, wait for the writer's thread, and release the writer (the stage closes
// the file at commit). 0, or -1 with err naming the file if a write failed (the stage then
// must be aborted). Safe on a closed writer.
int csv_writer_close(csv_writer* w, diag* err);

// Print x into buf (at least 32 bytes) with the fewest significant digits (15 to 17) that
// read back to the same double.
int csv_format_double(char* buf, size_t size, double x);

#endif  // SINEW_CSV_H_
