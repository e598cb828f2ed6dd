// fuzz_fibre_types.c - libFuzzer target: fibre-type tables (fibre_table_load).
#include "fuzz_common.h"
#include "muscle_load.h"

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  char path[512];
  fuzz_write("fiber_types.xml", data, size, path, sizeof path);
  fibre_table table;
  diag err;
  if (fibre_table_load(path, &table, &err) == 0) {
    if (table.ntype < 1 || table.ntype > FIBRE_TABLE_MAX) abort();
  } else if (!err.msg[0]) {
    abort();  // a failure always says why
  }
  return 0;
}
