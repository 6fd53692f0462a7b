// The contact law alone (kernels/contact_law.hpp, docs/model.md section 2),
// called on the host with chosen inputs: each term against its formula.
#include <catch2/catch.hpp>

#include <cmath>

#include "contact_law.hpp"

using namespace tumbler;
using V = Vec3<double>;

namespace {
constexpr double kn = 1000, gamma_n = 0.01, dt = 1e-5, mu = 0.5;
double norm(V a) { return std::sqrt(dot(a, a)); }
// one contact along n = +z: i above j, overlap delta, relative velocity dv = v_i - v_j
ContactResult<double> contact(double delta, V dv, V s, double kt_over_kn = 1, V w_i = {0, 0, 0}, V w_j = {0, 0, 0},
                              double c = 1e-3) {
  return hooke_history_k<double, true>(LawCoeffs<double>{mu, kt_over_kn, 1.0, kn, gamma_n},
                                       ContactKinematics<double>{delta, V{0, 0, 1}, dv, c, w_i, c, w_j}, dt, s);
}
}  // namespace

TEST_CASE("the normal force is kn delta - gamma_n v_n along n", "[law]") {
  const auto r = contact(1e-5, {0, 0, -0.2}, {0, 0, 0});  // approaching at 0.2 m/s
  CHECK(r.force_i.z == Approx(kn * 1e-5 + gamma_n * 0.2).epsilon(1e-14));
  CHECK(r.force_i.x == 0);
  CHECK(r.force_i.y == 0);
  const auto apart = contact(1e-6, {0, 0, 0.5}, {0, 0, 0});  // separating fast: slightly attractive, as LIGGGHTS
  CHECK(apart.force_i.z == Approx(kn * 1e-6 - gamma_n * 0.5).epsilon(1e-14));
  CHECK(apart.force_i.z < 0);
  const auto none = hooke_history_k<double, false>(
      LawCoeffs<double>{mu, 1.0, 1.0, kn, gamma_n},
      ContactKinematics<double>{1e-5, V{0, 0, 1}, V{0.3, 0, -0.2}, 1e-3, V{0, 0, 0}, 1e-3, V{0, 0, 0}}, dt, V{0, 0, 0});
  CHECK(none.force_i.x == 0);  // no tangential model: normal force only, no torque
  CHECK(none.torque_i.y == 0);
}

TEST_CASE("stick: the history grows by v_t dt and the force is -kt s - gamma_t v_t", "[law]") {
  const V dv{0.01, 0, 0};  // sliding along x, slow enough to stick
  const auto r = contact(1e-4, dv, {0, 0, 0});
  CHECK(r.history.x == Approx(0.01 * dt).epsilon(1e-14));
  CHECK(r.force_i.x == Approx(-kn * 0.01 * dt - gamma_n * 0.01).epsilon(1e-14));
  CHECK(std::fabs(r.force_i.x) < mu * r.force_i.z);
  // the torques: -c (n x F_t) on each side
  CHECK(r.torque_i.y == Approx(-1e-3 * r.force_i.x).epsilon(1e-14));
  CHECK(r.torque_j.y == Approx(r.torque_i.y).epsilon(1e-14));
  // the contact point's velocity includes the spins, -(c_i w_i + c_j w_j) x n:
  // 5 rad/s about +y on both, with 1 mm arms, cancels the 0.01 m/s slide
  const auto rolling = contact(1e-4, dv, {0, 0, 0}, 1, V{0, 5, 0}, V{0, 5, 0}, 1e-3);
  CHECK(rolling.history.x == Approx(0).margin(1e-20));
}

TEST_CASE("slip: the force is capped at mu |F_n| and the history follows the cap", "[law]") {
  const V s_old{2e-4, 0, 0};  // a history far beyond the friction limit
  const auto r = contact(1e-5, {0, 0, 0}, s_old);
  const double cap = mu * kn * 1e-5;
  CHECK(norm({r.force_i.x, r.force_i.y, 0}) == Approx(cap).epsilon(1e-13));
  CHECK(r.force_i.x < 0);                                        // against the history
  CHECK(r.history.x == Approx(cap / kn).epsilon(1e-13));         // s = -f_t / kt
  const auto r27 = contact(1e-5, {0, 0, 0}, s_old, 2.0 / 7.0);  // kt = 2/7 kn: the same cap, s = cap / kt
  CHECK(r27.history.x == Approx(cap / (2.0 / 7.0 * kn)).epsilon(1e-13));
}

TEST_CASE("the history is projected onto the tangent plane without rescaling", "[law]") {
  const V s_old{3e-7, 0, 4e-7};  // part along n = z
  const auto r = contact(1e-4, {0, 0, 0}, s_old);
  CHECK(r.history.z == 0);
  CHECK(r.history.x == Approx(3e-7).epsilon(1e-14));  // not rescaled to |s_old| (LAMMPS rescales, LIGGGHTS does not)
}
