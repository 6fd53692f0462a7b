// What a force evaluation needs besides the particles and their pairs: the
// physics a scene switches on (a compile-time Model, so a scene pays only
// for what it uses) and the run's constants now.
#pragma once
#include "contact_law.hpp"
#include "math.hpp"

namespace tumbler {

// The axial boundary (tumbler.ends, tumbler.end_plates): periodic, or flat
// end plates at x = 0 and x = L that stand still or turn with the cylinder.
enum class Ends { periodic, static_plates, rotating_plates };

// What a scene switches on; each combination is its own kernel. Normal: the
// normal model (HookeNormal, HertzNormal), Rolling: the rolling resistance
// (NoRolling, RollingCdt, RollingEpsd2; contact_law.hpp). A contact's history
// (per pair slot, and per particle for each wall) is history_width values:
// the tangential model's 3, then the rolling model's.
template <bool Tangential, Ends AxialEnds, class Normal = HookeNormal, class Rolling = NoRolling>
struct ContactModel {
  using normal = Normal;
  using rolling = Rolling;
  static constexpr bool has_tangential = Tangential;
  static constexpr Ends ends = AxialEnds;
  static constexpr bool has_end_walls = AxialEnds != Ends::periodic;
  static constexpr bool plates_turn = AxialEnds == Ends::rotating_plates;  // plate velocity omega x p
  static constexpr int tangential_width = Tangential ? 3 : 0;
  static constexpr int rolling_offset = tangential_width;  // where the rolling history starts
  static constexpr int history_width = tangential_width + Rolling::history_width;
  static_assert(Rolling::history_width == 0 || Tangential, "a rolling history needs the tangential history");
};

template <class Real>
struct ForceParams {
  ContactTable<Real> table;
  Real dt;
  Real length;        // axial period (periodic) or distance between plates
  Real cyl_radius;    // inner radius of the tumbler
  Real omega;         // wall angular velocity about +x now (rad/s)
  Vec3<Real> gravity; // body acceleration now (m/s^2)
};

}  // namespace tumbler
