// cli_args.c - shared option parsing: JOINT=DEG settings for the limb commands, and the
// drive-table commands' options.
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

// the longest joint, muscle or limb name a limb file may give (limb.h's LIMB_NAME_MAX)
#define CLI_NAME_MAX 64

sinew_model* cli_load_limb(const char* path) {
  sinew_error err = {0};
  sinew_model* m = sinew_load(path, &err);
  if (!m) cli_print_error(&err);
  return m;
}

int cli_joint_angle(const sinew_model* m, const char* opt, const char* text, double* q) {
  const char* eq = strchr(text, '=');
  const int n = sinew_model_count(m, SINEW_JOINT);
  char name[CLI_NAME_MAX];
  if (!eq || eq == text || (size_t)(eq - text) >= sizeof name) {
    fprintf(stderr, "sinew: %s takes JOINT=DEG (or JOINT=90deg, JOINT=1.571rad), got '%s'\n", opt, text);
    return -1;
  }
  memcpy(name, text, (size_t)(eq - text));
  name[eq - text] = '\0';
  int j = -1;
  for (int k = 0; k < n && j < 0; k++)
    if (!strcmp(sinew_model_name(m, SINEW_JOINT, k), name)) j = k;
  if (j < 0) {
    fprintf(stderr, "sinew: %s: %s has no joint '%s' (joints:", opt, sinew_model_file(m), name);
    for (int k = 0; k < n; k++) fprintf(stderr, " %s", sinew_model_name(m, SINEW_JOINT, k));
    fprintf(stderr, ")\n");
    return -1;
  }
  char* end;
  double x = strtod(eq + 1, &end);
  if (sinew_joint_is_slide(m, j) == 1) {  // a slide (the sled's pelvis_x, pelvis_y): metres, bare or with 'm'
    double lo, hi;
    sinew_joint_range(m, j, &lo, &hi, NULL);
    if (end == eq + 1 || (*end && strcmp(end, "m")) || !isfinite(x)) {
      fprintf(stderr, "sinew: %s: '%s' is not a finite position (joint '%s' slides: metres, or a number with 'm')\n",
              opt, eq + 1, name);
      return -1;
    }
    if (!(x >= lo - 1e-12 && x <= hi + 1e-12)) {
      fprintf(stderr, "sinew: %s: %s = %s is outside the joint's range [%.17g, %.17g] m\n", opt, name, eq + 1, lo, hi);
      return -1;
    }
    q[j] = x;
    return 0;
  }
  // a number of degrees, or with its unit: 90deg, 1.571rad (a bare number is degrees)
  int in_rad = !strcmp(end, "rad");
  if (end == eq + 1 || (*end && strcmp(end, "deg") && !in_rad) || !isfinite(x)) {
    fprintf(stderr, "sinew: %s: '%s' is not a finite angle (degrees, or a number with 'deg' or 'rad')\n", opt, eq + 1);
    return -1;
  }
  double rad = in_rad ? x : x * CLI_DEG, lo, hi;
  sinew_joint_range(m, j, &lo, &hi, NULL);
  // written so that a NaN fails too
  if (!(rad >= lo - 1e-9 && rad <= hi + 1e-9)) {
    fprintf(stderr, "sinew: %s: %s = %s%s is outside the joint's range [%.17g, %.17g] deg ([%.17g, %.17g] rad)\n",
            opt, name, eq + 1, *end ? "" : " deg", lo / CLI_DEG, hi / CLI_DEG, lo, hi);
    return -1;
  }
  q[j] = rad;
  return 0;
}

int cli_param(cli_params* p, const char* text) {
  const char* eq = strchr(text, '=');
  if (!eq || eq == text || (size_t)(eq - text) >= sizeof p->keybuf[0]) {
    fprintf(stderr, "sinew: --set-param takes KEY=VALUE (KEY as <muscle>.<attribute>, ...), got '%s'\n", text);
    return -1;
  }
  if (p->n == CLI_MAX_PARAMS) {
    fprintf(stderr, "sinew: at most %d --set-param\n", CLI_MAX_PARAMS);
    return -1;
  }
  char* end;
  double v = strtod(eq + 1, &end);
  if (end == eq + 1 || *end || !isfinite(v)) {
    fprintf(stderr, "sinew: --set-param %.*s: '%s' is not a finite number\n", (int)(eq - text), text, eq + 1);
    return -1;
  }
  memcpy(p->keybuf[p->n], text, (size_t)(eq - text));
  p->keybuf[p->n][eq - text] = '\0';
  p->key[p->n] = p->keybuf[p->n];
  p->value[p->n] = v;
  p->n++;
  return 0;
}

int cli_camera_file(const char* limb_name, const char* camera, char* out, size_t size) {
  const char* name = camera ? camera : limb_name;
  if (strlen(name) >= 4096) {
    fputs("sinew: --camera: the path is too long\n", stderr);
    return -1;
  }
  if (strchr(name, '/') || strstr(name, ".cam")) {
    snprintf(out, size, "%s", name);
    return 0;
  }
  if (strlen(name) >= CLI_NAME_MAX) {
    fputs("sinew: --camera: the preset name is too long\n", stderr);
    return -1;
  }
  char rel[CLI_NAME_MAX + 16];
  snprintf(rel, sizeof rel, "renders/%s.cam", name);
  cli_find_data(rel, out, (int)size);
  return 0;
}

int cli_have_ffmpeg(void) { return sinew_have_ffmpeg(); }

int cli_parse_drive_args(int argc, char** argv, const char* help, cli_drive_args* a) {
  static const struct option opts[] = {{"drive", required_argument, 0, 'd'}, {"dt", required_argument, 0, 't'},
                                       {"out-dt", required_argument, 0, 'o'}, {"out", required_argument, 0, 'O'},
                                       {"help", no_argument, 0, 'h'},          {0, 0, 0, 0}};
  optind = 1;
  int c;
  while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
    switch (c) {
      case 'd': a->drive = optarg; break;
      case 't': if (cli_positive("--dt", optarg, &a->dt)) return -1; break;
      case 'o': if (cli_positive("--out-dt", optarg, &a->out_dt)) return -1; break;
      case 'O': a->out = optarg; break;
      case 'h': fputs(help, stdout); return 1;
      default: fputs(help, stderr); return -1;
    }
  }
  a->first = optind;
  return 0;
}
