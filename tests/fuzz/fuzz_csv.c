// fuzz_csv.c - libFuzzer target: CSV tables (csv_load) and the drive interpretations of
// `sinew muscle` (muscle_drive_resolve, for the shipped example muscle) and of
// `sinew spindle` (spindle_drive_resolve: t, l, v, a, gamma_dynamic, gamma_static), then
// the interpolation a run does.
#include <math.h>

#include "fuzz_common.h"
#include "muscle_load.h"
#include "limb_inputs.h"
#include "muscle_run.h"
#include "spindle.h"

static vm_model* example;

static void spindle_drive_check(const csv_table* t) {
  spindle_drive d;
  diag err;
  if (spindle_drive_resolve(t, &d, &err)) {
    if (!err.msg[0]) abort();
    return;
  }
  spindle_params p = spindle_params_default();
  spindle_state s;
  spindle_out o;
  spindle_equilibrium(&p, csv_at(t, 0, d.col_l), d.col_gd >= 0 ? csv_at(t, 0, d.col_gd) : 0,
                      d.col_gs >= 0 ? csv_at(t, 0, d.col_gs) : 0, &s, &o);
  int cursor = 0;
  double t0 = csv_at(t, 0, 0), t1 = csv_at(t, t->nrow - 1, 0), slope;
  for (int k = 0; k <= 8; k++) {
    volatile double l = csv_interp(t, 0, d.col_l, t0 + (t1 - t0) * k / 8.0, &cursor, &slope);
    (void)l;
  }
}

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (!example) {
    fibre_table table;
    vm_muscle_spec spec;
    char name[MUSCLE_NAME_MAX];
    diag err;
    if (muscle_file_load(SINEW_ROOT "/muscles/vm4_example.xml", &table, &spec, name, &err)) abort();
    vm_error ve;
    example = vm_model_new(table.type, table.ntype, &table.passive, &spec, 1, &ve);
    if (!example) abort();
  }
  char path[512];
  fuzz_write("drive.csv", data, size, path, sizeof path);
  csv_table t;
  diag err;
  if (csv_load(path, &t, &err)) {
    if (!err.msg[0]) abort();
    return 0;
  }
  if (t.ncol < 1 || t.nrow < 1) abort();
  for (int k = 0; k < t.ncol; k++)
    if (csv_col(&t, t.name[k]) != k) abort();  // names are unique
  muscle_drive d;
  if (muscle_drive_resolve(&t, example, 0, &d, &err) == 0) {
    int cursor = 0;
    double slope, t0 = csv_at(&t, 0, d.col_t), t1 = csv_at(&t, t.nrow - 1, d.col_t);
    for (int k = 0; k <= 4; k++) {
      volatile double x = csv_interp(&t, d.col_t, d.col_len, t0 + (t1 - t0) * k / 4.0, &cursor, &slope);
      (void)x;
    }
  }
  spindle_drive_check(&t);
  csv_free(&t);
  return 0;
}
