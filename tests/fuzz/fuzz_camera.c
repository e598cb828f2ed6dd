// fuzz_camera.c - libFuzzer target: camera presets (render_camera_load).
#include <math.h>

#include "fuzz_common.h"
#include "render.h"

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  char path[512];
  fuzz_write("view.cam", data, size, path, sizeof path);
  render_camera cam;
  diag err;
  if (render_camera_load(path, &cam, &err) == 0) {
    for (int k = 0; k < 3; k++)
      if (!isfinite(cam.eye[k]) || !isfinite(cam.target[k]) || !isfinite(cam.up[k])) abort();
    if (!isfinite(cam.fov_deg) || !isfinite(cam.ortho)) abort();
  } else if (!err.msg[0]) {
    abort();
  }
  return 0;
}
