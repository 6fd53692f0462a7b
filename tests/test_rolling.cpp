// Rolling resistance (material.rolling, docs/model.md section 2, rolling
// resistance): the cdt torque alone, a sphere rolling to rest on a flat
// wall, and a sphere on an incline held below the angle its mu_r allows and
// rolling above it; through the whole pipeline on every enabled backend,
// with the base scene's Hooke law and with Hertz. The flat is the bottom of
// the still cylinder, along its axis; the incline is the cylinder's wall at
// an angle theta from the bottom (R = 1 mm against the drum's 0.1 m).
#include <catch2/catch.hpp>

#include "helpers.hpp"

using namespace tumbler;
using namespace tumbler::test;

TEST_CASE("cdt torque: mu_r (kn delta) R* along w_rel, torsion removed, none at rest", "[law][rolling]") {
  const double mu_r = 0.2, f_el = 3.0, r_eff = 0.001;
  const Vec3<double> n{0, 0, 1};
  const Vec3<double> t = RollingCdt::torque(mu_r, f_el, r_eff, n, Vec3<double>{3.0, 4.0, 7.0});
  CHECK(t.x == Approx(mu_r * f_el * r_eff * 3.0 / std::sqrt(74.0)).epsilon(1e-14));
  CHECK(t.y == Approx(mu_r * f_el * r_eff * 4.0 / std::sqrt(74.0)).epsilon(1e-14));
  CHECK(t.z == Approx(0.0).margin(1e-18));
  const Vec3<double> none = RollingCdt::torque(mu_r, f_el, r_eff, n, Vec3<double>{0, 0, 0});
  CHECK(none.x == 0.0);
  CHECK(none.y == 0.0);
  CHECK(none.z == 0.0);
  // in a contact: -t on i, +t on j (arms 0 here, so no tangential force adds a torque)
  ContactCoeffs<double> c;
  c.mu = 0.5;
  c.mu_roll = mu_r;
  const ContactKinematics<double> q{1e-5, n, {0, 0, 0}, 0.0, {0, 2.0, 0}, 0.0, {0, 0, 0}};
  const auto r = contact_force<HookeNormal, true, RollingCdt>(c, 1000.0, 1e-4, q, 1e-6, Vec3<double>{0, 0, 0}, r_eff,
                                                               Vec3<double>{0, 2.0, 0});
  CHECK(r.torque_i.y == Approx(-mu_r * 1000.0 * 1e-5 * r_eff).epsilon(1e-12));
  CHECK(r.torque_j.y == Approx(mu_r * 1000.0 * 1e-5 * r_eff).epsilon(1e-12));
}

// Rolling without slip on a flat, the torque mu_r F_n R against the spin:
// m dv/dt = F, I dw/dt = -R F - mu_r F_n R, v = R w, so
// dv/dt = -mu_r F_n R^2 / (I + m R^2) = -(5/7) mu_r g with F_n = m g.
TEMPLATE_LIST_TEST_CASE("cdt: a sphere rolling on a flat wall decelerates at (5/7) mu_r g and stops",
                        "[physics][rolling]", EnabledBackends) {
  for (const char* law : {"hooke", "hertz"}) {
    const double mu_r = 0.1, g = 9.81, r = 0.001, v0 = 0.05;
    const Scene s = make_scene({"gravity.g=9.81", std::string("material.law=\"") + law + "\"",
                                "material.rolling=\"cdt\"", "material.rolling_friction=" + num(mu_r)});
    const double m = sphere_mass(s, kSmall), big_r = s.cyl_radius();
    // at its resting overlap (Hooke: m g / kn; Hertz: (3 m g / (4 Y* sqrt R))^(2/3))
    const double y = 1 / (2 * (1 - 0.09) / 1e7);
    const double rest = std::string(law) == "hooke" ? m * g / ref_kn(s, r, m, true)
                                                   : std::pow(3 * m * g / (4 * y * std::sqrt(r)), 2.0 / 3.0);
    const HostParticles hp = make_particles(s, {{kSmall, {0.05, 0, -(big_r - r + rest)}, {v0, 0, 0}, {0, v0 / r, 0}}});
    Simulation<double, TestType> sim(s, hp);
    const double a = 5.0 / 7.0 * mu_r * g, t_stop = v0 / a;
    double v_half = 0;
    while (sim.time() < 1.5 * t_stop) {
      sim.step();
      if (v_half == 0 && sim.time() >= 0.5 * t_stop) v_half = sim.particles_by_gid().v[0];
    }
    const auto p = sim.particles_by_gid();
    INFO(law << ": v(t_stop / 2) = " << v_half << " (expected " << v0 / 2 << "), v(1.5 t_stop) = " << p.v[0]);
    // the arm R - delta/2 and F_n = m g each within 0.1 %
    CHECK(v_half == Approx(0.5 * v0).epsilon(0.005));
    CHECK(std::fabs(p.v[0]) < 0.005 * v0);  // at rest (cdt's torque flips with the spin: a jitter of M dt / I)
    CHECK(std::fabs(p.w[1] * r) < 0.005 * v0);
  }
}

// On an incline theta with static friction to spare, rolling starts when
// the gravity torque about the contact, m g sin(theta) R, exceeds the cap
// mu_r m g cos(theta) R: held for tan(theta) < mu_r; above, it rolls down at
// (5/7) g (sin(theta) - mu_r cos(theta)).
TEMPLATE_LIST_TEST_CASE("cdt: a sphere on an incline is held below atan(mu_r) and rolls above it", "[physics][rolling]",
                        EnabledBackends) {
  const double mu_r = 0.2, g = 9.81, r = 0.001;
  const Scene s = make_scene({"gravity.g=9.81", "material.rolling=\"cdt\"", "material.rolling_friction=" + num(mu_r)});
  const double m = sphere_mass(s, kSmall), big_r = s.cyl_radius();
  for (const double factor : {0.5, 2.0}) {
    const double theta = std::atan(factor * mu_r);
    const double rest = m * g * std::cos(theta) / ref_kn(s, r, m, true), rho = big_r - r + rest;
    // at angle theta from the bottom, towards +y: downhill is -y at the start
    const HostParticles hp = make_particles(s, {{kSmall, {0.05, rho * std::sin(theta), -rho * std::cos(theta)}, {0, 0, 0}, {0, 0, 0}}});
    Simulation<double, TestType> sim(s, hp);
    const double t_end = 0.02;
    while (sim.time() < t_end) sim.step();
    const auto p = sim.particles_by_gid();
    const double moved = rho * theta - rho * std::atan2(p.x[1], -p.x[2]);  // downhill along the arc
    const double expected = factor < 1 ? 0.0 : 0.5 * 5.0 / 7.0 * g * (std::sin(theta) - mu_r * std::cos(theta)) * t_end * t_end;
    INFO("tan(theta) = " << factor << " mu_r: moved " << moved << " m downhill (expected " << expected << ")");
    if (factor < 1) {
      CHECK(std::fabs(moved) < 1e-6);  // measured 2.8e-7 m: the tangential spring's stretch and cdt's jitter
    } else {
      // over 0.28 mm of a 0.1 m radius the slope changes by 0.16 degrees
      CHECK(moved == Approx(expected).epsilon(0.01));
    }
  }
}
