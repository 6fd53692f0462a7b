// Moving whole particle states between ranks (host side, at neighbor
// rebuilds): everything a particle carries, contact history rows included,
// so nothing is lost or reset by crossing a slab face. Also the gather of
// the global state (checkpoints, snapshots) and the selection of one slab's
// particles from a global state (start, restart on any rank count).
#pragma once
#include "../sim/state_snapshot.hpp"
#include "slabs.hpp"

namespace tumbler {

// Particles of `global` whose axial position lies in this rank's slab.
StateSnapshot select_slab(const Slabs& slabs, const StateSnapshot& global);

// Send every particle outside this rank's slab to its owner (a neighbor; a
// jump over more than one slab is an error naming the particle).
StateSnapshot migrate(const Slabs& slabs, const StateSnapshot& local);

// The whole system on every rank, ranks' particles in rank order.
StateSnapshot gather(const Slabs& slabs, const StateSnapshot& local);

}  // namespace tumbler
