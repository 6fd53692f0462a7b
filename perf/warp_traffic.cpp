// Memory traffic of the device pair kernels, warp by warp, on a real bed: a
// model, not a measurement. Replays the address stream that a GPU build of
// the kernels issues in one step between rebuilds (the half kick + drift, the
// ghosts' copy, the pair kernel or kernels), for every array they read or
// write, 32 consecutive threads in step, each load or store instruction one
// warp-wide request, and counts per request the 32-byte sectors it touches
// (sectors per request, load efficiency) and, through a model of the L2
// (50 MiB, 128-byte lines of four sectors, 16-way, LRU, write-back; the step
// before replayed first), the bytes that come from DRAM per particle-step.
//
//   build/tumbler_warp_traffic CHECKPOINT [--label NAME] [--csv FILE] [--arrays-csv FILE]
//       [--variants csr,ell,team8,team32] [--strategies both,once,once-atomic]
//       [--orders cell,gid,shuffled,species-cell] [--precisions double,float] [--l2-mib 50] [--ways 16]
//   build/tumbler_warp_traffic --self-test
//
// The bed: the checkpoint's particles in one of four orders (Order below),
// listed by the program's own rebuild (Simulation: reorder or not, ghosts,
// bins, the list at the scene's skin, split); which pairs and walls touch,
// from the positions. The layouts (docs/performance.md, "Memory traffic per
// warp"):
//   csr     today's: CSR rows, one thread per row (the GPU's W = 1 path)
//   ell     slot-major, sliced by warp: slot t of row i at base(warp) + 32 t + i % 32,
//           each warp's rows padded to its longest (the per-slot tables and, for
//           "once", the packed pairs and the partners' shares alike)
//   teamT   CSR, a team of T lanes per row walking its slots together (sums by shuffles)
// The strategies: both and once as in kernels/pairs_both.hpp and
// pairs_once.hpp; once-atomic, a variant that is not in the program: once's
// pairs with the partner's reaction added to its f and t by atomics (each a
// read-modify-write at L2) instead of the shares and the sum kernel.
// Device layout throughout: every View<Real*[3]> (and [6]) is LayoutLeft,
// x(j, d) at base + (d capacity + j) sizeof(Real); each array its own
// allocation. Float: the same list and touching pairs, 4-byte reals.
#include <mpi.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numeric>
#include <random>
#include <string>
#include <unordered_map>
#include <vector>

#include "io/checkpoint.hpp"
#include "sim/simulation.hpp"

namespace {

using tumbler::capacity_for;

constexpr double kDramBytesPerSecond = 3.35e12;  // H100 SXM HBM3

// ---------------------------------------------------------------- the L2 model

// 128-byte lines of four 32-byte sectors, `ways`-way sets (hashed line
// address), LRU in a set. A load of a sector not held is fetched from DRAM
// (32 bytes); a store writes without a fetch (byte masks) and marks the
// sector dirty; an atomic is a load and a store at L2; a dirty sector costs
// 32 bytes of DRAM writes when its line is evicted.
class L2 {
 public:
  L2(std::uint64_t bytes, int ways) : ways_(ways) {
    sets_ = std::max<std::uint64_t>(1, bytes / 128 / std::uint64_t(ways));
    tag_.assign(sets_ * ways_, 0);
    stamp_.assign(sets_ * ways_, 0);
    valid_.assign(sets_ * ways_, 0);
    dirty_.assign(sets_ * ways_, 0);
  }
  struct Outcome {
    int fetched = 0;             // sectors read from DRAM
    int written_back = 0;        // dirty sectors of the evicted line
    std::uint64_t evicted = 0;   // that line
  };
  Outcome access(std::uint64_t sector, bool load, bool store) {
    const std::uint64_t line = sector >> 2;
    const std::uint8_t bit = std::uint8_t(1u << (sector & 3));
    const std::uint64_t set = sets_ == 1 ? 0 : ((line * 0x9E3779B97F4A7C15ull) >> 32) % sets_;
    const std::size_t first = set * ways_;
    Outcome o;
    std::size_t victim = first;
    for (std::size_t w = first; w < first + ways_; ++w) {
      if (tag_[w] == line + 1) {
        stamp_[w] = ++clock_;
        if (!(valid_[w] & bit)) {
          if (load) o.fetched = 1;
          valid_[w] |= bit;
        }
        if (store) dirty_[w] |= bit;
        return o;
      }
      if (stamp_[w] < stamp_[victim]) victim = w;  // empty ways have stamp 0
    }
    if (tag_[victim] != 0) {
      o.written_back = __builtin_popcount(dirty_[victim]);
      o.evicted = tag_[victim] - 1;
    }
    tag_[victim] = line + 1;
    stamp_[victim] = ++clock_;
    valid_[victim] = bit;
    dirty_[victim] = store ? bit : 0;
    o.fetched = load ? 1 : 0;
    return o;
  }

 private:
  std::uint64_t sets_;
  std::size_t ways_;
  std::vector<std::uint64_t> tag_, stamp_;  // tag: line + 1 (0: empty)
  std::vector<std::uint8_t> valid_, dirty_;
  std::uint64_t clock_ = 0;
};

// ---------------------------------------------------------------- the replay

enum Kind { load = 0, store = 1, atomic = 2 };

struct Tally {
  std::uint64_t requests = 0, sectors = 0, bytes = 0;  // bytes: distinct bytes the lanes asked for
  std::uint64_t dram_read = 0, dram_write = 0;         // sectors
  void add(const Tally& o) {
    requests += o.requests; sectors += o.sectors; bytes += o.bytes; dram_read += o.dram_read; dram_write += o.dram_write;
  }
};

struct ArrayInfo {
  std::string name;
  int elem;              // bytes per element
  std::uint64_t base;    // byte address (4096-aligned)
  std::uint64_t bytes;   // allocated
  bool pair_data;        // per slot or per pair (the list and the strategy's tables)
};

// One step's requests, warp by warp; tallies per kernel, array and kind.
class Replay {
 public:
  Replay(std::uint64_t l2_bytes, int ways) : cache_(l2_bytes, ways) {}

  int array(const std::string& name, int elem, std::int64_t n, bool pair_data = false) {
    arrays_.push_back({name, elem, top_, std::uint64_t(std::max<std::int64_t>(n, 1)) * elem, pair_data});
    top_ += (arrays_.back().bytes + 4095) / 4096 * 4096 + 4096;
    return int(arrays_.size()) - 1;
  }
  void kernel(const std::string& name) {
    auto it = std::find(kernels_.begin(), kernels_.end(), name);
    if (it == kernels_.end()) {
      kernels_.push_back(name);
      tally_.emplace_back();
      loop_.push_back({0, 0});
      it = kernels_.end() - 1;
    }
    kernel_ = int(it - kernels_.begin());
    pair_kernel_ = name.rfind("forces", 0) == 0;
    if (tally_[kernel_].size() < arrays_.size()) tally_[kernel_].resize(arrays_.size());
  }
  void counting(bool on) {
    counting_ = on;
    seen_pair_.assign(top_ / 32 / 64 + 1, 0);
    seen_step_.assign(top_ / 32 / 64 + 1, 0);
    footprint_pair_ = footprint_step_ = 0;
    for (auto& k : tally_)
      for (auto& a : k) a = {};
    for (auto& l : loop_) l = {0, 0};
    by_kind_.clear();
  }
  // One warp-wide access of array a: lane l (bit l of mask) at element idx[l].
  void request(int a, Kind kind, const std::int64_t* idx, std::uint32_t mask) {
    if (mask == 0) return;
    const ArrayInfo& info = arrays_[a];
    std::uint64_t addr[32];
    int m = 0;
    for (int l = 0; l < 32; ++l)
      if (mask >> l & 1u) addr[m++] = info.base + std::uint64_t(idx[l]) * std::uint64_t(info.elem);
    std::sort(addr, addr + m);
    Tally& t = tally_[kernel_][a];
    int distinct = 0;
    std::uint64_t last_sector = ~0ull;
    for (int q = 0; q < m; ++q) {
      if (q > 0 && addr[q] == addr[q - 1]) continue;
      ++distinct;
      const std::uint64_t sector = addr[q] >> 5;
      if (sector == last_sector) continue;
      last_sector = sector;
      t.sectors += counting_;
      if (counting_) {
        const std::uint64_t word = sector >> 6, bit = 1ull << (sector & 63);
        if (!(seen_step_[word] & bit)) { seen_step_[word] |= bit; ++footprint_step_; }
        if (pair_kernel_ && !(seen_pair_[word] & bit)) { seen_pair_[word] |= bit; ++footprint_pair_; }
      }
      const L2::Outcome o = cache_.access(sector, kind != store, kind != load);
      if (!counting_) continue;
      t.dram_read += std::uint64_t(o.fetched);
      if (o.written_back) tally_[kernel_][owner(o.evicted << 7)].dram_write += std::uint64_t(o.written_back);
    }
    if (!counting_) return;
    const std::uint64_t bytes = std::uint64_t(distinct) * std::uint64_t(info.elem);
    t.requests += 1;
    t.bytes += bytes;
    Tally& k = by_kind_[kernel_ * 3 + kind];
    k.requests += 1;
    k.bytes += bytes;
    k.sectors += sectors_of(addr, m);
  }
  // the slot loops' lane use: a warp iteration with `active` lanes
  void loop_iteration(int active) {
    if (!counting_) return;
    loop_[kernel_][0] += 1;
    loop_[kernel_][1] += std::uint64_t(active);
  }

  const std::vector<ArrayInfo>& arrays() const { return arrays_; }
  const std::vector<std::string>& kernels() const { return kernels_; }
  const Tally& tally(int k, int a) const { return tally_[k][a]; }
  Tally kind_tally(int k, Kind kind) const {
    auto it = by_kind_.find(k * 3 + kind);
    return it == by_kind_.end() ? Tally() : it->second;
  }
  std::array<std::uint64_t, 2> loop(int k) const { return loop_[k]; }
  // distinct sectors the counted step touched: its pair kernels', all kernels'
  std::uint64_t footprint_pair() const { return footprint_pair_; }
  std::uint64_t footprint_step() const { return footprint_step_; }

 private:
  static std::uint64_t sectors_of(const std::uint64_t* addr, int m) {
    std::uint64_t s = 0, last = ~0ull;
    for (int q = 0; q < m; ++q)
      if ((addr[q] >> 5) != last) { ++s; last = addr[q] >> 5; }
    return s;
  }
  int owner(std::uint64_t address) const {
    int lo = 0, hi = int(arrays_.size()) - 1;
    while (lo < hi) {
      const int mid = (lo + hi + 1) / 2;
      if (arrays_[mid].base <= address) lo = mid;
      else hi = mid - 1;
    }
    return lo;
  }

  L2 cache_;
  std::vector<ArrayInfo> arrays_;
  std::uint64_t top_ = 1 << 20;
  std::vector<std::string> kernels_;
  std::vector<std::vector<Tally>> tally_;
  std::vector<std::array<std::uint64_t, 2>> loop_;
  std::unordered_map<int, Tally> by_kind_;
  std::vector<std::uint64_t> seen_pair_, seen_step_;
  std::uint64_t footprint_pair_ = 0, footprint_step_ = 0;
  int kernel_ = 0;
  bool pair_kernel_ = false;
  bool counting_ = false;
};

// ---------------------------------------------------------------- the bed

// What the step's kernels see of a bed, on the host: the list, its ghosts
// and which pairs touch now.
struct Bed {
  int n = 0, n_total = 0;
  std::int64_t cap = 0;                 // particle capacity (the planes of x, v, w, f, t)
  std::vector<int> offsets, nbr, split; // the full list (CSR, rows sorted by gid)
  std::int64_t list_cap = 0;            // its slots' capacity
  std::vector<std::uint8_t> touch;      // per slot: the pair touches
  std::vector<std::uint8_t> wall;       // per owned particle: it touches the cylinder
  std::vector<std::int64_t> gid;        // per entry
  std::vector<int> ghost_src;           // per ghost: the owned particle it copies
  bool tangential = true, uniform = true, end_walls = false;
  int n_slots() const { return offsets.empty() ? 0 : offsets[n]; }
};

// The particle orders: cell, the scene's reorder by cell at rebuilds
// (Z-order cells); gid, no reorder (the particles stay in their gid order:
// insertion order, species by species, each at random places; for a bed
// made by `extend`, copy by copy); shuffled, no reorder, species by species
// at random places over the whole bed (the insertion order of a bed
// inserted at this size); species-cell, cell order within each species (a
// reorder keyed on species, then cell).
enum class Order { cell, gid, shuffled, species_cell };
Order order_of(const std::string& o) {
  if (o == "cell") return Order::cell;
  if (o == "gid") return Order::gid;
  if (o == "shuffled") return Order::shuffled;
  if (o == "species-cell") return Order::species_cell;
  throw std::runtime_error("--orders: unknown order " + o);
}

tumbler::HostParticles particles_in(const tumbler::HostParticles& in, const std::vector<std::size_t>& order) {
  tumbler::HostParticles hp;
  for (std::size_t i : order) {
    for (int d = 0; d < 3; ++d) {
      hp.x.push_back(in.x[3 * i + d]); hp.v.push_back(in.v[3 * i + d]); hp.w.push_back(in.w[3 * i + d]);
    }
    hp.radius.push_back(in.radius[i]); hp.mass.push_back(in.mass[i]);
    hp.species.push_back(in.species[i]); hp.gid.push_back(in.gid[i]);
  }
  return hp;
}

// The bed after the program's own rebuild (uploaded, reordered or not,
// ghosts planned, binned, listed at the scene's skin, forces computed).
Bed bed_of(const tumbler::Checkpoint& c, Order order) {
  tumbler::Scene scene = tumbler::load_scene_from_string(c.scene_toml, c.scene_source, {});
  const tumbler::HostParticles& in = c.state.particles;
  std::vector<std::size_t> by(in.size());
  std::iota(by.begin(), by.end(), std::size_t(0));
  std::sort(by.begin(), by.end(), [&](std::size_t a, std::size_t b) { return in.gid[a] < in.gid[b]; });
  if (order == Order::shuffled) {
    std::mt19937_64 rng(1);
    std::shuffle(by.begin(), by.end(), rng);
    std::stable_sort(by.begin(), by.end(), [&](std::size_t a, std::size_t b) { return in.species[a] < in.species[b]; });
  }
  if (order == Order::species_cell) {  // the cell order first, then species by species (stable)
    scene.reorder = true;
    const tumbler::Simulation<double> cells(scene, particles_in(in, by));
    const auto gid = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), cells.particles().gid);
    std::unordered_map<std::int64_t, std::size_t> index_of;
    for (std::size_t i = 0; i < in.size(); ++i) index_of[in.gid[i]] = i;
    for (int e = 0; e < cells.particles().n_local; ++e) by[e] = index_of.at(gid(e));
    std::stable_sort(by.begin(), by.end(), [&](std::size_t a, std::size_t b) { return in.species[a] < in.species[b]; });
  }
  scene.reorder = order == Order::cell;
  const tumbler::Simulation<double> sim(scene, particles_in(in, by));
  const auto& p = sim.particles();
  const auto& list = sim.neighbor_list();
  Bed b;
  b.n = p.n_local;
  b.n_total = p.n_total();
  b.cap = p.capacity();
  b.tangential = scene.tangential;
  b.end_walls = !scene.periodic;
  b.uniform = sim.force_params().table.uniform_pairs;
  const auto off = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.offsets);
  const auto nbr = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.nbr);
  const auto split = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.split);
  const auto x = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.x);
  const auto r = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.radius);
  const auto image = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.image);
  const auto gid = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.gid);
  b.offsets.assign(off.data(), off.data() + b.n + 1);
  b.nbr.assign(nbr.data(), nbr.data() + list.n_slots);
  b.split.assign(split.data(), split.data() + b.n);
  b.list_cap = std::int64_t(list.nbr.extent(0));
  b.gid.assign(gid.data(), gid.data() + b.n_total);
  const double length = scene.length, big_r = scene.cyl_radius();
  b.touch.assign(list.n_slots, 0);
  for (int i = 0; i < b.n; ++i)
    for (int k = b.offsets[i]; k < b.offsets[i + 1]; ++k) {
      const int j = b.nbr[k];
      const double dx = (x(i, 0) - x(j, 0)) + double(image(i) - image(j)) * length;
      const double dy = x(i, 1) - x(j, 1), dz = x(i, 2) - x(j, 2), s = r(i) + r(j);
      b.touch[k] = dx * dx + dy * dy + dz * dz < s * s;
    }
  b.wall.assign(b.n, 0);
  for (int i = 0; i < b.n; ++i) b.wall[i] = std::sqrt(x(i, 1) * x(i, 1) + x(i, 2) * x(i, 2)) + r(i) > big_r;
  std::unordered_map<std::int64_t, int> owned;
  for (int i = 0; i < b.n; ++i) owned[b.gid[i]] = i;
  for (int e = b.n; e < b.n_total; ++e) b.ghost_src.push_back(owned.at(b.gid[e]));
  return b;
}

// "once"'s packing of a list (pairs_once.hpp): the canonical pairs (each
// row's upper slots, packed), the partners' shares (each row's lower slots,
// packed: lower slot k of row i at k - c_off[i]), the lower-gid ghost pairs.
struct Packing {
  std::vector<int> c_off;   // n + 1
  std::vector<int> target;  // per canonical pair: the partner's packed lower slot, -1 for a ghost
  std::vector<int> g_off;   // n + 1
  std::vector<int> g_slot;  // per ghost pair: its list slot
  int n_pairs = 0, n_lower = 0;
};

Packing pack(const Bed& b) {
  Packing q;
  q.c_off.assign(b.n + 1, 0);
  q.g_off.assign(b.n + 1, 0);
  for (int i = 0; i < b.n; ++i) {
    q.c_off[i + 1] = q.c_off[i] + (b.offsets[i + 1] - b.split[i]);
    int ghosts = 0;
    for (int k = b.offsets[i]; k < b.split[i]; ++k)
      if (b.nbr[k] >= b.n) { q.g_slot.push_back(k); ++ghosts; }
    q.g_off[i + 1] = q.g_off[i] + ghosts;
  }
  q.n_pairs = q.c_off[b.n];
  q.n_lower = b.n_slots() - q.n_pairs;
  q.target.assign(q.n_pairs, -1);
  for (int i = 0; i < b.n; ++i)
    for (int k = b.split[i]; k < b.offsets[i + 1]; ++k) {
      const int j = b.nbr[k];
      if (j >= b.n) continue;
      int lo = b.offsets[j], hi = b.split[j] - 1, m = -1;  // i is in j's lower part
      while (lo <= hi) {
        const int mid = (lo + hi) / 2;
        const std::int64_t g = b.gid[b.nbr[mid]];
        if (g < b.gid[i]) lo = mid + 1;
        else if (g > b.gid[i]) hi = mid - 1;
        else { m = mid; break; }
      }
      if (m < 0) throw std::runtime_error("the list is not symmetric");
      q.target[q.c_off[i] + (k - b.split[i])] = m - q.c_off[j];
    }
  return q;
}

// ---------------------------------------------------------------- layouts

enum class Variant { csr, ell, team };
enum class Strategy { both, once, once_atomic };

// Slot-major rows sliced by warp: slot t of row i at base[i / 32] + 32 t + i % 32.
struct Sliced {
  std::vector<std::int64_t> base;
  std::int64_t total = 0;
  std::int64_t pos(int i, int t) const { return base[i >> 5] + 32 * std::int64_t(t) + (i & 31); }
  template <class Len>
  static Sliced of(int n, const Len& len) {
    Sliced s;
    for (int w = 0; w * 32 < n; ++w) {
      int width = 0;
      for (int i = w * 32; i < std::min(n, w * 32 + 32); ++i) width = std::max(width, len(i));
      s.base.push_back(s.total);
      s.total += 32 * std::int64_t(width);
    }
    return s;
  }
};

struct Config {
  Variant variant = Variant::csr;
  int team = 1;  // lanes per row
  Strategy strategy = Strategy::both;
  int real = 8;  // sizeof(Real)
  std::string name() const {
    if (variant == Variant::team) return "team" + std::to_string(team);
    return variant == Variant::csr ? "csr" : "ell";
  }
};
const char* strategy_name(Strategy s) {
  return s == Strategy::both ? "both" : (s == Strategy::once ? "once" : "once-atomic");
}

// The arrays of one configuration and the step's kernels over them.
class Step {
 public:
  Step(const Bed& b, const Packing& q, const Config& c, Replay& r) : b_(b), q_(q), c_(c), R_(r) {
    const int R = c.real, I = 4;
    const std::int64_t cap = b.cap;
    x_ = R_.array("x", R, 3 * cap); v_ = R_.array("v", R, 3 * cap); w_ = R_.array("w", R, 3 * cap);
    radius_ = R_.array("radius", R, cap); mass_ = R_.array("mass", R, cap);
    species_ = R_.array("species", I, cap); image_ = R_.array("image", I, cap);
    f_ = R_.array("f", R, 3 * cap); t_ = R_.array("t", R, 3 * cap); x_build_ = R_.array("x_build", R, 3 * cap);
    hist_cyl_ = R_.array("hist_cyl", R, 3 * cap);
    if (b.end_walls) { hist_lo_ = R_.array("hist_end_lo", R, 3 * cap); hist_hi_ = R_.array("hist_end_hi", R, 3 * cap); }
    wall_torque_ = R_.array("wall_torque_x", R, cap); overlap_ = R_.array("overlap_ratio", R, cap);
    wall_const_ = R_.array("wall_const", R, cap);
    halo_src_ = R_.array("halo::src", I, std::max(1, b.n_total - b.n));
    const bool ell = c.variant == Variant::ell;
    // the full list (every strategy keeps it; "once" reads it for its ghost pairs)
    offsets_ = R_.array("list::offsets", I, b.n + b.n / 4 + 16, true);
    split_ = R_.array("list::split", I, b.n + b.n / 4 + 16, true);
    const auto full_len = [&](int i) { return b.offsets[i + 1] - b.offsets[i]; };
    if (ell && c.strategy == Strategy::both) {
      full_ = Sliced::of(b.n, full_len);
      slice_ = R_.array("list::slice_base", I, std::int64_t(full_.base.size()), true);
      len_ = R_.array("list::row_length", I, b.n, true);
      slot_cap_ = capacity_for(int(full_.total));
    } else {
      slot_cap_ = b.list_cap;
    }
    nbr_ = R_.array("list::nbr", I, slot_cap_, true);
    padded_slots_ = ell && c.strategy == Strategy::both ? full_.total : b.n_slots();
    if (c.strategy == Strategy::both) {
      pair_const_ = R_.array("both::pair_const", R, slot_cap_, true);
      if (b.tangential) hist_ = R_.array("both::hist", R, 3 * slot_cap_, true);
      touched_ = R_.array("both::touched", I, slot_cap_, true);
      return;
    }
    c_offsets_ = R_.array("once::offsets", I, b.n + b.n / 4 + 16, true);
    g_offsets_ = R_.array("once::ghost_offsets", I, b.n + b.n / 4 + 16, true);
    const int n_gp = int(q.g_slot.size());
    g_slot_ = R_.array("once::ghost_slot", I, capacity_for(n_gp), true);
    g_pc_ = R_.array("once::ghost_pair_const", R, capacity_for(n_gp), true);
    if (b.tangential) g_hist_ = R_.array("once::ghost_hist", R, 3 * capacity_for(n_gp), true);
    if (ell) {
      upper_ = Sliced::of(b.n, [&](int i) { return b.offsets[i + 1] - b.split[i]; });
      lower_ = Sliced::of(b.n, [&](int i) { return b.split[i] - b.offsets[i]; });
      c_slice_ = R_.array("once::slice_base", I, std::int64_t(upper_.base.size()), true);
      c_len_ = R_.array("once::row_length", I, b.n, true);
      pair_cap_ = capacity_for(int(upper_.total));
      if (c.strategy == Strategy::once) {
        l_slice_ = R_.array("once::shares_slice_base", I, std::int64_t(lower_.base.size()), true);
        l_len_ = R_.array("once::shares_row_length", I, b.n, true);
      }
      out_cap_ = capacity_for(int(lower_.total));
      padded_slots_ = upper_.total + (c.strategy == Strategy::once ? lower_.total : 0);
    } else {
      pair_cap_ = capacity_for(q.n_pairs);
      out_cap_ = capacity_for(q.n_lower);
      padded_slots_ = q.n_pairs + (c.strategy == Strategy::once ? q.n_lower : 0);
    }
    c_nbr_ = R_.array("once::nbr", I, pair_cap_, true);
    c_pc_ = R_.array("once::pair_const", R, pair_cap_, true);
    if (b.tangential) c_hist_ = R_.array("once::hist", R, 3 * pair_cap_, true);
    c_touched_ = R_.array("once::touched", I, pair_cap_, true);
    if (c.strategy == Strategy::once) {
      c_target_ = R_.array("once::target", I, pair_cap_, true);
      out_ = R_.array("once::pair_out", R, 6 * out_cap_, true);
    }
  }

  // the slots of the pair data laid out (padding included), against the list's
  std::int64_t padded_slots() const { return padded_slots_; }

  void run() {
    R_.kernel("integrate");
    integrate();
    R_.kernel("halo");
    halo();
    switch (c_.strategy) {
      case Strategy::both: R_.kernel("forces"); both(); break;
      case Strategy::once: R_.kernel("forces::pairs"); once_pairs(); R_.kernel("forces::sum"); once_sum(); break;
      case Strategy::once_atomic:
        R_.kernel("forces::zero"); zero();
        R_.kernel("forces::pairs"); once_pairs();
        R_.kernel("forces::finish"); once_sum();
        break;
    }
  }

 private:
  // ---- warp helpers: a warp's lanes and their rows
  struct Warp {
    int row[32];          // the lane's row (-1: none)
    int sub[32];          // the lane's place in its row's team
    std::uint32_t all = 0, lead = 0;
    std::int64_t idx[32];
  };
  Warp warp(int w, int team) const {
    Warp q;
    const int rows = 32 / team;
    for (int l = 0; l < 32; ++l) {
      const int r = w * rows + l / team;
      q.row[l] = r < b_.n ? r : -1;
      q.sub[l] = l % team;
      if (r < b_.n) {
        q.all |= 1u << l;
        if (l % team == 0) q.lead |= 1u << l;
      }
    }
    return q;
  }
  int n_warps(int team) const { return (b_.n + 32 / team - 1) / (32 / team); }
  template <class F>
  void emit(Warp& q, int a, Kind k, std::uint32_t mask, const F& index) {
    if (a < 0 || mask == 0) return;
    for (int l = 0; l < 32; ++l)
      if (mask >> l & 1u) q.idx[l] = index(l);
    R_.request(a, k, q.idx, mask);
  }
  // a field of each lane's row (or entry) e(l): one request; [3] views: three
  template <class E>
  void field(Warp& q, int a, Kind k, std::uint32_t mask, const E& e) { emit(q, a, k, mask, e); }
  template <class E>
  void field3(Warp& q, int a, Kind k, std::uint32_t mask, const E& e, std::int64_t cap) {
    for (int d = 0; d < 3; ++d) emit(q, a, k, mask, [&](int l) { return d * cap + e(l); });
  }

  // ---- kernels

  // the half kick + drift over owned particles (kick_drift, both halves)
  void integrate() {
    for (int w = 0; w < n_warps(1); ++w) {
      Warp q = warp(w, 1);
      const auto i = [&](int l) { return std::int64_t(q.row[l]); };
      field(q, mass_, load, q.all, i);
      field(q, radius_, load, q.all, i);
      for (int d = 0; d < 3; ++d) {
        const auto id = [&](int l) { return d * b_.cap + q.row[l]; };
        emit(q, v_, load, q.all, id); emit(q, w_, load, q.all, id);
        emit(q, f_, load, q.all, id); emit(q, t_, load, q.all, id);
        emit(q, v_, store, q.all, id); emit(q, w_, store, q.all, id);
        emit(q, x_, load, q.all, id); emit(q, x_, store, q.all, id);
        emit(q, x_build_, load, q.all, id);
      }
    }
  }
  // the ghosts' x, v, w from their owned particles (copy_ghosts, one rank)
  void halo() {
    const int n_ghost = b_.n_total - b_.n;
    for (int w = 0; w * 32 < n_ghost; ++w) {
      Warp q;
      for (int l = 0; l < 32; ++l)
        if (w * 32 + l < n_ghost) q.all |= 1u << l;
      const auto g = [&](int l) { return std::int64_t(w * 32 + l); };
      const auto src = [&](int l) { return std::int64_t(b_.ghost_src[w * 32 + l]); };
      const auto dst = [&](int l) { return std::int64_t(b_.n + w * 32 + l); };
      emit(q, halo_src_, load, q.all, g);
      for (int a : {x_, v_, w_})
        for (int d = 0; d < 3; ++d) {
          emit(q, a, load, q.all, [&](int l) { return d * b_.cap + src(l); });
          emit(q, a, store, q.all, [&](int l) { return d * b_.cap + dst(l); });
        }
    }
  }
  // the row's own fields (read once per row: the compiler's registers or L1)
  void row_fields(Warp& q, std::uint32_t mask, bool motion) {
    const auto i = [&](int l) { return std::int64_t(q.row[l]); };
    field3(q, x_, load, mask, i, b_.cap);
    field(q, image_, load, mask, i);
    field(q, radius_, load, mask, i);
    if (!motion) return;
    field3(q, v_, load, mask, i, b_.cap);
    field3(q, w_, load, mask, i, b_.cap);
    if (!b_.uniform) field(q, species_, load, mask, i);
  }
  // the partner's geometry (pair_geometry) and, where it touches, the rest (load_pair)
  void partner(Warp& q, std::uint32_t active, const int* j) {
    const auto e = [&](int l) { return std::int64_t(j[l]); };
    emit(q, x_, load, active, e);
    field(q, image_, load, active, e);
    emit(q, x_, load, active, [&](int l) { return b_.cap + j[l]; });
    emit(q, x_, load, active, [&](int l) { return 2 * b_.cap + j[l]; });
    field(q, radius_, load, active, e);
  }
  void partner_motion(Warp& q, std::uint32_t touching, const int* j) {
    const auto e = [&](int l) { return std::int64_t(j[l]); };
    field(q, mass_, load, touching, e);
    field3(q, v_, load, touching, e, b_.cap);
    field3(q, w_, load, touching, e, b_.cap);
    if (!b_.uniform) field(q, species_, load, touching, e);
  }
  // the walls, gravity and the particle's stores (finish_particle), by the row's lead lane
  void finish(Warp& q, std::uint32_t lead, bool need_motion) {
    const auto i = [&](int l) { return std::int64_t(q.row[l]); };
    if (need_motion) {  // the sum kernel has not read them yet
      field(q, radius_, load, lead, i);
      field3(q, x_, load, lead, i, b_.cap);
      field3(q, v_, load, lead, i, b_.cap);
      field3(q, w_, load, lead, i, b_.cap);
    }
    field(q, wall_const_, load, lead, i);
    field(q, species_, load, lead, i);
    std::uint32_t at_wall = 0;
    for (int l = 0; l < 32; ++l)
      if ((lead >> l & 1u) && b_.wall[q.row[l]]) at_wall |= 1u << l;
    if (b_.tangential) {
      field3(q, hist_cyl_, load, lead, i, b_.cap);
      field3(q, hist_cyl_, store, at_wall, i, b_.cap);
    }
    field(q, wall_torque_, store, lead, i);
    if (b_.end_walls && b_.tangential) {
      field3(q, hist_lo_, load, lead, i, b_.cap); field3(q, hist_hi_, load, lead, i, b_.cap);
      field3(q, hist_lo_, store, lead, i, b_.cap); field3(q, hist_hi_, store, lead, i, b_.cap);
    }
    field3(q, f_, store, lead, i, b_.cap);
    field3(q, t_, store, lead, i, b_.cap);
    field(q, overlap_, store, lead, i);
  }

  // "both": every row's slots, then the row's walls and stores (PairsBoth::compute)
  void both() {
    const int T = c_.team;
    const bool ell = c_.variant == Variant::ell;
    int j[32], len[32];
    std::int64_t pos[32], slot[32];
    for (int w = 0; w < n_warps(T); ++w) {
      Warp q = warp(w, T);
      const auto i = [&](int l) { return std::int64_t(q.row[l]); };
      field(q, mass_, load, q.lead, i);  // gravity starts the row's sum
      if (ell) {
        emit(q, slice_, load, q.all, [&](int) { return std::int64_t(w); });
        field(q, len_, load, q.all, i);
      } else {
        field(q, offsets_, load, q.all, i);
        emit(q, offsets_, load, q.all, [&](int l) { return i(l) + 1; });
      }
      field(q, split_, load, q.all, i);
      row_fields(q, q.all, true);
      int iters = 0;
      for (int l = 0; l < 32; ++l) {
        len[l] = q.row[l] < 0 ? 0 : b_.offsets[q.row[l] + 1] - b_.offsets[q.row[l]];
        iters = std::max(iters, (len[l] + T - 1) / T);
      }
      for (int it = 0; it < iters; ++it) {
        std::uint32_t active = 0, touching = 0;
        for (int l = 0; l < 32; ++l) {
          const int t = q.sub[l] + it * T;
          if (q.row[l] < 0 || t >= len[l]) continue;
          active |= 1u << l;
          slot[l] = b_.offsets[q.row[l]] + t;
          pos[l] = ell ? full_.pos(q.row[l], t) : slot[l];
          j[l] = b_.nbr[slot[l]];
          if (b_.touch[slot[l]]) touching |= 1u << l;
        }
        R_.loop_iteration(__builtin_popcount(active));
        const auto k = [&](int l) { return pos[l]; };
        emit(q, nbr_, load, active, k);
        partner(q, active, j);
        emit(q, touched_, load, active, k);
        partner_motion(q, touching, j);
        emit(q, pair_const_, load, touching, k);
        if (b_.tangential) {
          field3(q, hist_, load, touching, k, slot_cap_);
          field3(q, hist_, store, touching, k, slot_cap_);
        }
      }
      finish(q, q.lead, false);
    }
  }

  // "once", its pair kernel (PairsOnce::compute, forces::pairs); with
  // atomics, the partners' reactions go to f and t (once-atomic)
  void once_pairs() {
    const int T = c_.team;
    const bool ell = c_.variant == Variant::ell, atomics = c_.strategy == Strategy::once_atomic;
    int j[32], len[32];
    std::int64_t pos[32], out_pos[32];
    for (int w = 0; w < n_warps(T); ++w) {
      Warp q = warp(w, T);
      const auto i = [&](int l) { return std::int64_t(q.row[l]); };
      row_fields(q, q.all, true);
      // the lower-gid ghost pairs (few), from the full list
      field(q, g_offsets_, load, q.all, i);
      emit(q, g_offsets_, load, q.all, [&](int l) { return i(l) + 1; });
      int iters = 0;
      for (int l = 0; l < 32; ++l) {
        len[l] = q.row[l] < 0 ? 0 : q_.g_off[q.row[l] + 1] - q_.g_off[q.row[l]];
        iters = std::max(iters, (len[l] + T - 1) / T);
      }
      for (int it = 0; it < iters; ++it) {
        std::uint32_t active = 0, touching = 0;
        std::int64_t gq[32], ks[32];
        for (int l = 0; l < 32; ++l) {
          const int t = q.sub[l] + it * T;
          if (q.row[l] < 0 || t >= len[l]) continue;
          active |= 1u << l;
          gq[l] = q_.g_off[q.row[l]] + t;
          ks[l] = q_.g_slot[gq[l]];
          j[l] = b_.nbr[ks[l]];
          const int lower = int(ks[l] - b_.offsets[q.row[l]]);
          out_pos[l] = ell ? lower_.pos(q.row[l], lower) : ks[l] - q_.c_off[q.row[l]];
          if (b_.touch[ks[l]]) touching |= 1u << l;
        }
        const auto g = [&](int l) { return gq[l]; };
        emit(q, g_slot_, load, active, g);
        emit(q, nbr_, load, active, [&](int l) { return ks[l]; });
        partner(q, active, j);
        partner_motion(q, touching, j);
        emit(q, g_pc_, load, touching, g);
        if (b_.tangential) {
          field3(q, g_hist_, load, touching, g, capacity_for(int(q_.g_slot.size())));
          field3(q, g_hist_, store, active, g, capacity_for(int(q_.g_slot.size())));  // apart: zeros
        }
        if (!atomics)
          for (int c = 0; c < 6; ++c) emit(q, out_, store, active, [&](int l) { return c * out_cap_ + out_pos[l]; });
      }
      // the canonical pairs, packed
      if (ell) {
        emit(q, c_slice_, load, q.all, [&](int) { return std::int64_t(w); });
        field(q, c_len_, load, q.all, i);
      } else {
        field(q, c_offsets_, load, q.all, i);
        emit(q, c_offsets_, load, q.all, [&](int l) { return i(l) + 1; });
        field(q, c_offsets_, load, q.all, i);  // split, which aliases the offsets
      }
      iters = 0;
      for (int l = 0; l < 32; ++l) {
        len[l] = q.row[l] < 0 ? 0 : b_.offsets[q.row[l] + 1] - b_.split[q.row[l]];
        iters = std::max(iters, (len[l] + T - 1) / T);
      }
      for (int it = 0; it < iters; ++it) {
        std::uint32_t active = 0, touching = 0, owned = 0;
        for (int l = 0; l < 32; ++l) {
          const int t = q.sub[l] + it * T;
          if (q.row[l] < 0 || t >= len[l]) continue;
          active |= 1u << l;
          const int r = q.row[l];
          const int h = q_.c_off[r] + t, ks = b_.split[r] + t;
          pos[l] = ell ? upper_.pos(r, t) : h;
          j[l] = b_.nbr[ks];
          if (!b_.touch[ks]) continue;
          touching |= 1u << l;
          const int m = q_.target[h];
          if (m < 0) continue;
          owned |= 1u << l;
          out_pos[l] = ell ? lower_.pos(j[l], m - (b_.offsets[j[l]] - q_.c_off[j[l]])) : m;
        }
        R_.loop_iteration(__builtin_popcount(active));
        const auto k = [&](int l) { return pos[l]; };
        emit(q, c_nbr_, load, active, k);
        partner(q, active, j);
        emit(q, c_touched_, load, active, k);
        partner_motion(q, touching, j);
        emit(q, c_pc_, load, touching, k);
        if (b_.tangential) {
          field3(q, c_hist_, load, touching, k, pair_cap_);
          field3(q, c_hist_, store, touching, k, pair_cap_);
        }
        if (atomics) {
          const auto e = [&](int l) { return std::int64_t(j[l]); };
          field3(q, f_, atomic, owned, e, b_.cap);
          field3(q, t_, atomic, owned, e, b_.cap);
        } else {
          emit(q, c_target_, load, touching, k);
          for (int c = 0; c < 6; ++c) emit(q, out_, store, owned, [&](int l) { return c * out_cap_ + out_pos[l]; });
        }
      }
      // the row's upper sum into f and t
      field3(q, f_, atomics ? atomic : store, q.lead, i, b_.cap);
      field3(q, t_, atomics ? atomic : store, q.lead, i, b_.cap);
    }
  }

  // "once"'s second kernel (forces::sum): each row's shares, its upper sum,
  // the walls; with atomics (forces::finish) only the sums in f and t
  void once_sum() {
    const int T = c_.team;
    const bool ell = c_.variant == Variant::ell, atomics = c_.strategy == Strategy::once_atomic;
    int len[32];
    std::int64_t pos[32];
    for (int w = 0; w < n_warps(T); ++w) {
      Warp q = warp(w, T);
      const auto i = [&](int l) { return std::int64_t(q.row[l]); };
      field(q, mass_, load, q.lead, i);
      if (!atomics) {
        if (ell) {
          emit(q, l_slice_, load, q.all, [&](int) { return std::int64_t(w); });
          field(q, l_len_, load, q.all, i);
        } else {
          field(q, c_offsets_, load, q.all, i);
          field(q, offsets_, load, q.all, i);
          field(q, split_, load, q.all, i);
        }
        int iters = 0;
        for (int l = 0; l < 32; ++l) {
          len[l] = q.row[l] < 0 ? 0 : b_.split[q.row[l]] - b_.offsets[q.row[l]];
          iters = std::max(iters, (len[l] + T - 1) / T);
        }
        for (int it = 0; it < iters; ++it) {
          std::uint32_t active = 0;
          for (int l = 0; l < 32; ++l) {
            const int t = q.sub[l] + it * T;
            if (q.row[l] < 0 || t >= len[l]) continue;
            active |= 1u << l;
            pos[l] = ell ? lower_.pos(q.row[l], t) : b_.offsets[q.row[l]] - q_.c_off[q.row[l]] + t;
          }
          for (int c = 0; c < 6; ++c) emit(q, out_, load, active, [&](int l) { return c * out_cap_ + pos[l]; });
        }
      }
      field3(q, f_, load, q.lead, i, b_.cap);
      field3(q, t_, load, q.lead, i, b_.cap);
      finish(q, q.lead, true);
    }
  }

  // once-atomic: f and t zeroed before the pair kernel adds into them
  void zero() {
    for (int w = 0; w < n_warps(1); ++w) {
      Warp q = warp(w, 1);
      const auto i = [&](int l) { return std::int64_t(q.row[l]); };
      field3(q, f_, store, q.all, i, b_.cap);
      field3(q, t_, store, q.all, i, b_.cap);
    }
  }

  const Bed& b_;
  const Packing& q_;
  Config c_;
  Replay& R_;
  int x_ = -1, v_ = -1, w_ = -1, radius_ = -1, mass_ = -1, species_ = -1, image_ = -1, f_ = -1, t_ = -1;
  int x_build_ = -1, hist_cyl_ = -1, hist_lo_ = -1, hist_hi_ = -1, wall_torque_ = -1, overlap_ = -1, wall_const_ = -1;
  int halo_src_ = -1, offsets_ = -1, split_ = -1, nbr_ = -1, slice_ = -1, len_ = -1;
  int pair_const_ = -1, hist_ = -1, touched_ = -1;
  int c_offsets_ = -1, g_offsets_ = -1, g_slot_ = -1, g_pc_ = -1, g_hist_ = -1, c_slice_ = -1, c_len_ = -1;
  int l_slice_ = -1, l_len_ = -1, c_nbr_ = -1, c_pc_ = -1, c_hist_ = -1, c_touched_ = -1, c_target_ = -1, out_ = -1;
  std::int64_t slot_cap_ = 0, pair_cap_ = 0, out_cap_ = 0, padded_slots_ = 0;
  Sliced full_, upper_, lower_;
};

// ---------------------------------------------------------------- results

struct Result {
  std::string bed, order;
  Config config;
  int n = 0;
  double slots_per_row = 0, touching = 0, padding = 1, pair_mb = 0;
  Tally pair, step;                 // the pair kernels, the whole step
  Tally pair_loads;
  double lane_use = 0;              // active lanes / 32 in the slot loops
  std::uint64_t footprint_pair = 0, footprint_step = 0;  // distinct sectors of the step
  double l2_mib = 0;
};

bool is_pair_kernel(const std::string& k) { return k.rfind("forces", 0) == 0; }

Result measure(const Bed& b, const Packing& q, const Config& c, std::uint64_t l2_bytes, int ways,
               std::vector<std::string>* array_rows, const std::string& tag) {
  Replay R(l2_bytes, ways);
  Step step(b, q, c, R);
  step.run();  // the step before: the cache as a run leaves it
  R.counting(true);
  step.run();
  Result out;
  out.config = c;
  out.n = b.n;
  out.slots_per_row = double(b.n_slots()) / b.n;
  out.touching = double(std::count(b.touch.begin(), b.touch.end(), 1)) / std::max(1, b.n_slots());
  const std::int64_t real_slots = c.strategy == Strategy::both ? b.n_slots()
                                  : c.strategy == Strategy::once ? b.n_slots()
                                                                 : q.n_pairs;
  out.padding = double(step.padded_slots()) / double(std::max<std::int64_t>(1, real_slots));
  std::uint64_t pair_bytes = 0;
  for (const ArrayInfo& a : R.arrays())
    if (a.pair_data) pair_bytes += a.bytes;
  out.pair_mb = double(pair_bytes) / 1e6;
  std::uint64_t iters = 0, active = 0;
  for (int k = 0; k < int(R.kernels().size()); ++k) {
    const bool pk = is_pair_kernel(R.kernels()[k]);
    for (int a = 0; a < int(R.arrays().size()); ++a) {
      const Tally& t = R.tally(k, a);
      if (t.requests == 0 && t.dram_write == 0) continue;
      out.step.add(t);
      if (pk) out.pair.add(t);
      if (array_rows) {
        char line[512];
        std::snprintf(line, sizeof line, "%s,%s,%s,%s,%d,%s,%s,%llu,%llu,%llu,%llu,%llu", tag.c_str(), c.name().c_str(),
                      strategy_name(c.strategy), c.real == 8 ? "double" : "float", b.n, R.kernels()[k].c_str(),
                      R.arrays()[a].name.c_str(), (unsigned long long)t.requests, (unsigned long long)t.sectors,
                      (unsigned long long)t.bytes, (unsigned long long)t.dram_read, (unsigned long long)t.dram_write);
        array_rows->push_back(line);
      }
    }
    if (pk) {
      out.pair_loads.add(R.kind_tally(k, load));
      iters += R.loop(k)[0];
      active += R.loop(k)[1];
    }
  }
  out.lane_use = iters ? double(active) / (32.0 * double(iters)) : 0;
  out.footprint_pair = R.footprint_pair();
  out.footprint_step = R.footprint_step();
  return out;
}

double per_particle(std::uint64_t sectors, int n) { return 32.0 * double(sectors) / n; }

std::string rate(double bytes_per_particle) {
  char s[64];
  if (bytes_per_particle < 0.5) return "(in L2)";
  std::snprintf(s, sizeof s, "%.3g", kDramBytesPerSecond / bytes_per_particle);
  return s;
}

// The figures of one configuration, per particle-step.
struct Figures {
  double sectors_per_request, load_efficiency, sector_pairs, sector_step, footprint_pairs, footprint_step;
  double dram_pairs, dram_read_pairs, dram_step, rate_pairs, rate_step, rate_no_reuse;
};
Figures figures(const Result& r) {
  Figures f;
  f.sectors_per_request = double(r.pair.sectors) / double(std::max<std::uint64_t>(1, r.pair.requests));
  f.load_efficiency = double(r.pair_loads.bytes) / (32.0 * double(std::max<std::uint64_t>(1, r.pair_loads.sectors)));
  f.sector_pairs = per_particle(r.pair.sectors, r.n);
  f.sector_step = per_particle(r.step.sectors, r.n);
  f.footprint_pairs = per_particle(r.footprint_pair, r.n);
  f.footprint_step = per_particle(r.footprint_step, r.n);
  f.dram_pairs = per_particle(r.pair.dram_read + r.pair.dram_write, r.n);
  f.dram_read_pairs = per_particle(r.pair.dram_read, r.n);
  f.dram_step = per_particle(r.step.dram_read + r.step.dram_write, r.n);
  f.rate_pairs = f.dram_pairs > 0 ? kDramBytesPerSecond / f.dram_pairs : 0;
  f.rate_step = f.dram_step > 0 ? kDramBytesPerSecond / f.dram_step : 0;
  f.rate_no_reuse = kDramBytesPerSecond / f.sector_step;
  return f;
}

void print_header() {
  std::printf(
      "| bed | layout | pairs | order | real | sectors/request | load efficiency | sector B/p-step (pairs) | footprint B/p-step "
      "(pairs) | DRAM B/p-step (pairs) | DRAM B/p-step (step) | modelled p-steps/s (step, DRAM at 3.35 TB/s) | "
      "modelled p-steps/s (step, no L2 reuse) | lane use | pair data MB (padding) |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
}

void print_row(const Result& r) {
  const Figures f = figures(r);
  std::printf("| %s | %s | %s | %s | %s | %.2f | %.3f | %.0f | %.0f | %.0f | %.0f | %s | %.3g | %.2f | %.0f (%.2fx) |\n",
              r.bed.c_str(), r.config.name().c_str(), strategy_name(r.config.strategy), r.order.c_str(),
              r.config.real == 8 ? "double" : "float", f.sectors_per_request, f.load_efficiency, f.sector_pairs,
              f.footprint_pairs, f.dram_pairs, f.dram_step, rate(f.dram_step).c_str(), f.rate_no_reuse, r.lane_use,
              r.pair_mb, r.padding);
  std::fflush(stdout);
}

std::string csv_row(const Result& r) {
  const Figures f = figures(r);
  char s[1024];
  std::snprintf(s, sizeof s,
                "%s,%d,%.3f,%.4f,%s,%s,%s,%s,%llu,%llu,%llu,%llu,%llu,%.4f,%.4f,%.2f,%.2f,%.2f,%.2f,%.2f,%.2f,%.2f,%.4g,%.4g,%"
                ".4g,%.4f,%.3f,%.3f,%g",
                r.bed.c_str(), r.n, r.slots_per_row, r.touching, r.config.name().c_str(), strategy_name(r.config.strategy),
                r.order.c_str(), r.config.real == 8 ? "double" : "float", (unsigned long long)r.pair.requests,
                (unsigned long long)r.pair.sectors, (unsigned long long)r.pair_loads.requests,
                (unsigned long long)r.pair_loads.sectors, (unsigned long long)r.pair_loads.bytes, f.sectors_per_request,
                f.load_efficiency, f.sector_pairs, f.sector_step, f.footprint_pairs, f.footprint_step, f.dram_pairs,
                f.dram_read_pairs, f.dram_step, f.rate_pairs, f.rate_step, f.rate_no_reuse, r.lane_use, r.pair_mb,
                r.padding, r.l2_mib);
  return s;
}
const char* kCsvHeader =
    "bed,n,slots_per_row,touching,layout,pairs,order,real,pair_requests,pair_sectors,pair_load_requests,"
    "pair_load_sectors,pair_load_bytes,sectors_per_request,load_efficiency,sector_bytes_pairs,sector_bytes_step,"
    "footprint_bytes_pairs,footprint_bytes_step,dram_bytes_pairs,dram_read_bytes_pairs,dram_bytes_step,"
    "modelled_rate_pairs,modelled_rate_step,modelled_rate_step_no_reuse,lane_use,pair_data_mb,padding,l2_mib";

// ---------------------------------------------------------------- self-test

int fails = 0;
void check(bool ok, const std::string& what) {
  std::printf("%s: %s\n", ok ? "ok" : "FAIL", what.c_str());
  if (!ok) ++fails;
}

// A hand-built bed: 64 owned particles, no ghosts, row i lists i ^ 1 and
// (i + 32) % 64 in that (gid) order, every pair touching, none at the wall.
Bed hand_bed() {
  Bed b;
  b.n = b.n_total = 64;
  b.cap = 64;
  b.offsets.push_back(0);
  for (int i = 0; i < 64; ++i) {
    int a = i ^ 1, c = (i + 32) % 64;
    if (a > c) std::swap(a, c);
    b.nbr.push_back(a);
    b.nbr.push_back(c);
    b.offsets.push_back(int(b.nbr.size()));
    b.split.push_back(b.offsets[i] + (a > i ? 0 : (c > i ? 1 : 2)));
  }
  b.list_cap = 128;
  b.touch.assign(128, 1);
  b.wall.assign(64, 0);
  for (int i = 0; i < 64; ++i) b.gid.push_back(i);
  return b;
}

Tally array_tally(const Replay& R, const std::string& kernel, const std::string& array) {
  Tally t;
  for (int k = 0; k < int(R.kernels().size()); ++k)
    for (int a = 0; a < int(R.arrays().size()); ++a)
      if (R.kernels()[k] == kernel && R.arrays()[a].name == array) t.add(R.tally(k, a));
  return t;
}

int self_test() {
  {  // one fully coalesced request: 32 consecutive doubles, then floats
    Replay R(1 << 20, 16);
    const int d = R.array("d", 8, 64), f = R.array("f", 4, 64), s = R.array("s", 8, 32 * 4);
    R.kernel("k");
    R.counting(true);
    std::int64_t idx[32];
    for (int l = 0; l < 32; ++l) idx[l] = l;
    R.request(d, load, idx, ~0u);
    R.request(f, load, idx, ~0u);
    for (int l = 0; l < 32; ++l) idx[l] = 4 * l;  // one double per 32-byte sector
    R.request(s, load, idx, ~0u);
    const Tally td = R.tally(0, d), tf = R.tally(0, f), ts = R.tally(0, s);
    check(td.sectors == 8 && td.bytes == 256, "32 consecutive doubles: 8 sectors, load efficiency 1");
    check(tf.sectors == 4 && tf.bytes == 128, "32 consecutive floats: 4 sectors, load efficiency 1");
    check(ts.sectors == 32 && ts.bytes == 256, "one double per sector: 32 sectors, load efficiency 0.25");
    check(td.dram_read == 8 && tf.dram_read == 4, "a cold cache fetches every sector once");
  }
  {  // LRU: a cycle over capacity + 1 lines misses always, over capacity hits from the second round on
    for (int extra : {0, 1}) {
      Replay R(64 * 128, 64);  // one set of 64 lines
      const int a = R.array("a", 8, 16 * 65);
      R.kernel("k");
      std::int64_t idx[32];
      const int lines = 64 + extra;
      for (int round = 0; round < 3; ++round) {
        if (round == 2) R.counting(true);
        for (int c = 0; c < lines; ++c) {
          idx[0] = 16 * c;
          R.request(a, load, idx, 1u);
        }
      }
      const Tally t = R.tally(0, a);
      check(extra ? t.dram_read == 65 : t.dram_read == 0,
            std::string("LRU cycle over ") + std::to_string(lines) + " lines of a 64-line set");
    }
  }
  {  // the hand-built bed, "both", warp by warp
    const Bed b = hand_bed();
    const Packing q = pack(b);
    Replay R(std::uint64_t(50) << 20, 16);
    Config c;
    Step step(b, q, c, R);
    R.counting(true);
    step.run();
    // nbr: 2 warps x 2 slots; lane l reads slot 2 l (+1): 32 ints over 256 bytes
    const Tally nbr = array_tally(R, "forces", "list::nbr");
    check(nbr.requests == 4 && nbr.sectors == 32 && nbr.bytes == 4 * 128, "csr: list::nbr 4 requests, 32 sectors");
    // hist: 3 planes x 2 slots x 2 warps, loads and stores; 16-byte stride: 16 sectors each
    const Tally hist = array_tally(R, "forces", "both::hist");
    check(hist.requests == 24 && hist.sectors == 24 * 16, "csr: both::hist 24 requests of 16 sectors");
    // x: the row's own (3 per warp) and the partner's (3 per slot per warp), 8 sectors each
    const Tally x = array_tally(R, "forces", "x");
    check(x.requests == 18 && x.sectors == 18 * 8, "csr: x 18 requests of 8 sectors");
  }
  {  // the same bed slot-major: the slot tables coalesce
    const Bed b = hand_bed();
    const Packing q = pack(b);
    Replay R(std::uint64_t(50) << 20, 16);
    Config c;
    c.variant = Variant::ell;
    Step step(b, q, c, R);
    R.counting(true);
    step.run();
    const Tally nbr = array_tally(R, "forces", "list::nbr");
    check(nbr.requests == 4 && nbr.sectors == 16, "ell: list::nbr 4 requests of 4 sectors");
    const Tally hist = array_tally(R, "forces", "both::hist");
    check(hist.requests == 24 && hist.sectors == 24 * 8, "ell: both::hist 24 requests of 8 sectors");
    check(step.padded_slots() == 128, "ell: no padding for rows of equal length");
  }
  {  // teams of 8: 4 rows per warp, each row's 2 slots in one 32-byte sector
    const Bed b = hand_bed();
    const Packing q = pack(b);
    Replay R(std::uint64_t(50) << 20, 16);
    Config c;
    c.variant = Variant::team;
    c.team = 8;
    Step step(b, q, c, R);
    R.counting(true);
    step.run();
    const Tally nbr = array_tally(R, "forces", "list::nbr");
    check(nbr.requests == 16 && nbr.sectors == 16 && nbr.bytes == 4 * 128, "team8: list::nbr 16 requests of 1 sector");
  }
  {  // "once" on the hand-built bed: every pair once, each share written once
    const Bed b = hand_bed();
    const Packing q = pack(b);
    check(q.n_pairs == 64 && q.n_lower == 64, "once: 64 canonical pairs, 64 shares");
    std::vector<int> seen(q.n_lower, 0);
    for (int m : q.target) ++seen[m];
    check(std::all_of(seen.begin(), seen.end(), [](int s) { return s == 1; }), "once: every share has one writer");
    Replay R(std::uint64_t(50) << 20, 16);
    Config c;
    c.strategy = Strategy::once;
    Step step(b, q, c, R);
    R.counting(true);
    step.run();
    const Tally out_st = array_tally(R, "forces::pairs", "once::pair_out");
    const Tally out_ld = array_tally(R, "forces::sum", "once::pair_out");
    check(out_st.bytes == 64 * 6 * 8 && out_ld.bytes == 64 * 6 * 8, "once: each share stored and loaded once (6 doubles)");
  }
  std::printf("%s\n", fails ? "self-test FAILED" : "self-test passed");
  return fails ? 1 : 0;
}

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::size_t a = 0;
  while (a <= s.size()) {
    const std::size_t b = s.find(',', a);
    out.push_back(s.substr(a, b == std::string::npos ? std::string::npos : b - a));
    if (b == std::string::npos) break;
    a = b + 1;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rc = 0;
  {
    CLI::App app{"Memory traffic per warp of the device pair kernels on a saved bed (a model)"};
    std::string path, label, csv, arrays_csv;
    std::string variants = "csr,ell,team8,team32", strategies = "both,once,once-atomic", orders = "cell,gid,shuffled,species-cell",
                precisions = "double,float";
    double l2_mib = 50;
    int ways = 16;
    bool self = false;
    app.add_option("checkpoint", path, "a checkpoint file or run directory (its newest)");
    app.add_option("--label", label, "the bed's name in the tables (default: the path)");
    app.add_option("--csv", csv, "append one row per configuration to this CSV file");
    app.add_option("--arrays-csv", arrays_csv, "append per kernel and array tallies to this CSV file");
    app.add_option("--variants", variants, "layouts: csr, ell, teamT (T lanes per row: 2 ... 32)");
    app.add_option("--strategies", strategies, "both, once, once-atomic");
    app.add_option("--orders", orders, "cell (the reorder at rebuilds), gid (no reorder), shuffled, species-cell");
    app.add_option("--precisions", precisions, "double, float");
    app.add_option("--l2-mib", l2_mib, "L2 capacity (MiB)");
    app.add_option("--ways", ways, "L2 associativity");
    app.add_flag("--self-test", self, "check the counting on synthetic and hand-built cases");
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      MPI_Finalize();
      return app.exit(e);
    }
    Kokkos::initialize(argc, argv);
    try {
      if (self) {
        rc = self_test();
      } else {
        if (path.empty()) throw std::runtime_error("give a checkpoint (or --self-test)");
        std::string used;
        std::vector<std::string> warnings;
        const tumbler::Checkpoint ck = tumbler::load_latest_checkpoint(path, used, warnings);
        if (label.empty()) label = used;
        std::vector<Config> configs;
        for (const std::string& v : split_list(variants))
          for (const std::string& s : split_list(strategies))
            for (const std::string& p : split_list(precisions)) {
              Config c;
              if (v == "csr") c.variant = Variant::csr;
              else if (v == "ell") c.variant = Variant::ell;
              else if (v.rfind("team", 0) == 0) {
                c.variant = Variant::team;
                c.team = std::atoi(v.c_str() + 4);
                if (c.team < 2 || c.team > 32 || 32 % c.team != 0) throw std::runtime_error("--variants " + v + ": T divides 32");
              } else throw std::runtime_error("--variants: unknown layout " + v);
              if (s == "both") c.strategy = Strategy::both;
              else if (s == "once") c.strategy = Strategy::once;
              else if (s == "once-atomic") c.strategy = Strategy::once_atomic;
              else throw std::runtime_error("--strategies: unknown " + s);
              if (p == "double") c.real = 8;
              else if (p == "float") c.real = 4;
              else throw std::runtime_error("--precisions: unknown " + p);
              configs.push_back(c);
            }
        std::printf("%s: %zu particles; L2 %.0f MiB, %d-way, 128-byte lines of 32-byte sectors; a model, not a measurement\n\n",
                    used.c_str(), ck.state.particles.size(), l2_mib, ways);
        print_header();
        std::FILE* out = nullptr;
        if (!csv.empty()) {
          const bool fresh = std::fopen(csv.c_str(), "r") == nullptr;
          out = std::fopen(csv.c_str(), "a");
          if (!out) throw std::runtime_error("--csv " + csv + ": cannot write");
          if (fresh) std::fprintf(out, "%s\n", kCsvHeader);
        }
        std::FILE* arrays_out = nullptr;
        if (!arrays_csv.empty()) {
          const bool fresh = std::fopen(arrays_csv.c_str(), "r") == nullptr;
          arrays_out = std::fopen(arrays_csv.c_str(), "a");
          if (!arrays_out) throw std::runtime_error("--arrays-csv " + arrays_csv + ": cannot write");
          if (fresh)
            std::fprintf(arrays_out, "bed,order,layout,pairs,real,n,kernel,array,requests,sectors,bytes,dram_read_sectors,dram_write_sectors\n");
        }
        for (const std::string& o : split_list(orders)) {
          const Bed b = bed_of(ck, order_of(o));
          std::printf("order %s: %.2f slots per row (%.0f %% touching), %d ghosts\n", o.c_str(),
                      double(b.n_slots()) / b.n, 100.0 * double(std::count(b.touch.begin(), b.touch.end(), 1)) / b.n_slots(),
                      b.n_total - b.n);
          const Packing q = pack(b);
          for (const Config& c : configs) {
            std::vector<std::string> rows;
            Result r = measure(b, q, c, std::uint64_t(l2_mib * 1048576.0), ways, arrays_out ? &rows : nullptr,
                               label + "," + o);
            r.bed = label;
            r.order = o;
            r.l2_mib = l2_mib;
            print_row(r);
            if (out) { std::fprintf(out, "%s\n", csv_row(r).c_str()); std::fflush(out); }
            for (const auto& line : rows) std::fprintf(arrays_out, "%s\n", line.c_str());
          }
        }
        if (out) std::fclose(out);
        if (arrays_out) std::fclose(arrays_out);
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: %s\n", argv[0], e.what());
      rc = 1;
    }
    Kokkos::finalize();
  }
  MPI_Finalize();
  return rc;
}
