# one executable per test file, one ctest entry each (tests/<name>.c)
function(sinew_test name)
  add_executable(${name} ${name}.c test_support.c)
  target_link_libraries(${name} PRIVATE ${ARGN} PkgConfig::CMOCKA m)
  target_compile_definitions(${name} PRIVATE _POSIX_C_SOURCE=200809L
    TESTS_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    SINEW_ROOT="${PROJECT_SOURCE_DIR}"
    SINEW_BIN="$<TARGET_FILE:sinew_cli>")
  add_test(NAME ${name} COMMAND ${name})
endfunction()

sinew_test(test_vm_curves sinew_io)
sinew_test(test_spindle sinew_io)
sinew_test(test_spindle_rest sinew_io)
add_dependencies(test_spindle_rest sinew_cli)
sinew_test(test_vm_recruit sinew_io)
sinew_test(test_vm_dynamics sinew_io)
sinew_test(test_vm_stepsize sinew_io)
sinew_test(test_vm_paths sinew_io)
add_dependencies(test_vm_paths sinew_cli)
sinew_test(test_spindle_paths sinew_io)
add_dependencies(test_spindle_paths sinew_cli)
# the plain reference steps (tests/reference/) that the path tests hold every path to; they
# and the tests see the muscle core's internal headers (src/vm) for its tables and paths
target_sources(test_vm_paths PRIVATE reference/vm_reference.c)
target_sources(test_spindle_paths PRIVATE reference/spindle_reference.c)
foreach(t test_vm_paths test_spindle_paths)
  target_include_directories(${t} PRIVATE reference ${PROJECT_SOURCE_DIR}/src/vm)
endforeach()
# the lane templates hold operations only: every instruction-set choice and intrinsic is in
# the op headers (src/vm/lanes_*.h, chosen by lanes_ops.h)
add_test(NAME lane_templates_hold_no_isa
         COMMAND sh -c "! grep -nE '__(AVX|SSE|ARM)|_mm|immintrin' vm_lanes.h spindle_lanes.h vm_lanes_math.h"
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/src/vm)
sinew_test(test_load_errors sinew_io)
sinew_test(test_cli_muscle sinew_io)
add_dependencies(test_cli_muscle sinew_cli)
sinew_test(test_limb_arm sinew_limb)
sinew_test(test_limb_cat sinew_limb)
sinew_test(test_limb_errors sinew_limb)
sinew_test(test_import_osim sinew_limb)
sinew_test(test_wrap_ellipsoid sinew_limb)
sinew_test(test_camera_errors sinew_render)
sinew_test(test_sim_mechanics sinew_sim)
target_link_libraries(test_sim_mechanics PRIVATE PkgConfig::ODE)
sinew_test(test_cli_run sinew_sim)
add_dependencies(test_cli_run sinew_cli)
sinew_test(test_render sinew_render)
target_link_libraries(test_render PRIVATE PkgConfig::PNG)
add_dependencies(test_render sinew_cli)
sinew_test(test_render_ground sinew_render)
target_link_libraries(test_render_ground PRIVATE PkgConfig::PNG)
add_dependencies(test_render_ground sinew_cli)
sinew_test(test_api sinew_sim)
target_link_libraries(test_api PRIVATE Threads::Threads)
add_dependencies(test_api sinew_cli)
sinew_test(test_hold sinew_sim)
sinew_test(test_ground sinew_sim)
add_dependencies(test_ground sinew_cli)
add_dependencies(test_hold sinew_cli)
sinew_test(test_renderer sinew_sim)
add_dependencies(test_renderer sinew_cli)
sinew_test(test_version sinew_sim)
sinew_test(test_geometry sinew_sim)
sinew_test(test_dtoa sinew_io)
sinew_test(test_reflex sinew_sim)
sinew_test(test_controller sinew_sim)
add_dependencies(test_controller sinew_cli)
sinew_test(test_api_hostile sinew_sim)
target_link_libraries(test_api_hostile PRIVATE Threads::Threads)
add_dependencies(test_api_hostile sinew_cli)
sinew_test(test_sweep sinew_io)
add_dependencies(test_sweep sinew_cli)
sinew_test(test_honest sinew_limb)
add_dependencies(test_honest sinew_cli)
sinew_test(test_replay sinew_io)
add_dependencies(test_replay sinew_cli)
sinew_test(test_cat_calibration sinew_io)
add_dependencies(test_cat_calibration sinew_cli)
sinew_test(test_formats sinew_io)
sinew_test(test_writer sinew_io)
target_link_libraries(test_formats PRIVATE PkgConfig::HDF5)
target_link_libraries(test_writer PRIVATE PkgConfig::HDF5)
# the public calls the commands are made of (sinew muscle, spindle, still, moment-arms)
sinew_test(test_cli_api sinew_sim)
add_dependencies(test_cli_api sinew_cli)
add_test(NAME cli_public_headers COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_public_headers.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:sinew_cli> $<TARGET_FILE:sinew_sim>)

sinew_test(test_api_experiments sinew_sim)
add_dependencies(test_api_experiments sinew_cli)

# The library's own experiments (sinew_run, sinew_replay, the recorder, the sweep) see the public
# header alone of the model, the data and the simulation: each compiles with only include/, the
# output layer (src/out, and src/base's diag.h that its headers name) and experiments.h,
# recorder_stage.h and sweep.h (public types only) on the path; an internal header there
# (api_internal.h, limb.h, sim.h, vm's) fails to be found.
set(SINEW_PUBLIC_ONLY_DIR ${CMAKE_CURRENT_BINARY_DIR}/public_only)
foreach(h experiments.h recorder_stage.h sweep.h)
  configure_file(${PROJECT_SOURCE_DIR}/src/api/${h} ${SINEW_PUBLIC_ONLY_DIR}/${h} COPYONLY)
endforeach()
foreach(f run recorder sweep)
  add_test(NAME api_public_only_${f}
           COMMAND ${CMAKE_C_COMPILER} -std=c11 -fsyntax-only -Wall -Werror -D_POSIX_C_SOURCE=200809L
                   -I${PROJECT_SOURCE_DIR}/src/include -I${PROJECT_BINARY_DIR}/include -I${PROJECT_SOURCE_DIR}/src/out
                   -I${PROJECT_SOURCE_DIR}/src/base -I${SINEW_PUBLIC_ONLY_DIR} ${PROJECT_SOURCE_DIR}/src/api/${f}.c)
endforeach()

# cmake --install to a fresh prefix, and a C program built against it alone (pkg-config). Not
# in the sanitizer build, whose library needs the sanitizer runtimes in every program.
if(NOT SINEW_SANITIZE)
  add_test(NAME install_prefix COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh ${PROJECT_BINARY_DIR})
  # sinew bench: the sinew-bench beside sinew, in the build tree and in an install
  add_test(NAME bench_launcher COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/bench_test.sh ${PROJECT_BINARY_DIR})
  # pip install ./src/python into a fresh virtual environment (needs python3-venv)
  if(EXISTS /usr/bin/python3)
    add_test(NAME install_pip COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/pip_test.sh ${PROJECT_BINARY_DIR})
    set_tests_properties(install_pip PROPERTIES TIMEOUT 300)
  endif()
endif()

# the Python package (tests/python, pytest) against this build's library and command. Not
# under SINEW_SANITIZE: a library built with -fsanitize=address cannot be loaded into
# /usr/bin/python3 without LD_PRELOAD of libasan (and ASan then reports CPython's own leaks).
if(NOT SINEW_SANITIZE)
  find_program(SINEW_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(SINEW_PYTHON3)
    add_test(NAME python_tests COMMAND ${SINEW_PYTHON3} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties(python_tests PROPERTIES
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;SINEW_ROOT=${PROJECT_SOURCE_DIR};SINEW_BIN=$<TARGET_FILE:sinew_cli>"
      TIMEOUT 600)
  endif()
endif()
