// Periodic wrap and spatial reordering of owned particles, both done only at
// neighbor rebuilds. Reordering by cell (the order Bins produces) keeps
// neighbors close in memory; results do not depend on it, since every sum is
// taken in global-id order.
#pragma once
#include "bin.hpp"

namespace tumbler {

// Bring axial positions back into [0, L). x - L is exact here (Sterbenz), and
// since images are re-derived at the same rebuild, pair vectors stay exact.
template <class Space, class Real>
void wrap_axial(const Space& space, Real length, const Particles<Real, Space>& p) {
  Kokkos::parallel_for(
      "tumbler::reorder::wrap", Kokkos::RangePolicy<Space>(space, 0, p.n_local), KOKKOS_LAMBDA(int i) {
        if (p.x(i, 0) >= length) p.x(i, 0) -= length;
        else if (p.x(i, 0) < Real(0)) p.x(i, 0) += length;
      });
}

template <class Space, class V>
void permute_rows(const Space& space, V& view, Kokkos::View<const int*, typename Space::memory_space> perm, int n,
                  int width) {
  if (view.extent(0) == 0) return;
  V copy;
  if constexpr (V::rank_dynamic == 2)
    copy = V(Kokkos::view_alloc(Kokkos::WithoutInitializing, view.label()), view.extent(0), view.extent(1));
  else
    copy = V(Kokkos::view_alloc(Kokkos::WithoutInitializing, view.label()), view.extent(0));
  using Policy = Kokkos::RangePolicy<Space>;
  if constexpr (V::rank == 1) {
    Kokkos::parallel_for("tumbler::reorder::permute", Policy(space, 0, n),
                         KOKKOS_LAMBDA(int i) { copy(i) = view(perm(i)); });
  } else {
    Kokkos::parallel_for("tumbler::reorder::permute", Policy(space, 0, n), KOKKOS_LAMBDA(int i) {
      for (int d = 0; d < width; ++d) copy(i, d) = view(perm(i), d);
    });
  }
  view = copy;
}

// Apply new -> old permutation `perm` to every carried field of the owned
// particles (Particles::for_each_field; the end-plate histories where
// allocated).
template <class Space, class Real>
void permute_particles(const Space& space, Particles<Real, Space>& p,
                       Kokkos::View<const int*, typename Space::memory_space> perm) {
  const int n = p.n_local;
  const bool end_plates = p.hist_end_lo.extent(0) > 0;
  Particles<Real, Space>::for_each_field(p, end_plates, [&](auto& view, const char*, FieldRole role, int width) {
    if (carried(role)) permute_rows(space, view, perm, n, width);
  });
}

// old_row(i) = the row particle i had in the previous neighbor list: perm(i)
// after a reordering, i otherwise (perm empty).
template <class Space>
void set_old_rows(const Space& space, Kokkos::View<const int*, typename Space::memory_space> perm,
                  Kokkos::View<int*, typename Space::memory_space> old_row, int n) {
  const bool identity = perm.extent(0) == 0;
  Kokkos::parallel_for("tumbler::reorder::old_row", Kokkos::RangePolicy<Space>(space, 0, n),
                       KOKKOS_LAMBDA(int i) { old_row(i) = identity ? i : perm(i); });
}

// x_build = x for owned particles (the reference of the rebuild criterion).
template <class Space, class Real>
void save_build_positions(const Space& space, const Particles<Real, Space>& p) {
  Kokkos::parallel_for("tumbler::rebuild::x_build", Kokkos::RangePolicy<Space>(space, 0, p.n_local), KOKKOS_LAMBDA(int i) {
    for (int d = 0; d < 3; ++d) p.x_build(i, d) = p.x(i, d);
  });
}

}  // namespace tumbler
