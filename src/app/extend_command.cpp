#include "extend_command.hpp"

#include <mpi.h>

#include <cstdio>
#include <filesystem>
#include <limits>

#include "../io/checkpoint.hpp"
#include "../io/run_dir_lock.hpp"
#include "../scene/scene.hpp"
#include "../state/extend.hpp"
#include "run_command.hpp"

namespace tumbler {
namespace fs = std::filesystem;

int extend_command(const ExtendOptions& opt) {
  int ranks = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  if (ranks != 1) throw SceneError("extend works on one process: run it without mpirun (the run it makes can use any number of ranks)");
  if (opt.copies < 2)
    throw SceneError("--copies " + std::to_string(opt.copies) + ": give at least 2 (the number of copies laid end to end)");
  check_output_path(opt.out_dir);
  if (out_dir_occupied(opt.out_dir, opt.force)) {
    report_occupied_out_dir(opt.out_dir, "or another --out");
    return 2;
  }
  std::string used;
  std::vector<std::string> warnings;
  Checkpoint c = load_latest_checkpoint(opt.from, used, warnings);
  for (const auto& w : warnings) std::fprintf(stderr, "tumbler: warning: %s\n", w.c_str());
  const Scene saved = load_scene_from_string(c.scene_toml, c.scene_source, {});
  if (!saved.periodic)
    throw SceneError(used + ": the bed has end walls (tumbler.ends = \"walls\"); extend lays copies end to end, "
                     "which needs a periodic tumbler");
  const double particles = double(c.state.particles.size()) * opt.copies;
  if (particles > double(std::numeric_limits<int>::max()))
    throw SceneError("--copies " + std::to_string(opt.copies) + ": " + std::to_string(particles) +
                     " particles are more than one run can index; use fewer copies");
  char length[64];
  std::snprintf(length, sizeof length, "tumbler.length=%.17g", saved.length * opt.copies);
  const Scene longer = load_scene_from_string(c.scene_toml, c.scene_source, {length});
  check_resources(longer, particles);

  Checkpoint out;
  out.scene_toml = longer.resolved_toml;
  out.scene_source = c.scene_source;
  out.rng_seed = c.rng_seed;
  out.state = extend_periodic(c.state, saved.length, opt.copies);
  // the time-averaged fields of the short bed do not fit the longer one's grid: they start again
  out.field_sums.clear();
  out.field_samples = 0;
  // own --out, then look again: another extend may have filled it meanwhile
  const RunDirLock lock(opt.out_dir, true, MPI_COMM_SELF);
  if (out_dir_occupied(opt.out_dir, opt.force)) {
    report_occupied_out_dir(opt.out_dir, "or another --out");
    return 2;
  }
  remove_tumbler_output(opt.out_dir);
  const std::string written = write_checkpoint(opt.out_dir, out, 2, MPI_COMM_SELF);
  std::printf("extended %s: %zu particles x %d copies = %zu particles, L = %.6g m -> %.6g m, t = %.6g s\n",
              used.c_str(), c.state.particles.size(), opt.copies, out.state.particles.size(), saved.length,
              longer.length, saved.time_at(c.state.step));
  if (c.field_samples > 0) std::printf("the [fields] averages start again (the longer bed has another grid)\n");
  std::printf("wrote %s; continue with: tumbler run --restart %s\n", written.c_str(), opt.out_dir.c_str());
  return 0;
}

}  // namespace tumbler
