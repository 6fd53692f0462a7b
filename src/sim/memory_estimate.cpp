#include "memory_estimate.hpp"

#include <algorithm>
#include <cmath>

#include "contact_model.hpp"
#include "simulation.hpp"

namespace tumbler {

double neighbors_in_packing(const Scene& s, double phi, double skin) {
  const double four_thirds_pi = 4.0 / 3.0 * M_PI;
  std::vector<double> r, density;  // nominal radius, particles per m^3 of bed
  for (const auto& sp : s.species) {
    r.push_back(0.5 * sp.diameter);
    density.push_back(phi * sp.volume_fraction / (four_thirds_pi * std::pow(r.back(), 3)));
  }
  double total = 0, sum = 0;
  for (std::size_t a = 0; a < r.size(); ++a) {
    double around_a = 0;
    for (std::size_t b = 0; b < r.size(); ++b) around_a += density[b] * four_thirds_pi * std::pow(r[a] + r[b] + skin, 3);
    sum += density[a] * around_a;
    total += density[a];
  }
  return total > 0 ? sum / total : 0;
}

namespace {

template <class Real, class Space>
MemoryEstimate estimate(const Scene& s, double n) {
  MemoryEstimate m;
  const double growth = 1.25;  // every buffer grows to its need + a quarter
  m.neighbors_per_particle = neighbors_in_packing(s, s.fill_packing, s.skin);
  // one rank: the periodic halo copies the particles within the interaction
  // range of either end
  m.ghosts_per_particle = s.periodic ? std::min(1.0, 2 * s.interaction_range(s.skin) / s.length) : 0;
  const double entries = n * growth * std::max(1.0, (1 + m.ghosts_per_particle) / growth);
  const double slots = growth * n * m.neighbors_per_particle, rows = growth * n;
  using List = NeighborList<Real, Space>;
  m.particles = entries * double(Particles<Real, Space>::bytes_per_entry(!s.periodic, history_width(s)));
  const auto list_bytes = [&](double n_slots) {
    return n_slots * double(List::bytes_per_slot()) + rows * double(List::bytes_per_row());
  };
  const bool once = evaluates_pairs_once<Space>(s.pair_evaluation);
  const auto strategy_bytes = [&](double n_slots) {
    return once ? n_slots * double(PairsOnce<Real, Space>::bytes_per_slot(history_width(s))) +
                      rows * double(PairsOnce<Real, Space>::bytes_per_row())
                : n_slots * double(PairsBoth<Real, Space>::bytes_per_slot(history_width(s)));
  };
  // the list, and at each rebuild the pair histories it carries from (at
  // most one per slot: a bound, since only the pairs with a history are kept)
  using Histories = PairHistories<Real, Space>;
  const double histories = s.tangential ? slots * double(Histories::bytes_per_slot(history_width(s))) + rows * double(Histories::bytes_per_row()) : 0;
  m.neighbor_lists = list_bytes(slots) + histories;
  m.pair_strategy = strategy_bytes(slots);
  const double restart_slots = growth * n * neighbors_in_packing(s, s.fill_packing, 2 * s.skin);
  m.restart_extra = list_bytes(restart_slots) - list_bytes(slots) + strategy_bytes(restart_slots) - strategy_bytes(slots);
  // the neighbor search's and the reordering's bins (entries, cell of each
  // entry), the old rows, the halo plan; and the cells of both grids
  using Bin = Bins<Space>;
  const double per_entry = double(entry_bytes<decltype(Bin::entries)>() + entry_bytes<decltype(Bin::cell_of)>());
  const double range = s.interaction_range(s.skin), margin = s.skin + range;
  const double box = (s.length + 2 * margin) * std::pow(2 * (s.cyl_radius() + margin), 2);
  const double cells = box / std::pow(range, 3);
  m.search = 2 * entries * per_entry + rows * sizeof(int) + 2 * growth * n * m.ghosts_per_particle * sizeof(int) +
             2 * cells * double(entry_bytes<decltype(Bin::offsets)>());
  if (s.grid_per_species())  // a grid and bins per species besides the reordering's
    for (const auto& sp : s.species) {
      const double cut = sp.diameter * (1 + sp.spread) + s.skin;
      m.search += entries * per_entry + box / std::pow(cut, 3) * double(entry_bytes<decltype(Bin::offsets)>());
    }
  return m;
}

}  // namespace

MemoryEstimate estimate_memory(const Scene& s, double n) {
  using Space = Kokkos::DefaultExecutionSpace;
  return s.precision == "float" ? estimate<float, Space>(s, n) : estimate<double, Space>(s, n);
}

}  // namespace tumbler
