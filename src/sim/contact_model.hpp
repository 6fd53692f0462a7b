// The one place a scene's physics picks its compiled kernels: the normal
// model (material.law), the tangential model (material.tangential) and the
// ends (tumbler.ends) become a ContactModel type (kernels/force_params.hpp),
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

// f(ContactModel<tangential, end walls, normal model>{}) for the scene.
template <class F>
void with_contact_model(const Scene& s, F&& f) {
  with_normal_model(s, [&](auto normal) {
    using Normal = decltype(normal);
    const auto ends = [&](auto tangential) {
      constexpr bool T = decltype(tangential)::value;
      if (s.periodic) f(ContactModel<T, false, Normal>{});
      else f(ContactModel<T, true, Normal>{});
    };
    if (s.tangential) ends(std::true_type{});
    else ends(std::false_type{});
  });
}

}  // namespace tumbler
