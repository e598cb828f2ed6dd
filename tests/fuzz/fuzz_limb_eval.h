// fuzz_limb_eval.h - what a run does first with a loaded limb, for the fuzz targets that load
// one: every joint name resolves to itself, and the path at the initial pose is evaluated.
#ifndef SINEW_FUZZ_LIMB_EVAL_H_
#define SINEW_FUZZ_LIMB_EVAL_H_

#include <stdlib.h>

#include "limb.h"

// frees m
static void fuzz_eval_limb(limb_model* m) {
  for (int j = 0; j < m->njoint; j++)
    if (limb_joint(m, m->joint_name[j]) != j) abort();
  limb_kin* k = limb_kin_new(m);
  limb_path* p = limb_path_new(m);
  if (!k || !p) abort();
  limb_forward(m, m->joint_init, NULL, k);
  limb_path_eval(m, k, p);
  limb_kin_free(k);
  limb_path_free(p);
  limb_free(m);
}

#endif  // SINEW_FUZZ_LIMB_EVAL_H_
