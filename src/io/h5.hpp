// Thin RAII layer over the HDF5 C API: files, groups, whole datasets of
// double/int/int64, extendible 1D and 2D series, string and number attributes.
// Every failure raises H5Error with the file and object named.
#pragma once
#include <hdf5.h>
#include <mpi.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace tumbler::h5 {

struct H5Error : std::runtime_error {
  // `reason`: the system's error text behind the failure when HDF5 reports
  // one (a full disk: "No space left on device"), else empty
  explicit H5Error(const std::string& what, std::string reason = "")
      : std::runtime_error(reason.empty() ? what : what + " (" + reason + ")"), operation(what),
        reason(std::move(reason)) {}
  std::string operation, reason;
};

// A close that failed (a file whose last flush hit a full disk) leaves HDF5
// holding an object it can no longer close: HDF5's own clean-up at exit would
// crash on it, so the library is shut down by finish() and only when no close
// failed (the kernel releases the rest at exit).
void note_close(herr_t result);
void finish();

class Handle {
 public:
  Handle() = default;
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  Handle& operator=(Handle&& o) noexcept { reset(); id_ = o.id_; close_ = o.close_; o.id_ = -1; return *this; }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { reset(); }
  void reset() {
    if (id_ >= 0 && close_) note_close(close_(id_));
    id_ = -1;
  }
  hid_t release() { const hid_t id = id_; id_ = -1; return id; }  // the caller closes it
  hid_t id() const { return id_; }
  bool valid() const { return id_ >= 0; }

 private:
  hid_t id_ = -1;
  herr_t (*close_)(hid_t) = nullptr;
};

Handle create_file(const std::string& path);              // truncates
// Close now and say whether that worked (a flush at close may hit a full disk).
void close_file(Handle& file, const std::string& path);
// Flush a file's cached data and metadata to the operating system.
void flush_file(const Handle& file, const std::string& path);
Handle open_file(const std::string& path, bool writable);
// Parallel HDF5 (MPI-IO) when comm has several ranks; collective calls.
Handle create_file(const std::string& path, MPI_Comm comm);
Handle open_file(const std::string& path, bool writable, MPI_Comm comm);

// Each rank writes its `local` rows (width values each) into one dataset of
// all ranks' rows in rank order; collective. Returns this rank's first row.
template <class T>
hsize_t write_distributed(hid_t parent, const std::string& name, const std::vector<T>& local, hsize_t width,
                          MPI_Comm comm);
Handle create_group(hid_t parent, const std::string& name);
Handle open_group(hid_t parent, const std::string& name);
bool exists(hid_t parent, const std::string& path);

// Whole datasets; dims = {n} or {n, 3}.
// (in a parallel file every rank calls; only `writer` writes the data)
void write(hid_t parent, const std::string& name, const std::vector<double>& data, std::vector<hsize_t> dims,
           bool writer = true);
void write(hid_t parent, const std::string& name, const std::vector<int>& data, std::vector<hsize_t> dims);
void write(hid_t parent, const std::string& name, const std::vector<std::int64_t>& data, std::vector<hsize_t> dims);
std::vector<double> read_doubles(hid_t parent, const std::string& name);
std::vector<int> read_ints(hid_t parent, const std::string& name);
std::vector<std::int64_t> read_int64s(hid_t parent, const std::string& name);

// Extendible row series: each append adds one row of `width` values.
// (collective in a parallel file: every rank calls, only `writer` writes data)
void append_row(hid_t parent, const std::string& name, const std::vector<double>& row, bool writer = true);

void set_attr(hid_t obj, const std::string& name, const std::string& value);
void set_attr(hid_t obj, const std::string& name, double value);
void set_attr(hid_t obj, const std::string& name, std::int64_t value);
void set_attr_on(hid_t parent, const std::string& object, const std::string& name, const std::string& value);
std::string get_attr_string(hid_t obj, const std::string& name);
double get_attr_double(hid_t obj, const std::string& name);
std::int64_t get_attr_int(hid_t obj, const std::string& name);

}  // namespace tumbler::h5
