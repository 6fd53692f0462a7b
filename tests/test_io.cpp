// HDF5 snapshot round trip, checkpoint round trip and integrity checks.
#include <catch2/catch.hpp>

#include <filesystem>
#include <functional>
#include <fstream>
#include <unistd.h>

#include "helpers.hpp"
#include "io/checkpoint.hpp"
#include "io/format_version.hpp"
#include "io/h5.hpp"
#include "io/run_output.hpp"

using namespace tumbler;
using namespace tumbler::test;
namespace fs = std::filesystem;

namespace {
fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("tumbler-test-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}
}  // namespace

TEST_CASE("a snapshot round-trips through the HDF5 file", "[io]") {
  const Scene s = make_scene({"tumbler.diameter=0.05", "tumbler.length=0.03", "tumbler.fill=0.3"});
  const HostParticles p = insert_particles(s);
  const fs::path dir = fresh_dir("snap");
  {
    RunOutput out(dir.string(), true, s, long(p.size()));
    out.append_series({{"time", {0.0}}, {"f_large", {0.1, 0.2, 0.3}}}, {{"time", "s"}});
    out.append_series({{"time", {0.5}}, {"f_large", {0.4, 0.5, 0.6}}}, {{"time", "s"}});
    out.write_snapshot(p, 1.25, 250000, 0.5);
  }
  h5::Handle f = h5::open_file((dir / "tumbler.h5").string(), false);
  h5::Handle g = h5::open_group(f.id(), "snapshots/000000250000");
  CHECK(h5::read_doubles(g.id(), "position") == p.x);
  CHECK(h5::read_doubles(g.id(), "radius") == p.radius);
  CHECK(h5::read_ints(g.id(), "species") == p.species);
  CHECK(h5::read_int64s(g.id(), "id") == p.gid);
  CHECK(h5::get_attr_double(g.id(), "time") == 1.25);
  h5::Handle series = h5::open_group(f.id(), "series");
  CHECK(h5::read_doubles(series.id(), "time") == std::vector<double>{0.0, 0.5});
  CHECK(h5::read_doubles(series.id(), "f_large") == std::vector<double>{0.1, 0.2, 0.3, 0.4, 0.5, 0.6});
  CHECK_THAT(h5::get_attr_string(f.id(), "scene_toml"), Catch::Contains("diameter"));
  std::ifstream x(dir / "tumbler.xdmf");
  std::string xdmf((std::istreambuf_iterator<char>(x)), std::istreambuf_iterator<char>());
  CHECK_THAT(xdmf, Catch::Contains("tumbler.h5:/snapshots/000000250000/position"));
  CHECK_THAT(xdmf, Catch::Contains("<Time Value=\"1.25\"/>"));
  fs::remove_all(dir);
}

TEST_CASE("a checkpoint round-trips and a corrupt one is refused, the previous used", "[io][checkpoint]") {
  const Scene s = make_scene({"tumbler.ends=walls", "tumbler.diameter=0.03", "tumbler.length=0.02", "gravity.g=9.81",
                              "species.large.diameter=0.003", "tumbler.fill=0.4"});
  Simulation<double> sim(s, insert_particles(s));
  const fs::path dir = fresh_dir("ckpt");
  sim.run_steps(500);
  const std::string first = write_checkpoint(dir.string(), {s.resolved_toml, s.source, s.seed, sim.snapshot(), {}, 0});
  sim.run_steps(500);
  const std::string second = write_checkpoint(dir.string(), {s.resolved_toml, s.source, s.seed, sim.snapshot(), {}, 0});
  const Checkpoint back = read_checkpoint(second);
  const StateSnapshot now = sim.snapshot();
  CHECK(back.state.particles.x == now.particles.x);
  CHECK(back.state.list_hist == now.list_hist);
  CHECK(back.state.step == 1000);
  CHECK(back.scene_toml == s.resolved_toml);

  // flip bytes in the middle of the newest file: checksum or HDF5 catches it
  {
    std::fstream f(second, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(0, std::ios::end);
    const auto size = f.tellp();
    f.seekp(size / 2);
    const std::string junk(64, '\x5a');
    f.write(junk.data(), junk.size());
  }
  CHECK_THROWS_AS(read_checkpoint(second), CheckpointError);
  std::string used;
  std::vector<std::string> warnings;
  const Checkpoint prev = load_latest_checkpoint(dir.string(), used, warnings);
  CHECK(used == first);
  REQUIRE(warnings.size() == 1);
  CHECK_THAT(warnings[0], Catch::Contains(second));
  // a truncated file
  fs::resize_file(first, fs::file_size(first) / 3);
  CHECK_THROWS_WITH(read_checkpoint(first), Catch::Contains(first));
  // keeping the newest two
  for (int k = 0; k < 3; ++k) {
    sim.run_steps(10);
    write_checkpoint(dir.string(), {s.resolved_toml, s.source, s.seed, sim.snapshot(), {}, 0});
  }
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.path().extension() == ".h5" ? 1 : 0;
  CHECK(n == 2);
  fs::remove_all(dir);
}

TEST_CASE("restart from a snapshot continues bitwise (in process)", "[io][restart]") {
  const Scene s = make_scene({"tumbler.diameter=0.03", "tumbler.length=0.024", "gravity.g=9.81", "tumbler.rpm=30",
                              "species.large.diameter=0.003", "tumbler.fill=0.4"});
  const HostParticles initial = insert_particles(s);
  Simulation<double> straight(s, initial);
  straight.run_steps(6000);
  Simulation<double> first(s, initial);
  first.run_steps(3000);
  const Checkpoint c = read_checkpoint(write_checkpoint(fresh_dir("restart").string(),
                                                        {s.resolved_toml, s.source, s.seed, first.snapshot(), {}, 0}));
  Simulation<double> second(s, c.state);
  second.run_steps(3000);
  const auto a = straight.particles_by_gid(), b = second.particles_by_gid();
  CHECK(a.x == b.x);
  CHECK(a.v == b.v);
  CHECK(a.w == b.w);
  CHECK(straight.wall_angle() == second.wall_angle());
}

// Particles::for_each_field is the one declaration of a particle's fields;
// the host copy of a state (StateSnapshot::for_each_field) must name its
// carried ones, in the same order, with the same widths.
TEST_CASE("a state's host arrays are the carried particle fields, in order", "[io]") {
  for (const int width : {0, 3, 6}) {
    std::vector<std::pair<std::string, int>> device, host;
    Particles<double, Kokkos::DefaultHostExecutionSpace> p;
    p.history_width = width;
    Particles<double, Kokkos::DefaultHostExecutionSpace>::for_each_field(
        p, true, [&](const auto&, const char* name, FieldRole role, int w) {
          if (carried(role)) device.push_back({name, w});
        });
    StateSnapshot s;
    s.history_width = width;
    StateSnapshot::for_each_field(s, [&](const auto&, const char* name, int w, bool) {
      if (w > 0) host.push_back({name, w});
    });
    INFO("history width " << width);
    CHECK(device == host);
  }
}

// A saved state under a law that keeps another number of history values:
// each contact keeps its first ones (the tangential history), the rest zero.
TEST_CASE("a saved state takes another history width: the first values kept, the rest zero", "[io]") {
  StateSnapshot s;
  s.particles.radius = {1, 1};
  s.history_width = 3;
  s.hist_cyl = {1, 2, 3, 4, 5, 6};
  s.list_offsets = {0, 1, 1};
  s.list_gid = {7};
  s.list_hist = {-1, -2, -3};
  const StateSnapshot wide = with_history_width(s, 6);
  CHECK(wide.history_width == 6);
  CHECK(wide.hist_cyl == std::vector<double>{1, 2, 3, 0, 0, 0, 4, 5, 6, 0, 0, 0});
  CHECK(wide.list_hist == std::vector<double>{-1, -2, -3, 0, 0, 0});
  CHECK(wide.list_gid == s.list_gid);
  const StateSnapshot back = with_history_width(wide, 3);
  CHECK(back.hist_cyl == s.hist_cyl);
  CHECK(back.list_hist == s.list_hist);
  const StateSnapshot none = with_history_width(s, 0);
  CHECK(none.hist_cyl.empty());
  CHECK(none.list_gid.empty());
  CHECK(none.list_offsets == std::vector<int>{0, 0, 0});
}

// Checkpoints carry their layout's version: the one kept in tests/data (format
// version 1) must read in every later tumbler, or be refused by name.
TEST_CASE("the kept checkpoint of format version 1 reads, and a newer version is refused naming both", "[io][checkpoint][format]") {
  const std::string kept = std::string(TUMBLER_SOURCE_DIR) + "/tests/data/format_v1/checkpoint-000000010000.h5";
  const Checkpoint c = read_checkpoint(kept);
  CHECK(c.state.step == 10000);
  CHECK(c.state.list_gid.size() == 10);
  CHECK(c.state.particles.size() == 300);
  CHECK(c.state.history_width == 3);
  const Scene s = load_scene_from_string(c.scene_toml, c.scene_source, {});
  CHECK(s.fill == 0.1);
  {
    h5::Handle f = h5::open_file(kept, false);
    CHECK(h5::get_attr_int(f.id(), "format_version") == 1);
    CHECK(h5::get_attr_string(f.id(), "tumbler_version") == "0.1.0");
  }
  const fs::path dir = fresh_dir("format");
  auto copy_with = [&](const std::string& name, const std::function<void(hid_t)>& edit) {
    const fs::path p = dir / name / "checkpoint-000000010000.h5";
    fs::create_directories(p.parent_path());
    fs::copy_file(kept, p);
    h5::Handle f = h5::open_file(p.string(), true);
    edit(f.id());
    return p.string();
  };
  // written before the version was stored: version 1
  const std::string unversioned = copy_with("none", [](hid_t f) {
    H5Adelete(f, "format_version");
    H5Adelete(f, "tumbler_version");
  });
  CHECK(read_checkpoint(unversioned).state.particles.x == c.state.particles.x);
  // a newer layout: refused, not skipped for an older checkpoint beside it
  const std::string newer = copy_with("newer", [](hid_t f) {
    h5::set_attr(f, "format_version", std::int64_t(kCheckpointFormat + 1));
    h5::set_attr(f, "tumbler_version", std::string("9.9.9"));
  });
  CHECK_THROWS_AS(read_checkpoint(newer), FormatVersionError);
  CHECK_THROWS_WITH(read_checkpoint(newer), Catch::Contains("checkpoint format version 2, written by tumbler 9.9.9") &&
                                                Catch::Contains("reads checkpoint format versions up to 1"));
  fs::copy_file(unversioned, dir / "newer" / "checkpoint-000000000100.h5");
  std::string used;
  std::vector<std::string> warnings;
  CHECK_THROWS_AS(load_latest_checkpoint((dir / "newer").string(), used, warnings), FormatVersionError);
  fs::remove_all(dir);
}
