// Contact forces: one of two pair strategies (pairs_both.hpp, pairs_once.hpp)
// evaluates every pair of the neighbor list through the contact law
// (pair_lanes.hpp, streamed by pair_stream.hpp), then the walls and gravity
// (body_forces.hpp). The thread of a row (on the host, of a chunk of rows,
// whose pairs go through simd lanes) writes only its particles' f and t (no
// atomics); with "once", also its pairs' shares into the partners' slots,
// each slot having a single writer. Each pair is evaluated in canonical
// orientation (lower global id as "a") from raw positions and images, so
// both partners compute bitwise the same force, the two history copies stay
// identical, and the row (gid-sorted) is summed in the same order on every
// backend and decomposition. Specialised at compile time on the scene's
// physics (Model). This file only chooses and dispatches.
#pragma once
#include "pairs_both.hpp"
#include "pairs_once.hpp"
#include <variant>

namespace tumbler {

template <class Real, class Space>
using PairStrategy = std::variant<PairsOnce<Real, Space>, PairsBoth<Real, Space>>;

template <class Real, class Space>
PairStrategy<Real, Space> make_pair_strategy(bool once) {
  if (once) return PairsOnce<Real, Space>();
  return PairsBoth<Real, Space>();
}

template <class Real, class Space>
const char* pair_strategy_name(const PairStrategy<Real, Space>& s) {
  return std::visit([](const auto& x) { return x.name; }, s);
}

// After every new list: what the strategy keeps per pair, with the
// tangential histories carried from the old list's. Normal: the normal
// model, which gives the pair constants.
template <class Normal = HookeNormal, class Real, class Space>
void prepare_pairs(const Space& space, const ContactTable<Real>& table, const Particles<Real, Space>& p,
                   const NeighborList<Real, Space>& list, const HistoryCarry<Real, Space>& carry,
                   PairStrategy<Real, Space>& s) {
  std::visit([&](auto& x) { x.template prepare<Normal>(space, table, p, list, carry); }, s);
}

template <class Model, class Space, class Real>
void compute_forces(const Space& space, const ForceParams<Real>& prm, const Particles<Real, Space>& p,
                    const NeighborList<Real, Space>& list, const PairStrategy<Real, Space>& s) {
  std::visit([&](const auto& x) { x.template compute<Model>(space, prm, p, list); }, s);
}

// The current pair histories by gid (before a rebuild carries them, a
// migration moves them or a snapshot saves them); none before the first list.
template <class Real, class Space>
PairHistories<Real, Space> pair_histories(const Space& space, const Particles<Real, Space>& p,
                                          const NeighborList<Real, Space>& list, const PairStrategy<Real, Space>& s) {
  return std::visit([&](const auto& x) { return x.histories(space, p, list); }, s);
}

}  // namespace tumbler
