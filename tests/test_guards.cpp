// The run guards: a state that has gone wrong (a deep overlap, a particle
// outside the tumbler) stops the run with a message naming the particle.
#include <catch2/catch.hpp>

#include <string>

#include "helpers.hpp"

using namespace tumbler;
using namespace tumbler::test;

TEST_CASE("guards stop a run that goes wrong and name the particle", "[pipeline][guards]") {
  // a stiff overlap: two spheres inserted deep inside each other
  const Scene s = make_scene();
  Simulation<double> sim(s, make_particles(s, {{kSmall, {0.05, 0, 0}, {0, 0, 0}, {0, 0, 0}},
                                               {kSmall, {0.0504, 0, 0}, {0, 0, 0}, {0, 0, 0}}}));
  try {
    sim.check_state();
    FAIL("no fault raised");
  } catch (const RunFault& e) {
    CHECK_THAT(std::string(e.what()), Catch::Contains("overlap"));
    CHECK_THAT(std::string(e.what()), Catch::Contains("particle"));
    CHECK_THAT(std::string(e.what()), Catch::Contains("step 0"));
  }
  // a particle outside the tumbler
  Simulation<double> out(s, make_particles(s, {{kSmall, {0.05, 0, 0.1005}, {0, 0, 0}, {0, 0, 0}}}));
  CHECK_THROWS_WITH(out.check_state(), Catch::Contains("left the tumbler"));
}
