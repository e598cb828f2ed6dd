// cmd_still.c - sinew still: one rendered pose; and the camera and size options that
// sinew run shares.
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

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

static const char help[] =
    "usage: sinew still LIMB.xml [--set JOINT=DEG ...] [--camera NAME] [--size WxH] --out FILE.png\n"
    "\n"
    "Renders one pose off-screen (no display needed), muscles at rest: fascicles at passive\n"
    "equilibrium, coloured as unexcited. --camera names renders/NAME.cam (default: the limb's\n"
    "name) or gives a .cam file; --size defaults to 640x480.\n";

static int cli_stop(void* user) {
  (void)user;
  return cli_interrupted();
}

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
  sinew_model* m = cli_load_limb(argv[optind]);
  if (!m) return EXIT_BAD_INPUT;
  int status = 0, nj = sinew_model_count(m, SINEW_JOINT);
  double* q = calloc((size_t)nj + 1, sizeof *q);
  char cam[4200];
  sinew_error err = {0};
  if (!q) {
    fputs("sinew still: out of memory\n", stderr);
    status = EXIT_RUN_FAILED;
    goto done;
  }
  for (int j = 0; j < nj; j++) sinew_joint_range(m, j, NULL, NULL, &q[j]);
  for (int s = 0; s < nset; s++)
    if (cli_joint_angle(m, "--set", sets[s], q)) {
      status = EXIT_BAD_INPUT;
      goto done;
    }
  if (cli_camera_file(sinew_model_title(m), camera, cam, sizeof cam)) {
    status = EXIT_BAD_INPUT;
    goto done;
  }
  sinew_still_options o = {.q = q, .camera = cam, .width = w, .height = h, .out = out, .stop = cli_stop};
  int rc = sinew_still(m, &o, &err);
  if (rc == 3 || (rc && cli_interrupted())) {  // EINTR opening a FIFO: the signal's stop
    status = cli_interrupted_exit("still");
  } else if (rc) {
    cli_print_error(&err);
    status = rc == 2 ? EXIT_BAD_INPUT : EXIT_RUN_FAILED;
  }
done:
  free(q);
  sinew_model_free(m);
  return status;
}
