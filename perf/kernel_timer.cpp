// Per-kernel wall times of any Kokkos program, through Kokkos' profiling
// hooks (the C interface Kokkos Tools use; no Kokkos Tools package is in
// Debian). Kokkos fences around every kernel when a tool is loaded, so each
// time is the kernel's own. Built with tumbler as build/libtumbler_kernel_timer.so:
//
//   KOKKOS_PROFILE_LIBRARY=build/libtumbler_kernel_timer.so build/tumbler run ...
//
// (Kokkos 4 also reads KOKKOS_TOOLS_LIBS.) At exit it prints, to stderr, one
// line per kernel above 0.2 % of the total: seconds, share, calls, the
// fastest call (robust to a noisy machine's slow periods, so A/B comparisons
// of a kernel can use it), name; then
// the peak of the bytes held in Kokkos allocations (all memory spaces) and the
// largest allocations live at that peak, by label; and the bytes live when
// the last integration kernel ran (the run's last step: what it holds
// between rebuilds, without their transient buffers or a restart's first list
// if a regular rebuild came after it), with the largest of them by label.
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <unordered_map>
#include <vector>

namespace {
using Clock = std::chrono::steady_clock;
struct Total {
  double seconds = 0, fastest = 1e300;
  long calls = 0;
};
std::map<std::string, Total> totals;
std::unordered_map<uint64_t, std::pair<std::string, Clock::time_point>> running;
uint64_t next_id = 1;

// Kokkos allocations: live bytes by pointer and by label, and the peak
struct SpaceHandle {
  char name[64];
};
std::unordered_map<const void*, std::pair<std::string, uint64_t>> live;
std::map<std::string, uint64_t> live_by_label, at_peak, in_last_step;
uint64_t live_bytes = 0, peak_bytes = 0, live_in_last_step = 0;

void begin(const char* name, uint64_t* id) {
  if (std::string(name).rfind("tumbler::integrate", 0) == 0) {
    live_in_last_step = live_bytes;
    in_last_step = live_by_label;
  }
  *id = next_id++;
  running[*id] = {name, Clock::now()};
}
void end(uint64_t id) {
  const auto it = running.find(id);
  if (it == running.end()) return;
  Total& t = totals[it->second.first];
  const double s = std::chrono::duration<double>(Clock::now() - it->second.second).count();
  t.seconds += s;
  t.fastest = std::min(t.fastest, s);
  ++t.calls;
  running.erase(it);
}
}  // namespace

extern "C" {
void kokkosp_init_library(int, uint64_t, uint32_t, void*) {}
void kokkosp_finalize_library() {
  std::vector<std::pair<double, std::string>> rows;
  double all = 0;
  for (const auto& [name, t] : totals) { rows.push_back({t.seconds, name}); all += t.seconds; }
  std::sort(rows.rbegin(), rows.rend());
  std::fprintf(stderr, "kernel times (s, fenced), %.3f s in all (fastest call in ms):\n", all);
  for (const auto& [s, name] : rows)
    if (s > 0.002 * all)
      std::fprintf(stderr, "  %9.4f  %5.1f %%  %8ld calls  %10.4f  %s\n", s, 100 * s / all, totals[name].calls,
                   1e3 * totals[name].fastest, name.c_str());
  const auto largest = [](const std::map<std::string, uint64_t>& by_label) {
    std::vector<std::pair<uint64_t, std::string>> big;
    for (const auto& [label, bytes] : by_label) big.push_back({bytes, label});
    std::sort(big.rbegin(), big.rend());
    for (std::size_t k = 0; k < big.size() && k < 12; ++k)
      std::fprintf(stderr, "  %14.0f bytes  %s\n", double(big[k].first), big[k].second.c_str());
  };
  std::fprintf(stderr, "kokkos allocations: peak %.0f bytes; largest at the peak:\n", double(peak_bytes));
  largest(at_peak);
  std::fprintf(stderr, "kokkos allocations: %.0f bytes live in the last step; largest then:\n", double(live_in_last_step));
  largest(in_last_step);
}
void kokkosp_allocate_data(const SpaceHandle space, const char* label, const void* const ptr, const uint64_t size) {
  const std::string key = std::string(space.name) + " " + label;
  live[ptr] = {key, size};
  live_by_label[key] += size;
  live_bytes += size;
  if (live_bytes > peak_bytes) {
    peak_bytes = live_bytes;
    at_peak = live_by_label;
  }
}
void kokkosp_deallocate_data(const SpaceHandle, const char*, const void* const ptr, const uint64_t) {
  const auto it = live.find(ptr);
  if (it == live.end()) return;
  live_bytes -= it->second.second;
  if ((live_by_label[it->second.first] -= it->second.second) == 0) live_by_label.erase(it->second.first);
  live.erase(it);
}
void kokkosp_begin_parallel_for(const char* name, uint32_t, uint64_t* id) { begin(name, id); }
void kokkosp_end_parallel_for(uint64_t id) { end(id); }
void kokkosp_begin_parallel_reduce(const char* name, uint32_t, uint64_t* id) { begin(name, id); }
void kokkosp_end_parallel_reduce(uint64_t id) { end(id); }
void kokkosp_begin_parallel_scan(const char* name, uint32_t, uint64_t* id) { begin(name, id); }
void kokkosp_end_parallel_scan(uint64_t id) { end(id); }
}
