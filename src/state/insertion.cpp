// Random sequential insertion with a hash grid (periodic along x when the
// tumbler is). Largest species first: big spheres are the hardest to place.
#include "insertion.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <random>
#include <string>

namespace tumbler {

double target_solid_volume(const Scene& s) {
  const double r = s.cyl_radius();
  return s.fill * s.fill_packing * M_PI * r * r * s.length;
}

double expected_particle_count(const Scene& s) {
  double n = 0;
  for (const auto& sp : s.species) {
    const double mean_vol = M_PI / 6 * std::pow(sp.diameter, 3) * (1 + sp.spread * sp.spread);
    n += sp.volume_fraction * target_solid_volume(s) / mean_vol;
  }
  return n;
}

HostParticles insert_particles(const Scene& s) {
  const double big_r = s.cyl_radius(), len = s.length;
  const double r_max = s.max_radius();
  const double cell = 2 * r_max;
  const int nx = std::max(1, int(len / cell)), ny = std::max(1, int(2 * big_r / cell));
  const double cx = len / nx, cy = 2 * big_r / ny;
  std::vector<std::vector<int>> grid(std::size_t(nx) * ny * ny);
  auto cell_index = [&](double x, double y, double z) {
    int ix = std::clamp(int(x / cx), 0, nx - 1);
    int iy = std::clamp(int((y + big_r) / cy), 0, ny - 1);
    int iz = std::clamp(int((z + big_r) / cy), 0, ny - 1);
    return std::array<int, 3>{ix, iy, iz};
  };

  HostParticles hp;
  std::mt19937_64 rng(s.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);

  std::vector<int> order(s.species.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return s.species[a].diameter > s.species[b].diameter; });

  const double v_solid = target_solid_volume(s);
  for (int sp : order) {
    const SpeciesSpec& spec = s.species[sp];
    const double target = spec.volume_fraction * v_solid;
    double placed = 0;
    while (true) {
      const double d = spec.diameter * (1 - spec.spread + 2 * spec.spread * unit(rng));
      const double r = 0.5 * d;
      const double vol = M_PI / 6 * d * d * d;
      if (placed + 0.5 * vol > target) break;  // closest to the target volume
      bool ok = false;
      double x = 0, y = 0, z = 0;
      for (int attempt = 0; attempt < 200000 && !ok; ++attempt) {
        const double rho_max = big_r - r;
        y = (2 * unit(rng) - 1) * rho_max;
        z = (2 * unit(rng) - 1) * rho_max;
        x = s.periodic ? unit(rng) * len : r + unit(rng) * (len - 2 * r);
        if (y * y + z * z > rho_max * rho_max) continue;
        const auto c = cell_index(x, y, z);
        ok = true;
        for (int ax = -1; ax <= 1 && ok; ++ax) {
          int ix = c[0] + ax;
          double shift = 0;
          if (ix < 0 || ix >= nx) {
            if (!s.periodic || nx < 3) { if (ix < 0 || ix >= nx) continue; }
            shift = ix < 0 ? -len : len;
            ix = (ix + nx) % nx;
          }
          for (int ay = -1; ay <= 1 && ok; ++ay) {
            const int iy = c[1] + ay;
            if (iy < 0 || iy >= ny) continue;
            for (int az = -1; az <= 1 && ok; ++az) {
              const int iz = c[2] + az;
              if (iz < 0 || iz >= ny) continue;
              for (int q : grid[(std::size_t(ix) * ny + iy) * ny + iz]) {
                const double dx = x - (hp.x[3 * q] + shift), dy = y - hp.x[3 * q + 1], dz = z - hp.x[3 * q + 2];
                const double sr = r + hp.radius[q];
                if (dx * dx + dy * dy + dz * dz < sr * sr) { ok = false; break; }
              }
            }
          }
        }
      }
      if (!ok)
        throw SceneError(s.source + ": key 'tumbler.fill': could not place particle " + std::to_string(hp.size()) +
                         " of species '" + spec.name + "' without overlap after 200000 tries; lower tumbler.fill or "
                         "tumbler.fill_packing");
      const auto c = cell_index(x, y, z);
      grid[(std::size_t(c[0]) * ny + c[1]) * ny + c[2]].push_back(int(hp.size()));
      hp.x.insert(hp.x.end(), {x, y, z});
      hp.v.insert(hp.v.end(), {0.0, 0.0, 0.0});
      hp.w.insert(hp.w.end(), {0.0, 0.0, 0.0});
      hp.radius.push_back(r);
      hp.mass.push_back(spec.density * vol);
      hp.species.push_back(sp);
      hp.gid.push_back(std::int64_t(hp.size()) - 1 + 0);
      placed += vol;
    }
  }
  for (std::size_t i = 0; i < hp.gid.size(); ++i) hp.gid[i] = std::int64_t(i);
  return hp;
}

}  // namespace tumbler
