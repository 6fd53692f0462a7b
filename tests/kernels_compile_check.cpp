// Compile-only instantiation of every device kernel for the build's default
// execution space (used by the CUDA compile-only CI build: nothing runs).
#include "checks.hpp"
#include "forces.hpp"
#include "halo.hpp"
#include "integrate.hpp"
#include "reorder.hpp"

namespace tumbler {
using Space = Kokkos::DefaultExecutionSpace;
template <class Real>
void instantiate_all() {
  Particles<Real, Space> p;
  HaloPlan<Space> halo;
  Bins<Space> bins;
  NeighborList<Real, Space> list, out;
  ForceParams<Real> prm{};
  const Real lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
  const CellGrid<Real> grid = make_grid(lo, hi, Real(0.1));
  Kokkos::View<int*, Space::memory_space> rows("rows", 1);
  plan_periodic_halo(Space(), Real(1), Real(0.1), p, halo);
  refresh_self_halo(Space(), halo, p, true);
  bin_particles(Space(), grid, Real(1), p, 0, bins);
  build_neighbor_list(Space(), grid, bins, p, Real(1), Real(0.01), list, Kokkos::View<const int*, Space::memory_space>(rows), true, out);
  wrap_axial(Space(), Real(1), p);
  permute_particles(Space(), p, Kokkos::View<const int*, Space::memory_space>(rows));
  compute_forces<ContactModel<true, false>>(Space(), prm, p, list);
  compute_forces<ContactModel<true, true>>(Space(), prm, p, list);
  compute_forces<ContactModel<false, false>>(Space(), prm, p, list);
  integrate_first_half(Space(), Real(1e-6), p);
  integrate_second_half(Space(), Real(1e-6), p);
  find_fault(Space(), p, Real(1), Real(1), false);
  measure_state(Space(), p, list, Real(1));
}
template void instantiate_all<double>();
template void instantiate_all<float>();
}  // namespace tumbler
