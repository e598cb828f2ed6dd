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
struct out_stage;
typedef struct csv_writer {
  FILE* fp;                     // owned by the stage
  char* path;                   // for messages
  int ncol, col;
  int failed;                   // an allocation failed while writing
  int write_errno;              // why the first failed write failed (0: none seen)
  char sep;                     // ',' for CSV, '\t' for OpenSim .sto
  long sto_rows;                // .sto: the nRows of the header; -1 for CSV
  char* header;                 // .sto: the column names, held until the header row ends
  size_t header_len, header_cap;
  char sto_name[64];
  char* row;                    // the row being formatted, written whole at its end
  size_t row_len, row_cap;
} csv_writer;

// Stage path ("-" for stdout) in st and write a CSV table to it. 0, or -1 with err.
int csv_writer_open(csv_writer* w, struct out_stage* st, const char* path, diag* err);
// An OpenSim storage file (.sto): a header naming `name` and nrows, then tab-separated rows,
// the first column being time.
int csv_writer_open_sto(csv_writer* w, struct out_stage* st, const char* path, const char* name, long nrows,
                        diag* err);
void csv_header(csv_writer* w, const char* name);   // one column name at a time
void csv_value(csv_writer* w, double x);            // one value at a time
// Append src's row so far (its values' text, formatted once) to dst's, with dst's separator:
// the .sto twin of a CSV row without formatting its values again.
void csv_copy_row(csv_writer* dst, const csv_writer* src);
void csv_end_row(csv_writer* w);
// Release the writer (the stage closes the file at commit). 0, or -1 with err naming the
// file if a write failed (the stage then must be aborted). Safe on a closed writer.
int csv_writer_close(csv_writer* w, diag* err);

// Print x into buf (at least 32 bytes) with the fewest significant digits (15 to 17) that
// read back to the same double.
int csv_format_double(char* buf, size_t size, double x);

#endif  // SINEW_CSV_H_
