# State and the step loop. Uses kernels/ only; never touches files or the terminal.
add_library(wetbed_engine STATIC
  analysis/analysis.cpp
  analysis/bed_analysis.cpp
  dem/cell_grid.cpp
  dem/packing.cpp
  dem/pair_list.cpp
  dem/pair_table.cpp
  gas/gas_coupling.cpp
  gas/band_ldlt.cpp
  gas/gas_solver.cpp
  gas/sparse_spd.cpp
  guards.cpp
  liquid/bridge_table.cpp
  liquid/implicit_lubrication.cpp
  simulation.cpp
  simulation_forces.cpp
  simulation_state.cpp
  state/particle_store.cpp
  time_step.cpp)
target_include_directories(wetbed_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(wetbed_engine PUBLIC wetbed_kernels TBB::tbb wetbed_flags)
# GCC 12 reports a false -Wmaybe-uninitialized inside its own AVX-512 intrinsics when it
# inlines Eigen's sparse solvers (-march=native); the warning is about the compiler's
# header, not our code, so it is off for the one file that instantiates those solvers.
set_source_files_properties(gas/sparse_spd.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
