// Time-averaged fields in the flowing-layer frame (docs/model.md section 5,
// diagnostics),
// accumulated in-situ at every series row inside the scene's [fields]
// window, and what is derived from them at the window's end.
//
// Frame, per sample (from that row's diagnostics): x along the axis; z'
// along the free-surface normal, z' = 0 at the free surface (phi = 0.3),
// negative into the bed; y' downhill along the surface, y' = 0 at the middle
// of the surface chord (halfway down the flowing layer). The grid covers the
// whole cross-section: x in [0, L) (cells of fields.dx), y' in cells of
// fields.dy centred on y' = 0, z' from -D up to 8 large radii above the
// surface in cells of fields.dz. Each sample adds, per cell and per class
// (largest species / the others), the solid volume and the volume-weighted
// velocity (x, y', z' components, lab frame). A sphere's volume is split
// between cells as the product of its exact fractions (spherical segments)
// along x, y' and z': exact along any direction a cell spans the sphere in,
// and the total is exact.
//
// A second, cylindrical grid (x, r, theta) in the lab frame covers the whole
// bed (theta = 0 at the bottom, increasing with the drum's +x rotation; cells
// of fields.dx, fields.dr and fields.dtheta) with the same sums, velocity as
// (x, radial, tangential); a sphere is split exactly along x and, locally
// flat, along r and the arc (exact to first order in radius / distance from
// the axis; spheres over the axis spread over all angles).
//
// Derived at the end (result()): phi, f_large and the mean velocity per
// class on the grid; depth profiles phi(z'), f_large(z'), v_y'(z') in the
// 1 dy thick slab around y' = 0, averaged over x; the free surface and the
// bottom of the flowing layer (where v_y' changes sign) in that profile; and
// displacement maps (displacement.hpp) from start points on y' = 0.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "../../kernels/particles.hpp"
#include "../scene/scene.hpp"
#include "fields_result.hpp"
#include "surface_frame.hpp"

namespace tumbler {

class LayerFields {
 public:
  // Bytes the running sums, their reduction and the result take (computed in
  // double: a scene with tiny cells is refused before any grid is sized).
  static double memory_bytes(const Scene& scene);
  static constexpr int kValues = 8;  // per cell: per class (0 others, 1 large) volume, volume * (vx, vy', vz')

  explicit LayerFields(const Scene& scene);
  bool enabled() const { return scene_.fields; }
  bool in_window(double t) const;
  // Add one sample of this rank's particles, in the frame of the free
  // surface the same series row measured.
  template <class Real, class Space>
  void sample(const Particles<Real, Space>& p, const SurfaceFrame& surface);
  long n_samples() const { return n_samples_; }
  // This rank's sums (host copy); the global field is their sum over ranks.
  const std::vector<double>& local_sums() const { return sums_; }
  // Continue from a checkpoint: these sums are added on this rank only.
  void restore(const std::vector<double>& sums, long n_samples);
  // Everything derived from global sums over n samples (deterministic: every
  // rank computes the same from the same sums).
  FieldsResult result(const std::vector<double>& global_sums, long n_samples) const;

  int nx() const { return nx_; }
  int ny() const { return ny_; }
  int nz() const { return nz_; }
  double hx() const { return hx_; }
  double hy() const { return hy_; }
  double hz() const { return hz_; }
  double y_lo() const { return y_lo_; }
  int nr() const { return nr_; }
  int ntheta() const { return ntheta_; }
  double hr() const { return hr_; }
  double z_lo() const { return z_lo_; }
  int large_species() const { return large_; }

 private:
  Scene scene_;
  int nx_ = 1, ny_ = 1, nz_ = 1, large_ = 0, nr_ = 1, ntheta_ = 1;
  double hr_ = 1;
  double hx_ = 1, hy_ = 1, hz_ = 1, y_lo_ = 0, z_lo_ = 0;
  long n_samples_ = 0;
  std::size_t layer_values() const { return std::size_t(nx_) * ny_ * nz_ * kValues; }
  std::vector<double> sums_;  // this rank's running sums: layer grid, then cylindrical grid; (each sample is binned on the device, added here)
};

}  // namespace tumbler
