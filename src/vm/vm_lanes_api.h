// vm_lanes_api.h - the lane steps (vm_lanes.h), one per instruction set and width, that
// vm_step dispatches to (vm_paths.c). Not installed.
#ifndef SINEW_VM_LANES_API_H_
#define SINEW_VM_LANES_API_H_

#include <stddef.h>

#include "vm.h"

// Each returns what vm_step returns; scratch holds *_scratch(nmuscle) bytes, 64-aligned,
// zeroed whenever the data's path changes. One lane is the scalar path, in every build.
int vm_step_w1(const vm_model* m, vm_data* d, double h, void* scratch);
size_t vm_step_w1_scratch(int nmuscle);
#if defined(SINEW_VM_LANES)  // the build compiled vm_step_w2.c (GCC or Clang: CMakeLists.txt)
#define VM_HAVE_LANES 1
int vm_step_w2(const vm_model* m, vm_data* d, double h, void* scratch);
size_t vm_step_w2_scratch(int nmuscle);
#if defined(__x86_64__) && defined(SINEW_VM_X86_PATHS)
#define VM_HAVE_X86_LANES 1
int vm_step_avx2(const vm_model* m, vm_data* d, double h, void* scratch);
size_t vm_step_avx2_scratch(int nmuscle);
int vm_step_avx2x2(const vm_model* m, vm_data* d, double h, void* scratch);
size_t vm_step_avx2x2_scratch(int nmuscle);
// muscles [m0, m0 + n) only, adding to d->newton_iters (the avx2 path's tail)
int vm_step_avx2x2_range(const vm_model* m, vm_data* d, double h, void* scratch, int m0, int n);
int vm_step_avx2x8(const vm_model* m, vm_data* d, double h, void* scratch);
size_t vm_step_avx2x8_scratch(int nmuscle);
int vm_step_avx512(const vm_model* m, vm_data* d, double h, void* scratch);
size_t vm_step_avx512_scratch(int nmuscle);
#endif
#endif

#endif  // SINEW_VM_LANES_API_H_
