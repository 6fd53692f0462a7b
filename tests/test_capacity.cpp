// The one growth rule of the device buffers (kernels/capacity.hpp), tested
// once for every buffer that follows it: the need plus a quarter, a buffer
// grown only when too small (grow) or also shrunk when far too large (fit),
// and the particles' growth keeping their contents.
#include <catch2/catch.hpp>

#include "../kernels/capacity.hpp"
#include "../kernels/particles.hpp"

using namespace tumbler;

TEST_CASE("buffers grow to their need plus a quarter, and per-slot buffers also shrink", "[capacity]") {
  for (const int need : {0, 1, 100, 12345, 1 << 24}) {
    INFO(need);
    CHECK(capacity_for(need) >= need + need / 4);
    CHECK(capacity_for(need) <= need + need / 4 + 64);
    CHECK(capacity_for(std::size_t(need)) == std::size_t(capacity_for(need)));
    CHECK_FALSE(should_resize(std::size_t(capacity_for(need)), need));
    CHECK(should_resize(std::size_t(need), need + 1));  // too small
  }
  CHECK(should_resize(std::size_t(2 * capacity_for(1000)), 1000));  // twice the capacity: shrunk
  CHECK_FALSE(should_resize(std::size_t(1.2 * capacity_for(1000)), 1000));

  using View = Kokkos::View<int*, Kokkos::DefaultExecutionSpace::memory_space>;
  View v;
  CHECK(grow(v, "tumbler::test::grow", 1000));
  CHECK(v.extent(0) == std::size_t(capacity_for(1000)));
  CHECK(v.label() == "tumbler::test::grow");
  CHECK_FALSE(grow(v, "tumbler::test::grow", 1000 + 250));  // fits: left as it is
  CHECK(v.extent(0) == std::size_t(capacity_for(1000)));
  CHECK(grow(v, "tumbler::test::grow", 5000));
  CHECK(v.extent(0) == std::size_t(capacity_for(5000)));
  CHECK_FALSE(grow(v, "tumbler::test::grow", 10));  // grow never shrinks
  fit(v, "tumbler::test::fit", 10);                 // fit does
  CHECK(v.extent(0) == std::size_t(capacity_for(10)));
  CHECK(v.label() == "tumbler::test::fit");

  Kokkos::View<double**, Kokkos::DefaultExecutionSpace::memory_space> h;
  fit(h, "tumbler::test::hist", 100, 3);
  CHECK(h.extent(0) == std::size_t(capacity_for(100)));
  CHECK(h.extent(1) == 3);
  fit(h, "tumbler::test::hist", 100, 6);  // a wider history: reallocated
  CHECK(h.extent(1) == 6);
}

TEST_CASE("the particles grow by the same rule and keep their contents", "[capacity]") {
  Particles<double, Kokkos::DefaultExecutionSpace> p;
  p.reserve(100, false);
  REQUIRE(p.capacity() == capacity_for(100));
  Kokkos::parallel_for(
      "tumbler::test::fill", Kokkos::RangePolicy<Kokkos::DefaultExecutionSpace>(0, 100),
      KOKKOS_LAMBDA(int i) { p.radius(i) = 1.0 + i; });
  p.reserve(capacity_for(100), false);  // fits
  CHECK(p.capacity() == capacity_for(100));
  p.reserve(1000, false);
  CHECK(p.capacity() == capacity_for(1000));
  const auto r = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.radius);
  bool kept = true;
  for (int i = 0; i < 100; ++i) kept = kept && r(i) == 1.0 + i;
  CHECK(kept);
}
