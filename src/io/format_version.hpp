// The layout versions of tumbler's files (docs/output.md, "Format versions").
// Every checkpoint and tumbler.h5 carries `format_version` and the writing
// `tumbler_version` as root attributes; a file without them was written
// before they existed and is version 1. A reader takes every version up to
// its own and refuses a newer one, naming both.
#pragma once
#include <hdf5.h>

#include <cstdint>
#include <string>

#include "checkpoint.hpp"
#include "h5.hpp"

namespace tumbler {

inline constexpr std::int64_t kCheckpointFormat = 1;  // the layout checkpoint.cpp writes and reads
inline constexpr std::int64_t kRunOutputFormat = 1;   // the layout of tumbler.h5 (run_output.hpp)

// A file of a newer layout than this tumbler reads (exit 2).
struct FormatVersionError : CheckpointError {
  using CheckpointError::CheckpointError;
};

// Stamp `file` with `version` and this tumbler's version.
inline void set_format_version(hid_t file, std::int64_t version) {
  h5::set_attr(file, "format_version", version);
  h5::set_attr(file, "tumbler_version", std::string(TUMBLER_VERSION));
}

// The file's layout version (1 when it has none); throws FormatVersionError
// for one newer than `newest`, CheckpointError for one that cannot be.
inline std::int64_t check_format_version(hid_t file, const std::string& path, const char* kind,
                                         std::int64_t newest) {
  if (H5Aexists(file, "format_version") <= 0) return 1;
  const std::int64_t v = h5::get_attr_int(file, "format_version");
  if (v < 1) throw CheckpointError(path + ": format version " + std::to_string(v) + " (the file is corrupt)");
  if (v <= newest) return v;
  const std::string by = H5Aexists(file, "tumbler_version") > 0 ? h5::get_attr_string(file, "tumbler_version") : "?";
  throw FormatVersionError(path + ": " + kind + " format version " + std::to_string(v) + ", written by tumbler " + by +
                           "; this tumbler (" + TUMBLER_VERSION + ") reads " + kind + " format versions up to " +
                           std::to_string(newest) + ": use tumbler " + by + " or newer for this file");
}

}  // namespace tumbler
