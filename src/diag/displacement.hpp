// Displacement maps (docs/model.md section 5, diagnostics): mean trajectories through a
// time-averaged velocity field, started on the y' = 0 plane and followed
// once round (down the flowing layer, back up with the bed) until they cross
// y' = 0 again in the direction they started with. Host code on a small
// grid; RK4 with trilinear interpolation between cell centres (exact for the
// linear field of a solid-body rotation).
#pragma once
#include <vector>

namespace tumbler {

// A velocity field on a regular (x, y', z') grid of cell centres; x periodic.
struct VelocityGrid {
  int nx = 0, ny = 0, nz = 0;
  double x0 = 0, y0 = 0, z0 = 0;     // centre of cell (0, 0, 0)
  double hx = 1, hy = 1, hz = 1;     // cell sizes
  double period_x = 0;               // axial period (= nx * hx)
  std::vector<double> v;             // (ix, iy, iz, component) row-major, 3 components
  double at(int ix, int iy, int iz, int c) const { return v[((std::size_t(ix) * ny + iy) * nz + iz) * 3 + c]; }
  // trilinear interpolation; y', z' clamped to the grid, x wrapped
  void sample(double x, double y, double z, double out[3]) const;
};

struct Loop {
  bool closed = false;  // returned to y' = 0 in the starting direction
  double dx = 0, dz = 0;  // displacement along x (unwrapped) and z' after one loop (m)
  double time = 0;        // duration of the loop (s)
};

// Follow the point (x, y' = 0, z) through the field; gives up after max_time.
Loop trace_loop(const VelocityGrid& g, double x, double z, double max_time);

}  // namespace tumbler
