// Moving whole particle states between ranks (host side, at neighbor
// rebuilds): everything a particle carries, contact history rows included,
// so nothing is lost or reset by crossing a slab face. Also the gather of
// the global state (checkpoints, snapshots) and the selection of one slab's
// particles from a global state (start, restart on any rank count).
#pragma once
#include "../state/state_snapshot.hpp"
#include "slabs.hpp"

namespace tumbler {

// Particles of `global` whose axial position lies in this rank's slab.
StateSnapshot select_slab(const Slabs& slabs, const StateSnapshot& global);

// Send every particle outside this rank's slab to its owner. Between two
// regular rebuilds only a neighbor can be the owner (a longer jump is an
// error naming the particle); after the bounds moved (any_rank) any can.
StateSnapshot migrate(const Slabs& slabs, const StateSnapshot& local, bool any_rank = false);

// Slab edges that give every rank the same number of particles (from a
// histogram of all ranks' axial positions), each slab at least min_width.
std::vector<double> balanced_bounds(const Slabs& slabs, const std::vector<double>& x_local, double min_width);

// The whole system on every rank, ranks' particles in rank order.
StateSnapshot gather(const Slabs& slabs, const StateSnapshot& local);

}  // namespace tumbler
