// Halo along the tumbler axis (x), the device half. A HaloPlan lists, for one
// face of a slab, the owned particles within the interaction range of it and
// the image shift of their copies (+1: the copy sits at x + L, -1: at x - L,
// 0 away from the periodic seam). The copies go to the neighbor slab, packed
// and sent (src/comm/halo_exchange.hpp), or, when the neighbor is this rank
// (one rank, periodic), straight into its own ghost slots (copy_ghosts). A
// ghost is a raw position + image either way, so kernels do not care where
// it came from.
#pragma once
#include "capacity.hpp"
#include "particles.hpp"

namespace tumbler {

template <class Space>
struct HaloPlan {
  Kokkos::View<int*, typename Space::memory_space> src;    // owned index copied
  Kokkos::View<int*, typename Space::memory_space> shift;  // image of the copy
  int n = 0;

  void reserve(int count) {  // contents not kept (capacity.hpp)
    if (grow(src, "tumbler::halo::src", std::size_t(count))) reallocate(shift, "tumbler::halo::shift", src.extent(0));
  }
};

// Fill ghost slots [first, first + plan.n) from this process's own owned
// particles: the self-copy of a halo whose destination is this rank (one
// rank, periodic), in place of pack, message and unpack. Everything at a
// rebuild (with_static), only x, v, w every step.
template <class Space, class Real>
void copy_ghosts(const Space& space, const HaloPlan<Space>& plan, int first, const Particles<Real, Space>& p,
                 bool with_static) {
  auto src = plan.src;
  auto shift = plan.shift;
  Kokkos::parallel_for(
      with_static ? "tumbler::halo::copy_all" : "tumbler::halo::copy_motion",
      Kokkos::RangePolicy<Space>(space, 0, plan.n), KOKKOS_LAMBDA(int g) {
        const int i = src(g);
        const int e = first + g;
        const int image_shift = with_static ? shift(g) : 0;  // read here: CUDA captures nothing first in an if constexpr
        Particles<Real, Space>::for_each_ghost_field(p, [&](const auto& view, const char*, FieldRole role, int width) {
          if (role != FieldRole::Motion && !with_static) return;
          copy_entry(view, i, e, width);
          if constexpr (std::decay_t<decltype(view)>::rank == 1)
            if (role == FieldRole::Image) view(e) += image_shift;
        });
      });
}

// Plan the faces of a slab [lo, hi) for a multi-rank halo: owned particles
// within `range` of lo go to the left neighbor, within `range` of hi to the
// right one; `shift_*` is the image change of copies that cross the periodic
// seam (+1 from rank 0 to the last rank, -1 the other way, else 0).
template <class Space, class Real>
void plan_slab_face(const Space& space, Real edge, Real range, bool lower_face, int shift,
                    const Particles<Real, Space>& p, HaloPlan<Space>& plan) {
  const auto x = p.x;
  auto pick = [=] KOKKOS_FUNCTION(int i) -> int {
    return lower_face ? (x(i, 0) < edge + range ? 1 : 0) : (x(i, 0) >= edge - range ? 1 : 0);
  };
  int n = 0;
  Kokkos::parallel_reduce("tumbler::halo::face_count", Kokkos::RangePolicy<Space>(space, 0, p.n_local),
                          KOKKOS_LAMBDA(int i, int& acc) { acc += pick(i); }, n);
  plan.reserve(n);
  auto src = plan.src;
  auto sh = plan.shift;
  Kokkos::parallel_scan("tumbler::halo::face_fill", Kokkos::RangePolicy<Space>(space, 0, p.n_local),
                        KOKKOS_LAMBDA(int i, int& offset, bool final) {
                          const int take = pick(i);
                          if (final && take) { src(offset) = i; sh(offset) = shift; }
                          offset += take;
                        });
  plan.n = n;
}

// Ghost record in a message: the Motion fields of Particles::for_each_ghost_field
// (x, v, w: 9 values), then, when the static part is sent (rebuilds), its
// Static and Image fields (radius, mass, species, gid, image: 5 more), as
// doubles in that order.
template <class Real, class Space>
int ghost_record_width(bool with_static) {
  int width = 0;
  Particles<Real, Space> none;
  Particles<Real, Space>::for_each_ghost_field(none, [&](const auto&, const char*, FieldRole role, int w) {
    if (role == FieldRole::Motion || with_static) width += w;
  });
  return width;
}

template <class Space, class Real>
void pack_ghosts(const Space& space, const HaloPlan<Space>& plan, const Particles<Real, Space>& p,
                 Kokkos::View<double*, typename Space::memory_space> buf, bool with_static) {
  const int w = ghost_record_width<Real, Space>(with_static);
  auto src = plan.src;
  auto shift = plan.shift;
  Kokkos::parallel_for("tumbler::halo::pack", Kokkos::RangePolicy<Space>(space, 0, plan.n), KOKKOS_LAMBDA(int g) {
    const int i = src(g);
    double* out = &buf(std::size_t(g) * w);
    int c = 0;
    const double image_shift = with_static ? double(shift(g)) : 0.0;  // read here, as in copy_ghosts
    Particles<Real, Space>::for_each_ghost_field(p, [&](const auto& view, const char*, FieldRole role, int width) {
      if (role != FieldRole::Motion && !with_static) return;
      if constexpr (std::decay_t<decltype(view)>::rank == 1)
        out[c++] = double(view(i)) + (role == FieldRole::Image ? image_shift : 0.0);
      else
        for (int d = 0; d < width; ++d) out[c++] = double(view(i, d));
    });
  });
}

template <class Space, class Real>
void unpack_ghosts(const Space& space, Kokkos::View<const double*, typename Space::memory_space> buf, int first,
                   int n, const Particles<Real, Space>& p, bool with_static) {
  const int w = ghost_record_width<Real, Space>(with_static);
  Kokkos::parallel_for("tumbler::halo::unpack", Kokkos::RangePolicy<Space>(space, 0, n), KOKKOS_LAMBDA(int g) {
    const int e = first + g;
    const double* in = &buf(std::size_t(g) * w);
    int c = 0;
    Particles<Real, Space>::for_each_ghost_field(p, [&](const auto& view, const char*, FieldRole role, int width) {
      if (role != FieldRole::Motion && !with_static) return;
      using Value = typename std::decay_t<decltype(view)>::non_const_value_type;
      if constexpr (std::decay_t<decltype(view)>::rank == 1) view(e) = Value(in[c++]);
      else
        for (int d = 0; d < width; ++d) view(e, d) = Value(in[c++]);
    });
  });
}

}  // namespace tumbler
