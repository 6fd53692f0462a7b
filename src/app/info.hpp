// `tumbler info`: build and runtime facts (Kokkos version, backends, default
// execution space and its concurrency, MPI and HDF5 versions).
#pragma once
#include <string>

namespace tumbler {
std::string build_info();
}
