#include "extend.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

namespace tumbler {

namespace {
template <class T>
void append_copy(std::vector<T>& out, const std::vector<T>& in) {
  out.insert(out.end(), in.begin(), in.end());
}
}  // namespace

StateSnapshot extend_periodic(const StateSnapshot& s, double length, int copies) {
  if (copies < 1) throw std::invalid_argument("extend_periodic: copies must be >= 1");
  const auto& in = s.particles;
  const std::size_t n = in.size();
  const std::int64_t N = std::int64_t(n);
  // rank of each id among the bed's ids: new ids are 0..K N - 1, copy-major
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return in.gid[a] < in.gid[b]; });
  std::unordered_map<std::int64_t, std::size_t> index_of;  // old id -> particle index
  std::vector<std::int64_t> rank(n);
  index_of.reserve(n);
  for (std::size_t r = 0; r < n; ++r) rank[order[r]] = std::int64_t(r);
  for (std::size_t i = 0; i < n; ++i) index_of[in.gid[i]] = i;
  if (index_of.size() != n) throw std::invalid_argument("extend_periodic: the bed's particle ids are not unique");

  StateSnapshot out;
  out.step = s.step;
  out.wall_angle = s.wall_angle;
  out.n_rebuilds = s.n_rebuilds;
  auto& p = out.particles;
  const bool has_list = s.list_offsets.size() == n + 1;
  out.list_offsets.assign(1, 0);
  std::vector<std::pair<std::int64_t, std::array<double, 3>>> row;
  for (int c = 0; c < copies; ++c) {
    const double shift = c * length;
    for (std::size_t i = 0; i < n; ++i) {
      for (int d = 0; d < 3; ++d) p.x.push_back(in.x[3 * i + d] + (d == 0 ? shift : 0.0));
      for (int d = 0; d < 3; ++d) out.x_build.push_back(s.x_build[3 * i + d] + (d == 0 ? shift : 0.0));
      p.gid.push_back(c * N + rank[i]);
    }
    append_copy(p.v, in.v);
    append_copy(p.w, in.w);
    append_copy(p.radius, in.radius);
    append_copy(p.mass, in.mass);
    append_copy(p.species, in.species);
    append_copy(out.f, s.f);
    append_copy(out.t, s.t);
    append_copy(out.hist_cyl, s.hist_cyl);
    append_copy(out.hist_end_lo, s.hist_end_lo);
    append_copy(out.hist_end_hi, s.hist_end_hi);
    for (std::size_t i = 0; i < n; ++i) {
      row.clear();
      if (has_list) {
        for (int k = s.list_offsets[i]; k < s.list_offsets[i + 1]; ++k) {
          const auto it = index_of.find(s.list_gid[k]);
          if (it == index_of.end())
            throw std::invalid_argument("extend_periodic: a contact names particle id " +
                                        std::to_string(s.list_gid[k]) + ", which is not in the bed");
          const std::size_t j = it->second;
          const long image = std::lround((in.x[3 * j] - in.x[3 * i]) / length);
          const long cj = ((long(c) - image) % copies + copies) % copies;
          const std::int64_t gi = c * N + rank[i], gj = cj * N + rank[j];
          const bool flip = (in.gid[i] < in.gid[j]) != (gi < gj);
          std::array<double, 3> h{};
          for (int d = 0; d < 3; ++d) h[d] = flip ? -s.list_hist[3 * k + d] : s.list_hist[3 * k + d];
          row.push_back({gj, h});
        }
      }
      std::sort(row.begin(), row.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
      for (const auto& [g, h] : row) {
        out.list_gid.push_back(g);
        out.list_hist.insert(out.list_hist.end(), h.begin(), h.end());
      }
      out.list_offsets.push_back(int(out.list_gid.size()));
    }
  }
  return out;
}

}  // namespace tumbler
