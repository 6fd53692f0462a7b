// Pair strategy "once": a pair of owned particles is evaluated only by its
// canonical side (lower gid), streamed from the packed CanonicalPairs. That
// side sums the upper part of its row (see RowSum) as it goes and writes the
// force and torque on the partner into the partner's packed lower slot
// (pair_out), so every slot is written by exactly one thread and no atomics
// are needed. Ghost pairs are evaluated from the owned side; those in the
// lower part go to the row's own slot. A second kernel sums the lower part of
// each row from its slots and adds the upper part: bitwise the same forces as
// "both" with half the contact evaluations, and only half of each row
// streamed per step. Suits CPUs. It owns what a pair carries (the normal
// model's pair constant, the tangential history), once per pair: in its
// packed canonical pairs, and for the lower-gid ghosts in a small packed
// list of their own (canonical_pairs.hpp).
#pragma once
#include "body_forces.hpp"
#include "canonical_pairs.hpp"
#include "pair_prepare.hpp"
#include "pair_stream.hpp"

namespace tumbler {

// Row i's histories, slot by slot (collect_histories' walk; at namespace
// scope: CUDA allows no private type in a device lambda's captures): a
// canonical pair's from its packed pair (the row's own for its upper slots,
// the partner's for an owned lower one, found by gid in the partner's
// gid-sorted packed row), a lower ghost's from GhostPairs.
template <class Real, class Space>
struct OnceSlotWalk {
  NeighborList<Real, Space> list;
  Particles<Real, Space> p;
  CanonicalPairs<Real, Space> pairs;
  GhostPairs<Real, Space> ghosts;
  template <class Emit>
  KOKKOS_INLINE_FUNCTION void operator()(int i, const Emit& emit) const {
    int g = ghosts.offsets(i);
    const int lower_end = list.split(i);
    const GlobalId gi = p.gid(i);
    for (int k = list.offsets(i); k < list.offsets(i + 1); ++k) {
      const int j = list.nbr(k);
      int h = -1;
      if (k >= lower_end) h = pairs.offsets(i) + (k - lower_end);
      else if (j < p.n_local) h = find_by_gid(p, pairs.nbr, pairs.offsets(j), pairs.offsets(j + 1), gi);
      if (h >= 0) emit(p.gid(j), pairs.hist, h);
      else { emit(p.gid(j), ghosts.hist, g); ++g; }
    }
  }
};

// Asks for the cache lines of row q's partners' shares (its packed lower
// slots, pair_out), which the rows before it write scattered over the next
// rows: fetched ahead of the writes, they no longer stall the pair kernel
// once the step's data have left the cache. Host only (a CPU's prefetch).
template <class Out, class Offsets, class Split, class Packed>
KOKKOS_INLINE_FUNCTION void prefetch_shares(const Out& out, const Offsets& offsets, const Split& split,
                                            const Packed& packed, int q) {
#if !defined(__CUDA_ARCH__) && !defined(__HIP_DEVICE_COMPILE__)
  if constexpr (std::is_same_v<typename Out::array_layout, Kokkos::LayoutRight>) {  // a row's shares, one run
    const char* lo = reinterpret_cast<const char*>(out.data() + out.extent(1) * (offsets(q) - packed(q)));
    const char* hi = reinterpret_cast<const char*>(out.data() + out.extent(1) * (split(q) - packed(q)));
    for (const char* c = lo; c < hi; c += 64) __builtin_prefetch(c, 1);
  }
#else
  (void)out; (void)offsets; (void)split; (void)packed; (void)q;
#endif
}

// Host tuning of the pair kernel, decided by the host code (src/sim):
// prefetch the partners' shares `prefetch_rows` rows ahead once the step's
// pair data exceed `cache_bytes` (the host's last-level cache). The default
// prefetches nothing.
struct OnceTuning {
  std::size_t cache_bytes = ~std::size_t(0);
  int prefetch_rows = 0;
};

// What the pair kernel does with the rows it streams (stream_pairs' sink):
// the row's own share of each canonical pair summed in `upper`, the
// partner's written to its packed lower slot, zeros there once the pair is
// apart; at a row's end its upper sum parked in f and t for the sum kernel.
template <class Real, class Space, class Out>
struct OnceRowSink {
  const Particles<Real, Space>& p;
  const NeighborList<Real, Space>& list;
  const CanonicalPairs<Real, Space>& pairs;
  const Out& out;
  int ahead;  // rows ahead whose shares are prefetched (0: none)
  RowSum<Real> upper{};

  KOKKOS_INLINE_FUNCTION int from(int r) const { return pairs.offsets(r); }
  KOKKOS_INLINE_FUNCTION int to(int r) const { return pairs.offsets(r + 1); }
  KOKKOS_INLINE_FUNCTION void apart(int, int h) const {  // the sum kernel adds every slot
    const int m = pairs.target(h);
    if (m >= 0)
      for (int c = 0; c < 6; ++c) out(m, c) = 0;
  }
  template <int W>
  KOKKOS_INLINE_FUNCTION void consume(const LaneOutcome<Real, W>& o, int, int h) {
    upper.add(o.f_i, o.t_i);
    const int m = pairs.target(h);
    if (m < 0) return;  // a ghost partner: its owner computes its force
    out(m, 0) = -o.f_i.x; out(m, 1) = -o.f_i.y; out(m, 2) = -o.f_i.z;
    out(m, 3) = o.t_partner.x; out(m, 4) = o.t_partner.y; out(m, 5) = o.t_partner.z;
  }
  KOKKOS_INLINE_FUNCTION void end_row(int r) {
    if (ahead > 0 && r + ahead < p.n_local) prefetch_shares(out, list.offsets, list.split, pairs.offsets, r + ahead);
    store3(p.f, r, upper.f);
    store3(p.t, r, upper.t);
    upper = RowSum<Real>();
  }
};

template <class Real, class Space>
class PairsOnce {
 public:
  using Mem = typename Space::memory_space;
  static constexpr const char* name = "once";

  // After every new list (see pair_prepare.hpp): mirrors, then the packing,
  // with the histories carried from the old list's. The mirrors and the
  // counts of lower ghosts serve only the packing, so they live only here.
  template <class Normal>
  void prepare(const Space& space, const ContactTable<Real>& table, const Particles<Real, Space>& p,
               const NeighborList<Real, Space>& list, const HistoryCarry<Real, Space>& carry) {
    if (pairs_.offsets.extent(0) < list.offsets.extent(0)) {
      pairs_.split = {};
      reallocate(pairs_.offsets, "tumbler::pairs_once::canonical::offsets", list.offsets.extent(0));
      pairs_.split = pairs_.offsets;
      reallocate(ghosts_.offsets, "tumbler::pairs_once::ghost_pairs::offsets", list.offsets.extent(0));
    }
    Kokkos::View<int*, Mem> mirror, lower_ghosts;
    reallocate(mirror, "tumbler::pairs_once::mirror", list.n_slots);
    reallocate(lower_ghosts, "tumbler::pairs_once::lower_ghosts", list.n_rows);
    prepare_rows<true>(space, p, list, mirror, lower_ghosts);
    const PackedCounts packed =
        pack_canonical_pairs<Normal>(space, table, p, list, Kokkos::View<const int*, Mem>(mirror),
                                     Kokkos::View<const int*, Mem>(lower_ghosts), carry, pairs_, ghosts_, pair_out_);
    // Prefetch the shares rows ahead only where the step's pair data exceed
    // the host's last-level cache: the pair kernel 1.12x faster on a settled
    // bed of 1e6 particles, 0.9x at 2e4, whose data stay in the cache
    // (perf/results/changes.md, "Prefetching the partners' shares").
    const std::size_t pair_bytes = std::size_t(packed.n_lower) * entry_bytes<decltype(pair_out_)>() +
                                   std::size_t(packed.n_pairs) * bytes_per_pair(carry.width);
    shares_ahead_ = Kokkos::SpaceAccessibility<Kokkos::HostSpace, Mem>::accessible && pair_bytes > tuning_.cache_bytes
                        ? tuning_.prefetch_rows : 0;
  }

  // The host's tuning of the pair kernel (OnceTuning); kept across lists.
  void set_tuning(const OnceTuning& tuning) { tuning_ = tuning; }

  // f, t (pairs, walls, gravity) of every owned particle; W: lanes per batch.
  template <class Model, int W = lanes_of<Space, Real>()>
  void compute(const Space& space, const ForceParams<Real>& prm, const Particles<Real, Space>& p,
               const NeighborList<Real, Space>& list) const {
    constexpr int R = rows_per_chunk<W>();
    const int n = p.n_local;
    const auto out = pair_out_;
    const int ahead = shares_ahead_;
    const CanonicalPairs<Real, Space> pairs = pairs_;
    const GhostPairs<Real, Space> ghosts = ghosts_;
    Kokkos::parallel_for(
        "tumbler::forces::pairs", Kokkos::RangePolicy<Space>(space, 0, (n + R - 1) / R), KOKKOS_LAMBDA(int chunk) {
          const int first = chunk * R, last = first + R < n ? first + R : n;
          // ghosts with a lower gid (few: at the periodic seam or a slab face),
          // one at a time from the full list; summed by the second kernel from
          // the row's own slot
          for (int r = first; r < last; ++r)
            for (int q = ghosts.offsets(r); q < ghosts.offsets(r + 1); ++q) {
              const int k = ghosts.slot(q);
              const int slot = k - pairs.offsets(r);
              const PairGeometry<Real> geo = pair_geometry(prm.length, p, list, r, k, false);
              if (!geo.touching) {
                drop_history<Model>(ghosts, q);
                for (int c = 0; c < 6; ++c) out(slot, c) = 0;
                continue;
              }
              PairBatch<Real, 1> g{};
              load_pair<Model>(prm, p, ghosts, geo, q, false, g, 0);
              contact_lanes<Model>(g, prm);
              store_history<Model>(ghosts, g, 0, q);
              const LaneOutcome<Real, 1> o(g, 0);
              out(slot, 0) = o.f_i.x; out(slot, 1) = o.f_i.y; out(slot, 2) = o.f_i.z;
              out(slot, 3) = o.t_i.x; out(slot, 4) = o.t_i.y; out(slot, 5) = o.t_i.z;
            }
          OnceRowSink<Real, Space, decltype(out)> sink{p, list, pairs, out, ahead};
          stream_pairs<Model, W>(prm, p, pairs, first, last, sink);
        });
    Kokkos::parallel_for(
        "tumbler::forces::sum", Kokkos::RangePolicy<Space>(space, 0, n), KOKKOS_LAMBDA(int i) {
          RowSum<Real> lower;
          lower.f = p.mass(i) * prm.gravity;
          const int packed = pairs.offsets(i);  // lower slot k sits at k - packed
          for (int k = list.offsets(i) - packed, end = list.split(i) - packed; k < end; ++k)  // zeros where apart
            lower.add({out(k, 0), out(k, 1), out(k, 2)}, {out(k, 3), out(k, 4), out(k, 5)});
          lower.add(load3(p.f, i), load3(p.t, i));  // the upper sum
          finish_particle<Model>(prm, p, i, lower.f, lower.t);
        });
  }

  // The pairs' current histories by gid, each row's slots in order (OnceSlotWalk).
  PairHistories<Real, Space> histories(const Space& space, const Particles<Real, Space>& p,
                                       const NeighborList<Real, Space>& list) const {
    if (list.n_rows == 0 || list.n_rows != p.n_local || pairs_.hist.extent(0) == 0) return {};
    return collect_histories<Real>(space, list.n_rows, int(pairs_.hist.extent(1)),
                                   OnceSlotWalk<Real, Space>{list, p, pairs_, ghosts_});
  }

  // Device bytes per slot of the list (of the capacity): its mirror (at a
  // rebuild), and for half the slots a packed pair, for the other half a
  // partner's share. (The lower-gid ghost pairs, a few per cent of the
  // slots, are left out.)
  static std::size_t bytes_per_slot(int history_width) {
    return sizeof(int) + (bytes_per_pair(history_width) + entry_bytes<decltype(pair_out_)>()) / 2;  // sizeof(int): the mirror
  }
  static std::size_t bytes_per_pair(int history_width) {  // a packed canonical pair
    using C = CanonicalPairs<Real, Space>;
    return entry_bytes<decltype(C::nbr)>() + entry_bytes<decltype(C::pair_const)>() +
           sizeof(Real) * std::size_t(history_width) + entry_bytes<decltype(C::target)>() +
           entry_bytes<decltype(C::touched)>();
  }
  static std::size_t bytes_per_row() {  // the offsets, and the count of lower ghosts (at a rebuild)
    return entry_bytes<decltype(CanonicalPairs<Real, Space>::offsets)>() +
           entry_bytes<decltype(GhostPairs<Real, Space>::offsets)>() + sizeof(int);
  }

 private:
  CanonicalPairs<Real, Space> pairs_;     // the pairs each row evaluates, packed
  GhostPairs<Real, Space> ghosts_;        // and its lower-gid ghost pairs
  Kokkos::View<Real* [6], Mem> pair_out_; // per lower slot, packed (slot k of row i at k - pairs_.offsets(i)):
                                          // force and torque on the row's particle
  OnceTuning tuning_;
  int shares_ahead_ = 0;                  // rows ahead whose shares the pair kernel prefetches (0: none)
};

}  // namespace tumbler
