// Derived contact constants of a scene (docs/model.md sections 2, contact
// law, and 4, integrator and time step),
// computed once on the host: the per-type coefficient table the kernels use,
// and for every species pair and species-wall pair at nominal size the
// spring constants, damping, contact time, and the stability bound on dt.
#pragma once
#include <string>
#include <vector>

#include "../../kernels/contact_law.hpp"
#include "scene.hpp"

namespace tumbler {

struct ContactTiming {
  std::string label;   // "small-large", "small-wall"
  double r_eff, m_eff; // nominal size
  double kn, kt, gamma_n, zeta;  // Hertz: at delta_max
  double delta_max = 0;  // Hertz: largest overlap of an elastic impact at the characteristic velocity
  double t_contact;    // pi / omega_d (s); Hertz: 2.87 (m*^2 / (R* Y*^2 V))^(1/5)
  double dt_bound;     // 2 (sqrt(1 + zeta^2) - zeta) / omega_0 at the smallest sizes (s)
};

struct DerivedConstants {
  std::vector<ContactTiming> timings;
  double dt_stable = 0;       // smallest bound over all contact types
  double t_contact_min = 0;   // shortest contact time
  bool hertz = false;         // material.law = "hertz"
  double t_rayleigh_min = 0;  // Rayleigh time of the smallest sphere (s)
};

// Hertz scenes: dt at most this fraction of the Rayleigh time.
constexpr double kRayleighFraction = 0.2;

template <class Real>
ContactTable<Real> make_contact_table(const Scene& s);

DerivedConstants derive_constants(const Scene& s);

// Throws SceneError (naming time.dt, with the numbers) if dt is above the
// stability bound.
void check_time_step(const Scene& s, const DerivedConstants& c);

// Human-readable table of the above, for `tumbler check` and run start.
std::string describe_constants(const Scene& s, const DerivedConstants& c);

}  // namespace tumbler
