// Simulation<Real>: the one owner of the run state (particles, halo plans,
// bins, neighbor list with contact history) and the step pipeline:
//   1. half kick + drift (kernels/integrate.hpp)
//   2. if any particle moved more than skin/2: wrap, reorder, halo plan,
//      bin, rebuild the neighbor list and carry histories over
//      otherwise refresh the ghost copies
//   3. contact forces, walls, gravity (kernels/forces.hpp)
//   4. second half kick
// run_steps(n) fuses each step's second half kick into the next step's
// first pass (bitwise the same, one pass over the particles fewer) and ends
// with the last one, so the state is always a finished step between calls.
// Real is float or double; everything is on Kokkos' default execution space.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "../../kernels/checks.hpp"
#include "../../kernels/forces.hpp"
#include "../../kernels/halo.hpp"
#include "../../kernels/integrate.hpp"
#include "../../kernels/reorder.hpp"
#include "../scene/contact_params.hpp"
#include "../comm/halo_exchange.hpp"
#include "../comm/migrate_device.hpp"
#include "../comm/slabs.hpp"
#include "../state/insertion.hpp"
#include "../state/state_snapshot.hpp"
#include "backends.hpp"
#include "step_settings.hpp"

namespace tumbler {

// neighbor.evaluate_pairs = "auto": "once" where the space runs on the host
// (measured faster there, perf/bench.py --set neighbor.evaluate_pairs=...),
// "both", the single kernel, on GPUs (not yet measured there).
template <class Space>
constexpr bool evaluates_pairs_once(PairEvaluation e) {
  if (e != PairEvaluation::automatic) return e == PairEvaluation::once;
  return Kokkos::SpaceAccessibility<Kokkos::HostSpace, typename Space::memory_space>::accessible;
}

// What a neighbor rebuild does besides building the list.
struct RebuildOptions {
  bool wrap;                   // wrap positions into the period first (and, with ranks, migrate)
  bool reset_build_positions;  // the new list's reference positions are the current ones
  double skin;                 // the new list's skin
  // a rebuild of the run: wrap, migrate, new reference positions, the scene's skin
  static RebuildOptions regular(double skin) { return {true, true, skin}; }
  // the first list of a restart: raw positions stay bitwise as saved, and the
  // saved reference positions are kept so the next regular rebuild comes at
  // the step it would have come at; every particle may be skin/2 from them
  // now and skin/2 more at that rebuild, so the list reaches twice the skin
  static RebuildOptions after_restart(double skin) { return {false, false, 2 * skin}; }
};

// A run that went wrong: what, where and what to change.
struct RunFault : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Wall-clock seconds per pipeline stage (filled when profiling is on).
using StageTimes = std::map<std::string, double>;

template <class Real, class ExecSpace = Kokkos::DefaultExecutionSpace>
class Simulation {
 public:
  using Space = ExecSpace;

  // `initial` and `restart` are the whole system; with several ranks each
  // keeps the particles of its slab.
  Simulation(const Scene& scene, const HostParticles& initial, const Slabs& slabs);
  Simulation(const Scene& scene, const StateSnapshot& restart, const Slabs& slabs);
  Simulation(const Scene& scene, const HostParticles& initial)
      : Simulation(scene, initial, Slabs::single(scene.length, scene.periodic)) {}
  Simulation(const Scene& scene, const StateSnapshot& restart)
      : Simulation(scene, restart, Slabs::single(scene.length, scene.periodic)) {}

  void step() { run_steps(1); }
  void run_steps(long n);

  long step_count() const { return step_; }
  double time() const { return settings_.time_at(step_); }
  double wall_angle() const { return wall_angle_; }
  long n_rebuilds() const { return n_rebuilds_; }
  int n_particles() const { return p_.n_local; }   // on this rank
  long n_particles_total() const;                  // on all ranks
  const Slabs& slabs() const { return slabs_; }
  int n_ghosts() const { return p_.n_ghost; }
  int n_neighbor_slots() const { return list_.n_slots; }
  long n_migrated() const { return n_migrated_; }  // sent + received by this rank at the last migrating rebuild

  // Raise RunFault if a particle is non-finite, outside the tumbler, or an
  // overlap exceeds the scene's limit.
  void check_state();
  StateMeasures<Real> measure() const;      // over all ranks

  HostParticles particles_by_gid() const;  // all ranks' particles, sorted by global id
  StateSnapshot snapshot() const;          // this rank's state
  StateSnapshot global_snapshot() const;   // the whole system (checkpoints); collective

  void set_profiling(bool on) { profile_ = on; }
  const StageTimes& stage_times() const { return times_; }
  const Particles<Real, Space>& particles() const { return p_; }
  const NeighborList<Real, Space>& neighbor_list() const { return list_; }
  // the current pair histories by gid (what a snapshot saves), on the device
  PairHistories<Real, Space> pair_histories() const { return tumbler::pair_histories(Space(), p_, list_, pairs_); }
  const PairStrategy<Real, Space>& pair_strategy() const { return pairs_; }
  bool pairs_once() const { return std::holds_alternative<PairsOnce<Real, Space>>(pairs_); }
  const ForceParams<Real>& force_params() const { return params_; }  // as of the last force evaluation
  const Scene& scene() const { return scene_; }
  // Rebuild now (tests: forced rebuild must not change the trajectory).
  void force_rebuild() { rebuild(RebuildOptions::regular(settings_.skin)); }

 private:
  void upload(const HostParticles& hp);
  void load_state(const StateSnapshot& s);  // the particles (src/state/device_state.hpp) and force parameters
  PairHistories<Real, Space> load_snapshot(const StateSnapshot& s);  // the state; returns its pair histories
  bool needs_rebalance() const;                 // collective
  // `histories`: a checkpoint's pair histories for a restart's first build
  // (none: the strategy's current ones are carried)
  void rebuild(const RebuildOptions& how, PairHistories<Real, Space> histories = {});
  // the parts of a step (run_steps)
  // [the previous step's second half kick +] first half kick + drift; true
  // when a particle has moved more than skin/2 since the last build (all ranks)
  bool kick_and_drift(bool with_last_kick);
  void update_neighbors(bool rebuild_now);  // rebuild the list, or refresh the ghosts
  void compute_forces_now();
  void second_half_kick();
  template <class F> void timed(const char* stage, F&& f);

  Scene scene_;
  StepSettings<Real> settings_;  // what the step and rebuild read, from scene_
  ForceParams<Real> params_;
  Particles<Real, Space> p_;
  Slabs slabs_;
  HaloExchange<Real, Space> exchange_;  // the ghosts, from this rank or its neighbors
  DeviceMigration<Real, Space> migration_;  // particles that change slab, at rebuilds
  long n_migrated_ = 0;
  Bins<Space> bins_, order_bins_;
  Bins<Space> species_bins_[kMaxSpecies];  // the search's bins, one per species (Scene::grid_per_species)
  NeighborList<Real, Space> list_;
  PairStrategy<Real, Space> pairs_;  // owns what its way of evaluating the pairs needs
  Kokkos::View<int*, typename Space::memory_space> old_row_;
  long step_ = 0;
  long n_rebuilds_ = 0;
  double wall_angle_ = 0;
  bool profile_ = false;
  StageTimes times_;
};

extern template class Simulation<double>;
extern template class Simulation<float>;
#if TUMBLER_HAS_EXTRA_SERIAL
// the Serial build of the pipeline, for backend comparisons
extern template class Simulation<double, Kokkos::Serial>;
#endif

}  // namespace tumbler
