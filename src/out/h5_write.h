// h5_write.h - a run's tables as one HDF5 file (DIR/run.h5), staged with the run's other
// outputs: one group per table, one float64 dataset per column (the column's unit as its
// "unit" attribute), and the run's inputs as attributes of the file.
#ifndef SINEW_H5_WRITE_H_
#define SINEW_H5_WRITE_H_

#include "diag.h"

struct out_stage;
typedef struct h5_out h5_out;

// Stage path in st and create the HDF5 file there; gzip 0 (none) or 1..9 (deflate after a
// byte shuffle); nrows the rows expected, if known (> 0: a short run's chunks are no longer
// than it). NULL with err.
h5_out* h5_out_open(struct out_stage* st, const char* path, int gzip, long nrows, diag* err);
// Write the blocks of rows on the caller's thread (sync nonzero) or on the file's writer thread
// (the default). Before the first group or attribute.
void h5_out_sync(h5_out* h, int sync);
// A group of ncol columns (names and units, the first being time "t"); its index, or -1 (out
// of memory). The group and its datasets are made on the file's writer thread, in the order of
// the calls: a failure to make them is the close's to report.
int h5_out_group(h5_out* h, const char* name, int ncol, const char* const* names, const char* const* units,
                 diag* err);
// One row of group g: ncol values, buffered; a full block of rows is written (a chunk of each
// column) on the file's writer thread while the next fills, the blocks of every group in the
// order they filled up, so that the file's bytes never depend on the thread.
void h5_out_row(h5_out* h, int g, const double* row);
// The same without the copy: the place of group g's next row in its block, for the caller to
// write its ncol values in (NULL for no such group), and that row handed over once written.
double* h5_out_row_begin(h5_out* h, int g);
void h5_out_row_done(h5_out* h, int g);
// A text or number attribute of the file (the run's inputs), written on the writer thread
// after the groups and blocks handed over before it.
void h5_out_attr(h5_out* h, const char* key, const char* value);
void h5_out_attr_num(h5_out* h, const char* key, double value);
// Write what is buffered and close the file. 0, or -1 with err (the stage must be aborted).
int h5_out_close(h5_out* h, diag* err);
// Close without caring (an aborted run); safe on NULL.
void h5_out_free(h5_out* h);

#endif  // SINEW_H5_WRITE_H_
