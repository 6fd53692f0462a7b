// Binning of particle entries into a uniform cell grid, count -> scan -> fill.
// Cell contents are sorted by entry index so the result does not depend on
// the order atomics happened in (reproducible on every backend). Positions
// are taken at x + image * L (ghost images where they sit).
#pragma once
#include "capacity.hpp"
#include "particles.hpp"

namespace tumbler {

template <class Real>
struct CellGrid {
  Real lo[3];
  Real cell_size[3];
  int n[3];

  int bits[3] = {0, 0, 0};  // > 0: cells numbered along a Z-order (Morton) curve instead of row by row

  KOKKOS_INLINE_FUNCTION int n_cells() const {
    return bits[0] + bits[1] + bits[2] > 0 ? 1 << (bits[0] + bits[1] + bits[2]) : n[0] * n[1] * n[2];
  }
  KOKKOS_INLINE_FUNCTION int coord(int d, Real pos) const {
    int c = int((pos - lo[d]) / cell_size[d]);
    return c < 0 ? 0 : (c >= n[d] ? n[d] - 1 : c);  // clamp: strays go to edge cells
  }
  KOKKOS_INLINE_FUNCTION int index(int cx, int cy, int cz) const {
    if (bits[0] + bits[1] + bits[2] == 0) return (cx * n[1] + cy) * n[2] + cz;
    const int c[3] = {cx, cy, cz};
    int key = 0, out = 0;
    for (int b = 0; b < 16; ++b)
      for (int d = 2; d >= 0; --d)
        if (b < bits[d]) key |= ((c[d] >> b) & 1) << out++;
    return key;
  }
};

// The same cells numbered along a Z-order curve, for the particle order at
// a rebuild: a particle's neighbors end up closer in memory than with rows of
// cells (demo 1.05x, bench_20k 1.00x: perf/results/changes.md). Grids too large
// for a 2^26-cell key keep the row order.
template <class Real>
CellGrid<Real> z_ordered(const CellGrid<Real>& grid) {
  CellGrid<Real> g = grid;
  for (int d = 0; d < 3; ++d)
    while ((1 << g.bits[d]) < g.n[d]) ++g.bits[d];
  if (g.bits[0] + g.bits[1] + g.bits[2] == 0) g.bits[2] = 1;
  return g.bits[0] + g.bits[1] + g.bits[2] > 26 ? grid : g;
}

// Grid over [lo, hi] with cells no smaller than min_size.
template <class Real>
CellGrid<Real> make_grid(const Real lo[3], const Real hi[3], Real min_size) {
  CellGrid<Real> g;
  for (int d = 0; d < 3; ++d) {
    const Real extent = hi[d] - lo[d];
    g.n[d] = extent > min_size ? int(extent / min_size) : 1;
    g.lo[d] = lo[d];
    g.cell_size[d] = extent / Real(g.n[d]);
  }
  return g;
}

template <class Space>
struct Bins {
  using Mem = typename Space::memory_space;
  Kokkos::View<int*, Mem> offsets;  // n_cells + 1
  Kokkos::View<int*, Mem> entries;  // entry indices, cell by cell
  Kokkos::View<int*, Mem> cell_of;  // cell of each entry
};

template <class Real, class Space>
KOKKOS_INLINE_FUNCTION int cell_of_entry(const CellGrid<Real>& g, const Particles<Real, Space>& p,
                                         Real length, int e) {
  const Real px = p.x(e, 0) + Real(p.image(e)) * length;
  return g.index(g.coord(0, px), g.coord(1, p.x(e, 1)), g.coord(2, p.x(e, 2)));
}

// Bin entries [0, n); with only_species >= 0 those of that species only
// (the others get cell -1 and no place).
template <class Space, class Real>
void bin_particles(const Space& space, const CellGrid<Real>& grid, Real length,
                   const Particles<Real, Space>& p, int n, Bins<Space>& bins, int only_species = -1) {
  using Mem = typename Space::memory_space;
  const int n_cells = grid.n_cells();
  if (int(bins.offsets.extent(0)) != n_cells + 1)
    bins.offsets = Kokkos::View<int*, Mem>("tumbler::bin::offsets", n_cells + 1);
  if (grow(bins.entries, "tumbler::bin::entries", std::size_t(n)))
    reallocate(bins.cell_of, "tumbler::bin::cell_of", bins.entries.extent(0));
  auto offsets = bins.offsets;
  auto entries = bins.entries;
  auto cell_of = bins.cell_of;
  Kokkos::deep_copy(space, offsets, 0);
  Kokkos::parallel_for(
      "tumbler::bin::count", Kokkos::RangePolicy<Space>(space, 0, n), KOKKOS_LAMBDA(int e) {
        if (only_species >= 0 && p.species(e) != only_species) {
          cell_of(e) = -1;
          return;
        }
        const int c = cell_of_entry(grid, p, length, e);
        cell_of(e) = c;
        Kokkos::atomic_add(&offsets(c + 1), 1);  // (atomic_increment is deprecated in Kokkos 4)
      });
  Kokkos::parallel_scan(
      "tumbler::bin::scan", Kokkos::RangePolicy<Space>(space, 0, n_cells + 1),
      KOKKOS_LAMBDA(int c, int& acc, bool final) {
        acc += offsets(c);
        if (final) offsets(c) = acc;
      });
  Kokkos::View<int*, Mem> cursor(Kokkos::view_alloc(Kokkos::WithoutInitializing, "tumbler::bin::cursor"), n_cells);
  Kokkos::parallel_for(
      "tumbler::bin::cursor", Kokkos::RangePolicy<Space>(space, 0, n_cells),
      KOKKOS_LAMBDA(int c) { cursor(c) = offsets(c); });
  Kokkos::parallel_for(
      "tumbler::bin::fill", Kokkos::RangePolicy<Space>(space, 0, n), KOKKOS_LAMBDA(int e) {
        if (cell_of(e) < 0) return;
        const int slot = Kokkos::atomic_fetch_add(&cursor(cell_of(e)), 1);
        entries(slot) = e;
      });
  Kokkos::parallel_for(
      "tumbler::bin::sort_cells", Kokkos::RangePolicy<Space>(space, 0, n_cells), KOKKOS_LAMBDA(int c) {
        for (int a = offsets(c) + 1; a < offsets(c + 1); ++a) {  // insertion sort: cells are small
          const int e = entries(a);
          int b = a - 1;
          while (b >= offsets(c) && entries(b) > e) { entries(b + 1) = entries(b); --b; }
          entries(b + 1) = e;
        }
      });
}

}  // namespace tumbler
