#include "slabs.hpp"

#include "../scene/scene.hpp"

#include <algorithm>
#include <sstream>

namespace tumbler {

Slabs Slabs::uniform(MPI_Comm comm, double length, bool periodic, double min_width) {
  Slabs s;
  s.comm = comm;
  MPI_Comm_rank(comm, &s.rank);
  MPI_Comm_size(comm, &s.size);
  s.periodic = periodic;
  s.bounds.resize(s.size + 1);
  for (int r = 0; r <= s.size; ++r) s.bounds[r] = length * r / s.size;
  s.bounds.back() = length;
  const double width = length / s.size;
  if (s.size > 1 && width < min_width) {
    std::ostringstream o;
    o << "key 'tumbler.length': too many MPI ranks: " << s.size << " slabs of " << width << " m are narrower than the interaction range "
      << min_width << " m (2 x largest radius + 2 x skin); use at most " << int(length / min_width) << " ranks";
    throw SceneError(o.str());  // the same on every rank: reported once
  }
  return s;
}

int Slabs::owner(double x) const {
  const auto it = std::upper_bound(bounds.begin() + 1, bounds.end() - 1, x);
  return int(it - (bounds.begin() + 1));
}

}  // namespace tumbler
