// What one kernel costs at the demo's size: an empty parallel_for (the
// backend's launch and join), and a half-kick + drift over n particles as
// a parallel_for and, like integrate::first_half, with a max reduction.
// Shows whether a second OpenMP thread pays for a small kernel:
//
//   OMP_NUM_THREADS=1 build/tumbler_launch_cost [n] [repeats]
//   OMP_NUM_THREADS=2 build/tumbler_launch_cost [n] [repeats]
//
// Prints microseconds per kernel (mean over the repeats).
#include <Kokkos_Core.hpp>
#include <cstdio>
#include <cstdlib>

int main(int argc, char** argv) {
  Kokkos::initialize(argc, argv);
  {
    const int n = argc > 1 ? std::atoi(argv[1]) : 3415;
    const int repeats = argc > 2 ? std::atoi(argv[2]) : 20000;
    if (n < 1 || repeats < 1) {
      std::fprintf(stderr, "usage: %s [n > 0] [repeats > 0]\n", argv[0]);
      Kokkos::finalize();
      return 2;
    }
    Kokkos::View<double* [3]> x("x", n), v("v", n), f("f", n);
    Kokkos::View<double*> m("m", n);
    Kokkos::deep_copy(m, 1.0);
    const double dt = 1e-6;
    // (plain loops, no host lambda around the kernels: CUDA's extended
    // lambdas may not sit inside another lambda)
    Kokkos::fence();
    Kokkos::Timer timer;
    for (int r = 0; r < repeats; ++r) Kokkos::parallel_for("empty", n, KOKKOS_LAMBDA(int) {});
    Kokkos::fence();
    const double empty = timer.seconds() / repeats * 1e6;
    timer.reset();
    for (int r = 0; r < repeats; ++r)
      Kokkos::parallel_for("kick_drift", n, KOKKOS_LAMBDA(int i) {
        const double k = dt / m(i);
        for (int d = 0; d < 3; ++d) { v(i, d) += k * f(i, d); x(i, d) += dt * v(i, d); }
      });
    Kokkos::fence();
    const double kick = timer.seconds() / repeats * 1e6;
    double sink = 0;
    timer.reset();
    for (int r = 0; r < repeats; ++r) {
      double out = 0;
      Kokkos::parallel_reduce("kick_drift_max", n, KOKKOS_LAMBDA(int i, double& acc) {
        const double k = dt / m(i);
        double s = 0;
        for (int d = 0; d < 3; ++d) { v(i, d) += k * f(i, d); x(i, d) += dt * v(i, d); s += x(i, d) * x(i, d); }
        if (s > acc) acc = s;
      }, Kokkos::Max<double>(out));
      sink += out;
    }
    const double kick_max = timer.seconds() / repeats * 1e6;
    std::printf("%s, concurrency %d, n = %d, %d repeats%s\n\n", Kokkos::DefaultExecutionSpace::name(),
                Kokkos::DefaultExecutionSpace::concurrency(), n, repeats, sink == 1.5 ? " " : "");
    std::printf("| kernel | us per call |\n|---|---|\n");
    std::printf("| empty parallel_for | %.2f |\n", empty);
    std::printf("| half kick + drift | %.2f |\n", kick);
    std::printf("| half kick + drift with a max reduction | %.2f |\n", kick_max);
  }
  Kokkos::finalize();
  return 0;
}
