// stage.h - outputs that appear all together, complete, or not at all.
//
// A run stages every output it will write: each file goes to a temporary file created
// exclusively beside its target (never through a link an attacker left there), each folder
// to a temporary folder. Only when everything has been written and closed without error
// does out_stage_commit move them into place, one rename each; out_stage_abort (or a failed
// commit) removes every temporary, leaving earlier files of the same names untouched.
// A target that exists and is not a regular file or folder (a FIFO, a character device such
// as /dev/null) is written straight into, never replaced. "-" stages standard output: the
// bytes reach it only at commit.
#ifndef SINEW_STAGE_H_
#define SINEW_STAGE_H_

#include <stdio.h>

#include "diag.h"

typedef struct out_stage out_stage;

out_stage* out_stage_new(void);
// Abort whatever was not committed, and free.
void out_stage_free(out_stage* st);

// Stage the file path; write through the returned stream, which the stage owns (do not
// close it). NULL with err naming the file.
FILE* out_stage_file(out_stage* st, const char* path, diag* err);
// Stage the file path for another program to write (ffmpeg): the temporary file exists,
// empty, and is named by the returned string (owned by the stage); NULL with err.
const char* out_stage_external(out_stage* st, const char* path, diag* err);
// Stage the folder path: returns the temporary folder to fill (owned by the stage).
const char* out_stage_dir(out_stage* st, const char* path, diag* err);

// Close every staged stream, checking every write, then move everything into place.
// 0, or -1 with err (nothing moved then, and every temporary removed).
int out_stage_commit(out_stage* st, diag* err);
// Remove every temporary that was not committed. Safe to call more than once.
void out_stage_abort(out_stage* st);

// Why writes to fp failed, once ferror(fp) is set: the stream is flushed again to learn the
// reason (the errno of the failed write is long gone); "I/O error" if it says nothing.
const char* out_stream_error(FILE* fp);

// dir + "/" + name in a new string (free it), NULL when out of memory.
char* path_join(const char* dir, const char* name);
// Create dir and its missing parents. 0, or -1 with errno set (and the folders it made
// removed again).
int make_dirs(const char* dir);
// The same for the outputs of st: the folders made are removed again (deepest first, each
// only if empty) when st is aborted or freed uncommitted, kept once it commits.
int out_stage_make_dirs(out_stage* st, const char* dir);

#endif  // SINEW_STAGE_H_
