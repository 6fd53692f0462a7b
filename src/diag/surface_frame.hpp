// The free surface as a series row measured it (Diagnostics::append): the
// frame the layer fields are sampled in (LayerFields::sample).
#pragma once

namespace tumbler {

struct SurfaceFrame {
  double repose_angle_deg = 0;  // the surface's outward normal is (-sin, cos) of it in the y-z plane
  double height = 0;            // the surface's distance from the axis along that normal (m)
};

}  // namespace tumbler
