// app.c - a program built only against an installed sinew (pkg-config sinew-sim, or
// find_package(sinew-sim): tests/install/consumer_test.sh): it loads the planar arm, steps it
// half a second with the biceps excited, and prints a force; and it calls the muscle core
// (libsinew) for the force-length curve at the optimal length, which is 1 (VMref §4).
#include <math.h>
#include <sinew/sinew.h>
#include <sinew/vm.h>
#include <stdio.h>
#include <string.h>

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  sinew_error err;
  // the installed headers and the installed library agree (version, struct sizes)
  if (sinew_check_header(&err)) {
    fprintf(stderr, "%s\n", err.msg);
    return 1;
  }
  if (strcmp(sinew_version(), SINEW_VERSION_STRING) != 0) {
    fprintf(stderr, "library %s, headers %s\n", sinew_version(), SINEW_VERSION_STRING);
    return 1;
  }
  vm_fibre_type slow = vm_fibre_type_set_a(0);
  if (fabs(vm_fl(&slow, 1.0) - 1.0) > 1e-12) return 1;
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
