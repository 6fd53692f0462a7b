find_package(Catch2 2 REQUIRED)
include(Catch)

add_executable(tumbler_tests
  test_main.cpp
  test_backends.cpp
  test_contact_constants.cpp
  test_contact_law.cpp
  test_contact_physics.cpp
  test_hertz.cpp
  test_rolling.cpp
  test_binning_neighbors.cpp
  test_history.cpp
  test_walls.cpp
  test_guards.cpp
  test_strategies.cpp
  test_scene.cpp
  test_io.cpp
  test_extend.cpp
  test_diagnostics.cpp
  test_fields.cpp
  test_mpi.cpp
  test_simd.cpp
  test_capacity.cpp)
target_link_libraries(tumbler_tests PRIVATE tumbler_core Catch2::Catch2)
target_compile_options(tumbler_tests PRIVATE ${TUMBLER_WARNINGS})
# GCC bug 105593 again (_mm512_undefined_pd inside _mm512_sqrt_pd), here as -Wuninitialized
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  set_source_files_properties(test_simd.cpp PROPERTIES COMPILE_OPTIONS -Wno-uninitialized)
endif()
target_compile_definitions(tumbler_tests PRIVATE TUMBLER_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
set(TUMBLER_TEST_ENV "OMP_PROC_BIND=false;OMP_NUM_THREADS=2")
if(TUMBLER_GPU_BUILD)
  # Listing the tests runs the binary, which needs the GPU: a GPU build (made
  # where there may be none) registers the whole suite as one test, for a
  # device machine to run (perf/gpu_check.sh)
  add_test(NAME tumbler_tests_gpu COMMAND tumbler_tests)
  set_tests_properties(tumbler_tests_gpu PROPERTIES ENVIRONMENT "${TUMBLER_TEST_ENV}")
else()
  # --warn NoTests: a CTest name that selects no test case (CTest cuts a
  # Catch2 name at a ';') fails instead of passing with nothing run
  catch_discover_tests(tumbler_tests EXTRA_ARGS --warn NoTests PROPERTIES ENVIRONMENT "${TUMBLER_TEST_ENV}")
endif()

# MPI: the same binary's [mpi] tests at 2 ranks
find_program(TUMBLER_MPIEXEC NAMES mpirun mpiexec REQUIRED)
set(TUMBLER_MPI_FLAGS --oversubscribe)
execute_process(COMMAND id -u OUTPUT_VARIABLE TUMBLER_UID OUTPUT_STRIP_TRAILING_WHITESPACE)
if(TUMBLER_UID STREQUAL "0")
  list(APPEND TUMBLER_MPI_FLAGS --allow-run-as-root)
endif()
foreach(np 2 3)
  add_test(NAME mpi_np${np} COMMAND ${TUMBLER_MPIEXEC} ${TUMBLER_MPI_FLAGS} -np ${np} $<TARGET_FILE:tumbler_tests> "[mpi]")
  set_tests_properties(mpi_np${np} PROPERTIES ENVIRONMENT "OMP_PROC_BIND=false;OMP_NUM_THREADS=1")
endforeach()

# Whole-program tests driven by shell/python (tests/cli/*.sh)
set(TUMBLER_PY /usr/bin/python3)
string(REPLACE ";" " " TUMBLER_MPIRUN "${TUMBLER_MPIEXEC};${TUMBLER_MPI_FLAGS}")
foreach(t threads_bitwise restart_bitwise start_from bad_input series_rewind figures_short kill_loop mpi_signal openmp_defaults extend fields_restart sigterm_restart corrupt_checkpoint cli_errors float_build hdf5_xdmf mpi_ranks
          kernel_timer gpu_check_dry memory_estimate lammps_input launch_budget fig4_sweep run_lock exit_reasons format_version)
  add_test(NAME cli_${t} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/${t}.sh $<TARGET_FILE:tumbler>
                                 ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_${t})
  set_tests_properties(cli_${t} PROPERTIES ENVIRONMENT "OMP_PROC_BIND=false;TUMBLER_PY=${TUMBLER_PY};MPIRUN=${TUMBLER_MPIRUN}")
endforeach()

if(TUMBLER_BUILD_EXPERIMENTS)  # the experiments' own checks (CMakeLists.txt, TUMBLER_BUILD_EXPERIMENTS)
  foreach(t pair_model launch_cost warp_traffic)
    add_test(NAME cli_${t} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/${t}.sh $<TARGET_FILE:tumbler>
                                   ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_${t})
    set_tests_properties(cli_${t} PROPERTIES ENVIRONMENT "OMP_PROC_BIND=false;TUMBLER_PY=${TUMBLER_PY};MPIRUN=${TUMBLER_MPIRUN}")
  endforeach()
endif()

# Python analysis checks (analysis/test_*.py exit non-zero on failure)
foreach(t profiles fields fig4 spinup end_walls)
  add_test(NAME analysis_${t} COMMAND ${TUMBLER_PY} ${CMAKE_SOURCE_DIR}/analysis/test_${t}.py)
  set_tests_properties(analysis_${t} PROPERTIES ENVIRONMENT "MPLBACKEND=Agg")
endforeach()

# Fuzzing the input paths (tests/fuzz/fuzz.py): a bounded run, at most about
# 100 s; the documented long run is in docs/reliability.md
add_test(NAME fuzz_inputs COMMAND ${TUMBLER_PY} ${CMAKE_SOURCE_DIR}/tests/fuzz/fuzz.py $<TARGET_FILE:tumbler>
                                  --scenes 150 --checkpoints 30 --seed 1 --time-limit 100
                                  --work ${CMAKE_CURRENT_BINARY_DIR}/fuzz_inputs)
set_tests_properties(fuzz_inputs PROPERTIES TIMEOUT 300)

# A full disk (tests/cli/full_disk.sh): a preloaded shim fails the run's
# writes with ENOSPC after a set number of bytes
add_library(tumbler_enospc_shim SHARED fault/enospc_shim.c)
target_link_libraries(tumbler_enospc_shim PRIVATE ${CMAKE_DL_LIBS})
add_test(NAME cli_full_disk COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/full_disk.sh $<TARGET_FILE:tumbler>
                                    ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_full_disk)
set_tests_properties(cli_full_disk PROPERTIES ENVIRONMENT
                     "OMP_PROC_BIND=false;TUMBLER_PY=${TUMBLER_PY};TUMBLER_ENOSPC_SHIM=$<TARGET_FILE:tumbler_enospc_shim>")
