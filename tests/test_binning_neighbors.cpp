// Binning against Kokkos::BinSort, the Z-order numbering of cells, and
// neighbor lists against an O(N^2) search with periodic images, on every
// backend.
#include <catch2/catch.hpp>

#include <Kokkos_Sort.hpp>
#include <random>
#include <set>

#include "../kernels/neighbor.hpp"
#include "../src/comm/halo_exchange.hpp"
#include "helpers.hpp"

using namespace tumbler;

namespace {
template <class Space>
Particles<double, Space> random_particles(int n, double length, double big_r, unsigned seed) {
  Particles<double, Space> p;
  p.reserve(3 * n, false);
  p.n_local = n;
  auto hx = Kokkos::create_mirror_view(p.x);
  auto hr = Kokkos::create_mirror_view(p.radius);
  auto hg = Kokkos::create_mirror_view(p.gid);
  auto hi = Kokkos::create_mirror_view(p.image);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < n; ++i) {
    hx(i, 0) = u(rng) * length;
    hx(i, 1) = (2 * u(rng) - 1) * big_r * 0.7;
    hx(i, 2) = (2 * u(rng) - 1) * big_r * 0.7;
    hr(i) = 0.001 + 0.0015 * u(rng);
    hg(i) = 1000 + 7 * i;  // not equal to the index
    hi(i) = 0;
  }
  Kokkos::deep_copy(p.x, hx);
  Kokkos::deep_copy(p.radius, hr);
  Kokkos::deep_copy(p.gid, hg);
  Kokkos::deep_copy(p.image, hi);
  return p;
}
}  // namespace

TEMPLATE_LIST_TEST_CASE("binning agrees with Kokkos::BinSort", "[binning]", EnabledBackends) {
  const int n = 3000;
  auto p = random_particles<TestType>(n, 0.05, 0.02, 11);
  const double lo[3] = {0, -0.02, -0.02}, hi[3] = {0.05, 0.02, 0.02};
  const CellGrid<double> grid = make_grid(lo, hi, 0.004);
  Bins<TestType> bins;
  bin_particles(TestType(), grid, 0.05, p, n, bins);

  using KeyView = Kokkos::View<double* [3], typename TestType::memory_space>;
  KeyView keys("keys", n);
  Kokkos::deep_copy(keys, Kokkos::subview(p.x, std::make_pair(0, n), Kokkos::ALL));
  using Op = Kokkos::BinOp3D<KeyView>;
  int nb[3] = {grid.n[0], grid.n[1], grid.n[2]};
  double mn[3] = {lo[0], lo[1], lo[2]}, mx[3] = {hi[0], hi[1], hi[2]};
  Kokkos::BinSort<KeyView, Op, TestType> sorter(keys, Op(nb, mn, mx), false);
  sorter.create_permute_vector();
  auto ref_count = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sorter.get_bin_count());
  auto ref_offset = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sorter.get_bin_offsets());
  auto ref_perm = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sorter.get_permute_vector());
  auto off = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), bins.offsets);
  auto ent = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), bins.entries);
  REQUIRE(int(ref_count.extent(0)) == grid.n_cells());
  int mismatches = 0;
  for (int c = 0; c < grid.n_cells(); ++c) {
    std::set<int> mine(&ent(off(c)), &ent(off(c)) + (off(c + 1) - off(c)));
    std::set<int> ref(&ref_perm(ref_offset(c)), &ref_perm(ref_offset(c)) + ref_count(c));
    if (mine != ref) ++mismatches;
    // and ours is sorted within each cell (reproducible order)
    for (int a = off(c) + 1; a < off(c + 1); ++a) CHECK(ent(a - 1) < ent(a));
  }
  CHECK(mismatches == 0);
}

TEST_CASE("the Z-order numbering of cells gives every cell its own index", "[binning]") {
  const double lo[3] = {-0.01, -0.04, -0.04}, hi[3] = {0.19, 0.04, 0.04};
  const CellGrid<double> rows = make_grid(lo, hi, 0.00575), z = z_ordered(rows);
  REQUIRE(rows.n[0] == 34);
  REQUIRE(z.n_cells() >= rows.n_cells());
  std::set<int> seen;
  for (int cx = 0; cx < rows.n[0]; ++cx)
    for (int cy = 0; cy < rows.n[1]; ++cy)
      for (int cz = 0; cz < rows.n[2]; ++cz) {
        const int k = z.index(cx, cy, cz);
        CHECK(k >= 0);
        CHECK(k < z.n_cells());
        seen.insert(k);
      }
  CHECK(int(seen.size()) == rows.n_cells());
  // 2 x 2 x 2 blocks of cells are contiguous
  CHECK(z.index(1, 1, 1) - z.index(0, 0, 0) == 7);
}

TEMPLATE_LIST_TEST_CASE("neighbor list equals a brute-force search with periodic images", "[neighbor]",
                        EnabledBackends) {
  const int n = 1500;
  const double length = 0.04, big_r = 0.02, skin = 0.0005;
  auto p = random_particles<TestType>(n, length, big_r, 5);
  const double r_max = 0.0025;
  const double range = 2 * r_max + skin;
  HaloExchange<double, TestType> halo;  // one rank, periodic: the ghosts are self-copies
  halo.plan(Slabs::single(length, true), range, p);
  // the grid ends inside the bed radially (particles reach 0.7 big_r, the grid 0.4 big_r), so
  // some particles lie outside it and are clamped into the edge cells, as
  // strays are in a run
  const double lo[3] = {-2 * range, -0.4 * big_r, -0.4 * big_r}, hi[3] = {length + 2 * range, 0.4 * big_r, 0.4 * big_r};
  // cells as the simulation makes them (the largest cutoff, in rows), finer
  // ones, where the search reaches over several cells and skips those
  // outside each particle's ball, and cells numbered in Z-order (no
  // consecutive columns)
  const double cells_per_range = GENERATE(1.0, 3.0);
  const bool z_order = GENERATE(false, true);
  CAPTURE(cells_per_range, z_order);
  const CellGrid<double> rows = make_grid(lo, hi, range / cells_per_range);
  const CellGrid<double> grid = z_order ? z_ordered(rows) : rows;
  Bins<TestType> bins;
  bin_particles(TestType(), grid, length, p, p.n_total(), bins);
  NeighborList<double, TestType> list;
  build_neighbor_list(TestType(), one_grid_search(grid, bins, length, skin), p, list);

  auto hx = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.x);
  auto hr = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.radius);
  auto hg = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.gid);
  auto off = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.offsets);
  auto nbr = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.nbr);
  std::vector<GlobalId> ngid(list.n_slots);
  for (int k = 0; k < list.n_slots; ++k) ngid[k] = hg(nbr(k));
  std::set<std::pair<GlobalId, GlobalId>> mine, ref;
  for (int i = 0; i < n; ++i) {
    for (int k = off(i); k < off(i + 1); ++k) {
      mine.insert({hg(i), ngid[k]});
      if (k > off(i)) CHECK(ngid[k - 1] < ngid[k]);  // rows sorted by global id
    }
    for (int j = 0; j < n; ++j) {
      if (j == i) continue;
      double dx = hx(i, 0) - hx(j, 0);
      dx -= length * std::round(dx / length);  // minimum image
      const double dy = hx(i, 1) - hx(j, 1), dz = hx(i, 2) - hx(j, 2);
      const double cut = hr(i) + hr(j) + skin;
      if (dx * dx + dy * dy + dz * dz < cut * cut) ref.insert({hg(i), hg(j)});
    }
  }
  CHECK(ref.size() > 1000);
  CHECK(mine == ref);
  auto nb = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.nbr);
  int seam_pairs = 0;  // pairs found through a ghost image
  for (int k = 0; k < off(n); ++k) seam_pairs += nb(k) >= n ? 1 : 0;
  CHECK(seam_pairs > 10);
  CHECK(halo.n_ghosts() > 0);
  CHECK(p.n_ghost == halo.n_ghosts());
}

// One grid per species (NeighborSearch with n_sets = species), as
// Simulation builds it for a wide size range: the list equals a brute-force
// search, row by row in gid order, for 4:1 in sizes and for three species,
// with periodic images; and equals the one-grid search's list slot by slot.
TEMPLATE_LIST_TEST_CASE("a grid per species gives the brute-force list: 4:1 and three species", "[neighbor]",
                        EnabledBackends) {
  const std::vector<double> radii = GENERATE(std::vector<double>{0.001, 0.004}, std::vector<double>{0.001, 0.002, 0.004});
  CAPTURE(radii.size(), radii.back() / radii.front());
  const double length = 0.06, big_r = 0.03, skin = 0.0005, spread = 0.05;
  const int n = 2500, n_species = int(radii.size());
  auto p = random_particles<TestType>(n, length, big_r, 9);
  {  // species by turns (the large ones few by number), radii within +-spread of each species' size
    auto hr = Kokkos::create_mirror_view(p.radius);
    auto hs = Kokkos::create_mirror_view(p.species);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-spread, spread);
    for (int i = 0; i < n; ++i) {
      const int s = i % 10 == 0 ? n_species - 1 : (i % n_species == n_species - 1 ? 0 : i % n_species);
      hs(i) = s;
      hr(i) = radii[s] * (1 + u(rng));
    }
    Kokkos::deep_copy(p.radius, hr);
    Kokkos::deep_copy(p.species, hs);
  }
  const double range = 2 * radii.back() * (1 + spread) + skin;
  HaloExchange<double, TestType> halo;
  halo.plan(Slabs::single(length, true), range, p);
  const double lo[3] = {-2 * range, -big_r, -big_r}, hi[3] = {length + 2 * range, big_r, big_r};
  // one grid: cells of the largest cutoff
  const CellGrid<double> coarse = make_grid(lo, hi, range);
  Bins<TestType> one;
  bin_particles(TestType(), coarse, length, p, p.n_total(), one);
  NeighborList<double, TestType> single, multi;
  build_neighbor_list(TestType(), one_grid_search(coarse, one, length, skin), p, single);
  // a grid per species: cells of each species' own cutoff, in Z-order for one of them
  NeighborSearch<double, TestType> search = one_grid_search(coarse, one, length, skin);
  search.n_sets = n_species;
  std::vector<Bins<TestType>> per(n_species);
  for (int s = 0; s < n_species; ++s) {
    const CellGrid<double> g = make_grid(lo, hi, 2 * radii[s] * (1 + spread) + skin);
    search.grid[s] = s == 1 ? z_ordered(g) : g;
    bin_particles(TestType(), search.grid[s], length, p, p.n_total(), per[s], s);
    search.bins[s] = per[s];
  }
  build_neighbor_list(TestType(), search, p, multi);
  REQUIRE(multi.n_slots == single.n_slots);
  const auto rows = [&](const NeighborList<double, TestType>& list) {
    auto off = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.offsets);
    auto nbr = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.nbr);
    return std::make_pair(std::vector<int>(off.data(), off.data() + n + 1), std::vector<int>(nbr.data(), nbr.data() + list.n_slots));
  };
  const auto [off_one, nbr_one] = rows(single);
  const auto [off_multi, nbr_multi] = rows(multi);
  CHECK(off_one == off_multi);
  CHECK(nbr_one == nbr_multi);  // the same entries, in the same (gid) order
  // against brute force
  auto hx = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.x);
  auto hr = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.radius);
  auto hg = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.gid);
  std::set<std::pair<GlobalId, GlobalId>> mine, ref;
  for (int i = 0; i < n; ++i) {
    for (int k = off_multi[i]; k < off_multi[i + 1]; ++k) mine.insert({hg(i), hg(nbr_multi[k])});
    for (int j = 0; j < n; ++j) {
      if (j == i) continue;
      double dx = hx(i, 0) - hx(j, 0);
      dx -= length * std::round(dx / length);
      const double dy = hx(i, 1) - hx(j, 1), dz = hx(i, 2) - hx(j, 2);
      const double cut = hr(i) + hr(j) + skin;
      if (dx * dx + dy * dy + dz * dz < cut * cut) ref.insert({hg(i), hg(j)});
    }
  }
  CHECK(ref.size() > 2000);
  CHECK(mine == ref);
}
