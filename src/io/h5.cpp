// HDF5 helpers (see h5.hpp). Errors are checked on every call; HDF5's own
// error stack printing is silenced so users get one clear message.
#include "h5.hpp"

namespace tumbler::h5 {
namespace {

std::string object_name(hid_t obj) {
  char buf[512] = {0};
  H5Iget_name(obj, buf, sizeof buf);
  char fbuf[512] = {0};
  H5Fget_name(obj, fbuf, sizeof fbuf);
  return std::string(fbuf) + ":" + buf;
}

// The system's error text in HDF5's error stack: its file drivers record a
// failed open, read or write as "... errno = 28, error message = 'No space
// left on device' ...". Empty when the failure was not the system's.
herr_t find_system_error(unsigned, const H5E_error2_t* e, void* out) {
  const std::string desc = e->desc ? e->desc : "";
  const std::string mark = "error message = '";
  const auto k = desc.find(mark);
  if (k == std::string::npos) return 0;
  const auto end = desc.find('\'', k + mark.size());
  *static_cast<std::string*>(out) = desc.substr(k + mark.size(), end == std::string::npos ? end : end - k - mark.size());
  return 1;  // the innermost is enough
}
std::string system_error() {
  std::string reason;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, find_system_error, &reason);
  return reason;
}

hid_t check(hid_t id, const std::string& what) {
  if (id < 0) throw H5Error("HDF5: " + what + " failed", system_error());
  return id;
}

struct Silence {
  Silence() {
    H5dont_atexit();  // before any other HDF5 call: see finish()
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
};
const Silence silence;
bool g_close_failed = false;

template <class T>
hid_t mem_type();
template <> hid_t mem_type<double>() { return H5T_NATIVE_DOUBLE; }
template <> hid_t mem_type<int>() { return H5T_NATIVE_INT; }
template <> hid_t mem_type<std::int64_t>() { return H5T_NATIVE_INT64; }

template <class T>
void write_any(hid_t parent, const std::string& name, const std::vector<T>& data, std::vector<hsize_t> dims,
               bool writer = true) {
  Handle space(check(H5Screate_simple(int(dims.size()), dims.data(), nullptr), "dataspace for " + name), H5Sclose);
  if (H5Lexists(parent, name.c_str(), H5P_DEFAULT) > 0) H5Ldelete(parent, name.c_str(), H5P_DEFAULT);
  Handle ds(check(H5Dcreate2(parent, name.c_str(), mem_type<T>(), space.id(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                  "create dataset " + object_name(parent) + "/" + name),
            H5Dclose);
  if (!writer) {  // a parallel file: the dataset is created by all, written by one
    H5Sselect_none(space.id());
    if (H5Dwrite(ds.id(), mem_type<T>(), space.id(), space.id(), H5P_DEFAULT, nullptr) < 0)
      throw H5Error("HDF5: write " + name + " failed", system_error());
    return;
  }
  if (!data.empty() && H5Dwrite(ds.id(), mem_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) < 0)
    throw H5Error("HDF5: write " + name + " failed", system_error());
}

template <class T>
std::vector<T> read_any(hid_t parent, const std::string& name) {
  Handle ds(check(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), "open dataset " + object_name(parent) + "/" + name),
            H5Dclose);
  Handle space(check(H5Dget_space(ds.id()), "dataspace of " + name), H5Sclose);
  const hssize_t n = H5Sget_simple_extent_npoints(space.id());
  // a corrupt header can claim more values than the file holds: check before allocating
  Handle ftype(check(H5Dget_type(ds.id()), "type of " + name), H5Tclose);
  const double claimed = double(n) * double(H5Tget_size(ftype.id()));
  if (n > 0 && double(H5Dget_storage_size(ds.id())) < claimed)
    throw H5Error("HDF5: " + object_name(parent) + "/" + name + " claims " + std::to_string(n) + " values but stores " +
                  std::to_string(H5Dget_storage_size(ds.id())) + " bytes (corrupt or truncated)");
  std::vector<T> out(std::size_t(n < 0 ? 0 : n));
  if (n > 0 && H5Dread(ds.id(), mem_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    throw H5Error("HDF5: read " + object_name(parent) + "/" + name + " failed");
  return out;
}

}  // namespace

void note_close(herr_t result) {
  if (result < 0) g_close_failed = true;
}
void finish() {
  if (!g_close_failed) H5close();
}

void close_file(Handle& file, const std::string& path) {
  const hid_t id = file.release();  // whatever happens: HDF5 is never asked to close it twice
  if (id < 0) return;
  const herr_t r = H5Fclose(id);
  note_close(r);
  if (r < 0) throw H5Error("HDF5: close " + path + " failed", system_error());
}
void flush_file(const Handle& file, const std::string& path) {
  if (H5Fflush(file.id(), H5F_SCOPE_GLOBAL) < 0) throw H5Error("HDF5: flush " + path + " failed", system_error());
}

Handle create_file(const std::string& path) {
  return Handle(check(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), "create " + path), H5Fclose);
}
Handle open_file(const std::string& path, bool writable) {
  return Handle(check(H5Fopen(path.c_str(), writable ? H5F_ACC_RDWR : H5F_ACC_RDONLY, H5P_DEFAULT), "open " + path),
                H5Fclose);
}
namespace {
bool parallel(MPI_Comm comm) {
  int size = 1;
  MPI_Comm_size(comm, &size);
  return size > 1;
}
Handle mpio_plist(MPI_Comm comm) {
  Handle fapl(check(H5Pcreate(H5P_FILE_ACCESS), "file access list"), H5Pclose);
  if (H5Pset_fapl_mpio(fapl.id(), comm, MPI_INFO_NULL) < 0) throw H5Error("HDF5: this HDF5 has no MPI-IO driver");
  return fapl;
}
}  // namespace

Handle create_file(const std::string& path, MPI_Comm comm) {
  if (!parallel(comm)) return create_file(path);
  Handle fapl = mpio_plist(comm);
  return Handle(check(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.id()), "create " + path), H5Fclose);
}
Handle open_file(const std::string& path, bool writable, MPI_Comm comm) {
  if (!parallel(comm)) return open_file(path, writable);
  Handle fapl = mpio_plist(comm);
  return Handle(check(H5Fopen(path.c_str(), writable ? H5F_ACC_RDWR : H5F_ACC_RDONLY, fapl.id()), "open " + path),
                H5Fclose);
}

template <class T>
hsize_t write_distributed(hid_t parent, const std::string& name, const std::vector<T>& local, hsize_t width,
                          MPI_Comm comm) {
  unsigned long long rows = width ? local.size() / width : 0, before = 0, total = 0;
  MPI_Exscan(&rows, &before, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm);
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  if (rank == 0) before = 0;
  MPI_Allreduce(&rows, &total, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm);
  const bool two_d = width > 1;
  hsize_t dims[2] = {hsize_t(total), width};
  Handle space(check(H5Screate_simple(two_d ? 2 : 1, dims, nullptr), "dataspace for " + name), H5Sclose);
  Handle ds(check(H5Dcreate2(parent, name.c_str(), mem_type<T>(), space.id(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                  "create dataset " + name),
            H5Dclose);
  hsize_t start[2] = {hsize_t(before), 0}, count[2] = {hsize_t(rows), width};
  Handle fspace(check(H5Dget_space(ds.id()), "space " + name), H5Sclose);
  Handle mspace(check(H5Screate_simple(two_d ? 2 : 1, count, nullptr), "mspace " + name), H5Sclose);
  if (rows > 0) H5Sselect_hyperslab(fspace.id(), H5S_SELECT_SET, start, nullptr, count, nullptr);
  else { H5Sselect_none(fspace.id()); H5Sselect_none(mspace.id()); }
  Handle xfer(check(H5Pcreate(H5P_DATASET_XFER), "transfer list"), H5Pclose);
  if (parallel(comm)) H5Pset_dxpl_mpio(xfer.id(), H5FD_MPIO_COLLECTIVE);
  // nothing anywhere (no contact yet in a falling bed): the empty dataset is
  // the whole record, and every rank skips the write alike (total is global)
  if (total == 0) return 0;
  const T dummy{};  // a rank with no rows still joins the collective write; HDF5 wants a buffer
  if (H5Dwrite(ds.id(), mem_type<T>(), mspace.id(), fspace.id(), xfer.id(), local.empty() ? &dummy : local.data()) < 0)
    throw H5Error("HDF5: collective write of " + name + " failed", system_error());
  return hsize_t(before);
}
template hsize_t write_distributed<double>(hid_t, const std::string&, const std::vector<double>&, hsize_t, MPI_Comm);
template hsize_t write_distributed<int>(hid_t, const std::string&, const std::vector<int>&, hsize_t, MPI_Comm);
template hsize_t write_distributed<std::int64_t>(hid_t, const std::string&, const std::vector<std::int64_t>&, hsize_t,
                                                 MPI_Comm);

Handle create_group(hid_t parent, const std::string& name) {
  return Handle(check(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "create group " + name),
                H5Gclose);
}
Handle open_group(hid_t parent, const std::string& name) {
  return Handle(check(H5Gopen2(parent, name.c_str(), H5P_DEFAULT), "open group " + name), H5Gclose);
}
bool exists(hid_t parent, const std::string& path) { return H5Lexists(parent, path.c_str(), H5P_DEFAULT) > 0; }

void write(hid_t p, const std::string& n, const std::vector<double>& d, std::vector<hsize_t> dims, bool writer) {
  write_any(p, n, d, dims, writer);
}
void write(hid_t p, const std::string& n, const std::vector<int>& d, std::vector<hsize_t> dims) { write_any(p, n, d, dims); }
void write(hid_t p, const std::string& n, const std::vector<std::int64_t>& d, std::vector<hsize_t> dims) { write_any(p, n, d, dims); }
std::vector<double> read_doubles(hid_t p, const std::string& n) { return read_any<double>(p, n); }
std::vector<int> read_ints(hid_t p, const std::string& n) { return read_any<int>(p, n); }
std::vector<std::int64_t> read_int64s(hid_t p, const std::string& n) { return read_any<std::int64_t>(p, n); }

void append_row(hid_t parent, const std::string& name, const std::vector<double>& row, bool writer) {
  const hsize_t width = row.size();
  const bool is_1d = width == 1;
  Handle ds;
  if (!exists(parent, name)) {
    hsize_t dims[2] = {0, width}, maxdims[2] = {H5S_UNLIMITED, width}, chunk[2] = {256, width};
    Handle space(check(H5Screate_simple(is_1d ? 1 : 2, dims, maxdims), "dataspace " + name), H5Sclose);
    Handle plist(check(H5Pcreate(H5P_DATASET_CREATE), "plist"), H5Pclose);
    H5Pset_chunk(plist.id(), is_1d ? 1 : 2, chunk);
    ds = Handle(check(H5Dcreate2(parent, name.c_str(), H5T_NATIVE_DOUBLE, space.id(), H5P_DEFAULT, plist.id(), H5P_DEFAULT),
                      "create series " + name),
                H5Dclose);
  } else {
    ds = Handle(check(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), "open series " + name), H5Dclose);
  }
  Handle space(check(H5Dget_space(ds.id()), "space " + name), H5Sclose);
  hsize_t cur[2] = {0, width};
  H5Sget_simple_extent_dims(space.id(), cur, nullptr);
  hsize_t next[2] = {cur[0] + 1, width};
  check(H5Dset_extent(ds.id(), next), "extend " + name);
  Handle fspace(check(H5Dget_space(ds.id()), "space " + name), H5Sclose);
  hsize_t start[2] = {cur[0], 0}, count[2] = {1, width};
  H5Sselect_hyperslab(fspace.id(), H5S_SELECT_SET, start, nullptr, count, nullptr);
  Handle mspace(check(H5Screate_simple(is_1d ? 1 : 2, count, nullptr), "mspace"), H5Sclose);
  if (!writer) { H5Sselect_none(fspace.id()); H5Sselect_none(mspace.id()); }
  if (H5Dwrite(ds.id(), H5T_NATIVE_DOUBLE, mspace.id(), fspace.id(), H5P_DEFAULT, row.data()) < 0)
    throw H5Error("HDF5: append to " + name + " failed", system_error());
}

void set_attr(hid_t obj, const std::string& name, const std::string& value) {
  // variable-length UTF-8: h5py reads it as str
  Handle type(check(H5Tcopy(H5T_C_S1), "string type"), H5Tclose);
  H5Tset_size(type.id(), H5T_VARIABLE);
  H5Tset_cset(type.id(), H5T_CSET_UTF8);
  Handle space(check(H5Screate(H5S_SCALAR), "scalar"), H5Sclose);
  if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
  Handle a(check(H5Acreate2(obj, name.c_str(), type.id(), space.id(), H5P_DEFAULT, H5P_DEFAULT), "attribute " + name), H5Aclose);
  const char* ptr = value.c_str();
  if (H5Awrite(a.id(), type.id(), &ptr) < 0) throw H5Error("HDF5: write attribute " + name + " failed", system_error());
}
template <class T>
void set_num_attr(hid_t obj, const std::string& name, T value, hid_t type) {
  Handle space(check(H5Screate(H5S_SCALAR), "scalar"), H5Sclose);
  if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
  Handle a(check(H5Acreate2(obj, name.c_str(), type, space.id(), H5P_DEFAULT, H5P_DEFAULT), "attribute " + name), H5Aclose);
  if (H5Awrite(a.id(), type, &value) < 0) throw H5Error("HDF5: write attribute " + name + " failed", system_error());
}
void set_attr(hid_t obj, const std::string& name, double value) { set_num_attr(obj, name, value, H5T_NATIVE_DOUBLE); }
void set_attr(hid_t obj, const std::string& name, std::int64_t value) { set_num_attr(obj, name, value, H5T_NATIVE_INT64); }
void set_attr_on(hid_t parent, const std::string& object, const std::string& name, const std::string& value) {
  Handle o(check(H5Oopen(parent, object.c_str(), H5P_DEFAULT), "open " + object), H5Oclose);
  set_attr(o.id(), name, value);
}

std::string get_attr_string(hid_t obj, const std::string& name) {
  Handle a(check(H5Aopen(obj, name.c_str(), H5P_DEFAULT), "attribute " + name), H5Aclose);
  Handle type(check(H5Aget_type(a.id()), "type of " + name), H5Tclose);
  if (H5Tis_variable_str(type.id()) > 0) {
    Handle mtype(check(H5Tcopy(H5T_C_S1), "string"), H5Tclose);
    H5Tset_size(mtype.id(), H5T_VARIABLE);
    H5Tset_cset(mtype.id(), H5T_CSET_UTF8);
    char* ptr = nullptr;
    if (H5Aread(a.id(), mtype.id(), &ptr) < 0) throw H5Error("HDF5: read attribute " + name + " failed");
    std::string s = ptr ? ptr : "";
    H5free_memory(ptr);
    return s;
  }
  const std::size_t n = H5Tget_size(type.id());
  std::string s(n, '\0');
  Handle mtype(check(H5Tcopy(H5T_C_S1), "string"), H5Tclose);
  H5Tset_size(mtype.id(), n);
  if (H5Aread(a.id(), mtype.id(), s.data()) < 0) throw H5Error("HDF5: read attribute " + name + " failed");
  while (!s.empty() && s.back() == '\0') s.pop_back();
  return s;
}
double get_attr_double(hid_t obj, const std::string& name) {
  Handle a(check(H5Aopen(obj, name.c_str(), H5P_DEFAULT), "attribute " + name), H5Aclose);
  double v = 0;
  if (H5Aread(a.id(), H5T_NATIVE_DOUBLE, &v) < 0) throw H5Error("HDF5: read attribute " + name + " failed");
  return v;
}
std::int64_t get_attr_int(hid_t obj, const std::string& name) {
  Handle a(check(H5Aopen(obj, name.c_str(), H5P_DEFAULT), "attribute " + name), H5Aclose);
  std::int64_t v = 0;
  if (H5Aread(a.id(), H5T_NATIVE_INT64, &v) < 0) throw H5Error("HDF5: read attribute " + name + " failed");
  return v;
}

}  // namespace tumbler::h5
