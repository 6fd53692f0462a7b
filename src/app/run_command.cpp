// The run driver. Owns the output cadence: series rows every
// output.series_every, snapshots every output.snapshot_every, checkpoints
// every output.checkpoint_every simulated seconds or checkpoint_wall_seconds
// of wall time, on SIGINT/SIGTERM/SIGUSR1 and at the end; state checks at every
// series row and every 200 steps.
#include "run_command.hpp"

#include <Kokkos_Core.hpp>
#include <Kokkos_Timer.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <unistd.h>

#include <filesystem>
#include <functional>
#include <iostream>
#include <sstream>

#include "../diag/diagnostics.hpp"
#include "../diag/layer_fields.hpp"
#include "../io/checkpoint.hpp"
#include "../io/format_version.hpp"
#include "../io/h5.hpp"
#include "../io/output_error.hpp"
#include "../io/run_dir_lock.hpp"
#include "../io/run_output.hpp"
#include "../scene/contact_params.hpp"
#include "../comm/slabs.hpp"
#include "../sim/contact_model.hpp"
#include "../sim/memory_estimate.hpp"
#include "../sim/simulation.hpp"
#include "progress.hpp"

#include <mpi.h>

namespace tumbler {
namespace fs = std::filesystem;
namespace {

std::atomic<int> g_signal{0};
// The run loop looks for a signal (and, with several ranks, agrees on it)
// every kPoll steps; it checks the state every 4 kPoll steps between series
// rows.
constexpr long kPoll = 50;

int world_rank() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}
bool is_root() { return world_rank() == 0; }
extern "C" void on_signal(int sig) { g_signal = sig; }

long steps_for(double interval, double dt) { return interval > 0 ? std::max(1L, std::lround(interval / dt)) : 0; }

std::string human_bytes(double b) {
  char buf[32];
  if (b > 1e9) std::snprintf(buf, sizeof buf, "%.3g GB", b / 1e9);
  else std::snprintf(buf, sizeof buf, "%.3g MB", b / 1e6);
  return buf;
}

void print_header(const Scene& s, const DerivedConstants& c, double n) {
  std::printf("scene %s: D = %.4g m, L = %.4g m (%s), %.4g rpm, %zu species, dt = %.3g s, %.4g s simulated",
              s.source.c_str(), s.diameter, s.length, s.periodic ? "periodic" : "end walls", s.rpm, s.species.size(),
              s.dt, s.duration);
  if (s.time_start > 0) std::printf(" (t = %.6g to %.6g s)", s.time_start, s.time_end());
  std::printf("\n");
  const MemoryEstimate m = estimate_memory(s, n);
  std::printf("particles: about %.0f (solid volume %.4g m^3); device memory about %s (%s after a restart)\n", n,
              target_solid_volume(s), human_bytes(m.total()).c_str(), human_bytes(m.after_restart()).c_str());
  std::printf("  (particles %s, neighbor lists %s, pair strategy %s, search %s; %.1f neighbors per particle "
              "when packed)\n", human_bytes(m.particles).c_str(), human_bytes(m.neighbor_lists).c_str(),
              human_bytes(m.pair_strategy).c_str(), human_bytes(m.search).c_str(), m.neighbors_per_particle);
  std::printf("%s", describe_constants(s, c).c_str());
}

// This machine's memory (bytes), or 0 when it cannot be read.
double physical_memory() {
  const long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && size > 0 ? double(pages) * double(size) : 0.0;
}

}  // namespace

// A scene the run cannot hold: no particle to simulate, or more memory than
// this machine has. Checked by `check` and before `run` allocates anything.
void check_resources(const Scene& s, double n) {
  if (n < 1) {
    std::ostringstream o;
    o << s.source << ": key 'tumbler.fill': the bed would hold " << n << " particles (fill " << s.fill
      << " of this tumbler): raise tumbler.fill, or make the tumbler larger or the particles smaller";
    throw SceneError(o.str());
  }
  const double particles = estimate_memory(s, n).after_restart(), fields = LayerFields::memory_bytes(s);
  const double have = physical_memory();
  if (have > 0 && particles + fields > have) {
    std::ostringstream o;
    o << s.source << ": needs about " << human_bytes(particles + fields) << " of memory, more than this machine's "
      << human_bytes(have) << ": ";
    if (fields > particles)
      o << "the [fields] grids take " << human_bytes(fields) << "; coarsen fields.dx, fields.dy, fields.dz, "
        << "fields.dr or fields.dtheta";
    else
      o << "about " << n << " particles take " << human_bytes(particles) << "; make tumbler.diameter or "
        << "tumbler.length smaller, lower tumbler.fill, or run on several nodes (mpirun)";
    throw SceneError(o.str());
  }
}

// An --out path that the file system refuses to look at (too long, under a
// regular file) is bad input: say so before anything else touches it.
void check_output_path(const std::string& dir) {
  std::error_code ec;
  const auto st = fs::status(dir, ec);
  if (ec && ec != std::errc::no_such_file_or_directory) {
    const std::string shown = dir.size() > 120 ? dir.substr(0, 120) + "..." : dir;
    throw SceneError("--out " + shown + ": cannot be used as the output directory (" + ec.message() +
                     "); choose another --out");
  }
  if (!ec && fs::exists(st) && !fs::is_directory(st))
    throw SceneError("--out " + dir + ": exists and is not a directory; choose another --out");
}

bool same_directory(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  if (fs::exists(a) && fs::exists(b)) return fs::equivalent(a, b, ec);
  return fs::weakly_canonical(a, ec) == fs::weakly_canonical(b, ec);
}

// The files a run writes into its directory: what --force may remove.
bool is_tumbler_output(const fs::path& p) {
  static const char* figures[] = {"series", "spacetime", "iseg", "topview", "crosssection", "depth_profile",
                                  "layer_maps", "displacement", "field_profile", "bed_section"};
  const std::string n = p.filename().string();
  if (n == "tumbler.h5" || n == "tumbler.xdmf" || n == "fault") return true;
  if (n.rfind("checkpoint-", 0) == 0 && (p.extension() == ".h5" || p.extension() == ".tmp")) return true;
  for (const char* f : figures)
    if (n == std::string(f) + ".png") return true;
  return false;
}

// (the lock file is the one that owns the directory now, not an earlier run's)
bool out_dir_occupied(const std::string& dir, bool force) {
  if (force || !fs::is_directory(dir)) return !force && fs::exists(dir);
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename() != kLockFileName) return true;
  return false;
}

void report_occupied_out_dir(const std::string& dir, const std::string& instead) {
  std::fprintf(stderr, "tumbler: --out %s: exists and is not empty; use --force to replace tumbler's files there "
                       "(other files are left alone), %s\n", dir.c_str(), instead.c_str());
}

// --force: remove what an earlier run wrote there, nothing else, and never the
// directory itself (--out . must not wipe the working directory).
void remove_tumbler_output(const std::string& dir) {
  if (!fs::is_directory(dir)) {
    if (fs::exists(dir)) throw SceneError("--out " + dir + ": exists and is not a directory");
    return;
  }
  for (const auto& e : fs::directory_iterator(dir))
    if (is_tumbler_output(e.path())) fs::remove_all(e.path());
}

namespace {

// What a run whose write failed tells the user: where it stood, the last
// valid checkpoint, and the command that continues from it.
std::string write_failure_context(const std::string& out_dir, long step, double time, const std::string& last_checkpoint) {
  std::ostringstream o;
  o << "the run stopped at step " << step << " (t = " << time << " s); ";
  if (last_checkpoint.empty()) {
    o << "no checkpoint was written yet: free space on the disk, then start the run again with --force";
  } else {
    o << "its last valid checkpoint is " << last_checkpoint << ": free space on the disk, then continue with: tumbler run --restart ";
    if (same_directory(fs::path(last_checkpoint).parent_path(), out_dir)) o << out_dir;
    else o << last_checkpoint << " --out " << out_dir << " --force";
  }
  return o.str();
}

template <class Real>
int run_loop_body(const Scene& scene, const RunOptions& opt, const std::string& out_dir, Simulation<Real>& sim,
                  const Checkpoint* restart, std::string& last_checkpoint);

// The run loop; a failed write leaves it with the run's position and its last
// valid checkpoint added to the error.
template <class Real>
int run_loop(const Scene& scene, const RunOptions& opt, const std::string& out_dir, Simulation<Real>& sim,
             const Checkpoint* restart, const std::string& restart_file) {
  std::string last_checkpoint = restart_file;
  try {
    return run_loop_body(scene, opt, out_dir, sim, restart, last_checkpoint);
  } catch (OutputWriteError& e) {
    e.context = write_failure_context(out_dir, sim.step_count(), sim.time(), last_checkpoint);
    throw;
  }
}

template <class Real>
int run_loop_body(const Scene& scene, const RunOptions& opt, const std::string& out_dir, Simulation<Real>& sim,
                  const Checkpoint* restart, std::string& last_checkpoint) {
  const bool appending = restart != nullptr;
  const bool root = is_root();
  const bool distributed = sim.slabs().distributed();
  const long n_total = sim.n_particles_total();
  const MPI_Comm comm = distributed ? sim.slabs().comm : MPI_COMM_SELF;
  RunOutput out(out_dir, !appending, scene, n_total, comm);  // one file, parallel HDF5 across ranks
  // a run killed (or stopped by a failed write) after its last checkpoint
  // wrote rows and snapshots past it: they are written again from the
  // restored step, so drop them
  if (appending) {
    const RunOutput::Rewound dropped = out.rewind_to(sim.step_count());
    if (root && (dropped.series_rows > 0 || dropped.snapshots > 0))
      std::printf("dropped %ld series rows and %ld snapshots of %s written after step %ld (the checkpoint): they "
                  "are written again\n", dropped.series_rows, dropped.snapshots, out.h5_path().c_str(), sim.step_count());
  }
  sim.set_profiling(opt.profile);
  const double dt = scene.dt;
  const long total_steps = std::lround(scene.duration / dt);
  const long series_every = steps_for(scene.series_every, dt);
  const long snapshot_every = steps_for(scene.snapshot_every, dt);
  const long checkpoint_every = steps_for(scene.checkpoint_every, dt);
  Diagnostics diag(scene);
  LayerFields fields(scene);
  if (root && fields.enabled() && scene.fields_start > scene.time_end())
    std::printf("fields: the [fields] window starts at %.4g s, after the run's end (%.4g s): no fields\n",
                scene.fields_start, scene.time_end());
  if (restart && fields.enabled())  // the saved sums are global: one rank carries them on
    fields.restore(is_root() ? restart->field_sums : std::vector<double>(), restart->field_samples);
  auto global_field_sums = [&]() {
    std::vector<double> sums = fields.local_sums();
    if (distributed) MPI_Allreduce(MPI_IN_PLACE, sums.data(), int(sums.size()), MPI_DOUBLE, MPI_SUM, comm);
    return sums;
  };
  long fields_written = 0;  // samples in the last /fields written by this process
  auto write_fields = [&]() {  // collective (every rank has the same sample count)
    if (!fields.enabled() || fields.n_samples() == fields_written) return;
    out.write_fields(fields.result(global_field_sums(), fields.n_samples()));
    out.flush();
    fields_written = fields.n_samples();
  };

  auto checkpoint = [&](const char* why) {  // collective: every rank writes its part
    Checkpoint c{scene.resolved_toml, scene.source, scene.seed, sim.snapshot(), {}, 0};
    if (fields.enabled() && fields.n_samples() > 0) {
      c.field_sums = global_field_sums();
      c.field_samples = fields.n_samples();
    }
    const std::string path = write_checkpoint(out_dir, c, 2, comm);
    last_checkpoint = path;
    if (root) std::printf("checkpoint (%s): %s\n", why, path.c_str());
  };
  auto snapshot = [&](long step) {  // collective: every rank writes its particles
    out.write_snapshot(sim.snapshot().particles, sim.time(), step, sim.wall_angle());
  };

  Kokkos::Timer wall;
  double stepping_seconds = 0;  // time inside sim.step() only (what benchmarks compare)
  Progress progress;
  double last_checkpoint_wall = 0;
  long steps_done = 0;
  long last_series_step = sim.step_count();
  double last_series_wall = 0;
  std::string headline = "";
  auto write_series = [&]() {
    sim.check_state();
    const auto m = sim.measure();
    const double now = wall.seconds();
    const double rate = (sim.step_count() - last_series_step) * double(n_total) /
                        std::max(1e-9, now - last_series_wall);
    last_series_step = sim.step_count();
    last_series_wall = now;
    std::map<std::string, std::vector<double>> row = {
        {"time", {sim.time()}},
        {"step", {double(sim.step_count())}},
        {"kinetic_energy", {m.kinetic_energy}},
        {"max_overlap", {m.max_overlap_ratio}},
        {"contacts", {double(m.n_contacts)}},
        {"wall_torque", {m.wall_torque}},
        {"wall_angle", {sim.wall_angle()}},
        {"particle_steps_per_second", {rate}},
    };
    std::map<std::string, std::string> units = {
        {"time", "s"}, {"step", "1"}, {"kinetic_energy", "J"}, {"max_overlap", "overlap / smaller radius"},
        {"contacts", "1"}, {"wall_torque", "N m"}, {"wall_angle", "rad"}, {"particle_steps_per_second", "1/s"}};
    if (!scene.periodic) {  // the end plates' torques beside the cylinder's
      row["plate_torque_lo"] = {m.plate_torque[0]};
      row["plate_torque_hi"] = {m.plate_torque[1]};
      units["plate_torque_lo"] = units["plate_torque_hi"] = "N m";
    }
    const SurfaceFrame surface = diag.append(sim.particles(), sim.slabs(), row, units);
    out.append_series(row, units);
    out.flush();
    headline = diag.headline(row);
    if (fields.in_window(sim.time())) {
      fields.sample(sim.particles(), surface);
      if (!fields.in_window(sim.time() + scene.series_every)) {  // the window's last sample
        write_fields();
        if (root) std::printf("fields: %ld samples averaged over t = %.4g to %.4g s written to %s/fields\n",
                              fields.n_samples(), scene.fields_start, scene.fields_end, out.h5_path().c_str());
      }
    }
  };

  if (!appending) {
    write_series();
    if (snapshot_every) snapshot(sim.step_count());
  }
  try {
    while (sim.step_count() < total_steps && (opt.max_steps < 0 || steps_done < opt.max_steps)) {
      // the steps up to the next one at which this loop has something to do
      // (output, a check, polling for signals every kPoll steps), in one call
      // so that run_steps fuses their kicks
      long stop = total_steps;
      for (long every : {series_every, snapshot_every, checkpoint_every, kPoll})
        if (every > 0) stop = std::min(stop, (sim.step_count() / every + 1) * every);
      if (opt.max_steps >= 0) stop = std::min(stop, sim.step_count() + opt.max_steps - steps_done);
      const long chunk = stop - sim.step_count();
      const double t0 = wall.seconds();
      sim.run_steps(chunk);
      stepping_seconds += wall.seconds() - t0;
      steps_done += chunk;
      const long s = sim.step_count();
      if (series_every && s % series_every == 0) write_series();
      else if (s % (4 * kPoll) == 0) sim.check_state();
      if (snapshot_every && s % snapshot_every == 0) snapshot(s);
      const double now = wall.seconds();
      // signals and wall-clock checkpoints: ranks agree at the same steps
      int flags[2] = {int(g_signal), scene.checkpoint_wall_seconds > 0 && now - last_checkpoint_wall > scene.checkpoint_wall_seconds};
      if (distributed) {
        if (s % kPoll == 0) MPI_Allreduce(MPI_IN_PLACE, flags, 2, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
        else flags[0] = flags[1] = 0;
      }
      if ((checkpoint_every && s % checkpoint_every == 0) || flags[1]) {
        checkpoint("interval");
        last_checkpoint_wall = now;
      }
      if (flags[0]) {
        const int sig = flags[0];
        if (root) progress.finish();
        checkpoint(sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "SIGUSR1");
        if (root)
          std::printf("stopped by signal at step %ld; continue with: tumbler run --restart %s\n", s, out_dir.c_str());
        return 128 + sig;
      }
      if (root && progress.due(now)) {
        const double sps = progress.recent_rate(now, steps_done);
        const double rate = sps * double(n_total);
        const double eta = (total_steps - s) / std::max(1e-9, sps);
        char line[256];
        const double turns = sim.wall_angle() / (2 * M_PI);
        std::snprintf(line, sizeof line,
                      "t = %.4f / %.4g s  turns %.2f  %.0f steps/s  %.3g particle-steps/s  ETA %.0f s  %s", sim.time(),
                      scene.time_end(), turns, sps, rate, eta, headline.c_str());
        progress.update(now, line);
      }
    }
    if (series_every && sim.step_count() % series_every != 0) write_series();
  } catch (const RunFault& e) {  // every rank throws at the same step (check_state agrees)
    if (root) progress.finish();
    Checkpoint c{scene.resolved_toml, scene.source, scene.seed, sim.snapshot(), {}, 0};
    std::fprintf(stderr, "tumbler: run stopped: %s\n", e.what());
    const std::string path = write_checkpoint((fs::path(out_dir) / "fault").string(), c, 2, comm);
    if (root) std::fprintf(stderr, "state at the fault written to %s\n", path.c_str());
    return 3;
  }
  if (root) progress.finish();
  write_fields();  // what the window holds so far, unless that is written already
  checkpoint("end");
  if (snapshot_every && sim.step_count() % snapshot_every != 0) snapshot(sim.step_count());
  const double secs = wall.seconds();
  if (!root) return 0;
  std::printf("done: %ld steps of %ld particles in %.1f s: %.4g particle-steps/s (%ld neighbor rebuilds)\n", steps_done,
              n_total, secs, steps_done * double(n_total) / std::max(secs, 1e-9), sim.n_rebuilds());
  std::printf("stepping: %.4f s, %.4g particle-steps/s, %.1f neighbors per particle\n", stepping_seconds,
              steps_done * double(n_total) / std::max(stepping_seconds, 1e-9),
              double(sim.n_neighbor_slots()) / std::max(1, sim.n_particles()));
  if (opt.profile) {
    std::printf("stage times (s, fenced; pairs evaluated %s):\n", sim.pairs_once() ? "once" : "from both sides");
    for (const auto& [stage, t] : sim.stage_times())
      std::printf("  %-24s %9.3f  %5.1f %%\n", stage.c_str(), t, 100 * t / std::max(stepping_seconds, 1e-9));
  }
  std::printf("output: %s\n", out.h5_path().c_str());
  return 0;
}

template <class Real>
int run_with(const Scene& scene, const RunOptions& opt, const std::string& out_dir, const Checkpoint* restart,
             const std::string& restart_file, const StateSnapshot* from) {
  // From here on a signal is only recorded: the step loop acts on it at its
  // first poll (a checkpoint, then exit 128 + signal), so one that arrives
  // while the bed is inserted or the first list is built loses nothing either.
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  // mpirun forwards SIGUSR1 to every rank and leaves them running; a SIGTERM
  // to mpirun is followed by SIGKILL after odls_base_sigkill_timeout (1 s)
  std::signal(SIGUSR1, on_signal);
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  Slabs slabs = Slabs::single(scene.length, scene.periodic);
  try {
    if (size > 1) slabs = Slabs::uniform(MPI_COMM_WORLD, scene.length, scene.periodic, scene.interaction_range(2 * scene.skin));
  } catch (const SceneError& e) {
    throw SceneError(scene.source + ": " + e.what());
  }
  if (size > 1 && is_root()) std::printf("MPI: %d ranks, slabs of %.4g m along the axis\n", size, scene.length / size);
  if (restart) {
    Simulation<Real> sim(scene, restart->state, slabs);
    if (is_root()) std::printf("restarted at step %ld (t = %.6g s)\n", sim.step_count(), sim.time());
    return run_loop(scene, opt, out_dir, sim, restart, restart_file);
  }
  if (from) {  // a new run whose first state is a saved one (step 0 at time.start)
    Simulation<Real> sim(scene, *from, slabs);
    const long n = sim.n_particles_total();  // collective: every rank, not only the one that prints
    if (is_root()) std::printf("started from a saved state of %ld particles at t = %.6g s\n", n, sim.time());
    return run_loop(scene, opt, out_dir, sim, nullptr, std::string());
  }
  Kokkos::Timer t;
  const HostParticles initial = insert_particles(scene);  // every rank draws the same particles
  if (is_root()) std::printf("inserted %zu particles in %.2f s\n", initial.size(), t.seconds());
  Simulation<Real> sim(scene, initial, slabs);
  return run_loop(scene, opt, out_dir, sim, nullptr, std::string());
}

}  // namespace

int check_command(const std::string& scene_path, const std::vector<std::string>& overrides) {
  const Scene scene = load_scene(scene_path, overrides);
  const DerivedConstants c = derive_constants(scene);
  print_header(scene, c, expected_particle_count(scene));
  check_resources(scene, expected_particle_count(scene));
  check_time_step(scene, c);
  std::printf("scene OK\n");
  return 0;
}

int print_resolved_scene(const std::vector<std::string>& scene_paths, const std::vector<std::string>& overrides) {
  if (scene_paths.size() != 1)
    throw SceneError("check --resolved prints one scene: give one scene file, not " +
                     std::to_string(scene_paths.size()));
  std::fputs(resolved_scene_toml(load_scene(scene_paths[0], overrides)).c_str(), stdout);
  return 0;
}

int check_command(const std::vector<std::string>& scene_paths, const std::vector<std::string>& overrides) {
  if (scene_paths.size() == 1) return check_command(scene_paths[0], overrides);
  int refused = 0;
  for (const auto& path : scene_paths) {
    std::printf("== %s\n", path.c_str());
    try {
      check_command(path, overrides);
      std::printf("check: %s: OK\n", path.c_str());
    } catch (const SceneError& e) {  // bad input: say why and go on; anything else is a fault and ends the run
      std::string why = e.what();
      std::replace(why.begin(), why.end(), '\n', ' ');
      std::printf("check: %s: refused: %s\n", path.c_str(), why.c_str());
      ++refused;
    }
    std::fflush(stdout);
  }
  std::printf("%zu scenes checked, %d refused\n", scene_paths.size(), refused);
  return refused ? 2 : 0;
}

namespace {

// The scene keys a saved state fixes: its particles were made for this
// tumbler and these species, so another value would make a different bed.
void require_same_bed(const Scene& scene, const Scene& saved, const std::string& state_file,
                      const std::string& fix = "--from keeps the bed as saved: drop the change, or start a new run") {
  auto differs = [&](const std::string& key, double mine, double theirs) {
    if (mine == theirs) return;
    std::ostringstream o;
    o << scene.source << ": " << key << " = " << mine << " differs from the saved state's " << theirs << " ("
      << state_file << "); " << fix;
    throw SceneError(o.str());
  };
  differs("tumbler.diameter", scene.diameter, saved.diameter);
  differs("tumbler.length", scene.length, saved.length);
  if (scene.periodic != saved.periodic)
    throw SceneError(scene.source + ": tumbler.ends differs from the saved state's (" + state_file + "); " + fix);
  if (scene.species.size() != saved.species.size())
    throw SceneError(scene.source + ": the scene has " + std::to_string(scene.species.size()) +
                     " species, the saved state " + std::to_string(saved.species.size()) + " (" + state_file + ")");
  for (std::size_t k = 0; k < scene.species.size(); ++k) {
    const auto &a = scene.species[k], &b = saved.species[k];
    if (a.name != b.name)
      throw SceneError(scene.source + ": species '" + a.name + "' is '" + b.name + "' in the saved state (" +
                       state_file + ")");
    differs("species." + a.name + ".diameter", a.diameter, b.diameter);
    differs("species." + a.name + ".spread", a.spread, b.spread);
    differs("species." + a.name + ".density", a.density, b.density);
  }
}

// `run SCENE --from CHECKPOINT|DIR`: the saved particles, velocities and
// contact histories under SCENE's physics and time step, from the saved time on.
StateSnapshot state_to_start_from(const RunOptions& opt, Scene& scene) {
  for (const auto& ov : opt.overrides)
    if (ov.rfind("time.start", 0) == 0)
      throw SceneError("--set " + ov + ": with --from, time.start is the saved state's time");
  std::string used;
  std::vector<std::string> warnings;
  Checkpoint c = load_latest_checkpoint(opt.from, used, warnings);
  if (is_root()) {
    for (const auto& w : warnings) std::fprintf(stderr, "tumbler: warning: %s\n", w.c_str());
    std::printf("starting from the state in %s\n", used.c_str());
  }
  const Scene saved = load_scene_from_string(c.scene_toml, c.scene_source, {});
  char t0[64];
  std::snprintf(t0, sizeof t0, "time.start=%.17g", saved.time_at(c.state.step));
  std::vector<std::string> overrides = opt.overrides;
  overrides.push_back(t0);
  scene = load_scene(opt.scene_path, overrides);
  require_same_bed(scene, saved, used);
  c.state.step = 0;
  return c.state;
}

}  // namespace

int run_command(const RunOptions& opt) {
  Scene scene;
  Checkpoint restart;
  StateSnapshot from_state;
  bool restarting = !opt.restart.empty();
  std::string out_dir = opt.out_dir;
  std::string restart_file;  // the checkpoint continued from
  RunDirLock lock;  // held until the run ends
  bool continued_in_place = false;
  if (restarting) {
    if (!opt.scene_path.empty())
      throw SceneError("run " + opt.scene_path + " --restart " + opt.restart +
                       ": a restart continues the run's own scene (stored in its checkpoints) and does not read " +
                       opt.scene_path + "; drop it (change keys with --set), or start a new run of it from that " +
                       "state with --from " + opt.restart);
    std::string used;
    std::vector<std::string> warnings;
    // A checkpoint must belong to the run it continues: the run directory's
    // tumbler.h5 names the bed (scene and particle count) its checkpoints hold.
    check_checkpoint_path(opt.restart);
    if (!opt.out_dir.empty()) check_output_path(opt.out_dir);
    fs::path run_dir = fs::is_directory(opt.restart) ? fs::path(opt.restart) : fs::path(opt.restart).parent_path();
    if (run_dir.empty()) run_dir = ".";
    continued_in_place = opt.out_dir.empty() || same_directory(opt.out_dir, run_dir);
    // continued in place: own the directory before reading it (a live run is
    // still writing its files)
    if (continued_in_place && fs::is_directory(run_dir)) lock = RunDirLock(run_dir.string(), false);
    const fs::path run_h5 = run_dir / "tumbler.h5";
    std::function<void(const Checkpoint&, const std::string&)> same_run;
    if (fs::exists(run_h5)) {
      std::string run_scene;
      long run_particles = -1;
      try {
        h5::Handle f = h5::open_file(run_h5.string(), false);
        check_format_version(f.id(), run_h5.string(), "output file", kRunOutputFormat);
        run_scene = h5::get_attr_string(f.id(), "scene_toml");
        run_particles = long(h5::get_attr_int(f.id(), "n_particles"));
      } catch (const h5::H5Error& e) {
        throw CheckpointError(run_h5.string() + ": cannot read the run's output file (" + e.what() + ")");
      }
      same_run = [run_scene, run_particles, run_h5](const Checkpoint& c, const std::string& file) {
        const Scene mine = load_scene_from_string(run_scene, run_h5.string(), {});
        const Scene theirs = load_scene_from_string(c.scene_toml, c.scene_source, {});
        try {
          require_same_bed(theirs, mine, run_h5.string(), "another run's checkpoint: remove it from this directory, "
                                                          "or start a new run from it with --from");
        } catch (const SceneError& e) {
          throw CheckpointError(file + ": not a checkpoint of the run in " + run_h5.parent_path().string() + " (" +
                                e.what() + ")");
        }
        if (long(c.state.particles.size()) != run_particles)
          throw CheckpointError(file + ": holds " + std::to_string(c.state.particles.size()) + " particles, the run in " +
                                run_h5.parent_path().string() + " " + std::to_string(run_particles) +
                                ": not this run's checkpoint (start a new run from it with --from)");
      };
    }
    restart = load_latest_checkpoint(opt.restart, used, warnings, same_run);
    restart_file = used;
    if (is_root()) {
      for (const auto& w : warnings) std::fprintf(stderr, "tumbler: warning: %s\n", w.c_str());
      std::printf("restart from %s\n", used.c_str());
    }
    // a walled run saved before tumbler.end_plates existed continues with its static plates
    std::vector<std::string> overrides = opt.overrides;
    if (predates_end_plates(restart.scene_toml)) {
      overrides.insert(overrides.begin(), "tumbler.end_plates=static");
      if (is_root()) std::printf("restart: the checkpoint predates tumbler.end_plates; its plates stay static\n");
    }
    scene = load_scene_from_string(restart.scene_toml, restart.scene_source, overrides);
    // Time is counted in steps (t = step x dt): another dt would silently rescale the
    // simulated time, the rotation schedule and every output interval.
    const Scene saved = load_scene_from_string(restart.scene_toml, restart.scene_source, {});
    if (scene.dt != saved.dt) {
      std::ostringstream msg;
      msg << restart.scene_source << ": time.dt: a restart keeps the checkpoint's time step (" << saved.dt
          << " s; asked for " << scene.dt << " s), since simulated time is counted in steps; drop the override, "
          << "or start a new run";
      throw SceneError(msg.str());
    }
    if (out_dir.empty()) out_dir = run_dir.string();
    check_output_path(out_dir);
  } else {
    if (!opt.from.empty()) {
      if (opt.scene_path.empty()) throw SceneError("--from " + opt.from + ": give the scene to run from that state");
      from_state = state_to_start_from(opt, scene);
    } else {
      scene = load_scene(opt.scene_path, opt.overrides);
    }
    if (out_dir.empty()) out_dir = scene.out_dir;
    if (out_dir.empty()) out_dir = (fs::path("runs") / fs::path(opt.scene_path).stem()).string();
    check_output_path(out_dir);
  }
  const DerivedConstants c = derive_constants(scene);
  const double n_expected = restarting ? double(restart.state.particles.size())
                                       : !opt.from.empty() ? double(from_state.particles.size()) : expected_particle_count(scene);
  if (is_root()) print_header(scene, c, n_expected);
  const StateSnapshot* saved_state = restarting ? &restart.state : !opt.from.empty() ? &from_state : nullptr;
  if (saved_state && is_root() && saved_state->history_width != history_width(scene))
    std::printf("note: the saved contact histories hold %d values per contact, this scene's law %d: each keeps its "
                "first %d (the tangential history), the rest start at zero\n",
                saved_state->history_width, history_width(scene), std::min(saved_state->history_width, history_width(scene)));
  check_resources(scene, n_expected);
  check_time_step(scene, c);
  {  // an output path that cannot be made (under a regular file, too long) is bad input, said before any work
    std::string why;
    if (is_root()) {
      std::error_code ec;
      fs::create_directories(out_dir, ec);
      if (ec) why = ec.message();
      else if (::access(out_dir.c_str(), W_OK) != 0) why = "not writable";
    }
    int bad = !why.empty();
    MPI_Bcast(&bad, 1, MPI_INT, 0, MPI_COMM_WORLD);
    if (bad) {
      const std::string shown = out_dir.size() > 120 ? out_dir.substr(0, 120) + "..." : out_dir;
      throw SceneError("--out " + shown + ": cannot create or write this directory (" +
                       (why.empty() ? std::string("see rank 0") : why) + "); choose another --out");
    }
  }
  // One owner per run directory, taken before anything in it is replaced
  // (the lock file alone does not make it occupied)
  if (!lock.held()) lock = RunDirLock(out_dir, true);
  if (!restarting || !continued_in_place) {
    int refuse = out_dir_occupied(out_dir, opt.force);
    MPI_Bcast(&refuse, 1, MPI_INT, 0, MPI_COMM_WORLD);  // the printing rank's view decides for all
    if (refuse) {
      if (is_root())
        report_occupied_out_dir(out_dir, restarting ? "or another --out"
                                                    : "--out DIR for another, or --restart " + out_dir + " to continue it");
      return 2;
    }
    if (is_root()) remove_tumbler_output(out_dir);
    MPI_Barrier(MPI_COMM_WORLD);
  }
  if (is_root()) std::printf("output directory: %s\n", out_dir.c_str());
  const Checkpoint* rp = restarting ? &restart : nullptr;
  const StateSnapshot* fp = opt.from.empty() ? nullptr : &from_state;
  if (scene.precision == "float") return run_with<float>(scene, opt, out_dir, rp, restart_file, fp);
  return run_with<double>(scene, opt, out_dir, rp, restart_file, fp);
}

}  // namespace tumbler
