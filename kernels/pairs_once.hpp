// Pair strategy "once": a pair of owned particles is evaluated only by its
// canonical side (lower gid), streamed from the packed CanonicalPairs. That
// side sums the upper part of its row (see RowSum) as it goes and writes the
// force and torque on the partner into the partner's packed lower slot
// (pair_out), so every slot is written by exactly one thread and no atomics
// are needed. Ghost pairs are evaluated from the owned side; those in the
// lower part go to the row's own slot. A second kernel sums the lower part of
// each row from its slots and adds the upper part: bitwise the same forces as
// "both" with half the contact evaluations, and only half of each row
// streamed per step. Suits CPUs. It owns everything only it needs; the
// canonical histories live in its packed pairs while it steps, and
// write_history puts them back into the list (both slots of each pair).
#pragma once
#include "body_forces.hpp"
#include "pair_prepare.hpp"
#include "pair_stream.hpp"

namespace tumbler {

// The canonical pairs of a list (each row's neighbors with higher gids, in
// row order), packed so that evaluating every pair once streams only them:
// the neighbor, kn, the pair's current history and where the partner's share
// goes. Its rows' slots are all "upper", so split aliases offsets.
template <class Real, class Space>
struct CanonicalPairs {
  using Mem = typename Space::memory_space;
  Kokkos::View<int*, Mem> offsets;    // n_rows + 1
  Kokkos::View<int*, Mem> split;      // = offsets
  Kokkos::View<int*, Mem> nbr;        // entry index of the neighbor
  Kokkos::View<Real*, Mem> kn;        // normal stiffness of the pair
  Kokkos::View<Real* [3], Mem> hist;  // tangential history (current while stepping)
  Kokkos::View<int*, Mem> target;     // index in pair_out of the partner's share, -1 for a ghost
  Kokkos::View<int*, Mem> touched;    // the pair touched at the last evaluation, or the packing is new (1)
  int n_pairs = 0;
};

template <class Real, class Space>
class PairsOnce {
 public:
  using Mem = typename Space::memory_space;
  static constexpr const char* name = "once";

  // After every new list (see pair_prepare.hpp): mirrors, then the packing.
  void prepare(const Space& space, const ContactTable<Real>& table, const Particles<Real, Space>& p,
               const NeighborList<Real, Space>& list) {
    if (int(mirror_.extent(0)) < list.n_slots)
      mirror_ = Kokkos::View<int*, Mem>(Kokkos::view_alloc(Kokkos::WithoutInitializing, "tumbler::neighbor::mirror"),
                                        list.nbr.extent(0));
    if (int(row_out_.extent(0)) < list.n_rows) {
      const auto rows = list.offsets.extent(0);
      row_out_ = Kokkos::View<Real* [6], Mem>(Kokkos::view_alloc(Kokkos::WithoutInitializing, "tumbler::neighbor::row_out"), rows);
      lower_ghosts_ =
          Kokkos::View<int*, Mem>(Kokkos::view_alloc(Kokkos::WithoutInitializing, "tumbler::neighbor::lower_ghosts"), rows);
      pairs_.offsets = Kokkos::View<int*, Mem>(
          Kokkos::view_alloc(Kokkos::WithoutInitializing, "tumbler::neighbor::canonical::offsets"), rows);
      pairs_.split = pairs_.offsets;
    }
    prepare_rows<true>(space, table, p, list, Kokkos::View<int*, Mem>(), mirror_, lower_ghosts_);
    pack(space, list);
  }

  // f, t (pairs, walls, gravity) of every owned particle; W: lanes per batch.
  template <class Model, int W = lanes_of<Space, Real>()>
  void compute(const Space& space, const ForceParams<Real>& prm, const Particles<Real, Space>& p,
               const NeighborList<Real, Space>& list) const {
    constexpr int R = rows_per_chunk<W>();
    const int n = p.n_local;
    const auto out = pair_out_;
    const auto upper_sum = row_out_;
    const auto mirror = mirror_;
    const auto lower_ghosts = lower_ghosts_;
    const CanonicalPairs<Real, Space> pairs = pairs_;
    Kokkos::parallel_for(
        "tumbler::forces::pairs", Kokkos::RangePolicy<Space>(space, 0, (n + R - 1) / R), KOKKOS_LAMBDA(int chunk) {
          const int first = chunk * R, last = first + R < n ? first + R : n;
          // ghosts with a lower gid (few: at the periodic seam or a slab face),
          // one at a time from the full list; summed by the second kernel from
          // the row's own slot
          for (int r = first; r < last; ++r)
            for (int k = list.offsets(r); lower_ghosts(r) > 0 && k < list.split(r); ++k) {
              if (mirror(k) >= 0) continue;  // the partner's thread does this pair
              const int slot = k - pairs.offsets(r);
              const PairGeometry<Real> geo = pair_geometry(prm.length, p, list, r, k, false);
              if (!geo.touching) {
                drop_history<Model>(list, k);
                for (int c = 0; c < 6; ++c) out(slot, c) = 0;
                continue;
              }
              PairBatch<Real, 1> g{};
              load_pair<Model>(prm, p, list, geo, k, false, g, 0);
              contact_lanes<Model>(g, prm);
              store_history<Model>(list, g, 0, k);
              const LaneOutcome<Real, 1> o(g, 0);
              out(slot, 0) = o.f_i.x; out(slot, 1) = o.f_i.y; out(slot, 2) = o.f_i.z;
              out(slot, 3) = o.t_i.x; out(slot, 4) = o.t_i.y; out(slot, 5) = o.t_i.z;
            }
          RowSum<Real> upper;
          stream_pairs<Model, W>(
              prm, p, pairs, first, last, [&](int r) { return pairs.offsets(r); },
              [&](int r) { return pairs.offsets(r + 1); },
              [&](int, int h) {  // apart: the partner's slot gets zeros (the sum kernel adds every slot)
                const int m = pairs.target(h);
                if (m >= 0)
                  for (int c = 0; c < 6; ++c) out(m, c) = 0;
              },
              [&](const LaneOutcome<Real, W>& o, int, int h) {
                upper.add(o.f_i, o.t_i);
                const int m = pairs.target(h);
                if (m < 0) return;  // a ghost partner: its owner computes its force
                out(m, 0) = -o.f_i.x; out(m, 1) = -o.f_i.y; out(m, 2) = -o.f_i.z;
                out(m, 3) = o.t_partner.x; out(m, 4) = o.t_partner.y; out(m, 5) = o.t_partner.z;
              },
              [&](int r) {
                upper_sum(r, 0) = upper.f.x; upper_sum(r, 1) = upper.f.y; upper_sum(r, 2) = upper.f.z;
                upper_sum(r, 3) = upper.t.x; upper_sum(r, 4) = upper.t.y; upper_sum(r, 5) = upper.t.z;
                upper = RowSum<Real>();
              });
        });
    Kokkos::parallel_for(
        "tumbler::forces::sum", Kokkos::RangePolicy<Space>(space, 0, n), KOKKOS_LAMBDA(int i) {
          RowSum<Real> lower;
          lower.f = p.mass(i) * prm.gravity;
          const int packed = pairs.offsets(i);  // lower slot k sits at k - packed
          for (int k = list.offsets(i) - packed, end = list.split(i) - packed; k < end; ++k)  // zeros where apart
            lower.add({out(k, 0), out(k, 1), out(k, 2)}, {out(k, 3), out(k, 4), out(k, 5)});
          lower.add({upper_sum(i, 0), upper_sum(i, 1), upper_sum(i, 2)},
                    {upper_sum(i, 3), upper_sum(i, 4), upper_sum(i, 5)});
          finish_particle<Model>(prm, p, i, lower.f, lower.t);
        });
  }

  // Copy each canonical pair's history to its slot in the list and, for an
  // owned partner, to the reverse slot (before a rebuild carries histories,
  // or a snapshot saves them). Lower-gid ghost pairs keep theirs in the list.
  void write_history(const Space& space, const NeighborList<Real, Space>& list) const {
    if (list.n_rows == 0 || list.hist.extent(0) == 0 || pairs_.hist.extent(0) == 0) return;
    const CanonicalPairs<Real, Space> pairs = pairs_;
    const auto mirror = mirror_;
    Kokkos::parallel_for(
        "tumbler::forces::sync_list_history", Kokkos::RangePolicy<Space>(space, 0, list.n_rows), KOKKOS_LAMBDA(int i) {
          for (int k = list.split(i), h = pairs.offsets(i); k < list.offsets(i + 1); ++k, ++h) {
            const int m = mirror(k);
            for (int d = 0; d < 3; ++d) {
              list.hist(k, d) = pairs.hist(h, d);
              if (m >= 0) list.hist(m, d) = pairs.hist(h, d);
            }
          }
        });
  }

  // Device bytes per slot of the list (of the capacity): its mirror, and
  // for half the slots a packed pair, for the other half a partner's share.
  static std::size_t bytes_per_slot() {
    using C = CanonicalPairs<Real, Space>;
    const std::size_t pair = entry_bytes<decltype(C::nbr)>() + entry_bytes<decltype(C::kn)>() +
                             entry_bytes<decltype(C::hist)>() + entry_bytes<decltype(C::target)>() +
                             entry_bytes<decltype(C::touched)>();
    return entry_bytes<decltype(mirror_)>() + (pair + entry_bytes<decltype(pair_out_)>()) / 2;
  }
  static std::size_t bytes_per_row() {
    return entry_bytes<decltype(row_out_)>() + entry_bytes<decltype(lower_ghosts_)>() +
           entry_bytes<decltype(CanonicalPairs<Real, Space>::offsets)>();
  }

  // The canonical pairs packed row by row, with their current histories and,
  // for owned partners, where in the packed lower slots (pair_out) the
  // partner's share goes. Needs split and mirror. (Public: CUDA allows
  // no device lambda in a private member function.)
  void pack(const Space& space, const NeighborList<Real, Space>& list) {
    const auto offsets = list.offsets;
    const auto split = list.split;
    const auto c_offsets = pairs_.offsets;
    const int n_rows = list.n_rows;
    int n_pairs = 0;
    Kokkos::parallel_scan(
        "tumbler::forces::count_canonical", Kokkos::RangePolicy<Space>(space, 0, n_rows + 1),
        KOKKOS_LAMBDA(int i, int& sum, bool final) {
          if (final) c_offsets(i) = sum;
          if (i < n_rows) sum += offsets(i + 1) - split(i);
        },
        n_pairs);
    pairs_.n_pairs = n_pairs;
    const int n_lower = list.n_slots - n_pairs;
    if (int(pairs_.nbr.extent(0)) < n_pairs) {
      const int cap = n_pairs + n_pairs / 4 + 64;
      const auto alloc = [](const char* label) { return Kokkos::view_alloc(Kokkos::WithoutInitializing, std::string(label)); };
      pairs_.nbr = Kokkos::View<int*, Mem>(alloc("tumbler::neighbor::canonical::nbr"), cap);
      pairs_.kn = Kokkos::View<Real*, Mem>(alloc("tumbler::neighbor::canonical::kn"), cap);
      pairs_.hist = Kokkos::View<Real* [3], Mem>(alloc("tumbler::neighbor::canonical::hist"), cap);
      pairs_.target = Kokkos::View<int*, Mem>(alloc("tumbler::neighbor::canonical::target"), cap);
      pairs_.touched = Kokkos::View<int*, Mem>(alloc("tumbler::neighbor::canonical::touched"), cap);
    }
    if (int(pair_out_.extent(0)) < n_lower)
      pair_out_ = Kokkos::View<Real* [6], Mem>(Kokkos::view_alloc(Kokkos::WithoutInitializing, "tumbler::neighbor::pair_out"),
                                               n_lower + n_lower / 4 + 64);
    const NeighborList<Real, Space> full = list;
    const CanonicalPairs<Real, Space> packed = pairs_;
    const auto mirror = mirror_;
    const bool has_hist = list.hist.extent(0) > 0;
    Kokkos::parallel_for(
        "tumbler::forces::pack_canonical", Kokkos::RangePolicy<Space>(space, 0, n_rows), KOKKOS_LAMBDA(int i) {
          for (int k = full.split(i), h = packed.offsets(i); k < full.offsets(i + 1); ++k, ++h) {
            const int j = full.nbr(k), m = mirror(k);
            packed.nbr(h) = j;
            packed.kn(h) = full.kn(k);
            for (int d = 0; d < 3; ++d) packed.hist(h, d) = has_hist ? full.hist(k, d) : Real(0);
            packed.target(h) = m >= 0 ? m - packed.offsets(j) : -1;  // j's lower slot m, packed
            packed.touched(h) = 1;  // new layout: the partner's slot holds nothing yet
          }
        });
  }

 private:
  Kokkos::View<int*, Mem> mirror_;        // per slot: the reverse pair's slot in the neighbor's row, -1 for ghosts
  Kokkos::View<int*, Mem> lower_ghosts_;  // per row: how many of its lower-gid neighbors are ghosts
  CanonicalPairs<Real, Space> pairs_;     // the pairs each row evaluates, packed
  Kokkos::View<Real* [6], Mem> pair_out_; // per lower slot, packed (slot k of row i at k - pairs_.offsets(i)):
                                          // force and torque on the row's particle
  Kokkos::View<Real* [6], Mem> row_out_;  // per row: the same summed over the neighbors with higher gids
};

}  // namespace tumbler
