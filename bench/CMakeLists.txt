# Google Benchmark binaries. Build with the release preset (-O3 -march=native) before
# quoting any number; see README.md "Benchmarks".
add_executable(wetbed_bench dem_bench.cpp settled_bed.cpp)
target_compile_definitions(wetbed_bench PRIVATE WETBED_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(wetbed_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wetbed_bench PRIVATE wetbed_io benchmark::benchmark)
add_executable(wetbed_gas_bench gas_bench.cpp settled_bed.cpp)
target_compile_definitions(wetbed_gas_bench PRIVATE WETBED_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(wetbed_gas_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wetbed_gas_bench PRIVATE wetbed_io benchmark::benchmark)
