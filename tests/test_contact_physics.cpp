// The analytic results of docs/model.md section 6 (analytic checks), each
// on every enabled backend, through the whole pipeline (neighbor list,
// contact kernel, walls, integrator). Tolerances are the ones docs/model.md
// states or derives.
#include <catch2/catch.hpp>

#include "helpers.hpp"

using namespace tumbler;
using namespace tumbler::test;

namespace {

struct Outcome {
  HostParticles after;
  double contact_time = 0;  // time with any overlap
};

// Run until the bodies have touched and separated again (or max_steps).
template <class Space>
Outcome collide(const Scene& s, const HostParticles& hp, long max_steps = 2000000) {
  Simulation<double, Space> sim(s, hp);
  const double big_r = s.cyl_radius();
  auto touching = [&](const HostParticles& p) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double rho = std::hypot(p.x[3 * i + 1], p.x[3 * i + 2]);
      if (rho + p.radius[i] > big_r) return true;
      for (std::size_t j = i + 1; j < p.size(); ++j) {
        const double dx = p.x[3 * i] - p.x[3 * j], dy = p.x[3 * i + 1] - p.x[3 * j + 1], dz = p.x[3 * i + 2] - p.x[3 * j + 2];
        if (std::sqrt(dx * dx + dy * dy + dz * dz) < p.radius[i] + p.radius[j]) return true;
      }
    }
    return false;
  };
  bool started = false;
  long n_touch = 0;
  for (long k = 0; k < max_steps; ++k) {
    sim.step();
    const bool t = touching(sim.particles_by_gid());
    if (t) { started = true; ++n_touch; }
    if (started && !t) break;
  }
  REQUIRE(started);
  return {sim.particles_by_gid(), n_touch * s.dt};
}

}  // namespace

TEMPLATE_LIST_TEST_CASE("normal impact: restitution and contact time, particle pairs", "[physics][restitution]",
                        EnabledBackends) {
  struct Case { int a, b; const char* label; };
  const Case cases[] = {{kSmall, kSmall, "2-2 mm"}, {kLarge, kLarge, "5-5 mm"}, {kSmall, kLarge, "2-5 mm"}};
  for (const double dt : {5e-6, 1e-7}) {
    const Scene s = make_scene({"material.friction=0.0", "time.dt=" + num(dt)});
    const double tol_e = dt > 1e-6 ? 0.01 : 0.001;   // docs/model.md section 6: +0.5 % at 5e-6, 0.1 % at 1e-7
    for (const Case& c : cases) {
      for (const double speed : {0.1, 0.5, 1.0}) {
        if (dt < 1e-6 && speed != 0.5) continue;  // the fine step once per pair keeps the suite short
        const double ra = 0.5 * s.species[c.a].diameter, rb = 0.5 * s.species[c.b].diameter;
        const double gap = 1e-7, xc = 0.05;
        const HostParticles hp = make_particles(
            s, {{c.a, {xc - ra - gap, 0, 0}, {0.5 * speed, 0, 0}, {0, 0, 0}},
                {c.b, {xc + rb + gap, 0, 0}, {-0.5 * speed, 0, 0}, {0, 0, 0}}});
        const Outcome o = collide<TestType>(s, hp);
        const double e = (o.after.v[3] - o.after.v[0]) / speed;
        INFO(c.label << " at " << speed << " m/s, dt " << dt << ": e = " << e);
        CHECK(e == Approx(s.restitution).epsilon(tol_e));
        if (dt < 1e-6) {
          const double ma = sphere_mass(s, c.a), mb = sphere_mass(s, c.b);
          const double m_eff = ma * mb / (ma + mb), r_eff = ra * rb / (ra + rb);
          const double tc = ref_contact_time(s.restitution, m_eff, ref_kn(s, r_eff, m_eff));
          // counted in whole steps: +-2 dt on 1700 to 4200 steps
          CHECK(o.contact_time == Approx(tc).epsilon(0.002));
        }
      }
    }
  }
}

TEMPLATE_LIST_TEST_CASE("normal impact on the cylinder wall: restitution and contact time", "[physics][restitution]",
                        EnabledBackends) {
  for (const double dt : {5e-6, 1e-7}) {
    const Scene s = make_scene({"material.friction=0.0", "time.dt=" + num(dt)});
    for (const double speed : {0.1, 0.5, 1.0}) {
      if (dt < 1e-6 && speed != 0.5) continue;
      const double r = 0.001, big_r = s.cyl_radius();
      const HostParticles hp = make_particles(s, {{kSmall, {0.05, 0, -(big_r - r - 1e-7)}, {0, 0, -speed}, {0, 0, 0}}});
      const Outcome o = collide<TestType>(s, hp);
      const double e = o.after.v[2] / speed;
      INFO("2 mm-wall at " << speed << " m/s, dt " << dt << ": e = " << e);
      CHECK(e == Approx(s.restitution).epsilon(dt > 1e-6 ? 0.01 : 0.001));
      if (dt < 1e-6) {
        const double m = sphere_mass(s, kSmall);
        CHECK(o.contact_time == Approx(ref_contact_time(s.restitution, m, ref_kn(s, r, m, true))).epsilon(0.002));
      }
    }
  }
}

TEMPLATE_LIST_TEST_CASE("gross sliding on the wall", "[physics][friction]", EnabledBackends) {
  for (const bool damping : {false, true}) {
    const Scene s = make_scene({"time.dt=1e-7", std::string("material.tangential_damping=") + (damping ? "true" : "false")});
    const double mu = s.friction, e = s.restitution, r = 0.001, big_r = s.cyl_radius();
    const double v_n = 0.5, tan_theta = 1.5 * 3.5 * mu * (1 + e), u0 = tan_theta * v_n;
    // along the axis the cylinder wall is flat
    const HostParticles hp = make_particles(s, {{kSmall, {0.05, 0, -(big_r - r - 1e-7)}, {u0, 0, -v_n}, {0, 0, 0}}});
    const Outcome o = collide<TestType>(s, hp);
    const double e_meas = o.after.v[2] / v_n;
    const double impulse_ratio = (u0 - o.after.v[0]) / (mu * (1 + e_meas) * v_n);
    INFO("tangential damping " << damping << ": tangential restitution " << o.after.v[0] / u0 << ", expected "
                               << 1 - mu * (1 + e) / tan_theta << "; impulse / (mu (1 + e) m v_n) = " << impulse_ratio);
    if (!damping) {
      // docs/model.md section 6: the cap uses |F_n| with its attractive tail: +0.37 % for
      // e = 0.87 (0.36640 % from integrating the damped oscillator)
      CHECK(impulse_ratio == Approx(1.0037).margin(0.0007));
    } else {
      // With gamma_t = gamma_n the Coulomb test sees only the elastic part
      // (docs/model.md section 2, contact law), so for the first ~0.65 us, while kt|s| is below
      // mu|F_n|, -kt s - gamma_t v_t exceeds the cap: about +0.45 % more here.
      CHECK(impulse_ratio > 1.0037);
      CHECK(impulse_ratio < 1.0037 + 0.006);
    }
    CHECK(o.after.v[0] / u0 == Approx(1 - mu * (1 + e) / tan_theta).epsilon(0.005));
    // rebound spin: omega' R = (5/2) mu (1 + e) v_n, about +y for motion along
    // +x on the floor; the arm R - delta/2 is up to 1.5 % shorter than R
    CHECK(o.after.w[1] * r == Approx(2.5 * mu * (1 + e_meas) * v_n * impulse_ratio).epsilon(0.02));
  }
}

TEMPLATE_LIST_TEST_CASE("kt = 2/7 kn, e = 1: stick reverses the contact point, slip slides", "[physics][friction]",
                        EnabledBackends) {
  const Scene s = make_scene({"time.dt=1e-7", "material.restitution=1.0", "material.kt_ratio=0.2857142857142857"});
  const double mu = s.friction, r = 0.001, big_r = s.cyl_radius(), v_n = 0.5;
  {  // Psi1 = u0 / (mu v_n) = 2 <= 3.5: u' = -u0, R omega' = (10/7) u0
    const double u0 = 2 * mu * v_n;
    const HostParticles hp = make_particles(s, {{kSmall, {0.05, 0, -(big_r - r - 1e-7)}, {u0, 0, -v_n}, {0, 0, 0}}});
    const Outcome o = collide<TestType>(s, hp);
    const double u_after = o.after.v[0] - r * o.after.w[1];  // contact point at -r z
    CHECK(u_after / u0 == Approx(-1.0).margin(0.02));
    CHECK(o.after.w[1] * r / u0 == Approx(10.0 / 7.0).epsilon(0.02));
    CHECK(o.after.v[2] / v_n == Approx(1.0).epsilon(0.001));
  }
  {  // Psi1 = 5 > 3.5: slides throughout, tangential impulse mu (1 + e) m v_n
    const double u0 = 5 * mu * v_n;
    const HostParticles hp = make_particles(s, {{kSmall, {0.05, 0, -(big_r - r - 1e-7)}, {u0, 0, -v_n}, {0, 0, 0}}});
    const Outcome o = collide<TestType>(s, hp);
    CHECK((u0 - o.after.v[0]) / (2 * mu * v_n) == Approx(1.0).epsilon(0.005));
  }
}

TEMPLATE_LIST_TEST_CASE("kt = kn stick: the contact-point velocity does not reverse", "[physics][friction]",
                        EnabledBackends) {
  for (const bool damping : {false, true}) {
    const Scene s = make_scene({"time.dt=1e-7", "material.friction=1000.0", "material.wall_friction=1000.0",
                                std::string("material.tangential_damping=") + (damping ? "true" : "false")});
    // slow impact: the arm R - delta/2 stays within 0.15 % of R (docs/model.md's
    // numbers take the arm as R; at v_n = 0.5 m/s the shorter arm gives 0.903)
    const double r = 0.001, big_r = s.cyl_radius(), v_n = 0.05, u0 = 0.005;
    const HostParticles hp = make_particles(s, {{kSmall, {0.05, 0, -(big_r - r - 1e-7)}, {u0, 0, -v_n}, {0, 0, 0}}});
    const Outcome o = collide<TestType>(s, hp);
    const double ratio = (o.after.v[0] - r * o.after.w[1]) / u0;
    INFO("tangential damping " << damping << ": u'/u0 = " << ratio);
    CHECK(ratio == Approx(damping ? 0.58 : 0.92).margin(0.01));
  }
}

TEMPLATE_LIST_TEST_CASE("counter-spinning spheres: nothing tangential changes", "[physics][sign]", EnabledBackends) {
  const Scene s = make_scene();
  const double r = 0.001, xc = 0.05, w = 40.0, vy = 0.3;
  const HostParticles hp = make_particles(s, {{kSmall, {xc - r - 1e-7, 0, 0}, {0.2, vy, 0}, {0, 0, w}},
                                              {kSmall, {xc + r + 1e-7, 0, 0}, {-0.2, vy, 0}, {0, 0, -w}}});
  const Outcome o = collide<TestType>(s, hp);
  CHECK(o.contact_time > 0);
  for (int i = 0; i < 2; ++i) {
    CHECK(o.after.w[3 * i + 2] == Approx(i == 0 ? w : -w).epsilon(1e-14));
    CHECK(o.after.w[3 * i + 0] == 0.0);
    CHECK(o.after.w[3 * i + 1] == 0.0);
    CHECK(o.after.v[3 * i + 1] == Approx(vy).epsilon(1e-14));
  }
  CHECK(o.after.v[0] < 0);  // bounced
}

TEMPLATE_LIST_TEST_CASE("slide to roll on a flat wall", "[physics][friction]", EnabledBackends) {
  const Scene s = make_scene({"gravity.g=9.81"});
  const double mu = s.wall_friction, g = 9.81, r = 0.001, big_r = s.cyl_radius(), v0 = 0.1;
  const double m = sphere_mass(s, kSmall);
  const double delta_eq = m * g / ref_kn(s, r, m, true);  // resting overlap: no bounce
  const HostParticles hp = make_particles(s, {{kSmall, {0.05, 0, -(big_r - r + delta_eq)}, {v0, 0, 0}, {0, 0, 0}}});
  Simulation<double, TestType> sim(s, hp);
  const double t_roll = 2 * v0 / (7 * mu * g);
  double t_found = -1;
  while (sim.time() < 3 * t_roll) {
    sim.step();
    const auto p = sim.particles_by_gid();
    const double slip = p.v[0] - r * p.w[1];
    if (t_found < 0 && slip < 0.01 * v0) t_found = sim.time();
  }
  const auto p = sim.particles_by_gid();
  CHECK(t_found == Approx(t_roll).epsilon(0.03));
  CHECK(p.v[0] == Approx(5.0 / 7.0 * v0).epsilon(0.01));
}

TEMPLATE_LIST_TEST_CASE("energy is conserved with e = 1, mu = 0 and its drift falls as dt^2", "[physics][energy]",
                        EnabledBackends) {
  auto energy_drift = [&](double dt) {
    const Scene s = make_scene({"material.restitution=1.0", "material.friction=0.0", "time.dt=" + num(dt)});
    std::vector<Body> bodies;
    for (int k = 0; k < 6; ++k)  // a row of spheres, alternating directions, hitting each other and the wall
      bodies.push_back({k % 2 ? kSmall : kLarge, {0.05, -0.06 + 0.024 * k, 0.01 * (k % 3)}, {0, k % 2 ? -0.8 : 0.8, 0.3 * (k % 2 ? 1 : -1)}, {0, 0, 0}});
    const HostParticles hp = make_particles(s, bodies);
    Simulation<double, TestType> sim(s, hp);
    auto total_energy = [&](const HostParticles& p) {
      double e = 0;
      for (std::size_t i = 0; i < p.size(); ++i) {
        for (int d = 0; d < 3; ++d) e += 0.5 * p.mass[i] * p.v[3 * i + d] * p.v[3 * i + d];
        const double rho = std::hypot(p.x[3 * i + 1], p.x[3 * i + 2]);
        const double dw = rho + p.radius[i] - s.cyl_radius();
        if (dw > 0) e += 0.5 * ref_kn(s, p.radius[i], p.mass[i], true) * dw * dw;
        for (std::size_t j = i + 1; j < p.size(); ++j) {
          const double dx = p.x[3 * i] - p.x[3 * j], dy = p.x[3 * i + 1] - p.x[3 * j + 1], dz = p.x[3 * i + 2] - p.x[3 * j + 2];
          const double dl = p.radius[i] + p.radius[j] - std::sqrt(dx * dx + dy * dy + dz * dz);
          if (dl > 0) {
            const double re = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
            const double me = p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]);
            e += 0.5 * ref_kn(s, re, me) * dl * dl;
          }
        }
      }
      return e;
    };
    const double e0 = total_energy(sim.particles_by_gid());
    double worst = 0;
    const long n = std::lround(0.3 / dt);
    for (long k = 0; k < n; ++k) {
      sim.step();
      if (k % 20 == 0) worst = std::max(worst, std::fabs(total_energy(sim.particles_by_gid()) - e0) / e0);
    }
    return worst;
  };
  const double d1 = energy_drift(1e-5), d2 = energy_drift(5e-6);
  INFO("relative energy error: dt 1e-5: " << d1 << ", dt 5e-6: " << d2);
  CHECK(d1 < 2e-3);
  CHECK(d1 / d2 == Approx(4.0).margin(1.0));
}
