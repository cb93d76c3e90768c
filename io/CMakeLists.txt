# The outer ring: case files, output files, the command line, progress and logging.
add_library(wetbed_io STATIC
  analysis_output.cpp
  case_file.cpp
  case_reader.cpp
  checkpoint.cpp
  convergence.cpp
  engine_identity.cpp
  folder_lock.cpp
  hdf5.cpp
  initial_state.cpp
  interrupt.cpp
  progress.cpp
  report.cpp
  run_output.cpp
  runner.cpp
  text_file.cpp
  sweep.cpp
  xdmf.cpp)
target_include_directories(wetbed_io PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(wetbed_io PUBLIC WETBED_VERSION="${PROJECT_VERSION}"
  WETBED_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(wetbed_io PUBLIC wetbed_engine tomlplusplus::tomlplusplus fmt::fmt
  spdlog::spdlog HDF5::HDF5 CLI11::CLI11 nlohmann_json::nlohmann_json wetbed_flags)

add_executable(wetbed main.cpp)
target_link_libraries(wetbed PRIVATE wetbed_io)
set_target_properties(wetbed PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# MPI sweeps (io/sweep_mpi.cpp): on when OpenMPI (or another MPI) is found.
if(WETBED_MPI)
  if(MPI_CXX_FOUND)
    target_sources(wetbed_io PRIVATE sweep_mpi.cpp)
    target_link_libraries(wetbed_io PUBLIC MPI::MPI_CXX)
    target_compile_definitions(wetbed_io PUBLIC WETBED_HAVE_MPI=1)
    message(STATUS "wetbed: MPI sweeps on (${MPIEXEC_EXECUTABLE})")
  else()
    message(STATUS "wetbed: MPI not found, MPI sweeps off")
  endif()
endif()
