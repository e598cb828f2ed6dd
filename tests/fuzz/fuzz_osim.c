// fuzz_osim.c - libFuzzer target: OpenSim models (osim_import). The input is model.osim in the
// scratch folder; the import writes limbs/out.xml beside the shipped fibre types at
// ../muscles/fiber_types.xml, which limb_load then reads (an import may be refused, and its
// output may be refused by the limb loader, but neither may crash, and a refusal says why).
// A small model (under 16 kB: the fit takes 1.6 s on arm26) is imported with --planar too,
// which loads the models it writes and fits their paths.
#include "fuzz_common.h"
#include "fuzz_limb_eval.h"
#include "osim_import.h"

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static int ready;
  if (!ready) {
    fuzz_copy(SINEW_ROOT "/muscles/fiber_types.xml", "muscles/fiber_types.xml");
    ready = 1;
  }
  char in[512], out[512], rep[512];
  fuzz_write("model.osim", data, size, in, sizeof in);
  fuzz_path("limbs/out.xml", out, sizeof out);
  fuzz_path("report.md", rep, sizeof rep);
  diag err;
  err.msg[0] = '\0';
  for (int planar = 0; planar < (size < 16384 ? 2 : 1); planar++) {
    err.msg[0] = '\0';
    if (osim_import(in, out, OSIM_SKIP_UNSUPPORTED | (planar ? OSIM_PLANAR : 0), NULL, rep, NULL, NULL, 0, &err) == 0) {
      limb_model* m = limb_load(out, &err);
      if (m) {
        fuzz_eval_limb(m);
      } else if (!err.msg[0]) {
        abort();
      }
    } else if (!err.msg[0]) {
      abort();
    }
  }
  return 0;
}
