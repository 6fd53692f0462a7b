// Tuning of the host pair kernel that depends on the machine, decided here
// on the host and handed to the kernels (kernels/pairs_once.hpp,
// OnceTuning): prefetching the partners' shares pays only once a step's
// pair data leave the last-level cache.
#pragma once
#include <unistd.h>

#include <cstddef>
#include <fstream>
#include <string>

#include "../../kernels/pairs_once.hpp"

namespace tumbler {

// The last-level cache one host core sees (bytes): the largest level in
// sysfs (per group of cores that share it; sysconf may report a whole
// socket's), else sysconf's, else 32 MiB. Pair data of a step larger than it
// come from memory.
inline std::size_t host_last_level_cache() {
  std::size_t best = 0;
  int best_level = 0;
  for (int index = 0; index < 8; ++index) {
    const std::string dir = "/sys/devices/system/cpu/cpu0/cache/index" + std::to_string(index) + "/";
    std::ifstream level_file(dir + "level"), size_file(dir + "size");
    int level = 0;
    std::size_t kib = 0;
    std::string unit;
    if (!(level_file >> level) || !(size_file >> kib >> unit) || unit != "K") continue;
    if (level > best_level) { best_level = level; best = kib << 10; }
  }
  if (best > 0) return best;
  for (const int name : {_SC_LEVEL3_CACHE_SIZE, _SC_LEVEL2_CACHE_SIZE}) {
    const long bytes = sysconf(name);
    if (bytes > 0) return std::size_t(bytes);
  }
  return std::size_t(32) << 20;
}

// The once strategy's tuning on this host: 256 rows ahead (256, 2048 and
// 8192 measured alike; 256 rows: 65 KB of shares) past the cache's size.
inline OnceTuning host_once_tuning() {
  static const std::size_t cache = host_last_level_cache();  // sysfs read once per process
  OnceTuning t;
  t.cache_bytes = cache;
  t.prefetch_rows = 256;
  return t;
}

}  // namespace tumbler
