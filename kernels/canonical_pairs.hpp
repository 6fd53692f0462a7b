// The packing behind pair strategy "once" (pairs_once.hpp): after each new
// list, every row's canonical pairs (its neighbors with higher gids) are
// packed row by row with what each pair carries, and each row's pairs with
// a lower-gid ghost (few: at the periodic seam or a slab face) into a small
// list of their own. Evaluating every pair once then streams only the
// packed pairs; the partner's share of each goes to the partner's packed
// lower slot (pair_out), written by exactly one thread.
#pragma once
#include "pair_prepare.hpp"

namespace tumbler {

// The canonical pairs of a list (each row's neighbors with higher gids, in
// row order), packed so that evaluating every pair once streams only them:
// the neighbor, its pair constant, the pair's current history and where the partner's share
// goes. Its rows' slots are all "upper", so split aliases offsets.
template <class Real, class Space>
struct CanonicalPairs {
  using Mem = typename Space::memory_space;
  Kokkos::View<int*, Mem> offsets;    // n_rows + 1
  Kokkos::View<int*, Mem> split;      // = offsets
  Kokkos::View<int*, Mem> nbr;        // entry index of the neighbor
  Kokkos::View<Real*, Mem> pair_const; // the normal model's constant of the pair (Hooke: kn, Hertz: R*)
  Kokkos::View<Real**, Mem> hist;     // history, the law's width per pair (current while stepping)
  Kokkos::View<int*, Mem> target;     // index in pair_out of the partner's share, -1 for a ghost
  Kokkos::View<int*, Mem> touched;    // the pair touched at the last evaluation, or the packing is new (1)
  int n_pairs = 0;
};

// The pairs of each row with a lower-gid ghost (few: at the periodic seam or
// a slab face), which the row evaluates itself with the ghost as "a": the
// list slot, pair constant and the history of each, packed row by row.
template <class Real, class Space>
struct GhostPairs {
  using Mem = typename Space::memory_space;
  Kokkos::View<int*, Mem> offsets;    // n_rows + 1
  Kokkos::View<int*, Mem> slot;       // the pair's slot in the list
  Kokkos::View<Real*, Mem> pair_const;
  Kokkos::View<Real**, Mem> hist;
};

// How many pairs a packing holds: canonical (upper) pairs, and the lower
// slots that receive a partner's share.
struct PackedCounts {
  int n_pairs = 0;
  int n_lower = 0;
};

// Packs `list` into `pairs` (offsets already sized for its rows) and
// `ghosts_out`, with the pair constants, the histories carried from the old
// list's and, for owned partners, where in the packed lower slots (pair_out)
// the partner's share goes; `pair_out` is sized for the lower slots. Needs
// split, mirror and the counts of lower ghosts (prepare_rows<true>). The
// buffers follow capacity.hpp's rule, all freed before any is reallocated.
template <class Normal, class Real, class Space>
PackedCounts pack_canonical_pairs(const Space& space, const ContactTable<Real>& table, const Particles<Real, Space>& p,
                                  const NeighborList<Real, Space>& list,
                                  Kokkos::View<const int*, typename Space::memory_space> mirror,
                                  Kokkos::View<const int*, typename Space::memory_space> lower_ghosts,
                                  const HistoryCarry<Real, Space>& carry, CanonicalPairs<Real, Space>& pairs,
                                  GhostPairs<Real, Space>& ghosts_out,
                                  Kokkos::View<Real* [6], typename Space::memory_space>& pair_out) {
  const auto offsets = list.offsets;
  const auto split = list.split;
  const auto c_offsets = pairs.offsets;
  const auto g_offsets = ghosts_out.offsets;
  const int n_rows = list.n_rows;
  int n_pairs = 0, n_ghost_pairs = 0;
  Kokkos::parallel_scan(
      "tumbler::forces::count_canonical", Kokkos::RangePolicy<Space>(space, 0, n_rows + 1),
      KOKKOS_LAMBDA(int i, int& sum, bool final) {
        if (final) c_offsets(i) = sum;
        if (i < n_rows) sum += offsets(i + 1) - split(i);
      },
      n_pairs);
  Kokkos::parallel_scan(
      "tumbler::forces::count_ghost_pairs", Kokkos::RangePolicy<Space>(space, 0, n_rows + 1),
      KOKKOS_LAMBDA(int i, int& sum, bool final) {
        if (final) g_offsets(i) = sum;
        if (i < n_rows) sum += lower_ghosts(i);
      },
      n_ghost_pairs);
  const int n_lower = list.n_slots - n_pairs;
  const bool tangential = carry.enabled();
  const int width = carry.width;
  const auto wrong_width = [&](const auto& hist, std::size_t need) {
    return tangential && (hist.extent(0) < need || int(hist.extent(1)) != width);
  };
  if (should_resize(pairs.nbr.extent(0), n_pairs) || wrong_width(pairs.hist, pairs.nbr.extent(0))) {
    const int cap = capacity_for(n_pairs);
    pairs = CanonicalPairs<Real, Space>{pairs.offsets, pairs.split, {}, {}, {}, {}, {}, 0};  // all freed first
    reallocate(pairs.nbr, "tumbler::pairs_once::canonical::nbr", cap);
    reallocate(pairs.pair_const, "tumbler::pairs_once::canonical::pair_const", cap);
    if (tangential) reallocate(pairs.hist, "tumbler::pairs_once::canonical::hist", cap, width);
    reallocate(pairs.target, "tumbler::pairs_once::canonical::target", cap);
    reallocate(pairs.touched, "tumbler::pairs_once::canonical::touched", cap);
  }
  pairs.n_pairs = n_pairs;
  if (should_resize(ghosts_out.slot.extent(0), n_ghost_pairs) || wrong_width(ghosts_out.hist, ghosts_out.slot.extent(0))) {
    const int cap = capacity_for(n_ghost_pairs);
    ghosts_out = GhostPairs<Real, Space>{ghosts_out.offsets, {}, {}, {}};  // all freed first
    reallocate(ghosts_out.slot, "tumbler::pairs_once::ghost_pairs::slot", cap);
    reallocate(ghosts_out.pair_const, "tumbler::pairs_once::ghost_pairs::pair_const", cap);
    if (tangential) reallocate(ghosts_out.hist, "tumbler::pairs_once::ghost_pairs::hist", cap, width);
  }
  if (should_resize(pair_out.extent(0), n_lower)) reallocate(pair_out, "tumbler::pairs_once::pair_out", capacity_for(n_lower));
  const NeighborList<Real, Space> full = list;
  const CanonicalPairs<Real, Space> packed = pairs;
  const GhostPairs<Real, Space> ghosts = ghosts_out;
  Kokkos::parallel_for(
      "tumbler::forces::pack_canonical", Kokkos::RangePolicy<Space>(space, 0, n_rows), KOKKOS_LAMBDA(int i) {
        const int lower_end = full.split(i), row_end = full.offsets(i + 1);
        int g = ghosts.offsets(i);
        for (int k = full.offsets(i); k < row_end; ++k) {
          const int j = full.nbr(k), m = mirror(k);
          if (k >= lower_end) {
            const int h = packed.offsets(i) + (k - lower_end);
            packed.nbr(h) = j;
            packed.pair_const(h) = pair_constant<Normal>(table, p, i, j);
            packed.target(h) = m >= 0 ? m - packed.offsets(j) : -1;  // j's lower slot m, packed
            packed.touched(h) = 1;  // new layout: the partner's slot holds nothing yet
          } else if (m < 0) {  // a lower-gid ghost: this row evaluates it, the ghost as "a"
            ghosts.slot(g) = k;
            ghosts.pair_const(g) = pair_constant<Normal>(table, p, j, i);
            ++g;
          }
        }
        if (!tangential) return;
        g = ghosts.offsets(i);
        carry_row(
            carry, i, full.offsets(i), row_end, [&](int k) { return p.gid(full.nbr(k)); },
            [&](int k, int q) {
              const auto carried = [&](int d) { return q >= 0 ? carry.old.hist(q, d) : Real(0); };
              if (k >= lower_end) {
                const int h = packed.offsets(i) + (k - lower_end);
                for (int d = 0; d < width; ++d) packed.hist(h, d) = carried(d);
              } else if (mirror(k) < 0) {
                for (int d = 0; d < width; ++d) ghosts.hist(g, d) = carried(d);
                ++g;
              }
            });
      });
  return {n_pairs, n_lower};
}

}  // namespace tumbler
