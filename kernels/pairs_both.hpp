// Pair strategy "both": every pair in each row is evaluated from the row's
// side (each owned pair twice, once from each side), in one kernel. Suits
// GPUs. It owns what a pair carries, one entry per slot of the list: the
// normal model's pair constant,
// the history (both copies of an owned pair stay bitwise equal,
// since both sides compute it in canonical orientation) and a touched flag.
#pragma once
#include "body_forces.hpp"
#include "pair_prepare.hpp"
#include "pair_stream.hpp"

namespace tumbler {

// A list's rows as "both" streams them: the list's views and the strategy's
// per-slot pair constants, histories and touched flags (1: the pair touched at the last
// evaluation, or the list is new).
template <class Real, class Space>
struct BothRows {
  using Mem = typename Space::memory_space;
  Kokkos::View<int*, Mem> offsets, split, nbr;
  Kokkos::View<Real*, Mem> pair_const;
  Kokkos::View<Real**, Mem> hist;
  Kokkos::View<int*, Mem> touched;
};

// Row i's histories, slot by slot (collect_histories' walk; at namespace
// scope: CUDA allows no private type in a device lambda's captures).
template <class Real, class Space>
struct BothSlotWalk {
  NeighborList<Real, Space> list;
  Particles<Real, Space> p;
  Kokkos::View<Real**, typename Space::memory_space> hist;
  template <class Emit>
  KOKKOS_INLINE_FUNCTION void operator()(int i, const Emit& emit) const {
    for (int k = list.offsets(i); k < list.offsets(i + 1); ++k) emit(p.gid(list.nbr(k)), hist, k);
  }
};

// What the "both" kernel does with the rows it streams (stream_pairs'
// sink): a row's lower and upper parts summed apart (RowSum's order, which
// "once" shares), the row finished at its end; nothing is stored elsewhere,
// so an apart pair needs nothing.
template <class Model, class Real, class Space, int W>
struct BothRowSink {
  const ForceParams<Real>& prm;
  const Particles<Real, Space>& p;
  const BothRows<Real, Space>& rows;
  int last;
  RowSum<Real> lower{}, upper{};

  KOKKOS_INLINE_FUNCTION int from(int r) const { return rows.offsets(r); }
  KOKKOS_INLINE_FUNCTION int to(int r) const { return rows.offsets(r + 1); }
  KOKKOS_INLINE_FUNCTION void apart(int, int) const {}
  KOKKOS_INLINE_FUNCTION void consume(const LaneOutcome<Real, W>& o, int, int) {
    if (o.i_is_a) upper.add(o.f_i, o.t_i);
    else lower.add(o.f_i, o.t_i);
  }
  KOKKOS_INLINE_FUNCTION void end_row(int r) {
    lower.add(upper.f, upper.t);
    finish_particle<Model>(prm, p, r, lower.f, lower.t);
    lower = RowSum<Real>();
    upper = RowSum<Real>();
    if (r + 1 < last) lower.f = p.mass(r + 1) * prm.gravity;
  }
};

template <class Real, class Space>
class PairsBoth {
 public:
  using Mem = typename Space::memory_space;
  static constexpr const char* name = "both";

  // After every new list (see pair_prepare.hpp): split, pair constants, touched flags,
  // and the histories carried from the old list's.
  template <class Normal>
  void prepare(const Space& space, const ContactTable<Real>& table, const Particles<Real, Space>& p,
               const NeighborList<Real, Space>& list, const HistoryCarry<Real, Space>& carry) {
    const std::size_t cap = list.nbr.extent(0);
    if (touched_.extent(0) != cap) {  // the list's capacity
      hist_ = Kokkos::View<Real**, Mem>();  // all freed before any is allocated
      pair_const_ = Kokkos::View<Real*, Mem>();
      reallocate(touched_, "tumbler::pairs_both::touched", cap);
      reallocate(pair_const_, "tumbler::pairs_both::pair_const", cap);
    }
    const int width = carry.width;
    if (carry.enabled() && (hist_.extent(0) < touched_.extent(0) || int(hist_.extent(1)) != width))
      reallocate(hist_, "tumbler::pairs_both::hist", cap, width);
    prepare_rows<false>(space, p, list, Kokkos::View<int*, Mem>(), Kokkos::View<int*, Mem>());
    const BothRows<Real, Space> rows{list.offsets, list.split, list.nbr, pair_const_, hist_, touched_};
    const bool tangential = carry.enabled();
    Kokkos::parallel_for(
        "tumbler::forces::prepare_both", Kokkos::RangePolicy<Space>(space, 0, list.n_rows), KOKKOS_LAMBDA(int i) {
          for (int k = rows.offsets(i); k < rows.offsets(i + 1); ++k) {
            const int j = rows.nbr(k);
            const bool i_is_a = k >= rows.split(i);
            rows.pair_const(k) = pair_constant<Normal>(table, p, i_is_a ? i : j, i_is_a ? j : i);
            rows.touched(k) = 1;  // a new list: what a pair left behind is cleared at its first apart step
          }
          if (!tangential) return;
          carry_row(
              carry, i, rows.offsets(i), rows.offsets(i + 1), [&](int k) { return p.gid(rows.nbr(k)); },
              [&](int k, int q) {
                for (int d = 0; d < width; ++d) rows.hist(k, d) = q >= 0 ? carry.old.hist(q, d) : Real(0);
              });
        });
  }

  // f, t (pairs, walls, gravity) of every owned particle; W: lanes per batch.
  template <class Model, int W = lanes_of<Space, Real>()>
  void compute(const Space& space, const ForceParams<Real>& prm, const Particles<Real, Space>& p,
               const NeighborList<Real, Space>& list) const {
    constexpr int R = rows_per_chunk<W>();
    const int n = p.n_local;
    const BothRows<Real, Space> rows{list.offsets, list.split, list.nbr, pair_const_, hist_, touched_};
    Kokkos::parallel_for(
        "tumbler::forces", Kokkos::RangePolicy<Space>(space, 0, (n + R - 1) / R), KOKKOS_LAMBDA(int chunk) {
          const int first = chunk * R, last = first + R < n ? first + R : n;
          BothRowSink<Model, Real, Space, W> sink{prm, p, rows, last};
          sink.lower.f = p.mass(first) * prm.gravity;
          stream_pairs<Model, W>(prm, p, rows, first, last, sink);
        });
  }

  // The pairs' current histories by gid (each row's slots, in order).
  PairHistories<Real, Space> histories(const Space& space, const Particles<Real, Space>& p,
                                       const NeighborList<Real, Space>& list) const {
    if (list.n_rows == 0 || list.n_rows != p.n_local || hist_.extent(0) == 0) return {};
    return collect_histories<Real>(space, list.n_rows, int(hist_.extent(1)), BothSlotWalk<Real, Space>{list, p, hist_});
  }

  // Device bytes per slot of the list (of the capacity).
  static std::size_t bytes_per_slot(int history_width) {
    return entry_bytes<decltype(touched_)>() + entry_bytes<decltype(pair_const_)>() + sizeof(Real) * std::size_t(history_width);
  }

 private:
  // per slot, the list's capacity long
  Kokkos::View<Real*, Mem> pair_const_;
  Kokkos::View<Real**, Mem> hist_;  // history_width per slot
  Kokkos::View<int*, Mem> touched_;
};

}  // namespace tumbler
