// `tumbler run` and `tumbler check`: scene -> state -> step loop ->
// diagnostics -> output, with checkpoints, signals and progress.
#pragma once
#include <string>
#include <vector>

namespace tumbler {

struct RunOptions {
  std::string scene_path;
  std::vector<std::string> overrides;
  std::string out_dir;
  std::string restart;
  std::string from;      // a checkpoint (or run directory) whose state starts a new run of scene_path
  bool force = false;
  bool profile = false;
  long max_steps = -1;   // stop after this many steps of this invocation (tests, benchmarks)
};

int run_command(const RunOptions& opt);
int check_command(const std::string& scene_path, const std::vector<std::string>& overrides);
// Several scenes: each checked alone, then one line "check: PATH: OK" or
// "check: PATH: refused: MESSAGE" on stdout; exit 2 if any was refused.
int check_command(const std::vector<std::string>& scene_paths, const std::vector<std::string>& overrides);
// `tumbler check --resolved SCENE`: the validated scene as TOML, every key at
// the value a run uses, on stdout (one scene); exit 2 if it is refused.
int print_resolved_scene(const std::vector<std::string>& scene_paths, const std::vector<std::string>& overrides);

// Shared with `tumbler extend`: each throws SceneError naming the key or flag.
struct Scene;
void check_resources(const Scene& s, double particles);  // no particle, or more memory than this machine has
void check_output_path(const std::string& dir);          // an --out the file system refuses
void remove_tumbler_output(const std::string& dir);      // --force: tumbler's own files only
// An --out that holds files, without --force: refused, with what to do instead.
bool out_dir_occupied(const std::string& dir, bool force);
void report_occupied_out_dir(const std::string& dir, const std::string& instead);

}  // namespace tumbler
