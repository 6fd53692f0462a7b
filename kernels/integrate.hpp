// Velocity Verlet for translation and rotation, as LIGGGHTS' nve/sphere:
// half kick (v, w) with the forces of the last step, drift x; forces are then
// computed from x(n+1) and the half-step velocities; second half kick.
// Moment of inertia of a solid sphere I = 0.4 m R^2.
#pragma once
#include "particles.hpp"

namespace tumbler {

// Half a step's velocity change per unit force and per unit torque of
// particle i: the one definition both kick kernels use (so fused and split
// kicks stay bitwise the same).
template <class Space, class Real>
struct HalfKick {
  Real lin, rot;
  KOKKOS_FORCEINLINE_FUNCTION HalfKick(const Particles<Real, Space>& p, int i, Real half_dt) {
    const Real m = p.mass(i), r = p.radius(i);
    lin = half_dt / m;
    rot = half_dt / (Real(0.4) * m * r * r);
  }
};

// First half kick + drift over owned particles. Returns the largest squared
// displacement since the last neighbor build (drives the rebuild decision).
// With last_kick_pending, the previous step's second half kick (same forces)
// comes first in the same pass: the same operations in the same order as
// integrate_second_half followed by this kernel, so bitwise the split
// sequence, with one pass over the particles instead of two.
template <bool LastKickPending, class Space, class Real>
Real kick_drift(const Space& space, Real dt, const Particles<Real, Space>& p) {
  const Real half_dt = Real(0.5) * dt;
  Real max_disp_sq = 0;
  Kokkos::parallel_reduce(
      LastKickPending ? "tumbler::integrate::both_halves" : "tumbler::integrate::first_half",
      Kokkos::RangePolicy<Space>(space, 0, p.n_local),
      KOKKOS_LAMBDA(int i, Real& acc) {
        const HalfKick<Space, Real> k(p, i, half_dt);
        Real disp_sq = 0;
        for (int d = 0; d < 3; ++d) {
          Real v = p.v(i, d), w = p.w(i, d);
          const Real f = p.f(i, d), t = p.t(i, d);
          if (LastKickPending) {
            v += k.lin * f;
            w += k.rot * t;
          }
          v += k.lin * f;
          w += k.rot * t;
          p.v(i, d) = v;
          p.w(i, d) = w;
          p.x(i, d) += dt * v;
          const Real u = p.x(i, d) - p.x_build(i, d);
          disp_sq += u * u;
        }
        if (disp_sq > acc) acc = disp_sq;
      },
      Kokkos::Max<Real>(max_disp_sq));
  return max_disp_sq;
}

template <class Space, class Real>
Real integrate_first_half(const Space& space, Real dt, const Particles<Real, Space>& p, bool last_kick_pending = false) {
  return last_kick_pending ? kick_drift<true>(space, dt, p) : kick_drift<false>(space, dt, p);
}

template <class Space, class Real>
void integrate_second_half(const Space& space, Real dt, const Particles<Real, Space>& p) {
  const Real half_dt = Real(0.5) * dt;
  Kokkos::parallel_for(
      "tumbler::integrate::second_half", Kokkos::RangePolicy<Space>(space, 0, p.n_local), KOKKOS_LAMBDA(int i) {
        const HalfKick<Space, Real> k(p, i, half_dt);
        for (int d = 0; d < 3; ++d) {
          p.v(i, d) += k.lin * p.f(i, d);
          p.w(i, d) += k.rot * p.t(i, d);
        }
      });
}

}  // namespace tumbler
