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

include(GNUInstallDirs)
find_package(PkgConfig REQUIRED)
pkg_check_modules(XML2 REQUIRED IMPORTED_TARGET libxml-2.0)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)           # Debian: double precision
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)     # exports the gl* symbols too
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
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
  src/vm/vm_step.c
  src/vm/vm_fastmath.c
  src/vm/spindle.c)
target_include_directories(sinew PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src/vm>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/sinew>)
target_link_libraries(sinew PRIVATE m)
if(CMAKE_C_COMPILER_ID STREQUAL "GNU")
  # the core's loops run over a muscle's 1-4 units or groups: -O3's vectorised versions of
  # them (alias checks, peeled ends) cost more than they save (callgrind: 3 % of a limb step)
  target_compile_options(sinew PRIVATE -fvect-cost-model=very-cheap)
endif()
set_target_properties(sinew PROPERTIES PUBLIC_HEADER "src/vm/vm.h;src/vm/spindle.h" POSITION_INDEPENDENT_CODE ON)

# file formats: muscle and fibre-type XML (libxml2), CSV in and out
add_library(sinew_io STATIC
  src/base/diag.c
  src/load/xml_util.c
  src/load/muscle_load.c
  src/out/csv_read.c
  src/out/csv_write.c
  src/out/stage.c
  src/run/muscle_run.c)
target_include_directories(sinew_io PUBLIC src/base src/load src/out src/run)
target_link_libraries(sinew_io PUBLIC sinew PkgConfig::XML2 PRIVATE m)
target_compile_definitions(sinew_io PUBLIC _POSIX_C_SOURCE=200809L)

# limb models and paths (kinematics, no dynamics), and the ODE bridge
add_library(sinew_limb STATIC src/limb/limb_load.c src/limb/limb_kin.c src/run/limb_inputs.c)
target_include_directories(sinew_limb PUBLIC src/limb)
target_link_libraries(sinew_limb PUBLIC sinew_io sinew PRIVATE m)
add_library(sinew_sim STATIC src/sim/sim.c)
target_include_directories(sinew_sim PUBLIC src/sim)
target_link_libraries(sinew_sim PUBLIC sinew_limb PRIVATE PkgConfig::ODE m)   # ODE stays behind sim.h

# off-screen frames (OSMesa), PNG (libpng), movies (an ffmpeg pipe)
add_library(sinew_render STATIC src/render/render.c src/render/render_io.c src/render/text.c src/render/plot.c)
target_include_directories(sinew_render PUBLIC src/render)
target_link_libraries(sinew_render PUBLIC sinew_limb PRIVATE PkgConfig::OSMESA PkgConfig::PNG m)

add_executable(sinew_cli
  src/cli/main.c
  src/cli/cmd_muscle.c
  src/cli/cmd_bench.c
  src/cli/cmd_run.c
  src/cli/cmd_moment_arms.c
  src/cli/cli_args.c
  src/cli/cmd_still.c
  src/cli/cmd_spindle.c)
set_target_properties(sinew_cli PROPERTIES OUTPUT_NAME sinew)
target_include_directories(sinew_cli PRIVATE src/cli)
target_compile_definitions(sinew_cli PRIVATE SINEW_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  SINEW_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/sinew" SINEW_VERSION="${PROJECT_VERSION}")
target_link_libraries(sinew_cli PRIVATE sinew_render sinew_sim sinew_limb sinew_io sinew m)

install(TARGETS sinew sinew_cli
  EXPORT sinewTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  PUBLIC_HEADER DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/sinew)
install(DIRECTORY muscles/ DESTINATION ${CMAKE_INSTALL_DATADIR}/sinew/muscles)
install(DIRECTORY limbs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/sinew/limbs)
install(FILES renders/planar_arm.cam renders/cat_hindlimb.cam DESTINATION ${CMAKE_INSTALL_DATADIR}/sinew/renders)
# relocatable: the prefix is found from the .pc file's own place
file(RELATIVE_PATH SINEW_PC_TO_PREFIX "${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig" "${CMAKE_INSTALL_PREFIX}")
configure_file(src/sinew.pc.in ${CMAKE_CURRENT_BINARY_DIR}/sinew.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/sinew.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

enable_testing()
if(CMOCKA_FOUND)
  add_subdirectory(tests)
else()
  message(WARNING "cmocka not found: tests are not built (apt-get install libcmocka-dev)")
endif()
