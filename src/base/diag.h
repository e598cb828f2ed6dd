// diag.h - the error record for bad input: file, line and one sentence.
#ifndef SINEW_DIAG_H_
#define SINEW_DIAG_H_

// the longest path sinew keeps (NUL included): Linux's PATH_MAX, beyond which no file can
// be opened by name anyway
#ifndef SINEW_PATH_MAX
#define SINEW_PATH_MAX 4096
#endif

typedef struct diag {
  char file[SINEW_PATH_MAX];    // where the problem is; "" if not in a file
  int  line;                    // 1-based; 0 if not tied to a line
  char msg[512];                // one sentence, no trailing newline
} diag;

// Fill err (if not NULL) and return -1, so callers can write `return diag_set(...)`.
int diag_set(diag* err, const char* file, int line, const char* fmt, ...)
    __attribute__((format(printf, 4, 5)));

// Print as "file:line: msg" (GCC style) to stderr, with the program name in front.
void diag_print(const diag* err);

// x with the fewest significant digits (6 to 17) that read back as x, into buf (at least
// DIAG_NUM_SIZE bytes), for messages that judge a value against a bound: %g would print
// 1.0000001 as 1, "1 is outside [0, 1]". Returns buf.
#define DIAG_NUM_SIZE 32
const char* diag_num(double x, char* buf);

#endif  // SINEW_DIAG_H_
