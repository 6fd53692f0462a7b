// The rotating cylinder wall: a particle resting on it is brought to no-slip
// (its contact point moves with the wall). The end plates: a sphere pressed
// between the two plates is carried at the turning plates' speed at its
// contact point, and stays at rest between static or frictionless ones.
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

namespace {
// A small sphere squeezed between the two end plates: the tumbler is
// 2 (r - delta) long, the sphere centred at L/2 (each plate's overlap delta =
// r / 100, so the two normal forces cancel bitwise) and rho from the axis, far
// from the cylinder, without gravity: only the plates act on it.
struct Squeezed {
  Scene scene;
  double r, m, delta, rho;
};
Squeezed squeezed(std::vector<std::string> extra) {
  const double r = 0.001, delta = 0.01 * r;
  std::vector<std::string> o = {"tumbler.ends=walls", "tumbler.length=" + num(2 * (r - delta)), "tumbler.rpm=60.0",
                                "gravity.g=0.0"};
  o.insert(o.end(), extra.begin(), extra.end());
  Squeezed q{make_scene(o), r, 0, delta, 0.08};
  q.m = sphere_mass(q.scene, kSmall);
  return q;
}
template <class Space>
Simulation<double, Space> squeezed_sim(const Squeezed& q) {
  const Body b{kSmall, {0.5 * q.scene.length, 0, -q.rho}, {0, 0, 0}, {0, 0, 0}};
  return Simulation<double, Space>(q.scene, make_particles(q.scene, {b}));
}
}  // namespace

TEMPLATE_LIST_TEST_CASE("a sphere pressed against turning end plates reaches the plates' speed at its contact point",
                        "[pipeline][wall][plates]", EnabledBackends) {
  const Squeezed q = squeezed({"material.plate_friction=0.1"});
  REQUIRE(q.scene.plates_turn);  // the default with walls
  const double omega = q.scene.omega();
  const double f_n = ref_kn(q.scene, q.r, q.m, true) * q.delta;  // each plate's; no axial motion, so no damping
  Simulation<double, TestType> sim = squeezed_sim<TestType>(q);
  // slipping: each plate pulls along its motion with mu F_n at rho, so each
  // feels -rho mu F_n about the axis. The sphere needs t_catch = omega rho m /
  // (2 mu F_n), 1e-3 s, to catch up; at 50 steps (2.5e-4 s) it still slips
  // and has moved 2e-4 rho.
  const double mu = 0.1, t_catch = omega * q.rho * q.m / (2 * mu * f_n);
  REQUIRE(t_catch > 3 * 50 * q.scene.dt);
  sim.run_steps(50);
  const auto slipping = sim.measure();
  CHECK(slipping.plate_torque[0] == Approx(-q.rho * mu * f_n).epsilon(1e-3));
  CHECK(slipping.plate_torque[1] == Approx(-q.rho * mu * f_n).epsilon(1e-3));
  CHECK(slipping.wall_torque == 0);  // no cylinder contact
  // then it sticks: the tangential spring's oscillation (omega_t = sqrt(2 kt /
  // m) = 2.3e4 rad/s, damping ratio 0.06 at e = 0.87) decays e-fold in 1e-3 s,
  // and 0.1 s later what is left is the time step's: the history advances
  // with the half-step velocity against the plate at the full step, which
  // turns the path by omega^2 rho dt / 2 = 7.9e-6 m/s (1.6e-5 omega rho; the
  // spring's own lag, (omega / omega_t)^2, is 1e-7)
  sim.run_steps(20000);
  const auto p = sim.particles_by_gid();
  const double y = p.x[1], z = p.x[2];
  const double plate_vy = -omega * z, plate_vz = omega * y;  // (omega, 0, 0) x p, p = (plate, y, z)
  const double rho = std::hypot(y, z);
  INFO("v = (" << p.v[0] << ", " << p.v[1] << ", " << p.v[2] << "), plate (0, " << plate_vy << ", " << plate_vz
               << "), rho " << rho);
  CHECK(std::hypot(p.v[1] - plate_vy, p.v[2] - plate_vz) < 1e-4 * omega * rho);
  CHECK(p.v[0] == 0);                   // the two normal forces cancel bitwise
  CHECK(p.x[0] == 0.5 * q.scene.length);
  CHECK(rho == Approx(q.rho).epsilon(1e-3));  // carried around the axis, not flung out
  // turned with the plates since the start, less the half of t_catch lost while it caught up
  const double t = 20050 * q.scene.dt;
  CHECK(std::atan2(z, y) + M_PI / 2 == Approx(omega * (t - 0.5 * t_catch)).epsilon(1e-3));
  // the contact points do not slip: w x (p - x) has no part along the plate, so the spin stays 0
  CHECK(std::hypot(p.w[0], std::hypot(p.w[1], p.w[2])) < 1e-6 * omega);
}

TEMPLATE_LIST_TEST_CASE("a sphere between static or frictionless end plates does not move", "[pipeline][wall][plates]",
                        EnabledBackends) {
  for (const char* plates : {"tumbler.end_plates=static", "material.plate_friction=0.0"}) {
    INFO(plates);
    const Squeezed q = squeezed({plates});
    Simulation<double, TestType> sim = squeezed_sim<TestType>(q);
    sim.run_steps(2000);
    const auto p = sim.particles_by_gid();
    CHECK(p.x == std::vector<double>{0.5 * q.scene.length, 0, -q.rho});  // bitwise where it was put
    CHECK(p.v == std::vector<double>{0, 0, 0});
    CHECK(p.w == std::vector<double>{0, 0, 0});
    const auto m = sim.measure();
    CHECK(m.plate_torque[0] == 0);
    CHECK(m.plate_torque[1] == 0);
  }
}
