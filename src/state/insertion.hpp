// Initial state: particles placed at random, without overlap, in the whole
// tumbler volume (as in the paper: no gravity during insertion) until each
// species reaches its target solid volume
//   V_solid = fill * fill_packing * pi R^2 L,  V_species = volume_fraction * V_solid
// (fill: the fraction of the tumbler the settled bed occupies if it packs at
// fill_packing). Sizes uniform in [1 - spread, 1 + spread] x diameter. Host
// code with one seeded std::mt19937_64: identical for any thread count.
#pragma once
#include <cstdint>
#include <vector>

#include "../scene/scene.hpp"

namespace tumbler {

struct HostParticles {
  std::vector<double> x;     // 3 per particle
  std::vector<double> v, w;  // 3 per particle
  std::vector<double> radius, mass;
  std::vector<int> species;
  std::vector<std::int64_t> gid;
  std::size_t size() const { return radius.size(); }
};

HostParticles insert_particles(const Scene& s);

// Expected particle count of a scene (from volumes, before insertion).
double expected_particle_count(const Scene& s);

// Solid volume of a scene's bed (m^3).
double target_solid_volume(const Scene& s);

}  // namespace tumbler
