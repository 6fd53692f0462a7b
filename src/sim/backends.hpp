// The execution spaces this build enables, as a type list for tests that run
// once per backend (Catch2 TEMPLATE_LIST_TEST_CASE).
#pragma once
#include <Kokkos_Core.hpp>
#include <tuple>

// Serial is a second backend (not the default) in this build.
#if defined(KOKKOS_ENABLE_SERIAL) && (defined(KOKKOS_ENABLE_OPENMP) || defined(KOKKOS_ENABLE_CUDA) || defined(KOKKOS_ENABLE_HIP))
#define TUMBLER_HAS_EXTRA_SERIAL 1
#else
#define TUMBLER_HAS_EXTRA_SERIAL 0
#endif

namespace tumbler {

using EnabledBackends = std::tuple<
#if defined(KOKKOS_ENABLE_SERIAL)
    Kokkos::Serial
#endif
#if defined(KOKKOS_ENABLE_OPENMP)
#if defined(KOKKOS_ENABLE_SERIAL)
    ,
#endif
    Kokkos::OpenMP
#endif
    >;

}  // namespace tumbler
