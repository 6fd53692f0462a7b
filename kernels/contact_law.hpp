// Contact laws as types (docs/model.md section 2, contact law). A normal
// model gives each contact its stiffness and damping (HookeNormal: LIGGGHTS
// 3.8 `hooke`, kn fixed per pair; HertzNormal: `hertz`, kn and kt growing
// with sqrt(delta)); the tangential sub-model (`tangential history`) turns
// them into the tangential force and the new history. contact_force is the
// one function from a contact's kinematics and history to force, torques
// and new history; kernels take the normal model as a template parameter
// (ContactModel, force_params.hpp), so each scene runs only its own law.
// Inputs per contact: effective radius and mass, overlap, normal, relative
// velocity, contact arms, spins. SI units throughout.
#pragma once
#include "math.hpp"
#include "particles.hpp"

namespace tumbler {

// Material constants of one contact type, computed once on the host.
template <class Real>
struct ContactCoeffs {
  Real y_eff = 0;          // Y* (Pa)
  Real v_char_sq = 0;      // V^2, characteristic impact velocity squared
  Real damp_factor = 0;    // 4 / (1 + (pi / ln e)^2): gamma_n = sqrt(damp_factor m* kn)
  Real mu = 0;             // Coulomb friction coefficient
  Real kt_over_kn = 1;     // 1 (LIGGGHTS default) or 2/7
  Real gammat_over_gamman = 1;
  // Hertz (LIGGGHTS normal_model_hertz.h)
  Real g_eff = 0;          // G* (Pa)
  Real hertz_damp = 0;     // -2 sqrt(5/6) beta, beta = ln e / sqrt(ln^2 e + pi^2): gamma_n = hertz_damp sqrt(Sn m*)
  Real hertz_damp_t = 0;   // the same for gamma_t, or 0 without tangential damping
  Real mu_roll = 0;        // rolling friction coefficient (rolling resistance models)
};

// The one list of ContactCoeffs' fields, for the code that copies, gathers
// or compares them all: f(&ContactCoeffs<A>::x, &ContactCoeffs<B>::x) for
// every field x.
#if defined(__CUDACC__) && !defined(__clang__)
#pragma nv_exec_check_disable  // called with host lambdas on the host (the table's cast) and in kernels (the lanes)
#endif
template <class A, class B, class F>
KOKKOS_INLINE_FUNCTION void for_each_coeff(F&& f) {
  f(&ContactCoeffs<A>::y_eff, &ContactCoeffs<B>::y_eff);
  f(&ContactCoeffs<A>::v_char_sq, &ContactCoeffs<B>::v_char_sq);
  f(&ContactCoeffs<A>::damp_factor, &ContactCoeffs<B>::damp_factor);
  f(&ContactCoeffs<A>::mu, &ContactCoeffs<B>::mu);
  f(&ContactCoeffs<A>::kt_over_kn, &ContactCoeffs<B>::kt_over_kn);
  f(&ContactCoeffs<A>::gammat_over_gamman, &ContactCoeffs<B>::gammat_over_gamman);
  f(&ContactCoeffs<A>::g_eff, &ContactCoeffs<B>::g_eff);
  f(&ContactCoeffs<A>::hertz_damp, &ContactCoeffs<B>::hertz_damp);
  f(&ContactCoeffs<A>::hertz_damp_t, &ContactCoeffs<B>::hertz_damp_t);
  f(&ContactCoeffs<A>::mu_roll, &ContactCoeffs<B>::mu_roll);
}

// Contact constants for every species pair, species-cylinder pair and
// species-plate pair, passed to kernels by value. A plate differs from the
// cylinder in friction and restitution only (mu, and the damping from e), so
// the wall's normal-model constant (set_wall_stiffness) holds for both.
template <class Real>
struct ContactTable {
  ContactCoeffs<Real> pair[kMaxSpecies][kMaxSpecies];
  ContactCoeffs<Real> wall[kMaxSpecies];   // the cylinder
  ContactCoeffs<Real> plate[kMaxSpecies];  // the end plates (walled scenes)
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
  Vec3<Real> roll_history;  // rolling history after the step (a rolling model with one)
};

// m* = m_a m_b / (m_a + m_b) (commutative: the same bits in either order)
template <class Real>
KOKKOS_INLINE_FUNCTION Real pair_mass(Real ma, Real mb) { return ma * mb / (ma + mb); }

// gamma_n = sqrt(4 m* kn / (1 + (pi / ln e)^2))
template <class Real>
KOKKOS_INLINE_FUNCTION Real hooke_gamma_n(Real damp_factor, Real m_eff, Real kn) {
  return tsqrt(damp_factor * m_eff * kn);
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

// What a normal model gives one contact now: its stiffnesses and dampers.
template <class Real>
struct Stiffness {
  Real kn, kt, gamma_n, gamma_t;
};

// LIGGGHTS `hooke`: kn = 16/15 sqrt(R*) Y* (15 m* V^2 / (16 sqrt(R*) Y*))^(1/5)
// depends on the pair only, so its per-pair constant (kept per pair of a
// list, per particle for walls) is kn itself; kt = kt_over_kn kn,
// gamma_n = sqrt(4 m* kn / (1 + (pi / ln e)^2)), gamma_t = gamma_n (or 0).
struct HookeNormal {
  static constexpr const char* name = "hooke";
  template <class Real>
  KOKKOS_INLINE_FUNCTION static Real pair_constant(const ContactCoeffs<Real>& c, Real r_eff, Real m_eff) {
    return hooke_kn(c, r_eff, m_eff);
  }
  template <class Real, class Coeffs>
  KOKKOS_FORCEINLINE_FUNCTION static Stiffness<Real> stiffness(const Coeffs& c, Real kn, Real m_eff, Real /*delta*/) {
    const Real gamma_n = hooke_gamma_n(c.damp_factor, m_eff, kn);
    return {kn, c.kt_over_kn * kn, gamma_n, c.gammat_over_gamman * gamma_n};
  }
};

// LIGGGHTS `hertz`: with sqrt(R* delta), Sn = 2 Y* sqrt(R* delta),
// St = 8 G* sqrt(R* delta): kn = 4/3 Y* sqrt(R* delta), kt = St,
// gamma_n = -2 sqrt(5/6) beta sqrt(Sn m*), gamma_t likewise with St. Its
// per-pair constant is R* (R_i against a wall).
struct HertzNormal {
  static constexpr const char* name = "hertz";
  template <class Real>
  KOKKOS_INLINE_FUNCTION static Real pair_constant(const ContactCoeffs<Real>&, Real r_eff, Real) {
    return r_eff;
  }
  template <class Real, class Coeffs>
  KOKKOS_FORCEINLINE_FUNCTION static Stiffness<Real> stiffness(const Coeffs& c, Real r_eff, Real m_eff, Real delta) {
    const Real root = tsqrt(r_eff * delta);
    const Real sn = Real(2) * c.y_eff * root, st = Real(8) * c.g_eff * root;
    return {Real(4) / Real(3) * c.y_eff * root, st, c.hertz_damp * tsqrt(sn * m_eff), c.hertz_damp_t * tsqrt(st * m_eff)};
  }
};

template <class Real>
struct TangentialResult {
  Vec3<Real> force;    // on i
  Vec3<Real> history;  // after the step
};

// LIGGGHTS `tangential history`: the elastic displacement s grows by
// v_t dt and is projected onto the tangent plane (not rescaled); the force
// -kt s - gamma_t v_t while kt |s| <= mu |F_n|; on slip, -kt s capped at
// mu |F_n| with no damping, and s follows the cap (s = -F_t / kt). Both
// branches are computed and one selected, so the pair kernels vectorize
// across lanes (host) without changing a bit.
struct TangentialHistory {
  template <class Real>
  KOKKOS_FORCEINLINE_FUNCTION static TangentialResult<Real> force(const Stiffness<Real>& k, Real mu, Real f_n,
                                                                  const ContactKinematics<Real>& q, Real v_n, Real dt,
                                                                  Vec3<Real> s) {
    const Vec3<Real>& n = q.n;
    const Vec3<Real> v_t = q.dv - v_n * n - cross(q.c_i * q.w_i + q.c_j * q.w_j, n);
    const Real kt = k.kt, gamma_t = k.gamma_t;
    s = s + dt * v_t;
    s = s - dot(s, n) * n;  // project onto the tangent plane, no rescaling
    const Real ft_max = mu * tfabs(f_n);
    const Real s_sq = dot(s, s);
    const auto slip = kt * kt * s_sq > ft_max * ft_max;  // a bool, or a mask over lanes
    const Real ratio = ft_max / (kt * tsqrt(s_sq));  // inf/NaN when s = 0: then not selected
    const Vec3<Real> f_slip = (-ratio * kt) * s, s_slip = ratio * s;
    const Vec3<Real> f_stick = (-kt) * s - gamma_t * v_t;
    return {select(slip, f_slip, f_stick), select(slip, s_slip, s)};
  }
};

// Rolling resistance sub-models, for pairs and walls. w_rel: the spin of i
// less its partner's (the wall's, for a wall). torque() is the torque t of
// the model: -t acts on i, +t on j (LIGGGHTS' signs); k, delta and f_n (the
// whole normal force) are the contact's now, h its rolling history
// (history_width components, carried like the tangential one).
struct NoRolling {
  static constexpr bool active = false;
  static constexpr int history_width = 0;
  static constexpr const char* name = "none";
};

// LIGGGHTS `rolling_friction cdt`: a constant directional torque
// mu_r (kn delta) R* w_rel / |w_rel| from the elastic normal force, its part
// along n (torsion) removed; none while w_rel = 0.
struct RollingCdt {
  static constexpr bool active = true;
  static constexpr int history_width = 0;
  static constexpr const char* name = "cdt";
  template <class Real>
  KOKKOS_FORCEINLINE_FUNCTION static Vec3<Real> torque(Real mu_r, const Stiffness<Real>& k, Real delta, Real /*f_n*/,
                                                       Real r_eff, const Vec3<Real>& n, const Vec3<Real>& w_rel,
                                                       Real /*dt*/, Vec3<Real>& /*h*/) {
    const Real w_mag = tsqrt(dot(w_rel, w_rel));
    const Vec3<Real> t = (mu_r * (k.kn * delta) * r_eff / w_mag) * w_rel;  // inf/NaN when w_rel = 0: then not selected
    const Vec3<Real> t_roll = t - dot(t, n) * n;
    return select(w_mag > Real(0), t_roll, Vec3<Real>{Real(0), Real(0), Real(0)});
  }
};

// LIGGGHTS `rolling_friction epsd2` (rolling_model_epsd2.h; Ai et al.
// 2011, without the dashpot): an elastic-plastic rolling spring. The
// torque history grows by kr dt w_t (w_t: w_rel without its part along n),
// kr = kt R*^2 with the contact's tangential stiffness now, and is capped
// at mu_r |F_n| R*; torque and history are the capped value. As in
// LIGGGHTS the history is neither rotated nor projected as the contact
// turns. Both branches computed, one selected (lanes).
struct RollingEpsd2 {
  static constexpr bool active = true;
  static constexpr int history_width = 3;
  static constexpr const char* name = "epsd2";
  template <class Real>
  KOKKOS_FORCEINLINE_FUNCTION static Vec3<Real> torque(Real mu_r, const Stiffness<Real>& k, Real /*delta*/, Real f_n,
                                                       Real r_eff, const Vec3<Real>& n, const Vec3<Real>& w_rel,
                                                       Real dt, Vec3<Real>& h) {
    const Vec3<Real> w_t = w_rel - dot(w_rel, n) * n;
    const Real kr = k.kt * r_eff * r_eff;
    const Vec3<Real> t = h + (dt * kr) * w_t;
    const Real t_mag = tsqrt(dot(t, t));
    const Real t_max = tfabs(f_n) * r_eff * mu_r;
    const Real factor = t_max / t_mag;  // inf/NaN when t = 0: then not selected
    h = select(t_mag > t_max, factor * t, t);
    return h;
  }
};

// One contact over one step dt with the stiffness and damping k: F_n =
// kn delta - gamma_n v_n along n (may turn slightly attractive as the bodies
// part, as in LIGGGHTS), then the tangential sub-model. s: the tangential
// history before the step; the result carries it after. Real may be a simd
// type, so the law is branch-free.
template <bool HasTangential, class Real>
KOKKOS_FORCEINLINE_FUNCTION ContactResult<Real> contact_force(const Stiffness<Real>& k, Real mu,
                                                              const ContactKinematics<Real>& q, Real dt, Vec3<Real> s) {
  const Real v_n = dot(q.dv, q.n);
  const Real f_n = k.kn * q.delta - k.gamma_n * v_n;
  ContactResult<Real> r;
  r.force_i = f_n * q.n;
  r.torque_i = {0, 0, 0};
  r.torque_j = {0, 0, 0};
  if constexpr (HasTangential) {
    const TangentialResult<Real> t = TangentialHistory::force(k, mu, f_n, q, v_n, dt, s);
    s = t.history;
    r.force_i = r.force_i + t.force;
    const Vec3<Real> nxft = cross(q.n, t.force);
    r.torque_i = (-q.c_i) * nxft;
    r.torque_j = (-q.c_j) * nxft;
  }
  r.history = s;
  return r;
}
// The same under normal model Normal, from its per-pair constant
// pair_const, with rolling resistance Rolling (when active, r_eff = R* and
// w_rel, see NoRolling, are its inputs, roll its history before the step;
// the result carries it after).
template <class Normal, bool HasTangential, class Rolling = NoRolling, class Real, class Coeffs>
KOKKOS_FORCEINLINE_FUNCTION ContactResult<Real> contact_force(const Coeffs& c, Real pair_const, Real m_eff,
                                                              const ContactKinematics<Real>& q, Real dt, Vec3<Real> s,
                                                              Real r_eff = Real(0),
                                                              Vec3<Real> w_rel = Vec3<Real>{Real(0), Real(0), Real(0)},
                                                              Vec3<Real> roll = Vec3<Real>{Real(0), Real(0), Real(0)}) {
  const Stiffness<Real> k = Normal::template stiffness<Real>(c, pair_const, m_eff, q.delta);
  ContactResult<Real> r = contact_force<HasTangential>(k, Real(c.mu), q, dt, s);
  if constexpr (Rolling::active) {
    const Real f_n = k.kn * q.delta - k.gamma_n * dot(q.dv, q.n);  // as contact_force computes it
    const Vec3<Real> t = Rolling::torque(Real(c.mu_roll), k, q.delta, f_n, r_eff, q.n, w_rel, dt, roll);
    r.torque_i = r.torque_i - t;
    r.torque_j = r.torque_j + t;
  } else {
    (void)r_eff;
    (void)w_rel;
  }
  r.roll_history = roll;
  return r;
}

// The Hooke law from its coefficients for one contact (LawCoeffs).
template <class Real, bool HasTangential>
KOKKOS_FORCEINLINE_FUNCTION ContactResult<Real> hooke_history_k(const LawCoeffs<Real>& k,
                                                                const ContactKinematics<Real>& q, Real dt,
                                                                Vec3<Real> s) {
  const Stiffness<Real> st{k.kn, k.kt_over_kn * k.kn, k.gamma_n, k.gammat_over_gamman * k.gamma_n};
  return contact_force<HasTangential>(st, k.mu, q, dt, s);
}

}  // namespace tumbler
