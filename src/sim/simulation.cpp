// The step pipeline and neighbor rebuilds of Simulation<Real>.
#include "simulation.hpp"

#include "../comm/migrate.hpp"
#include "contact_model.hpp"

#include <Kokkos_Timer.hpp>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <stdexcept>
#include <utility>
#include <sstream>

namespace tumbler {
namespace {

// Entry i, component d of a field (rank 1: d is 0).
template <class V>
KOKKOS_INLINE_FUNCTION auto& component(const V& v, std::size_t i, int d) {
  if constexpr (V::rank == 1) return v(i);
  else return v(i, d);
}

// n entries of `width` values from the host into a device field.
template <class V, class T>
void field_to_device(const V& dst, const std::vector<T>& src, std::size_t n, int width) {
  using Value = typename V::non_const_value_type;
  auto h = Kokkos::create_mirror_view(dst);
  for (std::size_t i = 0; i < n; ++i)
    for (int d = 0; d < width; ++d) component(h, i, d) = Value(src[std::size_t(width) * i + d]);
  Kokkos::deep_copy(dst, h);
}
// The first n entries of a device field, `width` values each, on the host.
template <class T, class V>
std::vector<T> field_to_host(const V& v, std::size_t n, int width) {
  std::vector<T> out(std::size_t(width) * n);
  if (v.extent(0) == 0) return out;
  auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
  for (std::size_t i = 0; i < n; ++i)
    for (int d = 0; d < width; ++d) out[std::size_t(width) * i + d] = T(component(h, i, d));
  return out;
}
template <class V>
std::vector<double> to_host3(const V& v, int n) { return field_to_host<double>(v, std::size_t(n), 3); }

// f(values) for the snapshot's array of the device field `name`.
template <class Snapshot, class F>
void with_snapshot_field(Snapshot& s, const char* name, F&& f) {
  bool found = false;
  StateSnapshot::for_each_field(s, [&](auto& values, const char* n, int, bool) {
    if (std::strcmp(n, name) == 0) { f(values); found = true; }
  });
  if (!found) throw std::logic_error(std::string("StateSnapshot has no array for the particle field ") + name);
}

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

template <class Real, class ExecSpace>
Simulation<Real, ExecSpace>::Simulation(const Scene& scene, const HostParticles& initial, const Slabs& slabs)
    : scene_(scene), slabs_(slabs),
      pairs_(make_pair_strategy<Real, Space>(evaluates_pairs_once<Space>(scene.pair_evaluation))) {
  if (slabs_.distributed()) {
    StateSnapshot global;
    global.particles = initial;
    upload(select_slab(slabs_, global).particles);
  } else {
    upload(initial);
  }
  rebuild(RebuildOptions::regular(scene_.skin));
  compute_forces_now();
}

template <class Real, class ExecSpace>
Simulation<Real, ExecSpace>::Simulation(const Scene& scene, const StateSnapshot& s, const Slabs& slabs)
    : scene_(scene), slabs_(slabs),
      pairs_(make_pair_strategy<Real, Space>(evaluates_pairs_once<Space>(scene.pair_evaluation))) {
  PairHistories<Real, Space> saved = load_snapshot(slabs_.distributed() ? select_slab(slabs_, s) : s);
  rebuild(RebuildOptions::after_restart(scene_.skin), std::move(saved));
}

template <class Real, class ExecSpace>
PairHistories<Real, typename Simulation<Real, ExecSpace>::Space> Simulation<Real, ExecSpace>::load_snapshot(const StateSnapshot& s) {
  const int width = history_width(scene_);
  if (s.history_width != width) return load_snapshot(with_history_width(s, width));
  load_fields(s);
  step_ = s.step;
  wall_angle_ = s.wall_angle;
  n_rebuilds_ = s.n_rebuilds;
  // The saved pair histories, rows in saved order, for the first build.
  using Mem = typename Space::memory_space;
  const int n = p_.n_local;
  PairHistories<Real, Space> saved;
  saved.n_rows = n;
  saved.n_slots = int(s.list_gid.size());
  saved.offsets = Kokkos::View<int*, Mem>("tumbler::saved::offsets", n + 1);
  saved.nbr_gid = Kokkos::View<GlobalId*, Mem>("tumbler::saved::gid", std::max<std::size_t>(1, s.list_gid.size()));
  saved.hist = Kokkos::View<Real**, Mem>("tumbler::saved::hist", std::max<std::size_t>(1, s.list_gid.size()),
                                         std::size_t(width));
  if (!s.list_offsets.empty()) field_to_device(saved.offsets, s.list_offsets, std::size_t(n) + 1, 1);
  field_to_device(saved.nbr_gid, s.list_gid, s.list_gid.size(), 1);
  if (width > 0) field_to_device(saved.hist, s.list_hist, s.list_gid.size(), width);
  return saved;
}

template <class Real, class ExecSpace>
void Simulation<Real, ExecSpace>::upload(const HostParticles& hp) {
  StateSnapshot s;
  s.particles = hp;
  load_fields(s);
}

// Every carried field from the snapshot's array of the same name (a field
// the snapshot leaves empty starts at zero), images at 0.
template <class Real, class ExecSpace>
void Simulation<Real, ExecSpace>::load_fields(const StateSnapshot& s) {
  const std::size_t n = s.particles.size();
  p_.n_local = int(n);
  p_.n_ghost = 0;
  p_.history_width = history_width(scene_);
  p_.reserve(int(n + n / 4 + 64), !scene_.periodic);
  Particles<Real, Space>::for_each_field(p_, !scene_.periodic, [&](auto& view, const char* name, FieldRole role, int width) {
    if (role == FieldRole::Image) Kokkos::deep_copy(view, 0);
    if (!carried(role)) return;
    with_snapshot_field(s, name, [&](const auto& values) {
      if (values.empty()) return;
      if (values.size() != n * std::size_t(width))
        throw std::runtime_error(std::string("the saved state's ") + name + " holds " + std::to_string(values.size()) +
                                 " values, not " + std::to_string(width) + " for each of " + std::to_string(n) +
                                 " particles");
      field_to_device(view, values, n, width);
    });
  });

  params_.table = make_contact_table<Real>(scene_);
  params_.dt = Real(scene_.dt);
  params_.length = Real(scene_.length);
  params_.cyl_radius = Real(scene_.cyl_radius());
}

template <class Real, class ExecSpace>
void Simulation<Real, ExecSpace>::rebuild(const RebuildOptions& how, PairHistories<Real, Space> histories) {
  const ProfileRegion region("tumbler::rebuild");
  const Real build_skin = Real(how.skin);
  const Space space;
  const Real length = Real(scene_.length);
  const Real range = Real(scene_.interaction_range(double(build_skin)));
  const bool migrating = how.wrap && slabs_.distributed();
  // the pair histories by gid, before rows move (a restart's first build: the checkpoint's)
  if (scene_.tangential && histories.n_rows == 0) histories = pair_histories();
  timed("rebuild::wrap_reorder", [&] {
    if (how.wrap && scene_.periodic) wrap_axial(space, length, p_);
  });
  if (migrating) {  // regular rebuild: particles move to their slab's rank
    timed("rebuild::migrate", [&] {
      const bool rebalance = needs_rebalance();
      if (rebalance) {  // move the slab edges to equal particle counts, then everyone migrates
        const std::vector<double> x = to_host3(p_.x, p_.n_local);
        std::vector<double> xs;
        for (std::size_t i = 0; i < x.size(); i += 3) xs.push_back(x[i]);
        slabs_.bounds = balanced_bounds(slabs_, xs, scene_.interaction_range(2 * scene_.skin));
      }
      n_migrated_ = migration_.migrate(slabs_, p_, histories, scene_.tangential, !scene_.periodic, rebalance,
                                       scene_.gpu_aware_mpi);
    });
  }
  // grid over the tumbler plus ghost layers and a margin for unwrapped strays
  const Real margin = Real(scene_.skin) + range;
  const Real big_r = Real(scene_.cyl_radius());
  const Real lo[3] = {scene_.periodic ? -margin : -Real(scene_.skin), -big_r - margin, -big_r - margin};
  const Real hi[3] = {scene_.periodic ? length + margin : length + Real(scene_.skin), big_r + margin, big_r + margin};
  const CellGrid<Real> grid = make_grid(lo, hi, range);

  using Mem = typename Space::memory_space;
  const int n = p_.n_local;
  if (int(old_row_.extent(0)) < n)
    old_row_ = Kokkos::View<int*, Mem>(Kokkos::view_alloc(Kokkos::WithoutInitializing, "tumbler::old_row"), n + n / 4 + 16);
  timed("rebuild::wrap_reorder", [&] {
    if (scene_.reorder) {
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
    exchange_.set_gpu_aware(scene_.gpu_aware_mpi);
    exchange_.plan(slabs_, range, p_);
  });
  // the search: every entry on the grid above, or each species on a grid of
  // its own, cells as large as its cutoff with itself
  NeighborSearch<Real, Space> search = one_grid_search(grid, bins_, length, build_skin);
  if (scene_.grid_per_species()) {
    search.n_sets = int(scene_.species.size());
    for (int s = 0; s < search.n_sets; ++s) {
      const Real r_s = Real(0.5 * scene_.species[s].diameter * (1 + scene_.species[s].spread));
      search.grid[s] = make_grid(lo, hi, 2 * r_s + build_skin);
    }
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
void Simulation<Real, ExecSpace>::compute_forces_now() {
  const double t = time();
  params_.omega = Real(omega_at(t));
  params_.gravity = {0, 0, t >= scene_.gravity_start ? Real(-scene_.gravity) : Real(0)};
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
    wall_angle_ += omega_at(time()) * scene_.dt;  // rotation over this step
    ++step_;
    compute_forces_now();
  }
  if (n > 0) second_half_kick();
}

template <class Real, class ExecSpace>
bool Simulation<Real, ExecSpace>::kick_and_drift(bool with_last_kick) {
  Real max_disp_sq = 0;
  timed("integrate", [&] { max_disp_sq = integrate_first_half(Space(), Real(scene_.dt), p_, with_last_kick); });
  if (slabs_.distributed()) {  // every rank rebuilds at the same steps
    double local = max_disp_sq, global = 0;
    MPI_Allreduce(&local, &global, 1, MPI_DOUBLE, MPI_MAX, slabs_.comm);
    max_disp_sq = Real(global);
  }
  const Real half_skin = Real(0.5 * scene_.skin);
  return max_disp_sq > half_skin * half_skin;
}

template <class Real, class ExecSpace>
void Simulation<Real, ExecSpace>::update_neighbors(bool rebuild_now) {
  if (rebuild_now) {
    rebuild(RebuildOptions::regular(scene_.skin));
  } else if (slabs_.left() >= 0 || slabs_.right() >= 0) {  // a neighbor, or itself (periodic)
    timed("halo", [&] { exchange_.refresh(slabs_, p_); });
  }
}

template <class Real, class ExecSpace>
void Simulation<Real, ExecSpace>::second_half_kick() {
  timed("integrate", [&] { integrate_second_half(Space(), Real(scene_.dt), p_); });
}

template <class Real, class ExecSpace>
void Simulation<Real, ExecSpace>::check_state() {
  const Space space;
  const FaultReport fault = find_fault(space, p_, Real(scene_.cyl_radius()), Real(scene_.length), !scene_.periodic);
  auto describe = [&](int i) {
    auto hx = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), Kokkos::subview(p_.x, i, Kokkos::ALL));
    auto hv = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), Kokkos::subview(p_.v, i, Kokkos::ALL));
    auto hg = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), Kokkos::subview(p_.gid, i));
    std::ostringstream o;
    o << "particle " << hg() << " at step " << step_ << " (t = " << time() << " s), position (" << hx(0) << ", "
      << hx(1) << ", " << hx(2) << ") m, velocity (" << hv(0) << ", " << hv(1) << ", " << hv(2) << ") m/s";
    return o.str();
  };
  std::string message;
  if (fault.kind == Fault::non_finite)
    message = ("non-finite state: " + describe(fault.index) +
                   ". Likely cause: time.dt too large for the contact stiffness, or an overlapping insertion.");
  else if (fault.kind == Fault::outside)
    message = ("particle left the tumbler: " + describe(fault.index) +
               ". Likely cause: time.dt too large (contacts pass through the wall), or a wall speed too high.");
  const auto m = measure_state(space, p_, list_, Real(scene_.length), !scene_.periodic);
  if (message.empty() && m.max_overlap_ratio > scene_.max_overlap_fraction) {
    std::ostringstream o;
    o << "overlap " << m.max_overlap_ratio << " of the smaller radius exceeds guards.max_overlap_fraction = "
      << scene_.max_overlap_fraction << ": " << describe(m.max_overlap_index)
      << ". Likely cause: particles too soft for their speed (raise material.characteristic_velocity or "
         "material.youngs_modulus) or time.dt too large.";
    message = o.str();
  }
  int bad = message.empty() ? 0 : 1, any_bad = bad;
  if (slabs_.distributed()) MPI_Allreduce(&bad, &any_bad, 1, MPI_INT, MPI_MAX, slabs_.comm);
  if (bad) throw RunFault(message);
  if (any_bad) throw RunFault("a fault on another rank stopped the run at step " + std::to_string(step_));
}

template <class Real, class ExecSpace>
StateMeasures<Real> Simulation<Real, ExecSpace>::measure() const {
  StateMeasures<Real> m = measure_state(Space(), p_, list_, Real(scene_.length), !scene_.periodic);
  if (slabs_.distributed()) {
    double sums[4] = {m.kinetic_energy, m.wall_torque, m.plate_torque[0], m.plate_torque[1]}, gsums[4];
    MPI_Allreduce(sums, gsums, 4, MPI_DOUBLE, MPI_SUM, slabs_.comm);
    m.kinetic_energy = gsums[0];
    m.wall_torque = gsums[1];
    m.plate_torque[0] = gsums[2];
    m.plate_torque[1] = gsums[3];
    double worst = m.max_overlap_ratio;
    MPI_Allreduce(&worst, &m.max_overlap_ratio, 1, MPI_DOUBLE, MPI_MAX, slabs_.comm);
    long contacts = m.n_contacts;
    MPI_Allreduce(&contacts, &m.n_contacts, 1, MPI_LONG, MPI_SUM, slabs_.comm);
  }
  return m;
}

template <class Real, class ExecSpace>
bool Simulation<Real, ExecSpace>::needs_rebalance() const {
  if (scene_.balance_every <= 0 || n_rebuilds_ % scene_.balance_every != 0) return false;
  long n = p_.n_local, largest = 0, total = 0;
  MPI_Allreduce(&n, &largest, 1, MPI_LONG, MPI_MAX, slabs_.comm);
  MPI_Allreduce(&n, &total, 1, MPI_LONG, MPI_SUM, slabs_.comm);
  return double(largest) > (1 + scene_.balance_tolerance) * double(total) / slabs_.size;
}

template <class Real, class ExecSpace>
long Simulation<Real, ExecSpace>::n_particles_total() const {
  long n = p_.n_local, total = n;
  if (slabs_.distributed()) MPI_Allreduce(&n, &total, 1, MPI_LONG, MPI_SUM, slabs_.comm);
  return total;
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
  s.history_width = p_.history_width;
  const int n = p_.n_local;
  Particles<Real, Space>::for_each_field(p_, !scene_.periodic, [&](const auto& view, const char* name, FieldRole role, int width) {
    if (!carried(role)) return;
    with_snapshot_field(s, name, [&](auto& values) {
      values = field_to_host<typename std::decay_t<decltype(values)>::value_type>(view, std::size_t(n), width);
    });
  });
  const PairHistories<Real, Space> h = pair_histories();
  if (!scene_.tangential || h.n_rows == 0) {  // none, or no list yet
    s.list_offsets.assign(std::size_t(n) + 1, 0);
    return s;
  }
  s.list_offsets = field_to_host<int>(h.offsets, std::size_t(n) + 1, 1);
  s.list_gid = field_to_host<std::int64_t>(h.nbr_gid, std::size_t(h.n_slots), 1);
  s.list_hist = field_to_host<double>(h.hist, std::size_t(h.n_slots), h.width());
  return s;
}

template <class Real, class ExecSpace>
HostParticles Simulation<Real, ExecSpace>::particles_by_gid() const {
  const StateSnapshot s = global_snapshot();
  const auto& in = s.particles;
  std::vector<int> order(in.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return in.gid[a] < in.gid[b]; });
  HostParticles out;
  for (int i : order) {
    for (int d = 0; d < 3; ++d) {
      out.x.push_back(in.x[3 * i + d]); out.v.push_back(in.v[3 * i + d]); out.w.push_back(in.w[3 * i + d]);
    }
    out.radius.push_back(in.radius[i]); out.mass.push_back(in.mass[i]);
    out.species.push_back(in.species[i]); out.gid.push_back(in.gid[i]);
  }
  return out;
}

template class Simulation<double>;
template class Simulation<float>;
#if TUMBLER_HAS_EXTRA_SERIAL
template class Simulation<double, Kokkos::Serial>;
#endif

}  // namespace tumbler
