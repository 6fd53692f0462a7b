// Diagnostics against synthetic particle sets with known answers.
#include <catch2/catch.hpp>

#include <random>

#include "diag/diagnostics.hpp"
#include "helpers.hpp"

using namespace tumbler;
using namespace tumbler::test;

namespace {
using Row = std::map<std::string, std::vector<double>>;

Scene diag_scene() {
  return make_scene({"tumbler.diameter=0.06", "tumbler.length=0.1", "output.axial_slices=20"});
}

// Random non-checked positions in the bottom half of the cylinder; species
// chosen by `pick(x, y, z)`.
template <class Pick>
HostParticles synthetic_bed(const Scene& s, int n, unsigned seed, Pick pick) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Body> bodies;
  const double big_r = s.cyl_radius() - 0.003;
  while (int(bodies.size()) < n) {
    const double x = u(rng) * s.length, y = (2 * u(rng) - 1) * big_r, z = -u(rng) * big_r;
    if (y * y + z * z > big_r * big_r) continue;
    const int species = pick(x, y, z);
    if (species < 0) continue;  // dropped by the picker
    bodies.push_back({species, {x, y, z}, {0, 0, 0}, {0, 0, 0}});
  }
  return make_particles(s, bodies);
}

Row diagnose(const Scene& s, const HostParticles& hp) {
  Simulation<double> sim(s, hp);
  Diagnostics diag(s);
  Row row;
  std::map<std::string, std::string> units;
  diag.append(sim.particles(), sim.slabs(), row, units);
  return row;
}
}  // namespace

TEST_CASE("segregation index of known profiles", "[diagnostics]") {
  CHECK(segregation_index({0.5, 0.5, 0.5}) == 0.0);
  CHECK(segregation_index({1.0, 0.0, 1.0, 0.0}) == 1.0);        // pure bands
  CHECK(segregation_index({0.75, 0.25}) == Approx(0.5));
  CHECK(segregation_index({std::nan(""), 1.0, 0.0}) == 1.0);  // empty slices skipped
}

TEST_CASE("a sphere's volume is split exactly between slabs", "[diagnostics]") {
  const double r = 0.002, v = 4.0 / 3.0 * M_PI * r * r * r;
  CHECK(sphere_slab_volume(0, r, -1, 1) == Approx(v));
  CHECK(sphere_slab_volume(0, r, -1, 0) == Approx(v / 2));
  CHECK(sphere_slab_volume(0, r, -r, -r / 2) + sphere_slab_volume(0, r, -r / 2, 1) == Approx(v));
  CHECK(sphere_slab_volume(0, r, r, 2 * r) == 0.0);
}

TEST_CASE("I_seg: random mixture near 0, pure bands 1, radial core 0", "[diagnostics]") {
  const Scene s = diag_scene();
  std::mt19937 rng(3);
  std::bernoulli_distribution coin(0.5);
  // equal numbers of both sizes: the volume split is 2.5^3 to 1 for the large;
  // weight the draw so volumes are equal on average (p_large = 1 / (1 + 15.6))
  const double p_large = 1.0 / (1.0 + std::pow(2.5, 3));
  std::bernoulli_distribution draw(p_large);
  const HostParticles mixed = synthetic_bed(s, 20000, 1, [&](double, double, double) { return draw(rng) ? kLarge : kSmall; });
  const double mixed_iseg = diagnose(s, mixed).at("i_seg")[0];
  // finite-size floor: ~1200 small + 75 large per slice; the large count's
  // Poisson noise alone gives |f_l - 0.5| ~ 0.5 / sqrt(75) sqrt(2 / pi) ~ 0.046
  // per species term, so I_seg ~ 0.09; the test allows up to twice that
  INFO("random mixture: I_seg = " << mixed_iseg);
  CHECK(mixed_iseg < 0.2);

  // pure bands, spheres kept a radius away from the band edges (0.025 m apart)
  const double band = 0.025;
  const HostParticles bands = synthetic_bed(s, 8000, 2, [&](double x, double, double) {
    return int(x / band) % 2 == 0 ? kLarge : kSmall;
  });
  HostParticles clean;
  for (std::size_t i = 0; i < bands.size(); ++i) {
    const double x = bands.x[3 * i], r = bands.radius[i];
    const double edge = std::fmod(x, band);
    if (edge < r || edge > band - r) continue;
    for (int d = 0; d < 3; ++d) { clean.x.push_back(bands.x[3 * i + d]); clean.v.push_back(0); clean.w.push_back(0); }
    clean.radius.push_back(r); clean.mass.push_back(bands.mass[i]); clean.species.push_back(bands.species[i]);
    clean.gid.push_back(std::int64_t(clean.gid.size()));
  }
  const Row banded = diagnose(s, clean);
  CHECK(banded.at("i_seg")[0] == Approx(1.0).margin(1e-12));
  CHECK(banded.at("band_wavelength")[0] == Approx(2 * band));

  // radial core: small inside r_c, large outside, uniform along x; outer
  // particles kept with probability p so both species have equal volumes
  const double r_c = 0.02, r_out = s.cyl_radius() - 0.003;
  const double keep = r_c * r_c / (r_out * r_out - r_c * r_c) / std::pow(2.5, 3);
  std::uniform_real_distribution<double> u01(0, 1);
  const HostParticles core = synthetic_bed(s, 20000, 4, [&](double, double y, double z) {
    if (std::hypot(y, z) < r_c) return kSmall;
    return u01(rng) < keep ? kLarge : -1;
  });
  const Row core_row = diagnose(s, core);
  const double core_iseg = core_row.at("i_seg")[0];
  INFO("radial core: I_seg = " << core_iseg);
  CHECK(core_iseg < 0.2);  // same finite-size floor as the mixture, far from 1
  // the radial measure sees the core: small particles sit nearer the axis
  CHECK(core_row.at("radial_small")[0] < 0.75 * core_row.at("radial_large")[0]);
  const Row mixed_row = diagnose(s, mixed);
  CHECK(mixed_row.at("radial_small")[0] == Approx(mixed_row.at("radial_large")[0]).epsilon(0.05));
}

TEST_CASE("the wavelength of sinusoidal bands is recovered", "[diagnostics]") {
  const Scene s = diag_scene();
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(0, 1);
  const double lambda = 0.1 / 4;
  const HostParticles hp = synthetic_bed(s, 20000, 5, [&](double x, double, double) {
    const double p = 0.06 * (1 + std::sin(2 * M_PI * x / lambda));  // large-rich where sin > 0
    return u(rng) < p ? kLarge : kSmall;
  });
  const Row row = diagnose(s, hp);
  CHECK(row.at("band_wavelength")[0] == Approx(lambda));
  CHECK(row.at("band_amplitude")[0] > 0.1);
}

TEST_CASE("the free-surface angle of a tilted bed is recovered", "[diagnostics]") {
  const Scene s = diag_scene();
  for (const double angle_deg : {0.0, 25.0, 35.0}) {
    const double a = angle_deg * M_PI / 180;
    // bed below the chord through the axis with normal (-sin a, cos a)
    // a simple cubic lattice of touching 2 mm spheres (solid fraction 0.52)
    // built in the bed's frame (symmetric about the surface normal), then
    // tilted by the angle
    std::vector<Body> bodies;
    const double big_r = s.cyl_radius() - 0.001, h = 0.002;
    for (double x = 0.001; x < s.length; x += h)
      for (double yp = 0.5 * h; yp <= big_r; yp += h)
        for (double zp = -0.5 * h; zp >= -big_r; zp -= h)
          for (const double sy : {-1.0, 1.0}) {
            if (yp * yp + zp * zp > big_r * big_r) continue;
            const double y = std::cos(a) * sy * yp - std::sin(a) * zp;
            const double z = std::sin(a) * sy * yp + std::cos(a) * zp;
            bodies.push_back({kSmall, {x, y, z}, {0, 0, 0}, {0, 0, 0}});
          }
    const Row row = diagnose(s, make_particles(s, bodies));
    INFO("tilt " << angle_deg);
    CHECK(row.at("repose_angle_deg")[0] == Approx(angle_deg).margin(0.5));
    CHECK(row.at("surface_height")[0] == Approx(0.0).margin(0.003));  // chord through the axis
  }
}

TEST_CASE("the large fraction at the free surface sees a large layer on top", "[diagnostics]") {
  const Scene s = diag_scene();
  // flat bed below z = 0: the top 12 mm (more than the 2 large diameters
  // the measure looks at) of one species, the rest of the other, equal volumes
  // kept by thinning the small spheres' layer
  for (const int top : {kLarge, kSmall}) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u01(0, 1);
    const HostParticles bed = synthetic_bed(s, 12000, 6, [&](double, double, double z) {
      const int sp = z > -0.012 ? top : (top == kLarge ? kSmall : kLarge);
      return sp == kSmall || u01(rng) < 1 / std::pow(2.5, 3) ? sp : -1;
    });
    const Row row = diagnose(s, bed);
    INFO("top layer: " << (top == kLarge ? "large" : "small") << ", surface_f_large " << row.at("surface_f_large")[0]);
    if (top == kLarge) CHECK(row.at("surface_f_large")[0] > 0.95);
    else CHECK(row.at("surface_f_large")[0] < 0.05);
  }
}

TEST_CASE("the waviness of the mixed layer is recovered", "[diagnostics]") {
  const Scene s = diag_scene();  // L = 0.1 m, 20 slices
  // flat bed below z = 0; large above an interface at depth 8 mm + 2 mm sin(2 pi x / 0.05), small below
  const double depth0 = 0.008, amp = 0.002, lambda = 0.05;
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> u01(0, 1);
  const HostParticles bed = synthetic_bed(s, 30000, 7, [&](double x, double, double z) {
    const double interface = -(depth0 + amp * std::sin(2 * M_PI * x / lambda));
    if (z > interface) return u01(rng) < 1 / std::pow(2.5, 3) ? kLarge : -1;  // equal number density of volume
    return kSmall;
  });
  const Row row = diagnose(s, bed);
  const double surface = row.at("surface_height")[0];
  INFO("surface " << surface << " m, mean depth " << row.at("mixed_layer_mean_depth")[0] << " m, amplitude "
                  << row.at("mixed_layer_amplitude")[0] << " m, wavelength " << row.at("mixed_layer_wavelength")[0]);
  CHECK(row.at("mixed_layer_wavelength")[0] == Approx(lambda));
  // the interface is smeared over a particle size and the surface sits a bin
  // (2 mm) from z = 0: amplitude within 25 %, mean depth within 2 mm
  CHECK(row.at("mixed_layer_amplitude")[0] == Approx(amp).epsilon(0.25));
  CHECK(row.at("mixed_layer_mean_depth")[0] == Approx(depth0 + surface).margin(0.002));
  // a flat interface: no waviness to speak of
  const HostParticles flat = synthetic_bed(s, 30000, 8, [&](double, double, double z) {
    if (z > -depth0) return u01(rng) < 1 / std::pow(2.5, 3) ? kLarge : -1;
    return kSmall;
  });
  CHECK(diagnose(s, flat).at("mixed_layer_amplitude")[0] < 0.25 * amp);
}
