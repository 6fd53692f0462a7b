#include "extend.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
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
  out.history_width = s.history_width;
  const bool has_list = s.list_offsets.size() == n + 1;
  out.list_offsets.assign(1, 0);
  const int h = s.history_width;
  std::vector<std::pair<std::int64_t, std::vector<double>>> row;
  for (int c = 0; c < copies; ++c) {
    const double shift = c * length;
    // every per-particle array copied (StateSnapshot::for_each_field), the
    // positions shifted along the axis, the ids renumbered
    std::vector<const void*> from;
    StateSnapshot::for_each_field(s, [&](const auto& values, const char*, int, bool) { from.push_back(&values); });
    std::size_t field = 0;
    StateSnapshot::for_each_field(out, [&](auto& values, const char* name, int width, bool axial) {
      using V = std::decay_t<decltype(values)>;
      const V& in_values = *static_cast<const V*>(from[field++]);
      if (std::strcmp(name, "gid") == 0) {
        for (std::size_t i = 0; i < n; ++i) values.push_back(c * N + rank[i]);
      } else if (axial) {
        for (std::size_t i = 0; i < n; ++i)
          for (int d = 0; d < width; ++d) values.push_back(in_values[std::size_t(width) * i + d] + (d == 0 ? shift : 0.0));
      } else {
        append_copy(values, in_values);
      }
    });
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
          // a history is kept in the canonical orientation (lower gid first):
          // a pair whose order turns changes the sign of every component
          std::vector<double> values(static_cast<std::size_t>(h));
          for (int d = 0; d < h; ++d) values[d] = flip ? -s.list_hist[std::size_t(h) * k + d] : s.list_hist[std::size_t(h) * k + d];
          row.push_back({gj, std::move(values)});
        }
      }
      std::sort(row.begin(), row.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
      for (const auto& [g, values] : row) {
        out.list_gid.push_back(g);
        out.list_hist.insert(out.list_hist.end(), values.begin(), values.end());
      }
      out.list_offsets.push_back(int(out.list_gid.size()));
    }
  }
  return out;
}

}  // namespace tumbler
