cmake_minimum_required(VERSION 3.25)
project(wetbed VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(WETBED_NATIVE "Tune for the build machine's CPU (-march=native)" OFF)
option(WETBED_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(WETBED_BUILD_TESTS "Build the GoogleTest suite" ON)
option(WETBED_BUILD_BENCH "Build the Google Benchmark binaries" ON)
option(WETBED_MPI "MPI sweeps (mpirun -np P wetbed sweep) when an MPI is found" ON)

# Every target of the project gets the same strict flags. -ffp-contract=off keeps
# results identical whether or not the compiler may fuse multiply-adds (-march=native).
# -fno-math-errno lets sqrt inline and loop-invariant cos/sin hoist; IEEE results are
# unchanged (only errno is no longer set). -fno-trapping-math lets the compiler execute
# both arms of a select (the branch-free lane loops of engine/dem/contact_lanes.hpp): with
# GCC's default it may not speculate a floating-point operation, and those loops stay
# scalar; results are unchanged (only the floating-point exception flags may differ,
# which nothing reads).
add_library(wetbed_flags INTERFACE)
target_compile_options(wetbed_flags INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Werror
  -ffp-contract=off -fno-math-errno -fno-trapping-math)
if(WETBED_NATIVE)
  target_compile_options(wetbed_flags INTERFACE -march=native)
endif()
if(WETBED_SANITIZE)
  target_compile_options(wetbed_flags INTERFACE
    -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(wetbed_flags INTERFACE -fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# MPI sweeps (io/app/sweep_mpi.cpp, the mpi test): found here so that io/ and tests/ both see it.
if(WETBED_MPI)
  find_package(MPI COMPONENTS CXX)
endif()

add_subdirectory(kernels)
add_subdirectory(engine)
add_subdirectory(io)

if(WETBED_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(WETBED_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
