// tumbler command line: run, check, extend, info. Kokkos flags
// (--kokkos-threads=N or --kokkos-num-threads=N, --kokkos-device-id=N, ...)
// are consumed by Kokkos::initialize first.
#include <CLI/CLI.hpp>
#include <Kokkos_Core.hpp>
#include <mpi.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <exception>
#include <new>
#include <string>
#include <thread>
#include <typeinfo>
#include <vector>

#include "../io/checkpoint.hpp"
#include "../io/format_version.hpp"
#include "../io/h5.hpp"
#include "../io/output_error.hpp"
#include "../io/run_dir_lock.hpp"
#include "../scene/scene.hpp"
#include "extend_command.hpp"
#include "info.hpp"
#include "openmp_defaults.hpp"
#include "run_command.hpp"

int main(int argc, char** argv) {
  tumbler::apply_openmp_defaults(argv);  // may start the program again, before anything else happens
  MPI_Init(&argc, &argv);
  // A thread count Kokkos cannot use is bad input (Kokkos itself crashes on
  // 100000 threads): checked here, with the flag named
  const long max_threads = 8L * std::max(1u, std::thread::hardware_concurrency());
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    for (const std::string flag : {"--kokkos-threads=", "--kokkos-num-threads="}) {
      if (a.rfind(flag, 0) != 0) continue;
      const std::string v = a.substr(flag.size());
      char* end = nullptr;
      errno = 0;
      const long n = std::strtol(v.c_str(), &end, 10);
      if (v.empty() || *end != '\0' || errno != 0 || n < 1 || n > max_threads) {
        std::fprintf(stderr, "tumbler: %s: give a whole number of threads from 1 to %ld (8 per core of this machine)\n",
                     a.substr(0, 80).c_str(), max_threads);
        MPI_Finalize();
        return 2;
      }
    }
  }
  // Kokkos prints its own options for --help: keep --help for tumbler's usage
  // (Kokkos' options are behind --kokkos-help, which Kokkos consumes itself).
  // Kokkos 4 spells --kokkos-threads=N as --kokkos-num-threads=N: take either, give Kokkos its own
  std::vector<std::string> respelt(argc);
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
#if KOKKOS_VERSION >= 40000
    const std::string theirs = "--kokkos-threads", ours = "--kokkos-num-threads";
#else
    const std::string theirs = "--kokkos-num-threads", ours = "--kokkos-threads";
#endif
    if (a.rfind(theirs, 0) == 0 && (a.size() == theirs.size() || a[theirs.size()] == '=')) {
      respelt[i] = ours + a.substr(theirs.size());
      argv[i] = respelt[i].data();
    }
  }
  std::vector<char*> kokkos_args;
  for (int i = 0; i < argc; ++i)
    if (std::strcmp(argv[i], "--help") != 0 && std::strcmp(argv[i], "-h") != 0) kokkos_args.push_back(argv[i]);
  int kokkos_argc = int(kokkos_args.size());
  kokkos_args.push_back(nullptr);
  bool kokkos_help = false;
  for (int i = 0; i < argc; ++i) kokkos_help = kokkos_help || std::strcmp(argv[i], "--kokkos-help") == 0;
  try {
    Kokkos::initialize(kokkos_argc, kokkos_args.data());
  } catch (const std::exception& e) {  // e.g. a GPU build on a machine without its GPU
    if (std::strstr(e.what(), "command line argument")) {  // a Kokkos flag Kokkos refused: bad input
      std::fprintf(stderr, "tumbler: a Kokkos flag was refused: %s\n(Kokkos' options: tumbler --kokkos-help)\n", e.what());
      MPI_Finalize();
      return 2;
    }
    bool asks_info = false;
    for (int i = 1; i < argc; ++i)
      asks_info = asks_info || std::strcmp(argv[i], "info") == 0 || std::strcmp(argv[i], "--version") == 0;
    if (asks_info) std::printf("%s", tumbler::compiled_info().c_str());
    std::fprintf(stderr,
                 "tumbler: Kokkos could not start its backends: %s\n"
                 "tumbler: this build runs on %s by default and needs that device: here, use a build for "
                 "this machine (scripts/build); this one runs where the device is\n",
                 e.what(), Kokkos::DefaultExecutionSpace::name());
    MPI_Finalize();
    return 1;
  }
  if (kokkos_help) {  // Kokkos printed its options: nothing else to do
    Kokkos::finalize();
    MPI_Finalize();
    return 0;
  }
  // the options Kokkos consumed are gone from kokkos_args; tumbler parses the rest
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    const bool kept = std::find(kokkos_args.begin(), kokkos_args.begin() + kokkos_argc, argv[i]) !=
                      kokkos_args.begin() + kokkos_argc;
    if (kept || std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) rest.push_back(argv[i]);
  }
  argc = int(rest.size());
  rest.push_back(nullptr);
  argv = rest.data();
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  int rc = 0;
  {
    CLI::App app{"tumbler: DEM simulation of rotating tumblers on Kokkos\n"
                 "Kokkos' own options (--kokkos-threads=N, ...): tumbler --kokkos-help"};
    app.set_version_flag("--version", [] { return tumbler::build_info(); });
    app.require_subcommand(1);
    tumbler::RunOptions run;
    auto* run_cmd = app.add_subcommand("run", "run a scene (or continue one with --restart)");
    run_cmd->add_option("scene", run.scene_path, "scene file (TOML), see inputs/README.md");
    run_cmd->add_option("--set", run.overrides, "override a scene key: --set species.large.diameter=0.004");
    run_cmd->add_option("--out", run.out_dir, "output directory (default: output.dir or runs/<scene name>)");
    run_cmd->add_option("--restart", run.restart, "checkpoint file or run directory to continue from");
    run_cmd->add_option("--from", run.from,
                        "start a new run of SCENE from this checkpoint's (or run directory's) state and time; "
                        "the time step and physics may differ, the tumbler and species may not");
    run_cmd->add_flag("--force", run.force, "overwrite an existing output directory");
    run_cmd->add_flag("--profile", run.profile, "time every pipeline stage (adds fences)");
    run_cmd->add_option("--max-steps", run.max_steps, "stop after this many steps (testing)");
    std::vector<std::string> check_scenes;
    std::vector<std::string> check_overrides;
    auto* check_cmd = app.add_subcommand("check", "validate scenes and print their derived constants");
    check_cmd->add_option("scene", check_scenes, "scene files (TOML); with several, one verdict line each")->required();
    check_cmd->add_option("--set", check_overrides, "override a scene key");
    bool check_resolved = false;
    check_cmd->add_flag("--resolved", check_resolved,
                        "print the scene as TOML with every key at the value a run uses (defaults filled in)");
    tumbler::ExtendOptions extend;
    auto* extend_cmd = app.add_subcommand("extend", "make a K times longer periodic bed of K copies of a saved one");
    extend_cmd->add_option("from", extend.from, "checkpoint file or run directory (its newest valid checkpoint)")
        ->required();
    extend_cmd->add_option("--copies", extend.copies, "copies laid end to end along the axis (at least 2)")->required();
    extend_cmd->add_option("--out", extend.out_dir, "directory for the new checkpoint")->required();
    extend_cmd->add_flag("--force", extend.force, "replace tumbler's files in a non-empty --out");
    auto* info_cmd = app.add_subcommand("info", "print versions, backends and the default execution space");
    try {
      app.parse(argc, argv);
      if (run_cmd->parsed()) {
        if (run.scene_path.empty() && run.restart.empty())
          throw CLI::ValidationError("run", "give a scene file, or --restart DIR to continue a run");
        if (!run.from.empty() && !run.restart.empty())
          throw CLI::ValidationError("--from", "--restart continues a run, --from starts a new one: give one of them");
        rc = tumbler::run_command(run);
      } else if (check_cmd->parsed()) {
        rc = check_resolved ? tumbler::print_resolved_scene(check_scenes, check_overrides)
                            : tumbler::check_command(check_scenes, check_overrides);
      } else if (extend_cmd->parsed()) {
        rc = tumbler::extend_command(extend);
      } else if (info_cmd->parsed()) {
        std::printf("%s%s", tumbler::build_info().c_str(), tumbler::openmp_settings().c_str());
      }
    } catch (const CLI::ParseError& e) {
      rc = rank == 0 ? app.exit(e) : (e.get_exit_code());
      if (rc != 0) rc = 2;  // a bad flag or value is bad input, like a bad scene key (README, exit codes)
    } catch (const tumbler::SceneError& e) {  // the same on every rank: say it once
      if (rank == 0) std::fprintf(stderr, "tumbler: scene error: %s\n", e.what());
      rc = 2;
    } catch (const tumbler::RunDirInUse& e) {
      if (rank == 0) std::fprintf(stderr, "tumbler: run directory %s\n", e.what());
      rc = 2;
    } catch (const tumbler::FormatVersionError& e) {
      if (rank == 0) std::fprintf(stderr, "tumbler: file format: %s\n", e.what());
      rc = 2;
    } catch (const tumbler::CheckpointError& e) {
      if (rank == 0) std::fprintf(stderr, "tumbler: checkpoint error: %s\n", e.what());
      rc = 2;
    } catch (const tumbler::OutputWriteError& e) {  // a full disk, a quota, an I/O error (README, exit codes)
      if (isatty(fileno(stdout))) std::printf("\n");  // after a progress line
      std::fflush(stdout);
      std::fprintf(stderr, "tumbler: cannot write %s%s: %s\n%s", e.file.c_str(),
                   size > 1 ? (" (rank " + std::to_string(rank) + ")").c_str() : "", e.reason.c_str(),
                   e.context.empty() ? "" : ("tumbler: " + e.context + "\n").c_str());
      rc = 4;
      if (size > 1) MPI_Abort(MPI_COMM_WORLD, rc);  // the other ranks may be waiting in a collective
    } catch (const std::bad_alloc&) {
      std::fprintf(stderr, "tumbler: error%s: out of memory: the system (or a limit such as ulimit -v) refused an "
                   "allocation; the run's estimate is in its header ('device memory about'): make the scene smaller "
                   "or give the run more memory\n", size > 1 ? (" on rank " + std::to_string(rank)).c_str() : "");
      rc = 1;
      if (size > 1) MPI_Abort(MPI_COMM_WORLD, rc);
    } catch (const std::exception& e) {
      const std::string what = e.what();
      std::fprintf(stderr, "tumbler: error%s: %s\n", size > 1 ? (" on rank " + std::to_string(rank)).c_str() : "",
                   what.empty() ? ("an exception of type " + std::string(typeid(e).name()) + " without a message").c_str()
                                : what.c_str());
      rc = 1;
      if (size > 1) MPI_Abort(MPI_COMM_WORLD, rc);  // the other ranks may be waiting in a collective
    } catch (...) {  // not a std::exception: still say so, and exit 1 rather than abort
      std::fprintf(stderr, "tumbler: error%s: an unexpected exception that is not a std::exception\n",
                   size > 1 ? (" on rank " + std::to_string(rank)).c_str() : "");
      rc = 1;
      if (size > 1) MPI_Abort(MPI_COMM_WORLD, rc);
    }
  }
  Kokkos::finalize();
  tumbler::h5::finish();  // HDF5's own clean-up, unless a close failed (h5.hpp)
  MPI_Finalize();
  return rc;
}
