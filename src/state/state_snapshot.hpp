// The full state of a run in host memory (double precision for any Real):
// what checkpoints store, what migrates between ranks.
#pragma once
#include <cstdint>
#include <vector>

#include "insertion.hpp"

namespace tumbler {

// Everything a checkpoint holds beyond the scene, in the simulation's
// current particle order (host copies, double precision for any Real).
struct StateSnapshot {
  long step = 0;
  double wall_angle = 0;
  long n_rebuilds = 0;
  HostParticles particles;          // owned, in index order
  std::vector<double> f, t, x_build, hist_cyl, hist_end_lo, hist_end_hi;  // 3 per particle
  std::vector<int> list_offsets;    // CSR rows of the contact history
  std::vector<std::int64_t> list_gid;
  std::vector<double> list_hist;    // 3 per slot
};

}  // namespace tumbler
