// fuzz_common.h - shared helpers of the loader fuzz targets: the loaders take paths, so each
// input is written to a file in a per-process scratch folder (on tmpfs when there is one)
// that is removed at exit.
#ifndef SINEW_FUZZ_COMMON_H_
#define SINEW_FUZZ_COMMON_H_

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static char fuzz_dir[256];
static char fuzz_made[8][512];  // files and folders made, removed at exit (in reverse)
static int fuzz_nmade;

static void fuzz_cleanup(void) {
  for (int k = fuzz_nmade - 1; k >= 0; k--) remove(fuzz_made[k]);
  if (fuzz_dir[0]) rmdir(fuzz_dir);
}

// the scratch folder, made on first use
static const char* fuzz_scratch(void) {
  if (fuzz_dir[0]) return fuzz_dir;
  // run.sh names a folder it removes afterwards (a crash skips atexit)
  const char* base = getenv("SINEW_FUZZ_TMP");
  if (!base || !*base) base = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : getenv("TMPDIR");
  if (!base || !*base) base = "/tmp";
  snprintf(fuzz_dir, sizeof fuzz_dir, "%s/sinew-fuzz-XXXXXX", base);
  if (!mkdtemp(fuzz_dir)) {
    perror("mkdtemp");
    abort();
  }
  atexit(fuzz_cleanup);
  return fuzz_dir;
}

// scratch/rel, remembered for removal (rel may name a subfolder, made here: "a/b.xml")
static const char* fuzz_path(const char* rel, char* out, size_t size) {
  snprintf(out, size, "%s/%s", fuzz_scratch(), rel);
  int known = 0;
  for (int k = 0; k < fuzz_nmade; k++) known |= !strcmp(fuzz_made[k], out);
  if (!known) {
    const char* slash = strchr(rel, '/');
    if (slash) {
      char dir[512];
      snprintf(dir, sizeof dir, "%s/%.*s", fuzz_scratch(), (int)(slash - rel), rel);
      if (mkdir(dir, 0700) == 0 && fuzz_nmade < 8) snprintf(fuzz_made[fuzz_nmade++], 512, "%s", dir);
    }
    if (fuzz_nmade < 8) snprintf(fuzz_made[fuzz_nmade++], 512, "%s", out);
  }
  return out;
}

// write bytes to scratch/rel; return its path (static storage per call site via out)
static const char* fuzz_write(const char* rel, const void* data, size_t size, char* out, size_t outsize) {
  fuzz_path(rel, out, outsize);
  FILE* fp = fopen(out, "wb");
  if (!fp || (size && fwrite(data, 1, size, fp) != size) || fclose(fp)) {
    perror(out);
    abort();
  }
  return out;
}

// copy a file (a shipped model file) into scratch/rel
static void fuzz_copy(const char* from, const char* rel) {
  FILE* fp = fopen(from, "rb");
  if (!fp) {
    perror(from);
    abort();
  }
  char buf[1 << 16];
  size_t n = fread(buf, 1, sizeof buf, fp);
  fclose(fp);
  char out[512];
  fuzz_write(rel, buf, n, out, sizeof out);
}

#endif  // SINEW_FUZZ_COMMON_H_
