// Verlet neighbor list with a skin, full (each owned particle lists every
// entry, owned or ghost, within r_i + r_j + skin), CSR layout, each row
// sorted by neighbor global id so forces are summed in a fixed order
// whatever the particle order, thread count or rank count.
// Built count -> scan -> fill: capacity is exact, no pair is ever dropped.
// Tangential history sits beside the list, one 3-vector per slot, and is
// carried to the new list by matching (owner, neighbor gid) pairs.
#pragma once
#include "bin.hpp"
#include "math.hpp"

namespace tumbler {

template <class Real, class Space>
struct NeighborList {
  using Mem = typename Space::memory_space;
  Kokkos::View<int*, Mem> offsets;        // n_rows + 1
  Kokkos::View<int*, Mem> nbr;            // entry index of the neighbor
  Kokkos::View<GlobalId*, Mem> nbr_gid;   // its global id (row sort key, history key)
  Kokkos::View<Real* [3], Mem> hist;      // tangential history of the pair (while "once" steps, its
                                          // packed pairs hold the current one: PairsOnce::write_history)
  // filled by the pair strategy's prepare (kernels/pair_prepare.hpp):
  Kokkos::View<Real*, Mem> kn;            // normal stiffness of the pair
  Kokkos::View<int*, Mem> split;          // per row: its first slot whose neighbor has a higher gid
  int n_rows = 0;
  int n_slots = 0;

  // Device bytes per slot and per row (of the capacity).
  static std::size_t bytes_per_slot(bool history) {
    return entry_bytes<decltype(nbr)>() + entry_bytes<decltype(nbr_gid)>() + entry_bytes<decltype(kn)>() +
           (history ? entry_bytes<decltype(hist)>() : 0);
  }
  static std::size_t bytes_per_row() { return entry_bytes<decltype(offsets)>() + entry_bytes<decltype(split)>(); }
};

// Where the two spheres of slot k stand: the canonical displacement x_a - x_b
// (periodic image applied), the radii, and whether they touch; only touching
// pairs go through the contact law. The one definition of a pair's
// displacement: force kernels and checks alike (length: the axial period).
template <class Real>
struct PairGeometry {
  int a, b;
  Real dx, dy, dz, ra, rb;
  bool touching;
};
template <class Space, class Real, class List>
KOKKOS_FORCEINLINE_FUNCTION PairGeometry<Real> pair_geometry(Real length, const Particles<Real, Space>& p,
                                                             const List& list, int i, int k, bool i_is_a) {
  PairGeometry<Real> g;
  const int j = list.nbr(k);
  g.a = i_is_a ? i : j;
  g.b = i_is_a ? j : i;
  g.dx = (p.x(g.a, 0) - p.x(g.b, 0)) + Real(p.image(g.a) - p.image(g.b)) * length;
  g.dy = p.x(g.a, 1) - p.x(g.b, 1);
  g.dz = p.x(g.a, 2) - p.x(g.b, 2);
  g.ra = p.radius(g.a);
  g.rb = p.radius(g.b);
  const Real sum_r = g.ra + g.rb;
  g.touching = g.dx * g.dx + g.dy * g.dy + g.dz * g.dz < sum_r * sum_r;
  return g;
}

// Call fn(j) for every entry j != i inside the pair cutoff r_i + r_j + skin.
// Scans the cells that overlap the ball of radius reach = r_i + r_max + skin
// around i (r_max: the largest radius binned), skipping those whose box lies
// wholly outside it; edge cells, which also hold the clamped strays, reach
// to infinity outward. The simulation's cells are as large as the largest
// cutoff, so in a bidisperse bed a small sphere's 27 cells hold about 40
// times its neighbors, and the ball prunes some of them; finer cells
// measured slower (docs/performance.md). Any grid works: with rows of cells
// a column's cells along z are one run of entries, with Z-order cell by cell.
template <class Real, class Space, class Fn>
KOKKOS_INLINE_FUNCTION void for_each_candidate(const CellGrid<Real>& g, const Bins<Space>& bins,
                                               const Particles<Real, Space>& p, Real length,
                                               Real skin, Real r_max, int i, Fn&& fn) {
  const Real xi = p.x(i, 0) + Real(p.image(i)) * length, yi = p.x(i, 1), zi = p.x(i, 2);
  const Real ri = p.radius(i);
  const Real pos[3] = {xi, yi, zi};
  const Real reach = ri + r_max + skin;
  const Real reach_sq = reach * reach * Real(1.0001);  // never skip a cell by a rounding
  int c_lo[3], c_hi[3];
  for (int d = 0; d < 3; ++d) { c_lo[d] = g.coord(d, pos[d] - reach); c_hi[d] = g.coord(d, pos[d] + reach); }
  // squared distance from i to cell a's slab along axis d (0 inside it)
  const auto gap_sq = [&](int d, int a) {
    const Real lo = g.lo[d] + Real(a) * g.cell_size[d], hi = lo + g.cell_size[d];
    const Real gap = (a > 0 && pos[d] < lo) ? lo - pos[d] : ((a < g.n[d] - 1 && pos[d] > hi) ? pos[d] - hi : Real(0));
    return gap * gap;
  };
  for (int ax = c_lo[0]; ax <= c_hi[0]; ++ax) {
    const Real gx = gap_sq(0, ax);
    for (int ay = c_lo[1]; ay <= c_hi[1]; ++ay) {
      const Real gxy = gx + gap_sq(1, ay);
      if (gxy > reach_sq) continue;
      const Real half = tsqrt(reach_sq - gxy);
      const int z_lo = g.coord(2, zi - half), z_hi = g.coord(2, zi + half);
      const auto scan = [&](int a, int a_end) {
        for (; a < a_end; ++a) {
          const int j = bins.entries(a);
          if (j == i) continue;
          const Real dx = xi - (p.x(j, 0) + Real(p.image(j)) * length);
          const Real dy = yi - p.x(j, 1), dz = zi - p.x(j, 2);
          const Real cut = ri + p.radius(j) + skin;
          if (dx * dx + dy * dy + dz * dz < cut * cut) fn(j);
        }
      };
      if (g.bits[0] + g.bits[1] + g.bits[2] == 0)  // rows of cells, z fastest: the column's cells are consecutive
        scan(bins.offsets(g.index(ax, ay, z_lo)), bins.offsets(g.index(ax, ay, z_hi) + 1));
      else
        for (int az = z_lo; az <= z_hi; ++az) {
          const int c = g.index(ax, ay, az);
          scan(bins.offsets(c), bins.offsets(c + 1));
        }
    }
  }
}

// Carry the tangential histories of row i (gid-sorted, slots [begin, end))
// from its old row (also gid-sorted) by a merge; pairs not in it start at 0.
template <class Real, class Space>
KOKKOS_INLINE_FUNCTION void carry_history(const NeighborList<Real, Space>& old, int old_row, const NeighborList<Real, Space>& out,
                                          int begin, int end) {
  int q = 0, q_end = 0;
  if (old_row >= 0) { q = old.offsets(old_row); q_end = old.offsets(old_row + 1); }
  for (int a = begin; a < end; ++a) {
    while (q < q_end && old.nbr_gid(q) < out.nbr_gid(a)) ++q;
    const bool found = q < q_end && old.nbr_gid(q) == out.nbr_gid(a);
    for (int d = 0; d < 3; ++d) out.hist(a, d) = found ? old.hist(q, d) : Real(0);
  }
}

// Where a build looks: particles binned on `grid`, pairs within `skin` of
// touching, positions taken modulo the period `length` (periodic images are
// ghost particles).
template <class Real, class Space>
struct NeighborSearch {
  CellGrid<Real> grid;
  Bins<Space> bins;
  Real length;
  Real skin;
};

// What a build carries the tangential histories from: the previous list and
// old_row[i], the row particle i had in it (-1: none, e.g. a new arrival).
// Pairs in both lists keep their history, others start at 0. `enabled` is
// false when the scene has no tangential history (the list then has none).
template <class Real, class Space>
struct HistoryCarry {
  NeighborList<Real, Space> old;
  Kokkos::View<const int*, typename Space::memory_space> old_row;
  bool enabled;
};

// Build `out` for owned rows [0, n_local).
template <class Space, class Real>
void build_neighbor_list(const Space& space, const NeighborSearch<Real, Space>& search,
                         const Particles<Real, Space>& p, const HistoryCarry<Real, Space>& from,
                         NeighborList<Real, Space>& out) {
  const CellGrid<Real> grid = search.grid;
  const Bins<Space> bins = search.bins;
  const Real length = search.length, skin = search.skin;
  const NeighborList<Real, Space> old = from.old;
  const auto old_row = from.old_row;
  const bool has_history = from.enabled;
  using Mem = typename Space::memory_space;
  const int n = p.n_local;
  if (int(out.offsets.extent(0)) < n + 1)
    out.offsets = Kokkos::View<int*, Mem>(Kokkos::view_alloc(Kokkos::WithoutInitializing, "tumbler::neighbor::offsets"), n + n / 4 + 16);
  auto offsets = out.offsets;
  Real r_max = 0;
  Kokkos::parallel_reduce(
      "tumbler::neighbor::max_radius", Kokkos::RangePolicy<Space>(space, 0, p.n_total()),
      KOKKOS_LAMBDA(int e, Real& m) { m = p.radius(e) > m ? p.radius(e) : m; }, Kokkos::Max<Real>(r_max));
  Kokkos::parallel_for(
      "tumbler::neighbor::count", Kokkos::RangePolicy<Space>(space, 0, n), KOKKOS_LAMBDA(int i) {
        int c = 0;
        for_each_candidate(grid, bins, p, length, skin, r_max, i, [&](int) { ++c; });
        offsets(i + 1) = c;
      });
  int total = 0;
  Kokkos::parallel_scan(
      "tumbler::neighbor::scan", Kokkos::RangePolicy<Space>(space, 0, n + 1),
      KOKKOS_LAMBDA(int i, int& acc, bool final) {
        if (i > 0) acc += offsets(i);
        if (final) offsets(i) = acc;
      },
      total);
  if (int(out.nbr.extent(0)) < total) {
    const int cap = total + total / 4 + 64;
    out.nbr = Kokkos::View<int*, Mem>(Kokkos::view_alloc(Kokkos::WithoutInitializing, "tumbler::neighbor::nbr"), cap);
    out.nbr_gid = Kokkos::View<GlobalId*, Mem>(Kokkos::view_alloc(Kokkos::WithoutInitializing, "tumbler::neighbor::nbr_gid"), cap);
    if (has_history)
      out.hist = Kokkos::View<Real* [3], Mem>(Kokkos::view_alloc(Kokkos::WithoutInitializing, "tumbler::neighbor::hist"), cap);
    out.kn = Kokkos::View<Real*, Mem>(Kokkos::view_alloc(Kokkos::WithoutInitializing, "tumbler::neighbor::kn"), cap);
  }
  if (out.split.extent(0) < out.offsets.extent(0))
    out.split = Kokkos::View<int*, Mem>(Kokkos::view_alloc(Kokkos::WithoutInitializing, "tumbler::neighbor::split"),
                                        out.offsets.extent(0));
  out.n_rows = n;
  out.n_slots = total;
  auto nbr = out.nbr;
  auto nbr_gid = out.nbr_gid;
  const bool carry = has_history && old.n_slots > 0;
  const NeighborList<Real, Space> list = out;
  Kokkos::parallel_for(
      "tumbler::neighbor::fill_sort_carry", Kokkos::RangePolicy<Space>(space, 0, n), KOKKOS_LAMBDA(int i) {
        const int begin = offsets(i);
        int k = begin;
        for_each_candidate(grid, bins, p, length, skin, r_max, i, [&](int j) {
          nbr(k) = j;
          nbr_gid(k) = p.gid(j);
          ++k;
        });
        const int end = k;
        // rows are short (about 10 to 40 entries): insertion sort by gid
        for (int a = begin + 1; a < end; ++a) {
          const GlobalId key = nbr_gid(a);
          const int val = nbr(a);
          int b = a - 1;
          while (b >= begin && nbr_gid(b) > key) { nbr_gid(b + 1) = nbr_gid(b); nbr(b + 1) = nbr(b); --b; }
          nbr_gid(b + 1) = key;
          nbr(b + 1) = val;
        }
        if (has_history) carry_history(old, carry ? old_row(i) : -1, list, begin, end);
      });
}

}  // namespace tumbler
