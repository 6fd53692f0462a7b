// Reductions of host values over the ranks of a slab decomposition: each
// is the identity on one rank (no MPI call), so serial runs pay nothing.
#pragma once
#include <mpi.h>

#include "slabs.hpp"

namespace tumbler {

// values[k] summed over the ranks, in place.
inline void sum_over_ranks(const Slabs& slabs, double* values, int n) {
  if (slabs.distributed()) MPI_Allreduce(MPI_IN_PLACE, values, n, MPI_DOUBLE, MPI_SUM, slabs.comm);
}
inline long sum_over_ranks(const Slabs& slabs, long value) {
  if (slabs.distributed()) MPI_Allreduce(MPI_IN_PLACE, &value, 1, MPI_LONG, MPI_SUM, slabs.comm);
  return value;
}
inline double max_over_ranks(const Slabs& slabs, double value) {
  if (slabs.distributed()) MPI_Allreduce(MPI_IN_PLACE, &value, 1, MPI_DOUBLE, MPI_MAX, slabs.comm);
  return value;
}
inline long max_over_ranks(const Slabs& slabs, long value) {
  if (slabs.distributed()) MPI_Allreduce(MPI_IN_PLACE, &value, 1, MPI_LONG, MPI_MAX, slabs.comm);
  return value;
}
inline int max_over_ranks(const Slabs& slabs, int value) {
  if (slabs.distributed()) MPI_Allreduce(MPI_IN_PLACE, &value, 1, MPI_INT, MPI_MAX, slabs.comm);
  return value;
}

}  // namespace tumbler
