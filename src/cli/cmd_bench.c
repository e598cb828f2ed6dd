// cmd_bench.c - sinew bench: a launcher of sinew-bench (src/bench/), the benchmark program
// built and installed beside this executable, with the same arguments; its lines
// "name value unit" and its exit status are the command's. The benchmarks live in their own
// program because they time internal layers that the public API does not show.
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"

int cmd_bench(int argc, char** argv) {
  // beside this executable, whichever folder it runs from (the build tree's, an install's bin)
  char self[4096], bench[4096 + 16];
  ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  if (n <= 0) {
    fprintf(stderr, "sinew bench: cannot find this executable's folder (/proc/self/exe: %s)\n", strerror(errno));
    return EXIT_RUN_FAILED;
  }
  self[n] = '\0';
  char* slash = strrchr(self, '/');
  *(slash ? slash : self) = '\0';
  snprintf(bench, sizeof bench, "%s/sinew-bench", self);
  char** args = calloc((size_t)argc + 1, sizeof *args);
  if (!args) {
    fputs("sinew bench: out of memory\n", stderr);
    return EXIT_RUN_FAILED;
  }
  args[0] = bench;
  for (int k = 1; k < argc; k++) args[k] = argv[k];
  fflush(NULL);
  execv(bench, args);  // returns only if it could not start
  fprintf(stderr, "sinew bench: cannot run %s: %s (sinew-bench is built and installed beside sinew)\n", bench,
          strerror(errno));
  free(args);
  return EXIT_RUN_FAILED;
}
