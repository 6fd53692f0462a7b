// Host <-> device copies of the run state: a StateSnapshot (host, double
// precision) into the device particles and pair histories, and back. Every
// carried particle field is copied by name, walking Particles::for_each_field
// and StateSnapshot::for_each_field (the fields' one declaration), so a new
// field needs no code here.
#pragma once
#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "../../kernels/pair_histories.hpp"
#include "../../kernels/particles.hpp"
#include "state_snapshot.hpp"

namespace tumbler {

namespace device_state_detail {
// Entry i, component d of a field (rank 1: d is 0).
template <class V>
KOKKOS_INLINE_FUNCTION auto& component(const V& v, std::size_t i, int d) {
  if constexpr (V::rank == 1) return v(i);
  else return v(i, d);
}
}  // namespace device_state_detail

// n entries of `width` values from the host into a device field.
template <class V, class T>
void field_to_device(const V& dst, const std::vector<T>& src, std::size_t n, int width) {
  using Value = typename V::non_const_value_type;
  auto h = Kokkos::create_mirror_view(dst);
  for (std::size_t i = 0; i < n; ++i)
    for (int d = 0; d < width; ++d)
      device_state_detail::component(h, i, d) = Value(src[std::size_t(width) * i + d]);
  Kokkos::deep_copy(dst, h);
}

// The first n entries of a device field, `width` values each, on the host.
template <class T, class V>
std::vector<T> field_to_host(const V& v, std::size_t n, int width) {
  std::vector<T> out(std::size_t(width) * n);
  if (v.extent(0) == 0) return out;
  auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
  for (std::size_t i = 0; i < n; ++i)
    for (int d = 0; d < width; ++d) out[std::size_t(width) * i + d] = T(device_state_detail::component(h, i, d));
  return out;
}

// f(values) for the snapshot's array of the device field `name`.
template <class Snapshot, class F>
void with_snapshot_field(Snapshot& s, const char* name, F&& f) {
  bool found = false;
  StateSnapshot::for_each_field(s, [&](auto& values, const char* n, int, bool) {
    if (std::strcmp(n, name) == 0) { f(values); found = true; }
  });
  if (!found) throw std::logic_error(std::string("StateSnapshot has no array for the particle field ") + name);
}

// The snapshot's particles as the device's owned particles: every carried
// field from the snapshot's array of the same name (a field the snapshot
// leaves empty starts at zero), images at 0, no ghosts; room for `capacity`.
template <class Real, class Space>
void load_particles(const StateSnapshot& s, bool end_walls, int capacity, Particles<Real, Space>& p) {
  const std::size_t n = s.particles.size();
  p.n_local = int(n);
  p.n_ghost = 0;
  p.history_width = s.history_width;
  p.reserve(capacity, end_walls);
  Particles<Real, Space>::for_each_field(p, end_walls, [&](auto& view, const char* name, FieldRole role, int width) {
    if (role == FieldRole::Image) Kokkos::deep_copy(view, 0);
    if (!carried(role)) return;
    with_snapshot_field(s, name, [&](const auto& values) {
      if (values.empty()) return;
      if (values.size() != n * std::size_t(width))
        throw std::runtime_error(std::string("the saved state's ") + name + " holds " + std::to_string(values.size()) +
                                 " values, not " + std::to_string(width) + " for each of " + std::to_string(n) +
                                 " particles");
      field_to_device(view, values, n, width);
    });
  });
}

// Every carried field of the owned particles into the snapshot's arrays.
template <class Real, class Space>
void save_particles(const Particles<Real, Space>& p, bool end_walls, StateSnapshot& s) {
  const int n = p.n_local;
  s.history_width = p.history_width;
  Particles<Real, Space>::for_each_field(p, end_walls, [&](const auto& view, const char* name, FieldRole role, int width) {
    if (!carried(role)) return;
    with_snapshot_field(s, name, [&](auto& values) {
      values = field_to_host<typename std::decay_t<decltype(values)>::value_type>(view, std::size_t(n), width);
    });
  });
}

// The snapshot's pair histories on the device, rows in saved order (the
// first list of a restart carries them over).
template <class Real, class Space>
PairHistories<Real, Space> load_pair_histories(const StateSnapshot& s) {
  using Mem = typename Space::memory_space;
  const int n = int(s.particles.size()), width = s.history_width;
  PairHistories<Real, Space> saved;
  saved.n_rows = n;
  saved.n_slots = int(s.list_gid.size());
  saved.offsets = Kokkos::View<int*, Mem>("tumbler::saved::offsets", n + 1);
  saved.nbr_gid = Kokkos::View<GlobalId*, Mem>("tumbler::saved::gid", std::max<std::size_t>(1, s.list_gid.size()));
  saved.hist = Kokkos::View<Real**, Mem>("tumbler::saved::hist", std::max<std::size_t>(1, s.list_gid.size()),
                                         std::size_t(width));
  if (!s.list_offsets.empty()) field_to_device(saved.offsets, s.list_offsets, std::size_t(n) + 1, 1);
  field_to_device(saved.nbr_gid, s.list_gid, s.list_gid.size(), 1);
  if (width > 0) field_to_device(saved.hist, s.list_hist, s.list_gid.size(), width);
  return saved;
}

// The pair histories `h` of n rows into the snapshot (none, or no list
// yet: empty rows).
template <class Real, class Space>
void save_pair_histories(const PairHistories<Real, Space>& h, int n, bool with_history, StateSnapshot& s) {
  if (!with_history || h.n_rows == 0) {
    s.list_offsets.assign(std::size_t(n) + 1, 0);
    return;
  }
  s.list_offsets = field_to_host<int>(h.offsets, std::size_t(n) + 1, 1);
  s.list_gid = field_to_host<std::int64_t>(h.nbr_gid, std::size_t(h.n_slots), 1);
  s.list_hist = field_to_host<double>(h.hist, std::size_t(h.n_slots), h.width());
}

}  // namespace tumbler
