// A write into the run directory that failed (a full disk, a quota, an I/O
// error): the run ends with exit 4 and a message naming the file, the
// system's reason and the last valid checkpoint (src/app/main.cpp).
#pragma once
#include <filesystem>
#include <stdexcept>
#include <string>

#include "h5.hpp"

namespace tumbler {

struct OutputWriteError : std::runtime_error {
  OutputWriteError(std::string file_, std::string reason_)
      : std::runtime_error(file_ + ": " + reason_), file(std::move(file_)), reason(std::move(reason_)) {}
  std::string file, reason;
  std::string context;  // where the run stood and how to continue it (the run loop fills it in)
};

// Run `write`; an HDF5 or file-system failure becomes an OutputWriteError for `file`.
template <class F>
void writing(const std::string& file, F&& write) {
  try {
    write();
  } catch (const h5::H5Error& e) {
    throw OutputWriteError(file, e.reason.empty() ? std::string(e.what()) : e.reason + " (" + e.operation + ")");
  } catch (const std::filesystem::filesystem_error& e) {
    throw OutputWriteError(file, e.code().message() + " (" + e.what() + ")");
  }
}

}  // namespace tumbler
