// The run's guards in words: what a fault found by kernels/checks.hpp
// (find_fault, measure_state) means for the user, the particle named with
// where it was and how fast, and what to change. Host code; the
// Simulation raises the message as a RunFault (exit 3).
#pragma once
#include <sstream>
#include <string>

#include "../../kernels/checks.hpp"

namespace tumbler {

// Particle i (owned index) named by its global id, with its position and
// velocity, at this step.
template <class Real, class Space>
std::string describe_particle(const Particles<Real, Space>& p, int i, long step, double time) {
  auto hx = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), Kokkos::subview(p.x, i, Kokkos::ALL));
  auto hv = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), Kokkos::subview(p.v, i, Kokkos::ALL));
  auto hg = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), Kokkos::subview(p.gid, i));
  std::ostringstream o;
  o << "particle " << hg() << " at step " << step << " (t = " << time << " s), position (" << hx(0) << ", " << hx(1)
    << ", " << hx(2) << ") m, velocity (" << hv(0) << ", " << hv(1) << ", " << hv(2) << ") m/s";
  return o.str();
}

// The message for this rank's state (empty: nothing wrong): a non-finite
// value or a particle outside the tumbler first, else an overlap above
// guards.max_overlap_fraction.
template <class Real, class Space>
std::string guard_message(const FaultReport& fault, const StateMeasures<Real>& m, double max_overlap_fraction,
                          const Particles<Real, Space>& p, long step, double time) {
  if (fault.kind == Fault::non_finite)
    return "non-finite state: " + describe_particle(p, fault.index, step, time) +
           ". Likely cause: time.dt too large for the contact stiffness, or an overlapping insertion.";
  if (fault.kind == Fault::outside)
    return "particle left the tumbler: " + describe_particle(p, fault.index, step, time) +
           ". Likely cause: time.dt too large (contacts pass through the wall), or a wall speed too high.";
  if (m.max_overlap_ratio > max_overlap_fraction) {
    std::ostringstream o;
    o << "overlap " << m.max_overlap_ratio << " of the smaller radius exceeds guards.max_overlap_fraction = "
      << max_overlap_fraction << ": " << describe_particle(p, m.max_overlap_index, step, time)
      << ". Likely cause: particles too soft for their speed (raise material.characteristic_velocity or "
         "material.youngs_modulus) or time.dt too large.";
    return o.str();
  }
  return {};
}

}  // namespace tumbler
