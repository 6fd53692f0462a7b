// Slab decomposition of the tumbler axis [0, L) over MPI ranks: rank r owns
// particles with bounds[r] <= x < bounds[r + 1]; with periodic ends the last
// rank's right neighbor is rank 0. One rank is the same code with no
// messages (its halo is an exchange with itself, kernels/halo.hpp).
#pragma once
#include <mpi.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace tumbler {

struct Slabs {
  MPI_Comm comm = MPI_COMM_SELF;
  int rank = 0;
  int size = 1;
  bool periodic = true;
  std::vector<double> bounds{0.0, 0.0};  // size + 1 edges

  static Slabs single(double length, bool periodic) {
    Slabs s;
    s.periodic = periodic;
    s.bounds = {0.0, length};
    return s;
  }
  // Equal-width slabs over `comm`; throws if a slab is narrower than `min_width`.
  static Slabs uniform(MPI_Comm comm, double length, bool periodic, double min_width);

  bool distributed() const { return size > 1; }
  double lo() const { return bounds[rank]; }
  double hi() const { return bounds[rank + 1]; }
  double length() const { return bounds.back(); }
  int left() const { return rank > 0 ? rank - 1 : (periodic ? size - 1 : -1); }
  int right() const { return rank < size - 1 ? rank + 1 : (periodic ? 0 : -1); }
  int owner(double x) const;  // slab of an axial position in [0, L)
};

}  // namespace tumbler
