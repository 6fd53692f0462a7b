// Catch2 main: MPI and Kokkos live for the whole test binary.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>
#include <Kokkos_Core.hpp>
#include <mpi.h>

#include <cstdlib>

int main(int argc, char** argv) {
  // Kokkos warns on stdout when OMP_PROC_BIND is unset; CTest's test
  // discovery reads stdout, so say what unit tests want (Kokkos' advice)
  setenv("OMP_PROC_BIND", "false", 0);
  MPI_Init(&argc, &argv);
  Kokkos::initialize(argc, argv);
  const int rc = Catch::Session().run(argc, argv);
  Kokkos::finalize();
  MPI_Finalize();
  return rc;
}
