// The wall forces on a particle (the cylinder, and the end plates of a
// walled scene), added to its pair sums and stored with them: the last step
// of both pair strategies for each owned particle. (Gravity starts each
// row's sum, see RowSum.)
#pragma once
#include "force_params.hpp"
#include "particles.hpp"
#include "walls.hpp"

namespace tumbler {

// Particle i's history against a wall (Model::history_width values: the
// tangential 3, then the rolling model's).
template <class Model, class View, class Real>
KOKKOS_FORCEINLINE_FUNCTION void load_wall_history(const View& h, int i, Vec3<Real>& s, Vec3<Real>& roll) {
  s = {h(i, 0), h(i, 1), h(i, 2)};
  if constexpr (Model::rolling::history_width > 0) {
    constexpr int o = Model::rolling_offset;
    roll = {h(i, o), h(i, o + 1), h(i, o + 2)};
  }
}
template <class Model, class View, class Real>
KOKKOS_FORCEINLINE_FUNCTION void store_wall_history(const View& h, int i, const Vec3<Real>& s, const Vec3<Real>& roll) {
  h(i, 0) = s.x; h(i, 1) = s.y; h(i, 2) = s.z;
  if constexpr (Model::rolling::history_width > 0) {
    constexpr int o = Model::rolling_offset;
    h(i, o) = roll.x; h(i, o + 1) = roll.y; h(i, o + 2) = roll.z;
  }
}
template <class Model, class View>
KOKKOS_FORCEINLINE_FUNCTION bool carries_wall_history(const View& h, int i) {
  bool any = false;
  for (int d = 0; d < Model::history_width; ++d) any = any || h(i, d) != 0;
  return any;
}

// Walls and gravity for owned particle i, added to its pair sums; stores
// f, t, the largest wall overlap ratio and the axial torques on the walls.
template <class Model, class Space, class Real>
KOKKOS_FORCEINLINE_FUNCTION void finish_particle(const ForceParams<Real>& prm, const Particles<Real, Space>& p, int i,
                                                 Vec3<Real> f, Vec3<Real> t) {
  Real max_ratio = 0;
  const Real ri = p.radius(i), mi = p.mass(i), wall_const = p.wall_const(i);
  const int si = p.species(i);
  const Vec3<Real> xi = load3(p.x, i), vi = load3(p.v, i), wi = load3(p.w, i);
  using Normal = typename Model::normal;
  using Rolling = typename Model::rolling;
  constexpr bool tangential = Model::has_tangential;
  Vec3<Real> s_cyl{0, 0, 0}, r_cyl{0, 0, 0};
  if constexpr (tangential) load_wall_history<Model>(p.hist_cyl, i, s_cyl, r_cyl);
  const WallContact<Real> cyl = cylinder_contact<Real, tangential, Normal, Rolling>(
      prm.table.wall[si], wall_const, prm.cyl_radius, prm.omega, prm.dt, xi, vi, wi, ri, mi, s_cyl, r_cyl);
  // write the history only when it changed (touching, or just separated)
  if constexpr (tangential)
    if (cyl.touching || carries_wall_history<Model>(p.hist_cyl, i)) store_wall_history<Model>(p.hist_cyl, i, s_cyl, r_cyl);
  f = f + cyl.force;
  t = t + cyl.torque;
  if (cyl.overlap_ratio > max_ratio) max_ratio = cyl.overlap_ratio;
  p.wall_torque_x(i) = cyl.axial_torque_on_wall;
  if constexpr (Model::has_end_walls) {
    constexpr bool turning = Model::plates_turn;
    Vec3<Real> s_lo{0, 0, 0}, s_hi{0, 0, 0}, r_lo{0, 0, 0}, r_hi{0, 0, 0};
    if constexpr (tangential) {
      load_wall_history<Model>(p.hist_end_lo, i, s_lo, r_lo);
      load_wall_history<Model>(p.hist_end_hi, i, s_hi, r_hi);
    }
    const WallContact<Real> lo = plate_contact<Real, tangential, Normal, Rolling, turning>(
        prm.table.plate[si], wall_const, Vec3<Real>{1, 0, 0}, xi.x, prm.omega, prm.dt, xi, vi, wi, ri, mi, s_lo, r_lo);
    const WallContact<Real> hi = plate_contact<Real, tangential, Normal, Rolling, turning>(
        prm.table.plate[si], wall_const, Vec3<Real>{-1, 0, 0}, prm.length - xi.x, prm.omega, prm.dt, xi, vi, wi, ri,
        mi, s_hi, r_hi);
    if constexpr (tangential) {
      store_wall_history<Model>(p.hist_end_lo, i, s_lo, r_lo);
      store_wall_history<Model>(p.hist_end_hi, i, s_hi, r_hi);
    }
    f = f + lo.force + hi.force;
    t = t + lo.torque + hi.torque;
    if (lo.overlap_ratio > max_ratio) max_ratio = lo.overlap_ratio;
    if (hi.overlap_ratio > max_ratio) max_ratio = hi.overlap_ratio;
    p.plate_torque_x(i, 0) = lo.axial_torque_on_wall;
    p.plate_torque_x(i, 1) = hi.axial_torque_on_wall;
  }
  store3(p.f, i, f);
  store3(p.t, i, t);
  p.overlap_ratio(i) = max_ratio;
}

}  // namespace tumbler
