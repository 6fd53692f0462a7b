// In-situ diagnostics appended to every series row (device reductions):
//   f_large(x)        axial profile: volume fraction of the largest species
//                     per axial slice (particle volume binned by centre)
//   i_seg             (1/L) int |<f_l> - f_l(x)| + |<f_s> - f_s(x)| dx with
//                     <f> = 0.5 (physics.md section 2), over slices with solid
//   repose_angle_deg  dynamic angle of repose: the bed's centroid in the
//                     y-z plane lies on the free-surface normal through the axis
//   surface_speed     mean speed of particles within 5 small diameters of the
//                     free surface, bed_speed: of those deeper than R/2 below it
#pragma once
#include <map>
#include <string>
#include <vector>

#include "../sim/simulation.hpp"

namespace tumbler {

class Diagnostics {
 public:
  explicit Diagnostics(const Scene& scene);
  template <class Sim>
  void append(const Sim& sim, std::map<std::string, std::vector<double>>& row,
              std::map<std::string, std::string>& units) const;
  std::string headline(const std::map<std::string, std::vector<double>>& row) const;
  int n_slices() const { return n_slices_; }

 private:
  Scene scene_;
  int large_species_ = 0;
  int n_slices_ = 1;
};

// I_seg from a profile of large-species fractions (slices with no solid: NaN, skipped).
double segregation_index(const std::vector<double>& f_large);

}  // namespace tumbler
