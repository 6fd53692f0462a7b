// Backend portability: one kernel on every enabled backend; the whole
// pipeline gives bitwise the same trajectory on Serial and OpenMP; an MPI
// smoke test that runs at 2 ranks under CTest.
#include <catch2/catch.hpp>
#include <mpi.h>

#include "../kernels/integrate.hpp"
#include <random>

#include "helpers.hpp"

using namespace tumbler;
using namespace tumbler::test;

TEMPLATE_LIST_TEST_CASE("a Kokkos kernel runs on every backend", "[backend]", EnabledBackends) {
  Particles<double, TestType> p;
  p.reserve(100, false);
  p.n_local = 100;
  Kokkos::parallel_for("test::init", Kokkos::RangePolicy<TestType>(0, 100), KOKKOS_LAMBDA(int i) {
    p.mass(i) = 2.0; p.radius(i) = 0.5;
    for (int d = 0; d < 3; ++d) { p.f(i, d) = 4.0; p.t(i, d) = 0; p.v(i, d) = 0; p.w(i, d) = 0; p.x(i, d) = i; p.x_build(i, d) = i; }
  });
  const double disp_sq = integrate_first_half(TestType(), 0.5, p);
  auto v = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.v);
  CHECK(v(42, 1) == 0.5);                            // 0.5 dt f/m = 0.25 * 4 / 2
  CHECK(disp_sq == Approx(3 * 0.25 * 0.25));         // x += dt v = 0.25 per axis
}

TEMPLATE_LIST_TEST_CASE("the fused second half + first half kick is bitwise the two kernels in turn", "[backend][bitwise]",
                        EnabledBackends) {
  const int n = 257;
  Particles<double, TestType> split, fused;
  for (auto* p : {&split, &fused}) { p->reserve(n, false); p->n_local = n; }
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  auto fill = [&](auto view, double scale, double offset) {
    auto h = Kokkos::create_mirror_view(view);
    for (std::size_t i = 0; i < h.extent(0); ++i)
      for (std::size_t d = 0; d < h.extent(1); ++d) h(i, d) = offset + scale * u(rng);
    Kokkos::deep_copy(view, h);
  };
  fill(split.x, 0.01, 0.05); fill(split.x_build, 0.01, 0.05); fill(split.v, 0.3, 0);
  fill(split.w, 30, 0); fill(split.f, 1e-2, 0); fill(split.t, 1e-5, 0);
  auto hm = Kokkos::create_mirror_view(split.mass);
  auto hr = Kokkos::create_mirror_view(split.radius);
  for (int i = 0; i < n; ++i) { hr(i) = 1e-3 * (1.5 + u(rng)); hm(i) = 2500 * 4.18879 * hr(i) * hr(i) * hr(i); }
  Kokkos::deep_copy(split.mass, hm); Kokkos::deep_copy(split.radius, hr);
  for (auto pair : {std::make_pair(fused.x, split.x), std::make_pair(fused.x_build, split.x_build),
                    std::make_pair(fused.v, split.v), std::make_pair(fused.w, split.w),
                    std::make_pair(fused.f, split.f), std::make_pair(fused.t, split.t)})
    Kokkos::deep_copy(pair.first, pair.second);
  Kokkos::deep_copy(fused.mass, split.mass); Kokkos::deep_copy(fused.radius, split.radius);
  const double dt = 2e-6;
  integrate_second_half(TestType(), dt, split);
  const double d_split = integrate_first_half(TestType(), dt, split);
  const double d_fused = integrate_first_half(TestType(), dt, fused, true);
  CHECK(d_split == d_fused);
  for (auto pair : {std::make_pair(fused.x, split.x), std::make_pair(fused.v, split.v), std::make_pair(fused.w, split.w)}) {
    auto a = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), pair.first);
    auto b = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), pair.second);
    for (int i = 0; i < n; ++i)
      for (int d = 0; d < 3; ++d) REQUIRE(a(i, d) == b(i, d));
  }
}

namespace {
Scene small_tumbler() {
  return make_scene({"seed=3", "tumbler.diameter=0.04", "tumbler.length=0.03", "tumbler.rpm=30.0", "tumbler.fill=0.3",
                     "species.large.diameter=0.004", "species.large.spread=0.05", "species.small.spread=0.05",
                     "gravity.g=9.81"});
}
}  // namespace

#if TUMBLER_HAS_EXTRA_SERIAL
TEST_CASE("Serial and the default backend give bitwise the same trajectory", "[backend][bitwise]") {
  TUMBLER_SKIP_ON_GPU(Kokkos::DefaultExecutionSpace,
                      "device code contracts multiply-adds into FMAs and has its own pow and sqrt, so a GPU "
                      "trajectory follows the host's to rounding, not bitwise (perf/gpu_check.sh compares the two "
                      "final states, perf/parity.py)");
  const Scene s = small_tumbler();
  HostParticles initial = insert_particles(s);
  REQUIRE(initial.size() > 400);
  std::mt19937 rng(1);  // random velocities: contacts from the first steps on
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (auto& v : initial.v) v = u(rng);
  Simulation<double, Kokkos::Serial> serial(s, initial);
  Simulation<double> parallel(s, initial);
  serial.run_steps(2000);
  parallel.run_steps(2000);
  const HostParticles a = serial.particles_by_gid(), b = parallel.particles_by_gid();
  INFO(initial.size() << " particles, " << Kokkos::DefaultExecutionSpace::name() << " vs Serial");
  REQUIRE(a.size() == b.size());
  CHECK(a.x == b.x);
  CHECK(a.v == b.v);
  CHECK(a.w == b.w);
  CHECK(serial.measure().n_contacts > 10);  // it was a real test with contacts
}
#endif

TEST_CASE("MPI runs at the size CTest asks for", "[mpi]") {
  int size = 0, rank = 0;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  int sum = 0;
  MPI_Allreduce(&rank, &sum, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
  CHECK(sum == size * (size - 1) / 2);
  // each rank runs the pipeline on the same scene: identical results
  Simulation<double> sim(small_tumbler(), insert_particles(small_tumbler()));
  sim.run_steps(50);
  double x0 = sim.particles_by_gid().x[0], x0_root = x0;
  MPI_Bcast(&x0_root, 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  CHECK(x0 == x0_root);
}
