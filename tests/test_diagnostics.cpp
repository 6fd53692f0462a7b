// Diagnostics against synthetic states with known answers.
#include <catch2/catch.hpp>

#include <random>

#include "diag/diagnostics.hpp"
#include "helpers.hpp"

using namespace tumbler;
using namespace tumbler::test;

TEST_CASE("segregation index of known profiles", "[diagnostics]") {
  CHECK(segregation_index({0.5, 0.5, 0.5}) == 0.0);
  CHECK(segregation_index({1.0, 0.0, 1.0, 0.0}) == 1.0);        // pure bands
  CHECK(segregation_index({0.75, 0.25}) == Approx(0.5));
  CHECK(segregation_index({std::nan(""), 1.0, 0.0}) == 1.0);  // empty slices skipped
}
