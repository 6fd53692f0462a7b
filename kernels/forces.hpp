// Contact forces: the thread of a row (on the host, of a chunk of rows, whose
// pairs go through simd lanes) writes only its particles' f and t (no
// atomics); with "once", also its pairs' shares into the partners' slots,
// each slot having a single writer. Each pair is
// evaluated in canonical orientation (lower global id as "a") from raw
// positions and images, so both partners compute bitwise the same force,
// the two history copies stay identical, and the row (gid-sorted) is summed
// in the same order on every backend and decomposition. Then the walls and
// gravity. Specialised at compile time on the scene's physics (Model).
#pragma once
#include "neighbor.hpp"
#include "walls.hpp"
#include <limits>

namespace tumbler {

// What a scene switches on; each combination is its own kernel.
template <bool Tangential, bool EndWalls>
struct ContactModel {
  static constexpr bool has_tangential = Tangential;
  static constexpr bool has_end_walls = EndWalls;
};

template <class Real>
struct ForceParams {
  ContactTable<Real> table;
  Real dt;
  Real length;        // axial period (periodic) or distance between plates
  Real cyl_radius;    // inner radius of the tumbler
  Real omega;         // wall angular velocity about +x now (rad/s)
  Vec3<Real> gravity; // body acceleration now (m/s^2)
};

// "once": the canonical pairs packed row by row (CanonicalPairs), with their
// current histories and, for owned partners, where in the packed lower slots
// (pair_out) the partner's share goes. Needs split and mirror.
template <class Space, class Real>
void pack_canonical_pairs(const Space& space, NeighborList<Real, Space>& list) {
  using Mem = typename Space::memory_space;
  auto& c = list.canonical;
  const auto offsets = list.offsets;
  const auto split = list.split;
  const auto c_offsets = c.offsets;
  const int n_rows = list.n_rows;
  int n_pairs = 0;
  Kokkos::parallel_scan(
      "tumbler::forces::count_canonical", Kokkos::RangePolicy<Space>(space, 0, n_rows + 1),
      KOKKOS_LAMBDA(int i, int& sum, bool final) {
        if (final) c_offsets(i) = sum;
        if (i < n_rows) sum += offsets(i + 1) - split(i);
      },
      n_pairs);
  c.n_pairs = n_pairs;
  const int n_lower = list.n_slots - n_pairs;
  if (int(c.nbr.extent(0)) < n_pairs) {
    const int cap = n_pairs + n_pairs / 4 + 64;
    c.nbr = Kokkos::View<int*, Mem>(Kokkos::view_alloc(Kokkos::WithoutInitializing, "tumbler::neighbor::canonical::nbr"), cap);
    c.kn = Kokkos::View<Real*, Mem>(Kokkos::view_alloc(Kokkos::WithoutInitializing, "tumbler::neighbor::canonical::kn"), cap);
    c.hist = Kokkos::View<Real* [3], Mem>(Kokkos::view_alloc(Kokkos::WithoutInitializing, "tumbler::neighbor::canonical::hist"), cap);
    c.target = Kokkos::View<int*, Mem>(Kokkos::view_alloc(Kokkos::WithoutInitializing, "tumbler::neighbor::canonical::target"), cap);
    c.touched = Kokkos::View<int*, Mem>(
        Kokkos::view_alloc(Kokkos::WithoutInitializing, "tumbler::neighbor::canonical::touched"), cap);
  }
  if (int(list.pair_out.extent(0)) < n_lower)
    list.pair_out = Kokkos::View<Real* [6], Mem>(Kokkos::view_alloc(Kokkos::WithoutInitializing, "tumbler::neighbor::pair_out"),
                                                n_lower + n_lower / 4 + 64);
  const NeighborList<Real, Space> full = list;
  const CanonicalPairs<Real, Space> packed = c;
  const bool has_hist = list.hist.extent(0) > 0;
  Kokkos::parallel_for(
      "tumbler::forces::pack_canonical", Kokkos::RangePolicy<Space>(space, 0, n_rows), KOKKOS_LAMBDA(int i) {
        for (int k = full.split(i), h = packed.offsets(i); k < full.offsets(i + 1); ++k, ++h) {
          const int j = full.nbr(k), m = full.mirror(k);
          packed.nbr(h) = j;
          packed.kn(h) = full.kn(k);
          for (int d = 0; d < 3; ++d) packed.hist(h, d) = has_hist ? full.hist(k, d) : Real(0);
          packed.target(h) = m >= 0 ? m - packed.offsets(j) : -1;  // j's lower slot m, packed
          packed.touched(h) = 1;  // new layout: the partner's slot holds nothing yet
        }
      });
}

// Per-slot constants of a new neighbor list: kn (it depends only on the two
// radii and masses, so one pow() per pair per build instead of per contact
// per step; same formula, same pair orientation as the forces; with "once"
// only where the pair is evaluated, NaN in the other slots), and per row
// the split between neighbors with lower and higher gids (the row is sorted
// by gid), which tells the force kernels which side is canonical without
// reading the gids. For the "once" strategy also, per owned neighbor, the slot
// of the reverse pair in its row (-1 for a ghost), the packed canonical pairs
// and room for the per-slot results: "both" needs none of them, so it
// allocates and searches nothing for them.
template <class Space, class Real>
void prepare_pairs(const Space& space, const ContactTable<Real>& table, const Particles<Real, Space>& p,
                   NeighborList<Real, Space>& list, bool pairs_once) {
  using Mem = typename Space::memory_space;
  if (pairs_once && int(list.mirror.extent(0)) < list.n_slots) {
    const int cap = int(list.nbr.extent(0));
    list.mirror = Kokkos::View<int*, Mem>(Kokkos::view_alloc(Kokkos::WithoutInitializing, "tumbler::neighbor::mirror"), cap);
  }
  if (pairs_once && int(list.row_out.extent(0)) < list.n_rows) {
    list.row_out = Kokkos::View<Real* [6], Mem>(Kokkos::view_alloc(Kokkos::WithoutInitializing, "tumbler::neighbor::row_out"),
                                                list.offsets.extent(0));
    list.lower_ghosts = Kokkos::View<int*, Mem>(
        Kokkos::view_alloc(Kokkos::WithoutInitializing, "tumbler::neighbor::lower_ghosts"), list.offsets.extent(0));
    list.canonical.offsets = Kokkos::View<int*, Mem>(
        Kokkos::view_alloc(Kokkos::WithoutInitializing, "tumbler::neighbor::canonical::offsets"), list.offsets.extent(0));
    list.canonical.split = list.canonical.offsets;
  }
  if (!pairs_once && int(list.touched.extent(0)) < list.n_slots)  // "once" streams the packed pairs' flags
    list.touched = Kokkos::View<int*, Mem>(
        Kokkos::view_alloc(Kokkos::WithoutInitializing, "tumbler::neighbor::touched"), list.nbr.extent(0));
  const auto offsets = list.offsets;
  const auto nbr = list.nbr;
  const auto nbr_gid = list.nbr_gid;
  const auto touched = list.touched;
  const auto kn = list.kn;
  const auto split = list.split;
  const auto mirror = list.mirror;
  const auto lower_ghosts = list.lower_ghosts;
  const int n_local = p.n_local;
  const Real not_read = std::numeric_limits<Real>::quiet_NaN();
  Kokkos::parallel_for(
      "tumbler::forces::prepare_pairs", Kokkos::RangePolicy<Space>(space, 0, list.n_rows), KOKKOS_LAMBDA(int i) {
        const GlobalId gi = p.gid(i);
        int first_higher = offsets(i + 1);
        for (int k = offsets(i + 1) - 1; k >= offsets(i) && nbr_gid(k) > gi; --k) first_higher = k;
        split(i) = first_higher;
        int n_lower_ghosts = 0;
        for (int k = offsets(i); k < offsets(i + 1); ++k) {
          const int j = nbr(k);
          const bool i_is_a = k >= first_higher;
          if (pairs_once) {
            int m = -1;
            if (j < n_local) {  // binary search for gid i in j's gid-sorted row
              int lo = offsets(j), hi = offsets(j + 1) - 1;
              while (lo <= hi) {
                const int mid = (lo + hi) / 2;
                if (nbr_gid(mid) < gi) lo = mid + 1;
                else if (nbr_gid(mid) > gi) hi = mid - 1;
                else { m = mid; break; }
              }
            }
            mirror(k) = m;
            if (!i_is_a && m < 0) ++n_lower_ghosts;
            if (!i_is_a && m >= 0) {  // evaluated from j's row: this slot's kn is never read
              kn(k) = not_read;
              continue;
            }
          } else {
            touched(k) = 1;  // a new list: what a pair left behind is cleared at its first apart step
          }
          const int a = i_is_a ? i : j, b = i_is_a ? j : i;
          const Real ra = p.radius(a), rb = p.radius(b);
          const Real r_eff = ra * rb / (ra + rb);
          kn(k) = hooke_kn(table.pair[p.species(a)][p.species(b)], r_eff, pair_mass(p.mass(a), p.mass(b)));
        }
        if (pairs_once) lower_ghosts(i) = n_lower_ghosts;
      });
  if (pairs_once) pack_canonical_pairs(space, list);
}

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
};
#ifdef TUMBLER_HOST_SIMD
template <class Real, int W>
struct Lanes<Real, W, true> {
  using value = std::experimental::native_simd<Real>;
  static_assert(int(value::size()) == W, "lanes_of() and the simd width disagree");
  static value load(const Real* a) { return value(a, std::experimental::element_aligned); }
  static void store(const value& v, Real* a) { v.copy_to(a, std::experimental::element_aligned); }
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
  Real ra[W], rb[W], ma[W], mb[W], kn[W];
  Real dv[3][W], wa[3][W], wb[3][W];  // v_a - v_b, spins
  Real s_old[3][W];              // tangential history before the step
  Real damp[W], mu[W], kt_over_kn[W], gt_over_gn[W];
  bool i_is_a[W];                // the row's particle is "a"
  // outcomes
  Real fa[3][W], ta[3][W], tb[3][W];  // force on a (-fa on b), torques on a and b
  Real s_new[3][W];              // history after the step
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
  b.kn[l] = list.kn(k);
  for (int d = 0; d < 3; ++d) {
    b.dv[d][l] = p.v(a, d) - p.v(c, d);
    b.wa[d][l] = p.w(a, d);
    b.wb[d][l] = p.w(c, d);
    b.s_old[d][l] = Model::has_tangential ? list.hist(k, d) : Real(0);
  }
  if (!prm.table.uniform_pairs) {  // else contact_lanes takes pair[0][0] for every lane
    const ContactCoeffs<Real>& cc = prm.table.pair[p.species(a)][p.species(c)];
    b.damp[l] = cc.damp_factor; b.mu[l] = cc.mu;
    b.kt_over_kn[l] = cc.kt_over_kn; b.gt_over_gn[l] = cc.gammat_over_gamman;
  }
  b.i_is_a[l] = i_is_a;
}

// A contact that just ended (or a pair of a new list found apart) drops its
// history.
template <class Model, class List>
KOKKOS_FORCEINLINE_FUNCTION void drop_history(const List& list, int k) {
  if constexpr (Model::has_tangential)
    for (int d = 0; d < 3; ++d) list.hist(k, d) = 0;
}

// The contact law on all lanes at once (docs/model.md section 2, contact law,
// through
// hooke_history_k, branch-free), for pairs that touch.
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
  const V kn = L::load(b.kn);
  const ContactCoeffs<Real>& one = prm.table.pair[0][0];
  const bool uniform = prm.table.uniform_pairs;
  const V mu = uniform ? V(one.mu) : L::load(b.mu), kt_over_kn = uniform ? V(one.kt_over_kn) : L::load(b.kt_over_kn);
  const V gt_over_gn = uniform ? V(one.gammat_over_gamman) : L::load(b.gt_over_gn);
  const V damp = uniform ? V(one.damp_factor) : L::load(b.damp);
  const ContactResult<V> res = hooke_history_k<V, Model::has_tangential>(
      mu, kt_over_kn, gt_over_gn, kn, hooke_gamma_n(damp, pair_mass(L::load(b.ma), L::load(b.mb)), kn), delta, n,
      load3(b.dv), ra - V(Real(0.5)) * delta, load3(b.wa), rb - V(Real(0.5)) * delta, load3(b.wb), V(prm.dt),
      load3(b.s_old));
  store3(res.force_i, b.fa);
  store3(res.torque_i, b.ta);
  store3(res.torque_j, b.tb);
  store3(res.history, b.s_new);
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
}

// Streams the pairs of rows [first, last) through W-lane batches in row order:
// row r contributes its slots [from(r), to(r)); pair (r, k) is evaluated with
// r as "a" when k >= split(r). Only touching pairs fill lanes, and
// consume(outcome, r, k) sees them in order; end_row(r) is called once per
// row, in order, after its last pair. A pair that is apart contributes
// nothing, so skipping it leaves every sum bitwise as it was; only when it
// has just stopped touching (list.touched, which a new list sets for every
// slot) does it drop its history and reach apart(r, k), which clears what
// the pair wrote elsewhere; that stays cleared until it touches again.
//
// With lanes (host), in two passes per block of pairs: first every pair's
// distance test, without a branch, sorting the block into touching and
// just-separated pairs; then the touching ones W at a time. Interleaving
// the test with the lane filling put an unpredictable branch (half the
// pairs of a skin list touch) between each partner's loads and the next,
// which cost 1.5x in a standalone model of the kernel (bench_20k bed, one
// thread).
template <class Model, int W, class Space, class Real, class List, class From, class To, class Apart, class Consume,
          class EndRow>
KOKKOS_FORCEINLINE_FUNCTION void stream_pairs(const ForceParams<Real>& prm, const Particles<Real, Space>& p,
                                              const List& list, int first, int last,
                                              const From& from, const To& to, const Apart& apart,
                                              const Consume& consume, const EndRow& end_row) {
  PairBatch<Real, W> b{};
  int r = first, k = first < last ? from(first) : 0, k_end = first < last ? to(first) : 0;
  int split = first < last ? list.split(first) : 0;
  int next_to_end = first;  // rows before it are finished
  if constexpr (W == 1) {
    while (r < last) {
      if (k >= k_end) {
        if (++r < last) { k = from(r); k_end = to(r); split = list.split(r); }
        continue;
      }
      const int kk = k++;
      const PairGeometry<Real> g = pair_geometry(prm.length, p, list, r, kk, kk >= split);
      const bool was_touching = list.touched(kk);
      if (g.touching != was_touching) list.touched(kk) = g.touching;
      if (!g.touching) {
        if (was_touching) {
          drop_history<Model>(list, kk);
          apart(r, kk);
        }
        continue;
      }
      load_pair<Model>(prm, p, list, g, kk, kk >= split, b, 0);
      contact_lanes<Model>(b, prm);
      while (next_to_end < r) end_row(next_to_end++);
      store_history<Model>(list, b, 0, kk);
      consume(LaneOutcome<Real, W>(b, 0), r, kk);
    }
  } else {
    constexpr int B = 16 * W;  // pairs per block (8 W and 32 W measured the same)
    int touch_row[B], touch_slot[B], apart_row[B], apart_slot[B];
    while (r < last) {
      int n_touch = 0, n_apart = 0;
      while (n_touch + n_apart < B && r < last) {
        if (k >= k_end) {
          if (++r < last) { k = from(r); k_end = to(r); split = list.split(r); }
          continue;
        }
        const PairGeometry<Real> g = pair_geometry(prm.length, p, list, r, k, k >= split);
        const bool was_touching = list.touched(k) != 0;  // written below, not here (cheaper)
        touch_row[n_touch] = r; touch_slot[n_touch] = k;
        apart_row[n_apart] = r; apart_slot[n_apart] = k;
        n_touch += g.touching ? 1 : 0;
        n_apart += int(!g.touching) & int(was_touching);  // no branch
        ++k;
      }
      for (int q = 0; q < n_apart; ++q) {
        drop_history<Model>(list, apart_slot[q]);
        apart(apart_row[q], apart_slot[q]);
        list.touched(apart_slot[q]) = 0;
      }
      for (int q0 = 0; q0 < n_touch; q0 += W) {
        const int fill = n_touch - q0 < W ? n_touch - q0 : W;
        for (int l = 0; l < fill; ++l) {
          const int q = q0 + l, rq = touch_row[q], kq = touch_slot[q];
          const bool i_is_a = kq >= list.split(rq);
          load_pair<Model>(prm, p, list, pair_geometry(prm.length, p, list, rq, kq, i_is_a), kq, i_is_a, b, l);
        }
        contact_lanes<Model>(b, prm);
        for (int l = 0; l < fill; ++l) {
          const int q = q0 + l;
          while (next_to_end < touch_row[q]) end_row(next_to_end++);
          store_history<Model>(list, b, l, touch_slot[q]);
          list.touched(touch_slot[q]) = 1;
          consume(LaneOutcome<Real, W>(b, l), touch_row[q], touch_slot[q]);
        }
      }
    }
  }
  while (next_to_end < last) end_row(next_to_end++);
}

// Walls and gravity for owned particle i, added to its pair sums; stores
// f, t, the largest wall overlap ratio and the wall torque.
template <class Model, class Space, class Real>
KOKKOS_FORCEINLINE_FUNCTION void finish_particle(const ForceParams<Real>& prm, const Particles<Real, Space>& p, int i,
                                                 Vec3<Real> f, Vec3<Real> t) {
  Real max_ratio = 0;
  const Real ri = p.radius(i), mi = p.mass(i), kn_wall = p.wall_kn(i);
  const int si = p.species(i);
  const Vec3<Real> xi = load3(p.x, i), vi = load3(p.v, i), wi = load3(p.w, i);
  Vec3<Real> s_cyl{0, 0, 0};
  if constexpr (Model::has_tangential) s_cyl = load3(p.hist_cyl, i);
  const WallContact<Real> cyl = cylinder_contact<Real, Model::has_tangential>(prm.table.wall[si], kn_wall, prm.cyl_radius,
                                                                             prm.omega, prm.dt, xi, vi, wi, ri, mi, s_cyl);
  // write the history only when it changed (touching, or just separated)
  if constexpr (Model::has_tangential)
    if (cyl.touching || p.hist_cyl(i, 0) != Real(0) || p.hist_cyl(i, 1) != Real(0) || p.hist_cyl(i, 2) != Real(0))
      store3(p.hist_cyl, i, s_cyl);
  f = f + cyl.force;
  t = t + cyl.torque;
  if (cyl.overlap_ratio > max_ratio) max_ratio = cyl.overlap_ratio;
  p.wall_torque_x(i) = cyl.axial_torque_on_wall;
  if constexpr (Model::has_end_walls) {
    Vec3<Real> s_lo{0, 0, 0}, s_hi{0, 0, 0};
    if constexpr (Model::has_tangential) { s_lo = load3(p.hist_end_lo, i); s_hi = load3(p.hist_end_hi, i); }
    const WallContact<Real> lo = plate_contact<Real, Model::has_tangential>(prm.table.wall[si], kn_wall, Vec3<Real>{1, 0, 0},
                                                                           xi.x, prm.dt, vi, wi, ri, mi, s_lo);
    const WallContact<Real> hi = plate_contact<Real, Model::has_tangential>(prm.table.wall[si], kn_wall, Vec3<Real>{-1, 0, 0},
                                                                           prm.length - xi.x, prm.dt, vi, wi, ri, mi, s_hi);
    if constexpr (Model::has_tangential) { store3(p.hist_end_lo, i, s_lo); store3(p.hist_end_hi, i, s_hi); }
    f = f + lo.force + hi.force;
    t = t + lo.torque + hi.torque;
    if (lo.overlap_ratio > max_ratio) max_ratio = lo.overlap_ratio;
    if (hi.overlap_ratio > max_ratio) max_ratio = hi.overlap_ratio;
  }
  store3(p.f, i, f);
  store3(p.t, i, t);
  p.overlap_ratio(i) = max_ratio;
}

// Strategy "both": every pair in each row is evaluated from the row's side
// (each owned pair twice, once from each side), one kernel, nothing stored
// per slot. Suits GPUs.
template <class Model, class Space, class Real, int W = lanes_of<Space, Real>()>
void compute_forces_per_particle(const Space& space, const ForceParams<Real>& prm, const Particles<Real, Space>& p,
                                 const NeighborList<Real, Space>& list) {
  constexpr int R = rows_per_chunk<W>();
  const int n = p.n_local;
  Kokkos::parallel_for(
      "tumbler::forces", Kokkos::RangePolicy<Space>(space, 0, (n + R - 1) / R), KOKKOS_LAMBDA(int chunk) {
        const int first = chunk * R, last = first + R < n ? first + R : n;
        RowSum<Real> lower, upper;
        lower.f = p.mass(first) * prm.gravity;
        stream_pairs<Model, W>(
            prm, p, list, first, last, [&](int r) { return list.offsets(r); }, [&](int r) { return list.offsets(r + 1); },
            [](int, int) {},
            [&](const LaneOutcome<Real, W>& o, int, int) {
              if (o.i_is_a) upper.add(o.f_i, o.t_i);
              else lower.add(o.f_i, o.t_i);
            },
            [&](int r) {
              lower.add(upper.f, upper.t);
              finish_particle<Model>(prm, p, r, lower.f, lower.t);
              lower = RowSum<Real>();
              upper = RowSum<Real>();
              if (r + 1 < last) lower.f = p.mass(r + 1) * prm.gravity;
            });
      });
}

// Strategy "once": a pair of owned particles is evaluated only by its
// canonical side (lower gid), streamed from the packed CanonicalPairs. That
// side sums the upper part of its row (see RowSum) as it goes and writes the
// force and torque on the partner into the
// partner's packed lower slot (pair_out), so every slot is written by exactly
// one thread and no atomics are needed. Ghost pairs are evaluated from the
// owned side; those in the lower part go to the row's own slot. A second
// kernel sums the lower part of each row from its slots and adds the upper
// part: bitwise the same forces as "both" with half the contact evaluations,
// and only half of each row streamed per step. The canonical histories live
// in CanonicalPairs; sync_list_history copies them to both of the list's
// slots before anything reads the list's histories.
template <class Model, class Space, class Real, int W = lanes_of<Space, Real>()>
void compute_forces_per_pair(const Space& space, const ForceParams<Real>& prm, const Particles<Real, Space>& p,
                             const NeighborList<Real, Space>& list) {
  constexpr int R = rows_per_chunk<W>();
  const int n = p.n_local;
  const auto out = list.pair_out;
  const auto upper_sum = list.row_out;
  const CanonicalPairs<Real, Space> pairs = list.canonical;
  Kokkos::parallel_for(
      "tumbler::forces::pairs", Kokkos::RangePolicy<Space>(space, 0, (n + R - 1) / R), KOKKOS_LAMBDA(int chunk) {
        const int first = chunk * R, last = first + R < n ? first + R : n;
        // ghosts with a lower gid (few: at the periodic seam or a slab face),
        // one at a time from the full list; summed by the second kernel from
        // the row's own slot
        for (int r = first; r < last; ++r)
          for (int k = list.offsets(r); list.lower_ghosts(r) > 0 && k < list.split(r); ++k) {
            if (list.mirror(k) >= 0) continue;  // the partner's thread does this pair
            const int slot = k - pairs.offsets(r);
            const PairGeometry<Real> geo = pair_geometry(prm.length, p, list, r, k, false);
            if (!geo.touching) {
              drop_history<Model>(list, k);
              for (int c = 0; c < 6; ++c) out(slot, c) = 0;
              continue;
            }
            PairBatch<Real, 1> g{};
            load_pair<Model>(prm, p, list, geo, k, false, g, 0);
            contact_lanes<Model>(g, prm);
            store_history<Model>(list, g, 0, k);
            const LaneOutcome<Real, 1> o(g, 0);
            out(slot, 0) = o.f_i.x; out(slot, 1) = o.f_i.y; out(slot, 2) = o.f_i.z;
            out(slot, 3) = o.t_i.x; out(slot, 4) = o.t_i.y; out(slot, 5) = o.t_i.z;
          }
        RowSum<Real> upper;
        stream_pairs<Model, W>(
            prm, p, pairs, first, last, [&](int r) { return pairs.offsets(r); }, [&](int r) { return pairs.offsets(r + 1); },
            [&](int, int h) {  // apart: the partner's slot gets zeros (the sum kernel adds every slot)
              const int m = pairs.target(h);
              if (m >= 0)
                for (int c = 0; c < 6; ++c) out(m, c) = 0;
            },
            [&](const LaneOutcome<Real, W>& o, int, int h) {
              upper.add(o.f_i, o.t_i);
              const int m = pairs.target(h);
              if (m < 0) return;  // a ghost partner: its owner computes its force
              out(m, 0) = -o.f_i.x; out(m, 1) = -o.f_i.y; out(m, 2) = -o.f_i.z;
              out(m, 3) = o.t_partner.x; out(m, 4) = o.t_partner.y; out(m, 5) = o.t_partner.z;
            },
            [&](int r) {
              upper_sum(r, 0) = upper.f.x; upper_sum(r, 1) = upper.f.y; upper_sum(r, 2) = upper.f.z;
              upper_sum(r, 3) = upper.t.x; upper_sum(r, 4) = upper.t.y; upper_sum(r, 5) = upper.t.z;
              upper = RowSum<Real>();
            });
      });
  Kokkos::parallel_for(
      "tumbler::forces::sum", Kokkos::RangePolicy<Space>(space, 0, n), KOKKOS_LAMBDA(int i) {
        RowSum<Real> lower;
        lower.f = p.mass(i) * prm.gravity;
        const int packed = pairs.offsets(i);  // lower slot k sits at k - packed
        for (int k = list.offsets(i) - packed, end = list.split(i) - packed; k < end; ++k)  // zeros where apart
          lower.add({out(k, 0), out(k, 1), out(k, 2)}, {out(k, 3), out(k, 4), out(k, 5)});
        lower.add({upper_sum(i, 0), upper_sum(i, 1), upper_sum(i, 2)}, {upper_sum(i, 3), upper_sum(i, 4), upper_sum(i, 5)});
        finish_particle<Model>(prm, p, i, lower.f, lower.t);
      });
}

// After "once" steps the list's histories are stale: copy each canonical
// pair's history to its slot and, for an owned partner, to the reverse slot
// (before a rebuild carries histories, or a snapshot saves them). Lower-gid
// ghost pairs keep theirs in the list itself.
template <class Space, class Real>
void sync_list_history(const Space& space, const NeighborList<Real, Space>& list) {
  if (list.n_rows == 0 || list.hist.extent(0) == 0 || list.canonical.hist.extent(0) == 0) return;
  const CanonicalPairs<Real, Space> pairs = list.canonical;
  Kokkos::parallel_for(
      "tumbler::forces::sync_list_history", Kokkos::RangePolicy<Space>(space, 0, list.n_rows), KOKKOS_LAMBDA(int i) {
        for (int k = list.split(i), h = pairs.offsets(i); k < list.offsets(i + 1); ++k, ++h) {
          const int m = list.mirror(k);
          for (int d = 0; d < 3; ++d) {
            list.hist(k, d) = pairs.hist(h, d);
            if (m >= 0) list.hist(m, d) = pairs.hist(h, d);
          }
        }
      });
}

template <class Model, class Space, class Real>
void compute_forces(const Space& space, const ForceParams<Real>& prm, const Particles<Real, Space>& p,
                    const NeighborList<Real, Space>& list, bool pairs_once) {
  if (int(pairs_once ? list.canonical.touched.extent(0) : list.touched.extent(0)) <
      (pairs_once ? list.canonical.n_pairs : list.n_slots))
    Kokkos::abort("tumbler::compute_forces: the list was prepared for the other evaluate_pairs strategy");
  if (pairs_once) compute_forces_per_pair<Model>(space, prm, p, list);
  else compute_forces_per_particle<Model>(space, prm, p, list);
}

}  // namespace tumbler
