# Pure physics: header-only inline functions of plain values. No state, no I/O, no threads.
add_library(wetbed_kernels INTERFACE)
target_include_directories(wetbed_kernels INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(wetbed_kernels INTERFACE Eigen3::Eigen wetbed_flags)
