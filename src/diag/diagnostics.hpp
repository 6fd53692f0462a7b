// In-situ diagnostics appended to every series row (device reductions over
// owned particles; docs/model.md section 5, diagnostics):
//   f_large(x)        axial profile: volume fraction of the largest species in
//                     each axial slice, every sphere's volume split exactly
//                     between the slices it spans (spherical segments)
//   i_seg             (1/L) int |<f_l> - f_l(x)| + |<f_s> - f_s(x)| dx with
//                     <f> = 0.5 (slices with no solid are skipped)
//   band_wavelength, band_amplitude
//                     dominant axial wavelength (m) and amplitude of f_large(x)
//                     from its discrete Fourier transform (mean removed)
//   repose_angle_deg  dynamic angle of repose: the bed's centroid in the y-z
//                     plane lies on the free-surface normal through the axis
//   surface_height    distance of the free surface from the axis along that
//                     normal: the highest slab (parallel to the surface,
//                     1 small diameter thick) whose solid fraction reaches 0.3
//   surface_speed     mean speed of particles within 2 small diameters below
//                     the free surface, in the middle half of the chord
//   bed_speed         mean speed of particles deeper than R/2 below it
//   radial_large, radial_small
//                     volume-weighted mean distance from the axis of the
//                     largest species and of the others (radial segregation)
//   surface_f_large   large-species volume fraction within 2 large diameters
//                     below the free surface
//   mixed_layer_depth per axial slice, the depth below the free surface where
//                     f_large first falls below 0.5 going down (middle half
//                     of the chord; NaN where it does not)
//   mixed_layer_mean_depth, mixed_layer_amplitude, mixed_layer_wavelength
//                     its mean and dominant Fourier mode along x: the
//                     waviness of the mixed layer (docs/model.md section 5)
#pragma once
#include <map>
#include <string>
#include <vector>

#include "../../kernels/math.hpp"
#include "../../kernels/particles.hpp"
#include "../comm/slabs.hpp"
#include "../scene/scene.hpp"
#include "surface_frame.hpp"

namespace tumbler {

class Diagnostics {
 public:
  explicit Diagnostics(const Scene& scene);
  // Returns the free surface it measured (repose_angle_deg, surface_height).
  // From this rank's particles; the sums run over the slabs' ranks.
  template <class Real, class Space>
  SurfaceFrame append(const Particles<Real, Space>& p, const Slabs& slabs,
                      std::map<std::string, std::vector<double>>& row,
                      std::map<std::string, std::string>& units) const;
  std::string headline(const std::map<std::string, std::vector<double>>& row) const;
  int n_slices() const { return n_slices_; }
  int large_species() const { return large_species_; }

 private:
  Scene scene_;
  int large_species_ = 0;
  int n_slices_ = 1;
};

// I_seg from a profile of large-species fractions (slices with no solid: NaN, skipped).
double segregation_index(const std::vector<double>& f_large);

struct Band {
  double wavelength = 0;  // m (0 if the profile is flat or too short)
  double amplitude = 0;   // amplitude of the dominant Fourier mode of f_large
};
// Dominant mode of a periodic profile over length L (NaN slices taken as the mean).
Band dominant_band(const std::vector<double>& f_large, double length);

// Volume of a sphere of radius r (4 pi / 3 r^3).
KOKKOS_INLINE_FUNCTION double sphere_volume(double r) { return 4.18879020478639 * r * r * r; }

// Volume of the part of a sphere (centre c, radius r) between planes a < b.
KOKKOS_INLINE_FUNCTION double sphere_slab_volume(double c, double r, double a, double b) {
  const double lo = (a - c) < -r ? -r : ((a - c) > r ? r : (a - c));
  const double hi = (b - c) < -r ? -r : ((b - c) > r ? r : (b - c));
  const double pi = 3.14159265358979323846;
  return pi * ((r * r * hi - hi * hi * hi / 3) - (r * r * lo - lo * lo * lo / 3));
}

// Split a sphere (raw axial position x, radius r) between the n periodic
// slices of [0, length): fn(slice, volume of the sphere in it) for each slice
// it reaches.
template <class Fn>
KOKKOS_INLINE_FUNCTION void for_each_axial_slice(double x, double r, double length, int n, Fn&& fn) {
  const double c = x - length * tfloor(x / length), width = length / n;
  const int first = int(tfloor((c - r) / width)), last = int(tfloor((c + r) / width));
  for (int a = first; a <= last; ++a) fn(((a % n) + n) % n, sphere_slab_volume(c, r, a * width, (a + 1) * width));
}

}  // namespace tumbler
