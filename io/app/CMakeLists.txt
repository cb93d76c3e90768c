# The application: the command line, a run and its checkpoints, sweeps (threaded and MPI),
# convergence studies, reports, progress and signals. Uses the formats of io/.
add_library(wetbed_app STATIC
  convergence.cpp
  folder_lock.cpp
  interrupt.cpp
  progress.cpp
  report.cpp
  runner.cpp
  sweep.cpp)
target_link_libraries(wetbed_app PUBLIC wetbed_io CLI11::CLI11 wetbed_flags)

add_executable(wetbed main.cpp)
target_link_libraries(wetbed PRIVATE wetbed_app)
set_target_properties(wetbed PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# MPI sweeps (sweep_mpi.cpp): on when OpenMPI (or another MPI) is found.
if(WETBED_MPI)
  if(MPI_CXX_FOUND)
    target_sources(wetbed_app PRIVATE sweep_mpi.cpp)
    target_link_libraries(wetbed_app PUBLIC MPI::MPI_CXX)
    target_compile_definitions(wetbed_app PUBLIC WETBED_HAVE_MPI=1)
    message(STATUS "wetbed: MPI sweeps on (${MPIEXEC_EXECUTABLE})")
  else()
    message(STATUS "wetbed: MPI not found, MPI sweeps off")
  endif()
endif()
