// Derived constants: Y*, G*, damping factors, kn at the characteristic
// velocity, contact times, the Rayleigh time (Hertz) and the explicit-scheme
// stability bound (docs/model.md sections 2, contact law, and 4, integrator
// and time step).
#include "contact_params.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace tumbler {
namespace {

double y_eff(double e1, double nu1, double e2, double nu2) {
  return 1.0 / ((1 - nu1 * nu1) / e1 + (1 - nu2 * nu2) / e2);
}
// 4 / (1 + (pi / ln e)^2); e = 1 gives no damping.
double damp_factor(double e) {
  if (e >= 1.0) return 0.0;
  const double q = M_PI / std::log(e);
  return 4.0 / (1.0 + q * q);
}
// G* = 1 / (2 (2 - nu1)(1 + nu1) / E1 + 2 (2 - nu2)(1 + nu2) / E2)
double g_eff(double e1, double nu1, double e2, double nu2) {
  return 1.0 / (2 * (2 - nu1) * (1 + nu1) / e1 + 2 * (2 - nu2) * (1 + nu2) / e2);
}
// Hertz: -2 sqrt(5/6) beta, beta = ln e / sqrt(ln^2 e + pi^2) (LIGGGHTS);
// e = 1 gives no damping.
double hertz_damp(double e) {
  if (e >= 1.0) return 0.0;
  const double l = std::log(e);
  return -2 * std::sqrt(5.0 / 6.0) * l / std::sqrt(l * l + M_PI * M_PI);
}
double sphere_mass(double radius, double density) { return density * 4.0 / 3.0 * M_PI * radius * radius * radius; }

ContactCoeffs<double> pair_coeffs(const Scene& s) {
  ContactCoeffs<double> c;
  c.y_eff = y_eff(s.youngs_modulus, s.poisson_ratio, s.youngs_modulus, s.poisson_ratio);
  c.v_char_sq = s.characteristic_velocity * s.characteristic_velocity;
  c.damp_factor = damp_factor(s.restitution);
  c.mu = s.friction;
  c.kt_over_kn = s.kt_ratio;
  c.gammat_over_gamman = s.tangential_damping ? 1.0 : 0.0;
  c.g_eff = g_eff(s.youngs_modulus, s.poisson_ratio, s.youngs_modulus, s.poisson_ratio);
  c.hertz_damp = hertz_damp(s.restitution);
  c.hertz_damp_t = s.tangential_damping ? c.hertz_damp : 0.0;
  c.mu_roll = s.rolling_friction;
  return c;
}
ContactCoeffs<double> wall_coeffs(const Scene& s) {
  ContactCoeffs<double> c = pair_coeffs(s);
  c.y_eff = y_eff(s.youngs_modulus, s.poisson_ratio, s.wall_youngs_modulus, s.wall_poisson_ratio);
  c.damp_factor = damp_factor(s.wall_restitution);
  c.mu = s.wall_friction;
  c.g_eff = g_eff(s.youngs_modulus, s.poisson_ratio, s.wall_youngs_modulus, s.wall_poisson_ratio);
  c.hertz_damp = hertz_damp(s.wall_restitution);
  c.hertz_damp_t = s.tangential_damping ? c.hertz_damp : 0.0;
  c.mu_roll = s.wall_rolling_friction;
  return c;
}

// The end plates: the cylinder's material with their own friction and
// restitution (their defaults), so the normal-model constant is the wall's.
ContactCoeffs<double> plate_coeffs(const Scene& s) {
  ContactCoeffs<double> c = wall_coeffs(s);
  c.damp_factor = damp_factor(s.plate_restitution);
  c.mu = s.plate_friction;
  c.hertz_damp = hertz_damp(s.plate_restitution);
  c.hertz_damp_t = s.tangential_damping ? c.hertz_damp : 0.0;
  return c;
}

ContactTiming timing(const std::string& label, const ContactCoeffs<double>& c, double r_eff, double m_eff,
                     double r_eff_min, double m_eff_min) {
  ContactTiming t;
  t.label = label;
  t.r_eff = r_eff;
  t.m_eff = m_eff;
  t.kn = hooke_kn(c, r_eff, m_eff);
  t.kt = c.kt_over_kn * t.kn;
  t.gamma_n = std::sqrt(c.damp_factor * m_eff * t.kn);
  const double omega0 = std::sqrt(t.kn / m_eff);
  t.zeta = t.gamma_n / (2 * std::sqrt(m_eff * t.kn));
  t.t_contact = M_PI / (omega0 * std::sqrt(1 - t.zeta * t.zeta));
  const double kn_min = hooke_kn(c, r_eff_min, m_eff_min);
  const double omega0_min = std::sqrt(kn_min / m_eff_min);
  t.dt_bound = 2 * (std::sqrt(1 + t.zeta * t.zeta) - t.zeta) / omega0_min;
  return t;
}

// Hertz at impact speed V: the largest overlap of an elastic impact,
// delta_max = (15 m* V^2 / (16 Y* sqrt(R*)))^(2/5); kn, kt (LIGGGHTS' secant
// values) and gamma_n there; the elastic contact time
// 2.87 (m*^2 / (R* Y*^2 V))^(1/5); the stability bound from the tangent
// stiffness 2 Y* sqrt(R* delta_max) = 3/2 kn, whose damping ratio is
// sqrt(5/6) |beta| at any overlap.
ContactTiming hertz_timing(const std::string& label, const ContactCoeffs<double>& c, double v, double r_eff,
                           double m_eff, double r_eff_min, double m_eff_min) {
  const auto delta_max = [&](double r, double m) {
    return std::pow(15 * m * v * v / (16 * c.y_eff * std::sqrt(r)), 0.4);
  };
  ContactTiming t;
  t.label = label;
  t.r_eff = r_eff;
  t.m_eff = m_eff;
  const double d = delta_max(r_eff, m_eff);
  t.delta_max = d;
  const Stiffness<double> k = HertzNormal::stiffness(c, r_eff, m_eff, d);
  t.kn = k.kn;
  t.kt = k.kt;
  t.gamma_n = k.gamma_n;
  t.zeta = c.hertz_damp / 2;  // sqrt(5/6) |beta|
  t.t_contact = 2.868 * std::pow(m_eff * m_eff / (r_eff * c.y_eff * c.y_eff * v), 0.2);
  const double d_min = delta_max(r_eff_min, m_eff_min);
  const double omega0_min = std::sqrt(2 * c.y_eff * std::sqrt(r_eff_min * d_min) / m_eff_min);
  t.dt_bound = 2 * (std::sqrt(1 + t.zeta * t.zeta) - t.zeta) / omega0_min;
  return t;
}

// Rayleigh time pi R sqrt(rho / G) / (0.1631 nu + 0.8766), G = E / (2 (1 + nu)).
double rayleigh_time(double radius, double density, double e, double nu) {
  const double g = e / (2 * (1 + nu));
  return M_PI * radius * std::sqrt(density / g) / (0.1631 * nu + 0.8766);
}

}  // namespace

template <class Real>
ContactTable<Real> make_contact_table(const Scene& s) {
  auto cast = [](const ContactCoeffs<double>& c) {
    ContactCoeffs<Real> r;
    for_each_coeff<Real, double>([&](auto to, auto from) { r.*to = Real(c.*from); });
    return r;
  };
  ContactTable<Real> t;
  for (int a = 0; a < kMaxSpecies; ++a) {
    for (int b = 0; b < kMaxSpecies; ++b) t.pair[a][b] = cast(pair_coeffs(s));
    t.wall[a] = cast(wall_coeffs(s));
    t.plate[a] = cast(plate_coeffs(s));
  }
  const auto same = [](const ContactCoeffs<Real>& x, const ContactCoeffs<Real>& y) {
    bool equal = true;
    for_each_coeff<Real, Real>([&](auto field, auto) { equal = equal && x.*field == y.*field; });
    return equal;
  };
  t.uniform_pairs = true;
  for (int a = 0; a < kMaxSpecies; ++a)
    for (int b = 0; b < kMaxSpecies; ++b) t.uniform_pairs = t.uniform_pairs && same(t.pair[a][b], t.pair[0][0]);
  return t;
}
template ContactTable<double> make_contact_table<double>(const Scene&);
template ContactTable<float> make_contact_table<float>(const Scene&);

DerivedConstants derive_constants(const Scene& s) {
  DerivedConstants d;
  const bool hertz = s.law == ContactLaw::hertz;
  d.hertz = hertz;
  d.t_rayleigh_min = 1e300;
  const auto pc = pair_coeffs(s), wc = wall_coeffs(s), plc = plate_coeffs(s);
  const std::size_t n = s.species.size();
  for (std::size_t a = 0; a < n; ++a) {
    const auto& A = s.species[a];
    const double ra = 0.5 * A.diameter, ra_min = ra * (1 - A.spread);
    const double ma = sphere_mass(ra, A.density), ma_min = sphere_mass(ra_min, A.density);
    for (std::size_t b = a; b < n; ++b) {
      const auto& B = s.species[b];
      const double rb = 0.5 * B.diameter, rb_min = rb * (1 - B.spread);
      const double mb = sphere_mass(rb, B.density), mb_min = sphere_mass(rb_min, B.density);
      const std::string label = A.name + "-" + B.name;
      const double r_eff = ra * rb / (ra + rb), m_eff = ma * mb / (ma + mb);
      const double r_eff_min = ra_min * rb_min / (ra_min + rb_min), m_eff_min = ma_min * mb_min / (ma_min + mb_min);
      d.timings.push_back(hertz ? hertz_timing(label, pc, s.characteristic_velocity, r_eff, m_eff, r_eff_min, m_eff_min)
                                : timing(label, pc, r_eff, m_eff, r_eff_min, m_eff_min));
    }
    d.timings.push_back(hertz ? hertz_timing(A.name + "-wall", wc, s.characteristic_velocity, ra, ma, ra_min, ma_min)
                              : timing(A.name + "-wall", wc, ra, ma, ra_min, ma_min));
    if (!s.periodic)  // the end plates: their restitution sets their damping
      d.timings.push_back(hertz ? hertz_timing(A.name + "-plate", plc, s.characteristic_velocity, ra, ma, ra_min, ma_min)
                                : timing(A.name + "-plate", plc, ra, ma, ra_min, ma_min));
    d.t_rayleigh_min = std::min(d.t_rayleigh_min, rayleigh_time(ra_min, A.density, s.youngs_modulus, s.poisson_ratio));
  }
  d.dt_stable = 1e300;
  d.t_contact_min = 1e300;
  for (const auto& t : d.timings) {
    d.dt_stable = std::min(d.dt_stable, t.dt_bound);
    d.t_contact_min = std::min(d.t_contact_min, t.t_contact);
  }
  return d;
}

void check_time_step(const Scene& s, const DerivedConstants& c) {
  std::ostringstream o;
  o.precision(4);
  if (c.hertz && s.dt > kRayleighFraction * c.t_rayleigh_min) {
    o << s.source << ": key 'time.dt': " << s.dt << " s is above " << kRayleighFraction
      << " of the Rayleigh time (T_R = " << c.t_rayleigh_min
      << " s for the smallest sphere; DEM practice with Hertz keeps dt <= 0.1-0.2 T_R). Use dt <= "
      << kRayleighFraction * c.t_rayleigh_min << " s.";
    throw SceneError(o.str());
  }
  if (s.dt < c.dt_stable) return;
  o << s.source << ": key 'time.dt': " << s.dt << " s is above the stability bound " << c.dt_stable
    << " s (2 (sqrt(1 + zeta^2) - zeta) / omega_0 of the stiffest, lightest contact"
    << (c.hertz ? ", Hertz at the impact speed material.characteristic_velocity" : "") << "; shortest contact time "
    << c.t_contact_min << " s). Use dt <= " << c.t_contact_min / 20 << " s (t_c / 20) for accuracy.";
  throw SceneError(o.str());
}

std::string describe_constants(const Scene& s, const DerivedConstants& c) {
  std::ostringstream o;
  char line[256];
  if (c.hertz) {
    const ContactCoeffs<double> pc = pair_coeffs(s), wc = wall_coeffs(s);
    std::snprintf(line, sizeof line,
                  "law hertz: Y* %.4g Pa, G* %.4g Pa (pairs), %.4g Pa, %.4g Pa (walls); -2 sqrt(5/6) beta %.4g; "
                  "kn, kt, gamma_n at delta_max of a %.4g m/s impact\n",
                  pc.y_eff, pc.g_eff, wc.y_eff, wc.g_eff, pc.hertz_damp, s.characteristic_velocity);
    o << line;
  }
  if (!s.periodic) {
    std::snprintf(line, sizeof line, "end plates %s: mu %.4g, e %.4g (cylinder: mu %.4g, e %.4g)\n",
                  s.plates_turn ? "rotating with the cylinder (wall velocity omega x r)" : "static", s.plate_friction,
                  s.plate_restitution, s.wall_friction, s.wall_restitution);
    o << line;
  }
  std::snprintf(line, sizeof line, "%-16s %10s %10s %10s %7s %11s %9s %11s\n", "contact", "kn N/m", "kt N/m",
                "gamma_n", "zeta", "t_c s", "steps/t_c", "dt_bound s");
  o << line;
  for (const auto& t : c.timings) {
    std::snprintf(line, sizeof line, "%-16s %10.4g %10.4g %10.4g %7.4f %11.4g %9.1f %11.4g\n", t.label.c_str(), t.kn,
                  t.kt, t.gamma_n, t.zeta, t.t_contact, t.t_contact / s.dt, t.dt_bound);
    o << line;
  }
  std::snprintf(line, sizeof line, "time step %.4g s = t_c,min / %.1f; stability bound %.4g s (%.1fx margin)\n", s.dt,
                c.t_contact_min / s.dt, c.dt_stable, c.dt_stable / s.dt);
  o << line;
  if (c.hertz) {
    std::snprintf(line, sizeof line, "Rayleigh time %.4g s (smallest sphere): dt = %.3g T_R (at most %.2g)\n",
                  c.t_rayleigh_min, s.dt / c.t_rayleigh_min, kRayleighFraction);
    o << line;
  }
  return o.str();
}

}  // namespace tumbler
