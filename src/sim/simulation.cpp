// Simulation<Real>: its construction, the step, the neighbor rebuild and
// the outputs (measures, snapshots). Copies between host and device are
// src/state/device_state.hpp; the guards' messages src/sim/guards.hpp; the
// reductions over ranks src/comm/reduce.hpp.
#include "simulation.hpp"

#include "../comm/migrate.hpp"
#include "../comm/reduce.hpp"
#include "../state/device_state.hpp"
#include "contact_model.hpp"
#include "guards.hpp"
#include "host_tuning.hpp"

#include <Kokkos_Timer.hpp>
#include <utility>

namespace tumbler {
namespace {

template <class V>
std::vector<double> to_host3(const V& v, int n) { return field_to_host<double>(v, std::size_t(n), 3); }

// A Kokkos profile region for the extent of a scope, when a tool is loaded:
// "tumbler::run_steps", "tumbler::step" and "tumbler::rebuild" let a tool
// tell a step's work from the rest, and a rebuild step from a steady one
// (perf/kokkos_counts.cpp). Without a tool, one test of a flag.
class ProfileRegion {
 public:
  explicit ProfileRegion(const char* name) : on_(Kokkos::Profiling::profileLibraryLoaded()) {
    if (on_) Kokkos::Profiling::pushRegion(name);
  }
  ~ProfileRegion() {
    if (on_) Kokkos::Profiling::popRegion();
  }
  ProfileRegion(const ProfileRegion&) = delete;
  ProfileRegion& operator=(const ProfileRegion&) = delete;

 private:
  bool on_;
};

// The scene's pair strategy, with this host's tuning.
template <class Real, class Space>
PairStrategy<Real, Space> tuned_pair_strategy(const Scene& scene) {
  PairStrategy<Real, Space> s = make_pair_strategy<Real, Space>(evaluates_pairs_once<Space>(scene.pair_evaluation));
  if (auto* once = std::get_if<PairsOnce<Real, Space>>(&s)) once->set_tuning(host_once_tuning());
  return s;
}

}  // namespace

template <class Real, class ExecSpace>
template <class F>
void Simulation<Real, ExecSpace>::timed(const char* stage, F&& f) {
  if (!profile_) { f(); return; }
  Kokkos::fence();
  Kokkos::Timer timer;
  f();
  Kokkos::fence();
  times_[stage] += timer.seconds();
}

// ---- construction: the state on the device, its first list and forces --

template <class Real, class ExecSpace>
Simulation<Real, ExecSpace>::Simulation(const Scene& scene, const HostParticles& initial, const Slabs& slabs)
    : scene_(scene), settings_(StepSettings<Real>::from(scene)), slabs_(slabs),
      pairs_(tuned_pair_strategy<Real, Space>(scene)) {
  if (slabs_.distributed()) {
    StateSnapshot global;
    global.particles = initial;
    upload(select_slab(slabs_, global).particles);
  } else {
    upload(initial);
  }
  rebuild(RebuildOptions::regular(settings_.skin));
  compute_forces_now();
}

template <class Real, class ExecSpace>
Simulation<Real, ExecSpace>::Simulation(const Scene& scene, const StateSnapshot& s, const Slabs& slabs)
    : scene_(scene), settings_(StepSettings<Real>::from(scene)), slabs_(slabs),
      pairs_(tuned_pair_strategy<Real, Space>(scene)) {
  PairHistories<Real, Space> saved = load_snapshot(slabs_.distributed() ? select_slab(slabs_, s) : s);
  rebuild(RebuildOptions::after_restart(settings_.skin), std::move(saved));
}

template <class Real, class ExecSpace>
PairHistories<Real, typename Simulation<Real, ExecSpace>::Space> Simulation<Real, ExecSpace>::load_snapshot(const StateSnapshot& s) {
  const int width = history_width(scene_);
  if (s.history_width != width) return load_snapshot(with_history_width(s, width));
  load_state(s);
  step_ = s.step;
  wall_angle_ = s.wall_angle;
  n_rebuilds_ = s.n_rebuilds;
  return load_pair_histories<Real, Space>(s);  // rows in saved order, for the first build
}

template <class Real, class ExecSpace>
void Simulation<Real, ExecSpace>::upload(const HostParticles& hp) {
  StateSnapshot s;
  s.particles = hp;
  s.history_width = history_width(scene_);
  load_state(s);
}

// The particles from the snapshot (room for the first ghosts too), and the
// force parameters of the scene.
template <class Real, class ExecSpace>
void Simulation<Real, ExecSpace>::load_state(const StateSnapshot& s) {
  load_particles(s, !settings_.periodic, capacity_for(int(s.particles.size())), p_);
  params_.table = make_contact_table<Real>(scene_);
  params_.dt = settings_.dt;
  params_.length = settings_.length;
  params_.cyl_radius = settings_.cyl_radius;
}

// ---- the step ------------------------------------------------------------

template <class Real, class ExecSpace>
void Simulation<Real, ExecSpace>::compute_forces_now() {
  const double t = time();
  params_.omega = Real(settings_.omega_at(t));
  params_.gravity = {0, 0, t >= settings_.gravity_start ? Real(-settings_.gravity) : Real(0)};
  const Space space;
  timed("forces", [&] {
    with_contact_model(scene_, [&](auto model) { compute_forces<decltype(model)>(space, params_, p_, list_, pairs_); });
  });
}

// Velocity Verlet, n times: half kick, drift, neighbors, forces, half kick.
// Within the call each step's second half kick rides on the next step's
// first pass (the same operations in the same order: bitwise the split
// kicks); the last step's is applied before returning.
template <class Real, class ExecSpace>
void Simulation<Real, ExecSpace>::run_steps(long n) {
  const ProfileRegion stretch("tumbler::run_steps");
  for (long k = 0; k < n; ++k) {
    const ProfileRegion region("tumbler::step");
    const bool moved_half_skin = kick_and_drift(k > 0);
    update_neighbors(moved_half_skin);
    wall_angle_ += settings_.omega_at(time()) * settings_.dt_seconds;  // rotation over this step
    ++step_;
    compute_forces_now();
  }
  if (n > 0) second_half_kick();
}

template <class Real, class ExecSpace>
bool Simulation<Real, ExecSpace>::kick_and_drift(bool with_last_kick) {
  Real max_disp_sq = 0;
  timed("integrate", [&] { max_disp_sq = integrate_first_half(Space(), settings_.dt, p_, with_last_kick); });
  if (slabs_.distributed()) max_disp_sq = Real(max_over_ranks(slabs_, double(max_disp_sq)));  // every rank rebuilds at the same steps
  return max_disp_sq > settings_.half_skin_sq;
}

template <class Real, class ExecSpace>
void Simulation<Real, ExecSpace>::update_neighbors(bool rebuild_now) {
  if (rebuild_now) {
    rebuild(RebuildOptions::regular(settings_.skin));
  } else if (slabs_.left() >= 0 || slabs_.right() >= 0) {  // a neighbor, or itself (periodic)
    timed("halo", [&] { exchange_.refresh(slabs_, p_); });
  }
}

template <class Real, class ExecSpace>
void Simulation<Real, ExecSpace>::second_half_kick() {
  timed("integrate", [&] { integrate_second_half(Space(), settings_.dt, p_); });
}

// ---- the neighbor rebuild ------------------------------------------------

template <class Real, class ExecSpace>
void Simulation<Real, ExecSpace>::rebuild(const RebuildOptions& how, PairHistories<Real, Space> histories) {
  const ProfileRegion region("tumbler::rebuild");
  const Real build_skin = Real(how.skin);
  const Space space;
  const StepSettings<Real>& set = settings_;
  const Real length = set.length;
  const Real range = Real(set.range(double(build_skin)));
  const bool migrating = how.wrap && slabs_.distributed();
  // the pair histories by gid, before rows move (a restart's first build: the checkpoint's)
  if (set.tangential && histories.n_rows == 0) histories = pair_histories();
  timed("rebuild::wrap", [&] {
    if (how.wrap && set.periodic) wrap_axial(space, length, p_);
  });
  if (migrating) {  // regular rebuild: particles move to their slab's rank
    timed("rebuild::migrate", [&] {
      const bool rebalance = needs_rebalance();
      if (rebalance) {  // move the slab edges to equal particle counts, then everyone migrates
        const std::vector<double> x = to_host3(p_.x, p_.n_local);
        std::vector<double> xs;
        for (std::size_t i = 0; i < x.size(); i += 3) xs.push_back(x[i]);
        slabs_.bounds = balanced_bounds(slabs_, xs, set.range(2 * set.skin));
      }
      n_migrated_ = migration_.migrate(slabs_, p_, histories, set.tangential, !set.periodic, rebalance,
                                       set.gpu_aware_mpi);
    });
  }
  // grid over the tumbler plus ghost layers and a margin for unwrapped strays
  const Real margin = Real(set.skin) + range;
  const Real big_r = set.cyl_radius;
  const Real lo[3] = {set.periodic ? -margin : -Real(set.skin), -big_r - margin, -big_r - margin};
  const Real hi[3] = {set.periodic ? length + margin : length + Real(set.skin), big_r + margin, big_r + margin};
  const CellGrid<Real> grid = make_grid(lo, hi, range);

  using Mem = typename Space::memory_space;
  const int n = p_.n_local;
  grow(old_row_, "tumbler::old_row", std::size_t(n));
  timed("rebuild::reorder", [&] {
    if (set.reorder) {
      p_.n_ghost = 0;
      bin_particles(space, z_ordered(grid), length, p_, n, order_bins_);
      const Kokkos::View<const int*, Mem> perm = order_bins_.entries;  // new index -> old index (cell order)
      set_old_rows(space, perm, old_row_, n);
      permute_particles(space, p_, perm);
    } else {
      set_old_rows(space, Kokkos::View<const int*, Mem>(), old_row_, n);
    }
  });
  timed("rebuild::halo", [&] {
    exchange_.set_gpu_aware(set.gpu_aware_mpi);
    exchange_.plan(slabs_, range, p_);
  });
  // the search: every entry on the grid above, or each species on a grid of
  // its own, cells as large as its cutoff with itself
  NeighborSearch<Real, Space> search = one_grid_search(grid, bins_, length, build_skin);
  if (set.grid_per_species) {
    search.n_sets = set.n_species;
    for (int s = 0; s < search.n_sets; ++s) search.grid[s] = make_grid(lo, hi, 2 * set.search_radius[s] + build_skin);
  }
  timed("rebuild::bin", [&] {
    if (search.n_sets == 1) {
      bin_particles(space, grid, length, p_, p_.n_total(), bins_);
      search.bins[0] = bins_;
    } else {
      for (int s = 0; s < search.n_sets; ++s) {
        bin_particles(space, search.grid[s], length, p_, p_.n_total(), species_bins_[s], s);
        search.bins[s] = species_bins_[s];
      }
    }
  });
  timed("rebuild::neighbor", [&] {
    build_neighbor_list(space, search, p_, list_);
    with_normal_model(scene_, [&](auto normal) {
      using Normal = decltype(normal);
      prepare_pairs<Normal>(space, params_.table, p_, list_,
                            HistoryCarry<Real, Space>{histories, old_row_, p_.history_width}, pairs_);
      set_wall_stiffness<Normal>(space, params_.table, p_);
    });
  });
  if (how.reset_build_positions) save_build_positions(space, p_);
  ++n_rebuilds_;
}

template <class Real, class ExecSpace>
bool Simulation<Real, ExecSpace>::needs_rebalance() const {
  const StepSettings<Real>& set = settings_;
  if (set.balance_every <= 0 || n_rebuilds_ % set.balance_every != 0) return false;
  const long n = p_.n_local, largest = max_over_ranks(slabs_, n), total = sum_over_ranks(slabs_, n);
  return double(largest) > (1 + set.balance_tolerance) * double(total) / slabs_.size;
}

// ---- outputs: guards, measures, snapshots --------------------------------

template <class Real, class ExecSpace>
void Simulation<Real, ExecSpace>::check_state() {
  const Space space;
  const FaultReport fault = find_fault(space, p_, settings_.cyl_radius, settings_.length, !settings_.periodic);
  const auto m = measure_state(space, p_, list_, settings_.length, !settings_.periodic);
  const std::string message = guard_message(fault, m, settings_.max_overlap_fraction, p_, step_, time());
  const int bad = message.empty() ? 0 : 1;
  const int any_bad = max_over_ranks(slabs_, bad);  // every rank first, then the throw: none is left waiting
  if (bad) throw RunFault(message);
  if (any_bad) throw RunFault("a fault on another rank stopped the run at step " + std::to_string(step_));
}

template <class Real, class ExecSpace>
StateMeasures<Real> Simulation<Real, ExecSpace>::measure() const {
  StateMeasures<Real> m = measure_state(Space(), p_, list_, settings_.length, !settings_.periodic);
  if (slabs_.distributed()) {
    double sums[4] = {m.kinetic_energy, m.wall_torque, m.plate_torque[0], m.plate_torque[1]};
    sum_over_ranks(slabs_, sums, 4);
    m.kinetic_energy = sums[0];
    m.wall_torque = sums[1];
    m.plate_torque[0] = sums[2];
    m.plate_torque[1] = sums[3];
    m.max_overlap_ratio = max_over_ranks(slabs_, m.max_overlap_ratio);
    m.n_contacts = sum_over_ranks(slabs_, m.n_contacts);
  }
  return m;
}

template <class Real, class ExecSpace>
long Simulation<Real, ExecSpace>::n_particles_total() const {
  return sum_over_ranks(slabs_, long(p_.n_local));
}

template <class Real, class ExecSpace>
StateSnapshot Simulation<Real, ExecSpace>::global_snapshot() const {
  return slabs_.distributed() ? gather(slabs_, snapshot()) : snapshot();
}

template <class Real, class ExecSpace>
StateSnapshot Simulation<Real, ExecSpace>::snapshot() const {
  StateSnapshot s;
  s.step = step_;
  s.wall_angle = wall_angle_;
  s.n_rebuilds = n_rebuilds_;
  save_particles(p_, !settings_.periodic, s);
  save_pair_histories(pair_histories(), p_.n_local, settings_.tangential, s);
  return s;
}

template <class Real, class ExecSpace>
HostParticles Simulation<Real, ExecSpace>::particles_by_gid() const {
  return sorted_by_gid(global_snapshot().particles);
}

template class Simulation<double>;
template class Simulation<float>;
#if TUMBLER_HAS_EXTRA_SERIAL
template class Simulation<double, Kokkos::Serial>;
#endif

}  // namespace tumbler
