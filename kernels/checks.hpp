// Cheap whole-state checks and global measures, run at rebuilds and output
// steps: the first particle (lowest index) that is non-finite or outside the
// tumbler, the largest overlap ratio, kinetic energy, the axial torques on
// the cylinder and the end plates, number of touching pairs. Reductions over
// owned particles.
#pragma once
#include "math.hpp"
#include "neighbor.hpp"

namespace tumbler {

enum class Fault : int { none = 0, non_finite = 1, outside = 2 };

struct FaultReport {
  int index = -1;  // owned index of the first faulty particle
  Fault kind = Fault::none;
};

// Outside: centre beyond the cylinder radius, or beyond the end plates.
template <class Space, class Real>
FaultReport find_fault(const Space& space, const Particles<Real, Space>& p, Real cyl_radius,
                       Real length, bool end_walls) {
  int first = p.n_local;
  Kokkos::parallel_reduce(
      "tumbler::checks::fault", Kokkos::RangePolicy<Space>(space, 0, p.n_local),
      KOKKOS_LAMBDA(int i, int& acc) {
        bool bad = false;
        for (int d = 0; d < 3; ++d)
          bad = bad || !tisfinite(p.x(i, d)) || !tisfinite(p.v(i, d)) || !tisfinite(p.w(i, d));
        const Real rho_sq = p.x(i, 1) * p.x(i, 1) + p.x(i, 2) * p.x(i, 2);
        bad = bad || rho_sq > cyl_radius * cyl_radius;
        if (end_walls) bad = bad || p.x(i, 0) < Real(0) || p.x(i, 0) > length;
        if (bad && i < acc) acc = i;
      },
      Kokkos::Min<int>(first));
  FaultReport r;
  if (first >= p.n_local) return r;
  r.index = first;
  auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), Kokkos::subview(p.x, first, Kokkos::ALL));
  auto hv = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), Kokkos::subview(p.v, first, Kokkos::ALL));
  bool finite = true;
  for (int d = 0; d < 3; ++d) finite = finite && std::isfinite(double(h(d))) && std::isfinite(double(hv(d)));
  r.kind = finite ? Fault::outside : Fault::non_finite;
  return r;
}

template <class Real>
struct StateMeasures {
  double kinetic_energy = 0;    // translational + rotational (J)
  double max_overlap_ratio = 0; // largest delta / smaller radius
  int max_overlap_index = -1;
  double wall_torque = 0;       // axial torque of the particles on the cylinder (N m)
  double plate_torque[2] = {0, 0};  // ... on the end plates at x = 0 and x = L (end walls only)
  long n_contacts = 0;          // touching particle pairs (each counted once)
};

template <class Space, class Real>
StateMeasures<Real> measure_state(const Space& space, const Particles<Real, Space>& p,
                                  const NeighborList<Real, Space>& list, Real length, bool end_walls) {
  StateMeasures<Real> m;
  double ke = 0, torque = 0;
  Kokkos::parallel_reduce(
      "tumbler::checks::energy", Kokkos::RangePolicy<Space>(space, 0, p.n_local),
      KOKKOS_LAMBDA(int i, double& e, double& tq) {
        const double mass = p.mass(i), r = p.radius(i);
        double v2 = 0, w2 = 0;
        for (int d = 0; d < 3; ++d) { v2 += double(p.v(i, d)) * p.v(i, d); w2 += double(p.w(i, d)) * p.w(i, d); }
        e += 0.5 * mass * v2 + 0.5 * 0.4 * mass * r * r * w2;
        tq += p.wall_torque_x(i);
      },
      ke, torque);
  if (end_walls) {
    double lo = 0, hi = 0;
    Kokkos::parallel_reduce(
        "tumbler::checks::plate_torque", Kokkos::RangePolicy<Space>(space, 0, p.n_local),
        KOKKOS_LAMBDA(int i, double& a, double& b) {
          a += p.plate_torque_x(i, 0);
          b += p.plate_torque_x(i, 1);
        },
        lo, hi);
    m.plate_torque[0] = lo;
    m.plate_torque[1] = hi;
  }
  // Each particle's largest overlap: its walls' (stored by the force kernel)
  // and its pairs', measured here from the positions of the last force
  // evaluation with the same operations in the same (canonical) orientation,
  // so the same bits as the force kernel would give; the force kernels then
  // carry no ratio per pair.
  const auto offsets = list.offsets;
  const auto nbr = list.nbr;
  Kokkos::MaxLoc<double, int>::value_type ml;
  Kokkos::parallel_reduce(
      "tumbler::checks::overlap", Kokkos::RangePolicy<Space>(space, 0, p.n_local),
      KOKKOS_LAMBDA(int i, Kokkos::MaxLoc<double, int>::value_type& acc) {
        Real worst = p.overlap_ratio(i);
        for (int k = offsets(i); k < offsets(i + 1); ++k) {
          const PairGeometry<Real> g = pair_geometry(length, p, list, i, k, p.gid(i) < p.gid(nbr(k)));
          if (!g.touching) continue;
          const Real dist = tsqrt(g.dx * g.dx + g.dy * g.dy + g.dz * g.dz);
          const Real ratio = ((g.ra + g.rb) - dist) / (g.ra < g.rb ? g.ra : g.rb);
          if (ratio > worst) worst = ratio;
        }
        if (double(worst) > acc.val) { acc.val = worst; acc.loc = i; }
      },
      Kokkos::MaxLoc<double, int>(ml));
  long contacts = 0;
  Kokkos::parallel_reduce(
      "tumbler::checks::contacts", Kokkos::RangePolicy<Space>(space, 0, p.n_local),
      KOKKOS_LAMBDA(int i, long& c) {
        for (int k = offsets(i); k < offsets(i + 1); ++k) {
          if (p.gid(nbr(k)) < p.gid(i)) continue;  // count each pair once
          if (pair_geometry(length, p, list, i, k, true).touching) ++c;
        }
      },
      contacts);
  m.kinetic_energy = ke;
  m.wall_torque = torque;
  m.max_overlap_ratio = p.n_local > 0 ? ml.val : 0;
  m.max_overlap_index = p.n_local > 0 ? ml.loc : -1;
  m.n_contacts = contacts;
  return m;
}

}  // namespace tumbler
