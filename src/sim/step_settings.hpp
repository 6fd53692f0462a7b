// What the step and the neighbor rebuild read, derived from the scene once
// (Simulation builds it in its constructor): every input of the pipeline in
// one place, each converted to the state's precision once.
#pragma once
#include "../../kernels/particles.hpp"
#include "../scene/scene.hpp"

namespace tumbler {

template <class Real>
struct StepSettings {
  // integration and the clock
  Real dt = 0;
  double dt_seconds = 0;        // the same in double: the clock and the wall angle
  double time_start = 0;        // simulated time at step 0
  // the neighbor list: a new one once a particle moved more than skin / 2
  double skin = 0;
  Real half_skin_sq = 0;
  double max_radius = 0;        // a list of skin s reaches 2 max_radius + s (Scene::interaction_range)
  bool reorder = true;          // sort particles by cell at rebuilds
  bool grid_per_species = false;
  int n_species = 0;
  Real search_radius[kMaxSpecies] = {};  // each species' largest radius (its own grid's cells)
  // geometry and model
  bool periodic = true;         // else end walls
  Real length = 0, cyl_radius = 0;
  bool tangential = true;       // contact histories are kept
  // drive
  double omega = 0, rotation_start = 0;   // rad/s about +x from rotation_start
  double gravity = 0, gravity_start = 0;  // m/s^2 along -z from gravity_start
  // guards and ranks
  double max_overlap_fraction = 0;
  int balance_every = 0;
  double balance_tolerance = 0;
  bool gpu_aware_mpi = false;

  double range(double list_skin) const { return 2 * max_radius + list_skin; }
  double time_at(long step) const { return time_start + double(step) * dt_seconds; }
  double omega_at(double t) const { return t >= rotation_start ? omega : 0.0; }

  static StepSettings from(const Scene& s) {
    StepSettings o;
    o.dt = Real(s.dt);
    o.dt_seconds = s.dt;
    o.time_start = s.time_start;
    o.skin = s.skin;
    const Real half_skin = Real(0.5 * s.skin);
    o.half_skin_sq = half_skin * half_skin;
    o.max_radius = s.max_radius();
    o.reorder = s.reorder;
    o.grid_per_species = s.grid_per_species();
    o.n_species = int(s.species.size());
    for (int k = 0; k < o.n_species; ++k)
      o.search_radius[k] = Real(0.5 * s.species[k].diameter * (1 + s.species[k].spread));
    o.periodic = s.periodic;
    o.length = Real(s.length);
    o.cyl_radius = Real(s.cyl_radius());
    o.tangential = s.tangential;
    o.omega = s.omega();
    o.rotation_start = s.rotation_start;
    o.gravity = s.gravity;
    o.gravity_start = s.gravity_start;
    o.max_overlap_fraction = s.max_overlap_fraction;
    o.balance_every = s.balance_every;
    o.balance_tolerance = s.balance_tolerance;
    o.gpu_aware_mpi = s.gpu_aware_mpi;
    return o;
  }
};

}  // namespace tumbler
