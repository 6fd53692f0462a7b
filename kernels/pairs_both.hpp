// Pair strategy "both": every pair in each row is evaluated from the row's
// side (each owned pair twice, once from each side), in one kernel, with
// nothing stored per slot but a touched flag. Suits GPUs. It owns what only
// it needs (the flags); the histories stay in the list, always current.
#pragma once
#include "body_forces.hpp"
#include "pair_prepare.hpp"
#include "pair_stream.hpp"

namespace tumbler {

// A list's rows as "both" streams them: the list's views and the strategy's
// touched flags (1: the pair touched at the last evaluation, or the list is new).
template <class Real, class Space>
struct BothRows {
  using Mem = typename Space::memory_space;
  Kokkos::View<int*, Mem> offsets, split, nbr;
  Kokkos::View<Real*, Mem> kn;
  Kokkos::View<Real* [3], Mem> hist;
  Kokkos::View<int*, Mem> touched;
};

template <class Real, class Space>
class PairsBoth {
 public:
  using Mem = typename Space::memory_space;
  static constexpr const char* name = "both";

  // After every new list (see pair_prepare.hpp).
  void prepare(const Space& space, const ContactTable<Real>& table, const Particles<Real, Space>& p,
               const NeighborList<Real, Space>& list) {
    if (int(touched_.extent(0)) < list.n_slots)
      touched_ = Kokkos::View<int*, Mem>(Kokkos::view_alloc(Kokkos::WithoutInitializing, "tumbler::neighbor::touched"),
                                         list.nbr.extent(0));
    prepare_rows<false>(space, table, p, list, touched_, Kokkos::View<int*, Mem>(), Kokkos::View<int*, Mem>());
  }

  // f, t (pairs, walls, gravity) of every owned particle; W: lanes per batch.
  template <class Model, int W = lanes_of<Space, Real>()>
  void compute(const Space& space, const ForceParams<Real>& prm, const Particles<Real, Space>& p,
               const NeighborList<Real, Space>& list) const {
    constexpr int R = rows_per_chunk<W>();
    const int n = p.n_local;
    const BothRows<Real, Space> rows{list.offsets, list.split, list.nbr, list.kn, list.hist, touched_};
    Kokkos::parallel_for(
        "tumbler::forces", Kokkos::RangePolicy<Space>(space, 0, (n + R - 1) / R), KOKKOS_LAMBDA(int chunk) {
          const int first = chunk * R, last = first + R < n ? first + R : n;
          RowSum<Real> lower, upper;
          lower.f = p.mass(first) * prm.gravity;
          stream_pairs<Model, W>(
              prm, p, rows, first, last, [&](int r) { return rows.offsets(r); }, [&](int r) { return rows.offsets(r + 1); },
              [](int, int) {},
              [&](const LaneOutcome<Real, W>& o, int, int) {
                if (o.i_is_a) upper.add(o.f_i, o.t_i);
                else lower.add(o.f_i, o.t_i);
              },
              [&](int r) {
                lower.add(upper.f, upper.t);
                finish_particle<Model>(prm, p, r, lower.f, lower.t);
                lower = RowSum<Real>();
                upper = RowSum<Real>();
                if (r + 1 < last) lower.f = p.mass(r + 1) * prm.gravity;
              });
        });
  }

  // The list's histories are written as the pairs are evaluated: nothing to do.
  void write_history(const Space&, const NeighborList<Real, Space>&) const {}

  // Device bytes per slot of the list (of the capacity).
  static std::size_t bytes_per_slot() { return entry_bytes<decltype(touched_)>(); }

 private:
  Kokkos::View<int*, Mem> touched_;
};

}  // namespace tumbler
