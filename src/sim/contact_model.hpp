// The one place a scene's physics picks its compiled kernels: the normal
// model (material.law), the tangential model (material.tangential), the
// rolling resistance (material.rolling) and the ends (tumbler.ends, and
// tumbler.end_plates with walls) become a ContactModel type
// (kernels/force_params.hpp),
// chosen once per call and never tested inside a kernel.
#pragma once
#include <type_traits>

#include "../../kernels/force_params.hpp"
#include "../scene/scene.hpp"

namespace tumbler {

// f(HookeNormal{}) or f(HertzNormal{}).
template <class F>
void with_normal_model(const Scene& s, F&& f) {
  switch (s.law) {
    case ContactLaw::hooke: f(HookeNormal{}); return;
    case ContactLaw::hertz: f(HertzNormal{}); return;
  }
}

// f(ContactModel<tangential, ends, normal model, rolling>{}) for the
// scene. Rolling resistance comes only with the tangential history (the
// scene refuses it otherwise), so no kernel is compiled for rolling without it.
template <class F>
void with_contact_model(const Scene& s, F&& f) {
  with_normal_model(s, [&](auto normal) {
    using Normal = decltype(normal);
    const auto ends = [&](auto tangential, auto rolling) {
      constexpr bool T = decltype(tangential)::value;
      using Rolling = decltype(rolling);
      if (s.periodic) f(ContactModel<T, Ends::periodic, Normal, Rolling>{});
      else if (s.plates_turn) f(ContactModel<T, Ends::rotating_plates, Normal, Rolling>{});
      else f(ContactModel<T, Ends::static_plates, Normal, Rolling>{});
    };
    if (!s.tangential) ends(std::false_type{}, NoRolling{});
    else if (s.rolling == RollingModel::cdt) ends(std::true_type{}, RollingCdt{});
    else if (s.rolling == RollingModel::epsd2) ends(std::true_type{}, RollingEpsd2{});
    else ends(std::true_type{}, NoRolling{});
  });
}

// The scene's history per contact (ContactModel::history_width): what a
// pair slot and a particle's wall contact carry.
inline int history_width(const Scene& s) {
  int width = 0;
  with_contact_model(s, [&](auto model) { width = decltype(model)::history_width; });
  return width;
}

}  // namespace tumbler
