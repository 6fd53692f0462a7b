#include "build_config.hpp"
#include "info.hpp"
#include "forces.hpp"

#include <Kokkos_Core.hpp>
#include <hdf5.h>
#include <mpi.h>

#include <sstream>

namespace tumbler {

std::string compiled_info() {
  std::ostringstream o;
  o << "tumbler " << TUMBLER_VERSION << "\n";
  o << "Kokkos " << KOKKOS_VERSION / 10000 << "." << KOKKOS_VERSION / 100 % 100 << "." << KOKKOS_VERSION % 100 << "\n";
  o << "backends:";
#ifdef KOKKOS_ENABLE_SERIAL
  o << " Serial";
#endif
#ifdef KOKKOS_ENABLE_OPENMP
  o << " OpenMP";
#endif
#ifdef KOKKOS_ENABLE_CUDA
  o << " CUDA";
#endif
#ifdef KOKKOS_ENABLE_HIP
  o << " HIP";
#endif
  o << "\n";
  return o.str();
}

std::string build_info() {
  std::ostringstream o;
  o << compiled_info();
  o << "default execution space: " << Kokkos::DefaultExecutionSpace::name()
    << " (concurrency " << Kokkos::DefaultExecutionSpace::concurrency() << ")\n";
  o << "CPU code: " << TUMBLER_CPU_CODE << "\n";
  using Host = Kokkos::DefaultHostExecutionSpace;
  o << "contact law on the host: " << lanes_of<Host, double>() << " pairs at a time in double, "
    << lanes_of<Host, float>() << " in float"
#ifdef TUMBLER_HOST_SIMD
    << " (std::experimental::simd)"
#endif
    << "\n";
  char mpi_version[MPI_MAX_LIBRARY_VERSION_STRING];
  int len = 0;
  MPI_Get_library_version(mpi_version, &len);
  std::string mv(mpi_version, len);
  if (auto nl = mv.find_first_of(",\n"); nl != std::string::npos) mv = mv.substr(0, nl);
  int major = 0, minor = 0;
  MPI_Get_version(&major, &minor);
  o << "MPI " << major << "." << minor << " (" << mv << ")\n";
  unsigned hmaj = 0, hmin = 0, hrel = 0;
  H5get_libversion(&hmaj, &hmin, &hrel);
  o << "HDF5 " << hmaj << "." << hmin << "." << hrel
#ifdef H5_HAVE_PARALLEL
    << " (parallel)"
#endif
    << "\n";
  return o.str();
}

}  // namespace tumbler
