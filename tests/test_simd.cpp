// The number-type functions the contact law runs on (kernels/math.hpp) give,
// lane by lane on host simd values, bitwise the scalar results, with masks
// that mix true and false lanes (the pair kernels rely on it: W lanes must
// equal one pair at a time).
#include <catch2/catch.hpp>

#include <random>
#include <sstream>

#include "forces.hpp"
#include "math.hpp"

#ifdef TUMBLER_HOST_SIMD
namespace {
template <class Real>
void check_lanes() {
  using V = std::experimental::native_simd<Real>;
  constexpr int W = int(V::size());
  std::mt19937_64 gen(11);
  std::uniform_real_distribution<Real> u(Real(-2), Real(2));
  long wrong_select = 0, wrong_sqrt = 0, wrong_fabs = 0, wrong_div = 0, mixed_masks = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    Real a[W], b[W], c[W];
    for (int l = 0; l < W; ++l) { a[l] = u(gen); b[l] = u(gen); c[l] = u(gen); }
    const V va(a, std::experimental::element_aligned), vb(b, std::experimental::element_aligned),
        vc(c, std::experimental::element_aligned);
    const auto mask = va < vb;
    mixed_masks += std::experimental::any_of(mask) && !std::experimental::all_of(mask) ? 1 : 0;
    const V s = tumbler::select(mask, vb, vc), r = tumbler::tsqrt(tumbler::tfabs(va)), q = vb / vc;
    for (int l = 0; l < W; ++l) {
      wrong_select += s[l] != tumbler::select(a[l] < b[l], b[l], c[l]);
      wrong_sqrt += r[l] != tumbler::tsqrt(tumbler::tfabs(a[l]));
      wrong_fabs += tumbler::tfabs(va)[l] != tumbler::tfabs(a[l]);
      wrong_div += q[l] != b[l] / c[l];
    }
  }
  INFO("lanes " << W << ", trials with mixed masks " << mixed_masks);
  CHECK(mixed_masks > 10000);
  CHECK(wrong_select == 0);
  CHECK(wrong_sqrt == 0);
  CHECK(wrong_fabs == 0);
  CHECK(wrong_div == 0);
}
}  // namespace

TEST_CASE("simd lanes: select, sqrt, fabs and divide equal the scalar ones lane by lane", "[simd]") {
  check_lanes<double>();
  check_lanes<float>();
}
#else
// no host simd on this toolchain: the pair kernels take one pair at a time
TEST_CASE("simd lanes: not compiled on this toolchain, so one pair at a time", "[simd]") {
  CHECK(tumbler::lanes_of<Kokkos::DefaultHostExecutionSpace, double>() == 1);
  CHECK(tumbler::lanes_of<Kokkos::DefaultHostExecutionSpace, float>() == 1);
}
#endif
