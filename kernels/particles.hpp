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

#include "capacity.hpp"

namespace tumbler {

using GlobalId = std::int64_t;

constexpr int kMaxSpecies = 4;  // species a scene may name

// Device bytes of one entry (first index) of a view type: its value type
// times its static extents (the memory estimate sums them).
template <class V>
std::size_t entry_bytes() { return V::required_allocation_size(1); }

// What a particle field is for, beyond being allocated: which of the
// operations that move or keep particles take it (Particles::for_each_field).
enum class FieldRole {
  Motion,   // owned and ghost entries, carried; a ghost gets it every step (halo)
  Static,   // owned and ghost entries, carried; a ghost gets it at rebuilds (halo)
  Image,    // owned and ghost entries, 0 for owned ones; a ghost gets its own at rebuilds (halo)
  State,    // owned only, carried
  Scratch,  // owned only, rewritten every step or rebuild
};

// Carried: reordered, migrated, saved in snapshots and checkpoints, copied by
// extend, with its particle.
KOKKOS_INLINE_FUNCTION constexpr bool carried(FieldRole r) {
  return r == FieldRole::Motion || r == FieldRole::Static || r == FieldRole::State;
}

// Copies entry `from` of a field to entry `to` (every component).
template <class V>
KOKKOS_FORCEINLINE_FUNCTION void copy_entry(const V& view, int from, int to, int width) {
  if constexpr (V::rank == 1) view(to) = view(from);
  else
    for (int d = 0; d < width; ++d) view(to, d) = view(from, d);
}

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
  // a contact's history against the cylinder and the end plates (the law's
  // history_width per particle: tangential, then rolling; end plates only
  // with end walls, none without a history)
  View<Real**> hist_cyl, hist_end_lo, hist_end_hi;
  View<Real*> wall_torque_x;     // axial torque the particle exerts on the cylinder
  View<Real* [2]> plate_torque_x;  // ... on the end plates at x = 0 and x = L (end walls only)
  View<Real*> overlap_ratio;     // largest wall overlap / radius this step (pairs: measure_state)
  View<Real*> wall_const;        // the normal model's constant against a wall (set_wall_stiffness, at every rebuild)

  int n_local = 0;
  int n_ghost = 0;
  int history_width = 3;         // the law's history per contact (ContactModel::history_width)

  int n_total() const { return n_local + n_ghost; }
  int capacity() const { return int(x.extent(0)); }

  // Every field, declared once: visit(view, name, role, width) for each that
  // the scene has (the end-plate histories and torques only with end walls,
  // the wall histories only with a history). Allocation, growth, the memory estimate,
  // reordering, the halo records, both migrations, the snapshot, the
  // checkpoint and extend follow this list (the host copy of a state names
  // the same carried fields: StateSnapshot::for_each_field).
#if defined(__CUDACC__) && !defined(__clang__)
#pragma nv_exec_check_disable
#endif
  template <class Self, class F>
  KOKKOS_INLINE_FUNCTION static void for_each_field(Self& p, bool end_walls, F&& visit) {
    for_each_ghost_field(p, visit);
    using R = FieldRole;
    visit(p.f, "f", R::State, 3); visit(p.t, "t", R::State, 3); visit(p.x_build, "x_build", R::State, 3);
    if (p.history_width > 0) {
      visit(p.hist_cyl, "hist_cyl", R::State, p.history_width);
      if (end_walls) {
        visit(p.hist_end_lo, "hist_end_lo", R::State, p.history_width);
        visit(p.hist_end_hi, "hist_end_hi", R::State, p.history_width);
      }
    }
    visit(p.wall_torque_x, "wall_torque_x", R::Scratch, 1); visit(p.overlap_ratio, "overlap_ratio", R::Scratch, 1);
    if (end_walls) visit(p.plate_torque_x, "plate_torque_x", R::Scratch, 2);
    visit(p.wall_const, "wall_const", R::Scratch, 1);
  }

  // The first part of that list, the fields of ghost entries too (what a
  // halo sends). Both lists are callable in kernels (p: a Particles, const
  // or not).
#if defined(__CUDACC__) && !defined(__clang__)
#pragma nv_exec_check_disable
#endif
  template <class Self, class F>
  KOKKOS_INLINE_FUNCTION static void for_each_ghost_field(Self& p, F&& visit) {
    using R = FieldRole;
    visit(p.x, "x", R::Motion, 3); visit(p.v, "v", R::Motion, 3); visit(p.w, "w", R::Motion, 3);
    visit(p.radius, "radius", R::Static, 1); visit(p.mass, "mass", R::Static, 1);
    visit(p.species, "species", R::Static, 1); visit(p.gid, "gid", R::Static, 1);
    visit(p.image, "image", R::Image, 1);
  }

  // Grow (never shrink) to hold n entries, keeping the contents.
  void reserve(int n, bool end_walls) {
    const bool missing = (history_width > 0 && (hist_cyl.extent(0) < x.extent(0) ||
                                                (end_walls && hist_end_lo.extent(0) < x.extent(0)))) ||
                         (end_walls && plate_torque_x.extent(0) < x.extent(0));
    if (n <= capacity() && !missing) return;
    int cap = capacity();
    if (n > cap) cap = capacity_for(n);
    for_each_field(*this, end_walls, [&](auto& view, const char* name, FieldRole, int width) {
      using V = std::decay_t<decltype(view)>;
      if (view.extent(0) == 0) view = make_view<V>(name, cap, width);
      else if constexpr (V::rank_dynamic == 2) Kokkos::resize(view, cap, std::size_t(width));
      else Kokkos::resize(view, cap);
    });
  }

  // A field's view of n entries: its label "tumbler::name", its width where
  // the width is not in the type.
  template <class V>
  static V make_view(const char* name, std::size_t n, int width) {
    const std::string label = std::string("tumbler::") + name;
    if constexpr (V::rank_dynamic == 2) return V(label, n, std::size_t(width));
    else return V(label, n);
  }

  // Device bytes per entry (of the capacity).
  static std::size_t bytes_per_entry(bool end_walls, int history_width) {
    std::size_t bytes = 0;
    Particles none;
    none.history_width = history_width;
    for_each_field(none, end_walls, [&](auto& view, const char*, FieldRole, int width) {
      using V = std::decay_t<decltype(view)>;
      bytes += V::rank_dynamic == 2 ? sizeof(typename V::value_type) * std::size_t(width) : entry_bytes<V>();
    });
    return bytes;
  }
};

}  // namespace tumbler
