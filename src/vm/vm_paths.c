// vm_paths.c - the muscle core's paths: one table of the lane steps (vm_lanes.h for the
// muscles, spindle_lanes.h for the spindles), each compiled per instruction set, where a
// path's name means one width for both. Every path gives the bits of the reference step
// (tests/reference/, tests/test_vm_paths.c, tests/test_spindle_paths.c). The table is
// constant; which path a data or an afferents uses is part of it.
#include <math.h>
#include <string.h>

#include "spindle_lanes_api.h"
#include "vm.h"
#include "vm_internal.h"
#include "vm_lanes_api.h"
#include "vm_paths.h"

// what a path needs of the CPU beyond the build's baseline
enum { NEEDS_NOTHING, NEEDS_AVX2, NEEDS_AVX512F };

typedef struct {
  const char* name;
  int (*step)(const vm_model*, vm_data*, double, void*);
  size_t (*scratch)(int nmuscle);
  void (*spindles)(const spindle_lane_args*);
  int lanes;
  int needs;
} step_path;

// the public paths first (vm_path_count of them), then the ones only the tests reach
// (vm_paths.h): eight lanes as two AVX2 vectors, and AVX2's two-lane tail on its own
static const step_path paths[] = {
    {"scalar", vm_step_w1, vm_step_w1_scratch, spindle_lanes_w1, 1, NEEDS_NOTHING},
#if VM_HAVE_LANES
#if defined(__x86_64__)
    {"sse2", vm_step_w2, vm_step_w2_scratch, spindle_lanes_w2, 2, NEEDS_NOTHING},
#else
    {"vec2", vm_step_w2, vm_step_w2_scratch, spindle_lanes_w2, 2, NEEDS_NOTHING},
#endif
#if VM_HAVE_X86_LANES
    // a last 1 or 2 muscles on avx2x2's step; the spindles four wide throughout
    {"avx2", vm_step_avx2, vm_step_avx2_scratch, spindle_lanes_avx2, 4, NEEDS_AVX2},
    {"avx512", vm_step_avx512, vm_step_avx512_scratch, spindle_lanes_avx512, 8, NEEDS_AVX512F},
#define VM_NPUBLIC 4
    {"avx2x8", vm_step_avx2x8, vm_step_avx2x8_scratch, spindle_lanes_avx2x8, 8, NEEDS_AVX2},
    {"avx2x2", vm_step_avx2x2, vm_step_avx2x2_scratch, spindle_lanes_avx2x2, 2, NEEDS_AVX2},
#endif
#endif
};
enum { NPATH = (int)(sizeof paths / sizeof paths[0]) };
#ifndef VM_NPUBLIC
#define VM_NPUBLIC NPATH
#endif

int vm_path_count(void) { return VM_NPUBLIC; }
int vm_path_count_all(void) { return NPATH; }

const char* vm_path_name(int k) { return k >= 0 && k < VM_NPUBLIC ? paths[k].name : NULL; }
const char* vm_path_name_any(int k) { return k >= 0 && k < NPATH ? paths[k].name : NULL; }

int vm_path_available(int k) {
  if (k < 0 || k >= NPATH) return 0;
#if VM_HAVE_X86_LANES
  // the compiler's CPU check also asks the OS whether it saves the wide registers
  if (paths[k].needs == NEEDS_AVX2) return __builtin_cpu_supports("avx2");
  if (paths[k].needs == NEEDS_AVX512F) return __builtin_cpu_supports("avx512f");
#endif
  return 1;
}

int vm_path_find(const char* name) {
  for (int k = 0; name && k < VM_NPUBLIC; k++)
    if (!strcmp(paths[k].name, name)) return k;
  return -1;
}

int vm_path_find_any(const char* name) {
  for (int k = 0; name && k < NPATH; k++)
    if (!strcmp(paths[k].name, name)) return k;
  return -1;
}

int vm_path_lanes(int k) { return k >= 0 && k < NPATH ? paths[k].lanes : 0; }

int vm_path_default(int nmuscle) {
  // measured (sinew bench): one lane per muscle pays once a block holds two muscles; AVX2's
  // four lanes beat eight-as-two-vectors and SSE2 on the arm (6 muscles) and the cat (31).
  // AVX-512's eight lanes pay once they are filled: on an AMD EPYC (Zen 4) the cat's step
  // is 5 % faster on them than on AVX2 (cat_sim 189 against 181 sim-s/wall-s), the arm's 2.5 %
  // slower (arm_sim 454 against 466: 6 muscles leave a quarter of the lanes idle)
  if (nmuscle < 2) return 0;
  static const char* const order[] = {"avx512", "avx2", "sse2", "vec2"};
  for (size_t j = nmuscle < 8 ? 1 : 0; j < sizeof order / sizeof order[0]; j++) {
    int k = vm_path_find(order[j]);
    if (k >= 0 && vm_path_available(k)) return k;
  }
  return 0;
}

size_t vm_path_scratch_size(const vm_model* m) {
  size_t most = 0;
  for (int k = 0; k < NPATH; k++)
    if (vm_path_available(k) && paths[k].scratch(m->nmuscle) > most) most = paths[k].scratch(m->nmuscle);
  return most;
}

void (*vm_path_spindles(int k))(const spindle_lane_args*) { return paths[k].spindles; }

int vm_step(const vm_model* m, vm_data* d, double h) {
  // h = 0 would also meet the scratch's "no constants yet" (h_const = 0)
  if (!(h > 0.0 && h < INFINITY)) return -1;
  return paths[d->path_].step(m, d, h, d->lane_scratch_);
}
