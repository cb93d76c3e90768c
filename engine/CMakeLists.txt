# State and the step loop. Uses kernels/ only; never touches files or the terminal.
add_library(wetbed_engine STATIC
  cell_grid.cpp
  packing.cpp
  pair_list.cpp
  pair_table.cpp
  particle_store.cpp
  simulation.cpp)
target_include_directories(wetbed_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(wetbed_engine PUBLIC wetbed_kernels TBB::tbb wetbed_flags)
