// vm_reference.h - the plain reference step of the muscle core (vm_reference.c), the oracle
// that test_vm_paths holds every path of vm_step to, bit for bit. Tests only.
#ifndef SINEW_VM_REFERENCE_H_
#define SINEW_VM_REFERENCE_H_

#include "vm.h"

typedef struct vm_reference vm_reference;

// its per-muscle scratch for model m; NULL if out of memory
vm_reference* vm_reference_new(const vm_model* m);
void vm_reference_free(vm_reference* r);
// one step of d by h, as vm_step takes it: 0, 1 + the first failing muscle, or -1 for a bad h
int vm_reference_step(vm_reference* r, const vm_model* m, vm_data* d, double h);

#endif  // SINEW_VM_REFERENCE_H_
