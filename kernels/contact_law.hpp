// The LIGGGHTS 3.8 `hooke` normal model with `tangential history`, as pure
// device functions (docs/model.md section 2, contact law; LIGGGHTS
// normal_model_hooke.h, tangential_model_history.h). Inputs per contact:
// effective radius and mass, overlap, normal, relative velocity, contact
// arms, spins; the history vector s is updated in place. Returns the force
// on "i" (n points from j to i) and the two torques. SI units throughout.
#pragma once
#include "math.hpp"

namespace tumbler {

constexpr int kMaxSpecies = 4;

// Material constants of one contact type, computed once on the host.
template <class Real>
struct ContactCoeffs {
  Real y_eff = 0;          // Y* (Pa)
  Real v_char_sq = 0;      // V^2, characteristic impact velocity squared
  Real damp_factor = 0;    // 4 / (1 + (pi / ln e)^2): gamma_n = sqrt(damp_factor m* kn)
  Real mu = 0;             // Coulomb friction coefficient
  Real kt_over_kn = 1;     // 1 (LIGGGHTS default) or 2/7
  Real gammat_over_gamman = 1;
};

// Contact constants for every species pair and species-wall pair, passed to
// kernels by value.
template <class Real>
struct ContactTable {
  ContactCoeffs<Real> pair[kMaxSpecies][kMaxSpecies];
  ContactCoeffs<Real> wall[kMaxSpecies];
  // Every pair entry equals pair[0][0] (one material for the scene): the
  // pair kernels then read no species. Set by make_contact_table after
  // comparing the entries; a table filled by hand keeps the lookups.
  bool uniform_pairs = false;
};

// kn = 16/15 sqrt(R*) Y* (15 m* V^2 / (16 sqrt(R*) Y*))^(1/5)
template <class Real>
KOKKOS_INLINE_FUNCTION Real hooke_kn(const ContactCoeffs<Real>& c, Real r_eff, Real m_eff) {
  const Real sqrt_r = tsqrt(r_eff);
  return Real(16) / Real(15) * sqrt_r * c.y_eff *
         tpow(Real(15) * m_eff * c.v_char_sq / (Real(16) * sqrt_r * c.y_eff), Real(0.2));
}

template <class Real>
struct ContactResult {
  Vec3<Real> force_i;    // on i; -force_i acts on j
  Vec3<Real> torque_i;   // -c_i (n x F_t)
  Vec3<Real> torque_j;   // -c_j (n x F_t)
  Vec3<Real> history;    // tangential history after the step
};

// m* = m_a m_b / (m_a + m_b) (commutative: the same bits in either order)
template <class Real>
KOKKOS_INLINE_FUNCTION Real pair_mass(Real ma, Real mb) { return ma * mb / (ma + mb); }

// gamma_n = sqrt(4 m* kn / (1 + (pi / ln e)^2))
template <class Real>
KOKKOS_INLINE_FUNCTION Real hooke_gamma_n(Real damp_factor, Real m_eff, Real kn) {
  return tsqrt(damp_factor * m_eff * kn);
}
template <class Real>
KOKKOS_INLINE_FUNCTION Real hooke_gamma_n(const ContactCoeffs<Real>& c, Real m_eff, Real kn) {
  return hooke_gamma_n(c.damp_factor, m_eff, kn);
}

// The law's coefficients for one contact: its kn and gamma_n, and the
// ratios of its ContactCoeffs. Real may be a simd type (host pair kernels).
template <class Real>
struct LawCoeffs {
  Real mu;                  // Coulomb friction coefficient
  Real kt_over_kn;          // kt = kt_over_kn kn
  Real gammat_over_gamman;  // gamma_t = gammat_over_gamman gamma_n
  Real kn;
  Real gamma_n;
};
template <class Real>
KOKKOS_INLINE_FUNCTION LawCoeffs<Real> law_coeffs(const ContactCoeffs<Real>& c, Real kn, Real gamma_n) {
  return {c.mu, c.kt_over_kn, c.gammat_over_gamman, kn, gamma_n};
}

// Where and how two bodies meet: overlap delta > 0, unit normal n from j to
// i, dv = v_i - v_j at the centres, contact arms c_i, c_j (R - delta/2; 0
// for a wall's side) and spins w_i, w_j.
template <class Real>
struct ContactKinematics {
  Real delta;
  Vec3<Real> n, dv;
  Real c_i;
  Vec3<Real> w_i;
  Real c_j;
  Vec3<Real> w_j;
};

// One contact over one step dt. s: tangential history (elastic
// displacement) before the step; the result carries it after. Real may be a
// simd type, so the law is branch-free.
template <class Real, bool HasTangential>
KOKKOS_FORCEINLINE_FUNCTION ContactResult<Real> hooke_history_k(const LawCoeffs<Real>& k,
                                                                const ContactKinematics<Real>& q, Real dt,
                                                                Vec3<Real> s) {
  const Vec3<Real>& n = q.n;
  const Vec3<Real>& dv = q.dv;
  const Real kn = k.kn, gamma_n = k.gamma_n, delta = q.delta;
  const Real v_n = dot(dv, n);
  const Real f_n = kn * delta - gamma_n * v_n;  // may turn slightly attractive
  ContactResult<Real> r;
  r.force_i = f_n * n;
  r.torque_i = {0, 0, 0};
  r.torque_j = {0, 0, 0};
  if constexpr (HasTangential) {
    const Vec3<Real> v_t = dv - v_n * n - cross(q.c_i * q.w_i + q.c_j * q.w_j, n);
    const Real kt = k.kt_over_kn * kn;
    const Real gamma_t = k.gammat_over_gamman * gamma_n;
    s = s + dt * v_t;
    s = s - dot(s, n) * n;  // project onto the tangent plane, no rescaling
    const Real ft_max = k.mu * tfabs(f_n);
    const Real s_sq = dot(s, s);
    // slip: capped at mu |F_n|, no damping, and the history follows the cap
    // (s = -f_t / kt). Both branches are computed and one is selected, so the
    // pair kernels vectorize across lanes (host) without changing a bit.
    const auto slip = kt * kt * s_sq > ft_max * ft_max;  // a bool, or a mask over lanes
    const Real ratio = ft_max / (kt * tsqrt(s_sq));  // inf/NaN when s = 0: then not selected
    const Vec3<Real> f_slip = (-ratio * kt) * s, s_slip = ratio * s;
    const Vec3<Real> f_stick = (-kt) * s - gamma_t * v_t;
    const Vec3<Real> f_t = select(slip, f_slip, f_stick);
    s = select(slip, s_slip, s);
    r.force_i = r.force_i + f_t;
    const Vec3<Real> nxft = cross(n, f_t);
    r.torque_i = (-q.c_i) * nxft;
    r.torque_j = (-q.c_j) * nxft;
  }
  r.history = s;
  return r;
}

}  // namespace tumbler
