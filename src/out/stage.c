// stage.c - all-or-nothing outputs: exclusive temporaries beside their targets, renamed
// together at the end.
#include "stage.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

typedef enum { STAGE_TEMP, STAGE_DIRECT, STAGE_STDOUT, STAGE_EXTERNAL, STAGE_DIR } stage_kind;

typedef struct {
  stage_kind kind;
  char* path;                   // the target
  char* tmp;                    // the temporary (NULL for direct and stdout)
  FILE* fp;                     // open stream (file kinds), NULL once closed
  int moved;                    // 1 once in place
} stage_entry;

struct out_stage {
  stage_entry* e;
  int n, cap;
  unsigned serial;              // makes temporary names unique within the process
};

char* path_join(const char* dir, const char* name) {
  size_t a = strlen(dir), b = strlen(name);
  char* p = malloc(a + b + 2);
  if (!p) return NULL;
  memcpy(p, dir, a);
  p[a] = '/';
  memcpy(p + a + 1, name, b + 1);
  return p;
}

int make_dirs(const char* dir) {
  char* p = strdup(dir);
  if (!p) return -1;
  int rc = 0;
  for (char* c = p + 1; *c && rc == 0; c++) {
    if (*c != '/') continue;
    *c = '\0';
    if (mkdir(p, 0777) != 0 && errno != EEXIST) rc = -1;
    *c = '/';
  }
  if (rc == 0 && mkdir(p, 0777) != 0 && errno != EEXIST) rc = -1;
  struct stat sb;
  if (rc == 0 && (stat(p, &sb) != 0 || !S_ISDIR(sb.st_mode))) {
    if (errno == 0 || rc == 0) errno = ENOTDIR;
    rc = -1;
  }
  int e = errno;
  free(p);
  errno = e;
  return rc;
}

out_stage* out_stage_new(void) { return calloc(1, sizeof(out_stage)); }

static stage_entry* add(out_stage* st, stage_kind kind, const char* path, diag* err) {
  if (st->n == st->cap) {
    int cap = st->cap ? 2 * st->cap : 8;
    stage_entry* e = realloc(st->e, sizeof *e * (size_t)cap);
    if (!e) {
      diag_set(err, path, 0, "out of memory");
      return NULL;
    }
    st->e = e;
    st->cap = cap;
  }
  stage_entry* e = &st->e[st->n];
  memset(e, 0, sizeof *e);
  e->kind = kind;
  e->path = strdup(path);
  if (!e->path) {
    diag_set(err, path, 0, "out of memory");
    return NULL;
  }
  st->n++;
  return e;
}

// "<path>.<pid>-<serial>.tmp": beside the target, so that the final rename stays in one
// file system
static char* temp_name(out_stage* st, const char* path) {
  size_t n = strlen(path) + 48;
  char* t = malloc(n);
  if (t) snprintf(t, n, "%s.%ld-%u.tmp", path, (long)getpid(), st->serial++);
  return t;
}

// the temporary file, created exclusively: O_EXCL fails on any existing name, a symbolic
// link included, so nothing an attacker planted is followed or truncated
static int create_temp(out_stage* st, stage_entry* e, diag* err) {
  for (int attempt = 0; attempt < 100; attempt++) {
    free(e->tmp);
    e->tmp = temp_name(st, e->path);
    if (!e->tmp) return diag_set(err, e->path, 0, "out of memory");
    int fd = open(e->tmp, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd >= 0) return fd;
    if (errno != EEXIST) {
      int er = errno;
      free(e->tmp);
      e->tmp = NULL;
      return diag_set(err, e->path, 0, "cannot write: %s", strerror(er));
    }
  }
  free(e->tmp);
  e->tmp = NULL;
  return diag_set(err, e->path, 0, "cannot create a temporary file beside it");
}

FILE* out_stage_file(out_stage* st, const char* path, diag* err) {
  int to_stdout = !path || !strcmp(path, "-");
  struct stat sb;
  int exists = !to_stdout && stat(path, &sb) == 0;
  if (exists && S_ISDIR(sb.st_mode)) {
    diag_set(err, path, 0, "is a folder, not a file");
    return NULL;
  }
  stage_kind kind = to_stdout ? STAGE_STDOUT : exists && !S_ISREG(sb.st_mode) ? STAGE_DIRECT : STAGE_TEMP;
  stage_entry* e = add(st, kind, to_stdout ? "<stdout>" : path, err);
  if (!e) return NULL;
  if (kind == STAGE_STDOUT) {
    // stdout gets the bytes only once the run is complete, like a renamed file
    e->fp = tmpfile();
    if (!e->fp) diag_set(err, "<stdout>", 0, "cannot create a temporary file: %s", strerror(errno));
    return e->fp;
  }
  if (kind == STAGE_DIRECT) {
    // a FIFO or a device: written in place (renaming over it would replace, say, /dev/null)
    int fd = open(path, O_WRONLY | O_NOCTTY | O_CLOEXEC);
    if (fd < 0 || !(e->fp = fdopen(fd, "w"))) {
      diag_set(err, path, 0, "cannot write: %s", strerror(errno));
      if (fd >= 0) close(fd);
    }
    return e->fp;
  }
  int fd = create_temp(st, e, err);
  if (fd < 0) return NULL;
  e->fp = fdopen(fd, "w");
  if (!e->fp) {
    diag_set(err, path, 0, "cannot write: %s", strerror(errno));
    close(fd);
  }
  return e->fp;
}

const char* out_stage_external(out_stage* st, const char* path, diag* err) {
  struct stat sb;
  if (stat(path, &sb) == 0 && !S_ISREG(sb.st_mode)) {
    diag_set(err, path, 0, "exists and is not a regular file: refusing to replace it");
    return NULL;
  }
  stage_entry* e = add(st, STAGE_EXTERNAL, path, err);
  if (!e) return NULL;
  int fd = create_temp(st, e, err);
  if (fd < 0) return NULL;
  close(fd);
  return e->tmp;
}

const char* out_stage_dir(out_stage* st, const char* path, diag* err) {
  struct stat sb;
  if (lstat(path, &sb) == 0 && !S_ISDIR(sb.st_mode)) {
    diag_set(err, path, 0, "exists and is not a folder: refusing to replace it");
    return NULL;
  }
  stage_entry* e = add(st, STAGE_DIR, path, err);
  if (!e) return NULL;
  for (int attempt = 0; attempt < 100; attempt++) {
    free(e->tmp);
    e->tmp = temp_name(st, path);
    if (!e->tmp) {
      diag_set(err, path, 0, "out of memory");
      return NULL;
    }
    if (mkdir(e->tmp, 0777) == 0) return e->tmp;
    if (errno != EEXIST) break;
  }
  diag_set(err, path, 0, "cannot create a folder: %s", strerror(errno));
  free(e->tmp);
  e->tmp = NULL;
  return NULL;
}

// a folder this stage made or replaced: its files, then itself (no recursion: frame folders
// are flat, and anything else in an old one is left with it)
static void remove_flat_dir(const char* dir) {
  DIR* d = opendir(dir);
  if (d) {
    struct dirent* de;
    while ((de = readdir(d))) {
      if (!strcmp(de->d_name, ".") || !strcmp(de->d_name, "..")) continue;
      char* p = path_join(dir, de->d_name);
      if (p) unlink(p);
      free(p);
    }
    closedir(d);
  }
  rmdir(dir);
}

void out_stage_abort(out_stage* st) {
  if (!st) return;
  for (int k = 0; k < st->n; k++) {
    stage_entry* e = &st->e[k];
    if (e->fp) fclose(e->fp);
    e->fp = NULL;
    if (e->tmp && !e->moved) {
      if (e->kind == STAGE_DIR) remove_flat_dir(e->tmp);
      else unlink(e->tmp);
    }
    free(e->tmp);
    e->tmp = NULL;
  }
}

const char* out_stream_error(FILE* fp) {
  errno = 0;
  if (fp && fflush(fp) != 0 && errno) return strerror(errno);
  return "I/O error";
}

static int copy_to_stdout(FILE* fp) {
  char buf[1 << 16];
  size_t n;
  int bad = fflush(fp) != 0 || fseek(fp, 0, SEEK_SET) != 0;
  while (!bad && (n = fread(buf, 1, sizeof buf, fp)) > 0) bad = fwrite(buf, 1, n, stdout) != n;
  return bad || ferror(fp) || fflush(stdout) != 0 ? -1 : 0;
}

int out_stage_commit(out_stage* st, diag* err) {
  // 1. every stream complete: a full disk shows here, before anything moves
  for (int k = 0; k < st->n; k++) {
    stage_entry* e = &st->e[k];
    if (!e->fp || e->kind == STAGE_STDOUT) continue;
    errno = 0;  // a stale errno is no reason
    int bad = fflush(e->fp) != 0 || ferror(e->fp);
    int er = errno;
    bad |= fclose(e->fp) != 0;
    if (bad && er == 0) er = errno;
    e->fp = NULL;
    if (bad) {
      diag_set(err, e->path, 0, "write failed: %s", er ? strerror(er) : "I/O error");
      out_stage_abort(st);
      return -1;
    }
  }
  // 2. into place
  for (int k = 0; k < st->n; k++) {
    stage_entry* e = &st->e[k];
    if (!e->tmp) continue;
    char* old = NULL;
    struct stat sb;
    if (e->kind == STAGE_DIR && lstat(e->path, &sb) == 0) {
      // a folder cannot be renamed over a full one: move the old aside, then remove it
      old = temp_name(st, e->path);
      if (!old || rename(e->path, old) != 0) {
        diag_set(err, e->path, 0, "cannot replace the folder: %s", strerror(errno));
        free(old);
        out_stage_abort(st);
        return -1;
      }
    }
    if (rename(e->tmp, e->path) != 0) {
      diag_set(err, e->path, 0, "cannot move into place: %s", strerror(errno));
      if (old) rename(old, e->path);
      free(old);
      out_stage_abort(st);
      return -1;
    }
    e->moved = 1;
    if (old) remove_flat_dir(old);
    free(old);
  }
  // 3. standard output last: once there, bytes cannot be taken back
  for (int k = 0; k < st->n; k++) {
    stage_entry* e = &st->e[k];
    if (e->kind != STAGE_STDOUT || !e->fp) continue;
    int bad = copy_to_stdout(e->fp);
    fclose(e->fp);
    e->fp = NULL;
    if (bad) {
      diag_set(err, "<stdout>", 0, "write failed: %s", strerror(errno));
      out_stage_abort(st);
      return -1;
    }
  }
  return 0;
}

void out_stage_free(out_stage* st) {
  if (!st) return;
  out_stage_abort(st);
  for (int k = 0; k < st->n; k++) free(st->e[k].path);
  free(st->e);
  free(st);
}
