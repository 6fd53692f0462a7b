// Scene validation: every class of bad input gives a SceneError that names
// the file and the key; overrides go through the same checks.
#include <Kokkos_Macros.hpp>
#include <catch2/catch.hpp>

#include <cstdlib>

#include <fstream>

#include "helpers.hpp"

using namespace tumbler;
using namespace tumbler::test;

namespace {
std::string error_of(const std::vector<std::string>& overrides, const std::string& text = base_scene_toml()) {
  try {
    load_scene_from_string(text, "bad.toml", overrides);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("the base scene and every shipped scene load", "[scene]") {
  CHECK_NOTHROW(make_scene());
  CHECK(species_index(make_scene(), "small") == kSmall);  // alphabetical order
  CHECK(species_index(make_scene(), "large") == kLarge);
  // the tree's own path, or TUMBLER_SOURCE_DIR where the binary runs elsewhere (perf/gpu_check.sh)
  const char* moved = std::getenv("TUMBLER_SOURCE_DIR");
  const std::string root = moved ? moved : TUMBLER_SOURCE_DIR;
  for (const char* f : {"demo.toml", "ci.toml", "bench_20k.toml", "bench_50k.toml", "paper_1m.toml",
                        "paper_short.toml", "short_scaled.toml", "fig4_d10.toml", "fig4_d15.toml", "fig4_d20.toml", "fig4_d25.toml", "fig4_d30.toml",
                        "fig4_d40.toml", "endwalls_mono.toml", "endwalls_d25.toml"}) {
    INFO(f);
    CHECK_NOTHROW(load_scene(root + "/inputs/" + f));
  }
}

TEST_CASE("unknown keys are rejected with a suggestion", "[scene][errors]") {
  const std::string m = error_of({"tumbler.diamter=0.1"});
  CHECK_THAT(m, Catch::Contains("bad.toml"));
  CHECK_THAT(m, Catch::Contains("tumbler.diamter"));
  CHECK_THAT(m, Catch::Contains("did you mean 'diameter'"));
  CHECK_THAT(error_of({"tumblr.rpm=3"}), Catch::Contains("did you mean 'tumbler'"));
  CHECK_THAT(error_of({"species.small.densty=1000"}), Catch::Contains("did you mean 'density'"));
}

TEST_CASE("wrong types are rejected", "[scene][errors]") {
  CHECK_THAT(error_of({"tumbler.diameter=\"wide\""}), Catch::Contains("tumbler.diameter") && Catch::Contains("number"));
  CHECK_THAT(error_of({"tumbler.ends=open"}), Catch::Contains("tumbler.ends") && Catch::Contains("'periodic'"));
  CHECK_THAT(error_of({"neighbor.reorder=3"}), Catch::Contains("neighbor.reorder") && Catch::Contains("true or false"));
  CHECK_THAT(error_of({"seed=1.5"}), Catch::Contains("seed") && Catch::Contains("integer"));
}

TEST_CASE("missing required keys are named", "[scene][errors]") {
  std::string text = base_scene_toml();
  const auto pos = text.find("youngs_modulus = 1.0e7\n");
  text.erase(pos, std::string("youngs_modulus = 1.0e7\n").size());
  CHECK_THAT(error_of({}, text), Catch::Contains("material.youngs_modulus") && Catch::Contains("missing"));
  std::string no_time = base_scene_toml();
  no_time.replace(no_time.find("duration = 1.0"), 14, "");
  CHECK_THAT(error_of({}, no_time), Catch::Contains("time.duration") && Catch::Contains("turns"));
}

TEST_CASE("non-physical values are rejected with the allowed range", "[scene][errors]") {
  CHECK_THAT(error_of({"species.small.diameter=-0.002"}),
             Catch::Contains("species.small.diameter") && Catch::Contains("allowed range"));
  CHECK_THAT(error_of({"material.restitution=0.0"}), Catch::Contains("material.restitution") && Catch::Contains("(0, 1]"));
  CHECK_THAT(error_of({"material.restitution=1.2"}), Catch::Contains("material.restitution"));
  CHECK_THAT(error_of({"tumbler.fill=0.9"}), Catch::Contains("tumbler.fill") && Catch::Contains("0.35"));
  CHECK_THAT(error_of({"species.small.volume_fraction=0.7"}), Catch::Contains("sum to"));
  CHECK_THAT(error_of({"tumbler.length=0.01"}), Catch::Contains("tumbler.length") && Catch::Contains("interaction ranges"));
}

TEST_CASE("syntax errors give file, line and column", "[scene][errors]") {
  const std::string m = error_of({}, "[tumbler\ndiameter = 1");
  CHECK_THAT(m, Catch::Contains("bad.toml:1:"));
  CHECK_THAT(m, Catch::Contains("syntax"));
}

TEST_CASE("overrides change values and go through validation", "[scene]") {
  const Scene s = make_scene({"species.large.diameter=0.004", "tumbler.rpm=15"});
  CHECK(s.species[kLarge].diameter == 0.004);
  CHECK_THAT(error_of({"species.large.diameter=0.004", "time.turns=2", "tumbler.rpm=15"}), Catch::Contains("time.duration"));
  const Scene t = load_scene_from_string(std::string(base_scene_toml()).replace(base_scene_toml().find("duration = 1.0"), 14, "turns = 2.0"),
                                         "t.toml", {"tumbler.rpm=15"});
  CHECK(t.duration == Approx(8.0));
  CHECK_THAT(error_of({"no_equals_sign"}), Catch::Contains("key.path=value"));
  CHECK_THAT(error_of({"time.dt=abc"}), Catch::Contains("time.dt") && Catch::Contains("number"));
}

TEST_CASE("a run's span: time.start, and runs of no step or of more steps than can be counted", "[scene][errors]") {
  const Scene s = make_scene({"time.start=2.5", "fields.start=3"});
  CHECK(s.time_start == 2.5);
  CHECK(s.time_end() == Approx(2.5 + s.duration));
  CHECK(s.fields_end == Approx(s.time_end()));  // the window closes with the run, in absolute time
  const std::string turns = std::string(base_scene_toml()).replace(base_scene_toml().find("duration = 1.0"), 14, "turns = 2.0");
  const Scene t = load_scene_from_string(turns, "t.toml", {"tumbler.rpm=15", "time.start=1"});
  CHECK(t.duration == Approx(7.0));             // turns count from rotation_start: the run ends at 8 s
  CHECK_THAT(error_of({"time.duration=1e300"}), Catch::Contains("time.duration") && Catch::Contains("steps"));
  CHECK_THAT(error_of({"time.duration=1e-9"}), Catch::Contains("time.duration") && Catch::Contains("shorter than one time step"));
  std::string e;
  try {
    load_scene_from_string(turns, "t.toml", {"tumbler.rpm=1e-300"});
  } catch (const SceneError& x) {
    e = x.what();
  }
  CHECK_THAT(e, Catch::Contains("time.turns") && Catch::Contains("steps"));
  try {
    load_scene_from_string(turns, "t.toml", {"tumbler.rpm=15", "time.start=9"});
    e = "";
  } catch (const SceneError& x) {
    e = x.what();
  }
  CHECK_THAT(e, Catch::Contains("time.turns") && Catch::Contains("not after its start"));
}

TEST_CASE("a missing scene file is reported by name", "[scene][errors]") {
  CHECK_THROWS_WITH(load_scene("/nonexistent/scene.toml"), Catch::Contains("/nonexistent/scene.toml"));
}

TEST_CASE("the fields window is checked", "[scene][errors]") {
  CHECK_THAT(error_of({"fields.start=0.8", "fields.end=0.5"}), Catch::Contains("fields.end"));
  CHECK_THAT(error_of({"fields.start=0.8", "fields.end=0.5"}), Catch::Contains("must be after fields.start"));
  CHECK_THAT(error_of({"fields.dz=0.001"}), Catch::Contains("needs a start time"));
  CHECK_THAT(error_of({"fields.start=0.1", "fields.dz=0"}), Catch::Contains("fields.dz"));
  const Scene s = make_scene({"fields.start=0.25"});
  CHECK(s.fields);
  CHECK(s.fields_end == s.duration);
  CHECK_FALSE(make_scene().fields);
  // a run shorter than the window's start: allowed, no samples
  const Scene short_run = make_scene({"fields.start=3.0"});
  CHECK(short_run.fields_end == short_run.fields_start);
}

TEST_CASE("the contact evaluation strategy: once, both, or auto (left to the simulation)", "[scene][errors]") {
  CHECK_THAT(error_of({"neighbor.evaluate_pairs=twice"}), Catch::Contains("neighbor.evaluate_pairs"));
  CHECK(make_scene({"neighbor.evaluate_pairs=once"}).pair_evaluation == PairEvaluation::once);
  CHECK(make_scene({"neighbor.evaluate_pairs=both"}).pair_evaluation == PairEvaluation::both);
  CHECK(make_scene().pair_evaluation == PairEvaluation::automatic);  // resolved by the simulation's space
}

TEST_CASE("neighbor.row_sort still loads as auto or fused, and its removed choice is refused", "[scene][errors]") {
  CHECK_THAT(error_of({"neighbor.row_sort=bubble"}), Catch::Contains("neighbor.row_sort"));
  CHECK_NOTHROW(make_scene({"neighbor.row_sort=fused"}));
  CHECK_NOTHROW(make_scene({"neighbor.row_sort=auto"}));
  CHECK_THAT(error_of({"neighbor.row_sort=kokkos-kernels"}), Catch::Contains("was removed"));
}

TEST_CASE("the resolved scene reads back as the same scene, with every default filled in", "[scene]") {
  const char* moved = std::getenv("TUMBLER_SOURCE_DIR");
  const std::string root = moved ? moved : TUMBLER_SOURCE_DIR;
  std::vector<Scene> scenes;
  for (const char* f : {"demo.toml", "ci.toml", "drum_hertz_cdt.toml", "fig4_d25.toml", "paper_1m.toml"})
    scenes.push_back(load_scene(root + "/inputs/" + f));
  scenes.push_back(make_scene({"material.law=hertz", "material.rolling=epsd2", "material.rolling_friction=0.1",
                               "tumbler.ends=walls", "neighbor.evaluate_pairs=both",
                               "species.large.spread=0.0", "fields.start=0.1"}));
  for (const Scene& s : scenes) {
    INFO(s.source);
    const std::string resolved = resolved_scene_toml(s);
    const Scene back = load_scene_from_string(resolved, "resolved.toml");
    CHECK(resolved_scene_toml(back) == resolved);  // a fixed point: nothing lost or changed on the way
    // values a run uses that the file may leave out
    CHECK(back.skin == s.skin);
    CHECK(back.duration == s.duration);
    CHECK(back.wall_friction == s.wall_friction);
    CHECK(back.gravity == s.gravity);
    CHECK(back.species.size() == s.species.size());
    for (std::size_t k = 0; k < s.species.size(); ++k) {
      CHECK(back.species[k].name == s.species[k].name);  // the same index for every species
      CHECK(back.species[k].spread == s.species[k].spread);
    }
    for (const char* key : {"skin", "wall_youngs_modulus", "wall_restitution", "characteristic_velocity", "fill_packing",
                            "spread", "duration", "series_every", "max_overlap_fraction", "balance_every"}) {
      INFO(key);
      CHECK_THAT(resolved, Catch::Contains(std::string("\n") + key + " = "));
    }
  }
  // keys that do not apply are left out, so the resolved scene stays valid
  const std::string hertz = resolved_scene_toml(scenes.back());
  CHECK_THAT(hertz, !Catch::Contains("kt_ratio"));
  CHECK_THAT(hertz, Catch::Contains("rolling_friction = "));
  CHECK_THAT(resolved_scene_toml(scenes[1]), !Catch::Contains("rolling_friction"));
}

TEST_CASE("end plates: rotating by default with walls, their friction and restitution default to the cylinder's",
          "[scene][errors][plates]") {
  const Scene walled = make_scene({"tumbler.ends=walls", "material.wall_friction=0.4", "material.wall_restitution=0.6"});
  CHECK(walled.plates_turn);
  CHECK(walled.plate_friction == 0.4);
  CHECK(walled.plate_restitution == 0.6);
  const Scene fixed = make_scene({"tumbler.ends=walls", "tumbler.end_plates=static", "material.plate_friction=0.0",
                                  "material.plate_restitution=0.5"});
  CHECK_FALSE(fixed.plates_turn);
  CHECK(fixed.plate_friction == 0.0);
  CHECK(fixed.plate_restitution == 0.5);
  CHECK(fixed.wall_friction == fixed.friction);  // the cylinder keeps its own
  // the table: the plates' entries are the cylinder's but for mu and the damping from e
  const ContactTable<double> t = make_contact_table<double>(fixed);
  CHECK(t.plate[0].mu == 0.0);
  CHECK(t.plate[0].y_eff == t.wall[0].y_eff);
  CHECK(t.plate[0].v_char_sq == t.wall[0].v_char_sq);
  CHECK(t.plate[0].damp_factor != t.wall[0].damp_factor);
  const ContactTable<double> same = make_contact_table<double>(walled);
  for_each_coeff<double, double>([&](auto field, auto) { CHECK(same.plate[1].*field == same.wall[1].*field); });
  // check's table has a line per species against the plates
  const DerivedConstants c = derive_constants(fixed);
  int plate_lines = 0;
  for (const auto& timing : c.timings) plate_lines += timing.label.find("-plate") != std::string::npos;
  CHECK(plate_lines == 2);
  CHECK_THAT(describe_constants(fixed, c), Catch::Contains("end plates static"));
  CHECK_THAT(describe_constants(walled, derive_constants(walled)), Catch::Contains("end plates rotating"));
  CHECK(derive_constants(make_scene()).timings.size() == 5);  // periodic: no plate lines (2 pairs + 1, 2 walls)

  CHECK_THAT(error_of({"tumbler.ends=walls", "tumbler.end_plates=turning"}),
             Catch::Contains("tumbler.end_plates") && Catch::Contains("'rotating'") && Catch::Contains("'static'"));
  CHECK_THAT(error_of({"tumbler.ends=walls", "tumbler.end_plates=1"}),
             Catch::Contains("tumbler.end_plates") && Catch::Contains("string"));
  CHECK_THAT(error_of({"tumbler.end_plates=static"}),
             Catch::Contains("bad.toml") && Catch::Contains("tumbler.end_plates") && Catch::Contains("ends = \"walls\""));
  for (const char* key : {"material.plate_friction=0.3", "material.plate_restitution=0.5"})
    CHECK_THAT(error_of({key}), Catch::Contains(std::string(key).substr(0, std::string(key).find('='))) &&
                                    Catch::Contains("ends = \"walls\""));
  CHECK_THAT(error_of({"tumbler.ends=walls", "material.plate_friction=-0.1"}),
             Catch::Contains("material.plate_friction") && Catch::Contains("allowed range"));
  CHECK_THAT(error_of({"tumbler.ends=walls", "material.plate_restitution=0.0"}),
             Catch::Contains("material.plate_restitution") && Catch::Contains("allowed range"));
  CHECK_THAT(error_of({"tumbler.ends=walls", "material.plate_friction=\"rough\""}),
             Catch::Contains("material.plate_friction") && Catch::Contains("number"));

  // a resolved walled scene names the plates' motion, so one that does not predates the key
  CHECK_THAT(walled.resolved_toml, Catch::Contains("end_plates = 'rotating'") || Catch::Contains("end_plates = \"rotating\""));
  CHECK_FALSE(predates_end_plates(walled.resolved_toml));
  CHECK_FALSE(predates_end_plates(fixed.resolved_toml));
  std::string old_walled = base_scene_toml();
  old_walled.replace(old_walled.find("ends = \"periodic\""), 17, "ends = \"walls\"");
  CHECK(predates_end_plates(old_walled));
  CHECK_FALSE(predates_end_plates(base_scene_toml()));
  CHECK_FALSE(predates_end_plates(make_scene().resolved_toml));  // periodic: no plates, nothing added
  CHECK_THAT(make_scene().resolved_toml, !Catch::Contains("end_plates"));
}
