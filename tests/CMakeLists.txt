# one executable per test file, one ctest entry each (tests/<name>.c). LINK is the code it
# tests: api links libsinew-sim.so, so it sees the exported public API alone (the Python
# package's view); internal links the same objects as a static library with every layer's
# headers (sinew_sim_internal), for the tests of the layers and of the muscle core.
function(sinew_test name link)
  if(link STREQUAL "api")
    add_executable(${name} ${name}.c test_support.c)
    target_link_libraries(${name} PRIVATE sinew_sim ${ARGN} PkgConfig::CMOCKA m)
  elseif(link STREQUAL "internal")
    add_executable(${name} ${name}.c test_support.c test_support_core.c)
    target_compile_definitions(${name} PRIVATE SINEW_TEST_INTERNAL)
    target_link_libraries(${name} PRIVATE sinew_sim_internal ${ARGN} PkgConfig::CMOCKA m)
  else()
    message(FATAL_ERROR "sinew_test(${name} ${link}): api or internal")
  endif()
  target_compile_definitions(${name} PRIVATE _POSIX_C_SOURCE=200809L
    TESTS_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    SINEW_ROOT="${PROJECT_SOURCE_DIR}"
    SINEW_BIN="$<TARGET_FILE:sinew_cli>")
  add_test(NAME ${name} COMMAND ${name})
endfunction()

sinew_test(test_vm_curves internal)
# the curves of the core's own header (vm_internal.h)
target_include_directories(test_vm_curves PRIVATE ${PROJECT_SOURCE_DIR}/src/vm)
sinew_test(test_spindle internal)
sinew_test(test_spindle_rest internal)
add_dependencies(test_spindle_rest sinew_cli)
sinew_test(test_vm_recruit internal)
sinew_test(test_vm_dynamics internal)
sinew_test(test_vm_stepsize internal)
sinew_test(test_vm_paths internal)
add_dependencies(test_vm_paths sinew_cli)
sinew_test(test_spindle_paths internal)
# the paths this build compiled (CMakeLists.txt: SINEW_LANES, the x86 ones), which the path
# tests expect to find, with the CPU's features
foreach(t test_vm_paths test_spindle_paths)
  if(SINEW_LANES AND CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_definitions(${t} PRIVATE SINEW_VM_LANES)
  endif()
  if(SINEW_X86_PATHS)
    target_compile_definitions(${t} PRIVATE SINEW_VM_X86_PATHS)
  endif()
endforeach()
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
sinew_test(test_load_errors internal)
sinew_test(test_cli_muscle internal)
add_dependencies(test_cli_muscle sinew_cli)
sinew_test(test_limb_arm internal)
sinew_test(test_limb_cat internal)
sinew_test(test_limb_errors internal)
sinew_test(test_import_osim internal)
sinew_test(test_wrap_ellipsoid internal)
sinew_test(test_camera_errors internal)
sinew_test(test_sim_mechanics internal)
target_link_libraries(test_sim_mechanics PRIVATE PkgConfig::ODE)
sinew_test(test_cli_run internal)
add_dependencies(test_cli_run sinew_cli)
sinew_test(test_render internal)
target_link_libraries(test_render PRIVATE PkgConfig::PNG)
add_dependencies(test_render sinew_cli)
sinew_test(test_render_ground internal)
target_link_libraries(test_render_ground PRIVATE PkgConfig::PNG)
add_dependencies(test_render_ground sinew_cli)
sinew_test(test_api internal)
target_link_libraries(test_api PRIVATE Threads::Threads)
add_dependencies(test_api sinew_cli)
sinew_test(test_hold internal)
sinew_test(test_ground internal)
add_dependencies(test_ground sinew_cli)
add_dependencies(test_hold sinew_cli)
sinew_test(test_renderer api)
add_dependencies(test_renderer sinew_cli)
sinew_test(test_version api)
sinew_test(test_geometry api)
sinew_test(test_dtoa internal)
sinew_test(test_reflex api)
sinew_test(test_controller internal)
add_dependencies(test_controller sinew_cli)
sinew_test(test_api_hostile api)
target_link_libraries(test_api_hostile PRIVATE Threads::Threads)
add_dependencies(test_api_hostile sinew_cli)
sinew_test(test_sweep internal)
add_dependencies(test_sweep sinew_cli)
sinew_test(test_honest internal)
add_dependencies(test_honest sinew_cli)
sinew_test(test_replay internal)
add_dependencies(test_replay sinew_cli)
sinew_test(test_cat_calibration internal)
add_dependencies(test_cat_calibration sinew_cli)
sinew_test(test_formats internal)
sinew_test(test_writer internal)
target_link_libraries(test_formats PRIVATE PkgConfig::HDF5)
target_link_libraries(test_writer PRIVATE PkgConfig::HDF5)
# the public calls the commands are made of (sinew muscle, spindle, still, moment-arms)
sinew_test(test_cli_api internal)
add_dependencies(test_cli_api sinew_cli)
add_test(NAME cli_public_headers COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_public_headers.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:sinew_cli> $<TARGET_FILE:sinew_sim>)

sinew_test(test_api_experiments internal)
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

# The layers hold (CMakeLists.txt, SINEW_LAYERS): in each layer's include context (its
# target's own include directories) tests/layers/probe.c compiles with the headers of that
# layer and of every layer below it (layer_include_<layer>), and fails to find the header of
# the layer just above (layer_upward_<layer>: passes only on the compiler's "not found").
set(layer_header_base diag.h)
set(layer_header_load xml_util.h)
set(layer_header_out csv.h)
set(layer_header_limb limb.h)
set(layer_header_import osim_import.h)
set(layer_header_run steps.h)
set(layer_header_sim sim.h)
set(layer_header_render render.h)
set(layer_header_api api_internal.h)
set(layer_other_includes "")
foreach(dep IN LISTS SINEW_SIM_DEPS)
  get_target_property(dirs ${dep} INTERFACE_INCLUDE_DIRECTORIES)
  if(dirs)
    foreach(d IN LISTS dirs)
      list(APPEND layer_other_includes -I${d})
    endforeach()
  endif()
endforeach()
set(layer_below_headers "")
set(layer_previous "")
foreach(layer IN LISTS SINEW_LAYERS)
  if(NOT DEFINED layer_header_${layer})
    message(FATAL_ERROR "tests/CMakeLists.txt: name a header of the layer ${layer} (layer_header_${layer})")
  endif()
  set(layer_cc ${CMAKE_C_COMPILER} -std=c11 -fsyntax-only -D_POSIX_C_SOURCE=200809L
     "-I$<JOIN:$<TARGET_PROPERTY:sinew_layer_${layer},INCLUDE_DIRECTORIES>,$<SEMICOLON>-I>" ${layer_other_includes})
  if(layer_previous)
    # the layer below must not see this one's header; its own and its lower layers' it does
    # find first (a broken include path fails on one of those, naming another header)
    set(up ${layer_header_${layer}})
    string(REPLACE "." "\\." up_re ${up})
    set(prev_cc ${CMAKE_C_COMPILER} -std=c11 -fsyntax-only -D_POSIX_C_SOURCE=200809L
       "-I$<JOIN:$<TARGET_PROPERTY:sinew_layer_${layer_previous},INCLUDE_DIRECTORIES>,$<SEMICOLON>-I>" ${layer_other_includes})
    add_test(NAME layer_upward_${layer_previous}
             COMMAND ${prev_cc} ${layer_below_headers} -include ${up} ${CMAKE_CURRENT_SOURCE_DIR}/layers/probe.c
             COMMAND_EXPAND_LISTS)
    # GCC: "sim.h: No such file or directory"; clang: "'sim.h' file not found"
    set_tests_properties(layer_upward_${layer_previous} PROPERTIES
      PASS_REGULAR_EXPRESSION "${up_re}: No such file or directory;'${up_re}' file not found")
  endif()
  list(APPEND layer_below_headers -include ${layer_header_${layer}})
  add_test(NAME layer_include_${layer}
           COMMAND ${layer_cc} ${layer_below_headers} ${CMAKE_CURRENT_SOURCE_DIR}/layers/probe.c
           COMMAND_EXPAND_LISTS)
  set(layer_previous ${layer})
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
