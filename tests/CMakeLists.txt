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
sinew_test(test_vm_recruit sinew_io)
sinew_test(test_vm_dynamics sinew_io)
sinew_test(test_vm_stepsize sinew_io)
sinew_test(test_load_errors sinew_io)
sinew_test(test_cli_muscle sinew_io)
add_dependencies(test_cli_muscle sinew_cli)
sinew_test(test_limb_arm sinew_limb)
sinew_test(test_limb_cat sinew_limb)
sinew_test(test_limb_errors sinew_limb)
sinew_test(test_sim_mechanics sinew_sim)
sinew_test(test_cli_run sinew_sim)
add_dependencies(test_cli_run sinew_cli)
