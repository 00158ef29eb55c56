# apps/util/: the utilities every part of apps/ shares (no DEM, no deal.II): the .prm reader, JSON
# (nlohmann-json with our layout), the CSV reader, Nelder-Mead, text helpers, the process runner,
# the command-line conventions (util/command.h) and the project's one InputError
# (fem/include/fem/input_error.h, deal.II-free; the only header of fem/ that apps/ may include:
# the include directory below is for that header alone).
find_package(nlohmann_json 3 REQUIRED)
add_library(tuberflow_util STATIC
  src/csv.cc
  src/json.cc
  src/nelder_mead.cc
  src/prm_reader.cc
  src/process.cc
  src/text.cc)
target_include_directories(tuberflow_util PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/fem/include)
target_link_libraries(tuberflow_util PUBLIC nlohmann_json::nlohmann_json MPI::MPI_CXX)
target_compile_features(tuberflow_util PUBLIC cxx_std_17)
target_compile_options(tuberflow_util PRIVATE ${TUBERFLOW_WARNINGS})
