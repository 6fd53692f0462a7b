// Contact forces: one kernel over owned particles; thread i walks its own
// neighbor row and writes only f(i), t(i) (no atomics). Each pair is
// evaluated in canonical orientation (lower global id as "a") from raw
// positions and images, so both partners compute bitwise the same force,
// the two history copies stay identical, and the row (gid-sorted) is summed
// in the same order on every backend and decomposition. Then the walls and
// gravity. Specialised at compile time on the scene's physics (Model).
#pragma once
#include "neighbor.hpp"
#include "walls.hpp"

namespace tumbler {

// What a scene switches on; each combination is its own kernel.
template <bool Tangential, bool EndWalls>
struct ContactModel {
  static constexpr bool has_tangential = Tangential;
  static constexpr bool has_end_walls = EndWalls;
};

template <class Real>
struct ForceParams {
  ContactTable<Real> table;
  Real dt;
  Real length;        // axial period (periodic) or distance between plates
  Real cyl_radius;    // inner radius of the tumbler
  Real omega;         // wall angular velocity about +x now (rad/s)
  Vec3<Real> gravity; // body acceleration now (m/s^2)
};

// kn and gamma_n of every listed pair: they depend only on the two radii and
// masses, so they are computed once per neighbor build instead of one pow()
// per contact per step. Same formula, same pair orientation as the forces.
template <class Space, class Real>
void compute_pair_stiffness(const Space& space, const ContactTable<Real>& table, const Particles<Real, Space>& p,
                            const NeighborList<Real, Space>& list) {
  const auto offsets = list.offsets;
  const auto nbr = list.nbr;
  const auto nbr_gid = list.nbr_gid;
  const auto stiffness = list.stiffness;
  Kokkos::parallel_for(
      "tumbler::forces::pair_stiffness", Kokkos::RangePolicy<Space>(space, 0, list.n_rows), KOKKOS_LAMBDA(int i) {
        for (int k = offsets(i); k < offsets(i + 1); ++k) {
          const int j = nbr(k);
          const bool i_is_a = p.gid(i) < nbr_gid(k);
          const int a = i_is_a ? i : j, b = i_is_a ? j : i;
          const Real ra = p.radius(a), rb = p.radius(b), ma = p.mass(a), mb = p.mass(b);
          const Real r_eff = ra * rb / (ra + rb);
          const Real m_eff = ma * mb / (ma + mb);
          const ContactCoeffs<Real>& c = table.pair[p.species(a)][p.species(b)];
          const Real kn = hooke_kn(c, r_eff, m_eff);
          stiffness(k, 0) = kn;
          stiffness(k, 1) = hooke_gamma_n(c, m_eff, kn);
        }
      });
}

template <class Model, class Space, class Real>
void compute_forces(const Space& space, const ForceParams<Real>& prm, const Particles<Real, Space>& p,
                    const NeighborList<Real, Space>& list) {
  const auto offsets = list.offsets;
  const auto nbr = list.nbr;
  const auto nbr_gid = list.nbr_gid;
  const auto hist = list.hist;
  const auto stiffness = list.stiffness;
  Kokkos::parallel_for(
      "tumbler::forces", Kokkos::RangePolicy<Space>(space, 0, p.n_local), KOKKOS_LAMBDA(int i) {
        (void)hist;  // nvcc: a lambda may not first-capture inside if constexpr
        const GlobalId gi = p.gid(i);
        const Real ri = p.radius(i), mi = p.mass(i);
        const int si = p.species(i);
        const Vec3<Real> xi = load3(p.x, i), vi = load3(p.v, i), wi = load3(p.w, i);
        const Real xi_axial = xi.x;
        Vec3<Real> f = mi * prm.gravity;
        Vec3<Real> t{0, 0, 0};
        Real worst_delta = 0, worst_radius = 1;  // largest delta / smaller radius, compared without dividing
        for (int k = offsets(i); k < offsets(i + 1); ++k) {
          const int j = nbr(k);
          const bool i_is_a = gi < nbr_gid(k);
          const int a = i_is_a ? i : j, b = i_is_a ? j : i;
          const Real ra = p.radius(a), rb = p.radius(b);
          const Real dx = (p.x(a, 0) - p.x(b, 0)) + Real(p.image(a) - p.image(b)) * prm.length;
          const Real dy = p.x(a, 1) - p.x(b, 1), dz = p.x(a, 2) - p.x(b, 2);
          const Real dist_sq = dx * dx + dy * dy + dz * dz;
          const Real sum_r = ra + rb;
          if (dist_sq >= sum_r * sum_r) {
            if constexpr (Model::has_tangential) {  // the contact ended (or never was): drop its history
              if (hist(k, 0) != Real(0) || hist(k, 1) != Real(0) || hist(k, 2) != Real(0)) {
                hist(k, 0) = 0; hist(k, 1) = 0; hist(k, 2) = 0;
              }
            }
            continue;
          }
          const Real dist = tsqrt(dist_sq);
          const Real delta = sum_r - dist;
          const Real inv_dist = Real(1) / dist;
          const Vec3<Real> n{dx * inv_dist, dy * inv_dist, dz * inv_dist};
          Vec3<Real> s{0, 0, 0};
          if constexpr (Model::has_tangential) s = load3(hist, k);
          const ContactResult<Real> res = hooke_history_k<Real, Model::has_tangential>(
              prm.table.pair[p.species(a)][p.species(b)], stiffness(k, 0), stiffness(k, 1), delta, n,
              load3(p.v, a) - load3(p.v, b), ra - Real(0.5) * delta, load3(p.w, a),
              rb - Real(0.5) * delta, load3(p.w, b), prm.dt, s);
          if constexpr (Model::has_tangential) store3(hist, k, s);
          if (i_is_a) { f = f + res.force_i; t = t + res.torque_i; }
          else        { f = f - res.force_i; t = t + res.torque_j; }
          const Real r_min = ra < rb ? ra : rb;
          if (delta * worst_radius > worst_delta * r_min) { worst_delta = delta; worst_radius = r_min; }
        }
        Real max_ratio = worst_delta / worst_radius;
        // rotating cylinder
        Vec3<Real> s_cyl{0, 0, 0};
        if constexpr (Model::has_tangential) s_cyl = load3(p.hist_cyl, i);
        const WallContact<Real> cyl = cylinder_contact<Real, Model::has_tangential>(prm.table.wall[si], prm.cyl_radius,
                                                                   prm.omega, prm.dt, xi, vi, wi, ri, mi, s_cyl);
        // write the history only when it changed (touching, or just separated)
        if constexpr (Model::has_tangential)
          if (cyl.touching || p.hist_cyl(i, 0) != Real(0) || p.hist_cyl(i, 1) != Real(0) || p.hist_cyl(i, 2) != Real(0))
            store3(p.hist_cyl, i, s_cyl);
        f = f + cyl.force;
        t = t + cyl.torque;
        if (cyl.overlap_ratio > max_ratio) max_ratio = cyl.overlap_ratio;
        p.wall_torque_x(i) = cyl.axial_torque_on_wall;
        if constexpr (Model::has_end_walls) {
          Vec3<Real> s_lo{0, 0, 0}, s_hi{0, 0, 0};
          if constexpr (Model::has_tangential) { s_lo = load3(p.hist_end_lo, i); s_hi = load3(p.hist_end_hi, i); }
          const WallContact<Real> lo = plate_contact<Real, Model::has_tangential>(prm.table.wall[si], Vec3<Real>{1, 0, 0},
                                                                 xi_axial, prm.dt, vi, wi, ri, mi, s_lo);
          const WallContact<Real> hi = plate_contact<Real, Model::has_tangential>(prm.table.wall[si], Vec3<Real>{-1, 0, 0},
                                                                 prm.length - xi_axial, prm.dt, vi, wi, ri, mi, s_hi);
          if constexpr (Model::has_tangential) { store3(p.hist_end_lo, i, s_lo); store3(p.hist_end_hi, i, s_hi); }
          f = f + lo.force + hi.force;
          t = t + lo.torque + hi.torque;
          if (lo.overlap_ratio > max_ratio) max_ratio = lo.overlap_ratio;
          if (hi.overlap_ratio > max_ratio) max_ratio = hi.overlap_ratio;
        }
        store3(p.f, i, f);
        store3(p.t, i, t);
        p.overlap_ratio(i) = max_ratio;
      });
}

}  // namespace tumbler
