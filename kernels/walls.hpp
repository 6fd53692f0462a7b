// Particle-wall contacts: the inner surface of a cylinder of radius R about
// the x axis, rotating at omega (wall velocity omega x p at the contact point
// p on the wall surface), and optional flat end plates at x = 0 and x = L,
// static or turning with the cylinder (the same wall velocity omega x p at
// their contact point). The same law as pairs (Normal: the normal model)
// with R* = R_i, m* = m_i and the wall's side of the contact arm zero
// (docs/model.md section 3, walls, ends and rotation). Each returns the force
// and torque on the particle and the axial torque on the wall, and updates
// its wall histories (s: tangential, roll: rolling). wall_const is the normal
// model's constant of the particle against a wall (Hooke: its kn,
// hooke_kn(c, R_i, m_i); Hertz: R_i): it depends only on the particle and
// the wall's elastic constants, which the cylinder and the plates share (the
// plates have their own friction and restitution only), so it is kept per
// particle (Particles::wall_const, from set_wall_stiffness below) instead of
// a pow() per contact per step. Rolling: the rolling resistance, with
// R* = R_i.
#pragma once
#include "contact_law.hpp"
#include "particles.hpp"

namespace tumbler {

template <class Real>
struct WallContact {
  Vec3<Real> force{0, 0, 0};
  Vec3<Real> torque{0, 0, 0};
  Real overlap_ratio = 0;  // delta / R_i
  Real axial_torque_on_wall = 0;
  bool touching = false;
};

template <class Real, bool HasTangential, class Normal = HookeNormal, class Rolling = NoRolling>
KOKKOS_FORCEINLINE_FUNCTION WallContact<Real> cylinder_contact(const ContactCoeffs<Real>& c, Real wall_const, Real cyl_radius,
                                                          Real omega, Real dt, Vec3<Real> x, Vec3<Real> v,
                                                          Vec3<Real> w, Real r, Real m, Vec3<Real>& s,
                                                          Vec3<Real>& roll) {
  WallContact<Real> out;
  const Real rho = tsqrt(x.y * x.y + x.z * x.z);
  const Real delta = rho + r - cyl_radius;
  if (delta <= 0 || rho == Real(0)) {
    s = {0, 0, 0};
    roll = {0, 0, 0};
    return out;
  }
  const Real inv_rho = Real(1) / rho;
  const Vec3<Real> e_r{0, x.y * inv_rho, x.z * inv_rho};
  const Vec3<Real> n = -e_r;                                  // from the wall towards the centre
  const Vec3<Real> p{x.x, cyl_radius * e_r.y, cyl_radius * e_r.z};  // contact point on the wall
  const Vec3<Real> v_wall{0, -omega * p.z, omega * p.y};      // (omega, 0, 0) x p
  const Real arm = r - Real(0.5) * delta;
  // rolling resistance against the turning wall: a sphere turning with it feels none
  const ContactResult<Real> res = contact_force<Normal, HasTangential, Rolling>(
      c, wall_const, m, ContactKinematics<Real>{delta, n, v - v_wall, arm, w, Real(0), Vec3<Real>{0, 0, 0}}, dt, s, r,
      Vec3<Real>{w.x - omega, w.y, w.z}, roll);
  s = res.history;
  roll = res.roll_history;
  out.force = res.force_i;
  out.torque = res.torque_i;
  out.overlap_ratio = delta / r;
  out.touching = true;
  // torque about the axis of the reaction -F acting at p
  out.axial_torque_on_wall = -(p.y * res.force_i.z - p.z * res.force_i.y);
  return out;
}

// Flat plate with unit normal `n` (pointing into the tumbler) at distance
// `gap` from the particle centre x; its contact point is p = x less gap n.
// Turning: the plate turns with the cylinder at omega about the axis
// (velocity omega x p, and the rolling resistance against the spin
// (omega, 0, 0), as the cylinder's); static: the relative velocity and spin
// are the particle's own, the same operations as a plate without a velocity.
template <class Real, bool HasTangential, class Normal = HookeNormal, class Rolling = NoRolling, bool Turning = false>
KOKKOS_INLINE_FUNCTION WallContact<Real> plate_contact(const ContactCoeffs<Real>& c, Real wall_const, Vec3<Real> n, Real gap,
                                                       Real omega, Real dt, Vec3<Real> x, Vec3<Real> v, Vec3<Real> w,
                                                       Real r, Real m, Vec3<Real>& s, Vec3<Real>& roll) {
  WallContact<Real> out;
  const Real delta = r - gap;
  if (delta <= 0) {
    s = {0, 0, 0};
    roll = {0, 0, 0};
    return out;
  }
  const Real arm = r - Real(0.5) * delta;
  // the contact point's distance from the axis is the particle's: p = (plate, x.y, x.z)
  Vec3<Real> dv = v, w_rel = w;
  if constexpr (Turning) {
    dv = Vec3<Real>{v.x, v.y + omega * x.z, v.z - omega * x.y};  // v - (omega, 0, 0) x p
    w_rel = Vec3<Real>{w.x - omega, w.y, w.z};
  } else {
    (void)omega;
  }
  const ContactResult<Real> res = contact_force<Normal, HasTangential, Rolling>(
      c, wall_const, m, ContactKinematics<Real>{delta, n, dv, arm, w, Real(0), Vec3<Real>{0, 0, 0}}, dt, s, r, w_rel,
      roll);
  s = res.history;
  roll = res.roll_history;
  out.force = res.force_i;
  out.torque = res.torque_i;
  out.overlap_ratio = delta / r;
  out.touching = true;
  // torque about the axis of the reaction -F acting at p (a rolling torque
  // against a plate has no part along its normal, the axis)
  out.axial_torque_on_wall = -(x.y * res.force_i.z - x.z * res.force_i.y);
  return out;
}

// Every owned particle's wall constant (see above), from its species,
// radius and mass; set at each neighbor rebuild, after the particles are
// reordered or have migrated.
template <class Normal = HookeNormal, class Space, class Real>
void set_wall_stiffness(const Space& space, const ContactTable<Real>& table, const Particles<Real, Space>& p) {
  Kokkos::parallel_for(
      "tumbler::walls::stiffness", Kokkos::RangePolicy<Space>(space, 0, p.n_local), KOKKOS_LAMBDA(int i) {
        p.wall_const(i) = Normal::pair_constant(table.wall[p.species(i)], p.radius(i), p.mass(i));
      });
}

}  // namespace tumbler
