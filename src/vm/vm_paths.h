// vm_paths.h - the path table's internal side (vm_paths.c): the paths that only the tests
// reach ("avx2x8", "avx2x2": indices from vm_path_count() on, never listed by vm_path_name or
// found by vm_path_find), and each path's spindle step. Not installed.
#ifndef SINEW_VM_PATHS_H_
#define SINEW_VM_PATHS_H_

#include "spindle_lanes_api.h"

// public and test-only paths; vm_path_available, vm_path_lanes, vm_data_set_path and
// vm_afferents_set_path take any index below it
int vm_path_count_all(void);
const char* vm_path_name_any(int k);   // NULL outside [0, vm_path_count_all())
int vm_path_find_any(const char* name);
// bytes of scratch that the paths need, the most over those available
size_t vm_path_scratch_size(const vm_model* m);
// path k's spindle step, for k available
void (*vm_path_spindles(int k))(const spindle_lane_args*);

#endif  // SINEW_VM_PATHS_H_
