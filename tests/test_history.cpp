// Contact history through the pipeline: it survives forced rebuilds and
// reordering (bitwise the same trajectory), and the two copies of a pair's
// history (one in each particle's row) agree.
#include <catch2/catch.hpp>

#include "helpers.hpp"

using namespace tumbler;
using namespace tumbler::test;

TEMPLATE_LIST_TEST_CASE("contact history survives a forced rebuild and a reordering", "[pipeline][history]",
                        EnabledBackends) {
  // end walls: no periodic wrap, so a rebuild is the only thing that differs
  const Scene s = walled_bed();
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

// ("both" computes the two copies from the two sides; "once" keeps one per
// pair and hands it out for both rows.)
TEMPLATE_LIST_TEST_CASE("both copies of a pair's history agree", "[pipeline][history]", EnabledBackends) {
  for (const PairEvaluation how : {PairEvaluation::both, PairEvaluation::once}) {
    Scene s = walled_bed();
    s.pair_evaluation = how;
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
}
