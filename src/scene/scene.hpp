// Scene: the validated, typed description of one run (SI units), read from a
// TOML file plus command-line overrides. Every key is documented in
// inputs/README.md; load_scene() rejects unknown keys, wrong types, missing
// keys and non-physical values with a SceneError naming file, key and range.
#pragma once
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace tumbler {

// neighbor.evaluate_pairs: every pair evaluated by one side ("once") or by
// both ("both"); "auto" leaves the choice to the execution space the
// simulation runs on (sim/simulation.hpp).
enum class PairEvaluation { automatic, once, both };
// neighbor.search: one cell grid for every particle, or one per species
// (kernels/neighbor.hpp, NeighborSearch); the same list either way.
enum class NeighborGrids { automatic, single, multi };

// material.law: the normal contact model (kernels/contact_law.hpp).
enum class ContactLaw { hooke, hertz };
// material.rolling: the rolling resistance (kernels/contact_law.hpp).
enum class RollingModel { none, cdt, epsd2 };

struct SceneError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct SpeciesSpec {
  std::string name;
  double diameter = 0;         // nominal diameter (m)
  double spread = 0.05;        // sizes uniform in [1 - spread, 1 + spread] x diameter
  double density = 0;          // kg/m^3
  double volume_fraction = 0;  // share of the total solid volume
};

struct Scene {
  std::string source;          // file the scene came from
  std::string resolved_toml;   // the full scene after overrides and defaults
  std::uint64_t seed = 1;
  std::string precision = "double";

  // tumbler: cylinder along x, centred on y = z = 0, x in [0, length)
  double diameter = 0, length = 0;
  bool periodic = true;        // ends = "periodic" | "walls"
  bool plates_turn = true;     // end_plates = "rotating" | "static" (walls only)
  double rpm = 0, rotation_start = 0;
  double fill = 0.5;           // bed volume / tumbler volume
  double fill_packing = 0.6;   // solid fraction of that bed

  std::vector<SpeciesSpec> species;

  // material (particle-particle and particle-wall)
  double youngs_modulus = 0, poisson_ratio = 0, restitution = 0, friction = 0;
  double wall_youngs_modulus = 0, wall_poisson_ratio = 0, wall_restitution = 0, wall_friction = 0;
  double plate_restitution = 0, plate_friction = 0;  // the end plates' (walls only), default: the cylinder's
  ContactLaw law = ContactLaw::hooke;  // law = "hooke" | "hertz"
  double characteristic_velocity = 0;  // V: Hooke's kn; Hertz: the impact speed of the reported contact time
  bool tangential = true;      // tangential = "history" | "none"
  double kt_ratio = 1.0;       // kt / kn
  bool tangential_damping = true;
  RollingModel rolling = RollingModel::none;   // rolling = "none" | "cdt" | "epsd2"
  double rolling_friction = 0, wall_rolling_friction = 0;  // mu_r

  double gravity = 9.81, gravity_start = 0;   // along -z from gravity_start on

  double dt = 0;
  double time_start = 0;       // simulated time at step 0 (a run --from a saved state starts there)
  double duration = 0;         // simulated seconds of this run (from time.duration or time.turns)
  double time_end() const { return time_start + duration; }
  double time_at(long step) const { return time_start + double(step) * dt; }  // simulated time after `step` steps

  double skin = 0;
  // tuning, not physics: how the work is done (bitwise the same results)
  bool reorder = true;
  PairEvaluation pair_evaluation = PairEvaluation::automatic;  // neighbor.evaluate_pairs (same forces bitwise)
  NeighborGrids neighbor_grids = NeighborGrids::automatic;     // neighbor.search (the same list)
  bool grid_per_species() const;  // the search's grids: one per species (multi, or auto for a wide size range)

  std::string out_dir;
  double series_every = 0, snapshot_every = 0, checkpoint_every = 0;
  double checkpoint_wall_seconds = 600;
  int axial_slices = 0;        // 0: one slice per smallest diameter (diag/diagnostics.cpp)

  // time-averaged fields in the flowing-layer frame (diag/layer_fields.hpp)
  bool fields = false;            // on when [fields] start is given
  double fields_start = 0, fields_end = 0;
  double fields_dx = 0.01, fields_dy = 0.01, fields_dz = 0, fields_dr = 0, fields_dtheta = 0;

  double max_overlap_fraction = 0.2;  // stop above this overlap / smaller radius

  // tuning, not physics: MPI (bitwise the same results on any rank count)
  int balance_every = 10;         // MPI: check the load every this many neighbor rebuilds (0: never)
  double balance_tolerance = 0.1; // rebalance when the largest rank holds more than (1 + tol) x the mean
  bool gpu_aware_mpi = false;     // hand device buffers to MPI directly (no host staging)

  double omega() const;        // rad/s
  double cyl_radius() const { return 0.5 * diameter; }
  double max_radius() const;   // largest radius any particle can have
  // How far a neighbor list built with this skin reaches: 2 r_max + skin
  // (ghost layers, cells; a slab is at least as wide with the 2 skin of the
  // list a restart builds).
  double interaction_range(double list_skin) const { return 2 * max_radius() + list_skin; }
  double min_radius() const;
};

// The largest scene file read (bytes): a scene is a few kB; anything near this
// is not one (inputs/README.md).
inline constexpr long kMaxSceneBytes = 16L << 20;

// Parse and validate. `overrides` are "key.path=value" strings (value in TOML
// syntax, bare words taken as strings), applied before validation.
Scene load_scene(const std::string& path, const std::vector<std::string>& overrides = {});
Scene load_scene_from_string(const std::string& text, const std::string& name,
                             const std::vector<std::string>& overrides = {});
// The scene as TOML with every key it uses at the value it uses (defaults
// and derived values filled in); load_scene reads it back into the same
// scene (`tumbler check --resolved`, the peers' input generators).
std::string resolved_scene_toml(const Scene& scene);

// Whether a resolved scene (a checkpoint's) is walled and does not name
// tumbler.end_plates: it was saved before the key existed, when the plates
// stood still (every resolved walled scene names it since).
bool predates_end_plates(const std::string& resolved_toml);

}  // namespace tumbler
