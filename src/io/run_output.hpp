// The run's HDF5 file (DIR/tumbler.h5) and its XDMF companion
// (DIR/tumbler.xdmf, so ParaView opens the snapshots as a time series).
// Layout:
//   /                 attrs: format_version (format_version.hpp), tumbler_version,
//                     scene_toml, scene_source, n_particles,
//                     species_names (by index, ","-joined), large_species, axis, gravity_direction
//   /series/<name>    one value (or row) per series time, attr "units"
//   /fields           time-averaged fields in the flowing-layer frame
//                     (diag/layer_fields.hpp), each dataset with attr "units"
//   /snapshots/NNNNNN position, velocity, angular_velocity (N x 3), radius,
//                     species, id (N); attrs time, step, wall_angle
// A restarted run appends to the same file.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "../scene/scene.hpp"
#include "../state/insertion.hpp"
#include "../diag/fields_result.hpp"
#include "h5.hpp"

namespace tumbler {

class RunOutput {
 public:
  // create == true: new file (with scene); false: append to an existing one.
  // Collective over `comm` (parallel HDF5 when it has several ranks).
  RunOutput(const std::string& dir, bool create, const Scene& scene, long n_particles, MPI_Comm comm = MPI_COMM_SELF);

  // Every write throws OutputWriteError (output_error.hpp) when it fails.
  // Drop the series rows and snapshots after `step`, and those whose write
  // was cut short (a restart from an earlier checkpoint writes them again).
  struct Rewound { long series_rows = 0, snapshots = 0; };
  Rewound rewind_to(long step);
  // One time-series row: name -> value (or row for profiles); units by name.
  void append_series(const std::map<std::string, std::vector<double>>& values,
                     const std::map<std::string, std::string>& units);
  // Each rank passes its own particles (collective); one rank: all of them.
  void write_snapshot(const HostParticles& p, double time, long step, double wall_angle);
  // The time-averaged fields (replaces an earlier /fields group). Collective.
  void write_fields(const FieldsResult& fields);
  void flush();
  const std::string& h5_path() const { return h5_path_; }

 private:
  void open(bool create, const Scene& scene, long n_particles);
  void append_series_row(const std::map<std::string, std::vector<double>>& values,
                         const std::map<std::string, std::string>& units);
  void write_snapshot_group(const HostParticles& p, double time, long step, double wall_angle);
  void write_fields_group(const FieldsResult& fields);
  void flush_now();
  void write_xdmf_file();  // collective
  void write_xdmf();       // rank 0
  std::string dir_, h5_path_, xdmf_path_;
  MPI_Comm comm_ = MPI_COMM_SELF;
  int rank_ = 0;
  h5::Handle file_;
  struct SnapInfo { std::string group; double time; long n; long step; };  // n < 0: incomplete
  std::vector<SnapInfo> snaps_;
};

}  // namespace tumbler
