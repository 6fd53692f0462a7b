// The Hertz law (material.law = "hertz", docs/model.md section 2b): its
// force against the overlap, head-on impacts (contact time, largest overlap,
// restitution at several speeds) and the oblique-impact benchmark of Chung &
// Ooi (Granular Matter 13, 643-656, 2011) in its tests 1-8, each through the
// whole pipeline on every enabled backend, against the analytic results,
// written out here independently of the kernels. A sphere meets a plane at
// the bottom of a wide cylinder (its contact is a plane's, R* = R_i,
// m* = m_i), moving along the axis, which is straight.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <fstream>
#include <functional>
#include <iomanip>
#include <memory>
#include <regex>

#include "helpers.hpp"
#include "scene/contact_params.hpp"

using namespace tumbler;
using namespace tumbler::test;

namespace {

// Chung & Ooi, Table 1
struct Material {
  const char* name;
  double E, nu, rho;
};
constexpr Material kGlass{"glass", 4.8e10, 0.20, 2800}, kLimestone{"limestone", 2.0e10, 0.25, 2500};
constexpr Material kAlAlloy{"Al alloy", 7.0e10, 0.33, 2700}, kMgAlloy{"Mg alloy", 4.0e10, 0.35, 1800};
constexpr Material kAlOxide{"Al oxide", 3.8e11, 0.23, 4000}, kCastIron{"cast iron", 1.0e11, 0.25, 7000};
constexpr Material kSteel{"steel", 2.08e11, 0.30, 7850}, kPolyethylene{"polyethylene", 1.0e9, 0.40, 1400};
constexpr Material kNylon{"nylon", 2.5e9, 0.40, 1000}, kCopper{"copper", 1.2e11, 0.35, 8900};
// a rigid plane: the stiffest wall a scene may name (E / E_wall <= 0.04 here;
// the references below use the same mixing)
constexpr double kRigidWallE = 1e13;

double y_star(double e1, double nu1, double e2, double nu2) { return 1 / ((1 - nu1 * nu1) / e1 + (1 - nu2 * nu2) / e2); }
double mass_of(const Material& mat, double r) { return mat.rho * 4.0 / 3.0 * M_PI * r * r * r; }
double y_on_rigid(const Material& mat) { return y_star(mat.E, mat.nu, kRigidWallE, mat.nu); }
// elastic Hertz impact at relative speed v: 2.868 (m*^2 / (R* Y*^2 v))^(1/5), the
// constant 2 x 1.4716 (15/16)^(2/5) from integrating the energy equation
double hertz_contact_time(double r, double m, double y, double v) {
  return 2.8683 * std::pow(m * m / (r * y * y * v), 0.2);
}
double hertz_max_overlap(double r, double m, double y, double v) {
  return std::pow(15 * m * v * v / (16 * y * std::sqrt(r)), 0.4);
}

// A scene of one species ("small") of diameter d and the given material; the
// wall rigid unless named; a cylinder of diameter big_d; dt.
Scene hertz_scene(const Material& mat, double d, double big_d, double dt, double e, double mu,
                  const std::vector<std::string>& more = {}) {
  std::vector<std::string> o = {"material.law=\"hertz\"",
                                "species.small.diameter=" + num(d),
                                "species.large.diameter=" + num(d),
                                "species.small.density=" + num(mat.rho),
                                "species.large.density=" + num(mat.rho),
                                "material.youngs_modulus=" + num(mat.E),
                                "material.poisson_ratio=" + num(mat.nu),
                                "material.wall_youngs_modulus=" + num(kRigidWallE),
                                "material.restitution=" + num(e),
                                "material.friction=" + num(mu),
                                "tumbler.diameter=" + num(big_d),
                                "tumbler.length=" + num(std::max(1e-3, 10 * d)),
                                "neighbor.skin=" + num(0.25 * d),
                                "time.dt=" + num(dt),
                                "time.duration=" + num(1e6 * dt)};
  for (const auto& m : more) o.push_back(m);
  return make_scene(o);
}

struct Impact {
  HostParticles after;
  double contact_time = 0;  // time with any overlap
  double max_overlap = 0;
};

// Run until the bodies have touched and separated again, measuring the
// overlap from the positions after every step; on_step, if given, sees the
// particles, the overlap and the time after each step.
using StepObserver = std::function<void(const HostParticles&, double overlap, double t)>;
template <class Space>
Impact collide(const Scene& s, const HostParticles& hp, long max_steps = 200000, const StepObserver& on_step = {}) {
  Simulation<double, Space> sim(s, hp);
  const double big_r = s.cyl_radius();
  auto overlap = [&](const HostParticles& p) {
    double worst = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      worst = std::max(worst, std::hypot(p.x[3 * i + 1], p.x[3 * i + 2]) + p.radius[i] - big_r);
      for (std::size_t j = i + 1; j < p.size(); ++j) {
        const double dx = p.x[3 * i] - p.x[3 * j], dy = p.x[3 * i + 1] - p.x[3 * j + 1], dz = p.x[3 * i + 2] - p.x[3 * j + 2];
        worst = std::max(worst, p.radius[i] + p.radius[j] - std::sqrt(dx * dx + dy * dy + dz * dz));
      }
    }
    return worst;
  };
  Impact out;
  bool started = false;
  long n_touch = 0;
  for (long k = 0; k < max_steps; ++k) {
    sim.step();
    const HostParticles now = sim.particles_by_gid();
    const double d = overlap(now);
    if (on_step) on_step(now, d, sim.time());
    if (d > 0) { started = true; ++n_touch; out.max_overlap = std::max(out.max_overlap, d); }
    if (started && d <= 0) break;
  }
  REQUIRE(started);
  out.after = sim.particles_by_gid();
  out.contact_time = double(n_touch) * s.dt;
  return out;
}

// A sphere of radius r at the bottom of the cylinder, gap above the wall,
// moving at (u along the axis, 0, -v_n) with spin w_y.
HostParticles on_floor(const Scene& s, double r, double u, double v_n, double gap, double w_y = 0) {
  return make_particles(s, {{kSmall, {0.5 * s.length, 0, -(s.cyl_radius() - r - gap)}, {u, 0, -v_n}, {0, w_y, 0}}});
}

}  // namespace

TEST_CASE("Hertz law: F_n = 4/3 Y* sqrt(R*) delta^(3/2), kt = 8 G* sqrt(R* delta), LIGGGHTS damping", "[law][hertz]") {
  ContactCoeffs<double> c;
  c.y_eff = 2.5e10;
  c.g_eff = 1.1e10;
  c.mu = 0.3;
  const double r_eff = 0.005, m_eff = 0.006;
  for (const double delta : {1e-9, 1e-7, 1e-5, 2e-4}) {
    const Stiffness<double> k = HertzNormal::stiffness(c, r_eff, m_eff, delta);
    CHECK(k.kn * delta == Approx(4.0 / 3.0 * c.y_eff * std::sqrt(r_eff) * std::pow(delta, 1.5)).epsilon(1e-14));
    CHECK(k.kt == Approx(8 * c.g_eff * std::sqrt(r_eff * delta)).epsilon(1e-14));
    CHECK(k.gamma_n == 0.0);  // e = 1
    const ContactKinematics<double> q{delta, {0, 0, 1}, {0, 0, -1.0}, 0.01, {0, 0, 0}, 0.01, {0, 0, 0}};
    const auto r = contact_force<HertzNormal, true>(c, r_eff, m_eff, q, 1e-8, Vec3<double>{0, 0, 0});
    CHECK(r.force_i.z == Approx(4.0 / 3.0 * c.y_eff * std::sqrt(r_eff) * std::pow(delta, 1.5)).epsilon(1e-14));
  }
  // damping: e = 0.5 -> beta = ln e / sqrt(ln^2 e + pi^2), gamma = -2 sqrt(5/6) beta sqrt(S m*)
  const Scene s = make_scene({"material.law=\"hertz\"", "material.restitution=0.5"});
  const ContactCoeffs<double> t = make_contact_table<double>(s).pair[0][0];
  const double beta = std::log(0.5) / std::sqrt(std::log(0.5) * std::log(0.5) + M_PI * M_PI);
  const double delta = 1e-5;
  const Stiffness<double> k = HertzNormal::stiffness(t, r_eff, m_eff, delta);
  const double y = y_star(1e7, 0.3, 1e7, 0.3), g = 1 / (4 * (2 - 0.3) * (1 + 0.3) / 1e7);
  CHECK(t.y_eff == Approx(y).epsilon(1e-14));
  CHECK(t.g_eff == Approx(g).epsilon(1e-14));
  CHECK(k.gamma_n == Approx(-2 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(2 * y * std::sqrt(r_eff * delta) * m_eff)).epsilon(1e-13));
  CHECK(k.gamma_t == Approx(-2 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(8 * g * std::sqrt(r_eff * delta) * m_eff)).epsilon(1e-13));
  // the Coulomb cap on the elastic part, as for Hooke: s follows the cap
  const ContactKinematics<double> q{delta, {0, 0, 1}, {1.0, 0, 0}, 0.001, {0, 0, 0}, 0.001, {0, 0, 0}};
  const auto r = contact_force<HertzNormal, true>(t, r_eff, m_eff, q, 1e-6, Vec3<double>{1e-3, 0, 0});
  CHECK(std::fabs(r.force_i.x) == Approx(t.mu * std::fabs(r.force_i.z)).epsilon(1e-13));
  CHECK(r.history.x == Approx(-r.force_i.x / k.kt).epsilon(1e-13));
}

TEMPLATE_LIST_TEST_CASE("Chung & Ooi test 1: equal spheres head-on, e = 1: contact time and largest overlap",
                        "[physics][hertz][chung-ooi]", EnabledBackends) {
  for (const Material& mat : {kGlass, kLimestone}) {
    const double r = 0.01, m = mass_of(mat, r);
    const double y = y_star(mat.E, mat.nu, mat.E, mat.nu), r_eff = r / 2, m_eff = m / 2;
    for (const double speed : {0.5, 10.0}) {  // each sphere's; relative speed 2 x
      const double t_c = hertz_contact_time(r_eff, m_eff, y, 2 * speed);
      const Scene s = hertz_scene(mat, 2 * r, 1.0, t_c / 2000, 1.0, 0.0);
      const double xc = 0.5 * s.length, gap = 1e-4 * hertz_max_overlap(r_eff, m_eff, y, 2 * speed);
      const HostParticles hp = make_particles(s, {{kSmall, {xc - r - gap, 0, 0}, {speed, 0, 0}, {0, 0, 0}},
                                                  {kSmall, {xc + r + gap, 0, 0}, {-speed, 0, 0}, {0, 0, 0}}});
      const Impact o = collide<TestType>(s, hp);
      INFO(mat.name << " at +-" << speed << " m/s: t_c " << o.contact_time << " s (Hertz " << t_c << "), delta_max "
                    << o.max_overlap << " m (Hertz " << hertz_max_overlap(r_eff, m_eff, y, 2 * speed) << ")");
      // counted in whole steps: within 2 steps of 2000
      CHECK(o.contact_time == Approx(t_c).epsilon(0.001));
      // sampled at the steps: the peak is flat (second order), so far below dt's share
      CHECK(o.max_overlap == Approx(hertz_max_overlap(r_eff, m_eff, y, 2 * speed)).epsilon(1e-4));
      CHECK(-o.after.v[0] / speed == Approx(1.0).margin(1e-4));  // e = 1: elastic
      CHECK(o.after.v[3] / speed == Approx(1.0).margin(1e-4));
    }
  }
}

TEMPLATE_LIST_TEST_CASE("Chung & Ooi test 2: sphere on a rigid plane, e = 1: contact time and largest overlap",
                        "[physics][hertz][chung-ooi]", EnabledBackends) {
  for (const Material& mat : {kAlAlloy, kMgAlloy}) {
    const double r = 0.1, m = mass_of(mat, r), v = 0.2;
    const double y = y_on_rigid(mat);
    const double t_c = hertz_contact_time(r, m, y, v);
    const Scene s = hertz_scene(mat, 2 * r, 4.0, t_c / 2000, 1.0, 0.0, {"material.wall_poisson_ratio=" + num(mat.nu)});
    const Impact o = collide<TestType>(s, on_floor(s, r, 0, v, 1e-4 * hertz_max_overlap(r, m, y, v)));
    INFO(mat.name << ": t_c " << o.contact_time << " s (Hertz " << t_c << ")");
    CHECK(o.contact_time == Approx(t_c).epsilon(0.001));
    CHECK(o.max_overlap == Approx(hertz_max_overlap(r, m, y, v)).epsilon(1e-4));
    CHECK(o.after.v[2] / v == Approx(1.0).margin(1e-4));
  }
}

// With gamma_n = -2 sqrt(5/6) beta sqrt(Sn m*) (damping proportional to
// delta^(1/4)) the equation of an impact, in units of the largest elastic
// overlap and its time, has no speed left in it, so the restitution depends
// on beta alone; integrating it (RK4, until the overlap is 0 again, as the
// contact ends in LIGGGHTS and here) gives back the input e to 2e-8 for
// 0.2 <= e <= 1 (docs/model.md section 2b). A contact ended where F_n first
// reaches 0 would give 0.325, 0.550, 0.873 for e = 0.2, 0.5, 0.87.
TEMPLATE_LIST_TEST_CASE("Chung & Ooi test 3: restitution of a sphere on a plane equals the input e at every speed",
                        "[physics][hertz][chung-ooi][restitution]", EnabledBackends) {
  for (const Material& mat : {kAlOxide, kCastIron}) {
    const double r = 0.0025, m = mass_of(mat, r);
    const double y = y_on_rigid(mat);
    for (const double e : {0.2, 0.5, 0.8, 1.0}) {
      for (const double v : {0.39, 3.9, 39.0}) {
        if (e != 0.5 && v != 3.9) continue;  // the speed scan at one e keeps the suite short
        const double t_c = hertz_contact_time(r, m, y, v);
        const Scene s = hertz_scene(mat, 2 * r, 0.2, t_c / 1000, e, 0.0, {"material.wall_poisson_ratio=" + num(mat.nu)});
        const Impact o = collide<TestType>(s, on_floor(s, r, 0, v, 1e-4 * hertz_max_overlap(r, m, y, v)));
        const double e_out = o.after.v[2] / v;
        INFO(mat.name << ", e " << e << ", " << v << " m/s: e_out " << e_out);
        // velocity Verlet at t_c / 1000: within 0.1 % (measured 2e-4 at e = 0.2)
        CHECK(e_out == Approx(e).epsilon(1e-3));
      }
    }
  }
}

// The friction's arm is R - delta/2 (as in LIGGGHTS), so the angular impulse
// falls short of mu J_n R by mu J_n <delta>/2, where <delta> = 0.8176
// delta_max is the overlap averaged over an elastic Hertz impact weighted by
// F_n (int x^(5/2) / sqrt(1 - x^(5/2)) over int x^(3/2) / sqrt(1 - x^(5/2)),
// x = delta / delta_max): 1.1 % for the polyethylene sphere of test 5.
constexpr double kMeanArmOverlap = 0.8176;

// Gross sliding, sphere on a plane (impulse ratio mu, e the normal
// restitution): tangential restitution e_t = 1 - mu (1 + e) cot(theta), spin
// omega R = (5/2) mu (1 + e) v cos(theta), contact-point rebound angle
// tan(psi2) = (tan(theta) - 3.5 mu (1 + e)) / e, all beyond the sliding limit
// tan(theta) >= 3.5 mu (1 + e) (here 32.5 degrees).
TEMPLATE_LIST_TEST_CASE("Chung & Ooi test 4: oblique impacts beyond the sliding limit follow Coulomb's impulse",
                        "[physics][hertz][chung-ooi][friction]", EnabledBackends) {
  const double mu = 0.092, e = 0.98, v = 3.9, r = 0.0025;
  for (const Material& mat : {kAlOxide, kAlAlloy}) {
    const double m = mass_of(mat, r);
    const double y = y_on_rigid(mat);
    for (const double theta_deg : {40.0, 55.0, 70.0, 85.0}) {
      const double theta = theta_deg * M_PI / 180, v_n = v * std::cos(theta), v_t = v * std::sin(theta);
      const double t_c = hertz_contact_time(r, m, y, v_n);
      const Scene s = hertz_scene(mat, 2 * r, 0.2, t_c / 1000, e, mu, {"material.wall_poisson_ratio=" + num(mat.nu)});
      const Impact o = collide<TestType>(s, on_floor(s, r, v_t, v_n, 1e-4 * hertz_max_overlap(r, m, y, v_n)));
      const double e_t = o.after.v[0] / v_t, spin = o.after.w[1] * r / v;
      const double tan_psi2 = (o.after.v[0] - r * o.after.w[1]) / o.after.v[2];  // contact point at -r z
      INFO(mat.name << " at " << theta_deg << " deg: e_t " << e_t << " (" << 1 - mu * (1 + e) / std::tan(theta)
                    << "), omega R / v " << spin << " (" << 2.5 * mu * (1 + e) * std::cos(theta) << "), tan psi2 "
                    << tan_psi2 << " (" << (std::tan(theta) - 3.5 * mu * (1 + e)) / e << ")");
      CHECK(o.after.v[2] / v_n == Approx(e).epsilon(1e-3));
      // the tangential impulse is mu times the normal one to 0.2 % (the cap uses
      // |F_n| through the short attractive tail); the arm R - delta/2 is within 0.1 % of R
      CHECK(e_t == Approx(1 - mu * (1 + e) / std::tan(theta)).epsilon(0.002));
      const double arm = 1 - kMeanArmOverlap * hertz_max_overlap(r, m, y, v_n) / (2 * r);
      CHECK(spin == Approx(2.5 * mu * (1 + e) * std::cos(theta) * arm).epsilon(0.005));
      CHECK(tan_psi2 == Approx((std::tan(theta) - 3.5 * mu * (1 + e)) / e).epsilon(0.005));
    }
  }
}


// e = 1, mu = 0.3, v_n = 5 m/s, R = 10 um; Psi1 = v_t / (mu v_n). Beyond the
// sliding limit Psi1 >= 7 the contact point leaves at Psi2 = Psi1 - 7 and
// R omega / (mu v_n) = 5 (here +y for motion along +x), less the arm's
// shortfall above.
TEMPLATE_LIST_TEST_CASE("Chung & Ooi test 5: normalised rebound angle and spin beyond the sliding limit",
                        "[physics][hertz][chung-ooi][friction]", EnabledBackends) {
  const double mu = 0.3, v_n = 5.0, r = 1e-5;
  for (const Material& mat : {kSteel, kPolyethylene}) {
    const double m = mass_of(mat, r);
    const double y = y_on_rigid(mat);
    const double t_c = hertz_contact_time(r, m, y, v_n);
    for (const double psi1 : {8.0, 10.0, 14.0}) {
      const Scene s = hertz_scene(mat, 2 * r, 0.002, t_c / 1000, 1.0, mu, {"material.wall_poisson_ratio=" + num(mat.nu)});
      const Impact o = collide<TestType>(s, on_floor(s, r, psi1 * mu * v_n, v_n, 1e-4 * hertz_max_overlap(r, m, y, v_n)));
      const double psi2 = (o.after.v[0] - r * o.after.w[1]) / (mu * v_n), spin = r * o.after.w[1] / (mu * v_n);
      const double arm = 1 - kMeanArmOverlap * hertz_max_overlap(r, m, y, v_n) / (2 * r);
      INFO(mat.name << ", Psi1 " << psi1 << ": Psi2 " << psi2 << ", R omega / (mu v_n) " << spin << "; arm / R " << arm);
      CHECK(psi2 == Approx(psi1 - 2 - 5 * arm).margin(0.002));
      CHECK(spin == Approx(5.0 * arm).epsilon(2e-4));
    }
  }
}

// The friction cap is mu |F_n|, and F_n turns attractive near the end of a
// damped contact, so the tangential impulse of a sliding contact is mu
// int |F_n| dt, more than mu (1 + e) m v_n. Their ratio depends on e alone
// (the damped Hertz equation has no speed in it); RK4 on
// x'' = -(4/3) x^(3/2) - sqrt(2) eta x^(1/4) x', x(0) = 0, x'(0) = 1,
// eta = -2 sqrt(5/6) beta, until x = 0 again: 1.0670 at e = 0.5.
double abs_impulse_ratio(double e) {
  const double l = std::log(e), eta = -2 * std::sqrt(5.0 / 6.0) * l / std::sqrt(l * l + M_PI * M_PI);
  const auto acc = [&](double x, double v) { x = std::max(x, 0.0); return -4.0 / 3.0 * std::pow(x, 1.5) - std::sqrt(2.0) * eta * std::pow(x, 0.25) * v; };
  double x = 0, v = 1, t = 0, impulse = 0, abs_impulse = 0;
  const double h = 1e-5;
  while (t < 0.1 || x > 0) {
    const double k1x = v, k1v = acc(x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = acc(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = acc(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = acc(x + h * k3x, v + h * k3v);
    const double dv = h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    impulse -= dv;  // the force on the body is its acceleration
    abs_impulse += std::fabs(dv);
    x += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    v += dv;
    t += h;
  }
  return abs_impulse / impulse;
}

// A spinning sphere dropped on a plane (v_n = 0.2 m/s, e = 0.5, mu = 0.4,
// R = 0.1 m): its contact point slides at omega0 R along -x (spin about +y),
// so beyond the sliding limit omega0 R >= 3.5 mu (1 + e) v_n (4.2 rad/s
// here) the sphere leaves with v_x = mu (1 + e) v_n and
// omega R = omega0 R - (5/2) mu (1 + e) v_n, times abs_impulse_ratio(e)
// without tangential damping. With it (LIGGGHTS' default) the Coulomb test
// sees only kt s, and at the start of this contact, while kt s is small,
// -kt s - gamma_t v_t exceeds the cap by far (a slip of 1-2 m/s): the
// impulse comes out 17 % above mu (1 + e) m v_n, 10 % above mu int |F_n| dt.
TEMPLATE_LIST_TEST_CASE("Chung & Ooi test 6: a spinning sphere on a plane beyond the sliding limit",
                        "[physics][hertz][chung-ooi][friction]", EnabledBackends) {
  const double mu = 0.4, e = 0.5, v_n = 0.2, r = 0.1;
  for (const Material& mat : {kAlAlloy, kNylon}) {
    const double m = mass_of(mat, r);
    const double y = y_on_rigid(mat);
    const double t_c = hertz_contact_time(r, m, y, v_n);
    const double arm = 1 - kMeanArmOverlap * hertz_max_overlap(r, m, y, v_n) / (2 * r);
    const double tail = abs_impulse_ratio(e);
    for (const double omega0 : {10.0, 21.0}) {
      for (const bool damping : {false, true}) {
        const Scene s = hertz_scene(mat, 2 * r, 4.0, t_c / 1000, e, mu,
                                    {"material.wall_poisson_ratio=" + num(mat.nu),
                                     std::string("material.tangential_damping=") + (damping ? "true" : "false")});
        const Impact o = collide<TestType>(s, on_floor(s, r, 0, v_n, 1e-4 * hertz_max_overlap(r, m, y, v_n), omega0));
        const double j_t = mu * (1 + e) * v_n * tail;  // per unit mass
        INFO(mat.name << ", omega0 " << omega0 << ", tangential damping " << damping << ": v_x " << o.after.v[0] << " ("
                      << j_t << "), omega R " << o.after.w[1] * r << " (" << omega0 * r - 2.5 * j_t * arm << ")");
        CHECK(o.after.v[2] / v_n == Approx(e).epsilon(1e-3));
        if (!damping) {
          // where F_n changes sign the cap passes through zero and the spring must
          // stretch again before it slides: 0.41 % less impulse at omega0 = 10, 0.18 % at 21
          CHECK(o.after.v[0] == Approx(j_t).epsilon(0.006));
          CHECK(o.after.w[1] * r == Approx(omega0 * r - 2.5 * j_t * arm).epsilon(0.006));
        } else {
          CHECK(o.after.v[0] > 1.05 * j_t);
          CHECK(o.after.v[0] < 1.25 * j_t);
        }
      }
    }
  }
}

// Test 6 between two equal spheres: a (spin omega0 about +z) hits b (at rest)
// at v_n along +x; a's contact point slides along +y at omega0 R. Normal
// impulse J_n = (1 + e) m v_n / 2; beyond the sliding limit (the same
// omega0 R >= 3.5 mu (1 + e) v_n) the tangential one is mu J_n (times
// abs_impulse_ratio(e); without tangential damping, see test 6): a leaves
// with v_y = -mu J_n / m, b with +mu J_n / m, and both spins change by
// -mu J_n R / I = -(5/4) mu (1 + e) v_n / R about z.
TEMPLATE_LIST_TEST_CASE("Chung & Ooi test 7: two equal spheres, one spinning, beyond the sliding limit",
                        "[physics][hertz][chung-ooi][friction]", EnabledBackends) {
  const double mu = 0.4, e = 0.5, v_n = 0.2, r = 0.1;
  for (const Material& mat : {kAlAlloy, kCopper}) {
    const double m = mass_of(mat, r);
    const double y = y_star(mat.E, mat.nu, mat.E, mat.nu), r_eff = r / 2, m_eff = m / 2;
    const double t_c = hertz_contact_time(r_eff, m_eff, y, v_n);
    const double arm = 1 - kMeanArmOverlap * hertz_max_overlap(r_eff, m_eff, y, v_n) / (2 * r);
    for (const double omega0 : {10.0, 21.0}) {
      const Scene s = hertz_scene(mat, 2 * r, 4.0, t_c / 1000, e, mu, {"material.tangential_damping=false"});
      const double xc = 0.5 * s.length, gap = 1e-4 * hertz_max_overlap(r_eff, m_eff, y, v_n);
      const HostParticles hp = make_particles(s, {{kSmall, {xc - r - gap, 0, 0}, {v_n, 0, 0}, {0, 0, omega0}},
                                                  {kSmall, {xc + r + gap, 0, 0}, {0, 0, 0}, {0, 0, 0}}});
      const Impact o = collide<TestType>(s, hp);
      const double tail = abs_impulse_ratio(e);
      const double dv_t = mu * (1 + e) * v_n / 2 * tail, dw = 1.25 * mu * (1 + e) * v_n / r * arm * tail;
      INFO(mat.name << ", omega0 " << omega0 << ": v_y " << o.after.v[1] << ", " << o.after.v[4] << " (-+" << dv_t
                    << "); omega_z " << o.after.w[2] << ", " << o.after.w[5] << " (" << omega0 - dw << ", " << -dw << ")");
      CHECK(o.after.v[0] / v_n == Approx((1 - e) / 2).epsilon(2e-3));
      CHECK(o.after.v[3] / v_n == Approx((1 + e) / 2).epsilon(1e-3));
      // the re-stretch where F_n changes sign, as in test 6: 0.4 % at omega0 = 10
      CHECK(o.after.v[1] == Approx(-dv_t).epsilon(0.006));
      CHECK(o.after.v[4] == Approx(dv_t).epsilon(0.006));
      CHECK(o.after.w[2] == Approx(omega0 - dw).epsilon(0.002));
      CHECK(o.after.w[5] == Approx(-dw).epsilon(0.006));
    }
  }
}

// Chung & Ooi test 8's pair (its case B, one material): a sphere of
// R1 = 0.1 m spinning at omega0 about z, moving at v_n along +x onto a sphere
// of R2 = 0.5 m at rest, 1000 times denser; R*, m*, the largest overlap of
// the impact, and the scene at t_c / 1000.
struct HeavyPair {
  Scene scene;
  HostParticles hp;
  double m1, m2, r_eff, m_eff, d_max;
};
constexpr double kTest8R1 = 0.1, kTest8R2 = 0.5;
HeavyPair heavy_pair(const Material& mat, double omega0, double e, double mu, double v_n) {
  const double r1 = kTest8R1, r2 = kTest8R2;
  HeavyPair h;
  h.m1 = mass_of(mat, r1);
  h.m2 = 1000 * mat.rho * 4.0 / 3.0 * M_PI * r2 * r2 * r2;
  const double y = y_star(mat.E, mat.nu, mat.E, mat.nu);
  h.r_eff = r1 * r2 / (r1 + r2);
  h.m_eff = h.m1 * h.m2 / (h.m1 + h.m2);
  h.d_max = hertz_max_overlap(h.r_eff, h.m_eff, y, v_n);
  h.scene = hertz_scene(mat, 2 * r1, 4.0, hertz_contact_time(h.r_eff, h.m_eff, y, v_n) / 1000, e, mu,
                        {"material.tangential_damping=false", "species.large.diameter=" + num(2 * r2),
                         "species.large.density=" + num(1000 * mat.rho), "tumbler.length=5.0", "neighbor.skin=0.05"});
  const double xc = 0.5 * h.scene.length, gap = 1e-4 * h.d_max;
  h.hp = make_particles(h.scene, {{kSmall, {xc - r1 - gap, 0, 0}, {v_n, 0, 0}, {0, 0, omega0}},
                                  {kLarge, {xc + r2 + gap, 0, 0}, {0, 0, 0}, {0, 0, 0}}});
  return h;
}

// Test 8 (its case B, one material): a sphere of R = 0.1 m spinning at
// omega0 about z hits, at v_n along +x, a sphere of 0.5 m at rest that is
// 1000 times denser (125000 times heavier): nearly a plane, but with
// R* = R1 R2 / (R1 + R2) and m* = m1 m2 / (m1 + m2). Normal impulse
// J_n = (1 + e) m* v_n; beyond the sliding limit the tangential one is mu J_n
// (times abs_impulse_ratio(e), as in test 6); each sphere's spin changes by
// J_t c / I with its own arm c = R - delta/2.
TEMPLATE_LIST_TEST_CASE("Chung & Ooi test 8: a small spinning sphere against a large heavy one, beyond the sliding limit",
                        "[physics][hertz][chung-ooi][friction]", EnabledBackends) {
  const double mu = 0.4, e = 0.5, v_n = 0.2, r1 = kTest8R1, r2 = kTest8R2;
  for (const Material& mat : {kAlAlloy, kNylon}) {
    const double tail = abs_impulse_ratio(e);
    for (const double omega0 : {10.0, 21.0}) {
      const HeavyPair h = heavy_pair(mat, omega0, e, mu, v_n);
      const double m1 = h.m1, m2 = h.m2, m_eff = h.m_eff, d_max = h.d_max;
      REQUIRE(h.hp.mass[1] / h.hp.mass[0] == Approx(m2 / m1).epsilon(1e-12));
      const Impact o = collide<TestType>(h.scene, h.hp);
      const double j_n = (1 + e) * m_eff * v_n, j_t = mu * j_n * tail;
      const double arm1 = r1 - kMeanArmOverlap * d_max / 2, arm2 = r2 - kMeanArmOverlap * d_max / 2;
      const double dw1 = j_t * arm1 / (0.4 * m1 * r1 * r1), dw2 = j_t * arm2 / (0.4 * m2 * r2 * r2);
      INFO(mat.name << ", omega0 " << omega0 << ": v_y " << o.after.v[1] << " (" << -j_t / m1 << "); omega_z "
                    << o.after.w[2] << ", " << o.after.w[5] << " (" << omega0 - dw1 << ", " << -dw2 << ")");
      CHECK(o.after.v[0] == Approx(v_n - j_n / m1).epsilon(2e-3));
      CHECK(o.after.v[3] == Approx(j_n / m2).epsilon(2e-3));
      // the re-stretch where F_n changes sign, as in tests 6 and 7
      CHECK(o.after.v[1] == Approx(-j_t / m1).epsilon(0.006));
      CHECK(o.after.v[4] == Approx(j_t / m2).epsilon(0.006));
      CHECK(o.after.w[2] == Approx(omega0 - dw1).epsilon(0.002));
      CHECK(o.after.w[5] == Approx(-dw2).epsilon(0.006));
    }
  }
}

TEST_CASE("Hertz scenes: check's constants, the Rayleigh time bound on dt, and keys Hertz does not take",
          "[constants][hertz][guards]") {
  const Scene s = make_scene({"material.law=\"hertz\""});
  const DerivedConstants c = derive_constants(s);
  REQUIRE(c.hertz);
  // Rayleigh time of the 2 mm sphere: pi R sqrt(rho / G) / (0.1631 nu + 0.8766)
  const double g = 1e7 / (2 * 1.3), t_r = M_PI * 0.001 * std::sqrt(1308 / g) / (0.1631 * 0.3 + 0.8766);
  CHECK(c.t_rayleigh_min == Approx(t_r).epsilon(1e-12));
  for (const auto& t : c.timings) {
    INFO(t.label);
    const double y = y_star(1e7, 0.3, 1e7, 0.3);
    CHECK(t.t_contact == Approx(hertz_contact_time(t.r_eff, t.m_eff, y, 1.0)).epsilon(1e-3));
    CHECK(t.delta_max == Approx(hertz_max_overlap(t.r_eff, t.m_eff, y, 1.0)).epsilon(1e-12));
  }
  CHECK_NOTHROW(check_time_step(s, c));
  const Scene big = make_scene({"material.law=\"hertz\"", "time.dt=" + num(0.25 * t_r)});
  CHECK_THROWS_WITH(check_time_step(big, derive_constants(big)),
                    Catch::Contains("time.dt") && Catch::Contains("Rayleigh time"));
  CHECK_THROWS_WITH(make_scene({"material.law=\"hertz\"", "material.kt_ratio=0.5"}),
                    Catch::Contains("material.kt_ratio") && Catch::Contains("hooke"));
  CHECK_THROWS_WITH(make_scene({"material.law=\"herz\""}),
                    Catch::Contains("material.law") && Catch::Contains("did you mean 'hertz'"));
  // Hooke needs V; Hertz does not
  CHECK_NOTHROW(load_scene_from_string(
      std::regex_replace(base_scene_toml(), std::regex("characteristic_velocity = 1.0"), "law = \"hertz\""), "h.toml"));
  CHECK_THROWS_WITH(load_scene_from_string(std::regex_replace(base_scene_toml(), std::regex("characteristic_velocity = 1.0\n"), ""),
                                           "h.toml"),
                    Catch::Contains("material.characteristic_velocity") && Catch::Contains("hooke"));
}

// The curves behind the figures of docs/model.md (Hertz, Chung & Ooi): each
// test's parameter swept finely through collide() on the host backend, one
// CSV per test with the analytic value beside each simulated one, into
// $TUMBLER_CHUNG_OOI_DIR. Hidden: only `tumbler_tests "[.chung-ooi-curves]"`
// runs it (analysis/chung_ooi.py does), and it does nothing without the variable.
TEST_CASE("Chung & Ooi curves: tests 1-8 swept, simulated beside analytic, as CSV", "[.chung-ooi-curves]") {
  using Space = Kokkos::DefaultHostExecutionSpace;
  const char* dir_env = std::getenv("TUMBLER_CHUNG_OOI_DIR");
  if (!dir_env || !*dir_env) {
    WARN("TUMBLER_CHUNG_OOI_DIR is not set: no curves written");
    return;
  }
  const std::string dir = dir_env;
  auto open = [&](const std::string& name, const std::string& header) {
    auto f = std::make_unique<std::ofstream>(dir + "/" + name);
    REQUIRE(f->good());
    *f << std::setprecision(10) << header << "\n";
    return f;
  };

  // Tests 1 and 2: F_n against the overlap and the time over one elastic
  // impact. F_n from the velocity change of body 0 over each step (velocity
  // Verlet: the mean of the forces at its two ends), beside the law at the
  // two ends' overlaps and the exact Hertz impact at that time: in units of
  // delta_max and delta_max / v, x'' = -(5/4) x^(3/2), x(0) = 0, x'(0) = 1,
  // F / F_max = x^(3/2) (RK4).
  std::vector<double> hertz_x;  // x(tau) at tau = k h
  const double h_tau = 1e-4;
  {
    double x = 0, v = 1;
    const auto acc = [](double x) { return -1.25 * std::pow(std::max(x, 0.0), 1.5); };
    hertz_x.push_back(0);
    while (x >= 0 || hertz_x.size() < 10) {
      const double k1x = v, k1v = acc(x), k2x = v + 0.5 * h_tau * k1v, k2v = acc(x + 0.5 * h_tau * k1x);
      const double k3x = v + 0.5 * h_tau * k2v, k3v = acc(x + 0.5 * h_tau * k2x), k4x = v + h_tau * k3v, k4v = acc(x + h_tau * k3x);
      x += h_tau / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
      v += h_tau / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
      hertz_x.push_back(x);
    }
  }
  const auto hertz_x_at = [&](double tau) {
    const double k = tau / h_tau;
    const std::size_t i = std::size_t(std::max(0.0, k));
    if (i + 1 >= hertz_x.size()) return 0.0;
    return std::max(0.0, hertz_x[i] + (k - double(i)) * (hertz_x[i + 1] - hertz_x[i]));
  };
  // axis and sign: body 0's velocity component that the contact force pushes
  // back (+1: the force is along +axis)
  auto trace = [&](std::ofstream& f, const char* name, const Scene& s, const HostParticles& hp, double r_eff, double m0,
                   double y, double v_rel, int axis, double sign) {
    const double d_max = hertz_max_overlap(r_eff, m0 /* m* */, y, v_rel), t_c = hertz_contact_time(r_eff, m0, y, v_rel);
    const double f_max = 4.0 / 3.0 * y * std::sqrt(r_eff) * std::pow(d_max, 1.5);
    const double m_body = hp.mass[0];
    double prev_v = hp.v[axis], prev_d = -1, prev_t = 0, t0 = -1;
    long k = 0;
    collide<Space>(s, hp, 200000, [&](const HostParticles& p, double d, double t) {
      if (d > 0 && t0 < 0) t0 = t - d / v_rel;  // the touch, back along the approach
      if ((d > 0 || prev_d > 0) && (k++ % 10 == 0)) {
        const double f_sim = sign * m_body * (p.v[axis] - prev_v) / s.dt;
        const double law = [&](double a, double b) {
          const auto fl = [&](double z) { return z > 0 ? 4.0 / 3.0 * y * std::sqrt(r_eff) * std::pow(z, 1.5) : 0.0; };
          return 0.5 * (fl(a) + fl(b));
        }(prev_d, d);
        const double t_mid = 0.5 * (t + prev_t) - t0;
        f << name << "," << v_rel << "," << t_mid << "," << t_mid / t_c << "," << 0.5 * (std::max(prev_d, 0.0) + std::max(d, 0.0))
          << "," << 0.5 * (std::max(prev_d, 0.0) + std::max(d, 0.0)) / d_max << "," << f_sim << "," << law << ","
          << f_max * std::pow(hertz_x_at(t_mid * v_rel / d_max), 1.5) << "," << f_max << "\n";
      }
      prev_v = p.v[axis];
      prev_d = d;
      prev_t = t;
    });
  };
  const std::string trace_header = "material,v_rel,t,t_over_tc,delta,delta_over_dmax,Fn_sim,Fn_law,Fn_hertz_t,Fn_max";
  {
    auto f = open("chung_ooi_test1.csv", trace_header);
    for (const Material& mat : {kGlass, kLimestone}) {
      const double r = 0.01, m = mass_of(mat, r), speed = 0.5;
      const double y = y_star(mat.E, mat.nu, mat.E, mat.nu), r_eff = r / 2, m_eff = m / 2;
      const double t_c = hertz_contact_time(r_eff, m_eff, y, 2 * speed);
      const Scene s = hertz_scene(mat, 2 * r, 1.0, t_c / 2000, 1.0, 0.0);
      const double xc = 0.5 * s.length, gap = 1e-4 * hertz_max_overlap(r_eff, m_eff, y, 2 * speed);
      const HostParticles hp = make_particles(s, {{kSmall, {xc - r - gap, 0, 0}, {speed, 0, 0}, {0, 0, 0}},
                                                  {kSmall, {xc + r + gap, 0, 0}, {-speed, 0, 0}, {0, 0, 0}}});
      trace(*f, mat.name, s, hp, r_eff, m_eff, y, 2 * speed, 0, -1);
    }
  }
  {
    auto f = open("chung_ooi_test2.csv", trace_header);
    for (const Material& mat : {kAlAlloy, kMgAlloy}) {
      const double r = 0.1, m = mass_of(mat, r), v = 0.2;
      const double y = y_on_rigid(mat);
      const double t_c = hertz_contact_time(r, m, y, v);
      const Scene s = hertz_scene(mat, 2 * r, 4.0, t_c / 2000, 1.0, 0.0, {"material.wall_poisson_ratio=" + num(mat.nu)});
      trace(*f, mat.name, s, on_floor(s, r, 0, v, 1e-4 * hertz_max_overlap(r, m, y, v)), r, m, y, v, 2, +1);
    }
  }
  // Test 3: rebound e against the input e.
  {
    auto f = open("chung_ooi_test3.csv", "material,e_in,e_out");
    for (const Material& mat : {kAlOxide, kCastIron}) {
      const double r = 0.0025, m = mass_of(mat, r), v = 3.9, y = y_on_rigid(mat);
      const double t_c = hertz_contact_time(r, m, y, v);
      for (int i = 0; i <= 40; ++i) {
        const double e = 0.2 + 0.02 * i;
        const Scene s = hertz_scene(mat, 2 * r, 0.2, t_c / 1000, e, 0.0, {"material.wall_poisson_ratio=" + num(mat.nu)});
        const Impact o = collide<Space>(s, on_floor(s, r, 0, v, 1e-4 * hertz_max_overlap(r, m, y, v)));
        *f << mat.name << "," << e << "," << o.after.v[2] / v << "\n";
      }
    }
  }
  // Test 4: against the incident angle; analytic: Coulomb's impulse on a
  // rigid sphere, gross sliding beyond tan(theta) = 3.5 mu (1 + e), else the
  // contact point stops (e_t = 5/7, omega R = (5/7) v_t, psi2 = 0).
  {
    auto f = open("chung_ooi_test4.csv",
                  "material,theta_deg,e_n,e_t_sim,e_t_rigid,spin_sim,spin_rigid,psi2_deg_sim,psi2_deg_rigid");
    const double mu = 0.092, e = 0.98, v = 3.9, r = 0.0025;
    for (const Material& mat : {kAlOxide, kAlAlloy}) {
      const double m = mass_of(mat, r), y = y_on_rigid(mat);
      for (int i = 0; i <= 32; ++i) {
        const double theta_deg = 5 + 2.5 * i, theta = theta_deg * M_PI / 180;
        const double v_n = v * std::cos(theta), v_t = v * std::sin(theta);
        const double t_c = hertz_contact_time(r, m, y, v_n);
        const Scene s = hertz_scene(mat, 2 * r, 0.2, t_c / 1000, e, mu, {"material.wall_poisson_ratio=" + num(mat.nu)});
        const Impact o = collide<Space>(s, on_floor(s, r, v_t, v_n, 1e-4 * hertz_max_overlap(r, m, y, v_n)));
        const bool slides = std::tan(theta) >= 3.5 * mu * (1 + e);
        const double e_t = slides ? 1 - mu * (1 + e) / std::tan(theta) : 5.0 / 7.0;
        const double spin = slides ? 2.5 * mu * (1 + e) * std::cos(theta) : 5.0 / 7.0 * std::sin(theta);
        const double psi2 = slides ? std::atan((std::tan(theta) - 3.5 * mu * (1 + e)) / e) : 0.0;
        *f << mat.name << "," << theta_deg << "," << o.after.v[2] / v_n << "," << o.after.v[0] / v_t << "," << e_t << ","
           << o.after.w[1] * r / v << "," << spin << ","
           << std::atan2(o.after.v[0] - r * o.after.w[1], o.after.v[2]) * 180 / M_PI << "," << psi2 * 180 / M_PI << "\n";
      }
    }
  }
  // Test 5: against Psi1 = v_t / (mu v_n); rigid: Psi2 = Psi1 - 7 and
  // R omega / (mu v_n) = 5 from Psi1 = 7, else Psi2 = 0 and (5/7) Psi1.
  {
    auto f = open("chung_ooi_test5.csv", "material,psi1,psi2_sim,psi2_rigid,spin_sim,spin_rigid,arm_over_r");
    const double mu = 0.3, v_n = 5.0, r = 1e-5;
    for (const Material& mat : {kSteel, kPolyethylene}) {
      const double m = mass_of(mat, r), y = y_on_rigid(mat);
      const double t_c = hertz_contact_time(r, m, y, v_n);
      const double arm = 1 - kMeanArmOverlap * hertz_max_overlap(r, m, y, v_n) / (2 * r);
      for (int i = 1; i <= 56; ++i) {
        const double psi1 = 0.25 * i;
        const Scene s = hertz_scene(mat, 2 * r, 0.002, t_c / 1000, 1.0, mu, {"material.wall_poisson_ratio=" + num(mat.nu)});
        const Impact o = collide<Space>(s, on_floor(s, r, psi1 * mu * v_n, v_n, 1e-4 * hertz_max_overlap(r, m, y, v_n)));
        *f << mat.name << "," << psi1 << "," << (o.after.v[0] - r * o.after.w[1]) / (mu * v_n) << ","
           << (psi1 >= 7 ? psi1 - 7 : 0.0) << "," << r * o.after.w[1] / (mu * v_n) << ","
           << (psi1 >= 7 ? 5.0 : 5.0 / 7.0 * psi1) << "," << arm << "\n";
      }
    }
  }
  // Tests 6-8: the contact point's tangential restitution u' / u0 against
  // chi = omega0 R / (3.5 mu (1 + e) v_n), which is 1 at the sliding limit.
  // Coulomb on rigid spheres: 1 - tail / chi where that is positive (tail =
  // abs_impulse_ratio(e), the cap's |F_n| through the attractive tail), else 0
  // (the contact point stops); 1 - 1 / chi without the tail.
  const std::vector<double> chis = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.05, 1.1,
                                    1.2, 1.35, 1.5, 1.75, 2.0, 2.5, 3.0, 4.0, 5.0};
  const std::string spin_header = "material,tangential_damping,chi,omega0,et_sim,et_coulomb,et_rigid";
  {
    const double mu = 0.4, e = 0.5, v_n = 0.2, r = 0.1, tail = abs_impulse_ratio(e);
    auto f = open("chung_ooi_test6.csv", spin_header);
    for (const Material& mat : {kAlAlloy, kNylon}) {
      const double m = mass_of(mat, r), y = y_on_rigid(mat);
      const double t_c = hertz_contact_time(r, m, y, v_n);
      for (const bool damping : {false, true}) {
        for (const double chi : chis) {
          const double omega0 = chi * 3.5 * mu * (1 + e) * v_n / r;
          const Scene s = hertz_scene(mat, 2 * r, 4.0, t_c / 1000, e, mu,
                                      {"material.wall_poisson_ratio=" + num(mat.nu),
                                       std::string("material.tangential_damping=") + (damping ? "true" : "false")});
          const Impact o = collide<Space>(s, on_floor(s, r, 0, v_n, 1e-4 * hertz_max_overlap(r, m, y, v_n), omega0));
          const double u1 = o.after.v[0] - r * o.after.w[1], u0 = -omega0 * r;
          *f << mat.name << "," << damping << "," << chi << "," << omega0 << "," << u1 / u0 << ","
             << std::max(0.0, 1 - tail / chi) << "," << std::max(0.0, 1 - 1 / chi) << "\n";
        }
      }
    }
  }
  {
    const double mu = 0.4, e = 0.5, v_n = 0.2, r = 0.1, tail = abs_impulse_ratio(e);
    auto f = open("chung_ooi_test7.csv", spin_header);
    for (const Material& mat : {kAlAlloy, kCopper}) {
      const double m = mass_of(mat, r);
      const double y = y_star(mat.E, mat.nu, mat.E, mat.nu), r_eff = r / 2, m_eff = m / 2;
      const double t_c = hertz_contact_time(r_eff, m_eff, y, v_n);
      for (const double chi : chis) {
        const double omega0 = chi * 3.5 * mu * (1 + e) * v_n / r;
        const Scene s = hertz_scene(mat, 2 * r, 4.0, t_c / 1000, e, mu, {"material.tangential_damping=false"});
        const double xc = 0.5 * s.length, gap = 1e-4 * hertz_max_overlap(r_eff, m_eff, y, v_n);
        const HostParticles hp = make_particles(s, {{kSmall, {xc - r - gap, 0, 0}, {v_n, 0, 0}, {0, 0, omega0}},
                                                    {kSmall, {xc + r + gap, 0, 0}, {0, 0, 0}, {0, 0, 0}}});
        const Impact o = collide<Space>(s, hp);
        const double u1 = o.after.v[1] + o.after.w[2] * r - o.after.v[4] + o.after.w[5] * r, u0 = omega0 * r;
        *f << mat.name << ",0," << chi << "," << omega0 << "," << u1 / u0 << "," << std::max(0.0, 1 - tail / chi) << ","
           << std::max(0.0, 1 - 1 / chi) << "\n";
      }
    }
  }
  {
    const double mu = 0.4, e = 0.5, v_n = 0.2, r1 = kTest8R1, r2 = kTest8R2, tail = abs_impulse_ratio(e);
    auto f = open("chung_ooi_test8.csv", spin_header);
    for (const Material& mat : {kAlAlloy, kNylon}) {
      for (const double chi : chis) {
        const double omega0 = chi * 3.5 * mu * (1 + e) * v_n / r1;
        const HeavyPair h = heavy_pair(mat, omega0, e, mu, v_n);
        const Impact o = collide<Space>(h.scene, h.hp);
        const double u1 = o.after.v[1] + o.after.w[2] * r1 - o.after.v[4] + o.after.w[5] * r2, u0 = omega0 * r1;
        *f << mat.name << ",0," << chi << "," << omega0 << "," << u1 / u0 << "," << std::max(0.0, 1 - tail / chi) << ","
           << std::max(0.0, 1 - 1 / chi) << "\n";
      }
    }
  }
}
