// cmd_still.c - sinew still: one rendered pose; and the camera and size options that
// sinew run shares.
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "limb.h"
#include "render.h"

// digits only, then exactly one 'x', then digits only: nothing after the height (sscanf's
// "%d%c%d" took "640x480abc" and "16x16x16")
static int size_part(const char* s, const char** end, long* v) {
  if (*s < '0' || *s > '9') return -1;
  char* e;
  *v = strtol(s, &e, 10);
  *end = e;
  return 0;
}

int cli_parse_size(const char* text, int* w, int* h) {
  const char* s = text;
  long a = 0, b = 0;
  int ok = size_part(s, &s, &a) == 0 && (*s == 'x' || *s == 'X') && size_part(s + 1, &s, &b) == 0 && *s == '\0' &&
           a >= 16 && b >= 16 && a <= 8192 && b <= 8192;
  if (!ok) {
    fprintf(stderr, "sinew: --size takes WxH (16..8192), got '%s'\n", text);
    return -1;
  }
  *w = (int)a;
  *h = (int)b;
  return 0;
}

int cli_load_camera(const limb_model* m, const char* name, render_camera* cam) {
  char rel[LIMB_NAME_MAX + 16], path[4200];
  if (!name) name = m->name;
  if (strlen(name) >= 4096) {
    fputs("sinew: --camera: the path is too long\n", stderr);
    return -1;
  }
  if (strchr(name, '/') || strstr(name, ".cam")) snprintf(path, sizeof path, "%s", name);
  else if (strlen(name) >= LIMB_NAME_MAX) {
    fputs("sinew: --camera: the preset name is too long\n", stderr);
    return -1;
  } else {
    snprintf(rel, sizeof rel, "renders/%s.cam", name);
    cli_find_data(rel, path, sizeof path);
  }
  diag err;
  if (render_camera_load(path, cam, &err)) {
    diag_print(&err);
    return -1;
  }
  return 0;
}

void cli_scene_at_rest(const limb_model* m, const limb_kin* k, const limb_path* p, double* activation, double* fascicle) {
  for (int i = 0; i < m->nmuscle; i++) {
    activation[i] = 0.0;
    double lce = vm_passive_lce(m->vm, i, p->lmt[i]);
    fascicle[i] = (lce > 0 ? lce : m->vm->l0[i]) * m->vm->cos_penn[i];
  }
  (void)k;
}

static const char help[] =
    "usage: sinew still LIMB.xml [--set JOINT=DEG ...] [--camera NAME] [--size WxH] --out FILE.png\n"
    "\n"
    "Renders one pose off-screen (no display needed), muscles at rest: fascicles at passive\n"
    "equilibrium, coloured as unexcited. --camera names renders/NAME.cam (default: the limb's\n"
    "name) or gives a .cam file; --size defaults to 640x480.\n";

int cmd_still(int argc, char** argv) {
  static const struct option opts[] = {{"set", required_argument, 0, 's'}, {"camera", required_argument, 0, 'c'},
                                       {"size", required_argument, 0, 'z'}, {"out", required_argument, 0, 'o'},
                                       {"help", no_argument, 0, 'h'},       {0, 0, 0, 0}};
  const char *camera = NULL, *out = NULL, *sets[64];
  int nset = 0, w = 640, h = 480;
  optind = 1;
  int c;
  while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
    switch (c) {
      case 's':
        if (nset == 64) { fputs("sinew still: at most 64 --set\n", stderr); return EXIT_BAD_INPUT; }
        sets[nset++] = optarg;
        break;
      case 'c': camera = optarg; break;
      case 'z': if (cli_parse_size(optarg, &w, &h)) return EXIT_BAD_INPUT; break;
      case 'o': out = optarg; break;
      case 'h': fputs(help, stdout); return 0;
      default: fputs(help, stderr); return EXIT_BAD_INPUT;
    }
  }
  if (optind != argc - 1 || !out) {
    fputs(!out ? "sinew still: missing --out FILE.png\n" : "sinew still: give one LIMB.xml\n", stderr);
    fputs(help, stderr);
    return EXIT_BAD_INPUT;
  }
  diag err = {0};
  limb_model* m = cli_load_limb(argv[optind]);
  if (!m) return EXIT_BAD_INPUT;
  int status = 0;
  double* q = calloc((size_t)m->njoint + 1, sizeof *q);
  double* act = calloc((size_t)m->nmuscle + 1, sizeof *act);
  double* fas = calloc((size_t)m->nmuscle + 1, sizeof *fas);
  limb_kin* k = limb_kin_new(m);
  limb_path* p = limb_path_new(m);
  render* r = NULL;
  render_camera cam;
  for (int j = 0; j < m->njoint; j++) q[j] = m->joint_init[j];
  for (int s = 0; s < nset; s++)
    if (cli_joint_setting(m, "--set", sets[s], q)) {
      status = EXIT_BAD_INPUT;
      goto done;
    }
  if (cli_load_camera(m, camera, &cam)) {
    status = EXIT_BAD_INPUT;
    goto done;
  }
  limb_forward(m, q, NULL, k);
  limb_path_eval(m, k, p);
  cli_scene_at_rest(m, k, p, act, fas);
  r = render_new(m, &cam, w, h, &err);
  if (!r) {
    diag_print(&err);
    status = EXIT_RUN_FAILED;
    goto done;
  }
  render_scene sc = {.kin = k, .path = p, .activation = act, .fascicle = fas, .time = 0, .show_time = 0};
  const uint8_t* px = render_frame(r, &sc);
  int rc = render_write_png(out, px, w, h, cli_interrupted, &err);
  if (rc == 2 || (rc && cli_interrupted())) {  // EINTR opening a FIFO: the signal's stop
    status = cli_interrupted_exit("still");
  } else if (rc) {
    diag_print(&err);
    // an output that cannot be created is bad usage, as in every other command; one that
    // cannot be written (a full disk) is a failed run
    status = rc < 0 ? EXIT_BAD_INPUT : EXIT_RUN_FAILED;
  }
done:
  render_free(r);
  limb_kin_free(k);
  limb_path_free(p);
  free(q);
  free(act);
  free(fas);
  limb_free(m);
  return status;
}
