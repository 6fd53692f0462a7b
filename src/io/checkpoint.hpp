// Checkpoints: the full state of a run (scene text, particles, forces,
// contact and wall histories, step, time, wall angle) in one HDF5 file,
// written atomically (temporary file, fsync, rename) as
// DIR/checkpoint-<step>.h5, keeping the newest two. A checksum over all the
// state is stored and verified, so a truncated or corrupt file is refused.
#pragma once
#include <mpi.h>

#include <functional>
#include <string>
#include <vector>

#include <cstdint>
#include <stdexcept>

#include "../state/state_snapshot.hpp"

namespace tumbler {

struct CheckpointError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Checkpoint {
  std::string scene_toml;
  std::string scene_source;
  std::uint64_t rng_seed = 0;
  StateSnapshot state;
  // time-averaged field sums (diag/layer_fields.hpp), summed over ranks;
  // every rank passes the same values, rank 0 writes them
  std::vector<double> field_sums;
  long field_samples = 0;
};

// Write atomically; returns the path written. Removes all but the newest `keep`.
// With several ranks in `comm` this is collective: each rank passes its own
// part of the state and writes it into the one file (parallel HDF5).
std::string write_checkpoint(const std::string& dir, const Checkpoint& c, int keep = 2,
                             MPI_Comm comm = MPI_COMM_SELF);

// Read and verify one file; throws CheckpointError naming the file and the problem.
Checkpoint read_checkpoint(const std::string& path);

// A path the file system refuses to look at (too long, under a regular file):
// CheckpointError naming it. Not existing is left to the caller.
void check_checkpoint_path(const std::string& path);

// `path` is a checkpoint file or a run directory. For a directory, the newest
// valid checkpoint is used; corrupt ones, and those `accept` refuses (it throws
// CheckpointError: a checkpoint of another run), are reported in `warnings`
// and skipped.
Checkpoint load_latest_checkpoint(const std::string& path, std::string& used, std::vector<std::string>& warnings,
                                  const std::function<void(const Checkpoint&, const std::string&)>& accept = {});

}  // namespace tumbler
