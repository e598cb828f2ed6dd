# sinew-bench: the throughput figures behind `sinew bench` (which runs the sinew-bench beside
# it). It times the internal layers (muscle-core paths, sim steps, the renderer), so it sees
# their headers; built into the build tree's top folder beside sinew, installed beside it.
add_executable(sinew_bench sinew_bench.c ${PROJECT_SOURCE_DIR}/src/cli/cli_data.c)
target_include_directories(sinew_bench PRIVATE ${PROJECT_SOURCE_DIR}/src/cli)
set_target_properties(sinew_bench PROPERTIES OUTPUT_NAME sinew-bench RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}
                                             INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
target_compile_definitions(sinew_bench PRIVATE _POSIX_C_SOURCE=200809L SINEW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SINEW_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/sinew")
# the layers' objects, statically: libsinew-sim.so exports the public API alone
target_link_libraries(sinew_bench PRIVATE sinew_sim_internal sinew m)
# `sinew bench` needs it: building sinew builds it
add_dependencies(sinew_cli sinew_bench)
install(TARGETS sinew_bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
