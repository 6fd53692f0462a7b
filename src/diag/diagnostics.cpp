// In-situ diagnostics (see diagnostics.hpp). Reductions in double whatever
// the state's precision.
#include "diagnostics.hpp"

#include "../comm/reduce.hpp"

#include <cmath>
#include <complex>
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

Band dominant_band(const std::vector<double>& f, double length) {
  const int n = int(f.size());
  Band b;
  if (n < 4) return b;
  double mean = 0;
  int m = 0;
  for (double v : f) if (std::isfinite(v)) { mean += v; ++m; }
  if (m == 0) return b;
  mean /= m;
  double best = 0;
  for (int k = 1; k <= n / 2; ++k) {
    std::complex<double> c = 0;
    for (int s = 0; s < n; ++s) {
      const double v = std::isfinite(f[s]) ? f[s] - mean : 0.0;
      c += v * std::polar(1.0, -2 * M_PI * k * s / n);
    }
    const double amp = 2 * std::abs(c) / n * (k == n / 2 && n % 2 == 0 ? 0.5 : 1.0);
    if (amp > best) { best = amp; b.wavelength = length / k; b.amplitude = amp; }
  }
  return b;
}

Diagnostics::Diagnostics(const Scene& scene) : scene_(scene) {
  double d_max = 0, d_min = 1e300;
  for (std::size_t s = 0; s < scene.species.size(); ++s) {
    if (scene.species[s].diameter > d_max) { d_max = scene.species[s].diameter; large_species_ = int(s); }
    d_min = std::min(d_min, scene.species[s].diameter);
  }
  // default: slices one small diameter wide (volumes are split exactly)
  n_slices_ = scene.axial_slices > 0 ? scene.axial_slices : std::max(1, int(scene.length / d_min));
}

template <class Real, class Space>
SurfaceFrame Diagnostics::append(const Particles<Real, Space>& p, const Slabs& slabs,
                                 std::map<std::string, std::vector<double>>& row,
                                 std::map<std::string, std::string>& units) const {
  using Mem = typename Space::memory_space;
  const int n = p.n_local;
  const double length = scene_.length;
  const int n_slices = n_slices_;
  const int large = large_species_;

  // axial profile: each sphere split between the slices it spans (periodic)
  Kokkos::View<double**, Mem> vol("tumbler::diag::slice_volume", n_slices, 2);
  Kokkos::parallel_for("tumbler::diag::axial_profile", Kokkos::RangePolicy<Space>(0, n), KOKKOS_LAMBDA(int i) {
    const int col = p.species(i) == large ? 1 : 0;
    for_each_axial_slice(p.x(i, 0), p.radius(i), length, n_slices,
                         [&](int slot, double v) { Kokkos::atomic_add(&vol(slot, col), v); });
  });
  auto hv = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), vol);
  sum_over_ranks(slabs, hv.data(), 2 * n_slices);
  std::vector<double> f_large(n_slices);
  for (int s = 0; s < n_slices; ++s) {
    const double tot = hv(s, 0) + hv(s, 1);
    f_large[s] = tot > 0 ? hv(s, 1) / tot : std::nan("");
  }
  row["f_large"] = f_large;
  units["f_large"] = "1";
  row["i_seg"] = {segregation_index(f_large)};
  units["i_seg"] = "1";
  const Band band = dominant_band(f_large, length);
  row["band_wavelength"] = {band.wavelength};
  units["band_wavelength"] = "m";
  row["band_amplitude"] = {band.amplitude};
  units["band_amplitude"] = "1";

  // bed centroid in the y-z plane -> free-surface normal and repose angle
  double sm = 0, smy = 0, smz = 0;
  Kokkos::parallel_reduce(
      "tumbler::diag::centroid", Kokkos::RangePolicy<Space>(0, n),
      KOKKOS_LAMBDA(int i, double& a, double& b, double& c) {
        const double m = p.mass(i);
        a += m; b += m * p.x(i, 1); c += m * p.x(i, 2);
      },
      sm, smy, smz);
  double centroid[3] = {sm, smy, smz};
  sum_over_ranks(slabs, centroid, 3);
  sm = centroid[0]; smy = centroid[1]; smz = centroid[2];
  const double cy = sm > 0 ? smy / sm : 0, cz = sm > 0 ? smz / sm : -1;
  const double norm = std::sqrt(cy * cy + cz * cz);
  const double uy = norm > 0 ? -cy / norm : 0, uz = norm > 0 ? -cz / norm : 1;  // up, out of the bed
  const double repose_deg = std::atan2(cy, -cz) * 180.0 / M_PI;
  row["repose_angle_deg"] = {repose_deg};
  units["repose_angle_deg"] = "degree";

  // free surface: solid volume in slabs parallel to it, 1 small diameter thick
  const double big_r = scene_.cyl_radius();
  const double dz = 2 * scene_.min_radius();
  const int n_slabs = std::max(2, int(2 * big_r / dz));
  Kokkos::View<double*, Mem> slab("tumbler::diag::surface_slabs", n_slabs);
  Kokkos::parallel_for("tumbler::diag::surface_slabs", Kokkos::RangePolicy<Space>(0, n), KOKKOS_LAMBDA(int i) {
    const double h = uy * p.x(i, 1) + uz * p.x(i, 2);
    const double r = p.radius(i);
    const int first = int(tfloor((h - r + big_r) / dz));
    const int last = int(tfloor((h + r + big_r) / dz));
    for (int s = first; s <= last; ++s) {
      if (s < 0 || s >= n_slabs) continue;
      Kokkos::atomic_add(&slab(s), sphere_slab_volume(h, r, s * dz - big_r, (s + 1) * dz - big_r));
    }
  });
  auto hs = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), slab);
  sum_over_ranks(slabs, hs.data(), n_slabs);
  double surface = -big_r;
  for (int s = n_slabs - 1; s >= 0; --s) {
    const double mid = (s + 0.5) * dz - big_r;
    const double chord = 2 * std::sqrt(std::max(0.0, big_r * big_r - mid * mid));
    if (chord > 0 && hs(s) / (chord * dz * length) >= 0.3) { surface = (s + 1) * dz - big_r; break; }
  }
  row["surface_height"] = {surface};
  units["surface_height"] = "m";

  const double band_depth = 4 * scene_.min_radius();  // the top two small diameters
  const double deep = surface - 0.5 * big_r;
  const double half_chord = 0.5 * std::sqrt(std::max(0.0, big_r * big_r - surface * surface));
  double n_surf = 0, v_surf = 0, n_deep = 0, v_deep = 0;
  Kokkos::parallel_reduce(
      "tumbler::diag::layer_speeds", Kokkos::RangePolicy<Space>(0, n),
      KOKKOS_LAMBDA(int i, double& a, double& b, double& c, double& d) {
        const double h = uy * p.x(i, 1) + uz * p.x(i, 2);
        const double along = uz * p.x(i, 1) - uy * p.x(i, 2);  // position along the chord
        const double vx = p.v(i, 0), vy = p.v(i, 1), vz = p.v(i, 2);
        const double speed = tsqrt(vx * vx + vy * vy + vz * vz);
        if (h <= surface && h > surface - band_depth && (along < 0 ? -along : along) < half_chord) { a += 1; b += speed; }
        else if (h < deep) { c += 1; d += speed; }
      },
      n_surf, v_surf, n_deep, v_deep);
  double speeds[4] = {n_surf, v_surf, n_deep, v_deep};
  sum_over_ranks(slabs, speeds, 4);
  n_surf = speeds[0]; v_surf = speeds[1]; n_deep = speeds[2]; v_deep = speeds[3];
  // radial segregation: volume-weighted mean distance from the axis per
  // species class, and the large fraction within 2 large diameters of the surface
  const double top_band = 4 * scene_.max_radius();
  double radial[6] = {0, 0, 0, 0, 0, 0};  // vol_large, vol*r_large, vol_small, vol*r_small, surf_large, surf_all
  Kokkos::parallel_reduce(
      "tumbler::diag::radial", Kokkos::RangePolicy<Space>(0, n),
      KOKKOS_LAMBDA(int i, double& vl, double& rl, double& vs, double& rs, double& sl, double& sa) {
        const double r = p.radius(i), vol = sphere_volume(r);
        const double y = p.x(i, 1), z = p.x(i, 2);
        const double rho = tsqrt(y * y + z * z);
        const bool is_large = p.species(i) == large;
        if (is_large) { vl += vol; rl += vol * rho; } else { vs += vol; rs += vol * rho; }
        const double h = uy * y + uz * z;
        if (h <= surface && h > surface - top_band) { sa += vol; if (is_large) sl += vol; }
      },
      radial[0], radial[1], radial[2], radial[3], radial[4], radial[5]);
  sum_over_ranks(slabs, radial, 6);
  row["radial_large"] = {radial[0] > 0 ? radial[1] / radial[0] : 0.0};
  row["radial_small"] = {radial[2] > 0 ? radial[3] / radial[2] : 0.0};
  row["surface_f_large"] = {radial[5] > 0 ? radial[4] / radial[5] : 0.0};
  units["radial_large"] = "m";
  units["radial_small"] = "m";
  units["surface_f_large"] = "1";

  // waviness of the mixed layer: in each axial slice, the depth below the
  // free surface where f_large first drops below 0.5 (the large-rich top
  // giving way to the small-rich layer under it), in the middle half of the
  // chord; its dominant Fourier mode along x is the waviness
  const double wave_dz = 0.5 * dz;  // half a small diameter
  const int n_depth = std::max(2, int(0.5 * big_r / wave_dz));
  Kokkos::View<double**, Mem> layer("tumbler::diag::mixed_layer", std::size_t(n_slices) * n_depth, 2);
  const double down_y = uz, down_z = -uy;  // along the chord (either sense: only |y'| is used)
  Kokkos::parallel_for("tumbler::diag::mixed_layer", Kokkos::RangePolicy<Space>(0, n), KOKKOS_LAMBDA(int i) {
    const double y = p.x(i, 1), z = p.x(i, 2);
    const double along = down_y * y + down_z * z;
    if ((along < 0 ? -along : along) >= half_chord) return;
    const double depth = surface - (uy * y + uz * z);  // > 0 below the surface
    const double r = p.radius(i), vol = sphere_volume(r);
    const int col = p.species(i) == large ? 1 : 0;
    int d_first = int(tfloor((depth - r) / wave_dz)), d_last = int(tfloor((depth + r) / wave_dz));
    d_first = d_first < 0 ? 0 : d_first;
    d_last = d_last >= n_depth ? n_depth - 1 : d_last;
    for_each_axial_slice(p.x(i, 0), r, length, n_slices, [&](int slot, double in_slice) {
      for (int k = d_first; k <= d_last; ++k) {
        const double w = in_slice / vol * sphere_slab_volume(depth, r, k * wave_dz, (k + 1) * wave_dz);
        if (w > 0) Kokkos::atomic_add(&layer(std::size_t(slot) * n_depth + k, col), w);
      }
    });
  });
  auto hl = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), layer);
  sum_over_ranks(slabs, hl.data(), int(2 * n_slices * n_depth));
  std::vector<double> mixed_depth(n_slices, std::nan(""));
  for (int sl = 0; sl < n_slices; ++sl) {
    double prev = std::nan("");
    for (int k = 0; k < n_depth; ++k) {
      const std::size_t b = std::size_t(sl) * n_depth + k;
      const double tot = hl(b, 0) + hl(b, 1);
      if (!(tot > 0)) continue;
      const double f = hl(b, 1) / tot;
      if (std::isfinite(prev) && prev >= 0.5 && f < 0.5) {  // interpolate between the two cell centres
        mixed_depth[sl] = (k - 0.5 + (prev - 0.5) / (prev - f)) * wave_dz;
        break;
      }
      prev = f;
    }
  }
  double depth_sum = 0;
  int depth_n = 0;
  for (double d : mixed_depth) if (std::isfinite(d)) { depth_sum += d; ++depth_n; }
  const Band wave = dominant_band(mixed_depth, length);
  row["mixed_layer_depth"] = mixed_depth;
  row["mixed_layer_mean_depth"] = {depth_n ? depth_sum / depth_n : std::nan("")};
  row["mixed_layer_amplitude"] = {depth_n >= n_slices / 2 ? wave.amplitude : std::nan("")};
  row["mixed_layer_wavelength"] = {depth_n >= n_slices / 2 ? wave.wavelength : std::nan("")};
  units["mixed_layer_depth"] = "m";
  units["mixed_layer_mean_depth"] = "m";
  units["mixed_layer_amplitude"] = "m";
  units["mixed_layer_wavelength"] = "m";

  row["surface_speed"] = {n_surf > 0 ? v_surf / n_surf : 0.0};
  row["bed_speed"] = {n_deep > 0 ? v_deep / n_deep : 0.0};
  units["surface_speed"] = "m/s";
  units["bed_speed"] = "m/s";
  return SurfaceFrame{repose_deg, surface};
}

std::string Diagnostics::headline(const std::map<std::string, std::vector<double>>& row) const {
  char buf[128];
  // the bed has a dynamic angle once the drum has turned it up to it (a
  // quarter turn); before that the centroid's angle means nothing
  char angle[32] = "-";
  if (std::fabs(row.at("wall_angle")[0]) >= 0.5 * M_PI)
    std::snprintf(angle, sizeof angle, "%.1f deg", row.at("repose_angle_deg")[0]);
  std::snprintf(buf, sizeof buf, "I_seg %.3f  angle %s  v_surf/v_bed %.1f", row.at("i_seg")[0], angle,
                row.at("surface_speed")[0] / std::max(1e-12, row.at("bed_speed")[0]));
  return buf;
}

using DefaultSpace = Kokkos::DefaultExecutionSpace;
template SurfaceFrame Diagnostics::append(const Particles<double, DefaultSpace>&, const Slabs&,
                                          std::map<std::string, std::vector<double>>&,
                                          std::map<std::string, std::string>&) const;
template SurfaceFrame Diagnostics::append(const Particles<float, DefaultSpace>&, const Slabs&,
                                          std::map<std::string, std::vector<double>>&,
                                          std::map<std::string, std::string>&) const;

}  // namespace tumbler
