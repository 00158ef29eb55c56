# Fuzzing of tuberflow's readers (issue 17): libFuzzer harnesses built with clang and ASan/UBSan,
# a separate project (its own compiler and flags; run by tests/fuzz/run_fuzz.sh, which the test
# suite calls): the .prm reader, CSV (measurements, RSM tables), STL, checkpoints.
cmake_minimum_required(VERSION 3.18)
project(tuberflow_fuzz C CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(MPI REQUIRED COMPONENTS CXX)
set(HDF5_PREFER_PARALLEL TRUE)
find_package(HDF5 REQUIRED COMPONENTS C)
set(ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../..)
set(SAN -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
file(GLOB DEM_SOURCES ${ROOT}/dem/src/*.cc)
add_library(fuzzed_readers STATIC ${DEM_SOURCES}
  ${ROOT}/apps/util/src/csv.cc ${ROOT}/apps/util/src/prm_reader.cc ${ROOT}/apps/util/src/text.cc
  ${ROOT}/apps/validate/src/measurement_csv.cc ${ROOT}/apps/validate/src/validation.cc
  ${ROOT}/apps/rsm/src/csv_table.cc)
target_include_directories(fuzzed_readers PUBLIC ${ROOT}/dem/include ${ROOT}/apps/util/include
                           ${ROOT}/apps/validate/include ${ROOT}/apps/rsm/include ${ROOT}/apps
                           ${ROOT}/fem/include) # fem/input_error.h only: free of deal.II
target_include_directories(fuzzed_readers SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_compile_options(fuzzed_readers PUBLIC -g -O1 ${SAN} -fsanitize=fuzzer-no-link)
target_link_libraries(fuzzed_readers PUBLIC MPI::MPI_CXX ${HDF5_C_LIBRARIES})
foreach(reader prm csv stl checkpoint)
  add_executable(fuzz_${reader} fuzz_${reader}.cc)
  target_link_libraries(fuzz_${reader} PRIVATE fuzzed_readers)
  target_link_options(fuzz_${reader} PRIVATE ${SAN} -fsanitize=fuzzer)
endforeach()
