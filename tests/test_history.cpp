// Contact history through the pipeline: it survives forced rebuilds and
// reordering (bitwise the same trajectory) under both pair strategies, with
// the end plates' histories (turning plates or static) staying with their
// particles, and
// where a pair has two stored copies they agree: under "both" the two rows
// compute their copies from the two sides; under "once" an owned pair has
// one stored entry, and the pairs across the periodic seam keep a copy in
// each partner's row (one with the other's ghost), computed apart.
#include <catch2/catch.hpp>

#include <algorithm>
#include <map>
#include <vector>

#include "helpers.hpp"

using namespace tumbler;
using namespace tumbler::test;

namespace {
// Every particle's histories against the two end plates, by gid; and how many are not zero.
std::map<GlobalId, std::vector<double>> plate_histories(const StateSnapshot& s, int* touching = nullptr) {
  std::map<GlobalId, std::vector<double>> out;
  const std::size_t w = std::size_t(s.history_width);
  int n = 0;
  for (std::size_t i = 0; i < s.particles.size(); ++i) {
    std::vector<double> h(s.hist_end_lo.begin() + i * w, s.hist_end_lo.begin() + (i + 1) * w);
    h.insert(h.end(), s.hist_end_hi.begin() + i * w, s.hist_end_hi.begin() + (i + 1) * w);
    n += std::any_of(h.begin(), h.end(), [](double v) { return v != 0; });
    out[s.particles.gid[i]] = h;
  }
  if (touching) *touching = n;
  return out;
}
}  // namespace

TEMPLATE_LIST_TEST_CASE("contact history survives a forced rebuild and a reordering", "[pipeline][history]",
                        EnabledBackends) {
  struct Variant {
    PairEvaluation how;
    const char* plates;
  };
  for (const Variant v : {Variant{PairEvaluation::both, "rotating"}, Variant{PairEvaluation::once, "rotating"},
                          Variant{PairEvaluation::once, "static"}}) {
    INFO((v.how == PairEvaluation::once ? "once" : "both") << ", end plates " << v.plates);
    // end walls: no periodic wrap, so a rebuild is the only thing that differs;
    // the plates' histories follow their particles too, turning or not
    Scene s = walled_bed({std::string("tumbler.end_plates=") + v.plates});
    s.pair_evaluation = v.how;
    const HostParticles initial = insert_particles(s);
    Simulation<double, TestType> a(s, initial), b(s, initial);
    a.run_steps(4000);
    b.run_steps(4000);
    const auto before = histories(b.snapshot());
    int at_plates = 0;
    const auto plates_before = plate_histories(b.snapshot(), &at_plates);
    b.force_rebuild();  // reorders by cell and rebuilds: histories must follow their pairs
    const auto after = histories(b.snapshot());
    REQUIRE(before.size() > 50);
    CHECK(before == after);
    CHECK(at_plates > 10);
    CHECK(plates_before == plate_histories(b.snapshot()));
    for (int k = 0; k < 10; ++k) {
      a.run_steps(100);
      b.run_steps(97);
      b.force_rebuild();
      b.run_steps(3);
    }
    const HostParticles pa = a.particles_by_gid(), pb = b.particles_by_gid();
    CHECK(pa.x == pb.x);  // bitwise: sums run in global-id order whatever the layout
    CHECK(pa.w == pb.w);
    CHECK(plate_histories(a.snapshot()) == plate_histories(b.snapshot()));
  }
}

TEMPLATE_LIST_TEST_CASE("both rows' copies of a pair's history agree under \"both\"", "[pipeline][history]",
                        EnabledBackends) {
  Scene s = walled_bed();
  s.pair_evaluation = PairEvaluation::both;
  Simulation<double, TestType> sim(s, insert_particles(s));
  sim.run_steps(4000);
  const auto h = histories(sim.snapshot());
  int touching = 0;
  for (const auto& [pair, s_ab] : h) {
    const auto other = h.find({pair.second, pair.first});
    REQUIRE(other != h.end());
    CHECK(other->second == s_ab);
    ++touching;
  }
  CHECK(touching > 50);
}

TEMPLATE_LIST_TEST_CASE("under \"once\" a pair across the periodic seam keeps equal copies on both sides",
                        "[pipeline][history]", EnabledBackends) {
  // a periodic bed: pairs across x = 0 = L are each evaluated twice, by each
  // partner's row against the other's ghost image
  Scene s = walled_bed({"tumbler.ends=periodic"});
  s.pair_evaluation = PairEvaluation::once;
  Simulation<double, TestType> sim(s, insert_particles(s));
  sim.run_steps(4000);
  const StateSnapshot snap = sim.snapshot();
  const auto h = histories(snap);
  std::map<GlobalId, double> x;
  for (std::size_t i = 0; i < snap.particles.size(); ++i) x[snap.particles.gid[i]] = snap.particles.x[3 * i];
  int across = 0, touching_across = 0;
  for (const auto& [pair, s_ab] : h) {
    if (std::abs(x.at(pair.first) - x.at(pair.second)) < 0.5 * s.length) continue;  // not across the seam
    const auto other = h.find({pair.second, pair.first});
    REQUIRE(other != h.end());
    CHECK(other->second == s_ab);
    ++across;
    if (s_ab != std::array<double, 3>{0, 0, 0}) ++touching_across;
  }
  INFO(across << " slots across the seam, " << touching_across << " with a non-zero history");
  CHECK(touching_across > 10);
}
