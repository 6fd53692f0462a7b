// The wall forces on a particle (the cylinder, and the end plates of a
// walled scene), added to its pair sums and stored with them: the last step
// of both pair strategies for each owned particle. (Gravity starts each
// row's sum, see RowSum.)
#pragma once
#include "force_params.hpp"
#include "particles.hpp"
#include "walls.hpp"

namespace tumbler {

// Walls and gravity for owned particle i, added to its pair sums; stores
// f, t, the largest wall overlap ratio and the wall torque.
template <class Model, class Space, class Real>
KOKKOS_FORCEINLINE_FUNCTION void finish_particle(const ForceParams<Real>& prm, const Particles<Real, Space>& p, int i,
                                                 Vec3<Real> f, Vec3<Real> t) {
  Real max_ratio = 0;
  const Real ri = p.radius(i), mi = p.mass(i), wall_const = p.wall_const(i);
  const int si = p.species(i);
  const Vec3<Real> xi = load3(p.x, i), vi = load3(p.v, i), wi = load3(p.w, i);
  Vec3<Real> s_cyl{0, 0, 0};
  if constexpr (Model::has_tangential) s_cyl = load3(p.hist_cyl, i);
  const WallContact<Real> cyl = cylinder_contact<Real, Model::has_tangential, typename Model::normal, typename Model::rolling>(prm.table.wall[si], wall_const, prm.cyl_radius,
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
    const WallContact<Real> lo = plate_contact<Real, Model::has_tangential, typename Model::normal, typename Model::rolling>(prm.table.wall[si], wall_const, Vec3<Real>{1, 0, 0},
                                                                           xi.x, prm.dt, vi, wi, ri, mi, s_lo);
    const WallContact<Real> hi = plate_contact<Real, Model::has_tangential, typename Model::normal, typename Model::rolling>(prm.table.wall[si], wall_const, Vec3<Real>{-1, 0, 0},
                                                                           prm.length - xi.x, prm.dt, vi, wi, ri, mi, s_hi);
    if constexpr (Model::has_tangential) { store3(p.hist_end_lo, i, s_lo); store3(p.hist_end_hi, i, s_hi); }
    f = f + lo.force + hi.force;
    t = t + lo.torque + hi.torque;
    if (lo.overlap_ratio > max_ratio) max_ratio = lo.overlap_ratio;
    if (hi.overlap_ratio > max_ratio) max_ratio = hi.overlap_ratio;
  }
  store3(p.f, i, f);
  store3(p.t, i, t);
  p.overlap_ratio(i) = max_ratio;
}

}  // namespace tumbler
