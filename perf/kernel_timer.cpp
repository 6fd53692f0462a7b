// Per-kernel wall times of any Kokkos program, through Kokkos' profiling
// hooks (the C interface Kokkos Tools use; no Kokkos Tools package is in
// Debian). Kokkos fences around every kernel when a tool is loaded, so each
// time is the kernel's own. Built with tumbler as build/libtumbler_kernel_timer.so:
//
//   KOKKOS_PROFILE_LIBRARY=build/libtumbler_kernel_timer.so build/tumbler run ...
//
// (Kokkos 4 also reads KOKKOS_TOOLS_LIBS.) At exit it prints, to stderr, one
// line per kernel above 0.2 % of the total: seconds, share, calls, name.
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
  double seconds = 0;
  long calls = 0;
};
std::map<std::string, Total> totals;
std::unordered_map<uint64_t, std::pair<std::string, Clock::time_point>> running;
uint64_t next_id = 1;

void begin(const char* name, uint64_t* id) {
  *id = next_id++;
  running[*id] = {name, Clock::now()};
}
void end(uint64_t id) {
  const auto it = running.find(id);
  if (it == running.end()) return;
  Total& t = totals[it->second.first];
  t.seconds += std::chrono::duration<double>(Clock::now() - it->second.second).count();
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
  std::fprintf(stderr, "kernel times (s, fenced), %.3f s in all:\n", all);
  for (const auto& [s, name] : rows)
    if (s > 0.002 * all) std::fprintf(stderr, "  %9.4f  %5.1f %%  %8ld calls  %s\n", s, 100 * s / all, totals[name].calls, name.c_str());
}
void kokkosp_begin_parallel_for(const char* name, uint32_t, uint64_t* id) { begin(name, id); }
void kokkosp_end_parallel_for(uint64_t id) { end(id); }
void kokkosp_begin_parallel_reduce(const char* name, uint32_t, uint64_t* id) { begin(name, id); }
void kokkosp_end_parallel_reduce(uint64_t id) { end(id); }
void kokkosp_begin_parallel_scan(const char* name, uint32_t, uint64_t* id) { begin(name, id); }
void kokkosp_end_parallel_scan(uint64_t id) { end(id); }
}
