// The execution spaces this build enables, as a type list for tests that run
// once per backend (Catch2 TEMPLATE_LIST_TEST_CASE).
#pragma once
#include <Kokkos_Core.hpp>
#include <tuple>
#include <utility>

// Serial is a second backend (not the default) in this build.
#if defined(KOKKOS_ENABLE_SERIAL) && (defined(KOKKOS_ENABLE_OPENMP) || defined(KOKKOS_ENABLE_CUDA) || defined(KOKKOS_ENABLE_HIP))
#define TUMBLER_HAS_EXTRA_SERIAL 1
#else
#define TUMBLER_HAS_EXTRA_SERIAL 0
#endif

namespace tumbler {

// Kokkos::Cuda or HIP (the default space of a GPU build), OpenMP, and Serial,
// each where the build enables it.
using EnabledBackends = decltype(std::tuple_cat(
#if defined(KOKKOS_ENABLE_SERIAL)
    std::declval<std::tuple<Kokkos::Serial>>(),
#endif
#if defined(KOKKOS_ENABLE_OPENMP)
    std::declval<std::tuple<Kokkos::OpenMP>>(),
#endif
#if defined(KOKKOS_ENABLE_CUDA)
    std::declval<std::tuple<Kokkos::Cuda>>(),
#endif
#if defined(KOKKOS_ENABLE_HIP) && KOKKOS_VERSION >= 40000
    std::declval<std::tuple<Kokkos::HIP>>(),
#elif defined(KOKKOS_ENABLE_HIP)
    std::declval<std::tuple<Kokkos::Experimental::HIP>>(),
#endif
    std::declval<std::tuple<>>()));

}  // namespace tumbler
