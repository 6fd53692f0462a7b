// Device memory a run of a scene needs, derived from the sizes of the fields
// the simulation allocates (each kernel structure counts its own bytes) and
// from the neighbors a packed bed of the scene's species has within the
// list's reach. `check` and `run` print it; `check` refuses a scene that
// would not fit. Measured against the Kokkos allocations in
// perf/results/memory_estimate.md.
#pragma once
#include "../scene/scene.hpp"

namespace tumbler {

struct MemoryEstimate {
  double neighbors_per_particle = 0;  // list slots per particle in a bed packed at tumbler.fill_packing
  double ghosts_per_particle = 0;     // periodic ghost copies per owned particle (one rank)
  // bytes, for all the particles
  double particles = 0, neighbor_lists = 0, pair_strategy = 0, search = 0;
  // what a restart adds: its first list reaches twice the skin, and the
  // lists after it keep that list's capacity
  double restart_extra = 0;
  double total() const { return particles + neighbor_lists + pair_strategy + search; }
  double after_restart() const { return total() + restart_extra; }
};

// For n particles on the default execution space.
MemoryEstimate estimate_memory(const Scene& s, double n);

// Neighbors per particle (slots of the full list, both directions) in a bed
// packed at solid fraction phi: for each pair of species, the number density
// of one times the volume within r_a + r_b + skin of the other (uniform
// density around each sphere: it leaves out the excess of touching
// neighbours, so it falls short of the lists of settled beds by about 20 %,
// perf/results/memory_estimate.md).
double neighbors_in_packing(const Scene& s, double phi, double skin);

}  // namespace tumbler
