// Rolling resistance (material.rolling, docs/model.md section 2, rolling
// resistance): the cdt and epsd2 torques alone, a sphere rolling to rest on
// a flat wall, a sphere on an incline held below the angle its mu_r allows
// and rolling above it, and epsd2's rolling spring in the two normal modes
// of a sphere resting on a flat; through the whole pipeline on every enabled backend,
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
  const Stiffness<double> k{f_el, 0, 0, 0};  // kn delta = f_el at delta = 1
  Vec3<double> h{0, 0, 0};
  const Vec3<double> t = RollingCdt::torque(mu_r, k, 1.0, 0.0, r_eff, n, Vec3<double>{3.0, 4.0, 7.0}, 1e-6, h);
  CHECK(t.x == Approx(mu_r * f_el * r_eff * 3.0 / std::sqrt(74.0)).epsilon(1e-14));
  CHECK(t.y == Approx(mu_r * f_el * r_eff * 4.0 / std::sqrt(74.0)).epsilon(1e-14));
  CHECK(t.z == Approx(0.0).margin(1e-18));
  const Vec3<double> none = RollingCdt::torque(mu_r, k, 1.0, 0.0, r_eff, n, Vec3<double>{0, 0, 0}, 1e-6, h);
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

TEST_CASE("epsd2 torque: a spring kt R*^2 on the rolling angle, torsion removed, capped at mu_r |F_n| R*", "[law][rolling]") {
  const double mu_r = 0.2, kt = 500.0, r_eff = 0.001, dt = 1e-6, f_n = 3.0;
  const Stiffness<double> k{1000.0, kt, 0, 0};
  const Vec3<double> n{0, 0, 1};
  const double kr = kt * r_eff * r_eff;
  Vec3<double> h{1e-9, 0, 5e-10};  // the history is not projected: its normal part stays
  const Vec3<double> t = RollingEpsd2::torque(mu_r, k, 1e-5, f_n, r_eff, n, Vec3<double>{3.0, 4.0, 7.0}, dt, h);
  CHECK(t.x == Approx(1e-9 + kr * dt * 3.0).epsilon(1e-14));
  CHECK(t.y == Approx(kr * dt * 4.0).epsilon(1e-14));
  CHECK(t.z == Approx(5e-10).epsilon(1e-14));  // the spin about n (7) adds nothing
  CHECK(h.x == t.x);
  CHECK(h.y == t.y);
  CHECK(h.z == t.z);
  // past the cap: scaled back to mu_r |F_n| R* along the same direction
  Vec3<double> big{0, 0, 0};
  const Vec3<double> capped = RollingEpsd2::torque(mu_r, k, 1e-5, -f_n, r_eff, n, Vec3<double>{0, 1e7, 0}, dt, big);
  CHECK(capped.x == 0.0);
  CHECK(capped.y == Approx(mu_r * f_n * r_eff).epsilon(1e-14));
  CHECK(big.y == capped.y);
  // in a contact: -t on i, +t on j; the pair's F_n (elastic and damping) sets the cap
  ContactCoeffs<double> c;
  c.mu = 0.5;
  c.mu_roll = mu_r;
  c.kt_over_kn = 0.5;
  c.damp_factor = 0;  // gamma_n = 0
  const ContactKinematics<double> q{1e-5, n, {0, 0, 0}, 0.0, {0, 2.0, 0}, 0.0, {0, 0, 0}};
  const auto r = contact_force<HookeNormal, true, RollingEpsd2>(c, 1000.0, 1e-4, q, dt, Vec3<double>{0, 0, 0}, r_eff,
                                                                 Vec3<double>{0, 2.0, 0}, Vec3<double>{0, 0, 0});
  CHECK(r.torque_i.y == Approx(-kr * dt * 2.0).epsilon(1e-12));
  CHECK(r.torque_j.y == Approx(kr * dt * 2.0).epsilon(1e-12));
  CHECK(r.roll_history.y == Approx(kr * dt * 2.0).epsilon(1e-12));
}

// Rolling without slip on a flat, the torque mu_r F_n R against the spin:
// m dv/dt = F, I dw/dt = -R F - mu_r F_n R, v = R w, so
// dv/dt = -mu_r F_n R^2 / (I + m R^2) = -(5/7) mu_r g with F_n = m g.
// epsd2's spring is saturated while the sphere rolls, so it decelerates alike;
// at rest it holds the sphere in its elastic range.
TEMPLATE_LIST_TEST_CASE("cdt, epsd2: a sphere rolling on a flat wall decelerates at (5/7) mu_r g and stops",
                        "[physics][rolling]", EnabledBackends) {
  for (const auto& [law, model] : {std::pair{"hooke", "cdt"}, {"hertz", "cdt"}, {"hooke", "epsd2"}, {"hertz", "epsd2"}}) {
    const double mu_r = 0.1, g = 9.81, r = 0.001, v0 = 0.05;
    const Scene s = make_scene({"gravity.g=9.81", std::string("material.law=\"") + law + "\"",
                                std::string("material.rolling=\"") + model + "\"", "material.rolling_friction=" + num(mu_r)});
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
    INFO(law << " + " << model << ": v(t_stop / 2) = " << v_half << " (expected " << v0 / 2 << "), v(1.5 t_stop) = " << p.v[0]);
    // the arm R - delta/2 and F_n = m g each within 0.1 %
    CHECK(v_half == Approx(0.5 * v0).epsilon(0.005));
    // at rest (cdt's torque flips with the spin: a jitter of M dt / I; epsd2
    // rocks on its spring, undamped, within its elastic range)
    CHECK(std::fabs(p.v[0]) < 0.005 * v0);
    CHECK(std::fabs(p.w[1] * r) < 0.005 * v0);
  }
}

// On an incline theta with static friction to spare, rolling starts when
// the gravity torque about the contact, m g sin(theta) R, exceeds the cap
// mu_r m g cos(theta) R: held for tan(theta) < mu_r (epsd2 turned by that
// torque / kr); above, it rolls down at (5/7) g (sin(theta) - mu_r cos(theta)).
TEMPLATE_LIST_TEST_CASE("cdt, epsd2: a sphere on an incline is held below atan(mu_r) and rolls above it",
                        "[physics][rolling]", EnabledBackends) {
  const double mu_r = 0.2, g = 9.81, r = 0.001;
  for (const char* model : {"cdt", "epsd2"})
  for (const double factor : {0.25, 0.5, 2.0}) {
    const Scene s = make_scene({"gravity.g=9.81", std::string("material.rolling=\"") + model + "\"",
                                "material.rolling_friction=" + num(mu_r)});
    const double m = sphere_mass(s, kSmall), big_r = s.cyl_radius();
    const double theta = std::atan(factor * mu_r);
    const double rest = m * g * std::cos(theta) / ref_kn(s, r, m, true), rho = big_r - r + rest;
    // at angle theta from the bottom, towards +y: downhill is -y at the start
    const HostParticles hp = make_particles(s, {{kSmall, {0.05, rho * std::sin(theta), -rho * std::cos(theta)}, {0, 0, 0}, {0, 0, 0}}});
    Simulation<double, TestType> sim(s, hp);
    // epsd2 held: its rolling angle (from the spin) rocks about the static
    // one, little damped (only the slip of its modes is): averaged over
    // 0.01-0.05 s. At tan(theta) = mu_r / 4 the first swing (to about twice
    // the static torque) stays below the cap; at mu_r / 2 it reaches it, and
    // the spring gives way there once (a plastic turn of about 7 %).
    const bool rocking = std::string(model) == "epsd2" && factor < 0.3;
    const double t_end = rocking ? 0.05 : 0.02;
    double phi = 0, phi_sum = 0;
    long n_avg = 0;
    while (sim.time() < t_end) {
      sim.step();
      if (!rocking) continue;
      phi += sim.particles_by_gid().w[0] * s.dt;
      if (sim.time() > 0.01) { phi_sum += phi; ++n_avg; }
    }
    const auto p = sim.particles_by_gid();
    const double moved = rho * theta - rho * std::atan2(p.x[1], -p.x[2]);  // downhill along the arc
    const double expected = factor < 1 ? 0.0 : 0.5 * 5.0 / 7.0 * g * (std::sin(theta) - mu_r * std::cos(theta)) * t_end * t_end;
    INFO(model << ", tan(theta) = " << factor << " mu_r: moved " << moved << " m downhill (expected " << expected << ")");
    if (factor < 1) {
      CHECK(std::fabs(moved) < 1e-6);  // measured 2.8e-7 m: the tangential spring's stretch and cdt's jitter
      if (rocking) {
        // held elastically: friction m g sin(theta) at the arm c = R - delta/2 is
        // a torque below the cap, which turns the sphere by torque / kr
        const double kt = ref_kn(s, r, m, true) * s.kt_ratio, kr = kt * r * r;
        const double turned = (r - 0.5 * rest) * m * g * std::sin(theta) / kr;
        const double mean = phi_sum / double(n_avg);
        INFO("turned " << mean << " rad on average (torque / kr: " << turned << ")");
        CHECK(std::fabs(mean) == Approx(turned).epsilon(0.02));
      }
    } else {
      // over 0.28 mm of a 0.1 m radius the slope changes by 0.16 degrees
      CHECK(moved == Approx(expected).epsilon(0.01));
    }
  }
}

// epsd2 on a sphere resting on a flat (the cylinder's bottom; it rolls along
// the axis, where the wall is straight), Hooke with kt constant and no
// tangential damping, in the elastic range of both springs: a linear system
// in the axial shift u and the rolling angle phi,
//   m u'' = -kt (u - c phi),   I phi'' = c kt (u - c phi) - kr phi,
// c = R - delta/2 the contact arm, kr = kt R^2 (R* = R against a wall). From
// a spin w0 at rest, w(t) = sum over the two modes k of a_k cos(omega_k t),
// which the test checks against the run over several periods of both.
TEMPLATE_LIST_TEST_CASE("epsd2: a resting sphere rocks in the two normal modes of its tangential and rolling springs",
                        "[physics][rolling]", EnabledBackends) {
  const double mu_r = 0.5, g = 9.81, r = 0.001, w0 = 0.05;
  // the largest gap between the run's spin and the exact one over four slow periods
  const auto run = [&](double dt, double& fast) {
    const Scene s = make_scene({"gravity.g=9.81", "material.rolling=\"epsd2\"", "material.rolling_friction=" + num(mu_r),
                                "material.tangential_damping=false", "time.dt=" + num(dt)});
    const double m = sphere_mass(s, kSmall), big_r = s.cyl_radius(), inertia = 0.4 * m * r * r;
    const double kn = ref_kn(s, r, m, true), kt = kn * s.kt_ratio, rest = m * g / kn, c = r - 0.5 * rest;
    const double kr = kt * r * r;
    // modes: det(K - omega^2 M) = 0, K = [[kt, -kt c], [-kt c, kt c^2 + kr]], M = diag(m, I)
    const double k11 = kt, k12 = -kt * c, k22 = kt * c * c + kr;
    const double qa = m * inertia, qb = -(k11 * inertia + k22 * m), qc = k11 * k22 - k12 * k12;
    const double root = std::sqrt(qb * qb - 4 * qa * qc);
    const double om2[2] = {(-qb - root) / (2 * qa), (-qb + root) / (2 * qa)};
    // mode shapes (u, phi) = (-k12, k11 - omega^2 m), M-normalised; a_k: its share of (0, w0)
    double amp[2], om[2];
    for (int k = 0; k < 2; ++k) {
      const double eu = -k12, ep = k11 - om2[k] * m, norm = std::sqrt(m * eu * eu + inertia * ep * ep);
      amp[k] = (inertia * (ep / norm) * w0) * (ep / norm);
      om[k] = std::sqrt(om2[k]);
    }
    REQUIRE(amp[0] + amp[1] == Approx(w0).epsilon(1e-12));
    REQUIRE(amp[0] > 0.05 * w0);  // both modes take part
    // both springs stay elastic: the peak rolling torque below mu_r m g R, the tangential force below mu m g
    REQUIRE(kr * w0 / om[0] < 0.5 * mu_r * m * g * r);
    REQUIRE(kt * c * w0 / om[0] < 0.5 * s.wall_friction * m * g);
    const HostParticles hp = make_particles(s, {{kSmall, {0.05, 0, -(big_r - r + rest)}, {0, 0, 0}, {0, w0, 0}}});
    Simulation<double, TestType> sim(s, hp);
    const double t_end = 4 * 2 * M_PI / om[0];
    double worst = 0;
    while (sim.time() < t_end) {
      sim.step();
      const double t = sim.time();
      const double expected = amp[0] * std::cos(om[0] * t) + amp[1] * std::cos(om[1] * t);
      worst = std::max(worst, std::fabs(sim.particles_by_gid().w[1] - expected));
    }
    INFO("dt " << dt << ": modes " << om[0] / (2 * M_PI) << " and " << om[1] / (2 * M_PI) << " Hz, amplitudes "
               << amp[0] << ", " << amp[1] << "; worst |w - w_exact| " << worst);
    fast = om[1];
    return worst;
  };
  double fast = 0;
  const double coarse = run(5e-7, fast), fine = run(2.5e-7, fast);
  INFO("worst |w - w_exact| / w0: " << coarse / w0 << " at dt = 5e-7, " << fine / w0 << " at 2.5e-7 (omega_fast dt = "
                                    << fast * 2.5e-7 << ")");
  // The springs' increments use the spins of the step's start, so the gap is
  // first order in dt: it halves with dt (measured 1.9 % and 0.91 % of w0,
  // about omega_fast dt), and a wrong kr or arm would leave a gap that does not.
  CHECK(fine < 0.6 * coarse);
  CHECK(fine < 1.5 * fast * 2.5e-7 * w0);
}
