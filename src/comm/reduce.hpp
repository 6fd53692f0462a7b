// Reductions of host values over the ranks of a slab decomposition: each
// is the identity on one rank (no MPI call), so serial runs pay nothing.
#pragma once
#include <mpi.h>

#include "slabs.hpp"

namespace tumbler {

namespace reduce_detail {
template <class T> MPI_Datatype mpi_type();
template <> inline MPI_Datatype mpi_type<double>() { return MPI_DOUBLE; }
template <> inline MPI_Datatype mpi_type<long>() { return MPI_LONG; }
template <> inline MPI_Datatype mpi_type<int>() { return MPI_INT; }

// values[0..n) combined over the ranks by `op`, in place.
template <class T>
void over_ranks(const Slabs& slabs, T* values, int n, MPI_Op op) {
  if (slabs.distributed()) MPI_Allreduce(MPI_IN_PLACE, values, n, mpi_type<T>(), op, slabs.comm);
}
}  // namespace reduce_detail

// values[k] summed over the ranks, in place.
inline void sum_over_ranks(const Slabs& slabs, double* values, int n) {
  reduce_detail::over_ranks(slabs, values, n, MPI_SUM);
}
// One value (double, long or int) summed, or its maximum, over the ranks.
template <class T>
T sum_over_ranks(const Slabs& slabs, T value) {
  reduce_detail::over_ranks(slabs, &value, 1, MPI_SUM);
  return value;
}
template <class T>
T max_over_ranks(const Slabs& slabs, T value) {
  reduce_detail::over_ranks(slabs, &value, 1, MPI_MAX);
  return value;
}

}  // namespace tumbler
