// Migration on the device, at the neighbor rebuilds of a run on several
// ranks: the owned particles that left this rank's slab are found, packed
// with everything they carry (state, forces, build positions, wall
// histories, and their rows of pair histories) into device buffers, sent to
// their new owner and unpacked there. Only the leavers' records move (host
// mirrors of those buffers, or none with gpu_aware MPI); a rebuild where no
// particle leaves a slab moves nothing but the counts. Particles that stay
// keep their order and the arrivals follow them, in source-rank order; no
// result depends on that order, since every sum runs in global-id order.
#pragma once
#include <mpi.h>

#include <sstream>
#include <stdexcept>
#include <vector>

#include "../../kernels/capacity.hpp"
#include "../../kernels/neighbor.hpp"
#include "../../kernels/pair_histories.hpp"
#include "../../kernels/reorder.hpp"
#include "slabs.hpp"

namespace tumbler {

template <class Real, class Space>
class DeviceMigration {
 public:
  using Mem = typename Space::memory_space;
  template <class T> using View = Kokkos::View<T, Mem>;

  // Move every owned particle of `p` whose axial position lies outside this
  // rank's slab to the rank that owns it. `list` holds the current pair
  // histories (gid-sorted rows, one per owned particle, or no rows before
  // the first build); when particles moved it is replaced by their histories
  // in the new particle order, which the rebuild carries them from. Between two regular rebuilds
  // only a neighbor slab can be the new owner, and a longer jump is an error
  // naming the particle; after the bounds moved (any_rank) any rank can be.
  // Returns the number of particles this rank sent and received.
  long migrate(const Slabs& slabs, Particles<Real, Space>& p, PairHistories<Real, Space>& list, bool tangential,
               bool end_walls, bool any_rank, bool gpu_aware) {
    const Space space;
    const int n = p.n_local, ranks = slabs.size, me = slabs.rank;
    const bool rows = tangential && list.n_rows == n && list.offsets.extent(0) > std::size_t(n);
    find_owners(space, slabs, p);
    if (!any_rank) check_jumps(slabs, p);

    // how many particles and history slots go to each rank
    View<long*> counts("tumbler::migrate::counts", 2 * ranks);
    const auto dest = dest_;
    const auto offsets = list.offsets;
    Kokkos::parallel_for("tumbler::migrate::count", Kokkos::RangePolicy<Space>(space, 0, n), KOKKOS_LAMBDA(int i) {
      if (dest(i) == me) return;
      Kokkos::atomic_add(&counts(2 * dest(i)), 1L);
      if (rows) Kokkos::atomic_add(&counts(2 * dest(i) + 1), long(offsets(i + 1) - offsets(i)));
    });
    const auto hc = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), counts);
    std::vector<int> send(2 * ranks), recv(2 * ranks);
    for (int k = 0; k < 2 * ranks; ++k) send[k] = int(hc(k));
    MPI_Alltoall(send.data(), 2, MPI_INT, recv.data(), 2, MPI_INT, slabs.comm);
    long n_send = 0, n_recv = 0, slots_send = 0;
    for (int r = 0; r < ranks; ++r) {
      n_send += send[2 * r]; slots_send += send[2 * r + 1];
      n_recv += recv[2 * r];
    }
    // The exchange is collective: every rank takes part, with zero counts
    // where it has nothing to move.
    const int width = record_width(p, end_walls), slot_width = 1 + p.history_width;
    std::vector<int> p_send(ranks), p_sdispl(ranks), p_recv(ranks), p_rdispl(ranks);
    std::vector<int> s_send(ranks), s_sdispl(ranks), s_recv(ranks), s_rdispl(ranks);
    int ps = 0, pr = 0, ss = 0, sr = 0;
    for (int r = 0; r < ranks; ++r) {
      p_sdispl[r] = ps; p_send[r] = width * send[2 * r]; ps += p_send[r];
      p_rdispl[r] = pr; p_recv[r] = width * recv[2 * r]; pr += p_recv[r];
      s_sdispl[r] = ss; s_send[r] = slot_width * send[2 * r + 1]; ss += s_send[r];
      s_rdispl[r] = sr; s_recv[r] = slot_width * recv[2 * r + 1]; sr += s_recv[r];
    }
    if (n_send > 0) pack(space, slabs, p, list, rows, end_walls, send, int(n_send), int(slots_send));
    grow(recv_p_, "tumbler::migrate::recv_records", std::size_t(pr));
    grow(recv_s_, "tumbler::migrate::recv_slots", std::size_t(sr));
    exchange(slabs, send_p_, p_send, p_sdispl, recv_p_, p_recv, p_rdispl, gpu_aware);
    exchange(slabs, send_s_, s_send, s_sdispl, recv_s_, s_recv, s_rdispl, gpu_aware);
    if (n_send == 0 && n_recv == 0) return 0;
    unpack(space, p, list, rows, end_walls, int(n - n_send), int(n_recv), tangential);
    return n_send + n_recv;
  }

  // The steps of migrate(), public only because nvcc requires the function
  // that encloses a device lambda to be public.
  // A particle record: its carried fields (Particles::for_each_field, as
  // doubles, in that order), then the length of its history row; a history
  // slot: the partner's gid, then its history (the list's width).
  static int record_width(const Particles<Real, Space>& p, bool end_walls) {
    int width = 1;
    Particles<Real, Space>::for_each_field(p, end_walls, [&](const auto&, const char*, FieldRole role, int w) {
      if (carried(role)) width += w;
    });
    return width;
  }

  // dest(i): the rank whose slab holds particle i (Slabs::owner on the device)
  void find_owners(const Space& space, const Slabs& slabs, const Particles<Real, Space>& p) {
    const int n = p.n_local, ranks = slabs.size;
    if (int(bounds_.extent(0)) != ranks + 1) bounds_ = View<double*>("tumbler::migrate::bounds", ranks + 1);
    const auto hb = Kokkos::create_mirror_view(bounds_);
    for (int r = 0; r <= ranks; ++r) hb(r) = slabs.bounds[r];
    Kokkos::deep_copy(bounds_, hb);
    grow(dest_, "tumbler::migrate::dest", std::size_t(n));
    const auto bounds = bounds_;
    const auto dest = dest_;
    const auto x = p.x;
    Kokkos::parallel_for("tumbler::migrate::owner", Kokkos::RangePolicy<Space>(space, 0, n), KOKKOS_LAMBDA(int i) {
      const double xi = double(x(i, 0));
      int owner = 0;  // the number of inner edges at or below x, as std::upper_bound counts them
      for (int r = 1; r < ranks; ++r) owner += bounds(r) <= xi ? 1 : 0;
      dest(i) = owner;
    });
  }

  void check_jumps(const Slabs& slabs, const Particles<Real, Space>& p) const {
    const int me = slabs.rank, left = slabs.left(), right = slabs.right(), n = p.n_local;
    const auto dest = dest_;
    int first_bad = n;
    Kokkos::parallel_reduce(
        "tumbler::migrate::jumps", Kokkos::RangePolicy<Space>(Space(), 0, n),
        KOKKOS_LAMBDA(int i, int& m) {
          if (dest(i) != me && dest(i) != left && dest(i) != right && i < m) m = i;
        },
        Kokkos::Min<int>(first_bad));
    if (first_bad >= n) return;  // the reducer starts from the largest int
    const auto hx = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), Kokkos::subview(p.x, first_bad, 0));
    const auto hg = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), Kokkos::subview(p.gid, first_bad));
    const auto hd = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), Kokkos::subview(dest, first_bad));
    std::ostringstream o;
    o << "particle " << hg() << " at x = " << hx() << " m jumped from slab " << me << " to slab " << hd()
      << " between two neighbor rebuilds (more than one slab); the time step or the skin is too large for slabs "
         "this narrow";
    throw std::runtime_error(o.str());
  }

  // leavers in destination-rank order, index order within a rank; stayers in index order
  void pack(const Space& space, const Slabs& slabs, const Particles<Real, Space>& p,
            const PairHistories<Real, Space>& list, bool rows, bool end_walls, const std::vector<int>& send, int n_send,
            int slots_send) {
    const int n = p.n_local, me = slabs.rank;
    grow(leaver_, "tumbler::migrate::leaver", std::size_t(n_send));
    grow(stayer_, "tumbler::migrate::stayer", std::size_t(n - n_send));
    const auto dest = dest_;
    const auto leaver = leaver_;
    int base = 0;
    for (int r = 0; r < slabs.size; ++r) {
      if (r == me || send[2 * r] == 0) continue;
      const int first = base;
      Kokkos::parallel_scan("tumbler::migrate::select", Kokkos::RangePolicy<Space>(space, 0, n),
                            KOKKOS_LAMBDA(int i, int& k, bool final) {
                              if (dest(i) != r) return;
                              if (final) leaver(first + k) = i;
                              ++k;
                            });
      base += send[2 * r];
    }
    const auto stayer = stayer_;
    Kokkos::parallel_scan("tumbler::migrate::stay", Kokkos::RangePolicy<Space>(space, 0, n),
                          KOKKOS_LAMBDA(int i, int& k, bool final) {
                            if (dest(i) != me) return;
                            if (final) stayer(k) = i;
                            ++k;
                          });
    const int width = record_width(p, end_walls), slot_width = 1 + p.history_width;
    grow(send_p_, "tumbler::migrate::send_records", std::size_t(n_send) * width);
    grow(send_s_, "tumbler::migrate::send_slots", std::size_t(slots_send) * slot_width);
    grow(slot_at_, "tumbler::migrate::slot_at", std::size_t(n_send) + 1);
    const auto offsets = list.offsets;
    const auto slot_at = slot_at_;
    Kokkos::parallel_scan("tumbler::migrate::slot_offsets", Kokkos::RangePolicy<Space>(space, 0, n_send),
                          KOKKOS_LAMBDA(int k, int& acc, bool final) {
                            if (final) slot_at(k) = acc;
                            if (rows) acc += offsets(leaver(k) + 1) - offsets(leaver(k));
                          });
    const auto out = send_p_;
    const auto slots = send_s_;
    const auto nbr_gid = list.nbr_gid;
    const auto hist = list.hist;
    const Particles<Real, Space> q = p;
    Kokkos::parallel_for("tumbler::migrate::pack", Kokkos::RangePolicy<Space>(space, 0, n_send), KOKKOS_LAMBDA(int k) {
      const int i = leaver(k);
      double* o = &out(std::size_t(k) * width);
      int c = 0;
      Particles<Real, Space>::for_each_field(q, end_walls, [&](const auto& view, const char*, FieldRole role, int w) {
        if (!carried(role)) return;
        if constexpr (std::decay_t<decltype(view)>::rank == 1) o[c++] = double(view(i));
        else
          for (int d = 0; d < w; ++d) o[c++] = double(view(i, d));
      });
      const int b = rows ? offsets(i) : 0, e = rows ? offsets(i + 1) : 0;
      o[c++] = e - b;
      for (int s = b; s < e; ++s) {
        double* h = &slots(std::size_t(slot_at(k) + s - b) * slot_width);
        h[0] = double(nbr_gid(s));
        for (int d = 0; d + 1 < slot_width; ++d) h[1 + d] = hist(s, d);
      }
    });
  }

  void exchange(const Slabs& slabs, View<double*>& send_buf, const std::vector<int>& send_counts,
                const std::vector<int>& send_displs, View<double*>& recv_buf, const std::vector<int>& recv_counts,
                const std::vector<int>& recv_displs, bool gpu_aware) {
    std::size_t n_send = 0, n_recv = 0;
    for (int c : send_counts) n_send += std::size_t(c);
    for (int c : recv_counts) n_recv += std::size_t(c);
    grow(send_buf, send_buf.label(), n_send);
    double* send_ptr = send_buf.data();
    double* recv_ptr = recv_buf.data();
    typename View<double*>::HostMirror send_host, recv_host;
    if (!gpu_aware) {  // only the leavers' records cross to the host (no copy at all on a host backend)
      send_host = Kokkos::create_mirror_view(send_buf);
      recv_host = Kokkos::create_mirror_view(recv_buf);
      if (n_send > 0)
        Kokkos::deep_copy(Kokkos::subview(send_host, std::make_pair(std::size_t(0), n_send)),
                          Kokkos::subview(send_buf, std::make_pair(std::size_t(0), n_send)));
      send_ptr = send_host.data();
      recv_ptr = recv_host.data();
    }
    Kokkos::fence();
    MPI_Alltoallv(send_ptr, send_counts.data(), send_displs.data(), MPI_DOUBLE, recv_ptr, recv_counts.data(),
                  recv_displs.data(), MPI_DOUBLE, slabs.comm);
    if (!gpu_aware && n_recv > 0)
      Kokkos::deep_copy(Kokkos::subview(recv_buf, std::make_pair(std::size_t(0), n_recv)),
                        Kokkos::subview(recv_host, std::make_pair(std::size_t(0), n_recv)));
  }

  // stayers first (their order kept), then the arrivals; the history rows follow
  void unpack(const Space& space, Particles<Real, Space>& p, PairHistories<Real, Space>& list, bool rows,
              bool end_walls, int n_stay, int n_recv, bool tangential) {
    const int n_new = n_stay + n_recv;
    if (n_stay < p.n_local) {  // someone left: close the gaps (pack listed the stayers)
      p.n_local = n_stay;
      permute_particles(space, p, Kokkos::View<const int*, Mem>(stayer_));
    } else {  // nobody left: the stayers are 0..n-1
      identity(space, n_stay);
    }
    p.n_ghost = 0;
    p.reserve(n_new, end_walls);
    p.n_local = n_new;
    const int width = record_width(p, end_walls), slot_width = 1 + p.history_width;
    const auto in = recv_p_;
    const Particles<Real, Space> q = p;
    Kokkos::parallel_for("tumbler::migrate::unpack", Kokkos::RangePolicy<Space>(space, 0, n_recv), KOKKOS_LAMBDA(int k) {
      const int i = n_stay + k;
      const double* r = &in(std::size_t(k) * width);
      int c = 0;
      Particles<Real, Space>::for_each_field(q, end_walls, [&](const auto& view, const char*, FieldRole role, int w) {
        using Value = typename std::decay_t<decltype(view)>::non_const_value_type;
        if constexpr (std::decay_t<decltype(view)>::rank == 1)
          if (role == FieldRole::Image) view(i) = 0;  // an owned particle sits at its raw position
        if (!carried(role)) return;
        if constexpr (std::decay_t<decltype(view)>::rank == 1) view(i) = Value(r[c++]);
        else
          for (int d = 0; d < w; ++d) view(i, d) = Value(r[c++]);
      });
    });
    // the history rows in the new order
    PairHistories<Real, Space> moved;
    moved.n_rows = n_new;
    moved.offsets = View<int*>("tumbler::migrate::offsets", n_new + 1);
    const auto new_off = moved.offsets;
    const auto old_off = list.offsets;
    const auto stayer = stayer_;
    Kokkos::parallel_scan("tumbler::migrate::row_offsets", Kokkos::RangePolicy<Space>(space, 0, n_new + 1),
                          KOKKOS_LAMBDA(int i, int& acc, bool final) {
                            if (final) new_off(i) = acc;
                            if (i == n_new || !rows) return;
                            acc += i < n_stay ? old_off(stayer(i) + 1) - old_off(stayer(i))
                                              : int(in(std::size_t(i - n_stay) * width + width - 1));
                          },
                          moved.n_slots);
    moved.nbr_gid = View<GlobalId*>("tumbler::migrate::nbr_gid", std::max(1, moved.n_slots));
    if (tangential) moved.hist = View<Real**>("tumbler::migrate::hist", std::max(1, moved.n_slots), std::size_t(slot_width - 1));
    if (rows && moved.n_slots > 0) {
      const auto gid_out = moved.nbr_gid;
      const auto hist_out = moved.hist;
      const auto gid_in = list.nbr_gid;
      const auto hist_in = list.hist;
      const auto slots = recv_s_;
      Kokkos::parallel_for("tumbler::migrate::rows", Kokkos::RangePolicy<Space>(space, 0, n_new), KOKKOS_LAMBDA(int i) {
        const int b = new_off(i), e = new_off(i + 1);
        if (i < n_stay) {
          const int from = old_off(stayer(i));
          for (int s = 0; s < e - b; ++s) {
            gid_out(b + s) = gid_in(from + s);
            for (int d = 0; d + 1 < slot_width; ++d) hist_out(b + s, d) = hist_in(from + s, d);
          }
        } else {
          const int from = b - new_off(n_stay);
          for (int s = 0; s < e - b; ++s) {
            const double* h = &slots(std::size_t(from + s) * slot_width);
            gid_out(b + s) = GlobalId(h[0]);
            for (int d = 0; d + 1 < slot_width; ++d) hist_out(b + s, d) = Real(h[1 + d]);
          }
        }
      });
    }
    list = moved;
  }

  void identity(const Space& space, int n) {
    grow(stayer_, "tumbler::migrate::stayer", std::size_t(n));
    const auto stayer = stayer_;
    Kokkos::parallel_for("tumbler::migrate::identity", Kokkos::RangePolicy<Space>(space, 0, n),
                         KOKKOS_LAMBDA(int i) { stayer(i) = i; });
  }

 private:
  View<double*> bounds_;
  View<int*> dest_, leaver_, stayer_, slot_at_;
  View<double*> send_p_, recv_p_, send_s_, recv_s_;
};

}  // namespace tumbler
