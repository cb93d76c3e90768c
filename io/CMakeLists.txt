# The formats: case files, run files (HDF5, XDMF, JSON), checkpoints. The application that
# drives them (the command line, runs, sweeps, progress) is io/app/.
add_library(wetbed_io STATIC
  analysis_output.cpp
  case_file.cpp
  case_reader.cpp
  case_sections.cpp
  case_steps.cpp
  checkpoint.cpp
  engine_identity.cpp
  hdf5.cpp
  initial_state.cpp
  run_output.cpp
  text_file.cpp
  toml_text.cpp
  xdmf.cpp)
target_include_directories(wetbed_io PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(wetbed_io PUBLIC WETBED_VERSION="${PROJECT_VERSION}"
  WETBED_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(wetbed_io PUBLIC wetbed_engine tomlplusplus::tomlplusplus fmt::fmt
  spdlog::spdlog HDF5::HDF5 nlohmann_json::nlohmann_json wetbed_flags)

add_subdirectory(app)
