// Ways of computing the same step give bitwise the same trajectory: pairs
// evaluated once or from both sides, simd lanes or one pair at a time, run_steps' fused kicks or single steps;
// the strategy "auto" picks by execution space; and a float build follows
// the double one within rounding and chaos.
#include <catch2/catch.hpp>

#include <sstream>
#include <string>
#include <vector>

#include "helpers.hpp"

using namespace tumbler;
using namespace tumbler::test;

TEST_CASE("a float build of the pipeline runs", "[pipeline][float]") {
  const Scene s = walled_bed();
  const HostParticles initial = insert_particles(s);
  Simulation<float> f(s, initial);
  Simulation<double> d(s, initial);
  f.run_steps(2000);
  d.run_steps(2000);
  CHECK_NOTHROW(f.check_state());
  const auto pf = f.particles_by_gid(), pd = d.particles_by_gid();
  double worst = 0;
  for (std::size_t k = 0; k < pf.x.size(); ++k) worst = std::max(worst, std::fabs(pf.x[k] - pd.x[k]));
  INFO("largest float-double position difference after 2000 steps: " << worst << " m");
  CHECK(worst < 1e-3);  // same physics, differences from chaos and rounding only
}

TEMPLATE_LIST_TEST_CASE("run_steps' fused kicks (each step's second half kick in the next step's first pass) give "
                        "bitwise the trajectory of single steps", "[pipeline][integrate]", EnabledBackends) {
  const Scene s = walled_bed({"tumbler.ends=periodic", "tumbler.length=0.024"});
  const HostParticles initial = insert_particles(s);
  Simulation<double, TestType> pending(s, initial), finished(s, initial);
  pending.run_steps(1000);
  for (int k = 0; k < 1000; ++k) finished.step();  // the state complete after every step: no fused passes
  for (int k = 0; k < 5; ++k) pending.run_steps(100);  // and a run in pieces
  finished.run_steps(500);
  const auto pa = pending.particles_by_gid(), pb = finished.particles_by_gid();
  CHECK(pending.measure().n_contacts > 50);
  CHECK(pending.n_rebuilds() > 1);
  CHECK(pa.x == pb.x);
  CHECK(pa.v == pb.v);
  CHECK(pa.w == pb.w);
  CHECK(histories(pending.snapshot()) == histories(finished.snapshot()));
}

TEMPLATE_LIST_TEST_CASE("evaluating each pair once gives bitwise the forces of evaluating it from both sides",
                        "[pipeline][strategy]", EnabledBackends) {
  for (const char* ends : {"walls", "periodic"}) {
    const Scene once = walled_bed({std::string("tumbler.ends=") + ends, "tumbler.length=0.024",
                                   "neighbor.evaluate_pairs=once"});
    const Scene both = walled_bed({std::string("tumbler.ends=") + ends, "tumbler.length=0.024",
                                   "neighbor.evaluate_pairs=both"});
    const HostParticles initial = insert_particles(once);
    Simulation<double, TestType> a(once, initial), b(both, initial);
    a.run_steps(3000);
    b.run_steps(3000);
    const auto pa = a.particles_by_gid(), pb = b.particles_by_gid();
    INFO(ends);
    CHECK(a.measure().n_contacts > 50);
    CHECK(pa.x == pb.x);
    CHECK(pa.v == pb.v);
    CHECK(pa.w == pb.w);
    CHECK(histories(a.snapshot()) == histories(b.snapshot()));
  }
}

namespace {
template <class V>
V clone(const V& v) {
  V c(v.label(), v.layout());
  Kokkos::deep_copy(c, v);
  return c;
}

// f, t and the pair and wall histories after one force evaluation with W
// lanes from the simulation's current state, by a fresh strategy of the
// simulation's kind prepared from a copy of its list (the wall histories,
// which the evaluation advances, are restored afterwards); per_species: the
// lanes look the coefficients up by species even though the scene has one
// material (the path of a table filled by hand).
template <int W, class Model, class Space>
std::vector<double> forces_with_lanes(const Simulation<double, Space>& sim, bool per_species = false) {
  ForceParams<double> prm = sim.force_params();
  if (per_species) prm.table.uniform_pairs = false;
  const auto& p = sim.particles();
  NeighborList<double, Space> list = sim.neighbor_list();
  list.split = clone(list.split);
  // the fresh strategy carries the simulation's current histories, rows in place
  Kokkos::View<int*, typename Space::memory_space> same_row("same_row", p.n_local);
  const auto rows = Kokkos::create_mirror_view(same_row);
  for (int i = 0; i < p.n_local; ++i) rows(i) = i;
  Kokkos::deep_copy(same_row, rows);
  PairStrategy<double, Space> pairs = make_pair_strategy<double, Space>(sim.pairs_once());
  prepare_pairs(Space(), prm.table, p, list, HistoryCarry<double, Space>{sim.pair_histories(), same_row, p.history_width}, pairs);
  using History = Kokkos::View<double**, typename Space::memory_space>;
  const std::vector<History> walls = {p.hist_cyl, p.hist_end_lo, p.hist_end_hi};
  std::vector<History> before;
  for (const auto& h : walls) before.push_back(clone(h));
  std::visit([&](const auto& s) { s.template compute<Model, W>(Space(), prm, p, list); }, pairs);
  const PairHistories<double, Space> after = pair_histories(Space(), p, list, pairs);
  Kokkos::fence();
  std::vector<double> out;
  const auto f = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.f);
  const auto t = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.t);
  for (int i = 0; i < p.n_local; ++i)
    for (int d = 0; d < 3; ++d) out.insert(out.end(), {f(i, d), t(i, d)});
  const auto push = [&](const History& view, int used) {
    const auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), view);
    for (int k = 0; k < used && std::size_t(k) < h.extent(0); ++k)
      for (int d = 0; d < int(h.extent(1)); ++d) out.push_back(h(k, d));
  };
  push(after.hist, after.n_slots);
  const auto gids = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), after.nbr_gid);
  for (int k = 0; k < after.n_slots; ++k) out.push_back(double(gids(k)));
  for (const auto& h : walls) push(h, p.n_local);
  for (std::size_t q = 0; q < walls.size(); ++q) Kokkos::deep_copy(walls[q], before[q]);
  return out;
}

// W lanes against one pair at a time on a settled bed of `scene` (Model: its physics).
template <class Model, class Space>
void check_lanes_on(const Scene& scene) {
  constexpr int lanes = lanes_of<Space, double>();
  INFO("lanes on this backend: " << lanes);
  for (const char* pairs : {"once", "both"}) {
    Scene s = scene;
    s.pair_evaluation = std::string(pairs) == "once" ? PairEvaluation::once : PairEvaluation::both;
    Simulation<double, Space> sim(s, insert_particles(s));
    sim.run_steps(2000);
    REQUIRE(sim.measure().n_contacts > 50);
    INFO(pairs);
    REQUIRE(sim.pairs_once() == (std::string(pairs) == "once"));
    const auto one = forces_with_lanes<1, Model>(sim), many = forces_with_lanes<lanes, Model>(sim);
    REQUIRE(one.size() == many.size());
    std::size_t first_diff = one.size(), n_diff = 0;
    for (std::size_t q = 0; q < one.size(); ++q)
      if (one[q] != many[q]) { if (first_diff == one.size()) first_diff = q; ++n_diff; }
    std::ostringstream first;
    if (first_diff < one.size()) first << std::hexfloat << one[first_diff] << " vs " << many[first_diff];
    INFO("values " << one.size() << ", differing " << n_diff << ", first at " << first_diff << ": " << first.str());
    CHECK(n_diff == 0);
    CHECK(sim.force_params().table.uniform_pairs);  // one material: the lanes skip the species lookups
    CHECK(forces_with_lanes<lanes, Model>(sim, true) == many);  // and looking them up changes no bit
  }
}
}  // namespace

TEMPLATE_LIST_TEST_CASE("simd lanes give bitwise the forces of one pair at a time", "[pipeline][lanes]",
                        EnabledBackends) {
  SECTION("end walls") { check_lanes_on<ContactModel<true, Ends::rotating_plates>, TestType>(walled_bed()); }
  SECTION("periodic, with ghost pairs at the seam") {
    check_lanes_on<ContactModel<true, Ends::periodic>, TestType>(
        walled_bed({"tumbler.ends=periodic", "tumbler.length=0.024"}));
  }
}

TEMPLATE_LIST_TEST_CASE("evaluate_pairs = auto is chosen by the execution space: once on the host, both on a GPU",
                        "[pipeline][pairs]", EnabledBackends) {
  const Scene scene = walled_bed();
  REQUIRE(scene.pair_evaluation == PairEvaluation::automatic);
  Simulation<double, TestType> sim(scene, insert_particles(scene));
  constexpr bool host = Kokkos::SpaceAccessibility<Kokkos::HostSpace, typename TestType::memory_space>::accessible;
  CHECK(sim.pairs_once() == host);
  CHECK(std::string(pair_strategy_name(sim.pair_strategy())) == (host ? "once" : "both"));
}
