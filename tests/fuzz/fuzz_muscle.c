// fuzz_muscle.c - libFuzzer target: muscle files (muscle_file_load), their fibre types from
// the shipped table copied beside the input, then compiled by the muscle core.
#include "fuzz_common.h"
#include "muscle_load.h"

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static int ready;
  if (!ready) {
    fuzz_copy(SINEW_ROOT "/muscles/fiber_types.xml", "fiber_types.xml");
    ready = 1;
  }
  char path[512];
  fuzz_write("muscle.xml", data, size, path, sizeof path);
  fibre_table table;
  vm_muscle_spec spec;
  char name[MUSCLE_NAME_MAX];
  diag err;
  if (muscle_file_load(path, &table, &spec, name, &err) == 0) {
    vm_error ve;
    vm_model* m = vm_model_new(table.type, table.ntype, &table.passive, &spec, 1, &ve);
    if (!m) abort();  // the loader promises a spec the core accepts
    vm_model_free(m);
  } else if (!err.msg[0]) {
    abort();
  }
  return 0;
}
