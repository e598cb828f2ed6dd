// test_support_core.c - the tests' helpers over sinew's internal layers (the muscle file
// loader, tables, muscle_run): linked only into the tests that link those layers.
#include "test_support.h"
#include "stage.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "muscle_run.h"

void load_example(fibre_table* table, vm_muscle_spec* spec) {
  diag err = {0};
  char name[MUSCLE_NAME_MAX];
  if (muscle_file_load(SINEW_ROOT "/muscles/vm4_example.xml", table, spec, name, &err))
    fail_msg("%s:%d: %s", err.file, err.line, err.msg);
}

vm_muscle_spec single_type(const fibre_table* table, vm_muscle_spec spec, const char* type) {
  spec.ngroup = 1;
  spec.group[0] = (vm_group_spec){.type = fibre_table_find(table, type), .fraction = 1.0, .threshold = -1};
  return spec;
}

vm_muscle_spec with_recruitment(vm_muscle_spec spec, vm_recruitment recruitment, int units) {
  spec.recruitment = recruitment;
  for (int g = 0; g < spec.ngroup; g++) {
    spec.group[g].units = units;
    spec.group[g].threshold = -1;
  }
  return spec;
}

vm_muscle_spec varied_muscle(int i) {
  vm_muscle_spec s = {0};
  s.mass = 0.05 + 0.01 * i;
  s.l0 = 0.08 + 0.005 * (i % 4);
  s.l0t = 0.12 + 0.01 * (i % 3);
  s.lmt_max = 0.26 + 0.01 * (i % 2);
  s.ur = 0.6;
  s.recruitment = VM_RECRUIT_CONTINUOUS;
  return s;
}

vm_model* compile(const fibre_table* table, const vm_muscle_spec* spec) {
  vm_error e;
  vm_model* m = vm_model_new(table->type, table->ntype, &table->passive, spec, 1, &e);
  if (!m) fail_msg("vm_model_new: %s: %s", e.field, e.msg);
  return m;
}

void table_make(csv_table* t, const char* columns, int nrow) {
  memset(t, 0, sizeof *t);
  snprintf(t->file, sizeof t->file, "test-drive.csv");
  int n = 1;
  for (const char* c = columns; *c; c++) n += *c == ',';
  t->ncol = n;
  t->nrow = nrow;
  t->name = calloc((size_t)n, sizeof *t->name);
  t->value = calloc((size_t)n * (size_t)nrow, sizeof(double));
  t->line = calloc((size_t)nrow, sizeof(int));
  const char* f = columns;
  for (int k = 0; k < n; k++) {
    const char* comma = strchr(f, ',');
    size_t len = comma ? (size_t)(comma - f) : strlen(f);
    memcpy(t->name[k], f, len);
    f = comma ? comma + 1 : f + len;
  }
  for (int r = 0; r < nrow; r++) t->line[r] = r + 2;
}

void table_set(csv_table* t, int row, const char* col, double v) {
  int c = csv_col(t, col);
  assert_true(c >= 0);
  t->value[(size_t)row * t->ncol + c] = v;
}

int run_table(const vm_model* m, const csv_table* drive, double dt, double out_dt, csv_table* out) {
  muscle_drive dr;
  diag err = {0};
  if (muscle_drive_resolve(drive, m, 0, &dr, &err)) fail_msg("%s:%d: %s", err.file, err.line, err.msg);
  char path[64];
  snprintf(path, sizeof path, "/tmp/sinew-test-%d.csv", (int)getpid());
  csv_writer w;
  out_stage* st = out_stage_new();
  assert_non_null(st);
  assert_int_equal(csv_writer_open(&w, st, path, &err), 0);
  int rc = muscle_run(m, 0, "test", &dr, dt, out_dt, -1, &w, &err, NULL, NULL);
  if (rc) {
    csv_writer_close(&w, &err);
    out_stage_free(st);
    return rc;
  }
  assert_int_equal(csv_writer_close(&w, &err), 0);
  assert_int_equal(out_stage_commit(st, &err), 0);
  out_stage_free(st);
  if (csv_load(path, out, &err)) fail_msg("%s:%d: %s", err.file, err.line, err.msg);
  remove(path);
  return 0;
}

