#include "openmp_defaults.hpp"

#include <Kokkos_Core.hpp>
#include <unistd.h>

#include <cstdlib>
#include <cstring>

namespace tumbler {

#ifdef KOKKOS_ENABLE_OPENMP
namespace {
// the environment variable that marks the restarted program and lists what tumbler set
constexpr const char* kMarker = "TUMBLER_OPENMP_DEFAULTS";

bool set(const char* name) { return std::getenv(name) != nullptr; }

bool under_valgrind() {
  const char* preload = std::getenv("LD_PRELOAD");
  return preload && std::strstr(preload, "vgpreload");
}
}  // namespace
#endif

void apply_openmp_defaults(char** argv) {
#ifdef KOKKOS_ENABLE_OPENMP
  if (set(kMarker)) return;  // the restarted program, or a user who wants none of this
  // a user's binding is already in effect: libgomp has bound this thread to
  // the first place, and a restart would inherit that one core. Their wait
  // policy stays libgomp's, then, unless they set it too.
  if (set("OMP_PROC_BIND") || set("OMP_PLACES")) {
    setenv(kMarker, "none", 1);
    return;
  }
  setenv("OMP_PROC_BIND", "false", 1);
  std::string ours = "bind";
  const bool wait = !set("OMP_WAIT_POLICY") && !set("GOMP_SPINCOUNT") && !under_valgrind();
  if (wait) {
    setenv("OMP_WAIT_POLICY", "passive", 1);
    ours += ",wait";
  }
  setenv(kMarker, ours.c_str(), 1);
  if (!wait) return;
  execv("/proc/self/exe", argv);  // returns only on failure: run on with libgomp's default
  unsetenv("OMP_WAIT_POLICY");
  setenv(kMarker, "bind", 1);
#else
  (void)argv;
#endif
}

std::string openmp_settings() {
#ifdef KOKKOS_ENABLE_OPENMP
  const char* m = std::getenv(kMarker);
  const std::string ours = m ? m : "";
  auto show = [&](const char* name, const char* tag, const char* unset) {
    const char* v = std::getenv(name);
    std::string s = std::string(name) + "=" + (v ? v : unset);
    if (ours.find(tag) != std::string::npos) s += " (tumbler's default)";
    return s;
  };
  return "OpenMP: " + show("OMP_WAIT_POLICY", "wait", "(libgomp's default)") + ", " +
         show("OMP_PROC_BIND", "bind", "(unset)") + (set("GOMP_SPINCOUNT") ? std::string(", GOMP_SPINCOUNT=") + std::getenv("GOMP_SPINCOUNT") : "") +
         ", " + std::to_string(Kokkos::DefaultHostExecutionSpace::concurrency()) + " threads\n";
#else
  return "OpenMP: not in this build\n";
#endif
}

}  // namespace tumbler
