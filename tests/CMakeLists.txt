# one executable per test file, one ctest entry each (tests/<name>.c)
function(sinew_test name)
  add_executable(${name} ${name}.c test_support.c)
  target_link_libraries(${name} PRIVATE ${ARGN} PkgConfig::CMOCKA m)
  target_compile_definitions(${name} PRIVATE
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
sinew_test(test_load_errors sinew_io)
sinew_test(test_cli_muscle sinew_io)
add_dependencies(test_cli_muscle sinew_cli)
sinew_test(test_limb_arm sinew_limb)
sinew_test(test_limb_cat sinew_limb)
sinew_test(test_limb_errors sinew_limb)
sinew_test(test_camera_errors sinew_render)
sinew_test(test_sim_mechanics sinew_sim)
target_link_libraries(test_sim_mechanics PRIVATE PkgConfig::ODE)
sinew_test(test_cli_run sinew_sim)
add_dependencies(test_cli_run sinew_cli)
sinew_test(test_render sinew_render)
target_link_libraries(test_render PRIVATE PkgConfig::PNG)
add_dependencies(test_render sinew_cli)
sinew_test(test_api sinew_sim)
target_link_libraries(test_api PRIVATE Threads::Threads)
add_dependencies(test_api sinew_cli)
sinew_test(test_api_hostile sinew_sim)
target_link_libraries(test_api_hostile PRIVATE Threads::Threads)
add_dependencies(test_api_hostile sinew_cli)
sinew_test(test_sweep sinew_io)
add_dependencies(test_sweep sinew_cli)
sinew_test(test_honest sinew_limb)
add_dependencies(test_honest sinew_cli)
sinew_test(test_replay sinew_io)
add_dependencies(test_replay sinew_cli)

# cmake --install to a fresh prefix, and a C program built against it alone (pkg-config). Not
# in the sanitizer build, whose library needs the sanitizer runtimes in every program.
if(NOT SINEW_SANITIZE)
  add_test(NAME install_prefix COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh ${PROJECT_BINARY_DIR})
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
