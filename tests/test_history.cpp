// Contact history through the pipeline: it survives forced rebuilds and
// reordering (bitwise the same trajectory) under both pair strategies, and
// where a pair has two stored copies they agree: under "both" the two rows
// compute their copies from the two sides; under "once" an owned pair has
// one stored entry, and the pairs across the periodic seam keep a copy in
// each partner's row (one with the other's ghost), computed apart.
#include <catch2/catch.hpp>

#include "helpers.hpp"

using namespace tumbler;
using namespace tumbler::test;

TEMPLATE_LIST_TEST_CASE("contact history survives a forced rebuild and a reordering", "[pipeline][history]",
                        EnabledBackends) {
  for (const PairEvaluation how : {PairEvaluation::both, PairEvaluation::once}) {
    INFO((how == PairEvaluation::once ? "once" : "both"));
    // end walls: no periodic wrap, so a rebuild is the only thing that differs
    Scene s = walled_bed();
    s.pair_evaluation = how;
    const HostParticles initial = insert_particles(s);
    Simulation<double, TestType> a(s, initial), b(s, initial);
    a.run_steps(4000);
    b.run_steps(4000);
    const auto before = histories(b.snapshot());
    b.force_rebuild();  // reorders by cell and rebuilds: histories must follow their pairs
    const auto after = histories(b.snapshot());
    REQUIRE(before.size() > 50);
    CHECK(before == after);
    for (int k = 0; k < 10; ++k) {
      a.run_steps(100);
      b.run_steps(97);
      b.force_rebuild();
      b.run_steps(3);
    }
    const HostParticles pa = a.particles_by_gid(), pb = b.particles_by_gid();
    CHECK(pa.x == pb.x);  // bitwise: sums run in global-id order whatever the layout
    CHECK(pa.w == pb.w);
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
