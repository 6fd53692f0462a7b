// Verlet neighbor list with a skin, full (each owned particle lists every
// entry, owned or ghost, within r_i + r_j + skin), CSR layout, each row
// sorted by neighbor global id so forces are summed in a fixed order
// whatever the particle order, thread count or rank count.
// Built count -> scan -> fill: capacity is exact, no pair is ever dropped.
// The list holds only who neighbors whom; what a pair carries (stiffness,
// tangential history) belongs to the pair strategy that evaluates it.
#pragma once
#include <string>

#include "bin.hpp"
#include "capacity.hpp"
#include "math.hpp"

namespace tumbler {

template <class Real, class Space>
struct NeighborList {
  using Mem = typename Space::memory_space;
  Kokkos::View<int*, Mem> offsets;        // n_rows + 1
  Kokkos::View<int*, Mem> nbr;            // entry index of the neighbor (rows sorted by its gid)
  // filled by the pair strategy's prepare (kernels/pair_prepare.hpp):
  Kokkos::View<int*, Mem> split;          // per row: its first slot whose neighbor has a higher gid
  int n_rows = 0;
  int n_slots = 0;

  // Device bytes per slot and per row (of the capacity).
  static std::size_t bytes_per_slot() { return entry_bytes<decltype(nbr)>(); }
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
// measured slower (perf/results/changes.md). Any grid works: with rows of cells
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

// Where a build looks: the entries binned on one grid (cells as large as
// the largest cutoff) or, for a wide size range, one grid per species, each
// with cells as large as that species' own cutoff with itself, as LAMMPS'
// `neighbor multi` (Shire, Stratford & Hanley, Comp. Part. Mech. 2021): a
// particle scans each species' grid over its ball r_i + r_max(s) + skin, so a
// small sphere no longer scans the large spheres' cells for small
// neighbors. Pairs within `skin` of touching, positions taken modulo the
// period `length` (periodic images are ghost particles). The list is the
// same whichever the grids: each row is sorted by gid.
template <class Real, class Space>
struct NeighborSearch {
  int n_sets = 1;                    // 1: one grid of every entry; else set s holds species s
  CellGrid<Real> grid[kMaxSpecies];
  Bins<Space> bins[kMaxSpecies];
  Real length;
  Real skin;
  Real r_max[kMaxSpecies] = {};      // the largest radius binned in each set (build_neighbor_list finds it)
};

// fn(j) for every candidate j of row i, set by set (for_each_candidate).
template <class Real, class Space, class Fn>
KOKKOS_INLINE_FUNCTION void for_each_candidate(const NeighborSearch<Real, Space>& at, const Particles<Real, Space>& p,
                                               int i, Fn&& fn) {
  for (int s = 0; s < at.n_sets; ++s) for_each_candidate(at.grid[s], at.bins[s], p, at.length, at.skin, at.r_max[s], i, fn);
}

// The search on one grid of every entry.
template <class Real, class Space>
NeighborSearch<Real, Space> one_grid_search(const CellGrid<Real>& grid, const Bins<Space>& bins, Real length,
                                            Real skin) {
  NeighborSearch<Real, Space> s;
  s.n_sets = 1;
  s.grid[0] = grid;
  s.bins[0] = bins;
  s.length = length;
  s.skin = skin;
  return s;
}

// Build `out` for owned rows [0, n_local).
template <class Space, class Real>
void build_neighbor_list(const Space& space, const NeighborSearch<Real, Space>& search,
                         const Particles<Real, Space>& p, NeighborList<Real, Space>& out) {
  NeighborSearch<Real, Space> at = search;
  const int n = p.n_local, n_sets = search.n_sets;
  grow(out.offsets, "tumbler::neighbor::offsets", std::size_t(n) + 1);
  auto offsets = out.offsets;
  // the largest radius in each set (every entry's, or its species')
  for (int s = 0; s < n_sets; ++s) {
    Real m = 0;
    Kokkos::parallel_reduce(
        "tumbler::neighbor::max_radius", Kokkos::RangePolicy<Space>(space, 0, p.n_total()),
        KOKKOS_LAMBDA(int e, Real& acc) {
          if ((n_sets == 1 || p.species(e) == s) && p.radius(e) > acc) acc = p.radius(e);
        },
        Kokkos::Max<Real>(m));
    at.r_max[s] = m;
  }
  Kokkos::parallel_for(
      "tumbler::neighbor::count", Kokkos::RangePolicy<Space>(space, 0, n), KOKKOS_LAMBDA(int i) {
        int c = 0;
        for_each_candidate(at, p, i, [&](int) { ++c; });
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
  fit(out.nbr, "tumbler::neighbor::nbr", total);
  if (out.split.extent(0) < out.offsets.extent(0)) reallocate(out.split, "tumbler::neighbor::split", out.offsets.extent(0));
  out.n_rows = n;
  out.n_slots = total;
  auto nbr = out.nbr;
  Kokkos::parallel_for(
      "tumbler::neighbor::fill_sort", Kokkos::RangePolicy<Space>(space, 0, n), KOKKOS_LAMBDA(int i) {
        const int begin = offsets(i);
        int k = begin;
        for_each_candidate(at, p, i, [&](int j) { nbr(k++) = j; });
        const int end = k;
        // rows are short (about 10 to 60 entries): insertion sort by gid
        for (int a = begin + 1; a < end; ++a) {
          const int val = nbr(a);
          const GlobalId key = p.gid(val);
          int b = a - 1;
          while (b >= begin && p.gid(nbr(b)) > key) { nbr(b + 1) = nbr(b); --b; }
          nbr(b + 1) = val;
        }
      });
}

}  // namespace tumbler
