// A K times longer periodic bed from K copies of a saved one, laid end to end
// along the axis (x). This is how a long tumbler starts from a settled short
// bed: the copies are the original's periodic images, so each follows the
// original, within rounding, until the longer period lets them part.
#pragma once

#include "state_snapshot.hpp"

namespace tumbler {

// `s` is a whole periodic bed of axial period `length`. Copy c of particle i
// sits at x_i + c * length (x_build too, so the next rebuild comes at the
// same step), with global id c * N + (the rank of i's id among the bed's ids).
// Each contact row i -> j goes to copy c of i and to the copy of j that is
// i's nearest image of j in the longer period: j's image nearest i in the
// original is x_j - n L with n = round((x_j - x_i) / L), so in copy c it is
// copy (c - n) mod K. A tangential history is stored in the orientation of
// the pair's lower id, so it changes sign where the new ids swap that order.
// Rows stay sorted by neighbor id, as the neighbor list's merge needs.
StateSnapshot extend_periodic(const StateSnapshot& s, double length, int copies);

}  // namespace tumbler
