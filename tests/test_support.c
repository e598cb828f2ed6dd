// test_support.c - shared helpers for sinew's cmocka tests that need no internal layer (the
// ones over the muscle file loader and tables are test_support_core.c), so that tests of the
// public API link libsinew-sim.so alone.
#include "test_support.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

int file_exists(const char* path) { return access(path, F_OK) == 0; }

char scratch_dir[64];

int scratch_dir_make(const char* tag) {
  snprintf(scratch_dir, sizeof scratch_dir, "/tmp/sinew-%s-%d", tag, (int)getpid());
  char cmd[160];
  snprintf(cmd, sizeof cmd, "rm -rf '%s' && mkdir -p '%s'", scratch_dir, scratch_dir);
  return system(cmd) == 0 ? 0 : -1;
}

int scratch_dir_remove(void) {
  char cmd[160];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", scratch_dir);
  return system(cmd) == 0 ? 0 : -1;
}

int run_sinew(const char* args) {
  char cmd[4096];
  snprintf(cmd, sizeof cmd, "cd '%s' && '%s' %s 2>'%s/stderr' >'%s/stdout'", SINEW_ROOT, SINEW_BIN, args, scratch_dir,
           scratch_dir);
  int rc = system(cmd);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

char* slurp(const char* path, size_t* n) {
  FILE* fp = fopen(path, "rb");
  if (!fp) return NULL;
  fseek(fp, 0, SEEK_END);
  long len = ftell(fp);
  rewind(fp);
  char* s = malloc((size_t)len + 1);
  size_t got = s ? fread(s, 1, (size_t)len, fp) : 0;
  if (s) s[got] = '\0';
  fclose(fp);
  if (n) *n = got;
  return s;
}

void assert_stderr_has(const char* sub) {
  char path[128];
  snprintf(path, sizeof path, "%s/stderr", scratch_dir);
  char* s = slurp(path, NULL);
  assert_non_null(s);
  if (!strstr(s, sub)) fail_msg("stderr '%s' lacks '%s'", s, sub);
  free(s);
}

void write_text(const char* path, const char* text) {
  FILE* fp = fopen(path, "w");
  assert_non_null(fp);
  fputs(text, fp);
  fclose(fp);
}
