// fuzz_limb.c - libFuzzer target: limb files (limb_load). The input is limbs/limb.xml in the
// scratch folder, with the shipped fibre types at ../muscles/fiber_types.xml (the default)
// and the shipped example muscle at ../muscles/vm4_example.xml, as in the source tree.
#include "fuzz_common.h"
#include "fuzz_limb_eval.h"

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static int ready;
  if (!ready) {
    fuzz_copy(SINEW_ROOT "/muscles/fiber_types.xml", "muscles/fiber_types.xml");
    fuzz_copy(SINEW_ROOT "/muscles/vm4_example.xml", "muscles/vm4_example.xml");
    ready = 1;
  }
  char path[512];
  fuzz_write("limbs/limb.xml", data, size, path, sizeof path);
  diag err;
  limb_model* m = limb_load(path, &err);
  if (m) {
    fuzz_eval_limb(m);
  } else if (!err.msg[0]) {
    abort();
  }
  return 0;
}
