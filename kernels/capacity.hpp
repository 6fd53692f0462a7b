// The one growth rule of every device buffer whose need changes as a run
// goes (neighbor slots and packed pairs, bins, particles and ghosts, halo
// plans and messages, migration records): a buffer is sized to its need
// plus a quarter (capacity_for), so a slowly growing need reallocates
// rarely; buffers of per-slot data are also shrunk when they hold more than
// 1.25 times that capacity (as after a restart, whose first list reaches
// twice the skin: 1.4 to 1.7 times the slots of the lists after it). The
// memory estimate (src/sim/memory_estimate.cpp) uses the same factor.
#pragma once
#include <Kokkos_Core.hpp>

#include <cstddef>
#include <string>

namespace tumbler {

inline int capacity_for(int need) { return need + need / 4 + 64; }
inline std::size_t capacity_for(std::size_t need) { return need + need / 4 + 64; }

// Too small for `need`, or more than 1.25 times its capacity.
inline bool should_resize(std::size_t extent, int need) {
  return extent < std::size_t(need) || double(extent) > 1.25 * double(capacity_for(need));
}

// `view` made n entries long, uninitialized (its contents are rewritten);
// the old buffer is released first, so one that grows never exists twice.
template <class View>
void reallocate(View& view, const std::string& label, std::size_t n) {
  view = View();
  view = View(Kokkos::view_alloc(Kokkos::WithoutInitializing, label), n);
}
// The same for a view of n rows of `width` values (a history table).
template <class View>
void reallocate(View& view, const std::string& label, std::size_t n, int width) {
  view = View();
  view = View(Kokkos::view_alloc(Kokkos::WithoutInitializing, label), n, std::size_t(width));
}

// At least `need` entries (contents not kept): reallocated to the need's
// capacity when too small, otherwise left as it is. True if it was.
template <class View>
bool grow(View& view, const std::string& label, std::size_t need) {
  if (view.extent(0) >= need && view.extent(0) > 0) return false;
  reallocate(view, label, capacity_for(need));
  return true;
}

// Exactly the need's capacity band (contents not kept): reallocated when too
// small or far too large (should_resize).
template <class View>
void fit(View& view, const std::string& label, int need) {
  if (should_resize(view.extent(0), need)) reallocate(view, label, std::size_t(capacity_for(need)));
}
template <class View>
void fit(View& view, const std::string& label, int need, int width) {
  if (should_resize(view.extent(0), need) || int(view.extent(1)) != width)
    reallocate(view, label, std::size_t(capacity_for(need)), width);
}

}  // namespace tumbler
