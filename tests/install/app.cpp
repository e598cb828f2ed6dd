// app.cpp - app.c's checks from C++, against the installed headers alone: they compile as C++
// (extern "C", no C-only constructs in the inline sinew_check_header) and link to the C
// libraries. Loads the planar arm, steps it half a second with the biceps excited.
#include <sinew/sinew.h>
#include <sinew/spindle.h>
#include <sinew/vm.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  sinew_error err;
  if (sinew_check_header(&err)) {
    std::fprintf(stderr, "%s\n", err.msg);
    return 1;
  }
  if (std::string(sinew_version()) != SINEW_VERSION_STRING) return 1;
  // the muscle core: FL at the optimal length is 1 (VMref §4); a tendon organ at rest fires 0
  vm_fibre_type fast = vm_fibre_type_set_a(1);
  if (std::fabs(vm_fl(&fast, 1.0) - 1.0) > 1e-12) return 1;
  gto_state g;
  gto_init(&g, 0.0);
  if (!(gto_step(&g, 0.0, 0.001) >= 0.0)) return 1;
  std::unique_ptr<sinew_model, void (*)(sinew_model*)> m(sinew_load(argv[1], &err), sinew_model_free);
  if (!m) {
    std::fprintf(stderr, "%s:%d: %s\n", err.file, err.line, err.msg);
    return 1;
  }
  std::unique_ptr<sinew_data, void (*)(sinew_data*)> d(sinew_data_new(m.get(), nullptr, nullptr, &err), sinew_data_free);
  int bic = sinew_model_index(m.get(), SINEW_MUSCLE, "BIClong");
  if (!d || bic < 0) return 1;
  sinew_inputs(d.get(), SINEW_EXCITATION)[bic] = 0.5;
  if (sinew_step(d.get(), 500, &err)) {
    std::fprintf(stderr, "%s\n", err.msg);
    return 1;
  }
  double force = sinew_outputs(d.get(), SINEW_FORCE)[bic];
  std::printf("c++: t %.3f s BIClong force %.3f N\n", sinew_time(d.get()), force);
  return force > 10.0 ? 0 : 1;
}
