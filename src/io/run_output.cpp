// Run output file and XDMF index (see run_output.hpp).
#include "run_output.hpp"

#include "format_version.hpp"
#include "output_error.hpp"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <algorithm>
#include <fstream>

namespace tumbler {
namespace fs = std::filesystem;

RunOutput::RunOutput(const std::string& dir, bool create, const Scene& scene, long n_particles, MPI_Comm comm)
    : dir_(dir), comm_(comm) {
  MPI_Comm_rank(comm, &rank_);
  h5_path_ = (fs::path(dir) / "tumbler.h5").string();
  xdmf_path_ = (fs::path(dir) / "tumbler.xdmf").string();
  writing(h5_path_, [&] { open(create, scene, n_particles); });
}

void RunOutput::open(bool create, const Scene& scene, long n_particles) {
  if (rank_ == 0) fs::create_directories(dir_);
  MPI_Barrier(comm_);
  int fresh = create || !fs::exists(h5_path_);
  MPI_Bcast(&fresh, 1, MPI_INT, 0, comm_);
  const MPI_Comm comm = comm_;
  if (fresh) {
    file_ = h5::create_file(h5_path_, comm);
    h5::set_attr(file_.id(), "scene_toml", scene.resolved_toml);
    h5::set_attr(file_.id(), "scene_source", scene.source);
    std::string names;
    int large = 0;
    for (std::size_t s = 0; s < scene.species.size(); ++s) {
      names += (s ? "," : "") + scene.species[s].name;
      if (scene.species[s].diameter > scene.species[large].diameter) large = int(s);
    }
    h5::set_attr(file_.id(), "species_names", names);
    h5::set_attr(file_.id(), "large_species", std::int64_t(large));
    h5::set_attr(file_.id(), "axis", std::string("x (cylinder axis through y = z = 0, rotation about +x)"));
    h5::set_attr(file_.id(), "gravity_direction", std::string("-z"));
    set_format_version(file_.id(), kRunOutputFormat);
    h5::set_attr(file_.id(), "n_particles", std::int64_t(n_particles));
    h5::create_group(file_.id(), "series");
    h5::create_group(file_.id(), "snapshots");
  } else {
    file_ = h5::open_file(h5_path_, true, comm);
    h5::Handle g = h5::open_group(file_.id(), "snapshots");
    H5G_info_t info;
    H5Gget_info(g.id(), &info);
    for (hsize_t k = 0; k < info.nlinks; ++k) {
      char name[64] = {0};
      H5Lget_name_by_idx(g.id(), ".", H5_INDEX_NAME, H5_ITER_INC, k, name, sizeof name, H5P_DEFAULT);
      // the step is the group's name; one whose write was cut short (a full
      // disk) lacks its attributes and counts as incomplete (rewind_to drops it)
      SnapInfo info{std::string("snapshots/") + name, 0.0, -1, std::strtol(name, nullptr, 10)};
      h5::Handle s = h5::open_group(g.id(), name);
      if (H5Aexists(s.id(), "time") > 0 && H5Aexists(s.id(), "n_particles") > 0) {
        info.time = h5::get_attr_double(s.id(), "time");
        info.n = long(h5::get_attr_int(s.id(), "n_particles"));
      }
      snaps_.push_back(info);
    }
  }
}

void RunOutput::write_fields(const FieldsResult& fields) {
  writing(h5_path_, [&] { write_fields_group(fields); });
}

void RunOutput::write_fields_group(const FieldsResult& fields) {
  if (h5::exists(file_.id(), "fields")) H5Ldelete(file_.id(), "fields", H5P_DEFAULT);
  h5::Handle g = h5::create_group(file_.id(), "fields");
  for (const auto& [name, a] : fields.arrays) {
    std::vector<hsize_t> dims(a.dims.begin(), a.dims.end());
    std::size_t count = 1;
    for (hsize_t d : dims) count *= d;
    if (count == 0) dims.assign(1, 0);
    h5::write(g.id(), name, a.data, dims, rank_ == 0);
    h5::set_attr_on(g.id(), name, "units", a.units);
  }
  for (const auto& [name, v] : fields.attrs) h5::set_attr(g.id(), name, v);
  h5::set_attr(g.id(), "frame", std::string("x axial; y_down downhill along the free surface, 0 at the chord middle; "
                                            "z_normal along the surface normal, 0 at the free surface (phi = 0.3)"));
}

RunOutput::Rewound RunOutput::rewind_to(long step) {
  Rewound dropped;
  writing(h5_path_, [&] {
    if (h5::exists(file_.id(), "series/step")) {
      h5::Handle g = h5::open_group(file_.id(), "series");
      const std::vector<double> steps = h5::read_doubles(g.id(), "step");
      hsize_t keep = 0;
      while (keep < steps.size() && steps[keep] <= double(step)) ++keep;
      H5G_info_t info;
      H5Gget_info(g.id(), &info);
      std::vector<std::string> names;
      hsize_t rows = steps.size();
      for (hsize_t k = 0; k < info.nlinks; ++k) {
        char name[256] = {0};
        H5Lget_name_by_idx(g.id(), ".", H5_INDEX_NAME, H5_ITER_INC, k, name, sizeof name, H5P_DEFAULT);
        names.push_back(name);
        h5::Handle ds(H5Dopen2(g.id(), name, H5P_DEFAULT), H5Dclose);
        h5::Handle space(H5Dget_space(ds.id()), H5Sclose);
        hsize_t dims[2] = {0, 0};
        H5Sget_simple_extent_dims(space.id(), dims, nullptr);
        rows = std::max(rows, dims[0]);
        keep = std::min(keep, dims[0]);  // a row whose write was cut short is dropped from every series
      }
      dropped.series_rows = long(rows - keep);
      for (const auto& name : names) {
        h5::Handle ds(H5Dopen2(g.id(), name.c_str(), H5P_DEFAULT), H5Dclose);
        h5::Handle space(H5Dget_space(ds.id()), H5Sclose);
        hsize_t dims[2] = {0, 0};
        const int rank = H5Sget_simple_extent_dims(space.id(), dims, nullptr);
        if (rank < 1 || dims[0] <= keep) continue;
        dims[0] = keep;
        if (H5Dset_extent(ds.id(), dims) < 0) throw h5::H5Error("HDF5: cannot shorten series/" + name);
      }
    }
    std::vector<SnapInfo> kept;
    for (const auto& s : snaps_) {
      if (s.step > step || s.n < 0) {
        H5Ldelete(file_.id(), s.group.c_str(), H5P_DEFAULT);
        ++dropped.snapshots;
      } else {
        kept.push_back(s);
      }
    }
    snaps_ = kept;
    if (dropped.snapshots > 0) write_xdmf_file();
    flush_now();
  });
  return dropped;
}

void RunOutput::append_series(const std::map<std::string, std::vector<double>>& values,
                              const std::map<std::string, std::string>& units) {
  writing(h5_path_, [&] { append_series_row(values, units); });
}

void RunOutput::append_series_row(const std::map<std::string, std::vector<double>>& values,
                                  const std::map<std::string, std::string>& units) {
  h5::Handle g = h5::open_group(file_.id(), "series");
  for (const auto& [name, row] : values) {
    const bool is_new = !h5::exists(g.id(), name);
    h5::append_row(g.id(), name, row, rank_ == 0);
    if (is_new) {
      const auto u = units.find(name);
      h5::set_attr_on(g.id(), name, "units", u == units.end() ? std::string("1") : u->second);
    }
  }
}

void RunOutput::write_snapshot(const HostParticles& p, double time, long step, double wall_angle) {
  writing(h5_path_, [&] { write_snapshot_group(p, time, step, wall_angle); });
  write_xdmf_file();
}

void RunOutput::write_snapshot_group(const HostParticles& p, double time, long step, double wall_angle) {
  char name[64];
  std::snprintf(name, sizeof name, "%012ld", step);
  h5::Handle snaps = h5::open_group(file_.id(), "snapshots");
  if (h5::exists(snaps.id(), name)) H5Ldelete(snaps.id(), name, H5P_DEFAULT);  // re-run after a restart
  h5::Handle g = h5::create_group(snaps.id(), name);
  long n_local = long(p.size()), total = n_local;
  MPI_Allreduce(&n_local, &total, 1, MPI_LONG, MPI_SUM, comm_);
  const hsize_t n = hsize_t(total);
  h5::write_distributed(g.id(), "position", p.x, 3, comm_);
  h5::write_distributed(g.id(), "velocity", p.v, 3, comm_);
  h5::write_distributed(g.id(), "angular_velocity", p.w, 3, comm_);
  h5::write_distributed(g.id(), "radius", p.radius, 1, comm_);
  h5::write_distributed(g.id(), "species", p.species, 1, comm_);
  h5::write_distributed(g.id(), "id", p.gid, 1, comm_);
  h5::set_attr_on(g.id(), "position", "units", "m");
  h5::set_attr_on(g.id(), "velocity", "units", "m/s");
  h5::set_attr_on(g.id(), "angular_velocity", "units", "rad/s");
  h5::set_attr_on(g.id(), "radius", "units", "m");
  h5::set_attr(g.id(), "time", time);
  h5::set_attr(g.id(), "step", std::int64_t(step));
  h5::set_attr(g.id(), "wall_angle", wall_angle);
  h5::set_attr(g.id(), "n_particles", std::int64_t(n));
  const std::string group = std::string("snapshots/") + name;
  std::vector<SnapInfo> kept;
  for (const auto& s : snaps_) if (s.group != group) kept.push_back(s);
  kept.push_back({group, time, long(n), step});
  snaps_ = kept;
  flush_now();
}

void RunOutput::flush() {
  writing(h5_path_, [&] { flush_now(); });
}

void RunOutput::flush_now() { h5::flush_file(file_, h5_path_); }

void RunOutput::write_xdmf_file() {
  // rank 0 writes it; every rank learns whether that worked (collective)
  std::string why;
  if (rank_ == 0) {
    try {
      write_xdmf();
    } catch (const std::exception& e) {
      why = e.what();
    }
  }
  int failed = !why.empty();
  MPI_Bcast(&failed, 1, MPI_INT, 0, comm_);
  if (failed) throw OutputWriteError(xdmf_path_, rank_ == 0 ? why : std::string("see rank 0"));
}

// A temporary file renamed into place: a write that fails leaves the last
// complete index as it was, and no empty or cut file.
void RunOutput::write_xdmf() {
  const std::string tmp = xdmf_path_ + ".tmp";
  {
    std::ofstream o(tmp);
    if (!o) throw std::runtime_error(std::string(std::strerror(errno)) + " (cannot create " + tmp + ")");
    o << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
         "  <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    const std::string h5 = "tumbler.h5";
    for (const auto& s : snaps_) {
      o << "   <Grid Name=\"" << s.group << "\" GridType=\"Uniform\">\n";
      o << "    <Time Value=\"" << s.time << "\"/>\n";
      o << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << s.n << "\"/>\n";
      o << "    <Geometry GeometryType=\"XYZ\">\n     <DataItem Dimensions=\"" << s.n
        << " 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << h5 << ":/" << s.group
        << "/position</DataItem>\n    </Geometry>\n";
      auto attr = [&](const char* name, const char* type, int width, const char* num, int prec) {
        o << "    <Attribute Name=\"" << name << "\" AttributeType=\"" << type << "\" Center=\"Node\">\n"
          << "     <DataItem Dimensions=\"" << s.n << (width == 3 ? " 3" : "") << "\" NumberType=\"" << num
          << "\" Precision=\"" << prec << "\" Format=\"HDF\">" << h5 << ":/" << s.group << "/" << name
          << "</DataItem>\n    </Attribute>\n";
      };
      attr("velocity", "Vector", 3, "Float", 8);
      attr("angular_velocity", "Vector", 3, "Float", 8);
      attr("radius", "Scalar", 1, "Float", 8);
      attr("species", "Scalar", 1, "Int", 4);
      attr("id", "Scalar", 1, "Int", 8);
      o << "   </Grid>\n";
    }
    o << "  </Grid>\n </Domain>\n</Xdmf>\n";
    o.close();
    if (!o) {
      const int err = errno;
      std::error_code ec;
      fs::remove(tmp, ec);
      throw std::runtime_error(std::string(err ? std::strerror(err) : "the write failed") + " (writing " + tmp + ")");
    }
  }
  std::error_code ec;
  fs::rename(tmp, xdmf_path_, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw std::runtime_error(ec.message() + " (renaming " + tmp + ")");
  }
}

}  // namespace tumbler
