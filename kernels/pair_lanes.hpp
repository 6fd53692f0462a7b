// The contact law on W pairs at once: simd lanes on host backends (W = the
// CPU's simd width), one pair (W = 1) on GPUs, bitwise the same forces; and
// the order in which a row's pair forces are summed (RowSum), which both
// pair strategies share.
#pragma once
#include "force_params.hpp"
#include "neighbor.hpp"

namespace tumbler {

// Host backends vectorize the contact law across pairs: a thread takes a
// chunk of consecutive rows and streams their pairs, in row order, W at a
// time (W = the CPU's simd width for Real: 8 doubles with AVX-512) through a
// PairBatch: gather each pair's inputs into lane arrays, run the law once on
// simd values (std::experimental::simd), then consume the lanes in order, so
// every row is still summed pair by pair in its own order. IEEE add,
// multiply, divide and square root give the same bits in a vector lane as in
// a scalar register, so the forces are bitwise those of a GPU, where a
// thread takes one row and W = 1.
template <class Space, class Real>
constexpr int lanes_of() {
#ifdef TUMBLER_HOST_SIMD
  if (Kokkos::SpaceAccessibility<Kokkos::HostSpace, typename Space::memory_space>::accessible)
    return int(std::experimental::native_simd<Real>::size());
#endif
  return 1;
}
// Rows per thread: enough pairs that the last, partly filled batch of a chunk
// wastes little, few enough that a small bed still feeds many cores (host;
// 128 measured the same as 32 here); one row per thread on GPUs.
template <int W>
constexpr int rows_per_chunk() { return W == 1 ? 1 : 32; }

// The number type of W lanes: Real itself for one, a simd value for more;
// loads and stores between it and the lane arrays.
template <class Real, int W, bool Simd = (W > 1)>
struct Lanes {
  using value = Real;
  KOKKOS_FORCEINLINE_FUNCTION static value load(const Real* a) { return a[0]; }
  KOKKOS_FORCEINLINE_FUNCTION static void store(value v, Real* a) { a[0] = v; }
  template <class Get>
  KOKKOS_FORCEINLINE_FUNCTION static value gather(const Get& get) { return get(0); }
};
#ifdef TUMBLER_HOST_SIMD
template <class Real, int W>
struct Lanes<Real, W, true> {
  using value = std::experimental::native_simd<Real>;
  static_assert(int(value::size()) == W, "lanes_of() and the simd width disagree");
  static value load(const Real* a) { return value(a, std::experimental::element_aligned); }
  static void store(const value& v, Real* a) { v.copy_to(a, std::experimental::element_aligned); }
  template <class Get>
  static value gather(const Get& get) { return value([&](auto l) { return get(int(l)); }); }
};
#endif

// Summation order, shared by both strategies so they agree bitwise: a row is
// sorted by gid, so it splits into a lower part (neighbors with lower gids,
// which are the canonical side) and an upper part (where i is). The force on
// i is (m g + the lower part's contributions in order) + (the upper part's,
// summed in order from zero); "once" can then keep the upper part in
// registers. Pairs that do not touch are skipped (or, in "once"'s sum
// kernel, add zeros): either leaves such a sum bitwise unchanged. (Pair
// overlaps for the guard are measured when checked, by measure_state.)
template <class Real>
struct RowSum {
  Vec3<Real> f{0, 0, 0}, t{0, 0, 0};
  KOKKOS_FORCEINLINE_FUNCTION void add(Vec3<Real> fi, Vec3<Real> ti) {
    f = f + fi;
    t = t + ti;
  }
};

// W touching pairs, one per lane, as plain arrays, so that the contact law
// runs on all of them at once: load_pair gathers a pair's inputs in canonical
// orientation ("a" has the lower gid), contact_lanes evaluates every lane
// (branch-free), and the caller reads the outcomes of the lanes it filled
// (the others hold stale inputs and are ignored).
template <class Real, int W>
struct PairBatch {
  // inputs
  Real dx[W], dy[W], dz[W];      // x_a - x_b (periodic image applied)
  Real ra[W], rb[W], ma[W], mb[W];
  Real pair_const[W];            // the normal model's per-pair constant (Hooke: kn, Hertz: R*)
  Real dv[3][W], wa[3][W], wb[3][W];  // v_a - v_b, spins
  Real s_old[3][W];              // tangential history before the step
  Real r_old[3][W];              // rolling history before the step (a rolling model with one)
  int sa[W], sb[W];              // species (read only where the table is not uniform)
  bool i_is_a[W];                // the row's particle is "a"
  // outcomes
  Real fa[3][W], ta[3][W], tb[3][W];  // force on a (-fa on b), torques on a and b
  Real s_new[3][W];              // history after the step
  Real r_new[3][W];
};

// Lane l <- the rest of the inputs of the pair at slot k (geometry g).
template <class Model, class Space, class Real, class List, int W>
KOKKOS_FORCEINLINE_FUNCTION void load_pair(const ForceParams<Real>& prm, const Particles<Real, Space>& p,
                                           const List& list, const PairGeometry<Real>& g,
                                           int k, bool i_is_a, PairBatch<Real, W>& b, int l) {
  const int a = g.a, c = g.b;
  b.dx[l] = g.dx; b.dy[l] = g.dy; b.dz[l] = g.dz;
  b.ra[l] = g.ra; b.rb[l] = g.rb;
  b.ma[l] = p.mass(a); b.mb[l] = p.mass(c);
  b.pair_const[l] = list.pair_const(k);
  for (int d = 0; d < 3; ++d) {
    b.dv[d][l] = p.v(a, d) - p.v(c, d);
    b.wa[d][l] = p.w(a, d);
    b.wb[d][l] = p.w(c, d);
    b.s_old[d][l] = Model::has_tangential ? list.hist(k, d) : Real(0);
    if constexpr (Model::rolling::history_width > 0) b.r_old[d][l] = list.hist(k, Model::rolling_offset + d);
  }
  if (!prm.table.uniform_pairs) {  // else contact_lanes takes pair[0][0] for every lane
    b.sa[l] = p.species(a);
    b.sb[l] = p.species(c);
  }
  b.i_is_a[l] = i_is_a;
}

// A contact that just ended (or a pair of a new list found apart) drops its
// history.
template <class Model, class List>
KOKKOS_FORCEINLINE_FUNCTION void drop_history(const List& list, int k) {
  for (int d = 0; d < Model::history_width; ++d) list.hist(k, d) = 0;
}

// The law's coefficients on all lanes: pair[0][0] broadcast where every
// pair has the same (uniform_pairs), else each lane's species pair.
template <class Real, int W>
KOKKOS_FORCEINLINE_FUNCTION ContactCoeffs<typename Lanes<Real, W>::value> lane_coeffs(const PairBatch<Real, W>& b,
                                                                                      const ContactTable<Real>& table) {
  using L = Lanes<Real, W>;
  using V = typename L::value;
  const bool uniform = table.uniform_pairs;
  const auto pick = [&](Real ContactCoeffs<Real>::*field) -> V {
    if (uniform) return V(table.pair[0][0].*field);
    return L::gather([&](int l) { return table.pair[b.sa[l]][b.sb[l]].*field; });
  };
  ContactCoeffs<V> c;
  for_each_coeff<V, Real>([&](auto lanes, auto one) { c.*lanes = pick(one); });
  return c;
}

// The contact law (Model::normal, contact_force) on all lanes at once,
// branch-free, for pairs that touch.
template <class Model, class Real, int W>
KOKKOS_FORCEINLINE_FUNCTION void contact_lanes(PairBatch<Real, W>& b, const ForceParams<Real>& prm) {
  using L = Lanes<Real, W>;
  using V = typename L::value;
  const auto load3 = [](const Real (&a)[3][W]) { return Vec3<V>{L::load(a[0]), L::load(a[1]), L::load(a[2])}; };
  const auto store3 = [](Vec3<V> v, Real (&a)[3][W]) { L::store(v.x, a[0]); L::store(v.y, a[1]); L::store(v.z, a[2]); };
  const V dx = L::load(b.dx), dy = L::load(b.dy), dz = L::load(b.dz);
  const V dist_sq = dx * dx + dy * dy + dz * dz;
  const V ra = L::load(b.ra), rb = L::load(b.rb);
  const V sum_r = ra + rb;
  const V dist = tsqrt(dist_sq);
  const V delta = sum_r - dist;
  const V inv_dist = V(Real(1)) / dist;
  const Vec3<V> n{dx * inv_dist, dy * inv_dist, dz * inv_dist};
  const ContactKinematics<V> meet{delta, n, load3(b.dv), ra - V(Real(0.5)) * delta, load3(b.wa),
                                  rb - V(Real(0.5)) * delta, load3(b.wb)};
  V r_eff(Real(0));
  Vec3<V> w_rel{V(Real(0)), V(Real(0)), V(Real(0))};
  if constexpr (Model::rolling::active) {
    r_eff = ra * rb / sum_r;
    w_rel = meet.w_i - meet.w_j;
  }
  Vec3<V> roll_old{V(Real(0)), V(Real(0)), V(Real(0))};
  if constexpr (Model::rolling::history_width > 0) roll_old = load3(b.r_old);
  const ContactResult<V> res = contact_force<typename Model::normal, Model::has_tangential, typename Model::rolling>(
      lane_coeffs(b, prm.table), L::load(b.pair_const), pair_mass(L::load(b.ma), L::load(b.mb)), meet, V(prm.dt),
      load3(b.s_old), r_eff, w_rel, roll_old);
  store3(res.force_i, b.fa);
  store3(res.torque_i, b.ta);
  store3(res.torque_j, b.tb);
  store3(res.history, b.s_new);
  if constexpr (Model::rolling::history_width > 0) store3(res.roll_history, b.r_new);
}

// What lane l's pair does to the row's particle i and to its partner.
template <class Real, int W>
struct LaneOutcome {
  Vec3<Real> f_i, t_i, t_partner;
  bool i_is_a;  // the pair is in the upper part of the row (see RowSum)
  KOKKOS_FORCEINLINE_FUNCTION LaneOutcome(const PairBatch<Real, W>& b, int l) {
    const Vec3<Real> fa{b.fa[0][l], b.fa[1][l], b.fa[2][l]};
    const Vec3<Real> ta{b.ta[0][l], b.ta[1][l], b.ta[2][l]}, tb{b.tb[0][l], b.tb[1][l], b.tb[2][l]};
    f_i = b.i_is_a[l] ? fa : -fa;
    t_i = b.i_is_a[l] ? ta : tb;
    t_partner = b.i_is_a[l] ? tb : ta;
    i_is_a = b.i_is_a[l];
  }
};

// Lane l's history back to slot k.
template <class Model, class List, class Real, int W>
KOKKOS_FORCEINLINE_FUNCTION void store_history(const List& list, const PairBatch<Real, W>& b,
                                               int l, int k) {
  if constexpr (Model::has_tangential)
    for (int d = 0; d < 3; ++d) list.hist(k, d) = b.s_new[d][l];
  if constexpr (Model::rolling::history_width > 0)
    for (int d = 0; d < 3; ++d) list.hist(k, Model::rolling_offset + d) = b.r_new[d][l];
}

}  // namespace tumbler
