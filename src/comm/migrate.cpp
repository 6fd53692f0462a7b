#include "migrate.hpp"

#include <algorithm>
#include <cmath>

namespace tumbler {
namespace {

// One particle record: every per-particle array of the snapshot
// (StateSnapshot::for_each_field, zeros for one it leaves empty), n_row,
// then (gid, history_width values) per slot.
void append_record(const StateSnapshot& s, std::size_t i, std::vector<double>& out) {
  StateSnapshot::for_each_field(s, [&](const auto& values, const char*, int width, bool) {
    for (int d = 0; d < width; ++d) out.push_back(values.empty() ? 0.0 : double(values[std::size_t(width) * i + d]));
  });
  const int b = s.list_offsets.empty() ? 0 : s.list_offsets[i], e = s.list_offsets.empty() ? 0 : s.list_offsets[i + 1];
  out.push_back(e - b);
  const int h = s.history_width;
  for (int k = b; k < e; ++k) {
    out.push_back(double(s.list_gid[k]));
    for (int d = 0; d < h; ++d) out.push_back(s.list_hist[std::size_t(h) * k + d]);
  }
}

// Which of the snapshot's per-particle arrays it has (1) or leaves empty (0).
std::vector<int> arrays_present(const StateSnapshot& s) {
  std::vector<int> present;
  StateSnapshot::for_each_field(s, [&](const auto& values, const char*, int, bool) { present.push_back(!values.empty()); });
  return present;
}

// Appends the records to s, keeping the arrays marked in `kept` (the others
// stay empty).
void read_records(const std::vector<double>& in, const std::vector<int>& kept, StateSnapshot& s) {
  if (s.list_offsets.empty()) s.list_offsets.push_back(0);
  const int h = s.history_width;
  std::size_t q = 0;
  while (q < in.size()) {
    std::size_t field = 0;
    StateSnapshot::for_each_field(s, [&](auto& values, const char*, int width, bool) {
      using T = typename std::decay_t<decltype(values)>::value_type;
      const bool keep = kept[field++] != 0;
      for (int d = 0; d < width; ++d, ++q)
        if (keep) values.push_back(T(in[q]));
    });
    const int n_row = int(in[q++]);
    for (int k = 0; k < n_row; ++k) {
      s.list_gid.push_back(std::int64_t(in[q++]));
      for (int d = 0; d < h; ++d) s.list_hist.push_back(in[q++]);
    }
    s.list_offsets.push_back(int(s.list_gid.size()));
  }
}

StateSnapshot empty_like(const StateSnapshot& s) {
  StateSnapshot o;
  o.step = s.step;
  o.wall_angle = s.wall_angle;
  o.n_rebuilds = s.n_rebuilds;
  o.history_width = s.history_width;
  return o;
}

double wrapped(double x, double length) { return x - length * std::floor(x / length); }

}  // namespace

StateSnapshot select_slab(const Slabs& slabs, const StateSnapshot& global) {
  StateSnapshot out = empty_like(global);
  std::vector<double> mine;
  for (std::size_t i = 0; i < global.particles.size(); ++i)
    if (slabs.owner(wrapped(global.particles.x[3 * i], slabs.length())) == slabs.rank) append_record(global, i, mine);
  read_records(mine, arrays_present(global), out);
  return out;
}

std::vector<double> balanced_bounds(const Slabs& slabs, const std::vector<double>& x_local, double min_width) {
  const double length = slabs.length();
  const int bins = 4096;
  std::vector<double> hist(bins, 0.0);
  for (double x : x_local) {
    const int b = std::min(bins - 1, std::max(0, int(wrapped(x, length) / length * bins)));
    hist[b] += 1;
  }
  MPI_Allreduce(MPI_IN_PLACE, hist.data(), bins, MPI_DOUBLE, MPI_SUM, slabs.comm);
  double total = 0;
  for (double h : hist) total += h;
  std::vector<double> bounds(slabs.size + 1, 0.0);
  bounds.back() = length;
  double cum = 0;
  int r = 1;
  for (int b = 0; b < bins && r < slabs.size; ++b) {
    cum += hist[b];
    while (r < slabs.size && cum >= total * r / slabs.size) bounds[r++] = (b + 1) * length / bins;
  }
  // every slab at least min_width wide: push edges right, then left
  for (int k = 1; k < slabs.size; ++k) bounds[k] = std::max(bounds[k], bounds[k - 1] + min_width);
  for (int k = slabs.size - 1; k >= 1; --k) bounds[k] = std::min(bounds[k], bounds[k + 1] - min_width);
  return bounds;
}

StateSnapshot gather(const Slabs& slabs, const StateSnapshot& local) {
  std::vector<double> mine;
  for (std::size_t i = 0; i < local.particles.size(); ++i) append_record(local, i, mine);
  int n = int(mine.size());
  std::vector<int> counts(slabs.size), displs(slabs.size, 0);
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, slabs.comm);
  for (int r = 1; r < slabs.size; ++r) displs[r] = displs[r - 1] + counts[r - 1];
  std::vector<double> all(std::size_t(displs.back() + counts.back()));
  MPI_Allgatherv(mine.data(), n, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE, slabs.comm);
  // a rank without particles has empty arrays: every rank's say counts
  std::vector<int> present = arrays_present(local);
  MPI_Allreduce(MPI_IN_PLACE, present.data(), int(present.size()), MPI_INT, MPI_MAX, slabs.comm);
  StateSnapshot out = empty_like(local);
  read_records(all, present, out);
  return out;
}

}  // namespace tumbler
