// The rotating cylinder wall: a particle resting on it is brought to no-slip
// (its contact point moves with the wall).
#include <catch2/catch.hpp>

#include "helpers.hpp"

using namespace tumbler;
using namespace tumbler::test;

TEMPLATE_LIST_TEST_CASE("a particle resting on the rotating wall is brought to no-slip", "[pipeline][wall]",
                        EnabledBackends) {
  const Scene s = make_scene({"gravity.g=9.81", "tumbler.rpm=10.0"});
  const double r = 0.001, big_r = s.cyl_radius(), m = sphere_mass(s, kSmall);
  const double delta_eq = m * 9.81 / ref_kn(s, r, m, true);
  Simulation<double, TestType> sim(s, make_particles(s, {{kSmall, {0.05, 0, -(big_r - r + delta_eq)}, {0, 0, 0}, {0, 0, 0}}}));
  sim.run_steps(20000);  // 0.1 s: many slip times 2 v / (7 mu g)
  const auto p = sim.particles_by_gid();
  const double omega = s.omega();
  // wall speed at the contact point is omega R along +y at the bottom; the
  // sphere's contact point (at -r z) moves at v - r w x z
  const double v_contact_y = p.v[1] + r * p.w[0];
  CHECK(v_contact_y == Approx(omega * big_r).epsilon(0.01));
  CHECK(p.w[0] > 0);  // spins with the drum
}
