// render_io.c - PNG files (libpng) and movies (an ffmpeg pipe), both written atomically.
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <png.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "render.h"

int render_write_png(const char* path, const uint8_t* rgba, int width, int height, diag* err) {
  char tmp[1100];
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  FILE* fp = fopen(tmp, "wb");
  if (!fp) return diag_set(err, path, 0, "cannot write: %s", strerror(errno));
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
  png_infop info = png ? png_create_info_struct(png) : NULL;
  if (!png || !info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    fclose(fp);
    remove(tmp);
    return diag_set(err, path, 0, "PNG encoding failed");
  }
  png_init_io(png, fp);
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
  if (fclose(fp) != 0 || rename(tmp, path) != 0) {
    int e = errno;
    remove(tmp);
    return diag_set(err, path, 0, "cannot write: %s", strerror(e));
  }
  return 0;
}

struct render_movie {
  FILE* pipe;
  char path[1024], tmp[1100];
  size_t frame_bytes;
};

int render_have_ffmpeg(void) {
  const char* env = getenv("PATH");
  if (!env) return 0;
  char* paths = strdup(env);
  int found = 0;
  for (char* dir = strtok(paths, ":"); dir && !found; dir = strtok(NULL, ":")) {
    char p[1024];
    snprintf(p, sizeof p, "%s/ffmpeg", dir);
    found = access(p, X_OK) == 0;
  }
  free(paths);
  return found;
}

render_movie* render_movie_open(const char* path, int width, int height, int fps, diag* err) {
  if (width % 2 || height % 2) {
    diag_set(err, path, 0, "H.264 with yuv420p needs even frame sizes, got %dx%d", width, height);
    return NULL;
  }
  render_movie* mv = calloc(1, sizeof *mv);
  if (!mv) return NULL;
  snprintf(mv->path, sizeof mv->path, "%s", path);
  // ffmpeg picks the container from the name, so the temporary name keeps ".mp4"
  snprintf(mv->tmp, sizeof mv->tmp, "%s.tmp.mp4", path);
  mv->frame_bytes = (size_t)width * (size_t)height * 4;
  // a write to a pipe whose reader quit must fail, not kill sinew with SIGPIPE
  signal(SIGPIPE, SIG_IGN);
  char cmd[2600];
  snprintf(cmd, sizeof cmd,
           "ffmpeg -nostdin -loglevel error -y -f rawvideo -pix_fmt rgba -video_size %dx%d -framerate %d -i - "
           "-c:v libx264 -preset veryfast -crf 20 -pix_fmt yuv420p -movflags +faststart '%s'",
           width, height, fps, mv->tmp);
  mv->pipe = popen(cmd, "w");
  if (!mv->pipe) {
    diag_set(err, path, 0, "cannot start ffmpeg: %s", strerror(errno));
    free(mv);
    return NULL;
  }
  return mv;
}

int render_movie_frame(render_movie* mv, const uint8_t* rgba, diag* err) {
  if (fwrite(rgba, 1, mv->frame_bytes, mv->pipe) != mv->frame_bytes)
    return diag_set(err, mv->path, 0, "ffmpeg stopped taking frames (see its message above)");
  return 0;
}

int render_movie_close(render_movie* mv, int commit, diag* err) {
  if (!mv) return 0;
  int status = pclose(mv->pipe);
  int ok = commit && status != -1 && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  int rc = 0;
  if (ok && rename(mv->tmp, mv->path) != 0) {
    rc = diag_set(err, mv->path, 0, "cannot rename the movie into place: %s", strerror(errno));
    ok = 0;
  }
  if (!ok) {
    remove(mv->tmp);
    if (commit && rc == 0) rc = diag_set(err, mv->path, 0, "ffmpeg failed (exit status %d)", status);
  }
  free(mv);
  return rc;
}
