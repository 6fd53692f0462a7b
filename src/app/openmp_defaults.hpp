// OpenMP defaults that degrade gracefully on a shared machine (measured in
// perf/results/threads.md): threads that sleep while they wait
// (OMP_WAIT_POLICY=passive) and are not bound to cores (OMP_PROC_BIND=false).
// They apply when the user sets neither OMP_PROC_BIND nor OMP_PLACES; the
// wait policy also needs OMP_WAIT_POLICY and GOMP_SPINCOUNT unset. A value
// the user sets always wins.
#pragma once

#include <string>

namespace tumbler {

// Call first in main(). libgomp reads its environment when it is loaded,
// before main, so a wait policy of tumbler's choosing needs the program
// started again with it set (execv of itself, once; not under valgrind,
// which would not follow). Binding needs no restart: libgomp's own default
// is already unbound, and saying so keeps Kokkos from warning about it.
void apply_openmp_defaults(char** argv);

// One line for `tumbler info`: the policy and binding in effect, and who set them.
std::string openmp_settings();

}  // namespace tumbler
