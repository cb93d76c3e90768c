include(GoogleTest)

# One binary per area so that a failure points at its layer. Tests labelled "long" are
# whole-bed physics runs: they run in the Release suite, not under the sanitizers.
function(wetbed_test name)
  cmake_parse_arguments(T "" "LABEL" "" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE WETBED_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(${name} PRIVATE wetbed_io GTest::gtest_main)
  if(T_LABEL)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${T_LABEL})
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

wetbed_test(kernel_tests kernels/contact_test.cpp)
wetbed_test(engine_tests engine/pair_table_test.cpp engine/neighbor_test.cpp
  engine/determinism_test.cpp)
wetbed_test(physics_tests physics/collision_test.cpp)
wetbed_test(bed_tests physics/settled_bed_test.cpp LABEL long)
wetbed_test(io_tests io/case_file_test.cpp)
