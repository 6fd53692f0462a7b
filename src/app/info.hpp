// `tumbler info`: build and runtime facts (Kokkos version, backends, default
// execution space and its concurrency, MPI and HDF5 versions).
#pragma once
#include <string>

namespace tumbler {
std::string build_info();
// What the binary was built with (tumbler and Kokkos versions, backends):
// known without starting Kokkos, so it can be said where a backend cannot start.
std::string compiled_info();
}
