// Particle state as structure of arrays: one Kokkos::View per field.
// Index ranges: owned particles [0, n_local), ghost copies after them
// [n_local, n_local + n_ghost). Units SI (m, m/s, rad/s, N, N m, kg).
//
// Positions are stored "raw" (the owner's coordinates, never shifted) with an
// integer periodic image per entry: the entity sits at x + image * L along
// the axis. Pair displacements are formed as (x_a - x_b) + (image_a -
// image_b) * L, so both partners of a pair see bitwise the same vector, on
// one rank or many (pair_geometry in neighbor.hpp).
#pragma once
#include <Kokkos_Core.hpp>
#include <cstddef>
#include <cstdint>
#include <string>
#include <type_traits>

namespace tumbler {

using GlobalId = std::int64_t;

// Device bytes of one entry (first index) of a view type: its value type
// times its static extents (the memory estimate sums them).
template <class V>
std::size_t entry_bytes() { return V::required_allocation_size(1); }

template <class Real, class Space>
struct Particles {
  using memory_space = typename Space::memory_space;
  template <class T> using View = Kokkos::View<T, memory_space>;

  // owned + ghost entries
  View<Real* [3]> x, v, w;       // position (raw), velocity, angular velocity
  View<Real*> radius, mass;
  View<int*> species;
  View<GlobalId*> gid;
  View<int*> image;              // periodic image along the axis
  // owned only
  View<Real* [3]> f, t;          // force, torque
  View<Real* [3]> x_build;       // position at the last neighbor build
  View<Real* [3]> hist_cyl;      // tangential history against the cylinder
  View<Real* [3]> hist_end_lo, hist_end_hi;  // against the end plates (allocated only if used)
  View<Real*> wall_torque_x;     // axial torque the particle exerts on the cylinder
  View<Real*> overlap_ratio;     // largest wall overlap / radius this step (pairs: measure_state)
  View<Real*> wall_const;        // the normal model's constant against a wall (set_wall_stiffness, at every rebuild)

  int n_local = 0;
  int n_ghost = 0;

  int n_total() const { return n_local + n_ghost; }
  int capacity() const { return int(x.extent(0)); }

  // Every field with its label, the end-plate histories only with end
  // walls: the one list that allocation, growth and the memory estimate use.
  template <class F>
  void for_each_field(bool end_walls, F&& visit) {
    visit(x, "tumbler::x"); visit(v, "tumbler::v"); visit(w, "tumbler::w");
    visit(radius, "tumbler::radius"); visit(mass, "tumbler::mass");
    visit(species, "tumbler::species"); visit(gid, "tumbler::gid"); visit(image, "tumbler::image");
    visit(f, "tumbler::f"); visit(t, "tumbler::t"); visit(x_build, "tumbler::x_build");
    visit(hist_cyl, "tumbler::hist_cyl");
    if (end_walls) { visit(hist_end_lo, "tumbler::hist_end_lo"); visit(hist_end_hi, "tumbler::hist_end_hi"); }
    visit(wall_torque_x, "tumbler::wall_torque_x"); visit(overlap_ratio, "tumbler::overlap_ratio");
    visit(wall_const, "tumbler::wall_const");
  }

  // Grow (never shrink) to hold n entries, keeping the contents.
  void reserve(int n, bool end_walls) {
    if (n <= capacity() && (!end_walls || hist_end_lo.extent(0) >= x.extent(0))) return;
    int cap = capacity();
    if (n > cap) cap = n + n / 4 + 16;
    for_each_field(end_walls, [&](auto& view, const char* label) {
      using V = std::decay_t<decltype(view)>;
      if (view.extent(0) == 0) view = V(std::string(label), cap);
      else Kokkos::resize(view, cap);
    });
  }

  // Device bytes per entry (of the capacity).
  static std::size_t bytes_per_entry(bool end_walls) {
    std::size_t bytes = 0;
    Particles none;
    none.for_each_field(end_walls, [&](auto& view, const char*) {
      bytes += entry_bytes<std::decay_t<decltype(view)>>();
    });
    return bytes;
  }
};

}  // namespace tumbler
