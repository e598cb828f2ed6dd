// fuzz_limb_inputs.c - libFuzzer target: the limb commands' input tables (src/run/limb_inputs.h):
// the same input read as an excitation, a fusimotor and a joint-angle table for the shipped
// planar arm, each then sampled as a run samples it, and freed (also after a failure).
#include "fuzz_common.h"
#include "limb_inputs.h"

static limb_model* arm;

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (!arm) {
    diag err;
    arm = limb_load(SINEW_ROOT "/limbs/planar_arm.xml", &err);
    if (!arm) abort();
  }
  char path[512];
  fuzz_write("inputs.csv", data, size, path, sizeof path);
  double value[64], rate[64], gd[64], gs[64], q[64], qd[64];
  diag err;
  limb_excitation e;
  if (limb_excitation_load(&e, path, arm, NULL, &err) == 0) {
    double t1 = limb_excitation_end(&e);
    for (int k = 0; k < 4; k++) limb_excitation_at(&e, t1 * k / 3.0, value, rate, arm->nmuscle);
  } else if (!err.msg[0]) {
    abort();
  }
  limb_excitation_free(&e);
  limb_fusimotor f;
  if (limb_fusimotor_load(&f, path, arm, NULL, &err) == 0) {
    for (int i = 0; i < arm->nmuscle; i++) gd[i] = gs[i] = 0;
    for (int k = 0; k < 4; k++) limb_fusimotor_at(&f, 0.1 * k, gd, gs);
  } else if (!err.msg[0]) {
    abort();
  }
  limb_fusimotor_free(&f);
  limb_kinematics kin;
  if (limb_kinematics_load(&kin, path, arm, NULL, &err) == 0) {
    for (int k = 0; k < 4; k++) {
      limb_kinematics_at(&kin, arm, 0.1 * k, q, qd);
      (void)limb_kinematics_line(&kin);
    }
  } else if (!err.msg[0]) {
    abort();
  }
  limb_kinematics_free(&kin);
  return 0;
}
