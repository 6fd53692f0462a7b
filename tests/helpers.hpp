// Shared test fixtures: a base scene (large still tumbler, no gravity) with
// overrides, hand-placed particles, and small measuring loops.
#pragma once
#include <array>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "scene/scene.hpp"
#include "sim/simulation.hpp"

// A test whose claim cannot hold on a GPU execution space says why and
// stops there (Catch2 2 has no SKIP; WARN is reported in every run, passing
// or not), so the GPU run of the suite shows what it skipped.
#define TUMBLER_SKIP_ON_GPU(SPACE, REASON)                                                                   \
  if constexpr (!Kokkos::SpaceAccessibility<Kokkos::HostSpace, typename SPACE::memory_space>::accessible) { \
    WARN("skipped on " << SPACE::name() << ": " << REASON);                                                \
    return;                                                                                                 \
  }

namespace tumbler::test {

inline std::string base_scene_toml() {
  return R"(
seed = 7
[tumbler]
diameter = 0.2
length = 0.1
ends = "periodic"
rpm = 0.0
[species.small]
diameter = 0.002
spread = 0.0
density = 1308.0
volume_fraction = 0.5
[species.large]
diameter = 0.005
spread = 0.0
density = 1308.0
volume_fraction = 0.5
[material]
youngs_modulus = 1.0e7
poisson_ratio = 0.3
restitution = 0.87
friction = 0.7
characteristic_velocity = 1.0
[gravity]
g = 0.0
[time]
dt = 5.0e-6
duration = 1.0
[neighbor]
skin = 0.0005
)";
}

inline Scene make_scene(const std::vector<std::string>& overrides = {}) {
  return load_scene_from_string(base_scene_toml(), "test-scene.toml", overrides);
}

// Species are indexed in alphabetical order of their names (TOML tables are
// sorted): in the base scene "large" is 0 and "small" is 1.
inline int species_index(const Scene& s, const std::string& name) {
  for (std::size_t k = 0; k < s.species.size(); ++k)
    if (s.species[k].name == name) return int(k);
  throw std::runtime_error("no species " + name);
}
constexpr int kLarge = 0, kSmall = 1;

// dt as a TOML number (std::to_string would print 1e-7 as 0.000000)
inline std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

struct Body {
  int species;
  double x[3];
  double v[3];
  double w[3];
};

inline HostParticles make_particles(const Scene& s, const std::vector<Body>& bodies) {
  HostParticles hp;
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const Body& b = bodies[i];
    const double r = 0.5 * s.species[b.species].diameter;
    for (int d = 0; d < 3; ++d) { hp.x.push_back(b.x[d]); hp.v.push_back(b.v[d]); hp.w.push_back(b.w[d]); }
    hp.radius.push_back(r);
    hp.mass.push_back(s.species[b.species].density * 4.0 / 3.0 * M_PI * r * r * r);
    hp.species.push_back(b.species);
    hp.gid.push_back(std::int64_t(i));
  }
  return hp;
}

// docs/model.md section 2 (contact law), written out independently of the kernels
inline double ref_kn(const Scene& s, double r_eff, double m_eff, bool wall = false) {
  const double E = s.youngs_modulus, nu = s.poisson_ratio;
  const double Ew = wall ? s.wall_youngs_modulus : E, nuw = wall ? s.wall_poisson_ratio : nu;
  const double y = 1.0 / ((1 - nu * nu) / E + (1 - nuw * nuw) / Ew);
  const double V = s.characteristic_velocity;
  return 16.0 / 15.0 * std::sqrt(r_eff) * y * std::pow(15.0 * m_eff * V * V / (16.0 * std::sqrt(r_eff) * y), 0.2);
}
inline double ref_gamma_n(double e, double m_eff, double kn) {
  if (e >= 1) return 0;
  const double q = M_PI / std::log(e);
  return std::sqrt(4 * m_eff * kn / (1 + q * q));
}
inline double ref_contact_time(double e, double m_eff, double kn) {
  const double g = ref_gamma_n(e, m_eff, kn);
  return M_PI / std::sqrt(kn / m_eff - (g / (2 * m_eff)) * (g / (2 * m_eff)));
}
inline double sphere_mass(const Scene& s, int sp) {
  const double r = 0.5 * s.species[sp].diameter;
  return s.species[sp].density * 4.0 / 3.0 * M_PI * r * r * r;
}

// A small bed in a closed 3 cm drum under strong gravity: settles in a few
// thousand steps, so pipeline tests see many contacts early. `extra`
// overrides keys after these.
inline Scene walled_bed(std::vector<std::string> extra = {}) {
  std::vector<std::string> o = {"tumbler.ends=walls", "tumbler.diameter=0.03", "tumbler.length=0.02",
                                "tumbler.rpm=20.0", "tumbler.fill=0.4", "gravity.g=200.0",
                                "species.large.diameter=0.003"};
  o.insert(o.end(), extra.begin(), extra.end());
  return make_scene(o);
}
// Every list slot's tangential history, keyed by (particle gid, partner gid).
inline std::map<std::pair<GlobalId, GlobalId>, std::array<double, 3>> histories(const StateSnapshot& s) {
  std::map<std::pair<GlobalId, GlobalId>, std::array<double, 3>> out;
  const auto& p = s.particles;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (int k = s.list_offsets[i]; k < s.list_offsets[i + 1]; ++k)
      out[{p.gid[i], s.list_gid[k]}] = {s.list_hist[3 * k], s.list_hist[3 * k + 1], s.list_hist[3 * k + 2]};
  return out;
}

}  // namespace tumbler::test
