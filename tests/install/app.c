// app.c - a program built only against an installed sinew (pkg-config sinew-sim): it loads
// the planar arm, steps it half a second with the biceps excited, and prints a force.
#include <sinew/sinew.h>
#include <stdio.h>

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  sinew_error err;
  // the installed headers and the installed library agree (version, struct sizes)
  if (sinew_check_header(&err)) {
    fprintf(stderr, "%s\n", err.msg);
    return 1;
  }
  sinew_model* m = sinew_load(argv[1], &err);
  if (!m) {
    fprintf(stderr, "%s:%d: %s\n", err.file, err.line, err.msg);
    return 1;
  }
  sinew_data* d = sinew_data_new(m, NULL, NULL, &err);
  int bic = sinew_model_index(m, SINEW_MUSCLE, "BIClong");
  if (!d || bic < 0) return 1;
  sinew_inputs(d, SINEW_EXCITATION)[bic] = 0.5;
  if (sinew_step(d, 500, &err)) {
    fprintf(stderr, "%s\n", err.msg);
    return 1;
  }
  printf("t %.3f s BIClong force %.3f N elbow %.3f rad\n", sinew_time(d), sinew_outputs(d, SINEW_FORCE)[bic],
         sinew_outputs(d, SINEW_Q)[1]);
  int ok = sinew_outputs(d, SINEW_FORCE)[bic] > 10.0;
  sinew_data_free(d);
  sinew_model_free(m);
  return ok ? 0 : 1;
}
