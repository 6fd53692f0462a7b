// Multi-rank tests (CTest runs the [mpi] cases under mpirun -np 2 and 3):
// halo ghosts against a brute-force selection from the whole system, load
// balance on a deliberately uneven bed, particles migrating on the device
// (and none when nobody leaves), identical results to one rank.
#include <catch2/catch.hpp>
#include <mpi.h>

#include <map>
#include <set>

#include "comm/slabs.hpp"
#include "helpers.hpp"

using namespace tumbler;
using namespace tumbler::test;

namespace {
Scene mpi_scene(std::vector<std::string> extra = {}) {
  std::vector<std::string> o = {"tumbler.diameter=0.04", "tumbler.length=0.06", "tumbler.rpm=30", "gravity.g=9.81",
                                "species.large.diameter=0.004", "tumbler.fill=0.4"};
  o.insert(o.end(), extra.begin(), extra.end());
  return make_scene(o);
}
Slabs world_slabs(const Scene& s) {
  return Slabs::uniform(MPI_COMM_WORLD, s.length, s.periodic, s.interaction_range(2 * s.skin));
}
}  // namespace

TEST_CASE("each rank's ghosts are exactly the brute-force set, with periodic images", "[mpi]") {
  const Scene s = mpi_scene();
  const Slabs slabs = world_slabs(s);
  Simulation<double> sim(s, insert_particles(s), slabs);
  sim.run_steps(300);
  // brute force from the whole system, as it was at the last rebuild: the
  // ghost plan uses positions at that rebuild, so compare right after one
  sim.force_rebuild();
  const auto& p = sim.particles();
  const auto gid = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.gid);
  const auto img = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.image);
  std::set<std::pair<GlobalId, int>> mine;
  for (int e = p.n_local; e < p.n_total(); ++e) mine.insert({gid(e), img(e)});
  const HostParticles all = sim.particles_by_gid();
  const Slabs& sl = sim.slabs();
  const double range = s.interaction_range(s.skin), length = s.length;
  // a particle within range of a face goes to the rank across it (on one
  // rank: itself, the periodic images at both ends); +1 / -1: shifted by +L / -L
  std::set<std::pair<GlobalId, int>> expected;
  for (std::size_t i = 0; i < all.size(); ++i) {
    double x = all.x[3 * i];
    x -= length * std::floor(x / length);
    const int owner = sl.owner(x);
    if (owner == sl.right() && x < sl.bounds[owner] + range)
      expected.insert({all.gid[i], sl.rank == sl.size - 1 ? +1 : 0});
    if (owner == sl.left() && x >= sl.bounds[owner + 1] - range)
      expected.insert({all.gid[i], sl.rank == 0 ? -1 : 0});
  }
  INFO(sl.size << " ranks, rank " << sl.rank);
  CHECK(mine == expected);
  CHECK(expected.size() > 10);
}

TEST_CASE("load balance evens an uneven bed and leaves the results unchanged", "[mpi]") {
  // strong gravity: the bed packs within the test's 6000 steps (contact-rich histories)
  const Scene s = mpi_scene({"parallel.balance_every=1", "parallel.balance_tolerance=0.05", "gravity.g=100.0"});
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  // keep every particle in the first 40 % of the axis and a tenth elsewhere
  const HostParticles full = insert_particles(s);
  std::vector<Body> bodies;
  for (std::size_t i = 0; i < full.size(); ++i) {
    const double x = full.x[3 * i];
    if (x > 0.4 * s.length && i % 10 != 0) continue;
    bodies.push_back({full.species[i], {full.x[3 * i], full.x[3 * i + 1], full.x[3 * i + 2]}, {0, 0, 0}, {0, 0, 0}});
  }
  const HostParticles uneven = make_particles(s, bodies);
  Simulation<double> one(s, uneven, Slabs::single(s.length, s.periodic));
  Simulation<double> many(s, uneven, world_slabs(s));
  one.run_steps(6000);
  many.run_steps(6000);
  one.force_rebuild();   // a rebuild (the balance check) at the same step in both runs
  many.force_rebuild();
  long n = many.n_particles(), largest = 0, smallest = 0, total = 0;
  MPI_Allreduce(&n, &largest, 1, MPI_LONG, MPI_MAX, MPI_COMM_WORLD);
  MPI_Allreduce(&n, &smallest, 1, MPI_LONG, MPI_MIN, MPI_COMM_WORLD);
  MPI_Allreduce(&n, &total, 1, MPI_LONG, MPI_SUM, MPI_COMM_WORLD);
  INFO(size << " ranks: particles per rank from " << smallest << " to " << largest << " of " << total);
  CHECK(total == long(uneven.size()));
  CHECK(double(largest) <= 1.1 * double(smallest));
  const HostParticles a = one.particles_by_gid(), b = many.particles_by_gid();
  CHECK(a.gid == b.gid);  // nobody lost or duplicated
  CHECK(a.x == b.x);      // bitwise: the decomposition does not enter the sums
  CHECK(a.w == b.w);
  // every contact history, including those of pairs that crossed slab faces
  // and moved with migrating particles, equals the single-rank one
  const auto ha = histories(one.global_snapshot()), hb = histories(many.global_snapshot());
  CHECK(ha.size() > 100);
  CHECK(ha == hb);
}

TEST_CASE("particles change slab on the device, and a rebuild where none leaves moves nothing", "[mpi]") {
  // with end walls their plate histories travel too, of turning plates and of static ones
  const std::vector<std::vector<std::string>> variants = {
      {"tumbler.ends=periodic"}, {"tumbler.ends=walls"}, {"tumbler.ends=walls", "tumbler.end_plates=static"}};
  for (const auto& ends : variants) {
    INFO(ends.back());
    std::vector<std::string> keys = {"gravity.g=100.0"};
    keys.insert(keys.end(), ends.begin(), ends.end());
    const Scene s = mpi_scene(keys);
    HostParticles drifting = insert_particles(s);
    for (std::size_t i = 0; i < drifting.size(); ++i) drifting.v[3 * i] = 0.3;  // the whole bed drifts along the axis
    Simulation<double> one(s, drifting, Slabs::single(s.length, s.periodic));
    Simulation<double> many(s, drifting, world_slabs(s));
    auto everywhere = [](long v) {
      long sum = 0;
      MPI_Allreduce(&v, &sum, 1, MPI_LONG, MPI_SUM, MPI_COMM_WORLD);
      return sum;
    };
    many.force_rebuild();  // nobody has moved since the first build
    CHECK(everywhere(many.n_migrated()) == 0);
    one.force_rebuild();
    long moved = 0;
    for (int k = 0; k < 30; ++k) {
      const long before = many.n_rebuilds();
      one.run_steps(100);
      many.run_steps(100);
      if (many.n_rebuilds() > before) moved += many.n_migrated();  // at the chunk's last rebuild
    }
    INFO("particles sent + received at the sampled rebuilds: " << everywhere(moved));
    if (many.slabs().distributed()) CHECK(everywhere(moved) > 100);
    else CHECK(everywhere(moved) == 0);  // one rank: nothing to send anywhere
    CHECK(many.n_particles_total() == long(drifting.size()));
    const HostParticles a = one.particles_by_gid(), b = many.particles_by_gid();
    CHECK(a.gid == b.gid);
    CHECK(a.x == b.x);  // bitwise the one-rank run
    CHECK(a.v == b.v);
    CHECK(a.w == b.w);
  }
}
