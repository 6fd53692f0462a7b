// Small vector helpers for device code: 3-vectors as plain structs so that
// pair and wall laws read like the equations in physics.md. Kokkos 3.4 has
// no Kokkos::sqrt spelling we can rely on everywhere, so math goes through
// the wrappers here (one place to change per backend).
#pragma once
#include <Kokkos_Core.hpp>
#include <cmath>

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
