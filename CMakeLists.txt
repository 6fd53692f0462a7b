cmake_minimum_required(VERSION 3.16)
project(tumbler VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(TUMBLER_BUILD_TESTS "Build the Catch2 test suite" ON)

# Kokkos: scripts/setup builds one into .deps/kokkos-openmp; -DKokkos_ROOT=... picks yours.
if(NOT Kokkos_ROOT AND NOT DEFINED ENV{Kokkos_ROOT} AND EXISTS ${CMAKE_SOURCE_DIR}/.deps/kokkos-openmp)
  set(Kokkos_ROOT ${CMAKE_SOURCE_DIR}/.deps/kokkos-openmp)
endif()
find_package(Kokkos 3.4 REQUIRED)

set(TUMBLER_WARNINGS -Wall -Wextra)
# GCC 12's AVX-512 intrinsics (_mm512_sqrt_pd, used by std::experimental::simd
# in the force kernels) raise a false -Wmaybe-uninitialized (GCC bug 105593,
# fixed in GCC 13).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  list(APPEND TUMBLER_WARNINGS -Wno-maybe-uninitialized)
endif()

# Code for this machine's CPU (AVX2/AVX-512 where it has them): 15 % faster
# steps on the 2-core test machine (perf/ab.py, README Performance). Floating-point
# contraction stays off, so Serial, OpenMP and any thread count keep giving
# bitwise the same trajectories. Off for GPU builds (the host code may run on
# another machine) and for -DTUMBLER_NATIVE=OFF (portable binaries).
include(CheckCXXCompilerFlag)
if(Kokkos_DEVICES MATCHES "CUDA|HIP")
  set(TUMBLER_GPU_BUILD ON)
else()
  set(TUMBLER_GPU_BUILD OFF)
endif()
if(TUMBLER_GPU_BUILD)
  set(TUMBLER_NATIVE_DEFAULT OFF)
else()
  set(TUMBLER_NATIVE_DEFAULT ON)
endif()
option(TUMBLER_NATIVE "Compile for this machine's CPU (-march=native)" ${TUMBLER_NATIVE_DEFAULT})
check_cxx_compiler_flag("-march=native" TUMBLER_HAS_MARCH_NATIVE)
if(TUMBLER_GPU_BUILD)
  set(TUMBLER_NATIVE_SUMMARY "host code generic (GPU build)")
elseif(TUMBLER_NATIVE AND TUMBLER_HAS_MARCH_NATIVE)
  add_compile_options(-march=native -ffp-contract=off)
  set(TUMBLER_NATIVE_SUMMARY "-march=native")
else()
  add_compile_options(-ffp-contract=off)
  set(TUMBLER_NATIVE_SUMMARY "generic (TUMBLER_NATIVE=OFF)")
endif()

# Header-only device kernels: depend on Kokkos only.
add_library(tumbler_kernels INTERFACE)
target_include_directories(tumbler_kernels INTERFACE ${CMAKE_SOURCE_DIR}/kernels)
target_link_libraries(tumbler_kernels INTERFACE Kokkos::kokkos)


find_package(MPI REQUIRED COMPONENTS CXX)
set(HDF5_PREFER_PARALLEL TRUE)
find_package(HDF5 REQUIRED COMPONENTS C)
if(NOT HDF5_IS_PARALLEL)
  message(WARNING "tumbler: the HDF5 found is not parallel; MPI runs will write one file per rank")
endif()
find_path(TOMLPP_INCLUDE toml++/toml.h REQUIRED)
find_path(CLI11_INCLUDE CLI/CLI.hpp REQUIRED)

# Scene parsing is host-only and independent of Kokkos (toml++ does not go
# through nvcc, so this target must not link Kokkos).
add_library(tumbler_scene src/scene/scene.cpp)
target_include_directories(tumbler_scene PUBLIC ${CMAKE_SOURCE_DIR}/src PRIVATE ${TOMLPP_INCLUDE})
target_compile_options(tumbler_scene PRIVATE ${TUMBLER_WARNINGS})

add_library(tumbler_core
  src/scene/contact_params.cpp
  src/state/insertion.cpp
  src/state/extend.cpp
  src/comm/slabs.cpp
  src/comm/migrate.cpp
  src/sim/simulation.cpp
  src/sim/memory_estimate.cpp
  src/diag/diagnostics.cpp
  src/diag/layer_fields.cpp
  src/diag/displacement.cpp
  src/io/h5.cpp
  src/io/checkpoint.cpp
  src/io/run_output.cpp
  src/io/run_dir_lock.cpp
  src/app/info.cpp
  src/app/openmp_defaults.cpp
  src/app/extend_command.cpp
  src/app/run_command.cpp)
target_include_directories(tumbler_core PUBLIC ${CMAKE_SOURCE_DIR}/src ${CLI11_INCLUDE} ${HDF5_INCLUDE_DIRS})
target_compile_definitions(tumbler_core PUBLIC TUMBLER_VERSION="${PROJECT_VERSION}" ${HDF5_DEFINITIONS})
configure_file(${CMAKE_SOURCE_DIR}/src/app/build_config.hpp.in ${CMAKE_BINARY_DIR}/generated/build_config.hpp @ONLY)
target_include_directories(tumbler_core PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(tumbler_core PUBLIC tumbler_scene tumbler_kernels MPI::MPI_CXX ${HDF5_C_LIBRARIES})
target_compile_options(tumbler_core PRIVATE ${TUMBLER_WARNINGS})

add_executable(tumbler src/app/main.cpp)
target_link_libraries(tumbler PRIVATE tumbler_core)
target_compile_options(tumbler PRIVATE ${TUMBLER_WARNINGS})
set_target_properties(tumbler PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# Every header compiles on its own, included twice (its own includes are
# complete and it is guarded): `cmake --build build --target
# tumbler_header_check`, run by scripts/test. Not part of the default build.
file(GLOB TUMBLER_HEADERS RELATIVE ${CMAKE_SOURCE_DIR} CONFIGURE_DEPENDS
     ${CMAKE_SOURCE_DIR}/src/*/*.hpp ${CMAKE_SOURCE_DIR}/kernels/*.hpp)
set(TUMBLER_HEADER_CHECK_SOURCES)
foreach(header ${TUMBLER_HEADERS})
  string(MAKE_C_IDENTIFIER ${header} header_id)
  set(check_source ${CMAKE_BINARY_DIR}/header_check/${header_id}.cpp)
  set(check_text "#include \"${CMAKE_SOURCE_DIR}/${header}\"\n#include \"${CMAKE_SOURCE_DIR}/${header}\"\n")
  if(EXISTS ${check_source})
    file(READ ${check_source} old_text)
  else()
    set(old_text "")
  endif()
  if(NOT old_text STREQUAL check_text)
    file(WRITE ${check_source} "${check_text}")
  endif()
  list(APPEND TUMBLER_HEADER_CHECK_SOURCES ${check_source})
endforeach()
add_library(tumbler_header_check OBJECT EXCLUDE_FROM_ALL ${TUMBLER_HEADER_CHECK_SOURCES})
target_link_libraries(tumbler_header_check PRIVATE tumbler_core)
target_include_directories(tumbler_header_check PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_compile_options(tumbler_header_check PRIVATE ${TUMBLER_WARNINGS})

# Per-kernel times of any run through Kokkos' profiling hooks (perf/kernel_timer.cpp):
# KOKKOS_PROFILE_LIBRARY=build/libtumbler_kernel_timer.so build/tumbler run ...
add_library(tumbler_kernel_timer MODULE perf/kernel_timer.cpp)
target_compile_options(tumbler_kernel_timer PRIVATE ${TUMBLER_WARNINGS})
set_target_properties(tumbler_kernel_timer PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# A step's launches, fences, deep copies, allocations and host round trips,
# steady and rebuild steps apart (perf/kokkos_counts.cpp):
# KOKKOS_PROFILE_LIBRARY=build/libtumbler_kokkos_counts.so build/tumbler run ...
add_library(tumbler_kokkos_counts MODULE perf/kokkos_counts.cpp)
target_compile_options(tumbler_kokkos_counts PRIVATE ${TUMBLER_WARNINGS})
set_target_properties(tumbler_kokkos_counts PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# Experiments behind the measurements in docs/performance.md (not part of the
# product; their results stay in perf/results): -DTUMBLER_BUILD_EXPERIMENTS=ON
option(TUMBLER_BUILD_EXPERIMENTS "build perf/pair_model.cpp, perf/launch_cost.cpp and perf/warp_traffic.cpp" OFF)
if(TUMBLER_BUILD_EXPERIMENTS)
  # A standalone model of the host pair kernel (perf/pair_model.cpp):
  # build/tumbler_pair_model runs/perf/bench_20k-settled/checkpoint-*.h5
  add_executable(tumbler_pair_model perf/pair_model.cpp)
  target_link_libraries(tumbler_pair_model PRIVATE tumbler_core)
  target_compile_options(tumbler_pair_model PRIVATE ${TUMBLER_WARNINGS})
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    # GCC bug 105593 (_mm512_undefined_pd inside _mm512_sqrt_pd), as in tests/test_simd.cpp
    set_source_files_properties(perf/pair_model.cpp PROPERTIES COMPILE_OPTIONS -Wno-uninitialized)
  endif()
  set_target_properties(tumbler_pair_model PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

  # The cost of one small kernel, launch and join included (perf/launch_cost.cpp):
  # OMP_NUM_THREADS=2 build/tumbler_launch_cost [n] [repeats]
  add_executable(tumbler_launch_cost perf/launch_cost.cpp)
  target_link_libraries(tumbler_launch_cost PRIVATE Kokkos::kokkos)
  target_compile_options(tumbler_launch_cost PRIVATE ${TUMBLER_WARNINGS})
  set_target_properties(tumbler_launch_cost PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

  # A model of the device pair kernels' memory traffic, warp by warp, on a
  # saved bed (perf/warp_traffic.cpp): build/tumbler_warp_traffic CHECKPOINT
  add_executable(tumbler_warp_traffic perf/warp_traffic.cpp)
  target_link_libraries(tumbler_warp_traffic PRIVATE tumbler_core)
  target_compile_options(tumbler_warp_traffic PRIVATE ${TUMBLER_WARNINGS})
  set_target_properties(tumbler_warp_traffic PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endif()

# configure-time summary
message(STATUS "tumbler ${PROJECT_VERSION}: Kokkos ${Kokkos_VERSION} at ${Kokkos_DIR}")
message(STATUS "tumbler: Kokkos devices: ${Kokkos_DEVICES}")
message(STATUS "tumbler: CPU code: ${TUMBLER_NATIVE_SUMMARY}")
message(STATUS "tumbler: MPI ${MPI_CXX_VERSION}, HDF5 ${HDF5_VERSION} (parallel: ${HDF5_IS_PARALLEL})")

if(TUMBLER_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
