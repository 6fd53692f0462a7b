// Derived constants against the numbers docs/model.md section 2 (contact
// law) gives for the paper's parameters (V = 1 m/s), and the time-step guard
// of section 4 (integrator and time step).
#include <catch2/catch.hpp>

#include "helpers.hpp"
#include "scene/contact_params.hpp"

using namespace tumbler;
using namespace tumbler::test;

namespace {
const ContactTiming& find(const DerivedConstants& c, const std::string& label) {
  for (const auto& t : c.timings) if (t.label == label) return t;
  FAIL("no contact type " << label);
  return c.timings.front();
}
}  // namespace

TEST_CASE("spring constants, damping and contact times match docs/model.md", "[constants]") {
  const Scene s = make_scene();
  const DerivedConstants c = derive_constants(s);
  // docs/model.md quotes 3-4 significant figures
  CHECK(find(c, "small-small").kn == Approx(958).epsilon(1e-3));
  CHECK(find(c, "large-large").kn == Approx(2396).epsilon(1e-3));
  CHECK(find(c, "large-small").kn == Approx(1254).epsilon(1e-3));
  CHECK(find(c, "small-wall").kn == Approx(1452).epsilon(1e-3));
  CHECK(find(c, "small-small").t_contact == Approx(1.68e-4).epsilon(3e-3));
  CHECK(find(c, "large-large").t_contact == Approx(4.20e-4).epsilon(3e-3));
  for (const auto& t : c.timings) CHECK(t.zeta == Approx(0.0443).epsilon(2e-3));
  CHECK(find(c, "small-small").kt == find(c, "small-small").kn);  // kt = kn by default
  // kn grows as V^(2/5)
  const Scene s2 = make_scene({"material.characteristic_velocity=2.0"});
  CHECK(find(derive_constants(s2), "small-small").kn / find(c, "small-small").kn == Approx(std::pow(2.0, 0.4)));
}

TEST_CASE("a time step above the stability bound is refused with the numbers", "[constants][guards]") {
  const Scene ok = make_scene();
  CHECK_NOTHROW(check_time_step(ok, derive_constants(ok)));
  const Scene bad = make_scene({"time.dt=2e-4"});
  try {
    check_time_step(bad, derive_constants(bad));
    FAIL("no error");
  } catch (const SceneError& e) {
    const std::string m = e.what();
    CHECK_THAT(m, Catch::Contains("time.dt"));
    CHECK_THAT(m, Catch::Contains("stability bound"));
    CHECK_THAT(m, Catch::Contains("0.0002"));
  }
}
