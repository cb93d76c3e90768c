# State and the step loop. Uses kernels/ only; never touches files or the terminal.
add_library(wetbed_engine STATIC
  analysis.cpp
  bed_analysis.cpp
  cell_grid.cpp
  gas_coupling.cpp
  gas_solver.cpp
  packing.cpp
  pair_list.cpp
  pair_table.cpp
  particle_store.cpp
  simulation.cpp
  simulation_forces.cpp
  simulation_state.cpp
  sparse_spd.cpp)
target_include_directories(wetbed_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(wetbed_engine PUBLIC wetbed_kernels TBB::tbb wetbed_flags)
# GCC 12 reports a false -Wmaybe-uninitialized inside its own AVX-512 intrinsics when it
# inlines Eigen's sparse solvers (-march=native); the warning is about the compiler's
# header, not our code, so it is off for the one file that instantiates those solvers.
set_source_files_properties(sparse_spd.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
