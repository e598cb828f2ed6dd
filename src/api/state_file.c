// state_file.c - a data's state in a file: sinew_get_state's bytes behind a magic line and
// their length, staged (the file appears complete or not at all), and read back with bounds
// (a regular file, exactly the header plus the state's size). The state names its model by a
// hash of the model's parameters, so a file restores into a data of the same limb file and
// overrides in any process of the same build.
#include <errno.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "api_internal.h"
#include "stage.h"

static diag* D(sinew_error* e) { return (diag*)e; }

static const char magic[16] = "sinew-state-v1\n";  // 15 characters and a NUL

int sinew_state_save(sinew_data* d, const char* path, sinew_error* err) {
  if (!d || !path) return diag_set(D(err), "", 0, "state_save: no %s given (NULL)", d ? "path" : "data");
  size_t n = sinew_state_size(d);
  unsigned char* buf = malloc(n ? n : 1);
  if (!buf) return diag_set(D(err), path, 0, "out of memory");
  int rc = -1;
  out_stage* st = NULL;
  if (sinew_get_state(d, buf, n, err)) goto done;
  st = out_stage_new();
  FILE* f = st ? out_stage_file(st, path, D(err)) : NULL;
  if (!f) {
    if (!st) diag_set(D(err), path, 0, "out of memory");
    goto done;
  }
  uint64_t len = n;
  fwrite(magic, 1, sizeof magic, f);
  fwrite(&len, sizeof len, 1, f);
  fwrite(buf, 1, n, f);
  rc = out_stage_commit(st, D(err));
done:
  out_stage_free(st);
  free(buf);
  return rc;
}

int sinew_state_load(sinew_data* d, const char* path, sinew_error* err) {
  if (!d || !path) return diag_set(D(err), "", 0, "state_load: no %s given (NULL)", d ? "path" : "data");
  size_t n = sinew_state_size(d);
  FILE* f = fopen(path, "rb");
  if (!f) return diag_set(D(err), path, 0, "cannot open the state file: %s", strerror(errno));
  struct stat sb;
  unsigned char* buf = NULL;
  int rc = -1;
  char head[sizeof magic];
  uint64_t len = 0;
  if (fstat(fileno(f), &sb) || !S_ISREG(sb.st_mode)) {
    diag_set(D(err), path, 0, "not a regular file");
    goto done;
  }
  if ((uint64_t)sb.st_size != sizeof magic + sizeof len + n) {
    diag_set(D(err), path, 0, "a state of %lld bytes, where this data's state file has %zu: another model or build",
             (long long)sb.st_size, sizeof magic + sizeof len + n);
    goto done;
  }
  if (fread(head, 1, sizeof head, f) != sizeof head || memcmp(head, magic, sizeof magic) ||
      fread(&len, sizeof len, 1, f) != 1 || len != n) {
    diag_set(D(err), path, 0, "not a sinew state file (sinew_state_save writes them)");
    goto done;
  }
  buf = malloc(n ? n : 1);
  if (!buf) {
    diag_set(D(err), path, 0, "out of memory");
    goto done;
  }
  if (fread(buf, 1, n, f) != n) {
    diag_set(D(err), path, 0, "the state file is cut short");
    goto done;
  }
  rc = sinew_set_state(d, buf, n, err);
done:
  free(buf);
  fclose(f);
  return rc;
}
