// Small vector helpers for device code: 3-vectors as plain structs so that
// pair and wall laws read like the equations in docs/model.md. Kokkos 3.4 has
// no Kokkos::sqrt spelling we can rely on everywhere, so math goes through
// the wrappers here (one place to change per backend).
#pragma once
#include <Kokkos_Core.hpp>
#include <cmath>
#include <type_traits>

// Host SIMD lanes for the pair kernels (kernels/pair_lanes.hpp): the contact law
// is a template on its number type, so it also runs on std::experimental::simd
// values, several pairs at once. Used where the standard library has it and
// the code is not compiled for a GPU; -DTUMBLER_HOST_LANES=1 turns it off.
#if !defined(TUMBLER_HOST_LANES) && !defined(__CUDACC__) && !defined(__HIPCC__) && defined(__has_include)
#if __has_include(<experimental/simd>)
#define TUMBLER_HOST_SIMD 1
#include <experimental/simd>
#endif
#endif

namespace tumbler {

template <class Real>
struct Vec3 {
  Real x, y, z;
};

template <class Real>
KOKKOS_INLINE_FUNCTION Real tsqrt(Real a) { using std::sqrt; return sqrt(a); }
template <class Real>
KOKKOS_INLINE_FUNCTION Real tfabs(Real a) { using std::fabs; return fabs(a); }
template <class Real>
KOKKOS_INLINE_FUNCTION Real tfloor(Real a) { using std::floor; return floor(a); }
template <class Real>
KOKKOS_INLINE_FUNCTION Real tpow(Real a, Real b) { using std::pow; return pow(a, b); }
template <class Real>
KOKKOS_INLINE_FUNCTION Real tatan2(Real y, Real x) { using std::atan2; return atan2(y, x); }
template <class Real>
KOKKOS_INLINE_FUNCTION bool tisfinite(Real a) { using std::isfinite; return isfinite(a); }

template <class Real>
KOKKOS_INLINE_FUNCTION Vec3<Real> operator+(Vec3<Real> a, Vec3<Real> b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
template <class Real>
KOKKOS_INLINE_FUNCTION Vec3<Real> operator-(Vec3<Real> a, Vec3<Real> b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
template <class Real>
KOKKOS_INLINE_FUNCTION Vec3<Real> operator-(Vec3<Real> a) { return {-a.x, -a.y, -a.z}; }
template <class Real>
KOKKOS_INLINE_FUNCTION Vec3<Real> operator*(Real s, Vec3<Real> a) { return {s * a.x, s * a.y, s * a.z}; }
template <class Real>
KOKKOS_INLINE_FUNCTION Real dot(Vec3<Real> a, Vec3<Real> b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
template <class Real>
KOKKOS_INLINE_FUNCTION Vec3<Real> cross(Vec3<Real> a, Vec3<Real> b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

// a ? b : c, also lane by lane (a a mask, b and c simd values), so that the
// contact law has no branches.
template <class Real>
KOKKOS_INLINE_FUNCTION std::enable_if_t<std::is_arithmetic_v<Real>, Real> select(bool a, Real b, Real c) {
  return a ? b : c;
}
#ifdef TUMBLER_HOST_SIMD
template <class T, class Abi>
inline std::experimental::simd<T, Abi> tsqrt(const std::experimental::simd<T, Abi>& a) { return std::experimental::sqrt(a); }
template <class T, class Abi>
inline std::experimental::simd<T, Abi> tfabs(const std::experimental::simd<T, Abi>& a) { return std::experimental::abs(a); }
template <class T, class Abi>
inline std::experimental::simd<T, Abi> select(const std::experimental::simd_mask<T, Abi>& a,
                                              const std::experimental::simd<T, Abi>& b,
                                              const std::experimental::simd<T, Abi>& c) {
#if defined(__clang__)
  // Clang 14 with libstdc++ 12: where(mask, r) = b writes the wrong lanes
  // with AVX-512 masks (tests/test_simd.cpp, [simd]); lane by lane is right.
  return std::experimental::simd<T, Abi>([&](auto l) { return a[l] ? b[l] : c[l]; });
#else
  std::experimental::simd<T, Abi> r = c;
  std::experimental::where(a, r) = b;
  return r;
#endif
}
#endif
template <class Mask, class Real>
KOKKOS_INLINE_FUNCTION Vec3<Real> select(const Mask& a, Vec3<Real> b, Vec3<Real> c) {
  return {select(a, b.x, c.x), select(a, b.y, c.y), select(a, b.z, c.z)};
}

// Row i of an N x 3 view as a Vec3, and back.
template <class View>
KOKKOS_INLINE_FUNCTION Vec3<typename View::value_type> load3(const View& v, int i) {
  return {v(i, 0), v(i, 1), v(i, 2)};
}
template <class View, class Real>
KOKKOS_INLINE_FUNCTION void store3(const View& v, int i, Vec3<Real> a) {
  v(i, 0) = a.x; v(i, 1) = a.y; v(i, 2) = a.z;
}

}  // namespace tumbler
