/* A full disk for the tests (tests/cli/full_disk.sh): preloaded with
 * LD_PRELOAD, it lets a process write TUMBLER_DISK_BYTES bytes into the
 * regular files under the directory TUMBLER_DISK_DIR (an absolute path; the
 * "disk") and fails every write after that with ENOSPC, the way a full file
 * system does: the write that crosses the limit is cut short, the next one
 * fails. Other files (MPI's session files, a redirected stdout) are left
 * alone. Overwrites count as new bytes. HDF5's sec2 driver writes with
 * pwrite, std::ofstream with write and writev. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <fcntl.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/uio.h>
#include <unistd.h>

static atomic_llong used;

static long long capacity(void) {
  static long long cap = -2;
  if (cap == -2) {
    const char* s = getenv("TUMBLER_DISK_BYTES");
    cap = s ? atoll(s) : -1;
  }
  return cap;
}

static int on_disk(int fd) {
  const char* dir = getenv("TUMBLER_DISK_DIR");
  if (!dir || !*dir) return 0;
  char link[64], path[4096];
  snprintf(link, sizeof link, "/proc/self/fd/%d", fd);
  const ssize_t n = readlink(link, path, sizeof path - 1);
  if (n <= 0) return 0;
  path[n] = 0;
  const size_t k = strlen(dir);
  return strncmp(path, dir, k) == 0 && (path[k] == '/' || path[k] == 0);
}

/* How many of `want` bytes fit on the "disk" (0 and errno = ENOSPC when none). */
static long long room(int fd, long long want) {
  struct stat st;
  if (want <= 0 || fd <= 2 || capacity() < 0 || fstat(fd, &st) != 0 || !S_ISREG(st.st_mode) || !on_disk(fd)) return want;
  const long long before = atomic_fetch_add(&used, want);
  const long long left = capacity() - before;
  if (left >= want) return want;
  atomic_fetch_sub(&used, want - (left > 0 ? left : 0));
  if (left <= 0) errno = ENOSPC;
  return left > 0 ? left : 0;
}

#define REAL(name) static __typeof__(name)* real_##name; if (!real_##name) real_##name = (__typeof__(name)*)dlsym(RTLD_NEXT, #name)

ssize_t write(int fd, const void* buf, size_t n) {
  REAL(write);
  const long long k = room(fd, (long long)n);
  if (k == 0 && n > 0) return -1;
  return real_write(fd, buf, (size_t)k);
}

ssize_t pwrite(int fd, const void* buf, size_t n, off_t off) {
  REAL(pwrite);
  const long long k = room(fd, (long long)n);
  if (k == 0 && n > 0) return -1;
  return real_pwrite(fd, buf, (size_t)k, off);
}

ssize_t pwrite64(int fd, const void* buf, size_t n, off_t off) { return pwrite(fd, buf, n, off); }

static long long iov_bytes(const struct iovec* v, int cnt) {
  long long n = 0;
  for (int i = 0; i < cnt; ++i) n += (long long)v[i].iov_len;
  return n;
}

/* a vector write that does not fit fails whole (a short vector write is rare
 * enough in practice not to be worth modelling) */
ssize_t writev(int fd, const struct iovec* v, int cnt) {
  REAL(writev);
  const long long n = iov_bytes(v, cnt);
  if (n > 0 && room(fd, n) < n) { errno = ENOSPC; return -1; }
  return real_writev(fd, v, cnt);
}

ssize_t pwritev(int fd, const struct iovec* v, int cnt, off_t off) {
  REAL(pwritev);
  const long long n = iov_bytes(v, cnt);
  if (n > 0 && room(fd, n) < n) { errno = ENOSPC; return -1; }
  return real_pwritev(fd, v, cnt, off);
}

ssize_t pwritev64(int fd, const struct iovec* v, int cnt, off_t off) { return pwritev(fd, v, cnt, off); }

int fallocate(int fd, int mode, off_t off, off_t len) {
  REAL(fallocate);
  if (room(fd, (long long)len) < (long long)len) { errno = ENOSPC; return -1; }
  return real_fallocate(fd, mode, off, len);
}

int posix_fallocate(int fd, off_t off, off_t len) {
  REAL(posix_fallocate);
  if (room(fd, (long long)len) < (long long)len) return ENOSPC;
  return real_posix_fallocate(fd, off, len);
}

__attribute__((destructor)) static void report(void) {
  const char* path = getenv("TUMBLER_DISK_REPORT");
  // only a process that wrote to the disk: MPI's helper processes inherit the
  // preload and end after the program
  if (!path || !*path || atomic_load(&used) == 0) return;
  FILE* f = fopen(path, "w");
  if (!f) return;
  fprintf(f, "%lld\n", (long long)atomic_load(&used));
  fclose(f);
}
