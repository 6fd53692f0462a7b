#include "migrate.hpp"

#include <algorithm>
#include <cmath>

namespace tumbler {
namespace {

// One particle record: x v w (9) radius mass species gid (4) f t x_build
// hist_cyl hist_end_lo hist_end_hi (18) n_row, then (gid, h0, h1, h2) per slot.
void append_record(const StateSnapshot& s, std::size_t i, std::vector<double>& out) {
  const auto& p = s.particles;
  for (int d = 0; d < 3; ++d) out.push_back(p.x[3 * i + d]);
  for (int d = 0; d < 3; ++d) out.push_back(p.v[3 * i + d]);
  for (int d = 0; d < 3; ++d) out.push_back(p.w[3 * i + d]);
  out.push_back(p.radius[i]);
  out.push_back(p.mass[i]);
  out.push_back(p.species[i]);
  out.push_back(double(p.gid[i]));
  auto vec3 = [&](const std::vector<double>& v) {
    for (int d = 0; d < 3; ++d) out.push_back(v.empty() ? 0.0 : v[3 * i + d]);
  };
  vec3(s.f); vec3(s.t); vec3(s.x_build); vec3(s.hist_cyl); vec3(s.hist_end_lo); vec3(s.hist_end_hi);
  const int b = s.list_offsets.empty() ? 0 : s.list_offsets[i], e = s.list_offsets.empty() ? 0 : s.list_offsets[i + 1];
  out.push_back(e - b);
  for (int k = b; k < e; ++k) {
    out.push_back(double(s.list_gid[k]));
    for (int d = 0; d < 3; ++d) out.push_back(s.list_hist[3 * k + d]);
  }
}

void read_records(const std::vector<double>& in, bool end_walls, StateSnapshot& s) {
  auto& p = s.particles;
  if (s.list_offsets.empty()) s.list_offsets.push_back(0);
  std::size_t q = 0;
  while (q < in.size()) {
    for (int d = 0; d < 3; ++d) p.x.push_back(in[q++]);
    for (int d = 0; d < 3; ++d) p.v.push_back(in[q++]);
    for (int d = 0; d < 3; ++d) p.w.push_back(in[q++]);
    p.radius.push_back(in[q++]);
    p.mass.push_back(in[q++]);
    p.species.push_back(int(in[q++]));
    p.gid.push_back(std::int64_t(in[q++]));
    for (auto* v : {&s.f, &s.t, &s.x_build, &s.hist_cyl})
      for (int d = 0; d < 3; ++d) v->push_back(in[q++]);
    for (auto* v : {&s.hist_end_lo, &s.hist_end_hi})
      for (int d = 0; d < 3; ++d) { if (end_walls) v->push_back(in[q]); ++q; }
    const int n_row = int(in[q++]);
    for (int k = 0; k < n_row; ++k) {
      s.list_gid.push_back(std::int64_t(in[q++]));
      for (int d = 0; d < 3; ++d) s.list_hist.push_back(in[q++]);
    }
    s.list_offsets.push_back(int(s.list_gid.size()));
  }
}

StateSnapshot empty_like(const StateSnapshot& s) {
  StateSnapshot o;
  o.step = s.step;
  o.wall_angle = s.wall_angle;
  o.n_rebuilds = s.n_rebuilds;
  return o;
}

double wrapped(double x, double length) { return x - length * std::floor(x / length); }

}  // namespace

StateSnapshot select_slab(const Slabs& slabs, const StateSnapshot& global) {
  StateSnapshot out = empty_like(global);
  std::vector<double> mine;
  for (std::size_t i = 0; i < global.particles.size(); ++i)
    if (slabs.owner(wrapped(global.particles.x[3 * i], slabs.length())) == slabs.rank) append_record(global, i, mine);
  read_records(mine, !global.hist_end_lo.empty(), out);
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
  StateSnapshot out = empty_like(local);
  read_records(all, !slabs.periodic, out);
  return out;
}

}  // namespace tumbler
