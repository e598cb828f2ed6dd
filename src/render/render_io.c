// render_io.c - PNG files (libpng) and movies (ffmpeg, started without a shell).
#define _GNU_SOURCE  // pipe2: the pipe's ends close-on-exec from the start (other threads may spawn)
#include <errno.h>
#include <fcntl.h>
#include <png.h>
#include <signal.h>
#include <spawn.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "render.h"
#include "stage.h"
#include "writer_thread.h"

extern char** environ;

// libpng's output through stdio, keeping the errno of a failed write for the message
typedef struct {
  FILE* fp;
  int write_errno;
  char what[128];               // libpng's own message
} png_sink;

static void png_sink_write(png_structp png, png_bytep data, size_t n) {
  png_sink* s = png_get_io_ptr(png);
  if (fwrite(data, 1, n, s->fp) != n) {
    if (!s->write_errno) s->write_errno = errno ? errno : EIO;
    png_error(png, "write error");
  }
}

static void png_sink_flush(png_structp png) {
  png_sink* s = png_get_io_ptr(png);
  if (fflush(s->fp) != 0 && !s->write_errno) s->write_errno = errno ? errno : EIO;
}

// libpng would print its message to stderr itself: keep it for ours instead
static void png_sink_error(png_structp png, png_const_charp msg) {
  png_sink* s = png_get_error_ptr(png);
  snprintf(s->what, sizeof s->what, "%s", msg ? msg : "");
  png_longjmp(png, 1);
}

static void png_sink_warning(png_structp png, png_const_charp msg) {
  (void)png;
  (void)msg;
}

int render_write_png_fp(FILE* fp, const char* name, const uint8_t* rgba, int width, int height, diag* err) {
  png_sink sink = {.fp = fp};
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &sink, png_sink_error, png_sink_warning);
  png_infop info = png ? png_create_info_struct(png) : NULL;
  if (!png || !info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    if (sink.write_errno) return diag_set(err, name, 0, "write failed: %s", strerror(sink.write_errno));
    return diag_set(err, name, 0, "PNG encoding failed%s%s", sink.what[0] ? ": " : "", sink.what);
  }
  png_set_write_fn(png, &sink, png_sink_write, png_sink_flush);
  // the encoder, not the rasteriser, dominates a frame written to disk: zlib level 1 with
  // the SUB filter (flat shading compresses well along rows) keeps it fast
  png_set_compression_level(png, 1);
  png_set_filter(png, 0, PNG_FILTER_SUB);
  png_set_IHDR(png, info, (png_uint_32)width, (png_uint_32)height, 8, PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < height; y++) png_write_row(png, rgba + (size_t)y * width * 4);
  png_write_end(png, NULL);
  png_destroy_write_struct(&png, &info);
  if (!sink.write_errno && ferror(fp)) sink.write_errno = errno ? errno : EIO;
  return sink.write_errno ? diag_set(err, name, 0, "write failed: %s", strerror(sink.write_errno)) : 0;
}

int render_write_png(const char* path, const uint8_t* rgba, int width, int height, int (*stop)(void*), void* user,
                     diag* err) {
  out_stage* st = out_stage_new();
  if (!st) return diag_set(err, path, 0, "out of memory"), 1;
  FILE* fp = out_stage_file(st, path, err);
  int rc = !fp ? -1
           : render_write_png_fp(fp, path, rgba, width, height, err) ? 1
           : stop && stop(user) ? 2
           : out_stage_commit(st, err) ? 1
                                       : 0;
  out_stage_free(st);
  return rc;
}

// Frames go through a small ring to a writer thread that feeds ffmpeg's pipe (the outputs'
// out_thread, writer_thread.h), so that the caller renders frame k + 1 while frame k is
// still being handed over: a 1.2 MB frame does not fit a 64 kB pipe, and a direct write()
// would hold the renderer until ffmpeg had read all of it. Three slots: one being written,
// one filled, one spare. The thread runs with signals blocked, so a write to a pipe ffmpeg
// has closed fails with EPIPE (reported) instead of raising SIGPIPE. (Where no thread can be
// started, out_thread writes on the caller's thread, whose SIGPIPE disposition is the host's.)
#define MOVIE_QUEUE 3

struct render_movie {
  char* path;
  pid_t pid;
  int fd;                       // ffmpeg's standard input
  size_t frame_bytes;
  uint8_t* slots;               // MOVIE_QUEUE frames
  out_thread* writer;
  atomic_int write_errno;       // a write failed: the frames after it are dropped, the next
                                // frame (or the finish) reports it
};

// on the writer thread: one frame to ffmpeg
static void movie_write(void* ctx, int slot) {
  render_movie* mv = ctx;
  if (atomic_load(&mv->write_errno)) return;
  const uint8_t* frame = mv->slots + (size_t)slot * mv->frame_bytes;
  size_t done = 0;
  while (done < mv->frame_bytes) {
    ssize_t w = write(mv->fd, frame + done, mv->frame_bytes - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      atomic_store(&mv->write_errno, w < 0 ? errno : EPIPE);
      return;
    }
    done += (size_t)w;
  }
}

static void movie_free(render_movie* mv) {
  out_thread_free(mv->writer);
  free(mv->slots);
  free(mv->path);
  free(mv);
}

int render_have_ffmpeg(void) {
  const char* env = getenv("PATH");
  if (!env) return 0;
  char* paths = strdup(env);
  if (!paths) return 0;
  int found = 0;
  char* save = NULL;
  for (char* dir = strtok_r(paths, ":", &save); dir && !found; dir = strtok_r(NULL, ":", &save)) {
    char* p = path_join(dir, "ffmpeg");
    found = p && access(p, X_OK) == 0;
    free(p);
  }
  free(paths);
  return found;
}

render_movie* render_movie_open(const char* file_path, int width, int height, int fps, diag* err) {
  if (width % 2 || height % 2) {
    diag_set(err, file_path, 0, "H.264 with yuv420p needs even frame sizes, got %dx%d", width, height);
    return NULL;
  }
  render_movie* mv = calloc(1, sizeof *mv);
  size_t n = strlen(file_path) + 8;
  char* target = malloc(n);
  if (!mv || !target) {
    free(mv);
    free(target);
    diag_set(err, file_path, 0, "out of memory");
    return NULL;
  }
  // "file:" keeps ffmpeg from reading a protocol out of a name with a colon in it
  snprintf(target, n, "file:%s", file_path);
  mv->path = strdup(file_path);
  if (!mv->path) {
    free(mv);
    free(target);
    diag_set(err, file_path, 0, "out of memory");
    return NULL;
  }
  mv->frame_bytes = (size_t)width * (size_t)height * 4;
  char size[32], rate[16];
  snprintf(size, sizeof size, "%dx%d", width, height);
  snprintf(rate, sizeof rate, "%d", fps);
  // an argument vector, no shell: no character of a path can run anything. x264's settings,
  // measured on 2 cores (sinew bench render, 640x480; the renderer takes one core): preset
  // veryfast with x264's own thread count gave movie_fps 0.61-0.64 of render_raster_fps (its
  // threads compete with the renderer), superfast 0.67-0.68, ultrafast 0.78-0.79, and
  // ultrafast on one thread 0.93-0.98: the encoder keeps to the other core. Its files are
  // about three times larger at the same crf 20 (the quick start's 3.5 s: 0.37 MB, was
  // 0.13 MB) and look the same
  char* argv[] = {"ffmpeg", "-nostdin", "-hide_banner", "-loglevel", "error", "-y", "-f", "rawvideo", "-pix_fmt",
                  "rgba", "-video_size", size, "-framerate", rate, "-i", "pipe:0", "-c:v", "libx264", "-preset",
                  "ultrafast", "-threads", "1", "-crf", "20", "-pix_fmt", "yuv420p", "-movflags", "+faststart", "-f", "mp4", target,
                  NULL};
  int fds[2] = {-1, -1};
  posix_spawn_file_actions_t fa;
  posix_spawnattr_t at;
  int have_fa = 0, have_at = 0, rc = pipe2(fds, O_CLOEXEC);
  if (rc == 0) {
    rc = posix_spawn_file_actions_init(&fa);
    have_fa = rc == 0;
  } else {
    rc = errno;
  }
  if (rc == 0) rc = posix_spawn_file_actions_adddup2(&fa, fds[0], 0);
  if (rc == 0) {
    rc = posix_spawnattr_init(&at);
    have_at = rc == 0;
  }
  if (rc == 0) {
    // its own process group: a Ctrl-C at the terminal reaches sinew, which stops ffmpeg and
    // removes the partial movie; default signal dispositions, whatever sinew ignores
    sigset_t def;
    sigemptyset(&def);
    sigaddset(&def, SIGPIPE);
    sigaddset(&def, SIGINT);
    sigaddset(&def, SIGTERM);
    rc = posix_spawnattr_setsigdefault(&at, &def);
    if (rc == 0) rc = posix_spawnattr_setpgroup(&at, 0);
    if (rc == 0) rc = posix_spawnattr_setflags(&at, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGDEF);
  }
  if (rc == 0) rc = posix_spawnp(&mv->pid, "ffmpeg", &fa, &at, argv, environ);
  if (have_fa) posix_spawn_file_actions_destroy(&fa);
  if (have_at) posix_spawnattr_destroy(&at);
  free(target);
  if (fds[0] >= 0) close(fds[0]);
  if (rc != 0) {
    diag_set(err, file_path, 0, "cannot start ffmpeg: %s", strerror(rc));
    if (fds[1] >= 0) close(fds[1]);
    free(mv->path);
    free(mv);
    return NULL;
  }
  mv->fd = fds[1];
  mv->slots = malloc(MOVIE_QUEUE * mv->frame_bytes);
  mv->writer = mv->slots ? out_thread_new(MOVIE_QUEUE, 0, movie_write, mv) : NULL;
  if (!mv->writer) {
    diag_set(err, file_path, 0, "out of memory");
    close(mv->fd);
    kill(mv->pid, SIGKILL);
    int status;
    while (waitpid(mv->pid, &status, 0) < 0 && errno == EINTR) {
    }
    movie_free(mv);
    return NULL;
  }
  return mv;
}

int render_movie_frame(render_movie* mv, const uint8_t* rgba, diag* err) {
  int slot = out_thread_slot(mv->writer, 0);  // waits while the ring is full
  int bad = atomic_load(&mv->write_errno);
  if (bad) return diag_set(err, mv->path, 0, "ffmpeg stopped taking frames (%s; see its message above)", strerror(bad));
  memcpy(mv->slots + (size_t)slot * mv->frame_bytes, rgba, mv->frame_bytes);
  out_thread_submit(mv->writer);
  return 0;
}

static int wait_child(pid_t pid, int* status) {
  for (;;) {
    if (waitpid(pid, status, 0) == pid) return 0;
    if (errno != EINTR) return -1;
  }
}

static uint32_t be32(const unsigned char* b) {
  return (uint32_t)b[0] << 24 | (uint32_t)b[1] << 16 | (uint32_t)b[2] << 8 | b[3];
}

// Does the file hold an ISO-BMFF 'moov' box among its top-level boxes (the index without
// which no player opens an MP4)?
static int mp4_has_moov(const char* path) {
  FILE* fp = fopen(path, "rb");
  if (!fp) return 0;
  int found = 0;
  unsigned char h[16];
  long long pos = 0;
  while (!found && fseeko(fp, (off_t)pos, SEEK_SET) == 0 && fread(h, 1, 8, fp) == 8) {
    unsigned long long size = be32(h);
    if (size == 1) {
      if (fread(h + 8, 1, 8, fp) != 8) break;
      size = (unsigned long long)be32(h + 8) << 32 | be32(h + 12);
    }
    if (!memcmp(h + 4, "moov", 4)) found = 1;
    if (size < 8) break;  // 0 ("to the end") or malformed
    pos += (long long)size;
  }
  fclose(fp);
  return found;
}

int render_movie_finish(render_movie* mv, diag* err) {
  out_thread_join(mv->writer);  // every queued frame written first
  int bad = atomic_load(&mv->write_errno);
  close(mv->fd);
  int status = 0, rc = 0;
  if (bad)
    rc = diag_set(err, mv->path, 0, "ffmpeg stopped taking frames (%s; see its message above)", strerror(bad));
  if (wait_child(mv->pid, &status) != 0)
    rc = diag_set(err, mv->path, 0, "lost ffmpeg: %s", strerror(errno));
  else if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    rc = WIFSIGNALED(status) ? diag_set(err, mv->path, 0, "ffmpeg was killed by signal %d", WTERMSIG(status))
                             : diag_set(err, mv->path, 0, "ffmpeg failed (exit status %d)", WEXITSTATUS(status));
  else if (!rc && !mp4_has_moov(mv->path))
    rc = diag_set(err, mv->path, 0, "ffmpeg wrote no complete movie (no 'moov' index: a full disk?)");
  movie_free(mv);
  return rc;
}

void render_movie_cancel(render_movie* mv) {
  if (!mv) return;
  // ffmpeg first: a writer blocked on the pipe then fails at once (EPIPE), and the frames
  // still queued are dropped
  kill(mv->pid, SIGKILL);
  int none = 0;
  atomic_compare_exchange_strong(&mv->write_errno, &none, ECANCELED);
  out_thread_join(mv->writer);
  close(mv->fd);
  int status;
  wait_child(mv->pid, &status);
  movie_free(mv);
}
