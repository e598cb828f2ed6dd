// cmd_bench.c - sinew bench: throughput figures as lines "name value unit".
// A benchmark, not a test: run it on an idle machine and read the numbers.
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "cli.h"
#include "muscle_load.h"

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

// ns per muscle-step in musculotendon mode at dt = 1 ms, with a cyclic excitation and path
// so that every switch (recruitment, rise/fall, sag, T_U) is crossed again and again. nbatch
// copies of the muscle are stepped together, each with its own phase, as a limb steps its
// muscles: vm_step runs each phase over all muscles, so independent muscles overlap.
static double bench_muscle(const fibre_table* table, vm_muscle_spec spec, vm_recruitment rec, int units,
                           int nbatch, double* iters_per_step) {
  spec.recruitment = rec;
  for (int g = 0; g < spec.ngroup; g++) {
    spec.group[g].units = rec == VM_RECRUIT_CONTINUOUS ? 0 : units;
    if (rec != VM_RECRUIT_CONTINUOUS) spec.group[g].threshold = -1;
  }
  vm_muscle_spec specs[16];
  for (int i = 0; i < nbatch; i++) specs[i] = spec;
  vm_error ve;
  vm_model* m = vm_model_new(table->type, table->ntype, &table->passive, specs, nbatch, &ve);
  if (!m) return NAN;
  vm_data* d = vm_data_new(m);
  double lmt_mid = vm_passive_lmt(m, 0, m->l0[0]), amp = 0.05 * m->l0[0];
  const double dt = 1e-3, w = 2.0 * 3.14159265358979323846;
  const long n = 400000 / nbatch;
  // one 1 s cycle of the drive, tabulated so that the timing measures the muscles only
  enum { CYCLE = 1000 };
  static double exc[CYCLE], exc_rate[CYCLE], path[CYCLE], path_rate[CYCLE];
  for (int k = 0; k < CYCLE; k++) {
    // excitation: a 1 Hz raised cosine 0..1; path: a 1 Hz sine of +-0.05 L0
    double ph = w * (double)k * dt;
    exc[k] = 0.5 - 0.5 * cos(ph);
    exc_rate[k] = 0.5 * w * sin(ph);
    path[k] = lmt_mid + amp * sin(ph);
    path_rate[k] = amp * w * cos(ph);
  }
  for (int i = 0; i < nbatch; i++) {
    d->lmt[i] = lmt_mid;
    vm_equilibrate(m, d, i);
  }
  long iters = 0;
  double best = INFINITY;
  for (int rep = 0; rep < 3; rep++) {
    double t0 = now();
    for (long k = 0; k < n; k++) {
      for (int i = 0; i < nbatch; i++) {  // phases spread over the cycle
        int j = (int)((k + (long)i * CYCLE / nbatch) % CYCLE);
        d->excitation[i] = exc[j];
        d->excitation_rate[i] = exc_rate[j];
        d->lmt[i] = path[j];
        d->vmt[i] = path_rate[j];
      }
      vm_step(m, d, dt);
      iters += d->newton_iters;
    }
    best = fmin(best, (now() - t0) / (double)(n * nbatch));
  }
  *iters_per_step = (double)iters / (3.0 * (double)(n * nbatch));
  vm_data_free(d);
  vm_model_free(m);
  return best * 1e9;
}

int cmd_bench(int argc, char** argv) {
  const char* which = argc > 1 ? argv[1] : "all";
  if (!strcmp(which, "--help") || !strcmp(which, "-h")) {
    puts("usage: sinew bench [muscle]\nprints 'name value unit' lines; best of 3 repeats, one core");
    return 0;
  }
  if (strcmp(which, "all") && strcmp(which, "muscle")) {
    fprintf(stderr, "sinew bench: unknown benchmark '%s' (known: muscle)\n", which);
    return EXIT_BAD_INPUT;
  }
  char path[1024];
  cli_find_data("muscles/vm4_example.xml", path, sizeof path);
  static fibre_table table;
  vm_muscle_spec spec;
  char name[MUSCLE_NAME_MAX];
  diag err;
  if (muscle_file_load(path, &table, &spec, name, &err)) {
    diag_print(&err);
    return EXIT_BAD_INPUT;
  }
  double it_c, it_d, it;
  // the headline figures: 8 copies of the example muscle stepped together
  double ns_c = bench_muscle(&table, spec, VM_RECRUIT_CONTINUOUS, 1, 8, &it_c);
  double ns_d = bench_muscle(&table, spec, VM_RECRUIT_DISCRETE, 10, 8, &it_d);
  double ns_c1 = bench_muscle(&table, spec, VM_RECRUIT_CONTINUOUS, 1, 1, &it);
  double ns_d1 = bench_muscle(&table, spec, VM_RECRUIT_DISCRETE, 10, 1, &it);
  printf("muscle_step_continuous_ns %.1f ns\n", ns_c);
  printf("muscle_step_discrete_ns %.1f ns\n", ns_d);
  printf("muscle_step_continuous_single_ns %.1f ns\n", ns_c1);
  printf("muscle_step_discrete_single_ns %.1f ns\n", ns_d1);
  printf("muscle_newton_iters_continuous %.2f iters/step\n", it_c);
  printf("muscle_newton_iters_discrete %.2f iters/step\n", it_d);
  return 0;
}
