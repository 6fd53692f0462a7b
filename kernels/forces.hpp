// Contact forces: thread i walks its own neighbor row and writes only f(i),
// t(i) (no atomics); with "once", also its pairs' shares into the partners'
// slots, each slot having a single writer. Each pair is
// evaluated in canonical orientation (lower global id as "a") from raw
// positions and images, so both partners compute bitwise the same force,
// the two history copies stay identical, and the row (gid-sorted) is summed
// in the same order on every backend and decomposition. Then the walls and
// gravity. Specialised at compile time on the scene's physics (Model).
#pragma once
#include "neighbor.hpp"
#include "walls.hpp"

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

// Per-slot constants of a new neighbor list: kn (it depends only on the two
// radii and masses, so one pow() per pair per build instead of per contact
// per step; same formula, same pair orientation as the forces), and per row
// the split between neighbors with lower and higher gids (the row is sorted
// by gid), which tells the force kernels which side is canonical without
// reading the gids. For the "once" strategy also, per owned neighbor, the slot
// of the reverse pair in its row (-1 for a ghost), and room for the per-slot
// results: "both" needs neither, so it allocates and searches nothing for them.
template <class Space, class Real>
void prepare_pairs(const Space& space, const ContactTable<Real>& table, const Particles<Real, Space>& p,
                   NeighborList<Real, Space>& list, bool pairs_once) {
  using Mem = typename Space::memory_space;
  if (pairs_once && int(list.mirror.extent(0)) < list.n_slots) {
    const int cap = int(list.nbr.extent(0));
    list.mirror = Kokkos::View<int*, Mem>(Kokkos::view_alloc(Kokkos::WithoutInitializing, "tumbler::neighbor::mirror"), cap);
    list.pair_out = Kokkos::View<Real* [7], Mem>(Kokkos::view_alloc(Kokkos::WithoutInitializing, "tumbler::neighbor::pair_out"), cap);
  }
  if (pairs_once && int(list.row_out.extent(0)) < list.n_rows)
    list.row_out = Kokkos::View<Real* [7], Mem>(Kokkos::view_alloc(Kokkos::WithoutInitializing, "tumbler::neighbor::row_out"),
                                                list.offsets.extent(0));
  const auto offsets = list.offsets;
  const auto nbr = list.nbr;
  const auto nbr_gid = list.nbr_gid;
  const auto kn = list.kn;
  const auto split = list.split;
  const auto mirror = list.mirror;
  const int n_local = p.n_local;
  Kokkos::parallel_for(
      "tumbler::forces::prepare_pairs", Kokkos::RangePolicy<Space>(space, 0, list.n_rows), KOKKOS_LAMBDA(int i) {
        const GlobalId gi = p.gid(i);
        int first_higher = offsets(i + 1);
        for (int k = offsets(i + 1) - 1; k >= offsets(i) && nbr_gid(k) > gi; --k) first_higher = k;
        split(i) = first_higher;
        for (int k = offsets(i); k < offsets(i + 1); ++k) {
          const int j = nbr(k);
          const bool i_is_a = k >= first_higher;
          const int a = i_is_a ? i : j, b = i_is_a ? j : i;
          const Real ra = p.radius(a), rb = p.radius(b);
          const Real r_eff = ra * rb / (ra + rb);
          kn(k) = hooke_kn(table.pair[p.species(a)][p.species(b)], r_eff, pair_mass(p.mass(a), p.mass(b)));
          if (!pairs_once) continue;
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
        }
      });
}

// One listed pair (i, j) evaluated in canonical orientation (i_is_a: i has
// the lower gid). Returns false if not touching (and drops the history). On
// contact: the force on i (-f_i acts on j), the torques on i and on j, and
// the overlap over the smaller radius (for the overlap guard).
template <class Real>
struct PairOutcome {
  Vec3<Real> f_i, t_i, t_j;
  Real overlap_ratio;
};

template <class Model, class Space, class Real>
KOKKOS_FORCEINLINE_FUNCTION bool evaluate_pair(const ForceParams<Real>& prm, const Particles<Real, Space>& p,
                                               const NeighborList<Real, Space>& list, int i, int k, bool i_is_a,
                                               PairOutcome<Real>& out) {
  const int j = list.nbr(k);
  const int a = i_is_a ? i : j, b = i_is_a ? j : i;
  const Real ra = p.radius(a), rb = p.radius(b);
  const Real dx = (p.x(a, 0) - p.x(b, 0)) + Real(p.image(a) - p.image(b)) * prm.length;
  const Real dy = p.x(a, 1) - p.x(b, 1), dz = p.x(a, 2) - p.x(b, 2);
  const Real dist_sq = dx * dx + dy * dy + dz * dz;
  const Real sum_r = ra + rb;
  const auto& hist = list.hist;
  if (dist_sq >= sum_r * sum_r) {
    if constexpr (Model::has_tangential) {  // the contact ended (or never was): drop its history
      if (hist(k, 0) != Real(0) || hist(k, 1) != Real(0) || hist(k, 2) != Real(0)) {
        hist(k, 0) = 0; hist(k, 1) = 0; hist(k, 2) = 0;
      }
    }
    return false;
  }
  const Real dist = tsqrt(dist_sq);
  const Real delta = sum_r - dist;
  const Real inv_dist = Real(1) / dist;
  const Vec3<Real> n{dx * inv_dist, dy * inv_dist, dz * inv_dist};
  Vec3<Real> s{0, 0, 0};
  if constexpr (Model::has_tangential) s = load3(hist, k);
  const ContactCoeffs<Real>& c = prm.table.pair[p.species(a)][p.species(b)];
  const Real kn = list.kn(k);
  const ContactResult<Real> res = hooke_history_k<Real, Model::has_tangential>(
      c, kn, hooke_gamma_n(c, pair_mass(p.mass(a), p.mass(b)), kn), delta, n, load3(p.v, a) - load3(p.v, b),
      ra - Real(0.5) * delta, load3(p.w, a), rb - Real(0.5) * delta, load3(p.w, b), prm.dt, s);
  if constexpr (Model::has_tangential) store3(hist, k, s);
  const Vec3<Real> minus_f = -res.force_i;
  out.f_i = i_is_a ? res.force_i : minus_f;
  out.t_i = i_is_a ? res.torque_i : res.torque_j;
  out.t_j = i_is_a ? res.torque_j : res.torque_i;
  out.overlap_ratio = delta / (ra < rb ? ra : rb);
  return true;
}

// Walls and gravity for owned particle i, added to its pair sums; stores
// f, t, the overlap ratio and the wall torque.
template <class Model, class Space, class Real>
KOKKOS_FORCEINLINE_FUNCTION void finish_particle(const ForceParams<Real>& prm, const Particles<Real, Space>& p, int i,
                                                 Vec3<Real> f, Vec3<Real> t, Real max_ratio) {
  const Real ri = p.radius(i), mi = p.mass(i);
  const int si = p.species(i);
  const Vec3<Real> xi = load3(p.x, i), vi = load3(p.v, i), wi = load3(p.w, i);
  Vec3<Real> s_cyl{0, 0, 0};
  if constexpr (Model::has_tangential) s_cyl = load3(p.hist_cyl, i);
  const WallContact<Real> cyl = cylinder_contact<Real, Model::has_tangential>(prm.table.wall[si], prm.cyl_radius,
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
    const WallContact<Real> lo = plate_contact<Real, Model::has_tangential>(prm.table.wall[si], Vec3<Real>{1, 0, 0},
                                                                           xi.x, prm.dt, vi, wi, ri, mi, s_lo);
    const WallContact<Real> hi = plate_contact<Real, Model::has_tangential>(prm.table.wall[si], Vec3<Real>{-1, 0, 0},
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

// Summation order, shared by both strategies so they agree bitwise: a row is
// sorted by gid, so it splits into a lower part (neighbors with lower gids,
// which are the canonical side) and an upper part (where i is). The force on
// i is (m g + the lower part's contributions in order) + (the upper part's,
// summed in order from zero); "once" can then keep the upper part in
// registers. The largest overlap ratio is a plain max (order-free).
template <class Real>
struct RowSum {
  Vec3<Real> f{0, 0, 0}, t{0, 0, 0};
  Real max_ratio = 0;
  KOKKOS_FORCEINLINE_FUNCTION void add(Vec3<Real> fi, Vec3<Real> ti, Real ratio) {
    f = f + fi;
    t = t + ti;
    if (ratio > max_ratio) max_ratio = ratio;
  }
};

// Strategy "both": thread i evaluates every pair in its row (each owned pair
// twice, once from each side), one kernel, nothing stored per slot. Suits GPUs.
template <class Model, class Space, class Real>
void compute_forces_per_particle(const Space& space, const ForceParams<Real>& prm, const Particles<Real, Space>& p,
                                 const NeighborList<Real, Space>& list) {
  Kokkos::parallel_for(
      "tumbler::forces", Kokkos::RangePolicy<Space>(space, 0, p.n_local), KOKKOS_LAMBDA(int i) {
        const int split = list.split(i);
        RowSum<Real> lower, upper;
        lower.f = p.mass(i) * prm.gravity;
        for (int k = list.offsets(i); k < split; ++k) {
          PairOutcome<Real> o;
          if (evaluate_pair<Model>(prm, p, list, i, k, false, o)) lower.add(o.f_i, o.t_i, o.overlap_ratio);
        }
        for (int k = split; k < list.offsets(i + 1); ++k) {
          PairOutcome<Real> o;
          if (evaluate_pair<Model>(prm, p, list, i, k, true, o)) upper.add(o.f_i, o.t_i, o.overlap_ratio);
        }
        lower.add(upper.f, upper.t, upper.max_ratio);
        finish_particle<Model>(prm, p, i, lower.f, lower.t, lower.max_ratio);
      });
}

// Strategy "once": a pair of owned particles is evaluated only by its
// canonical side (lower gid). That thread sums the upper part of its row (see
// RowSum) in registers and writes the force and torque on the partner, with
// the overlap ratio, into the partner's slot (the mirror), so every slot is
// written by exactly one thread and no atomics are needed. Ghost pairs are
// evaluated from the owned side; those in the lower part go to the row's own
// slot. A second kernel sums the lower part of each row from its slots and
// adds the upper part: bitwise the same forces as "both" with half the
// contact evaluations, and half of each row streamed back. Only the canonical
// slot's history is kept current; sync_mirror_history copies it to the
// partner's slot before anything reads the list's histories.
template <class Model, class Space, class Real>
void compute_forces_per_pair(const Space& space, const ForceParams<Real>& prm, const Particles<Real, Space>& p,
                             const NeighborList<Real, Space>& list) {
  const auto out = list.pair_out;
  const auto upper_sum = list.row_out;
  Kokkos::parallel_for(
      "tumbler::forces::pairs", Kokkos::RangePolicy<Space>(space, 0, p.n_local), KOKKOS_LAMBDA(int i) {
        const int split = list.split(i);
        for (int k = list.offsets(i); k < split; ++k) {
          if (list.mirror(k) >= 0) continue;  // the partner's thread does this pair
          PairOutcome<Real> o;  // a ghost with a lower gid: evaluated here, summed by the second kernel
          if (!evaluate_pair<Model>(prm, p, list, i, k, false, o)) {
            out(k, 6) = 0;
            continue;
          }
          out(k, 0) = o.f_i.x; out(k, 1) = o.f_i.y; out(k, 2) = o.f_i.z;
          out(k, 3) = o.t_i.x; out(k, 4) = o.t_i.y; out(k, 5) = o.t_i.z;
          out(k, 6) = o.overlap_ratio;
        }
        RowSum<Real> upper;
        for (int k = split; k < list.offsets(i + 1); ++k) {
          const int m = list.mirror(k);
          PairOutcome<Real> o;
          if (!evaluate_pair<Model>(prm, p, list, i, k, true, o)) {
            if (m >= 0) out(m, 6) = 0;
            continue;
          }
          upper.add(o.f_i, o.t_i, o.overlap_ratio);
          if (m < 0) continue;
          out(m, 0) = -o.f_i.x; out(m, 1) = -o.f_i.y; out(m, 2) = -o.f_i.z;
          out(m, 3) = o.t_j.x; out(m, 4) = o.t_j.y; out(m, 5) = o.t_j.z;
          out(m, 6) = o.overlap_ratio;
        }
        upper_sum(i, 0) = upper.f.x; upper_sum(i, 1) = upper.f.y; upper_sum(i, 2) = upper.f.z;
        upper_sum(i, 3) = upper.t.x; upper_sum(i, 4) = upper.t.y; upper_sum(i, 5) = upper.t.z;
        upper_sum(i, 6) = upper.max_ratio;
      });
  Kokkos::parallel_for(
      "tumbler::forces::sum", Kokkos::RangePolicy<Space>(space, 0, p.n_local), KOKKOS_LAMBDA(int i) {
        RowSum<Real> lower;
        lower.f = p.mass(i) * prm.gravity;
        const int split = list.split(i);
        for (int k = list.offsets(i); k < split; ++k)
          if (out(k, 6) > Real(0)) lower.add({out(k, 0), out(k, 1), out(k, 2)}, {out(k, 3), out(k, 4), out(k, 5)}, out(k, 6));
        lower.add({upper_sum(i, 0), upper_sum(i, 1), upper_sum(i, 2)}, {upper_sum(i, 3), upper_sum(i, 4), upper_sum(i, 5)},
                  upper_sum(i, 6));
        finish_particle<Model>(prm, p, i, lower.f, lower.t, lower.max_ratio);
      });
}

// After "once" steps, the non-canonical slot of an owned pair holds a stale
// history: copy the canonical one over (before a rebuild carries histories,
// or a snapshot saves them).
template <class Space, class Real>
void sync_mirror_history(const Space& space, const Particles<Real, Space>& p, const NeighborList<Real, Space>& list) {
  if (list.n_rows == 0 || list.hist.extent(0) == 0 || list.mirror.extent(0) == 0) return;
  Kokkos::parallel_for(
      "tumbler::forces::sync_mirror_history", Kokkos::RangePolicy<Space>(space, 0, list.n_rows), KOKKOS_LAMBDA(int i) {
        const GlobalId gi = p.gid(i);
        for (int k = list.offsets(i); k < list.offsets(i + 1); ++k) {
          const int m = list.mirror(k);
          if (m >= 0 && gi > list.nbr_gid(k))
            for (int d = 0; d < 3; ++d) list.hist(k, d) = list.hist(m, d);
        }
      });
}

template <class Model, class Space, class Real>
void compute_forces(const Space& space, const ForceParams<Real>& prm, const Particles<Real, Space>& p,
                    const NeighborList<Real, Space>& list, bool pairs_once) {
  if (pairs_once) compute_forces_per_pair<Model>(space, prm, p, list);
  else compute_forces_per_particle<Model>(space, prm, p, list);
}

}  // namespace tumbler
