// Flowing-layer fields and displacement maps against known answers.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <random>

#include "diag/displacement.hpp"
#include "diag/layer_fields.hpp"
#include "helpers.hpp"

using namespace tumbler;
using namespace tumbler::test;

namespace {

// Small spheres on a cubic lattice (constant a) with a basis, filling the
// lower half of the tumbler below z = 0; `length` must hold whole periods.
HostParticles lattice_bed(const Scene& s, double a, const std::vector<std::array<double, 3>>& basis) {
  std::vector<Body> bodies;
  const double r = 0.5 * s.species[kSmall].diameter, big_r = s.cyl_radius() - 2 * r;
  const int nx = int(std::lround(s.length / a)), nyz = int(big_r / a) + 1;
  for (int i = 0; i < nx; ++i)
    for (int j = -nyz; j <= nyz; ++j)
      for (int k = -nyz; k <= 0; ++k)
        for (const auto& b : basis) {
          const double x = (i + b[0]) * a, y = (j + b[1]) * a, z = (k + b[2]) * a - r;
          if (z > -r + 1e-12 || y * y + z * z > big_r * big_r) continue;
          bodies.push_back({kSmall, {x, y, z}, {0, 0, 0}, {0, 0, 0}});
        }
  return make_particles(s, bodies);
}

// phi averaged over the cells of the y' = 0 column (all x) whose centres lie in [z1, z2]
double column_phi(const LayerFields& f, const FieldsResult& r, double z1, double z2, int& n_cells) {
  const auto& phi = r.arrays.at("phi").data;
  double sum = 0;
  n_cells = 0;
  const int iy0 = f.ny() / 2;
  for (int ix = 0; ix < f.nx(); ++ix)
    for (int iz = 0; iz < f.nz(); ++iz) {
      const double zc = f.z_lo() + (iz + 0.5) * f.hz();
      if (zc < z1 || zc > z2) continue;
      sum += phi[(std::size_t(ix) * f.ny() + iy0) * f.nz() + iz];
      ++n_cells;
    }
  return sum / n_cells;
}

}  // namespace

TEST_CASE("phi of simple cubic and FCC lattices comes out right inside the lattice", "[fields]") {
  const double d = 0.002;
  struct Case { const char* name; double a; std::vector<std::array<double, 3>> basis; double phi; };
  const double sc = M_PI / 6, fcc = M_PI / (3 * std::sqrt(2.0));
  for (const Case& c : {Case{"simple cubic", d, {{0, 0, 0}}, sc},
                        Case{"FCC", d * std::sqrt(2.0), {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}}, fcc}}) {
    // windows of whole lattice periods: x over L = 12 a, y' one cell of 4 a,
    // z' cells of a / 6 over 6 a. For a lattice that is a sum of product
    // lattices the per-axis split then gives the exact solid volume.
    const Scene s = make_scene({"tumbler.diameter=0.06", "tumbler.length=" + num(12 * c.a), "fields.start=0.0",
                                "fields.dx=" + num(6 * c.a), "fields.dy=" + num(4 * c.a), "fields.dz=" + num(c.a / 6)});
    const HostParticles bed = lattice_bed(s, c.a, c.basis);
    Simulation<double> sim(s, bed);
    LayerFields fields(s);
    fields.sample(sim.particles(), SurfaceFrame{0.0, 0.0});  // flat surface at z = 0: z' = z
    const FieldsResult r = fields.result(fields.local_sums(), fields.n_samples());
    // window top: the first bin edge (at -2R + m a / 6) below z = -4 mm
    const double dz = c.a / 6;
    const double z_top = -2 * s.cyl_radius() + dz * std::floor((2 * s.cyl_radius() - 0.004) / dz);
    int n_cells = 0;
    const double phi = column_phi(fields, r, z_top - 6 * c.a, z_top, n_cells);
    INFO(c.name << ": phi = " << phi << " over " << n_cells << " cells, expected " << c.phi);
    CHECK(n_cells == 2 * 36);
    CHECK(phi == Approx(c.phi).epsilon(1e-9));
    // the free surface (phi = 0.3 in the depth profile) is the top of the lattice
    CHECK(std::fabs(r.attrs.at("surface_z")) < 0.5 * d);
    CHECK(std::isnan(r.attrs.at("flow_bottom_z")));  // nothing moves
  }
}

TEST_CASE("the displacement integrator closes the loop of a rigid rotation", "[fields]") {
  // rotation about an axis at (y', z') = (0, -0.004), omega = 1.5 rad/s, on a
  // coarse grid (trilinear interpolation is exact for this linear field)
  VelocityGrid g;
  g.nx = 4; g.ny = 9; g.nz = 30;
  g.hx = 0.01; g.hy = 0.01; g.hz = 0.003;
  g.x0 = 0.005; g.y0 = -0.04; g.z0 = -0.05;
  g.period_x = 0.04;
  const double omega = 1.5, axis_z = -0.004;
  for (const double drift : {0.0, 0.002}) {
    g.v.assign(std::size_t(g.nx) * g.ny * g.nz * 3, 0.0);
    for (int i = 0; i < g.nx; ++i)
      for (int j = 0; j < g.ny; ++j)
        for (int k = 0; k < g.nz; ++k) {
          const double y = g.y0 + j * g.hy, z = g.z0 + k * g.hz - axis_z;
          double* v = &g.v[((std::size_t(i) * g.ny + j) * g.nz + k) * 3];
          v[0] = drift; v[1] = -omega * z; v[2] = omega * y;  // omega x r about +x
        }
    for (const double z_start : {0.01, -0.015, -0.03}) {
      const Loop l = trace_loop(g, 0.013, z_start, 10.0);
      INFO("drift " << drift << ", start z' = " << z_start);
      REQUIRE(l.closed);
      CHECK(std::fabs(l.dz) < 1e-6);
      CHECK(l.time == Approx(2 * M_PI / omega).epsilon(1e-4));
      CHECK(l.dx == Approx(drift * 2 * M_PI / omega).margin(1e-6));  // unwrapped across the period
    }
  }
}

TEST_CASE("the fields grid covers the cross-section with a cell centred on y' = 0", "[fields]") {
  const Scene s = make_scene({"tumbler.diameter=0.06", "tumbler.length=0.1", "fields.start=0.5"});
  const LayerFields f(s);
  CHECK(f.nx() == 10);
  CHECK(f.ny() % 2 == 1);
  CHECK(f.y_lo() + 0.5 * f.ny() * f.hy() == Approx(0.0).margin(1e-15));
  CHECK(-f.y_lo() >= s.cyl_radius());
  CHECK(f.hz() == Approx(0.5 * s.min_radius()));
  CHECK(f.z_lo() + f.nz() * f.hz() >= 8 * s.max_radius() - 1e-12);
  CHECK_FALSE(f.in_window(0.49));
  CHECK(f.in_window(0.5));
  CHECK(f.in_window(1.0));  // default end: the run's end
  CHECK_FALSE(LayerFields(make_scene()).enabled());
}

TEST_CASE("the cylindrical grid keeps every sphere's volume and sees a rigid rotation", "[fields]") {
  const Scene s = make_scene({"tumbler.diameter=0.06", "tumbler.length=0.03", "fields.start=0.0"});
  // spheres anywhere in the bed, including over the axis and at the wall,
  // turning rigidly at omega about +x
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  const double omega = 1.3, big_r = s.cyl_radius() - 0.003;
  std::vector<Body> bodies;
  double volume = 0;
  while (bodies.size() < 3000) {
    const double x = u(rng) * s.length, y = (2 * u(rng) - 1) * big_r, z = (2 * u(rng) - 1) * big_r;
    if (y * y + z * z > big_r * big_r) continue;
    const int sp = u(rng) < 0.1 ? kLarge : kSmall;
    bodies.push_back({sp, {x, y, z}, {0, -omega * z, omega * y}, {0, 0, 0}});
    const double r = 0.5 * s.species[sp].diameter;
    volume += 4.0 / 3.0 * M_PI * r * r * r;
  }
  bodies.push_back({kLarge, {0.01, 0.0005, -0.0003}, {0, 0.0003 * omega, 0.0005 * omega}, {0, 0, 0}});  // over the axis
  volume += 4.0 / 3.0 * M_PI * std::pow(0.5 * s.species[kLarge].diameter, 3);
  Simulation<double> sim(s, make_particles(s, bodies));
  LayerFields fields(s);
  fields.sample(sim.particles(), SurfaceFrame{0.0, 0.0});
  const FieldsResult r = fields.result(fields.local_sums(), fields.n_samples());
  const auto& phi = r.arrays.at("cyl_phi").data;
  const auto& vel = r.arrays.at("cyl_velocity").data;
  const double ht = 2 * M_PI / fields.ntheta(), hr = fields.hr();
  double total = 0, worst = 0;
  for (int ix = 0; ix < fields.nx(); ++ix)
    for (int ir = 0; ir < fields.nr(); ++ir)
      for (int it = 0; it < fields.ntheta(); ++it) {
        const std::size_t c = (std::size_t(ix) * fields.nr() + ir) * fields.ntheta() + it;
        total += phi[c] * 0.5 * ht * fields.hx() * (2 * ir + 1) * hr * hr;
        if (!(phi[c] > 0) || ir == 0) continue;
        // radial 0, tangential omega rho: the cell mean lies within the cell's radii
        worst = std::max(worst, std::fabs(vel[3 * c + 1]) / (omega * hr));
        CHECK(vel[3 * c + 2] >= omega * (ir * hr - 0.003) - 1e-12);
        CHECK(vel[3 * c + 2] <= omega * ((ir + 1) * hr + 0.003) + 1e-12);
      }
  CHECK(total == Approx(volume).epsilon(1e-12));  // the split fractions add up to 1 per sphere
  INFO("largest radial velocity / (omega dr): " << worst);
  CHECK(worst < 0.5);  // the mean of a purely tangential field, seen from the cell's axes
}
