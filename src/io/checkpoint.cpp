// Checkpoint files (see checkpoint.hpp). FNV-1a over the raw bytes of every
// state array is the integrity check; the "complete" attribute is written last.
#include "checkpoint.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "h5.hpp"

namespace tumbler {
namespace fs = std::filesystem;
namespace {

struct Fnv {
  std::uint64_t h = 1469598103934665603ull;
  template <class T>
  void add(const std::vector<T>& v) {
    const auto* b = reinterpret_cast<const unsigned char*>(v.data());
    for (std::size_t i = 0; i < v.size() * sizeof(T); ++i) { h ^= b[i]; h *= 1099511628211ull; }
  }
};

std::uint64_t checksum(const StateSnapshot& s) {
  Fnv f;
  const auto& p = s.particles;
  f.add(p.x); f.add(p.v); f.add(p.w); f.add(p.radius); f.add(p.mass); f.add(p.species); f.add(p.gid);
  f.add(s.f); f.add(s.t); f.add(s.x_build); f.add(s.hist_cyl); f.add(s.hist_end_lo); f.add(s.hist_end_hi);
  f.add(s.list_offsets); f.add(s.list_gid); f.add(s.list_hist);
  f.add(std::vector<long>{s.step, s.n_rebuilds});
  f.add(std::vector<double>{s.wall_angle});
  return f.h;
}

void fsync_path(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd >= 0) { ::fsync(fd); ::close(fd); }
}

long step_of(const fs::path& p) {
  const std::string n = p.filename().string();
  if (n.rfind("checkpoint-", 0) != 0 || p.extension() != ".h5") return -1;
  try { return std::stol(n.substr(11, n.size() - 14)); } catch (...) { return -1; }
}

std::vector<fs::path> checkpoints_newest_first(const std::string& dir) {
  std::vector<fs::path> out;
  if (!fs::is_directory(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir))
    if (step_of(e.path()) >= 0) out.push_back(e.path());
  std::sort(out.begin(), out.end(), [](const fs::path& a, const fs::path& b) { return step_of(a) > step_of(b); });
  return out;
}

}  // namespace

std::string write_checkpoint(const std::string& dir, const Checkpoint& c, int keep) {
  fs::create_directories(dir);
  char name[64];
  std::snprintf(name, sizeof name, "checkpoint-%012ld.h5", c.state.step);
  const std::string final_path = (fs::path(dir) / name).string();
  const std::string tmp = final_path + ".tmp";
  {
    h5::Handle file = h5::create_file(tmp);
    const hid_t f = file.id();
    const auto& s = c.state;
    const auto& p = s.particles;
    const hsize_t n = p.size();
    h5::write(f, "x", p.x, {n, 3}); h5::write(f, "v", p.v, {n, 3}); h5::write(f, "w", p.w, {n, 3});
    h5::write(f, "radius", p.radius, {n}); h5::write(f, "mass", p.mass, {n});
    h5::write(f, "species", p.species, {n}); h5::write(f, "gid", p.gid, {n});
    h5::write(f, "f", s.f, {n, 3}); h5::write(f, "t", s.t, {n, 3}); h5::write(f, "x_build", s.x_build, {n, 3});
    h5::write(f, "hist_cyl", s.hist_cyl, {hsize_t(s.hist_cyl.size() / 3), 3});
    h5::write(f, "hist_end_lo", s.hist_end_lo, {hsize_t(s.hist_end_lo.size() / 3), 3});
    h5::write(f, "hist_end_hi", s.hist_end_hi, {hsize_t(s.hist_end_hi.size() / 3), 3});
    h5::write(f, "list_offsets", s.list_offsets, {hsize_t(s.list_offsets.size())});
    h5::write(f, "list_gid", s.list_gid, {hsize_t(s.list_gid.size())});
    h5::write(f, "list_hist", s.list_hist, {hsize_t(s.list_hist.size() / 3), 3});
    h5::set_attr(f, "scene_toml", c.scene_toml);
    h5::set_attr(f, "scene_source", c.scene_source);
    h5::set_attr(f, "rng_seed", std::int64_t(c.rng_seed));
    h5::set_attr(f, "step", std::int64_t(s.step));
    h5::set_attr(f, "n_rebuilds", std::int64_t(s.n_rebuilds));
    h5::set_attr(f, "wall_angle", s.wall_angle);
    h5::set_attr(f, "checksum", std::int64_t(checksum(s)));
    h5::set_attr(f, "complete", std::int64_t(1));
    H5Fflush(f, H5F_SCOPE_GLOBAL);
  }
  fsync_path(tmp);
  fs::rename(tmp, final_path);
  fsync_path(dir);
  const auto all = checkpoints_newest_first(dir);
  for (std::size_t k = std::size_t(std::max(keep, 1)); k < all.size(); ++k) fs::remove(all[k]);
  return final_path;
}

Checkpoint read_checkpoint(const std::string& path) {
  Checkpoint c;
  try {
    h5::Handle file = h5::open_file(path, false);
    const hid_t f = file.id();
    if (H5Aexists(f, "complete") <= 0) throw CheckpointError(path + ": incomplete checkpoint (no 'complete' mark)");
    auto& s = c.state;
    auto& p = s.particles;
    p.x = h5::read_doubles(f, "x"); p.v = h5::read_doubles(f, "v"); p.w = h5::read_doubles(f, "w");
    p.radius = h5::read_doubles(f, "radius"); p.mass = h5::read_doubles(f, "mass");
    p.species = h5::read_ints(f, "species"); p.gid = h5::read_int64s(f, "gid");
    s.f = h5::read_doubles(f, "f"); s.t = h5::read_doubles(f, "t"); s.x_build = h5::read_doubles(f, "x_build");
    s.hist_cyl = h5::read_doubles(f, "hist_cyl");
    s.hist_end_lo = h5::read_doubles(f, "hist_end_lo"); s.hist_end_hi = h5::read_doubles(f, "hist_end_hi");
    s.list_offsets = h5::read_ints(f, "list_offsets");
    s.list_gid = h5::read_int64s(f, "list_gid");
    s.list_hist = h5::read_doubles(f, "list_hist");
    s.step = long(h5::get_attr_int(f, "step"));
    s.n_rebuilds = long(h5::get_attr_int(f, "n_rebuilds"));
    s.wall_angle = h5::get_attr_double(f, "wall_angle");
    c.scene_toml = h5::get_attr_string(f, "scene_toml");
    c.scene_source = h5::get_attr_string(f, "scene_source");
    c.rng_seed = std::uint64_t(h5::get_attr_int(f, "rng_seed"));
    const auto want = std::uint64_t(h5::get_attr_int(f, "checksum"));
    if (checksum(s) != want) throw CheckpointError(path + ": checksum mismatch (the file is corrupt)");
    const std::size_t n = p.radius.size();
    if (p.x.size() != 3 * n || s.list_offsets.size() != n + 1)
      throw CheckpointError(path + ": inconsistent array sizes (the file is corrupt)");
  } catch (const h5::H5Error& e) {
    throw CheckpointError(path + ": not a readable checkpoint (" + e.what() + "); it may be truncated");
  }
  return c;
}

Checkpoint load_latest_checkpoint(const std::string& path, std::string& used, std::vector<std::string>& warnings) {
  if (!fs::is_directory(path)) {
    if (!fs::exists(path)) throw CheckpointError(path + ": no such checkpoint file or run directory");
    used = path;
    return read_checkpoint(path);
  }
  const auto all = checkpoints_newest_first(path);
  if (all.empty()) throw CheckpointError(path + ": no checkpoint-*.h5 files in this directory");
  for (const auto& p : all) {
    try {
      Checkpoint c = read_checkpoint(p.string());
      used = p.string();
      return c;
    } catch (const CheckpointError& e) {
      warnings.push_back(std::string(e.what()) + "; trying the previous checkpoint");
    }
  }
  throw CheckpointError(path + ": every checkpoint in this directory is unreadable");
}

}  // namespace tumbler
