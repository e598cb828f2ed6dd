// stage.c - all-or-nothing outputs: exclusive temporaries beside their targets, renamed
// together at the end.
#include "stage.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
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
  char* backup;                 // the target's earlier content during the commit, or NULL
  int aside;                    // 1: the backup is the target moved aside (else a hard link)
} stage_entry;

struct out_stage {
  stage_entry* e;
  int n, cap;
  unsigned serial;              // makes temporary names unique within the process
  char** made;                  // folders out_stage_make_dirs made, in the order made
  int nmade;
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

// dir and its missing parents; the folders this call made go to *made (*nmade of them, in
// the order made) when made is not NULL. On failure the folders it made are removed again.
static int mkdirs(const char* dir, char*** made, int* nmade) {
  if (!*dir) return errno = ENOENT, -1;
  char* p = strdup(dir);
  if (!p) return -1;
  char** list = NULL;
  int n = 0, rc = 0;
  for (char* c = p + 1;; c++) {
    if (*c != '/' && *c != '\0') continue;
    char end = *c;
    *c = '\0';
    if (mkdir(p, 0777) == 0) {
      char** l = realloc(list, sizeof *l * (size_t)(n + 1));
      if (l) list = l;
      if (!l || !(list[n] = strdup(p))) {
        rmdir(p);
        errno = ENOMEM;
        rc = -1;
      } else {
        n++;
      }
    } else if (errno != EEXIST) {
      rc = -1;
    }
    *c = end;
    if (rc || !end) break;
  }
  struct stat sb;
  if (rc == 0 && (stat(p, &sb) != 0 || !S_ISDIR(sb.st_mode))) {
    if (rc == 0) errno = ENOTDIR;
    rc = -1;
  }
  int e = errno;
  if (rc || !made)
    for (int k = n - 1; k >= 0; k--) {
      if (rc) rmdir(list[k]);  // only what this call made (rmdir removes only empty folders)
      free(list[k]);
    }
  if (rc || !made) {
    free(list);
    list = NULL;
    n = 0;
  }
  if (made) {
    *made = list;
    *nmade = n;
  }
  free(p);
  errno = e;
  return rc;
}

int make_dirs(const char* dir) { return mkdirs(dir, NULL, NULL); }

int out_stage_make_dirs(out_stage* st, const char* dir) {
  char** list;
  int n;
  if (mkdirs(dir, &list, &n) != 0) return -1;
  char** all = realloc(st->made, sizeof *all * (size_t)(st->nmade + n + 1));
  if (!all) {
    for (int k = n - 1; k >= 0; k--) rmdir(list[k]), free(list[k]);
    free(list);
    errno = ENOMEM;
    return -1;
  }
  st->made = all;
  for (int k = 0; k < n; k++) st->made[st->nmade++] = list[k];
  free(list);
  return 0;
}

// the folders made for the outputs: removed (deepest first, and only when empty) when the
// outputs are not committed, kept when they are
static void forget_dirs(out_stage* st, int remove) {
  for (int k = st->nmade - 1; k >= 0; k--) {
    if (remove) rmdir(st->made[k]);
    free(st->made[k]);
  }
  free(st->made);
  st->made = NULL;
  st->nmade = 0;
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
// file system; the target's name is cut short where the whole would pass NAME_MAX (a name
// of 244 to 255 bytes is a valid target, its temporary must be one too)
static char* temp_name(out_stage* st, const char* path) {
  char suffix[48];
  int ns = snprintf(suffix, sizeof suffix, ".%ld-%u.tmp", (long)getpid(), st->serial++);
  const char* slash = strrchr(path, '/');
  size_t dir = slash ? (size_t)(slash + 1 - path) : 0, base = strlen(path) - dir;
  if (base + (size_t)ns > NAME_MAX) base = NAME_MAX - (size_t)ns;
  size_t n = dir + base + (size_t)ns + 1;
  char* t = malloc(n);
  if (t) snprintf(t, n, "%.*s%s", (int)(dir + base), path, suffix);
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
  forget_dirs(st, 1);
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

// Undo the moves of entries [0, n): each target gets back what it held before (its backup),
// or goes when it did not exist. Every backup is consumed.
static void roll_back(out_stage* st, int n) {
  for (int k = n - 1; k >= 0; k--) {
    stage_entry* e = &st->e[k];
    if (!e->moved) continue;
    if (e->kind == STAGE_DIR) {
      // a folder cannot be renamed over a full one: the new one out of the way first
      char* gone = temp_name(st, e->path);
      if (gone && rename(e->path, gone) == 0) remove_flat_dir(gone);
      free(gone);
    }
    if (e->backup) {
      rename(e->backup, e->path);
    } else if (e->kind != STAGE_DIR) {
      unlink(e->path);
    }
    free(e->backup);
    e->backup = NULL;
    e->moved = 0;
  }
}

// Keep what the target holds now, so that a later failure can put it back: a hard link for
// a file (the rename over it stays atomic), else the target moved aside. 0, or -1 with errno.
static int keep_backup(out_stage* st, stage_entry* e) {
  struct stat sb;
  if (lstat(e->path, &sb) != 0) return errno == ENOENT ? 0 : -1;
  // a folder where a file goes, or a file where a folder goes: the rename refuses it
  if ((e->kind == STAGE_DIR) != !!S_ISDIR(sb.st_mode)) return 0;
  e->backup = temp_name(st, e->path);
  if (!e->backup) return errno = ENOMEM, -1;
  e->aside = 0;
  if (e->kind != STAGE_DIR && link(e->path, e->backup) == 0) return 0;
  e->aside = 1;
  if (rename(e->path, e->backup) == 0) return 0;
  int er = errno;
  free(e->backup);
  e->backup = NULL;
  errno = er;
  return -1;
}

static void drop_backups(out_stage* st) {
  for (int k = 0; k < st->n; k++) {
    stage_entry* e = &st->e[k];
    if (!e->backup) continue;
    if (e->kind == STAGE_DIR) remove_flat_dir(e->backup);
    else unlink(e->backup);
    free(e->backup);
    e->backup = NULL;
  }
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
  // 2. into place, each target's earlier content kept until every move has succeeded: a
  // move that fails (a folder where a file goes, a sticky folder's file of another user)
  // puts back every target already replaced, so the commit is all or nothing
  for (int k = 0; k < st->n; k++) {
    stage_entry* e = &st->e[k];
    if (!e->tmp) continue;
    if (keep_backup(st, e) != 0) {
      diag_set(err, e->path, 0, "cannot replace it: %s", strerror(errno));
      roll_back(st, k);
      out_stage_abort(st);
      return -1;
    }
    if (rename(e->tmp, e->path) != 0) {
      diag_set(err, e->path, 0, "cannot move into place: %s", strerror(errno));
      if (e->backup && e->aside) rename(e->backup, e->path);
      else if (e->backup) unlink(e->backup);
      free(e->backup);
      e->backup = NULL;
      roll_back(st, k);
      out_stage_abort(st);
      return -1;
    }
    e->moved = 1;
  }
  // 3. standard output last: once there, bytes cannot be taken back (the files still can)
  for (int k = 0; k < st->n; k++) {
    stage_entry* e = &st->e[k];
    if (e->kind != STAGE_STDOUT || !e->fp) continue;
    int bad = copy_to_stdout(e->fp);
    int er = errno;
    fclose(e->fp);
    e->fp = NULL;
    if (bad) {
      diag_set(err, "<stdout>", 0, "write failed: %s", strerror(er));
      roll_back(st, st->n);
      out_stage_abort(st);
      return -1;
    }
  }
  drop_backups(st);
  forget_dirs(st, 0);
  return 0;
}

void out_stage_free(out_stage* st) {
  if (!st) return;
  out_stage_abort(st);
  for (int k = 0; k < st->n; k++) free(st->e[k].path);
  free(st->e);
  free(st);
}
