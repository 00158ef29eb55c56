# tuberflow — coupled DEM–FEM for potato harvesting machines.
cmake_minimum_required(VERSION 3.13)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}" CACHE STRING "")
  set(CMAKE_C_COMPILER_LAUNCHER "${CCACHE_PROGRAM}" CACHE STRING "")
endif()

# deal.II brings MPI, PETSc, p4est, METIS, HDF5; we use its target-setup macro only for the
# libraries that need deal.II (fem/, coupling/, the parameter layer in apps/).
find_package(deal.II 9.4 REQUIRED HINTS ${DEAL_II_DIR} $ENV{DEAL_II_DIR})
deal_ii_initialize_cached_variables()

project(tuberflow LANGUAGES CXX C)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(MPI REQUIRED COMPONENTS C CXX)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
set(HDF5_PREFER_PARALLEL TRUE)
find_package(HDF5 REQUIRED COMPONENTS C)
if(NOT HDF5_IS_PARALLEL)
  message(FATAL_ERROR "tuberflow needs a parallel (MPI) HDF5, e.g. Debian's libhdf5-openmpi-dev")
endif()

option(TUBERFLOW_BUILD_TESTS "Build the ctest suites" ON)
option(TUBERFLOW_WITH_FEM "Build the deal.II finite-element library fem/ and its subcommand" ON)

# Flags for our own targets. deal_ii_initialize_cached_variables() empties CMAKE_CXX_FLAGS_RELEASE
# (deal.II's macro adds its flags only to targets set up with deal_ii_setup_target), so the DEM
# library states its optimisation level itself.
# TUBERFLOW_NATIVE: the machine's instruction set, without contracting a * b + c into fused
# multiply-adds. GCC contracts by default with -march=native wherever it sees fit, so the same
# expression at two places (a pair seen from either rank, a step after a restart) rounds
# differently: 6 bitwise rank and restart tests failed that way (all pass with the contraction
# off). A native build is bitwise the same across ranks and restarts, not bitwise the default
# build (README, "Native build").
option(TUBERFLOW_NATIVE "Optimise for this machine's CPU (-march=native -ffp-contract=off)" OFF)
set(TUBERFLOW_WARNINGS -Wall -Wextra
    $<$<CONFIG:Release>:-O3 -DNDEBUG> $<$<CONFIG:Debug>:-O0 -g>)
if(TUBERFLOW_NATIVE)
  list(APPEND TUBERFLOW_WARNINGS -march=native -ffp-contract=off)
endif()

# Sanitizers for every target of this project (libraries, executables, tests; not the prebuilt
# libraries they link): TUBERFLOW_SANITIZE=address,undefined compiles and links with
# -fsanitize=<value> -fno-omit-frame-pointer -fno-sanitize-recover=all (a finding aborts the
# program, so a test fails on it). Empty (the default): no sanitizer. tests/sanitize/ runs the unit
# tests in such a build.
set(TUBERFLOW_SANITIZE "" CACHE STRING "Sanitizers for all project targets, e.g. address,undefined (empty: none)")
if(TUBERFLOW_SANITIZE)
  set(sanitize_flags -fsanitize=${TUBERFLOW_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_compile_options(${sanitize_flags})
  add_link_options(${sanitize_flags})
endif()

add_subdirectory(dem)
if(TUBERFLOW_WITH_FEM)
  add_subdirectory(fem)
endif()
add_subdirectory(coupling)
add_subdirectory(apps)

if(TUBERFLOW_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
