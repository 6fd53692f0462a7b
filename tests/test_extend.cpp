// tumbler extend (state/extend.hpp): K copies of a periodic bed laid end to end.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "helpers.hpp"
#include "state/extend.hpp"

using namespace tumbler;
using namespace tumbler::test;

namespace {
Scene short_bed() {
  return make_scene({"tumbler.diameter=0.03", "tumbler.length=0.024", "gravity.g=9.81", "tumbler.rpm=30",
                     "species.large.diameter=0.003", "tumbler.fill=0.4"});
}
// contacts by (row id, neighbor id) -> history
std::map<std::pair<std::int64_t, std::int64_t>, std::array<double, 3>> contacts(const StateSnapshot& s) {
  std::map<std::pair<std::int64_t, std::int64_t>, std::array<double, 3>> out;
  for (std::size_t i = 0; i + 1 < s.list_offsets.size(); ++i)
    for (int k = s.list_offsets[i]; k < s.list_offsets[i + 1]; ++k)
      out[{s.particles.gid[i], s.list_gid[k]}] = {s.list_hist[3 * k], s.list_hist[3 * k + 1], s.list_hist[3 * k + 2]};
  return out;
}
}  // namespace

TEST_CASE("extend: K copies carry every particle, momentum and contact history", "[extend]") {
  const Scene s = short_bed();
  Simulation<double> sim(s, insert_particles(s));
  sim.run_steps(6000);
  const StateSnapshot bed = sim.snapshot();
  const std::size_t n = bed.particles.size();
  const int K = 3;
  const StateSnapshot ext = extend_periodic(bed, s.length, K);
  REQUIRE(ext.particles.size() == K * n);
  // ids 0 .. K N - 1, each once
  std::set<std::int64_t> ids(ext.particles.gid.begin(), ext.particles.gid.end());
  CHECK(ids.size() == K * n);
  CHECK(*ids.begin() == 0);
  CHECK(*ids.rbegin() == std::int64_t(K * n) - 1);
  // momentum: K times the original's
  for (int d = 0; d < 3; ++d) {
    double p0 = 0, p1 = 0;
    for (std::size_t i = 0; i < n; ++i) p0 += bed.particles.mass[i] * bed.particles.v[3 * i + d];
    for (std::size_t i = 0; i < K * n; ++i) p1 += ext.particles.mass[i] * ext.particles.v[3 * i + d];
    CHECK(p1 == Approx(K * p0).margin(1e-15));
  }
  // every contact K times, with its history (its sign where the ids swap order)
  const auto before = contacts(bed), after = contacts(ext);
  REQUIRE(!before.empty());
  CHECK(after.size() == K * before.size());
  std::vector<std::int64_t> sorted = bed.particles.gid;
  std::sort(sorted.begin(), sorted.end());
  std::size_t crossing = 0;
  for (const auto& [key, h] : after) {
    const std::int64_t ri = key.first % std::int64_t(n), rj = key.second % std::int64_t(n);
    const auto it = before.find({sorted[ri], sorted[rj]});
    REQUIRE(it != before.end());
    const bool flipped = (sorted[ri] < sorted[rj]) != (key.first < key.second);
    for (int d = 0; d < 3; ++d) CHECK(h[d] == (flipped ? -it->second[d] : it->second[d]));
    if (key.first / std::int64_t(n) != key.second / std::int64_t(n)) ++crossing;
  }
  CHECK(crossing > 0);  // pairs across the seam between copies exist and were carried
  // rows stay sorted by neighbor id
  for (std::size_t i = 0; i + 1 < ext.list_offsets.size(); ++i)
    CHECK(std::is_sorted(ext.list_gid.begin() + ext.list_offsets[i], ext.list_gid.begin() + ext.list_offsets[i + 1]));
}

TEST_CASE("extend: each copy follows the original within rounding over the first steps", "[extend]") {
  const Scene s = short_bed();
  Simulation<double> sim(s, insert_particles(s));
  sim.run_steps(6000);
  const StateSnapshot bed = sim.snapshot();
  const int K = 2;
  const Scene longer = load_scene_from_string(s.resolved_toml, s.source, {"tumbler.length=0.048"});
  Simulation<double> original(s, bed), copies(longer, extend_periodic(bed, s.length, K));
  const int steps = 400;
  original.run_steps(steps);
  copies.run_steps(steps);
  const HostParticles a = original.particles_by_gid(), b = copies.particles_by_gid();
  const std::size_t n = a.size();
  REQUIRE(b.size() == K * n);
  double dx = 0, dv = 0, vmax = 0;
  for (int c = 0; c < K; ++c)
    for (std::size_t i = 0; i < n; ++i)
      for (int d = 0; d < 3; ++d) {
        double e = b.x[3 * (c * n + i) + d] - a.x[3 * i + d];
        if (d == 0) e -= s.length * std::round(e / s.length);  // the same place modulo the original period
        dx = std::max(dx, std::abs(e));
        dv = std::max(dv, std::abs(b.v[3 * (c * n + i) + d] - a.v[3 * i + d]));
        vmax = std::max(vmax, std::abs(a.v[3 * i + d]));
      }
  INFO("max position difference " << dx << " m, velocity " << dv << " of " << vmax << " m/s after " << steps << " steps");
  // rounding: the copies sum their contact forces in another order; a wrong
  // history sign or partner would differ by the tangential force itself
  CHECK(dx < 1e-12);
  CHECK(dv < 1e-9 * vmax);
}
