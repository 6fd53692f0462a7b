// Displacement maps (see displacement.hpp).
#include "displacement.hpp"

#include <algorithm>
#include <cmath>

namespace tumbler {

void VelocityGrid::sample(double x, double y, double z, double out[3]) const {
  // fractional cell-centre coordinates
  double fx = (x - x0) / hx;
  fx -= nx * std::floor(fx / nx);
  const double fy = std::clamp((y - y0) / hy, 0.0, double(ny - 1));
  const double fz = std::clamp((z - z0) / hz, 0.0, double(nz - 1));
  const int ix = std::min(int(fx), nx - 1), iy = std::min(int(fy), std::max(ny - 2, 0)),
            iz = std::min(int(fz), std::max(nz - 2, 0));
  const double ax = fx - ix, ay = fy - iy, az = fz - iz;
  const int jx = (ix + 1) % nx, jy = std::min(iy + 1, ny - 1), jz = std::min(iz + 1, nz - 1);
  for (int c = 0; c < 3; ++c) {
    const double c00 = at(ix, iy, iz, c) * (1 - ax) + at(jx, iy, iz, c) * ax;
    const double c01 = at(ix, iy, jz, c) * (1 - ax) + at(jx, iy, jz, c) * ax;
    const double c10 = at(ix, jy, iz, c) * (1 - ax) + at(jx, jy, iz, c) * ax;
    const double c11 = at(ix, jy, jz, c) * (1 - ax) + at(jx, jy, jz, c) * ax;
    const double c0 = c00 * (1 - ay) + c10 * ay, c1 = c01 * (1 - ay) + c11 * ay;
    out[c] = c0 * (1 - az) + c1 * az;
  }
}

Loop trace_loop(const VelocityGrid& g, double x, double z, double max_time) {
  Loop loop;
  double p[3] = {x, 0.0, z};
  double v[3];
  g.sample(p[0], p[1], p[2], v);
  if (v[1] == 0) return loop;  // no flow across the plane here
  const double dir = v[1] > 0 ? 1 : -1;
  // step: a fifth of the smallest cell at the fastest speed in the field
  double vmax = 1e-12;
  for (std::size_t k = 0; k < g.v.size(); k += 3)
    vmax = std::max(vmax, std::sqrt(g.v[k] * g.v[k] + g.v[k + 1] * g.v[k + 1] + g.v[k + 2] * g.v[k + 2]));
  const double h = 0.2 * std::min({g.hx, g.hy, g.hz}) / vmax;
  bool crossed_back = false;  // crossed y' = 0 against the starting direction (the return half)
  double t = 0;
  while (t < max_time) {
    double k1[3], k2[3], k3[3], k4[3], q[3];
    g.sample(p[0], p[1], p[2], k1);
    for (int c = 0; c < 3; ++c) q[c] = p[c] + 0.5 * h * k1[c];
    g.sample(q[0], q[1], q[2], k2);
    for (int c = 0; c < 3; ++c) q[c] = p[c] + 0.5 * h * k2[c];
    g.sample(q[0], q[1], q[2], k3);
    for (int c = 0; c < 3; ++c) q[c] = p[c] + h * k3[c];
    g.sample(q[0], q[1], q[2], k4);
    double next[3];
    for (int c = 0; c < 3; ++c) next[c] = p[c] + h / 6 * (k1[c] + 2 * k2[c] + 2 * k3[c] + k4[c]);
    const double y_old = p[1] * dir, y_new = next[1] * dir;  // along the starting direction
    if (t > 0 && y_old < 0 && y_new >= 0 && crossed_back) {  // home: interpolate the crossing
      const double a = -y_old / (y_new - y_old);
      loop.closed = true;
      loop.dx = p[0] + a * (next[0] - p[0]) - x;
      loop.dz = p[2] + a * (next[2] - p[2]) - z;
      loop.time = t + a * h;
      return loop;
    }
    if (y_old > 0 && y_new <= 0) crossed_back = true;
    for (int c = 0; c < 3; ++c) p[c] = next[c];
    t += h;
  }
  return loop;
}

}  // namespace tumbler
