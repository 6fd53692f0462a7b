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
#include <cstdint>

namespace tumbler {

using GlobalId = std::int64_t;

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
  View<Real*> wall_kn;           // stiffness against a wall (set_wall_stiffness, at every rebuild)

  int n_local = 0;
  int n_ghost = 0;

  int n_total() const { return n_local + n_ghost; }
  int capacity() const { return int(x.extent(0)); }

  // Grow (never shrink) to hold n entries, keeping the contents.
  void reserve(int n, bool end_walls) {
    if (n <= capacity() && (!end_walls || hist_end_lo.extent(0) >= x.extent(0))) return;
    int cap = capacity();
    if (n > cap) cap = n + n / 4 + 16;
    if (capacity() == 0) { allocate_labelled(cap, end_walls); return; }
    Kokkos::resize(x, cap); Kokkos::resize(v, cap); Kokkos::resize(w, cap);
    Kokkos::resize(radius, cap); Kokkos::resize(mass, cap);
    Kokkos::resize(species, cap); Kokkos::resize(gid, cap); Kokkos::resize(image, cap);
    Kokkos::resize(f, cap); Kokkos::resize(t, cap); Kokkos::resize(x_build, cap);
    Kokkos::resize(hist_cyl, cap);
    if (end_walls) { Kokkos::resize(hist_end_lo, cap); Kokkos::resize(hist_end_hi, cap); }
    Kokkos::resize(wall_torque_x, cap); Kokkos::resize(overlap_ratio, cap); Kokkos::resize(wall_kn, cap);
  }

 private:
  void allocate_labelled(int cap, bool end_walls) {
    x = View<Real* [3]>("tumbler::x", cap); v = View<Real* [3]>("tumbler::v", cap);
    w = View<Real* [3]>("tumbler::w", cap);
    radius = View<Real*>("tumbler::radius", cap); mass = View<Real*>("tumbler::mass", cap);
    species = View<int*>("tumbler::species", cap); gid = View<GlobalId*>("tumbler::gid", cap);
    image = View<int*>("tumbler::image", cap);
    f = View<Real* [3]>("tumbler::f", cap); t = View<Real* [3]>("tumbler::t", cap);
    x_build = View<Real* [3]>("tumbler::x_build", cap);
    hist_cyl = View<Real* [3]>("tumbler::hist_cyl", cap);
    if (end_walls) {
      hist_end_lo = View<Real* [3]>("tumbler::hist_end_lo", cap);
      hist_end_hi = View<Real* [3]>("tumbler::hist_end_hi", cap);
    }
    wall_torque_x = View<Real*>("tumbler::wall_torque_x", cap);
    overlap_ratio = View<Real*>("tumbler::overlap_ratio", cap);
    wall_kn = View<Real*>("tumbler::wall_kn", cap);
  }
};

}  // namespace tumbler
