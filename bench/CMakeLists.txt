# Google Benchmark binaries. Build with the release preset (-O3 -march=native) before
# quoting any number; see README.md "Benchmarks".
add_executable(wetbed_bench dem_bench.cpp settled_bed.cpp)
target_compile_definitions(wetbed_bench PRIVATE WETBED_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(wetbed_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wetbed_bench PRIVATE wetbed_io benchmark::benchmark)
add_executable(wetbed_gas_bench gas_bench.cpp settled_bed.cpp fluidised_bed.cpp)
target_compile_definitions(wetbed_gas_bench PRIVATE WETBED_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(wetbed_gas_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wetbed_gas_bench PRIVATE wetbed_io benchmark::benchmark)
add_executable(wetbed_protocol_bench protocol_bench.cpp)
target_include_directories(wetbed_protocol_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wetbed_protocol_bench PRIVATE wetbed_io benchmark::benchmark)

# Smoke run in the test suite (label "bench"): every benchmark for one short measurement on
# a bed settled for 5 ms only, so that the benchmarks keep compiling and running. Not a
# speed measurement. The sanitizer preset skips it.
add_test(NAME bench_smoke COMMAND ${CMAKE_COMMAND} -E env WETBED_BENCH_SETTLE_TIME=0.005
         WETBED_BENCH_FLUID_TIME=0.002 WETBED_BENCH_CACHE=${CMAKE_CURRENT_BINARY_DIR}
         sh -c "$<TARGET_FILE:wetbed_bench> --benchmark_min_time=0.01 && $<TARGET_FILE:wetbed_gas_bench> --benchmark_min_time=0.01 && $<TARGET_FILE:wetbed_protocol_bench>")
set_tests_properties(bench_smoke PROPERTIES LABELS bench TIMEOUT 600)
# The sweep-throughput measurement (bench/sweep_throughput.py) on its small bed, a few ms.
if(WETBED_PYTHON)
  add_test(NAME sweep_throughput_smoke COMMAND ${WETBED_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/sweep_throughput.py
           --wetbed $<TARGET_FILE:wetbed> --smoke)
  set_tests_properties(sweep_throughput_smoke PROPERTIES LABELS bench TIMEOUT 300)
  # The interleaved 1- and 2-thread scaling by part (bench/scaling.py), one shortened round.
  add_test(NAME scaling_smoke COMMAND ${CMAKE_COMMAND} -E env WETBED_BENCH_CACHE=${CMAKE_CURRENT_BINARY_DIR}
           ${WETBED_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scaling.py --bench $<TARGET_FILE:wetbed_protocol_bench>
           --smoke --rounds 1)
  set_tests_properties(scaling_smoke PROPERTIES LABELS bench TIMEOUT 300)
endif()
# The reference protocol in LIGGGHTS beside wetbed's (bench/peers/liggghts.py) for one
# short round, when LIGGGHTS is installed (scripts/deps.sh --peers; CI installs it), so
# that the peer's input files and the script keep working. Not a speed measurement.
find_program(WETBED_LIGGGHTS NAMES liggghts)
find_program(WETBED_MPIRUN NAMES mpirun)
if(WETBED_PYTHON AND WETBED_LIGGGHTS AND WETBED_MPIRUN)
  add_test(NAME liggghts_peer_smoke COMMAND ${CMAKE_COMMAND} -E env WETBED_BENCH_SETTLE_TIME=0.005
           WETBED_BENCH_CACHE=${CMAKE_CURRENT_BINARY_DIR}/peer_cache
           ${WETBED_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/peers/liggghts.py --liggghts ${WETBED_LIGGGHTS}
           --wetbed $<TARGET_FILE:wetbed_protocol_bench> --rounds 1)
  set_tests_properties(liggghts_peer_smoke PROPERTIES LABELS bench TIMEOUT 300)
else()
  message(STATUS "LIGGGHTS or mpirun not found: the peer smoke test is not registered (scripts/deps.sh --peers)")
endif()
