// Run-directory lock (see run_dir_lock.hpp). The holder removes the lock file
// on its way out; a process that was waiting on the removed file's lock sees
// that the path no longer names the file it locked and tries again, so two
// processes never both believe they hold the directory.
#include "run_dir_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <vector>

#include "../scene/scene.hpp"

namespace tumbler {
namespace fs = std::filesystem;
namespace {

std::string host_name() {
  char h[256] = {0};
  if (gethostname(h, sizeof h - 1) != 0) return "an unknown host";
  return h;
}

// The holder's "pid N on host H", as it wrote it (empty when it had not yet).
std::string holder_of(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) return "";
  char buf[512] = {0};
  const ssize_t n = ::read(fd, buf, sizeof buf - 1);
  ::close(fd);
  std::string s = n > 0 ? std::string(buf, std::size_t(n)) : "";
  while (!s.empty() && (s.back() == '\n' || s.back() == '\0')) s.pop_back();
  return s;
}

// Rank 0's attempt: the locked descriptor, or -1 with `why` (in use) or
// `error` (cannot create or write the directory) set.
int try_lock(const std::string& dir, bool create, std::string& path, std::string& why, std::string& error) {
  std::error_code ec;
  if (create) fs::create_directories(dir, ec);
  if (ec) {
    error = ec.message();
    return -1;
  }
  path = (fs::path(dir) / kLockFileName).string();
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
    if (fd < 0) {
      error = std::strerror(errno);
      return -1;
    }
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      ::close(fd);
      if (err != EWOULDBLOCK) {
        error = std::string("cannot lock ") + path + ": " + std::strerror(err);
        return -1;
      }
      const std::string holder = holder_of(path);
      why = holder.empty() ? "another tumbler (it is starting; its pid is not written yet)" : "another tumbler (" + holder + ")";
      return -1;
    }
    // the file locked must still be the one the path names (its holder may
    // have removed it meanwhile): else start again on the new one
    struct stat mine {}, named {};
    if (::fstat(fd, &mine) == 0 && ::stat(path.c_str(), &named) == 0 && mine.st_dev == named.st_dev &&
        mine.st_ino == named.st_ino) {
      const std::string me = "pid " + std::to_string(::getpid()) + " on host " + host_name() + "\n";
      // best effort: the lock holds without the note (a full disk may refuse it)
      if (::ftruncate(fd, 0) == 0 && ::pwrite(fd, me.data(), me.size(), 0) < 0) {}
      return fd;
    }
    ::close(fd);
  }
  error = "the lock file " + path + " keeps changing";
  return -1;
}

}  // namespace

RunDirLock::RunDirLock(const std::string& dir, bool create, MPI_Comm comm) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  std::string why, error;
  if (rank == 0) fd_ = try_lock(dir, create, path_, why, error);
  // rank 0's verdict for all: 0 held, 1 in use, 2 cannot write
  int verdict = rank == 0 ? (fd_ >= 0 ? 0 : !why.empty() ? 1 : 2) : 0;
  MPI_Bcast(&verdict, 1, MPI_INT, 0, comm);
  held_ = verdict == 0;
  if (held_) return;
  const std::string shown = dir.size() > 120 ? dir.substr(0, 120) + "..." : dir;
  if (verdict == 1)
    throw RunDirInUse(shown + " is in use by " + (rank == 0 ? why : std::string("another tumbler (see rank 0)")) +
                      ", which writes it: wait for that run to end, stop it (SIGUSR1 to its pid: it writes a "
                      "checkpoint and exits), or choose another --out");
  throw SceneError("--out " + shown + ": cannot create or write this directory (" +
                   (rank == 0 ? error : std::string("see rank 0")) + "); choose another --out");
}

RunDirLock::RunDirLock(RunDirLock&& o) noexcept : path_(std::move(o.path_)), fd_(o.fd_), held_(o.held_) {
  o.fd_ = -1;
  o.held_ = false;
}

RunDirLock& RunDirLock::operator=(RunDirLock&& o) noexcept {
  if (this != &o) {
    release();
    path_ = std::move(o.path_);
    fd_ = o.fd_;
    held_ = o.held_;
    o.fd_ = -1;
    o.held_ = false;
  }
  return *this;
}

RunDirLock::~RunDirLock() { release(); }

void RunDirLock::release() noexcept {
  held_ = false;
  if (fd_ < 0) return;
  // while still holding it (see the file's comment), and only if the path
  // still names the file locked (a user may have removed it by hand)
  struct stat mine {}, named {};
  if (::fstat(fd_, &mine) == 0 && ::stat(path_.c_str(), &named) == 0 && mine.st_dev == named.st_dev &&
      mine.st_ino == named.st_ino)
    ::unlink(path_.c_str());
  ::close(fd_);
  fd_ = -1;
}

}  // namespace tumbler
