// One writer per run directory: every command that writes a run directory
// (run, run --restart, run --force, extend --out) holds an exclusive flock on
// DIR/tumbler.lock for as long as it runs. The kernel drops the lock when its
// holder dies (kill -9 included), so a lock is never stale; the file holds the
// holder's pid and host, for the message a second writer gets. Readers
// (scripts/figures, analysis) do not lock.
#pragma once
#include <mpi.h>

#include <stdexcept>
#include <string>

namespace tumbler {

// Another tumbler holds the directory (exit 2).
struct RunDirInUse : std::runtime_error {
  using std::runtime_error::runtime_error;
};

inline constexpr const char* kLockFileName = "tumbler.lock";

class RunDirLock {
 public:
  RunDirLock() = default;
  // Rank 0 of `comm` takes the lock (creating `dir` first when `create`), the
  // other ranks wait for its verdict; collective. Throws RunDirInUse naming
  // the directory and the holder, or SceneError when the directory cannot be
  // created or written.
  RunDirLock(const std::string& dir, bool create, MPI_Comm comm = MPI_COMM_WORLD);
  RunDirLock(RunDirLock&& o) noexcept;
  RunDirLock& operator=(RunDirLock&& o) noexcept;
  RunDirLock(const RunDirLock&) = delete;
  RunDirLock& operator=(const RunDirLock&) = delete;
  ~RunDirLock();  // removes the lock file, then lets go of the lock
  bool held() const { return held_; }  // on every rank (only rank 0 has the file)

 private:
  void release() noexcept;
  std::string path_;
  int fd_ = -1;
  bool held_ = false;
};

}  // namespace tumbler
