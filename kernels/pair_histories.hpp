// The pair histories of a neighbor list keyed by global ids: per owned row
// (in the list's particle order) the neighbor's gid and the history (the
// law's history_width values: tangential, then rolling) of every pair that
// carries one, gid-sorted like the row. A pair
// whose history is exactly +0 is left out: a pair missing here starts at +0,
// so leaving it out changes no bit. This is what a rebuild carries
// histories from, what migration moves with its particles and what a
// checkpoint saves. It is made at each rebuild and freed after it, so a
// run holds one neighbor list, not two (docs/architecture.md, "Pair
// strategies").
#pragma once
#include <cstring>

#include "particles.hpp"

namespace tumbler {

template <class Real, class Space>
struct PairHistories {
  using Mem = typename Space::memory_space;
  Kokkos::View<int*, Mem> offsets;       // n_rows + 1
  Kokkos::View<GlobalId*, Mem> nbr_gid;  // the neighbor's global id
  Kokkos::View<Real**, Mem> hist;        // the pair's history, width() per pair
  int n_rows = 0;
  int n_slots = 0;

  int width() const { return int(hist.extent(1)); }
  // Device bytes per kept pair (of history width values) and per row.
  static std::size_t bytes_per_slot(int width) { return entry_bytes<decltype(nbr_gid)>() + sizeof(Real) * std::size_t(width); }
  static std::size_t bytes_per_row() { return entry_bytes<decltype(offsets)>(); }
};

// True unless every bit of history row k is zero (a -0 component is kept).
template <class View>
KOKKOS_INLINE_FUNCTION bool carries_history(const View& h, int k) {
  using Real = typename View::non_const_value_type;
  for (int d = 0; d < int(h.extent(1)); ++d) {
    const Real value = h(k, d);
    unsigned char bytes[sizeof value];
    std::memcpy(bytes, &value, sizeof value);
    for (unsigned char b : bytes)
      if (b != 0) return true;
  }
  return false;
}

// The histories of n_rows rows (the owned particles of p, in their
// current order), width values per pair: walk(i, emit) calls
// emit(neighbor gid, view, k), the pair's history being row k of view, for
// the pairs of row i in gid order (each pair strategy knows where its
// histories are: PairsBoth::histories, PairsOnce::histories).
template <class Real, class Space, class Walk>
PairHistories<Real, Space> collect_histories(const Space& space, int n_rows, int width, const Walk& walk) {
  using Mem = typename Space::memory_space;
  PairHistories<Real, Space> out;
  const int n = n_rows;
  if (n == 0) return out;
  out.n_rows = n;
  out.offsets = Kokkos::View<int*, Mem>(Kokkos::view_alloc(Kokkos::WithoutInitializing, "tumbler::histories::offsets"), n + 1);
  const auto offsets = out.offsets;
  Kokkos::parallel_scan(
      "tumbler::histories::count", Kokkos::RangePolicy<Space>(space, 0, n + 1),
      KOKKOS_LAMBDA(int i, int& acc, bool final) {
        if (final) offsets(i) = acc;
        if (i == n) return;
        walk(i, [&](GlobalId, const auto& h, int k) { acc += carries_history(h, k) ? 1 : 0; });
      },
      out.n_slots);
  const int slots = out.n_slots > 0 ? out.n_slots : 1;
  out.nbr_gid = Kokkos::View<GlobalId*, Mem>(Kokkos::view_alloc(Kokkos::WithoutInitializing, "tumbler::histories::nbr_gid"), slots);
  out.hist = Kokkos::View<Real**, Mem>(Kokkos::view_alloc(Kokkos::WithoutInitializing, "tumbler::histories::hist"), slots,
                                       std::size_t(width));
  const auto gid = out.nbr_gid;
  const auto kept = out.hist;
  Kokkos::parallel_for(
      "tumbler::histories::fill", Kokkos::RangePolicy<Space>(space, 0, n), KOKKOS_LAMBDA(int i) {
        int s = offsets(i);
        walk(i, [&](GlobalId g, const auto& h, int k) {
          if (!carries_history(h, k)) return;
          gid(s) = g;
          for (int d = 0; d < width; ++d) kept(s, d) = h(k, d);
          ++s;
        });
      });
  return out;
}

// What a new list's pairs take their histories from: the
// previous list's histories and old_row[i], the row particle i had in it
// (-1: none, e.g. a new arrival). Pairs in both keep their history, others
// start at 0. width: the law's history per pair (0: the scene has none).
template <class Real, class Space>
struct HistoryCarry {
  PairHistories<Real, Space> old;
  Kokkos::View<const int*, typename Space::memory_space> old_row;
  int width;
  bool enabled() const { return width > 0; }
};

// For the slots a in [begin, end) of row i (gid_of(a) ascending) call
// put(a, q): q the pair's index in the old histories, or -1 (it starts at 0).
// A merge: each row's histories are gid-sorted too.
template <class Real, class Space, class GidOf, class Put>
KOKKOS_INLINE_FUNCTION void carry_row(const HistoryCarry<Real, Space>& from, int i, int begin, int end,
                                      const GidOf& gid_of, const Put& put) {
  int q = 0, q_end = 0;
  if (from.old.n_slots > 0 && from.old_row(i) >= 0) {
    q = from.old.offsets(from.old_row(i));
    q_end = from.old.offsets(from.old_row(i) + 1);
  }
  for (int a = begin; a < end; ++a) {
    const GlobalId g = gid_of(a);
    while (q < q_end && from.old.nbr_gid(q) < g) ++q;
    put(a, q < q_end && from.old.nbr_gid(q) == g ? q : -1);
  }
}

}  // namespace tumbler
