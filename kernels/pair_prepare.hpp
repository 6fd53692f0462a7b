// What every new neighbor list gets before its first force evaluation, for
// either pair strategy: per row the split between neighbors with lower and
// higher gids (the row is sorted by gid), which tells the force kernels
// which side is canonical without reading the gids, and, per pair, the
// normal model's pair constant (pair_constant: Hooke's kn depends only on
// the two radii and masses, so one pow() per pair per build instead of per
// contact per step; Hertz keeps R*; same formula, same pair orientation as
// the forces). "once" (Once = true) also finds, per owned
// neighbor, the slot of the reverse pair in its row (mirror, -1 for a
// ghost) and counts each row's lower-gid ghosts.
#pragma once
#include "force_params.hpp"
#include "neighbor.hpp"
#include "pair_histories.hpp"

namespace tumbler {

// Normal's constant of the pair (a, b), a the lower gid.
template <class Normal, class Space, class Real>
KOKKOS_INLINE_FUNCTION Real pair_constant(const ContactTable<Real>& table, const Particles<Real, Space>& p, int a,
                                          int b) {
  const Real ra = p.radius(a), rb = p.radius(b);
  const Real r_eff = ra * rb / (ra + rb);
  return Normal::pair_constant(table.pair[p.species(a)][p.species(b)], r_eff, pair_mass(p.mass(a), p.mass(b)));
}

// Where gid sits among the neighbors nbr[lo, end) (sorted by gid), -1 if absent.
template <class Space, class Real, class Nbr>
KOKKOS_INLINE_FUNCTION int find_by_gid(const Particles<Real, Space>& p, const Nbr& nbr, int lo, int end, GlobalId gid) {
  int hi = end - 1;
  while (lo <= hi) {
    const int mid = (lo + hi) / 2;
    const GlobalId g = p.gid(nbr(mid));
    if (g < gid) lo = mid + 1;
    else if (g > gid) hi = mid - 1;
    else return mid;
  }
  return -1;
}

template <bool Once, class Space, class Real>
void prepare_rows(const Space& space, const Particles<Real, Space>& p, const NeighborList<Real, Space>& list,
                  Kokkos::View<int*, typename Space::memory_space> mirror,
                  Kokkos::View<int*, typename Space::memory_space> lower_ghosts) {
  const auto offsets = list.offsets;
  const auto nbr = list.nbr;
  const auto split = list.split;
  const int n_local = p.n_local;
  Kokkos::parallel_for(
      "tumbler::forces::prepare_pairs", Kokkos::RangePolicy<Space>(space, 0, list.n_rows), KOKKOS_LAMBDA(int i) {
        const GlobalId gi = p.gid(i);
        int first_higher = offsets(i + 1);
        for (int k = offsets(i + 1) - 1; k >= offsets(i) && p.gid(nbr(k)) > gi; --k) first_higher = k;
        split(i) = first_higher;
        if (!Once) return;  // (not constexpr: CUDA lambdas cannot first capture inside one)
        int n_lower_ghosts = 0;
        for (int k = offsets(i); k < offsets(i + 1); ++k) {
          const int j = nbr(k);
          const int m = j < n_local ? find_by_gid(p, nbr, offsets(j), offsets(j + 1), gi) : -1;
          mirror(k) = m;
          if (k < first_higher && m < 0) ++n_lower_ghosts;
        }
        lower_ghosts(i) = n_lower_ghosts;
      });
}

}  // namespace tumbler
