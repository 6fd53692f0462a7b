// Checkpoint files (see checkpoint.hpp). FNV-1a over the raw bytes of every
// state array is the integrity check; the "complete" attribute is written last.
#include "checkpoint.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <type_traits>

#include "format_version.hpp"
#include "h5.hpp"
#include "output_error.hpp"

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
  StateSnapshot::for_each_field(s, [&](const auto& values, const char*, int, bool) { f.add(values); });
  f.add(s.list_offsets); f.add(s.list_gid); f.add(s.list_hist);
  f.add(std::vector<long>{s.step, s.n_rebuilds});
  f.add(std::vector<double>{s.wall_angle});
  return f.h;
}

// The scene text, its source and the seed: an edit to them (say rpm) would
// silently change the continued run's physics.
std::int64_t scene_checksum(const Checkpoint& c) {
  Fnv f;
  f.add(std::vector<char>(c.scene_toml.begin(), c.scene_toml.end()));
  f.add(std::vector<char>(c.scene_source.begin(), c.scene_source.end()));
  f.add(std::vector<std::uint64_t>{c.rng_seed});
  return std::int64_t(f.h);
}

// The data on the disk before the rename makes the file the newest
// checkpoint; a file system that cannot store it says so here (ENOSPC, EIO).
void fsync_path(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) throw OutputWriteError(path, std::string(std::strerror(errno)) + " (open for fsync)");
  if (::fsync(fd) != 0 && errno != EINVAL) {  // EINVAL: a directory on a file system without fsync for it
    const int err = errno;
    ::close(fd);
    throw OutputWriteError(path, std::string(std::strerror(err)) + " (fsync)");
  }
  ::close(fd);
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
    if (step_of(e.path()) >= 0 && e.is_regular_file()) out.push_back(e.path());
  std::sort(out.begin(), out.end(), [](const fs::path& a, const fs::path& b) { return step_of(a) > step_of(b); });
  return out;
}

void write_checkpoint_file(const std::string& tmp, const Checkpoint& c, MPI_Comm comm);

}  // namespace

std::string write_checkpoint(const std::string& dir, const Checkpoint& c, int keep, MPI_Comm comm) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  if (rank == 0) writing(dir, [&] { fs::create_directories(dir); });
  MPI_Barrier(comm);
  char name[64];
  std::snprintf(name, sizeof name, "checkpoint-%012ld.h5", c.state.step);
  const std::string final_path = (fs::path(dir) / name).string();
  const std::string tmp = final_path + ".tmp";
  // a write that fails (a full disk) leaves no temporary file behind and the
  // newest complete checkpoint in place
  int failed = 0;
  std::string why;
  try {
    write_checkpoint_file(tmp, c, comm);
  } catch (const OutputWriteError& e) {
    failed = 1;
    why = e.reason;
  }
  MPI_Allreduce(MPI_IN_PLACE, &failed, 1, MPI_INT, MPI_MAX, comm);
  if (failed) {
    std::error_code ec;
    if (rank == 0) fs::remove(tmp, ec);
    throw OutputWriteError(tmp, why.empty() ? std::string("the write failed on another rank") : why);
  }
  MPI_Barrier(comm);
  if (rank == 0) {
    try {
      writing(final_path, [&] {
        fsync_path(tmp);
        fs::rename(tmp, final_path);
        fsync_path(dir);
      });
    } catch (const OutputWriteError&) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw;
    }
    const auto all = checkpoints_newest_first(dir);
    for (std::size_t k = std::size_t(std::max(keep, 1)); k < all.size(); ++k) fs::remove(all[k]);
  }
  MPI_Barrier(comm);
  return final_path;
}

namespace {

void write_checkpoint_file(const std::string& tmp, const Checkpoint& c, MPI_Comm comm) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  writing(tmp, [&] {
    h5::Handle file = h5::create_file(tmp, comm);
    const hid_t f = file.id();
    const auto& s = c.state;
    const auto& p = s.particles;
    const std::size_t n = p.size();
    std::vector<int> counts(n);
    for (std::size_t i = 0; i < n; ++i) counts[i] = s.list_offsets[i + 1] - s.list_offsets[i];
    // every per-particle array (one the scene lacks as zeros, so that every
    // rank writes every dataset); the histories only with a history
    StateSnapshot::for_each_field(s, [&](const auto& values, const char* name, int width, bool) {
      using T = typename std::decay_t<decltype(values)>::value_type;
      if (width == 0) return;
      h5::write_distributed(f, name, values.empty() ? std::vector<T>(std::size_t(width) * n, T(0)) : values,
                            hsize_t(width), comm);
    });
    h5::write_distributed(f, "list_count", counts, 1, comm);
    h5::write_distributed(f, "list_gid", s.list_gid, 1, comm);
    if (s.history_width > 0) h5::write_distributed(f, "list_hist", s.list_hist, hsize_t(s.history_width), comm);
    // one integrity record per writer: its sizes and the checksum of its part
    h5::write_distributed(f, "part_particles", std::vector<std::int64_t>{std::int64_t(n)}, 1, comm);
    h5::write_distributed(f, "part_slots", std::vector<std::int64_t>{std::int64_t(s.list_gid.size())}, 1, comm);
    h5::write_distributed(f, "part_checksum", std::vector<std::int64_t>{std::int64_t(checksum(s))}, 1, comm);
    if (c.field_samples > 0) {  // the same on every rank: the condition is collective
      h5::write_distributed(f, "field_sums", rank == 0 ? c.field_sums : std::vector<double>(), 1, comm);
      Fnv fs;
      fs.add(c.field_sums);
      h5::set_attr(f, "field_samples", std::int64_t(c.field_samples));
      h5::set_attr(f, "field_checksum", std::int64_t(fs.h));
    }
    h5::set_attr(f, "scene_toml", c.scene_toml);
    h5::set_attr(f, "scene_source", c.scene_source);
    h5::set_attr(f, "rng_seed", std::int64_t(c.rng_seed));
    h5::set_attr(f, "scene_checksum", scene_checksum(c));
    h5::set_attr(f, "step", std::int64_t(s.step));
    h5::set_attr(f, "n_rebuilds", std::int64_t(s.n_rebuilds));
    h5::set_attr(f, "wall_angle", s.wall_angle);
    h5::set_attr(f, "end_walls", std::int64_t(s.hist_end_lo.empty() ? 0 : 1));
    h5::set_attr(f, "history_width", std::int64_t(s.history_width));
    set_format_version(f, kCheckpointFormat);
    h5::set_attr(f, "complete", std::int64_t(1));
    h5::flush_file(file, tmp);
    h5::close_file(file, tmp);  // its last metadata may reach the disk only here
  });
}

}  // namespace

Checkpoint read_checkpoint(const std::string& path) {
  Checkpoint c;
  try {
    h5::Handle file = h5::open_file(path, false);
    const hid_t f = file.id();
    if (H5Aexists(f, "complete") <= 0) throw CheckpointError(path + ": incomplete checkpoint (no 'complete' mark)");
    check_format_version(f, path, "checkpoint", kCheckpointFormat);  // version 1 is all there is so far
    auto& s = c.state;
    auto& p = s.particles;
    // files written before the width was stored hold 3 (the tangential history)
    s.history_width = H5Aexists(f, "history_width") > 0 ? int(h5::get_attr_int(f, "history_width")) : 3;
    const bool end_walls = h5::get_attr_int(f, "end_walls") != 0;
    StateSnapshot::for_each_field(s, [&](auto& values, const char* name, int, bool) {
      using T = typename std::decay_t<decltype(values)>::value_type;
      const std::string field = name;
      if (!h5::exists(f, field) || (!end_walls && field.rfind("hist_end_", 0) == 0)) return;
      if constexpr (std::is_same_v<T, int>) values = h5::read_ints(f, field);
      else if constexpr (std::is_same_v<T, std::int64_t>) values = h5::read_int64s(f, field);
      else values = h5::read_doubles(f, field);
    });
    const std::vector<int> counts = h5::read_ints(f, "list_count");
    s.list_gid = h5::read_int64s(f, "list_gid");
    if (h5::exists(f, "list_hist")) s.list_hist = h5::read_doubles(f, "list_hist");
    s.step = long(h5::get_attr_int(f, "step"));
    s.n_rebuilds = long(h5::get_attr_int(f, "n_rebuilds"));
    s.wall_angle = h5::get_attr_double(f, "wall_angle");
    c.scene_toml = h5::get_attr_string(f, "scene_toml");
    c.scene_source = h5::get_attr_string(f, "scene_source");
    c.rng_seed = std::uint64_t(h5::get_attr_int(f, "rng_seed"));
    // files whose scene has no checksum are read as they are
    if (H5Aexists(f, "scene_checksum") > 0 && h5::get_attr_int(f, "scene_checksum") != scene_checksum(c))
      throw CheckpointError(path + ": checksum mismatch in the stored scene (it was edited, or the file is corrupt)");
    const long named = step_of(fs::path(path));
    if (named >= 0 && named != s.step)
      throw CheckpointError(path + ": the file name says step " + std::to_string(named) + ", its content step " +
                            std::to_string(s.step) + " (renamed or corrupt)");
    if (H5Aexists(f, "field_samples") > 0) {
      c.field_samples = long(h5::get_attr_int(f, "field_samples"));
      c.field_sums = h5::read_doubles(f, "field_sums");
      Fnv fs;
      fs.add(c.field_sums);
      if (std::int64_t(fs.h) != h5::get_attr_int(f, "field_checksum"))
        throw CheckpointError(path + ": checksum mismatch in the field sums (the file is corrupt)");
    }
    const std::size_t n = p.radius.size();
    bool sizes_agree = counts.size() == n && s.list_hist.size() == std::size_t(s.history_width) * s.list_gid.size();
    StateSnapshot::for_each_field(s, [&](const auto& values, const char*, int width, bool) {
      sizes_agree = sizes_agree && (values.empty() || values.size() == std::size_t(width) * n);
    });
    if (!sizes_agree || p.x.size() != 3 * n) throw CheckpointError(path + ": inconsistent array sizes (the file is corrupt)");
    s.list_offsets.assign(1, 0);
    for (int k : counts) s.list_offsets.push_back(s.list_offsets.back() + k);
    if (std::size_t(s.list_offsets.back()) != s.list_gid.size())
      throw CheckpointError(path + ": contact history rows do not add up (the file is corrupt)");
    // verify every writer's part against its checksum
    const auto parts_n = h5::read_int64s(f, "part_particles"), parts_k = h5::read_int64s(f, "part_slots");
    const auto sums = h5::read_int64s(f, "part_checksum");
    std::size_t i0 = 0, k0 = 0;
    for (std::size_t part = 0; part < sums.size(); ++part) {
      const std::size_t ni = std::size_t(parts_n[part]), nk = std::size_t(parts_k[part]);
      if (i0 + ni > n || k0 + nk > s.list_gid.size()) throw CheckpointError(path + ": part sizes do not fit (corrupt)");
      StateSnapshot q;
      q.step = s.step; q.n_rebuilds = s.n_rebuilds; q.wall_angle = s.wall_angle;
      q.history_width = s.history_width;
      const auto sl = [](const auto& v, std::size_t a, std::size_t len, int w) {
        using V = std::decay_t<decltype(v)>;
        return v.empty() ? V() : V(v.begin() + w * a, v.begin() + w * (a + len));
      };
      // the part's arrays, matched to the whole's by their place in the one list
      std::size_t field = 0;
      std::vector<const void*> whole;
      StateSnapshot::for_each_field(s, [&](const auto& values, const char*, int, bool) { whole.push_back(&values); });
      StateSnapshot::for_each_field(q, [&](auto& values, const char*, int width, bool) {
        const auto& from = *static_cast<const std::decay_t<decltype(values)>*>(whole[field++]);
        values = sl(from, i0, ni, width);
      });
      q.list_offsets.assign(1, 0);
      for (std::size_t i = i0; i < i0 + ni; ++i) q.list_offsets.push_back(q.list_offsets.back() + counts[i]);
      q.list_gid.assign(s.list_gid.begin() + k0, s.list_gid.begin() + k0 + nk);
      q.list_hist = sl(s.list_hist, k0, nk, s.history_width);
      if (std::int64_t(checksum(q)) != sums[part])
        throw CheckpointError(path + ": checksum mismatch in part " + std::to_string(part) + " (the file is corrupt)");
      i0 += ni;
      k0 += nk;
    }
    if (i0 != n) throw CheckpointError(path + ": parts do not cover all particles (corrupt)");
  } catch (const h5::H5Error& e) {
    throw CheckpointError(path + ": not a readable checkpoint (" + e.what() + "); it may be truncated");
  } catch (const FormatVersionError&) {
    throw;
  } catch (const CheckpointError&) {
    throw;
  } catch (const std::exception& e) {  // e.g. a corrupt dataset shape asking for an impossible allocation
    throw CheckpointError(path + ": not a readable checkpoint (" + e.what() + "); the file is corrupt");
  }
  return c;
}

void check_checkpoint_path(const std::string& path) {
  std::error_code ec;
  (void)fs::status(path, ec);
  if (ec && ec != std::errc::no_such_file_or_directory) {
    const std::string shown = path.size() > 120 ? path.substr(0, 120) + "..." : path;
    throw CheckpointError(shown + ": cannot be read as a checkpoint file or run directory (" + ec.message() + ")");
  }
}

Checkpoint load_latest_checkpoint(const std::string& path, std::string& used, std::vector<std::string>& warnings,
                                  const std::function<void(const Checkpoint&, const std::string&)>& accept) {
  check_checkpoint_path(path);
  if (!fs::is_directory(path)) {
    if (!fs::exists(path)) throw CheckpointError(path + ": no such checkpoint file or run directory");
    // a FIFO would block the open, a device would be read for ever
    if (!fs::is_regular_file(path))
      throw CheckpointError(path + ": is not a regular file (a device, FIFO or socket); give a checkpoint file or a "
                                   "run directory");
    used = path;
    Checkpoint c = read_checkpoint(path);
    if (accept) accept(c, path);
    return c;
  }
  const auto all = checkpoints_newest_first(path);
  if (all.empty()) throw CheckpointError(path + ": no checkpoint-*.h5 files in this directory");
  for (const auto& p : all) {
    try {
      Checkpoint c = read_checkpoint(p.string());
      if (accept) accept(c, p.string());
      used = p.string();
      return c;
    } catch (const FormatVersionError&) {  // not damage: an older checkpoint beside it would be the wrong run's past
      throw;
    } catch (const CheckpointError& e) {
      warnings.push_back(std::string(e.what()) + "; trying the previous checkpoint");
    }
  }
  std::string why;
  for (const auto& w : warnings) why += "\n  " + w.substr(0, w.rfind("; trying the previous checkpoint"));
  throw CheckpointError(path + ": no usable checkpoint in this directory:" + why);
}

}  // namespace tumbler
