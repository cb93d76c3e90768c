include(GoogleTest)

# One binary per area so that a failure points at its layer. Tests labelled "long" are
# whole-bed physics runs: they run in the Release suite, not under the sanitizers.
function(wetbed_test name)
  cmake_parse_arguments(T "" "LABEL" "" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE WETBED_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(${name} PRIVATE wetbed_io GTest::gtest_main GTest::gmock)
  if(T_LABEL)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${T_LABEL})
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

wetbed_test(kernel_tests kernels/contact_test.cpp kernels/bridge_test.cpp kernels/drag_test.cpp)
wetbed_test(engine_tests engine/pair_table_test.cpp engine/neighbor_test.cpp
  engine/determinism_test.cpp engine/bridge_state_test.cpp engine/guards_test.cpp
  engine/analysis_test.cpp engine/checkpoint_test.cpp engine/contact_lanes_test.cpp
  engine/parallel_test.cpp engine/phase_seconds_test.cpp engine/pair_force_test.cpp
  engine/time_step_test.cpp engine/bridge_table_test.cpp)
wetbed_test(physics_tests physics/collision_test.cpp physics/wet_collision_test.cpp
  physics/wet_wall_test.cpp physics/vibrating_floor_test.cpp)
wetbed_test(bed_tests physics/settled_bed_test.cpp LABEL long)
wetbed_test(gas_tests gas/poiseuille_test.cpp gas/coupling_test.cpp gas/sparse_spd_test.cpp)
# GCC 12's false -Wmaybe-uninitialized inside its AVX-512 intrinsics, as for
# engine/gas/sparse_spd.cpp: this test instantiates Eigen's dense and sparse LDL^T.
set_source_files_properties(gas/sparse_spd_test.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
wetbed_test(io_tests io/case_file_test.cpp io/progress_test.cpp)
target_link_libraries(io_tests PRIVATE wetbed_app)

# End-to-end: the command line, its exit codes and its output files, read back by h5py.
# Debian's python3 has h5py (python3-h5py); a pyenv or venv python usually does not.
find_program(WETBED_PYTHON NAMES python3 HINTS /usr/bin NO_DEFAULT_PATH)
if(NOT WETBED_PYTHON)
  find_program(WETBED_PYTHON NAMES python3 REQUIRED)
endif()
add_test(NAME cli COMMAND ${WETBED_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.py
         --wetbed $<TARGET_FILE:wetbed>)
set_tests_properties(cli PROPERTIES TIMEOUT 600)
# The stiff-and-extreme suite (cases/extreme/): stable or refused with a reason.
add_test(NAME extreme COMMAND ${WETBED_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/extreme_test.py
         --wetbed $<TARGET_FILE:wetbed>)
set_tests_properties(extreme PROPERTIES TIMEOUT 900)

# Interrupted runs resumed from their checkpoints give the same bytes.
add_test(NAME restart COMMAND ${WETBED_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/restart_test.py
         --wetbed $<TARGET_FILE:wetbed>)
set_tests_properties(restart PROPERTIES TIMEOUT 600)

# Hostile input and faults: refusals, prompt signals, damaged checkpoints,
# one writer per folder, a full disk, a fuzz of the shipped cases.
add_test(NAME faults COMMAND ${WETBED_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/faults_test.py
         --wetbed $<TARGET_FILE:wetbed>)
set_tests_properties(faults PROPERTIES TIMEOUT 600)

# ParaView's own XDMF reader opens every output; skipped without pvpython.
add_test(NAME paraview COMMAND ${WETBED_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/paraview_test.py
         --wetbed $<TARGET_FILE:wetbed>)
set_tests_properties(paraview PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)

# MPI sweeps, when the build has them: 2 ranks, the plain sweep's bytes. Not in
# the sanitizer build: OpenMPI patches the allocator (its memory hooks) under ASan's
# interceptors; the MPI path is the plain sweep's code plus messages, tested here in
# Release.
if(WETBED_MPI AND MPI_CXX_FOUND AND MPIEXEC_EXECUTABLE AND NOT WETBED_SANITIZE)
  add_test(NAME mpi COMMAND ${WETBED_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/mpi_test.py
           --wetbed $<TARGET_FILE:wetbed> --mpirun ${MPIEXEC_EXECUTABLE})
  set_tests_properties(mpi PROPERTIES TIMEOUT 600)
endif()

# The house style (.clang-format), where Debian's clang-format 14 is there.
add_test(NAME format COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/format_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(format PROPERTIES SKIP_RETURN_CODE 77)
# The layers of ARCHITECTURE.md: kernels/ <- engine/ <- io/; never the other way.
add_test(NAME layers COMMAND ${WETBED_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/layers_test.py
         ${PROJECT_SOURCE_DIR})
