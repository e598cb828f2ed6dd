cmake_minimum_required(VERSION 3.20)
project(sinew VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "build type" FORCE)
endif()

option(SINEW_WERROR "treat warnings as errors" OFF)
option(SINEW_SANITIZE "build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# OFF: the muscle core without its lane steps (no SINEW_VM_LANES, no vector-extension sources),
# the plain C path alone, as a compiler without GCC's vector extensions builds it
option(SINEW_LANES "compile the muscle core's lane (SIMD) paths" ON)

include(GNUInstallDirs)
find_package(PkgConfig REQUIRED)
pkg_check_modules(XML2 REQUIRED IMPORTED_TARGET libxml-2.0)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)           # Debian: double precision
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)     # exports the gl* symbols too
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
# run.h5 (--format h5): Debian's serial libhdf5 (libhdf5-dev) names its .pc hdf5-serial, others hdf5
pkg_search_module(HDF5 REQUIRED IMPORTED_TARGET hdf5 hdf5-serial)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)   # text and overlays on frames, the plots
pkg_check_modules(CMOCKA IMPORTED_TARGET cmocka)   # Debian ships no CMake config for cmocka

# same floating-point results at every optimisation level: no fused multiply-add contraction
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -ffp-contract=off)
if(SINEW_WERROR)
  add_compile_options(-Werror)
endif()
if(SINEW_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# the muscle core: C11 and libm only, so any simulator can link it (installed as libsinew)
add_library(sinew
  src/vm/vm_curves.c
  src/vm/vm_model.c
  src/vm/vm_data.c
  src/vm/vm_paths.c
  src/vm/vm_step_w1.c
  src/vm/spindle_lanes_w1.c
  src/vm/vm_fastmath.c
  src/vm/spindle.c)
# the lane steps (src/vm/vm_lanes.h): vector-extension C, one object per instruction set,
# chosen at run time by CPU (vm_paths.c); one lane (the scalar path) is built everywhere, so a build runs on any x86-64 and uses what it has
if(SINEW_LANES AND CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  target_sources(sinew PRIVATE src/vm/vm_step_w2.c src/vm/spindle_lanes_w2.c)
  target_compile_definitions(sinew PRIVATE SINEW_VM_LANES)
  include(CheckCCompilerFlag)
  check_c_compiler_flag(-mavx2 SINEW_HAVE_MAVX2)
  check_c_compiler_flag(-mavx512f SINEW_HAVE_MAVX512F)
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND SINEW_HAVE_MAVX2 AND SINEW_HAVE_MAVX512F)
    target_sources(sinew PRIVATE src/vm/vm_step_avx2.c src/vm/vm_step_avx2x8.c src/vm/vm_step_avx512.c src/vm/vm_step_avx2x2.c)
    # the spindles' lane steps (src/vm/spindle_lanes.h), the same instruction sets and options
    target_sources(sinew PRIVATE src/vm/spindle_lanes_avx2.c src/vm/spindle_lanes_avx2x2.c src/vm/spindle_lanes_avx2x8.c src/vm/spindle_lanes_avx512.c)
    target_compile_definitions(sinew PRIVATE SINEW_VM_X86_PATHS)
    set(SINEW_X86_PATHS ON)   # for the path tests (tests/CMakeLists.txt)
    # -mavx2 without -mfma: and -ffp-contract=off above, so no path fuses a multiply-add
    set_source_files_properties(src/vm/vm_step_avx2.c src/vm/vm_step_avx2x2.c src/vm/spindle_lanes_avx2.c src/vm/spindle_lanes_avx2x2.c PROPERTIES COMPILE_OPTIONS "-mavx2")
    # eight-lane vectors on AVX2 are two registers; GCC notes that their ABI differs from
    # AVX-512's, which matters only across calls, and the lane steps inline every helper
    set_source_files_properties(src/vm/vm_step_avx2x8.c src/vm/spindle_lanes_avx2x8.c PROPERTIES COMPILE_OPTIONS "-mavx2;-Wno-psabi")
    set_source_files_properties(src/vm/vm_step_avx512.c PROPERTIES COMPILE_OPTIONS "-mavx512f")
    set_source_files_properties(src/vm/spindle_lanes_avx512.c PROPERTIES COMPILE_OPTIONS "-mavx512f")
  endif()
endif()
# its own folder privately; the public headers, <sinew/vm.h> and <sinew/spindle.h>, for programs
target_include_directories(sinew PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/vm ${CMAKE_CURRENT_SOURCE_DIR}/src/include/sinew)
target_include_directories(sinew PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(sinew PRIVATE m)
if(CMAKE_C_COMPILER_ID STREQUAL "GNU")
  # the core's loops run over a muscle's 1-4 units or groups: -O3's vectorised versions of
  # them (alias checks, peeled ends) cost more than they save (callgrind: 3 % of a limb step)
  target_compile_options(sinew PRIVATE -fvect-cost-model=very-cheap)
  # it is compiled position-independent for the shared library: calls between its own exported
  # functions (vm_energy_rate_per_kg, gto_step, spindle_step from vm_afferents_step) may then
  # be inlined, as in libsinew-sim
  target_compile_options(sinew PRIVATE -fno-semantic-interposition)
endif()
# hidden: only what vm.h and spindle.h declare is visible to a shared object that links it
set_target_properties(sinew PROPERTIES PUBLIC_HEADER "src/include/sinew/vm.h;src/include/sinew/spindle.h"
                                       POSITION_INDEPENDENT_CODE ON C_VISIBILITY_PRESET hidden)

# the simulator: limb files, paths, the ODE bridge, schedules and reflexes, recorders,
# frames and movies, and the public API (src/include/sinew/sinew.h), as one shared library
# libsinew-sim that the Python package and C programs use. It is built from layers, bottom
# first; each is an OBJECT target compiled with its own folder, the folders of the layers below
# it and the public headers on its include path, so a file that includes the header of a layer
# above its own fails to compile (tests/CMakeLists.txt: layer_include_*, layer_upward_*). The order is the include graph's:
# run includes limb.h, import (the OpenSim importer) load's, out's and limb.h (--planar's fit
# loads the models it writes), and import, run, sim and render include nothing of one another's.
set(SINEW_LAYERS base load out limb import run sim render api)
# the public headers; src/include/sinew too, as the layers write "vm.h" and "spindle.h"
set(SINEW_PUBLIC_INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/src/include ${CMAKE_CURRENT_BINARY_DIR}/include
    ${CMAKE_CURRENT_SOURCE_DIR}/src/include/sinew)
set(SINEW_SIM_DEPS PkgConfig::XML2 PkgConfig::ODE PkgConfig::OSMESA PkgConfig::PNG PkgConfig::HDF5 PkgConfig::CAIRO)
set(SINEW_LAYER_INCLUDES "")
set(SINEW_LAYER_OBJECTS "")
foreach(layer IN LISTS SINEW_LAYERS)
  list(APPEND SINEW_LAYER_INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/src/${layer})
  file(GLOB layer_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${layer}/*.c)
  add_library(sinew_layer_${layer} OBJECT ${layer_sources})
  target_include_directories(sinew_layer_${layer} PRIVATE ${SINEW_LAYER_INCLUDES} ${SINEW_PUBLIC_INCLUDES})
  # POSIX.1-2008 for the library's own sources (strdup, fileno, clock_gettime), not imposed on programs
  target_compile_definitions(sinew_layer_${layer} PRIVATE _POSIX_C_SOURCE=200809L)
  # the other libraries' headers (their include paths only: the objects are linked below)
  target_link_libraries(sinew_layer_${layer} PRIVATE ${SINEW_SIM_DEPS})
  # only the functions sinew.h marks SINEW_API leave the shared library
  set_target_properties(sinew_layer_${layer} PROPERTIES POSITION_INDEPENDENT_CODE ON C_VISIBILITY_PRESET hidden)
  if(CMAKE_C_COMPILER_ID STREQUAL "GNU")
    # calls inside the library (the step's hot path) go direct, not through the PLT
    target_compile_options(sinew_layer_${layer} PRIVATE -fno-semantic-interposition)
  endif()
  list(APPEND SINEW_LAYER_OBJECTS $<TARGET_OBJECTS:sinew_layer_${layer}>)
endforeach()
# sinew/version.h: the headers' version, which sinew_check_header compares with the library's
configure_file(src/include/sinew/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/include/sinew/version.h @ONLY)
find_package(Threads REQUIRED)
add_library(sinew_sim SHARED ${SINEW_LAYER_OBJECTS})
set_target_properties(sinew_sim PROPERTIES OUTPUT_NAME sinew-sim VERSION ${PROJECT_VERSION} SOVERSION 0
                                           PUBLIC_HEADER "src/include/sinew/sinew.h;src/include/sinew/units.h;${CMAKE_CURRENT_BINARY_DIR}/include/sinew/version.h"
                                           INSTALL_RPATH "$ORIGIN")
target_include_directories(sinew_sim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# the libsinew objects the layers call are linked in, but their vm_/spindle_/gto_ functions are
# not exported again from libsinew-sim (a program that calls them links libsinew, as the exported
# target and sinew-sim.pc do)
target_link_libraries(sinew_sim PUBLIC sinew PRIVATE ${SINEW_SIM_DEPS} Threads::Threads m)
target_link_options(sinew_sim PRIVATE -Wl,--exclude-libs,libsinew.a)
# the same objects as a static library, with every layer's headers, for the programs that still
# reach into the layers (the command, the tests of internals): not installed
add_library(sinew_sim_internal STATIC ${SINEW_LAYER_OBJECTS})
target_include_directories(sinew_sim_internal PUBLIC ${SINEW_LAYER_INCLUDES} ${SINEW_PUBLIC_INCLUDES})
target_link_libraries(sinew_sim_internal PUBLIC sinew ${SINEW_SIM_DEPS} Threads::Threads m)

add_executable(sinew_cli
  src/cli/main.c
  src/cli/cmd_muscle.c
  src/cli/cmd_bench.c
  src/cli/cmd_run.c
  src/cli/cmd_moment_arms.c
  src/cli/cli_args.c
  src/cli/cmd_still.c
  src/cli/cmd_spindle.c
  src/cli/cmd_sweep.c
  src/cli/cmd_hold.c
  src/cli/cmd_import_osim.c
  src/cli/cli_data.c)
set_target_properties(sinew_cli PROPERTIES OUTPUT_NAME sinew INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
target_include_directories(sinew_cli PRIVATE src/cli)
target_compile_definitions(sinew_cli PRIVATE _POSIX_C_SOURCE=200809L SINEW_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  SINEW_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/sinew" SINEW_VERSION="${PROJECT_VERSION}")
# the command is option parsing and public calls: it links libsinew-sim (and libsinew for the
# muscle core's vm_path_* names), as any program would
target_link_libraries(sinew_cli PRIVATE sinew_sim sinew m)

# sinew-bench, the program `sinew bench` runs (src/bench/CMakeLists.txt)
add_subdirectory(src/bench)

install(TARGETS sinew sinew_sim
  EXPORT sinewTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  PUBLIC_HEADER DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/sinew)
install(TARGETS sinew_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# find_package(sinew-sim): the imported targets sinew::sinew-sim (include/, libsinew linked)
# and sinew::sinew (the muscle core alone)
set_target_properties(sinew_sim PROPERTIES EXPORT_NAME sinew-sim)
set(SINEW_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/sinew-sim)
install(EXPORT sinewTargets NAMESPACE sinew:: FILE sinew-simTargets.cmake DESTINATION ${SINEW_CMAKE_DIR})
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/sinew-simConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/sinew-simConfig.cmake
  INSTALL_DESTINATION ${SINEW_CMAKE_DIR})
# 0.x: a minor version may change the ABI (sinew_abi_check), so only the same minor is compatible
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/sinew-simConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/sinew-simConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/sinew-simConfigVersion.cmake
        DESTINATION ${SINEW_CMAKE_DIR})
install(DIRECTORY muscles/ DESTINATION ${CMAKE_INSTALL_DATADIR}/sinew/muscles)
install(DIRECTORY limbs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/sinew/limbs)
install(FILES renders/planar_arm.cam renders/cat_hindlimb.cam renders/cat_hindlimb_ground.cam DESTINATION ${CMAKE_INSTALL_DATADIR}/sinew/renders)
# relocatable: the prefix is found from the .pc file's own place
file(RELATIVE_PATH SINEW_PC_TO_PREFIX "${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig" "${CMAKE_INSTALL_PREFIX}")
configure_file(src/sinew.pc.in ${CMAKE_CURRENT_BINARY_DIR}/sinew.pc @ONLY)
configure_file(src/sinew-sim.pc.in ${CMAKE_CURRENT_BINARY_DIR}/sinew-sim.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/sinew.pc ${CMAKE_CURRENT_BINARY_DIR}/sinew-sim.pc
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# the Python package: build/python/sinew beside the library it loads. cmake --install puts it
# where the target interpreter (SINEW_PYTHON3, Debian's /usr/bin/python3 by default) looks for
# packages of the install prefix (/usr/local -> /usr/local/lib/python3.X/dist-packages), with
# the path of the installed library; SINEW_PY_INSTALL_DIR (relative to the prefix) overrides it.
file(GLOB SINEW_PY_FILES RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/src/python/sinew
     CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/python/sinew/*.py)
set(SINEW_PY_OUT ${CMAKE_CURRENT_BINARY_DIR}/python/sinew)
foreach(f ${SINEW_PY_FILES})
  configure_file(src/python/sinew/${f} ${SINEW_PY_OUT}/${f} COPYONLY)
endforeach()
add_custom_command(TARGET sinew_sim POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different $<TARGET_FILE:sinew_sim> ${SINEW_PY_OUT}/libsinew-sim.so)
find_program(SINEW_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
set(SINEW_PY_INSTALL_DIR "" CACHE STRING "where cmake --install puts the Python package, relative to the prefix (empty: the interpreter's)")
install(CODE "set(SINEW_INSTALL_LIBDIR \"${CMAKE_INSTALL_LIBDIR}\")
set(SINEW_PY_INSTALL_DIR \"${SINEW_PY_INSTALL_DIR}\")
set(SINEW_PYTHON3 \"${SINEW_PYTHON3}\")
set(SINEW_PY_SRC \"${CMAKE_CURRENT_SOURCE_DIR}/src/python/sinew\")
set(SINEW_PY_FILES \"${SINEW_PY_FILES}\")")
install(SCRIPT src/python/install_paths.cmake)

enable_testing()
if(CMOCKA_FOUND)
  add_subdirectory(tests)
else()
  message(WARNING "cmocka not found: tests are not built (apt-get install libcmocka-dev)")
endif()
