#include "diagnostics.hpp"

#include <cmath>
#include <cstdio>

namespace tumbler {

double segregation_index(const std::vector<double>& f_large) {
  double sum = 0;
  int n = 0;
  for (double f : f_large) {
    if (!std::isfinite(f)) continue;
    sum += std::fabs(0.5 - f) + std::fabs(0.5 - (1 - f));
    ++n;
  }
  return n ? sum / n : 0.0;
}

Diagnostics::Diagnostics(const Scene& scene) : scene_(scene) {
  double d_max = 0;
  for (std::size_t s = 0; s < scene.species.size(); ++s)
    if (scene.species[s].diameter > d_max) { d_max = scene.species[s].diameter; large_species_ = int(s); }
  n_slices_ = scene.axial_slices > 0 ? scene.axial_slices : std::max(1, int(scene.length / d_max));
}

template <class Sim>
void Diagnostics::append(const Sim& sim, std::map<std::string, std::vector<double>>& row,
                         std::map<std::string, std::string>& units) const {
  using Space = typename Sim::Space;
  const auto& p = sim.particles();
  const int n = p.n_local;
  const double length = scene_.length;
  const int n_slices = n_slices_;
  const int large = large_species_;

  // axial profile
  Kokkos::View<double**, typename Space::memory_space> vol("tumbler::diag::slice_volume", n_slices, 2);
  Kokkos::parallel_for("tumbler::diag::axial_profile", Kokkos::RangePolicy<Space>(0, n), KOKKOS_LAMBDA(int i) {
    double x = p.x(i, 0);
    x -= length * Kokkos::Experimental::floor(x / length);
    int s = int(x / length * n_slices);
    s = s < 0 ? 0 : (s >= n_slices ? n_slices - 1 : s);
    const double r = p.radius(i);
    Kokkos::atomic_add(&vol(s, p.species(i) == large ? 1 : 0), 4.18879020478639 * r * r * r);
  });
  auto hv = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), vol);
  std::vector<double> f_large(n_slices);
  for (int s = 0; s < n_slices; ++s) {
    const double tot = hv(s, 0) + hv(s, 1);
    f_large[s] = tot > 0 ? hv(s, 1) / tot : std::nan("");
  }
  row["f_large"] = f_large;
  units["f_large"] = "1 (per axial slice of width L / n_slices)";
  row["i_seg"] = {segregation_index(f_large)};
  units["i_seg"] = "1";

  // bed centroid in the y-z plane -> free-surface normal and repose angle
  double sm = 0, smy = 0, smz = 0;
  Kokkos::parallel_reduce(
      "tumbler::diag::centroid", Kokkos::RangePolicy<Space>(0, n),
      KOKKOS_LAMBDA(int i, double& a, double& b, double& c) {
        const double m = p.mass(i);
        a += m; b += m * p.x(i, 1); c += m * p.x(i, 2);
      },
      sm, smy, smz);
  const double cy = sm > 0 ? smy / sm : 0, cz = sm > 0 ? smz / sm : -1;
  const double norm = std::sqrt(cy * cy + cz * cz);
  const double uy = norm > 0 ? -cy / norm : 0, uz = norm > 0 ? -cz / norm : 1;  // up, out of the bed
  row["repose_angle_deg"] = {std::atan2(cy, -cz) * 180.0 / M_PI};
  units["repose_angle_deg"] = "degree";

  double top = -1e300;
  Kokkos::parallel_reduce(
      "tumbler::diag::surface_height", Kokkos::RangePolicy<Space>(0, n),
      KOKKOS_LAMBDA(int i, double& acc) {
        const double h = uy * p.x(i, 1) + uz * p.x(i, 2) + p.radius(i);
        if (h > acc) acc = h;
      },
      Kokkos::Max<double>(top));
  const double band = 5 * 2 * scene_.min_radius() / 0.95 * 1.0;
  const double deep = top - 0.5 * scene_.cyl_radius();
  double n_surf = 0, v_surf = 0, n_deep = 0, v_deep = 0;
  Kokkos::parallel_reduce(
      "tumbler::diag::layer_speeds", Kokkos::RangePolicy<Space>(0, n),
      KOKKOS_LAMBDA(int i, double& a, double& b, double& c, double& d) {
        const double h = uy * p.x(i, 1) + uz * p.x(i, 2);
        const double speed = Kokkos::Experimental::sqrt(double(p.v(i, 0)) * p.v(i, 0) + double(p.v(i, 1)) * p.v(i, 1) +
                                                        double(p.v(i, 2)) * p.v(i, 2));
        if (h > top - band) { a += 1; b += speed; }
        else if (h < deep) { c += 1; d += speed; }
      },
      n_surf, v_surf, n_deep, v_deep);
  row["surface_speed"] = {n_surf > 0 ? v_surf / n_surf : 0.0};
  row["bed_speed"] = {n_deep > 0 ? v_deep / n_deep : 0.0};
  units["surface_speed"] = "m/s";
  units["bed_speed"] = "m/s";
}

std::string Diagnostics::headline(const std::map<std::string, std::vector<double>>& row) const {
  char buf[128];
  std::snprintf(buf, sizeof buf, "I_seg %.3f  angle %.1f deg  v_surf/v_bed %.1f", row.at("i_seg")[0],
                row.at("repose_angle_deg")[0],
                row.at("surface_speed")[0] / std::max(1e-12, row.at("bed_speed")[0]));
  return buf;
}

template void Diagnostics::append(const Simulation<double>&, std::map<std::string, std::vector<double>>&,
                                  std::map<std::string, std::string>&) const;
template void Diagnostics::append(const Simulation<float>&, std::map<std::string, std::vector<double>>&,
                                  std::map<std::string, std::string>&) const;

}  // namespace tumbler
