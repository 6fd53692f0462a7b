// Flowing-layer fields (see layer_fields.hpp).
#include "layer_fields.hpp"

#include <cmath>

#include "diagnostics.hpp"
#include "displacement.hpp"

namespace tumbler {

LayerFields::LayerFields(const Scene& scene) : scene_(scene) {
  for (std::size_t s = 0; s < scene.species.size(); ++s)
    if (scene.species[s].diameter > scene.species[large_].diameter) large_ = int(s);
  const double big_r = scene.cyl_radius();
  nx_ = std::max(1, int(std::lround(scene.length / scene.fields_dx)));
  hx_ = scene.length / nx_;
  hy_ = scene.fields_dy;
  ny_ = 2 * int(std::ceil((big_r - 0.5 * hy_) / hy_)) + 1;  // odd: one cell centred on y' = 0
  y_lo_ = -0.5 * ny_ * hy_;
  hz_ = scene.fields_dz;
  z_lo_ = -2 * big_r;
  nz_ = int(std::ceil((2 * big_r + 8 * scene.max_radius()) / hz_));
  nr_ = std::max(1, int(std::ceil(big_r / scene.fields_dr)));
  hr_ = big_r / nr_;
  ntheta_ = std::max(4, int(std::lround(2 * M_PI / scene.fields_dtheta)));
  if (scene.fields) sums_.assign(layer_values() + std::size_t(nx_) * nr_ * ntheta_ * kValues, 0.0);
}

double LayerFields::memory_bytes(const Scene& scene) {
  if (!scene.fields) return 0;
  const double big_r = scene.cyl_radius();
  const double nx = std::max(1.0, scene.length / scene.fields_dx);
  const double layer = nx * (2 * big_r / scene.fields_dy + 1) * ((2 * big_r + 8 * scene.max_radius()) / scene.fields_dz);
  const double cyl = nx * std::max(1.0, big_r / scene.fields_dr) * std::max(4.0, 2 * M_PI / scene.fields_dtheta);
  return 3.0 * (layer + cyl) * kValues * sizeof(double);  // the sums, their global copy, the derived arrays
}

bool LayerFields::in_window(double t) const {
  const double eps = 1e-9 * std::max(1.0, std::fabs(t));
  return scene_.fields && t >= scene_.fields_start - eps && t <= scene_.fields_end + eps;
}

template <class Real, class Space>
void LayerFields::sample(const Particles<Real, Space>& p, const SurfaceFrame& surface) {
  using Mem = typename Space::memory_space;
  const int n = p.n_local;
  const double theta = surface.repose_angle_deg * M_PI / 180.0;
  const double uy = -std::sin(theta), uz = std::cos(theta);  // surface normal, out of the bed
  // downhill: against the direction the wall carries the bed up
  const double sense = scene_.rpm < 0 ? -1.0 : 1.0;
  const double dy = -sense * uz, dz = sense * uy;
  const double h_s = surface.height, length = scene_.length;
  const int nx = nx_, ny = ny_, nz = nz_, large = large_;
  const double hy = hy_, hz = hz_, y_lo = y_lo_, z_lo = z_lo_;
  Kokkos::View<double*, Mem> acc("tumbler::fields::sample", sums_.size());
  Kokkos::parallel_for("tumbler::fields::sample", Kokkos::RangePolicy<Space>(0, n), KOKKOS_LAMBDA(int i) {
    const double r = p.radius(i), vol = sphere_volume(r);
    const double y = p.x(i, 1), z = p.x(i, 2);
    const double yp = dy * y + dz * z, zp = uy * y + uz * z - h_s;
    const double v[3] = {double(p.v(i, 0)), dy * p.v(i, 1) + dz * p.v(i, 2), uy * p.v(i, 1) + uz * p.v(i, 2)};
    const int cls = p.species(i) == large ? 1 : 0;
    int y_first = int(tfloor((yp - r - y_lo) / hy)), y_last = int(tfloor((yp + r - y_lo) / hy));
    int z_first = int(tfloor((zp - r - z_lo) / hz)), z_last = int(tfloor((zp + r - z_lo) / hz));
    y_first = y_first < 0 ? 0 : y_first; y_last = y_last >= ny ? ny - 1 : y_last;
    z_first = z_first < 0 ? 0 : z_first; z_last = z_last >= nz ? nz - 1 : z_last;
    for_each_axial_slice(p.x(i, 0), r, length, nx, [&](int ix, double in_slice) {
      const double wx = in_slice / vol;
      for (int iy = y_first; iy <= y_last; ++iy) {
        const double wy = sphere_slab_volume(yp, r, y_lo + iy * hy, y_lo + (iy + 1) * hy) / vol;
        for (int iz = z_first; iz <= z_last; ++iz) {
          const double w = vol * wx * wy * (sphere_slab_volume(zp, r, z_lo + iz * hz, z_lo + (iz + 1) * hz) / vol);
          if (!(w > 0)) continue;
          const std::size_t base = ((std::size_t(ix) * ny + iy) * nz + iz) * kValues + cls * 4;
          Kokkos::atomic_add(&acc(base), w);
          for (int c = 0; c < 3; ++c) Kokkos::atomic_add(&acc(base + 1 + c), w * v[c]);
        }
      }
    });
  });
  // the cylindrical lab-frame grid, after the layer grid in the same buffer
  const std::size_t cyl0 = layer_values();
  const int nr = nr_, nt = ntheta_;
  const double hr = hr_, ht = 2 * M_PI / ntheta_;
  Kokkos::parallel_for("tumbler::fields::sample_cylindrical", Kokkos::RangePolicy<Space>(0, n), KOKKOS_LAMBDA(int i) {
    const double r = p.radius(i), vol = sphere_volume(r);
    const double y = p.x(i, 1), z = p.x(i, 2);
    const double rho = tsqrt(y * y + z * z);
    const double th = tatan2(y, -z);  // 0 at the bottom, growing with +x rotation
    const double er[2] = {rho > 0 ? y / rho : 0.0, rho > 0 ? z / rho : -1.0};
    const double et[2] = {-er[1], er[0]};
    const double v[3] = {double(p.v(i, 0)), er[0] * p.v(i, 1) + er[1] * p.v(i, 2), et[0] * p.v(i, 1) + et[1] * p.v(i, 2)};
    const int cls = p.species(i) == large ? 1 : 0;
    int r_first = int(tfloor((rho - r) / hr)), r_last = int(tfloor((rho + r) / hr));
    r_first = r_first < 0 ? 0 : r_first; r_last = r_last >= nr ? nr - 1 : r_last;
    const bool over_axis = rho <= r;  // spread over every angle
    const int t_first = over_axis ? 0 : int(tfloor((th - r / rho + M_PI) / ht));
    const int t_last = over_axis ? nt - 1 : int(tfloor((th + r / rho + M_PI) / ht));
    for_each_axial_slice(p.x(i, 0), r, length, nx, [&](int ix, double in_slice) {
      const double wx = in_slice / vol;
      for (int ir = r_first; ir <= r_last; ++ir) {  // the innermost and outermost cells take the overhang
        const double lo = ir == 0 ? -1e30 : ir * hr, hi = ir == nr - 1 ? 1e30 : (ir + 1) * hr;
        const double wr = sphere_slab_volume(rho, r, lo, hi) / vol;
        for (int b = t_first; b <= t_last; ++b) {
          const double wt = over_axis ? 1.0 / nt
                                      : sphere_slab_volume(0.0, r, rho * (b * ht - M_PI - th), rho * ((b + 1) * ht - M_PI - th)) / vol;
          const double w = vol * wx * wr * wt;
          if (!(w > 0)) continue;
          const int it = ((b % nt) + nt) % nt;
          const std::size_t base = cyl0 + ((std::size_t(ix) * nr + ir) * nt + it) * kValues + cls * 4;
          Kokkos::atomic_add(&acc(base), w);
          for (int c = 0; c < 3; ++c) Kokkos::atomic_add(&acc(base + 1 + c), w * v[c]);
        }
      }
    });
  });
  auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), acc);
  for (std::size_t k = 0; k < sums_.size(); ++k) sums_[k] += h(k);
  ++n_samples_;
}

void LayerFields::restore(const std::vector<double>& sums, long n_samples) {
  if (!sums.empty() && sums.size() != sums_.size())
    throw SceneError(scene_.source + ": [fields]: the checkpoint's field sums (" + std::to_string(sums.size()) +
                     " values) do not fit this scene's fields grid (" + std::to_string(sums_.size()) +
                     "); restart with the [fields] settings (and tumbler version) that wrote the checkpoint");
  for (std::size_t k = 0; k < sums.size(); ++k) sums_[k] += sums[k];
  n_samples_ = n_samples;
}

FieldsResult LayerFields::result(const std::vector<double>& s, long n_samples) const {
  FieldsResult out;
  const int nx = nx_, ny = ny_, nz = nz_;
  const std::size_t cells = std::size_t(nx) * ny * nz;
  const double nan = std::nan(""), cell_volume = hx_ * hy_ * hz_;
  const double samples = double(std::max(1L, n_samples));
  auto idx = [&](int ix, int iy, int iz) { return (std::size_t(ix) * ny + iy) * nz + iz; };
  auto val = [&](std::size_t cell, int cls, int q) { return s[cell * kValues + cls * 4 + q]; };
  // Per-cell means of one grid: phi, f_large, velocity of all / large / small.
  struct CellMeans {
    std::vector<double> phi, f_large, v_all, v_large, v_small;
    explicit CellMeans(std::size_t n)
        : phi(n), f_large(n, std::nan("")), v_all(3 * n, std::nan("")), v_large(3 * n, std::nan("")),
          v_small(3 * n, std::nan("")) {}
  };
  // cell c of this grid is sums cell `g`; its volume `volume`
  auto derive = [&](CellMeans& m, std::size_t c, std::size_t g, double volume) {
    const double vs = val(g, 0, 0), vl = val(g, 1, 0), vt = vs + vl;
    m.phi[c] = vt / (samples * volume);
    if (vt > 0) m.f_large[c] = vl / vt;
    for (int q = 0; q < 3; ++q) {
      if (vt > 0) m.v_all[3 * c + q] = (val(g, 0, 1 + q) + val(g, 1, 1 + q)) / vt;
      if (vl > 0) m.v_large[3 * c + q] = val(g, 1, 1 + q) / vl;
      if (vs > 0) m.v_small[3 * c + q] = val(g, 0, 1 + q) / vs;
    }
  };
  CellMeans layer(cells);
  for (std::size_t c = 0; c < cells; ++c) derive(layer, c, c, cell_volume);
  const std::vector<double>&phi = layer.phi, &f_large = layer.f_large, &v_all = layer.v_all,
                    &v_large = layer.v_large, &v_small = layer.v_small;
  const std::vector<unsigned long long> grid = {(unsigned long long)nx, (unsigned long long)ny,
                                                (unsigned long long)nz};
  const std::vector<unsigned long long> grid3 = {grid[0], grid[1], grid[2], 3};
  std::vector<double> xc(nx), yc(ny), zc(nz);
  for (int i = 0; i < nx; ++i) xc[i] = (i + 0.5) * hx_;
  for (int i = 0; i < ny; ++i) yc[i] = y_lo_ + (i + 0.5) * hy_;
  for (int i = 0; i < nz; ++i) zc[i] = z_lo_ + (i + 0.5) * hz_;
  out.arrays["x"] = {xc, {(unsigned long long)nx}, "m"};
  out.arrays["y_down"] = {yc, {(unsigned long long)ny}, "m"};
  out.arrays["z_normal"] = {zc, {(unsigned long long)nz}, "m"};
  out.arrays["phi"] = {phi, grid, "1"};
  out.arrays["f_large"] = {f_large, grid, "1"};
  out.arrays["velocity"] = {v_all, grid3, "m/s (x, y', z')"};
  out.arrays["velocity_large"] = {v_large, grid3, "m/s (x, y', z')"};
  out.arrays["velocity_small"] = {v_small, grid3, "m/s (x, y', z')"};

  // depth profiles in the slab around y' = 0, averaged over x
  const int iy0 = ny / 2;
  std::vector<double> phi_z(nz), fl_z(nz, nan), vdown_z(nz, nan), fl_x_z(std::size_t(nx) * nz, nan),
      phi_x_z(std::size_t(nx) * nz);
  for (int iz = 0; iz < nz; ++iz) {
    double vs = 0, vl = 0, mom = 0;
    for (int ix = 0; ix < nx; ++ix) {
      const std::size_t c = idx(ix, iy0, iz);
      vs += val(c, 0, 0); vl += val(c, 1, 0);
      mom += val(c, 0, 2) + val(c, 1, 2);
      phi_x_z[std::size_t(ix) * nz + iz] = phi[c];
      fl_x_z[std::size_t(ix) * nz + iz] = f_large[c];
    }
    phi_z[iz] = (vs + vl) / (samples * cell_volume * nx);
    if (vs + vl > 0) { fl_z[iz] = vl / (vs + vl); vdown_z[iz] = mom / (vs + vl); }
  }
  out.arrays["profile_phi"] = {phi_z, {(unsigned long long)nz}, "1"};
  out.arrays["profile_f_large"] = {fl_z, {(unsigned long long)nz}, "1"};
  out.arrays["profile_v_down"] = {vdown_z, {(unsigned long long)nz}, "m/s"};
  out.arrays["map_phi"] = {phi_x_z, {(unsigned long long)nx, (unsigned long long)nz}, "1"};
  out.arrays["map_f_large"] = {fl_x_z, {(unsigned long long)nx, (unsigned long long)nz}, "1"};
  // free surface: the highest phi = 0.3 crossing; flowing-layer bottom: below
  // it, the first downward change of sign of v_y'
  double surface = nan, bottom = nan;
  int i_surface = -1;
  for (int iz = nz - 1; iz > 0; --iz)
    if (phi_z[iz - 1] >= 0.3 && phi_z[iz] < 0.3) {
      surface = zc[iz - 1] + (0.3 - phi_z[iz - 1]) / (phi_z[iz] - phi_z[iz - 1]) * hz_;
      i_surface = iz - 1;
      break;
    }
  for (int iz = i_surface; iz > 0; --iz) {
    const double a = vdown_z[iz], b = vdown_z[iz - 1];
    if (std::isfinite(a) && std::isfinite(b) && a > 0 && b <= 0) { bottom = zc[iz] - a / (a - b) * hz_; break; }
  }
  out.attrs["surface_z"] = surface;
  out.attrs["flow_bottom_z"] = bottom;

  // displacement maps from start points on y' = 0 inside the bed
  auto grid_of = [&](const std::vector<double>& primary) {
    VelocityGrid g;
    g.nx = nx; g.ny = ny; g.nz = nz;
    g.x0 = 0.5 * hx_; g.y0 = y_lo_ + 0.5 * hy_; g.z0 = z_lo_ + 0.5 * hz_;
    g.hx = hx_; g.hy = hy_; g.hz = hz_;
    g.period_x = scene_.length;
    g.v.resize(3 * cells);
    for (std::size_t k = 0; k < 3 * cells; ++k) {  // a species' own field where it is, the mixture's elsewhere
      const double a = primary[k], b = v_all[k];
      g.v[k] = std::isfinite(a) ? a : (std::isfinite(b) ? b : 0.0);
    }
    return g;
  };
  const double omega = std::fabs(scene_.omega());
  const double max_time = omega > 0 ? 3 * 2 * M_PI / omega : 0;
  const int stride = std::max(1, nz / 40);
  std::vector<double> starts, d_all, d_large, d_small, w_large, w_small;
  if (max_time > 0 && n_samples > 0) {
    const VelocityGrid ga = grid_of(v_all), gl = grid_of(v_large), gs = grid_of(v_small);
    for (int ix = 0; ix < nx; ++ix)
      for (int iz = 0; iz < nz; iz += stride) {
        const std::size_t c = idx(ix, iy0, iz);
        if (!(phi[c] >= 0.3)) continue;
        starts.insert(starts.end(), {xc[ix], zc[iz]});
        for (auto [g, d] : {std::pair{&ga, &d_all}, std::pair{&gl, &d_large}, std::pair{&gs, &d_small}}) {
          const Loop l = trace_loop(*g, xc[ix], zc[iz], max_time);
          d->insert(d->end(), {l.closed ? l.dx : nan, l.closed ? l.dz : nan, l.closed ? l.time : nan});
        }
        const double fl = std::isfinite(f_large[c]) ? f_large[c] : 0.0;
        w_large.push_back(fl * phi[c]);
        w_small.push_back((1 - fl) * phi[c]);
      }
  }
  const unsigned long long n_starts = starts.size() / 2;
  out.arrays["displacement_start"] = {starts, {n_starts, 2}, "m (x, z')"};
  out.arrays["displacement"] = {d_all, {n_starts, 3}, "m, m, s (dx, dz', loop time)"};
  out.arrays["displacement_large"] = {d_large, {n_starts, 3}, "m, m, s (dx, dz', loop time)"};
  out.arrays["displacement_small"] = {d_small, {n_starts, 3}, "m, m, s (dx, dz', loop time)"};
  out.arrays["weight_large"] = {w_large, {n_starts}, "1 (f_large phi at the start)"};
  out.arrays["weight_small"] = {w_small, {n_starts}, "1 (f_small phi at the start)"};
  // cylindrical lab-frame grid
  {
    const int nr = nr_, nt = ntheta_;
    const std::size_t ccells = std::size_t(nx) * nr * nt, c0 = layer_values() / kValues;
    const double ht = 2 * M_PI / nt;
    CellMeans cyl(ccells);
    std::vector<double> sec_vol(std::size_t(nr) * nt, 0.0), sec_large(std::size_t(nr) * nt, 0.0), sec_phi(std::size_t(nr) * nt);
    for (int ix = 0; ix < nx; ++ix)
      for (int ir = 0; ir < nr; ++ir)
        for (int it = 0; it < nt; ++it) {
          const std::size_t c = (std::size_t(ix) * nr + ir) * nt + it, g = c0 + c;
          derive(cyl, c, g, 0.5 * ht * hx_ * ((ir + 1) * (ir + 1) - ir * ir) * hr_ * hr_);
          sec_vol[std::size_t(ir) * nt + it] += val(g, 0, 0) + val(g, 1, 0);
          sec_large[std::size_t(ir) * nt + it] += val(g, 1, 0);
          sec_phi[std::size_t(ir) * nt + it] += cyl.phi[c] / nx;
        }
    std::vector<double> sec_fl(std::size_t(nr) * nt, nan), rc(nr), tc(nt);
    for (std::size_t k = 0; k < sec_fl.size(); ++k)
      if (sec_vol[k] > 0) sec_fl[k] = sec_large[k] / sec_vol[k];
    for (int i = 0; i < nr; ++i) rc[i] = (i + 0.5) * hr_;
    for (int i = 0; i < nt; ++i) tc[i] = -M_PI + (i + 0.5) * ht;
    using U = unsigned long long;
    const std::vector<U> cg = {U(nx), U(nr), U(nt)}, cg3 = {U(nx), U(nr), U(nt), 3}, sec = {U(nr), U(nt)};
    out.arrays["cyl_r"] = {rc, {U(nr)}, "m"};
    out.arrays["cyl_theta"] = {tc, {U(nt)}, "rad (0 at the bottom, +x rotation sense)"};
    out.arrays["cyl_phi"] = {cyl.phi, cg, "1"};
    out.arrays["cyl_f_large"] = {cyl.f_large, cg, "1"};
    out.arrays["cyl_velocity"] = {cyl.v_all, cg3, "m/s (x, radial, tangential)"};
    out.arrays["cyl_velocity_large"] = {cyl.v_large, cg3, "m/s (x, radial, tangential)"};
    out.arrays["cyl_velocity_small"] = {cyl.v_small, cg3, "m/s (x, radial, tangential)"};
    out.arrays["section_phi"] = {sec_phi, sec, "1 (cylindrical grid averaged over x)"};
    out.arrays["section_f_large"] = {sec_fl, sec, "1 (cylindrical grid averaged over x)"};
  }
  out.attrs["n_samples"] = double(n_samples);
  out.attrs["t_start"] = scene_.fields_start;
  out.attrs["t_end"] = scene_.fields_end;
  out.attrs["dx"] = hx_;
  out.attrs["dy"] = hy_;
  out.attrs["dz"] = hz_;
  out.attrs["dr"] = hr_;
  out.attrs["dtheta"] = 2 * M_PI / ntheta_;
  return out;
}

template void LayerFields::sample(const Particles<double, Kokkos::DefaultExecutionSpace>&, const SurfaceFrame&);
template void LayerFields::sample(const Particles<float, Kokkos::DefaultExecutionSpace>&, const SurfaceFrame&);

}  // namespace tumbler
