// What every new neighbor list gets before its first force evaluation, for
// either pair strategy: per slot kn (it depends only on the two radii and
// masses, so one pow() per pair per build instead of per contact per step;
// same formula, same pair orientation as the forces), and per row the split
// between neighbors with lower and higher gids (the row is sorted by gid),
// which tells the force kernels which side is canonical without reading the
// gids. "once" (Once = true) also finds, per owned neighbor, the slot of the
// reverse pair in its row (mirror, -1 for a ghost) and counts each row's
// lower-gid ghosts; its slots that the partner evaluates get a NaN kn, never
// read. "both" marks every slot touched (a new list: what a pair left behind
// is cleared at its first apart step).
#pragma once
#include "force_params.hpp"
#include "neighbor.hpp"
#include <limits>

namespace tumbler {

template <bool Once, class Space, class Real>
void prepare_rows(const Space& space, const ContactTable<Real>& table, const Particles<Real, Space>& p,
                  const NeighborList<Real, Space>& list, Kokkos::View<int*, typename Space::memory_space> touched,
                  Kokkos::View<int*, typename Space::memory_space> mirror,
                  Kokkos::View<int*, typename Space::memory_space> lower_ghosts) {
  const auto offsets = list.offsets;
  const auto nbr = list.nbr;
  const auto nbr_gid = list.nbr_gid;
  const auto kn = list.kn;
  const auto split = list.split;
  const int n_local = p.n_local;
  const Real not_read = std::numeric_limits<Real>::quiet_NaN();
  Kokkos::parallel_for(
      "tumbler::forces::prepare_pairs", Kokkos::RangePolicy<Space>(space, 0, list.n_rows), KOKKOS_LAMBDA(int i) {
        const GlobalId gi = p.gid(i);
        int first_higher = offsets(i + 1);
        for (int k = offsets(i + 1) - 1; k >= offsets(i) && nbr_gid(k) > gi; --k) first_higher = k;
        split(i) = first_higher;
        int n_lower_ghosts = 0;
        for (int k = offsets(i); k < offsets(i + 1); ++k) {
          const int j = nbr(k);
          const bool i_is_a = k >= first_higher;
          if (Once) {  // (not constexpr: CUDA lambdas cannot first capture inside one)
            int m = -1;
            if (j < n_local) {  // binary search for gid i in j's gid-sorted row
              int lo = offsets(j), hi = offsets(j + 1) - 1;
              while (lo <= hi) {
                const int mid = (lo + hi) / 2;
                if (nbr_gid(mid) < gi) lo = mid + 1;
                else if (nbr_gid(mid) > gi) hi = mid - 1;
                else { m = mid; break; }
              }
            }
            mirror(k) = m;
            if (!i_is_a && m < 0) ++n_lower_ghosts;
            if (!i_is_a && m >= 0) {  // evaluated from j's row: this slot's kn is never read
              kn(k) = not_read;
              continue;
            }
          } else {
            touched(k) = 1;
          }
          const int a = i_is_a ? i : j, b = i_is_a ? j : i;
          const Real ra = p.radius(a), rb = p.radius(b);
          const Real r_eff = ra * rb / (ra + rb);
          kn(k) = hooke_kn(table.pair[p.species(a)][p.species(b)], r_eff, pair_mass(p.mass(a), p.mass(b)));
        }
        if (Once) lower_ghosts(i) = n_lower_ghosts;
      });
}

}  // namespace tumbler
