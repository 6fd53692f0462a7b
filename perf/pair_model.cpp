// A standalone model of the host pair kernel, to see where its time goes:
// the same contact law (kernels/contact_law.hpp) on the same bed, in plain
// loops over std::vector, one thread, one variant at a time.
//
//   build/tumbler_pair_model runs/perf/bench_20k-settled/checkpoint-000000050000.h5 [repeats]
//
// Reads positions, velocities, spins, radii and masses from a checkpoint
// (particles in their stored order, which is that of the last reorder),
// lists every pair within r_i + r_j + skin once (lower index first; the
// periodic seam is ignored: about 1 % of the pairs), and times 200 steps of
// each variant. Prints ns per particle-step (median of the repeats).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numeric>
#include <string>
#include <vector>

#include "contact_law.hpp"
#include "walls.hpp"
#include "io/h5.hpp"

#ifdef TUMBLER_HOST_SIMD
namespace {

using namespace tumbler;
using V = std::experimental::native_simd<double>;
constexpr int W = int(V::size());

struct Bed {
  int n = 0;
  std::vector<double> x, v, w, r, m;  // x, v, w: 3 per particle
};

struct Pairs {  // canonical pairs in CSR rows (row i lists its j > i)
  std::vector<int> offsets, nbr;
  std::vector<int> target;       // the partner's packed lower slot (where tumbler puts its share)
  std::vector<int> lower_first;  // per particle, its first packed lower slot (n + 1)
  std::vector<int> source;       // per packed lower slot, the canonical pair it receives from
  std::vector<double> kn, hist;  // hist: 3 per pair
};

// The bench scenes' material: E = 1e7 Pa, nu = 0.3, e = 0.87, mu = 0.7, V = 1 m/s.
ContactCoeffs<double> material() {
  ContactCoeffs<double> c;
  c.y_eff = 1e7 / (2 * (1 - 0.3 * 0.3));
  c.v_char_sq = 1;
  const double ln_e = std::log(0.87), pi = 3.14159265358979323846;
  c.damp_factor = 4 / (1 + (pi / ln_e) * (pi / ln_e));
  c.mu = 0.7;
  return c;
}

Pairs list_pairs(const Bed& b, double skin, const ContactCoeffs<double>& c) {
  // sweep along x: candidates of i are within the largest cutoff in x
  const double r_max = *std::max_element(b.r.begin(), b.r.end());
  std::vector<int> by_x(b.n);
  std::iota(by_x.begin(), by_x.end(), 0);
  std::sort(by_x.begin(), by_x.end(), [&](int a, int q) { return b.x[3 * a] < b.x[3 * q]; });
  std::vector<std::vector<int>> rows(b.n);
  for (int s = 0; s < b.n; ++s)
    for (int t = s + 1; t < b.n && b.x[3 * by_x[t]] - b.x[3 * by_x[s]] < 2 * r_max + skin; ++t) {
      const int i = std::min(by_x[s], by_x[t]), j = std::max(by_x[s], by_x[t]);
      double d2 = 0;
      for (int d = 0; d < 3; ++d) d2 += (b.x[3 * i + d] - b.x[3 * j + d]) * (b.x[3 * i + d] - b.x[3 * j + d]);
      const double cut = b.r[i] + b.r[j] + skin;
      if (d2 < cut * cut) rows[i].push_back(j);
    }
  Pairs p;
  p.offsets.push_back(0);
  for (int i = 0; i < b.n; ++i) {
    std::sort(rows[i].begin(), rows[i].end());
    for (int j : rows[i]) {
      p.nbr.push_back(j);
      p.kn.push_back(hooke_kn(c, b.r[i] * b.r[j] / (b.r[i] + b.r[j]), pair_mass(b.m[i], b.m[j])));
    }
    p.offsets.push_back(int(p.nbr.size()));
  }
  p.hist.assign(3 * p.nbr.size(), 0.0);
  std::vector<int> lower_first(b.n + 1, 0), filled(b.n, 0);
  for (int j : p.nbr) ++lower_first[j + 1];
  std::partial_sum(lower_first.begin(), lower_first.end(), lower_first.begin());
  for (int j : p.nbr) p.target.push_back(lower_first[j] + filled[j]++);
  p.source.assign(p.nbr.size(), 0);
  for (int k = 0; k < int(p.nbr.size()); ++k) p.source[p.target[k]] = k;
  p.lower_first = lower_first;
  return p;
}

// W pairs' inputs and outcomes, lane by lane (as kernels/forces.hpp's PairBatch)
struct alignas(64) Lanes {
  double dx[W], dy[W], dz[W], ra[W], rb[W], ma[W], mb[W], kn[W], dv[3][W], wa[3][W], wb[3][W], s[3][W];
  double fa[3][W], ta[3][W], tb[3][W], s_new[3][W];
};

void law_on_lanes(Lanes& b, const ContactCoeffs<double>& c, double dt) {
  const auto L = [](const double* a) { return V(a, std::experimental::element_aligned); };
  const auto S = [](const V& v, double* a) { v.copy_to(a, std::experimental::element_aligned); };
  const V dx = L(b.dx), dy = L(b.dy), dz = L(b.dz), ra = L(b.ra), rb = L(b.rb), kn = L(b.kn);
  const V dist = sqrt(dx * dx + dy * dy + dz * dz), delta = (ra + rb) - dist, inv = V(1.0) / dist;
  const ContactResult<V> res = hooke_history_k<V, true>(
      LawCoeffs<V>{V(c.mu), V(c.kt_over_kn), V(c.gammat_over_gamman), kn,
                   hooke_gamma_n(V(c.damp_factor), pair_mass(L(b.ma), L(b.mb)), kn)},
      ContactKinematics<V>{delta, Vec3<V>{dx * inv, dy * inv, dz * inv}, Vec3<V>{L(b.dv[0]), L(b.dv[1]), L(b.dv[2])},
                           ra - V(0.5) * delta, Vec3<V>{L(b.wa[0]), L(b.wa[1]), L(b.wa[2])}, rb - V(0.5) * delta,
                           Vec3<V>{L(b.wb[0]), L(b.wb[1]), L(b.wb[2])}},
      V(dt), Vec3<V>{L(b.s[0]), L(b.s[1]), L(b.s[2])});
  const Vec3<V>* outs[4] = {&res.force_i, &res.torque_i, &res.torque_j, &res.history};
  double (*dst[4])[W] = {b.fa, b.ta, b.tb, b.s_new};
  for (int o = 0; o < 4; ++o) { S(outs[o]->x, dst[o][0]); S(outs[o]->y, dst[o][1]); S(outs[o]->z, dst[o][2]); }
}

struct Model {
  Model(const Bed& b, Pairs& p, const ContactCoeffs<double>& cc) : bed(b), pairs(p), c(cc) {}
  const Bed& bed;
  Pairs& pairs;
  ContactCoeffs<double> c;
  double dt = 5e-6;
  std::vector<double> f, t;                // per particle, 3 each
  std::vector<int> row_of, slot_of;        // compacted touching pairs
  std::vector<double> shares;              // 6 per pair: what the partner's slot receives
  std::vector<double> row_sums;            // 6 per particle

  bool touching(int i, int j) const {
    double d2 = 0;
    for (int d = 0; d < 3; ++d) d2 += (bed.x[3 * i + d] - bed.x[3 * j + d]) * (bed.x[3 * i + d] - bed.x[3 * j + d]);
    const double s = bed.r[i] + bed.r[j];
    return d2 < s * s;
  }
  void load(Lanes& b, int l, int i, int k) const {
    const int j = pairs.nbr[k];
    b.dx[l] = bed.x[3 * i] - bed.x[3 * j]; b.dy[l] = bed.x[3 * i + 1] - bed.x[3 * j + 1]; b.dz[l] = bed.x[3 * i + 2] - bed.x[3 * j + 2];
    b.ra[l] = bed.r[i]; b.rb[l] = bed.r[j]; b.ma[l] = bed.m[i]; b.mb[l] = bed.m[j]; b.kn[l] = pairs.kn[k];
    for (int d = 0; d < 3; ++d) {
      b.dv[d][l] = bed.v[3 * i + d] - bed.v[3 * j + d];
      b.wa[d][l] = bed.w[3 * i + d]; b.wb[d][l] = bed.w[3 * j + d];
      b.s[d][l] = pairs.hist[3 * k + d];
    }
  }
  // direct scatter (one thread owns everything)
  void scatter(const Lanes& b, int l, int i, int k) {
    const int j = pairs.nbr[k];
    for (int d = 0; d < 3; ++d) {
      pairs.hist[3 * k + d] = b.s_new[d][l];
      f[3 * i + d] += b.fa[d][l]; f[3 * j + d] -= b.fa[d][l];
      t[3 * i + d] += b.ta[d][l]; t[3 * j + d] += b.tb[d][l];
    }
  }
  // tumbler's "once" bookkeeping: the row keeps its own sum, the partner's
  // force and torque go to the partner's packed lower slot
  void share(const Lanes& b, int l, int k, double* row_sum, bool in_pair_order) {
    const int m = in_pair_order ? k : pairs.target[k];
    for (int d = 0; d < 3; ++d) {
      pairs.hist[3 * k + d] = b.s_new[d][l];
      row_sum[d] += b.fa[d][l]; row_sum[3 + d] += b.ta[d][l];
      shares[6 * m + d] = -b.fa[d][l]; shares[6 * m + 3 + d] = b.tb[d][l];
    }
  }

  // rows [row, upto) are finished: store the running row sum (then zeros)
  // as their upper-part sums; returns the first unfinished row
  int close_rows(int row, int upto, double* row_sum) {
    for (; row < upto; ++row)
      for (int e = 0; e < 6; ++e) { row_sums[6 * row + e] = row_sum[e]; row_sum[e] = 0; }
    return row;
  }
  // 1. the law alone, on inputs gathered once beforehand
  double law_only(std::vector<Lanes>& pre) {
    double sum = 0;
    for (Lanes& b : pre) { law_on_lanes(b, c, dt); sum += b.fa[0][0]; }
    return sum;
  }
  // 2. the distance test of every pair, without a branch
  double test_only() {
    int count = 0;
    for (int i = 0; i < bed.n; ++i)
      for (int k = pairs.offsets[i]; k < pairs.offsets[i + 1]; ++k) count += touching(i, pairs.nbr[k]) ? 1 : 0;
    return count;
  }
  // 3. test and lane filling in one loop, a branch per pair (the kernel of 38d7d8c)
  double interleaved() {
    Lanes b{};
    int rows[W], slots[W], i = 0, k = pairs.offsets[0];
    for (;;) {
      int fill = 0;
      while (fill < W && i < bed.n) {
        if (k >= pairs.offsets[i + 1]) { ++i; continue; }
        if (touching(i, pairs.nbr[k])) { load(b, fill, i, k); rows[fill] = i; slots[fill] = k; ++fill; }
        else for (int d = 0; d < 3; ++d) pairs.hist[3 * k + d] = 0;
        ++k;
      }
      if (fill == 0) break;
      law_on_lanes(b, c, dt);
      for (int l = 0; l < fill; ++l) scatter(b, l, rows[l], slots[l]);
    }
    return f[0];
  }
  // 4. two passes: the branch-free test compacts the touching pairs, then W at a time (the kernel of d4d5d63)
  double two_pass(bool tumbler_bookkeeping, bool in_pair_order = false) {
    int n_touch = 0;
    for (int i = 0; i < bed.n; ++i)
      for (int k = pairs.offsets[i]; k < pairs.offsets[i + 1]; ++k) {
        const bool touch = touching(i, pairs.nbr[k]);
        row_of[n_touch] = i; slot_of[n_touch] = k;
        n_touch += touch ? 1 : 0;
      }
    Lanes b{};
    double row_sum[6] = {0, 0, 0, 0, 0, 0};
    int row = 0;
    for (int q0 = 0; q0 < n_touch; q0 += W) {
      const int fill = std::min(W, n_touch - q0);
      for (int l = 0; l < fill; ++l) load(b, l, row_of[q0 + l], slot_of[q0 + l]);
      law_on_lanes(b, c, dt);
      for (int l = 0; l < fill; ++l) {
        if (!tumbler_bookkeeping) { scatter(b, l, row_of[q0 + l], slot_of[q0 + l]); continue; }
        row = close_rows(row, row_of[q0 + l], row_sum);
        share(b, l, slot_of[q0 + l], row_sum, in_pair_order);
      }
    }
    return tumbler_bookkeeping ? shares[0] : f[0];
  }
  // the second kernel of "once": each particle adds its lower slots' shares
  // (streamed, or gathered from where the pairs wrote them) and its row sum
  double sum_shares(bool gathered) {
    double total = 0;
    for (int i = 0; i < bed.n; ++i) {
      double acc[6] = {0, 0, 0, 0, 0, 0};
      for (int s = pairs.lower_first[i]; s < pairs.lower_first[i + 1]; ++s) {
        const int at = gathered ? pairs.source[s] : s;
        for (int e = 0; e < 6; ++e) acc[e] += shares[6 * at + e];
      }
      for (int e = 0; e < 6; ++e) acc[e] += row_sums[6 * i + e];
      for (int d = 0; d < 3; ++d) { f[3 * i + d] = acc[d]; t[3 * i + d] = acc[3 + d]; }
      total += acc[0];
    }
    return total;
  }
  // 6. what the program adds, one feature at a time: chunks of 32 rows (a
  // thread's unit) with the batch zeroed per chunk and blocks of 128 pairs;
  // the periodic image term and the touched flags; walls, gravity and the
  // particle's stores in the sum
  std::vector<int> image, touched;
  std::vector<double> hist_cyl, wall_torque, wall_ratio, wall_kn;  // wall_kn: per particle, as the program
  double chunked(bool images_and_flags, bool walls) {
    constexpr int R = 32, B = 16 * W;
    const double length = 0.18;
    for (int first = 0; first < bed.n; first += R) {
      const int last = std::min(bed.n, first + R);
      Lanes b{};
      int touch_row[B], touch_slot[B];
      double row_sum[6] = {0, 0, 0, 0, 0, 0};
      int r = first, k = pairs.offsets[first], next_to_end = first;
      while (r < last) {
        int n_touch = 0, n_apart = 0;
        while (n_touch + n_apart < B && r < last) {
          if (k >= pairs.offsets[r + 1]) { ++r; continue; }
          const int j = pairs.nbr[k];
          double dx = bed.x[3 * r] - bed.x[3 * j];
          if (images_and_flags) dx += double(image[r] - image[j]) * length;
          const double dy = bed.x[3 * r + 1] - bed.x[3 * j + 1], dz = bed.x[3 * r + 2] - bed.x[3 * j + 2];
          const double sr = bed.r[r] + bed.r[j];
          const bool touch = dx * dx + dy * dy + dz * dz < sr * sr;
          const bool was = images_and_flags ? touched[k] != 0 : false;
          touch_row[n_touch] = r; touch_slot[n_touch] = k;
          n_touch += touch ? 1 : 0;
          n_apart += int(!touch) & int(was);
          ++k;
        }
        for (int q0 = 0; q0 < n_touch; q0 += W) {
          const int fill = std::min(W, n_touch - q0);
          for (int l = 0; l < fill; ++l) load(b, l, touch_row[q0 + l], touch_slot[q0 + l]);
          law_on_lanes(b, c, dt);
          for (int l = 0; l < fill; ++l) {
            next_to_end = close_rows(next_to_end, touch_row[q0 + l], row_sum);
            share(b, l, touch_slot[q0 + l], row_sum, false);
            if (images_and_flags) touched[touch_slot[q0 + l]] = 1;
          }
        }
      }
      close_rows(next_to_end, last, row_sum);
    }
    if (!walls) return sum_shares(false);
    const double cyl_radius = 0.03, omega = 15 * 2 * 3.14159265358979323846 / 60;
    double total = 0;
    for (int i = 0; i < bed.n; ++i) {
      double acc[6] = {bed.m[i] * 0.0, bed.m[i] * 0.0, bed.m[i] * -9.81, 0, 0, 0};
      for (int s2 = pairs.lower_first[i]; s2 < pairs.lower_first[i + 1]; ++s2)
        for (int e = 0; e < 6; ++e) acc[e] += shares[6 * s2 + e];
      for (int e = 0; e < 6; ++e) acc[e] += row_sums[6 * i + e];
      Vec3<double> s_cyl{hist_cyl[3 * i], hist_cyl[3 * i + 1], hist_cyl[3 * i + 2]}, no_roll{0, 0, 0};
      const WallContact<double> cyl = cylinder_contact<double, true>(
          c, wall_kn[i], cyl_radius, omega, dt, {bed.x[3 * i], bed.x[3 * i + 1], bed.x[3 * i + 2]},
          {bed.v[3 * i], bed.v[3 * i + 1], bed.v[3 * i + 2]}, {bed.w[3 * i], bed.w[3 * i + 1], bed.w[3 * i + 2]}, bed.r[i], bed.m[i], s_cyl,
          no_roll);
      if (cyl.touching || hist_cyl[3 * i] != 0 || hist_cyl[3 * i + 1] != 0 || hist_cyl[3 * i + 2] != 0) {
        hist_cyl[3 * i] = s_cyl.x; hist_cyl[3 * i + 1] = s_cyl.y; hist_cyl[3 * i + 2] = s_cyl.z;
      }
      const double fw[3] = {cyl.force.x, cyl.force.y, cyl.force.z}, tw[3] = {cyl.torque.x, cyl.torque.y, cyl.torque.z};
      for (int d = 0; d < 3; ++d) { f[3 * i + d] = acc[d] + fw[d]; t[3 * i + d] = acc[3 + d] + tw[d]; }
      wall_ratio[i] = cyl.overlap_ratio;
      wall_torque[i] = cyl.axial_torque_on_wall;
      total += f[3 * i];
    }
    return total;
  }
  // what the program does between two force evaluations: the integrator's
  // passes over the particle arrays (kick, drift, kick) and the halo copy,
  // here a kick-drift pass over x, v, w, f, t that leaves the bed unchanged
  // (the caches see the same traffic)
  std::vector<double> x_build, scratch;
  double integrator_like() {
    double moved = 0;
    for (int i = 0; i < bed.n; ++i)
      for (int d = 0; d < 3; ++d) {
        const double dv = 0 * f[3 * i + d], dw = 0 * t[3 * i + d];
        scratch[9 * i + d] = bed.v[3 * i + d] + dv;
        scratch[9 * i + 3 + d] = bed.w[3 * i + d] + dw;
        scratch[9 * i + 6 + d] = bed.x[3 * i + d] + 0 * scratch[9 * i + d];
        const double disp = scratch[9 * i + 6 + d] - x_build[3 * i + d];
        moved = disp * disp > moved ? disp * disp : moved;
      }
    return moved;
  }
  // 5. the scalar law, one pair at a time, direct scatter: the plain serial kernel
  double scalar() {
    for (int i = 0; i < bed.n; ++i)
      for (int k = pairs.offsets[i]; k < pairs.offsets[i + 1]; ++k) {
        const int j = pairs.nbr[k];
        if (!touching(i, j)) { for (int d = 0; d < 3; ++d) pairs.hist[3 * k + d] = 0; continue; }
        const double dx = bed.x[3 * i] - bed.x[3 * j], dy = bed.x[3 * i + 1] - bed.x[3 * j + 1], dz = bed.x[3 * i + 2] - bed.x[3 * j + 2];
        const double dist = std::sqrt(dx * dx + dy * dy + dz * dz), delta = bed.r[i] + bed.r[j] - dist, inv = 1 / dist;
        const double kn = pairs.kn[k];
        const Vec3<double> vi{bed.v[3 * i], bed.v[3 * i + 1], bed.v[3 * i + 2]}, vj{bed.v[3 * j], bed.v[3 * j + 1], bed.v[3 * j + 2]};
        const ContactResult<double> res = hooke_history_k<double, true>(
            LawCoeffs<double>{c.mu, c.kt_over_kn, c.gammat_over_gamman, kn,
                              hooke_gamma_n(c.damp_factor, pair_mass(bed.m[i], bed.m[j]), kn)},
            ContactKinematics<double>{delta, Vec3<double>{dx * inv, dy * inv, dz * inv}, vi - vj, bed.r[i] - 0.5 * delta,
                                      Vec3<double>{bed.w[3 * i], bed.w[3 * i + 1], bed.w[3 * i + 2]},
                                      bed.r[j] - 0.5 * delta,
                                      Vec3<double>{bed.w[3 * j], bed.w[3 * j + 1], bed.w[3 * j + 2]}},
            dt, Vec3<double>{pairs.hist[3 * k], pairs.hist[3 * k + 1], pairs.hist[3 * k + 2]});
        pairs.hist[3 * k] = res.history.x; pairs.hist[3 * k + 1] = res.history.y; pairs.hist[3 * k + 2] = res.history.z;
        const double fa[3] = {res.force_i.x, res.force_i.y, res.force_i.z}, ta[3] = {res.torque_i.x, res.torque_i.y, res.torque_i.z},
                     tb[3] = {res.torque_j.x, res.torque_j.y, res.torque_j.z};
        for (int d = 0; d < 3; ++d) { f[3 * i + d] += fa[d]; f[3 * j + d] -= fa[d]; t[3 * i + d] += ta[d]; t[3 * j + d] += tb[d]; }
      }
    return f[0];
  }
};

template <class Body>
double ns_per_particle_step(int n, int repeats, Body&& body) {
  const int steps = 200;
  std::vector<double> ns;
  double sink = 0;
  for (int rep = 0; rep < repeats; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int s = 0; s < steps; ++s) sink += body();
    ns.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / steps / n * 1e9);
  }
  std::sort(ns.begin(), ns.end());
  if (sink == 12345.678) std::printf(" ");  // keep the work
  return ns[ns.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s CHECKPOINT.h5 [repeats]\n", argv[0]);
    return 2;
  }
  const int repeats = argc > 2 ? std::max(1, std::atoi(argv[2])) : 5;
  Bed bed;
  try {
    const h5::Handle file = h5::open_file(argv[1], false);
    bed.x = h5::read_doubles(file.id(), "x"); bed.v = h5::read_doubles(file.id(), "v"); bed.w = h5::read_doubles(file.id(), "w");
    bed.r = h5::read_doubles(file.id(), "radius"); bed.m = h5::read_doubles(file.id(), "mass");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s (give a tumbler checkpoint, e.g. runs/perf/bench_20k-settled/checkpoint-*.h5)\n", argv[0], e.what());
    return 1;
  }
  bed.n = int(bed.r.size());
  const ContactCoeffs<double> c = material();
  Pairs pairs = list_pairs(bed, 0.0005, c);
  Model m(bed, pairs, c);
  m.f.assign(3 * bed.n, 0.0); m.t.assign(3 * bed.n, 0.0);
  m.row_of.assign(pairs.nbr.size(), 0); m.slot_of.assign(pairs.nbr.size(), 0);
  m.shares.assign(6 * pairs.nbr.size(), 0.0); m.row_sums.assign(6 * bed.n, 0.0);
  const int n_touch = int(m.test_only());
  std::vector<Lanes> pre;  // every touching pair's inputs, W to a batch
  for (int i = 0, q = 0; i < bed.n; ++i)
    for (int k = pairs.offsets[i]; k < pairs.offsets[i + 1]; ++k)
      if (m.touching(i, pairs.nbr[k])) {
        if (q % W == 0) pre.emplace_back();
        m.load(pre.back(), q % W, i, k);
        ++q;
      }
  std::printf("%s: %d particles, %.2f pairs per particle within the 0.5 mm skin, %.0f %% touching; %d lanes, one thread\n\n",
              argv[1], bed.n, double(pairs.nbr.size()) / bed.n, 100.0 * n_touch / pairs.nbr.size(), W);
  std::printf("| variant | ns per particle-step |\n|---|---|\n");
  const auto row = [&](const char* name, double ns) { std::printf("| %s | %.1f |\n", name, ns); };
  row("the law alone, on lanes gathered beforehand", ns_per_particle_step(bed.n, repeats, [&] { return m.law_only(pre); }));
  row("the distance test alone, branch-free", ns_per_particle_step(bed.n, repeats, [&] { return m.test_only(); }));
  row("test and lane filling in one loop, direct scatter", ns_per_particle_step(bed.n, repeats, [&] { return m.interleaved(); }));
  row("two passes (branch-free test, then lanes), direct scatter", ns_per_particle_step(bed.n, repeats, [&] { return m.two_pass(false); }));
  row("two passes, tumbler's row sums and partner shares", ns_per_particle_step(bed.n, repeats, [&] { return m.two_pass(true); }));
  row("two passes with shares, then the sum kernel (shares in the partner's slots)",
      ns_per_particle_step(bed.n, repeats, [&] { return m.two_pass(true) + m.sum_shares(false); }));
  row("the same, shares written in pair order and gathered by the sum",
      ns_per_particle_step(bed.n, repeats, [&] { return m.two_pass(true, true) + m.sum_shares(true); }));
  m.image.assign(bed.n, 0); m.touched.assign(pairs.nbr.size(), 1);
  m.hist_cyl.assign(3 * bed.n, 0.0); m.wall_torque.assign(bed.n, 0.0); m.wall_ratio.assign(bed.n, 0.0);
  for (int i = 0; i < bed.n; ++i) m.wall_kn.push_back(hooke_kn(c, bed.r[i], bed.m[i]));
  row("the same in the program's chunks of 32 rows and blocks of 128 pairs",
      ns_per_particle_step(bed.n, repeats, [&] { return m.chunked(false, false); }));
  row("... with the periodic image term and the touched flags",
      ns_per_particle_step(bed.n, repeats, [&] { return m.chunked(true, false); }));
  row("... and the cylinder wall, gravity and the particle's stores in the sum",
      ns_per_particle_step(bed.n, repeats, [&] { return m.chunked(true, true); }));
  m.x_build = bed.x; m.scratch.assign(9 * bed.n, 0.0);
  const double integ = ns_per_particle_step(bed.n, repeats, [&] { return m.integrator_like(); });
  row("an integrator-like pass alone (x, v, w, f, t)", integ);
  row("the full model with that pass between steps, less the pass alone",
      ns_per_particle_step(bed.n, repeats, [&] { return m.chunked(true, true) + m.integrator_like(); }) - integ);
  row("scalar law one pair at a time, direct scatter", ns_per_particle_step(bed.n, repeats, [&] { return m.scalar(); }));
  return 0;
}
#else
int main() {
  std::fprintf(stderr, "tumbler_pair_model models the host simd kernel: build it without a GPU backend\n");
  return 1;
}
#endif
