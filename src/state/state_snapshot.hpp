// The full state of a run in host memory (double precision for any Real):
// what checkpoints store, what migrates between ranks.
#pragma once
#include <algorithm>
#include <cstdint>
#include <vector>

#include "insertion.hpp"

namespace tumbler {

// Everything a checkpoint holds beyond the scene, in the simulation's
// current particle order (host copies, double precision for any Real).
struct StateSnapshot {
  long step = 0;
  double wall_angle = 0;
  long n_rebuilds = 0;
  int history_width = 3;            // a contact's history: per pair slot, per particle and wall
  HostParticles particles;          // owned, in index order
  std::vector<double> f, t, x_build;                  // 3 per particle
  std::vector<double> hist_cyl, hist_end_lo, hist_end_hi;  // history_width per particle (empty: none)
  std::vector<int> list_offsets;    // CSR rows of the pair histories
  std::vector<std::int64_t> list_gid;
  std::vector<double> list_hist;    // history_width per slot

  // Every per-particle array: visit(values, name, width, axial), axial for
  // the positions (which extend shifts along the axis). The names and order
  // are those of the carried fields of Particles::for_each_field, the one
  // declaration of a particle's fields (tests/test_io.cpp checks that they
  // agree); an empty array is a field the scene does not have.
  template <class Self, class F>
  static void for_each_field(Self& s, F&& visit) {
    auto& p = s.particles;
    visit(p.x, "x", 3, true); visit(p.v, "v", 3, false); visit(p.w, "w", 3, false);
    visit(p.radius, "radius", 1, false); visit(p.mass, "mass", 1, false);
    visit(p.species, "species", 1, false); visit(p.gid, "gid", 1, false);
    visit(s.f, "f", 3, false); visit(s.t, "t", 3, false); visit(s.x_build, "x_build", 3, true);
    visit(s.hist_cyl, "hist_cyl", s.history_width, false);
    visit(s.hist_end_lo, "hist_end_lo", s.history_width, false);
    visit(s.hist_end_hi, "hist_end_hi", s.history_width, false);
  }
};

// The particles in global-id order (whatever order a run keeps them in).
inline HostParticles sorted_by_gid(const HostParticles& in) {
  std::vector<std::size_t> order(in.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return in.gid[a] < in.gid[b]; });
  HostParticles out;
  for (const std::size_t i : order) {
    for (int d = 0; d < 3; ++d) {
      out.x.push_back(in.x[3 * i + d]); out.v.push_back(in.v[3 * i + d]); out.w.push_back(in.w[3 * i + d]);
    }
    out.radius.push_back(in.radius[i]); out.mass.push_back(in.mass[i]);
    out.species.push_back(in.species[i]); out.gid.push_back(in.gid[i]);
  }
  return out;
}

// The state with `width` history values per contact, for a scene whose law
// keeps another number than the one saved (a bed settled under Hooke run on
// with epsd2 rolling, say): each contact keeps its first values (the
// tangential history comes first in every law), the rest start at zero.
inline StateSnapshot with_history_width(StateSnapshot s, int width) {
  const int old = s.history_width;
  if (old == width) return s;
  const auto resize = [&](std::vector<double>& values) {
    if (values.empty() || old == 0) { values.clear(); return; }
    const std::size_t n = values.size() / std::size_t(old);
    std::vector<double> out(n * std::size_t(width), 0.0);
    for (std::size_t i = 0; i < n; ++i)
      for (int d = 0; d < std::min(old, width); ++d) out[i * std::size_t(width) + d] = values[i * std::size_t(old) + d];
    values.swap(out);
  };
  for (auto* v : {&s.hist_cyl, &s.hist_end_lo, &s.hist_end_hi, &s.list_hist}) resize(*v);
  if (width == 0) {  // no history at all: no pair keeps one
    s.list_gid.clear();
    s.list_offsets.assign(s.particles.size() + 1, 0);
  } else if (old == 0) {  // none was saved: every pair starts at zero
    s.list_gid.clear();
    s.list_hist.clear();
    s.list_offsets.assign(s.particles.size() + 1, 0);
  }
  s.history_width = width;
  return s;
}

}  // namespace tumbler
