// Whole particle states on the host, between ranks: the gather of the
// global state (checkpoints, snapshots), the selection of one slab's
// particles from a global state (start, restart on any rank count), and the
// slab edges of a load balance. Each record carries everything a particle
// has, contact history rows included. (Particles that change slab during a
// run move on the device: migrate_device.hpp.)
#pragma once
#include "../state/state_snapshot.hpp"
#include "slabs.hpp"

namespace tumbler {

// Particles of `global` whose axial position lies in this rank's slab.
StateSnapshot select_slab(const Slabs& slabs, const StateSnapshot& global);

// Slab edges that give every rank the same number of particles (from a
// histogram of all ranks' axial positions), each slab at least min_width.
std::vector<double> balanced_bounds(const Slabs& slabs, const std::vector<double>& x_local, double min_width);

// The whole system on every rank, ranks' particles in rank order.
StateSnapshot gather(const Slabs& slabs, const StateSnapshot& local);

}  // namespace tumbler
