// Catch2 main: MPI and Kokkos live for the whole test binary.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>
#include <Kokkos_Core.hpp>
#include <mpi.h>

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  Kokkos::initialize(argc, argv);
  const int rc = Catch::Session().run(argc, argv);
  Kokkos::finalize();
  MPI_Finalize();
  return rc;
}
