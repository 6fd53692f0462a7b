// The halo along the slab axis, for one rank and for many: ghost copies of
// the particles within the interaction range of each slab face, from both
// neighbors, with the periodic image shift applied at the seam. One plan per
// face (export ids, shift, destination rank) is made at neighbor rebuilds
// (with the static fields); every step only x, v, w move. A face whose
// destination is this rank (one rank, periodic) is a device self-copy; any
// other is packed and unpacked by device kernels, with messages through host
// buffers that persist and grow geometrically (or, with gpu_aware, the
// device buffers go to MPI directly). A face with no neighbor (closed ends)
// sends nothing. Ghost slots: [n_local, +from_right) then the ones from the
// left neighbor.
#pragma once
#include <mpi.h>

#include "../../kernels/capacity.hpp"
#include "../../kernels/halo.hpp"
#include "slabs.hpp"

namespace tumbler {

template <class Real, class Space>
class HaloExchange {
 public:
  using Mem = typename Space::memory_space;

  // Make the plan for the current owned particles and fill the ghosts.
  void plan(const Slabs& slabs, Real range, Particles<Real, Space>& p) {
    const Space space;
    const int shift_left = (slabs.rank == 0 && slabs.periodic) ? +1 : 0;
    const int shift_right = (slabs.rank == slabs.size - 1 && slabs.periodic) ? -1 : 0;
    to_left_.n = to_right_.n = 0;
    if (slabs.left() >= 0) plan_slab_face(space, Real(slabs.lo()), range, true, shift_left, p, to_left_);
    if (slabs.right() >= 0) plan_slab_face(space, Real(slabs.hi()), range, false, shift_right, p, to_right_);
    exchange(slabs, p, true);
  }

  // Refresh x, v, w of every ghost.
  void refresh(const Slabs& slabs, Particles<Real, Space>& p) { exchange(slabs, p, false); }

  int n_ghosts() const { return n_from_left_ + n_from_right_; }
  void set_gpu_aware(bool on) { gpu_aware_ = on; }

 private:
  void exchange(const Slabs& slabs, Particles<Real, Space>& p, bool with_static) {
    const int w = ghost_record_width<Real, Space>(with_static);
    if (with_static) {  // counts first: what each neighbor sends us
      const int send_l = to_left_.n, send_r = to_right_.n;
      n_from_right_ = exchange_count(slabs, send_l, slabs.left(), slabs.right(), 1);
      n_from_left_ = exchange_count(slabs, send_r, slabs.right(), slabs.left(), 2);
      p.n_ghost = n_from_right_ + n_from_left_;
      p.reserve(p.n_total(), !slabs.periodic);
    }
    // leftward messages: ours to the left, the right neighbor's to us
    move(slabs, to_left_, slabs.left(), n_from_right_, slabs.right(), p.n_local, w, p, with_static, 1);
    move(slabs, to_right_, slabs.right(), n_from_left_, slabs.left(), p.n_local + n_from_right_, w, p, with_static, 2);
  }

  // How many ghosts `from` sends us while we send `send` to `to`. A rank is
  // either its own neighbor on both sides (one rank, periodic) or on none.
  int exchange_count(const Slabs& s, int send, int to, int from, int tag) {
    if (to == s.rank) return send;
    if (to < 0 && from < 0) return 0;
    int recv = 0;
    MPI_Sendrecv(&send, 1, MPI_INT, to >= 0 ? to : MPI_PROC_NULL, tag, &recv, 1, MPI_INT,
                 from >= 0 ? from : MPI_PROC_NULL, tag, s.comm, MPI_STATUS_IGNORE);
    return recv;
  }

  // a message buffer and its host mirror, grown together (capacity.hpp)
  static void grow_buffer(Kokkos::View<double*, Mem>& dev, typename Kokkos::View<double*, Mem>::HostMirror& host,
                          const char* label, std::size_t n) {
    if (grow(dev, label, n)) host = Kokkos::create_mirror_view(dev);
  }

  void move(const Slabs& s, const HaloPlan<Space>& plan, int to, int n_recv, int from, int first, int w,
            Particles<Real, Space>& p, bool with_static, int tag) {
    const Space space;
    if (to == s.rank) {  // our own neighbor: no buffers, no message
      copy_ghosts(space, plan, first, p, with_static);
      return;
    }
    if (to < 0 && from < 0) return;
    grow_buffer(send_, send_host_, "tumbler::halo::send", std::size_t(plan.n) * w);
    grow_buffer(recv_, recv_host_, "tumbler::halo::recv", std::size_t(n_recv) * w);
    if (plan.n > 0) {
      pack_ghosts(space, plan, p, send_, with_static);
      if (!gpu_aware_)
        Kokkos::deep_copy(space, Kokkos::subview(send_host_, std::make_pair(std::size_t(0), std::size_t(plan.n) * w)),
                          Kokkos::subview(send_, std::make_pair(std::size_t(0), std::size_t(plan.n) * w)));
      space.fence();
    }
    double* send_ptr = gpu_aware_ ? send_.data() : send_host_.data();
    double* recv_ptr = gpu_aware_ ? recv_.data() : recv_host_.data();
    MPI_Sendrecv(send_ptr, plan.n * w, MPI_DOUBLE, to >= 0 ? to : MPI_PROC_NULL, tag, recv_ptr, n_recv * w,
                 MPI_DOUBLE, from >= 0 ? from : MPI_PROC_NULL, tag, s.comm, MPI_STATUS_IGNORE);
    if (n_recv > 0) {
      if (!gpu_aware_)
        Kokkos::deep_copy(space, Kokkos::subview(recv_, std::make_pair(std::size_t(0), std::size_t(n_recv) * w)),
                          Kokkos::subview(recv_host_, std::make_pair(std::size_t(0), std::size_t(n_recv) * w)));
      unpack_ghosts(space, Kokkos::View<const double*, Mem>(recv_), first, n_recv, p, with_static);
    }
  }

  HaloPlan<Space> to_left_, to_right_;
  int n_from_left_ = 0, n_from_right_ = 0;
  bool gpu_aware_ = false;
  Kokkos::View<double*, Mem> send_, recv_;
  typename Kokkos::View<double*, Mem>::HostMirror send_host_, recv_host_;
};

}  // namespace tumbler
