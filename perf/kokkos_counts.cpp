// What one step of tumbler asks of Kokkos: kernel launches, fences, deep
// copies (direction and bytes), allocations, and the reductions whose
// result comes back to the host. A Kokkos profiling-hook library (the C
// interface Kokkos Tools use), built as build/libtumbler_kokkos_counts.so:
//
//   KOKKOS_PROFILE_LIBRARY=build/libtumbler_kokkos_counts.so build/tumbler run ...
//   TUMBLER_COUNTS_OUT=counts.json ...      # also write the counts as JSON
//
// It follows tumbler's profile regions (src/sim/simulation.cpp):
// "tumbler::run_steps" around a stretch of steps, "tumbler::step" around
// each step in it, "tumbler::rebuild" around a neighbor rebuild. A step is a
// rebuild step when a rebuild ran inside it, otherwise a steady step; the
// first TUMBLER_COUNTS_SKIP steps (1 unless set) are left out of both. The
// rest of the events go to: setup (before the first stretch of steps), the
// ends of stretches (inside run_steps, outside its steps: the last step's
// second half kick) and the work between stretches (outputs, state checks,
// checkpoints). At exit it prints, to stderr, per kind of step the steps
// counted and the counts per step (mean, and min..max where they differ),
// with the kernels by name; and the totals of the other parts.
//
// Direction of a deep copy: from the two memory spaces' names ("Host" and
// the host-pinned spaces are the host; on the OpenMP backend every copy is
// host to host). A copy from a value (source "Scalar" or "(none)") is a fill. Every
// parallel_reduce in tumbler reduces into a host scalar, so each is counted
// as a host round trip (a synchronization on a GPU), as is each copy from
// the device to the host. The tool asks Kokkos for no global fences around
// kernels (kokkosp_request_tool_settings), so the fences counted are the
// program's own; Kokkos 3.4 does not call the fence hook (4.x does), so with
// 3.4 the fences read 0 and the report says so.
#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <unordered_map>
#include <vector>

namespace {

struct SpaceHandle {
  char name[64];
};
struct ToolSettings {  // Kokkos_Tools_ToolSettings: 256 bools, the first asks for global fencing
  bool requires_global_fencing;
  bool padding[255];
};

// the numbers kept per step (or per part), in report order
enum Field : int {
  launches, fors, reduces, scans, round_trips, fences,
  h2d, h2d_bytes, d2h, d2h_bytes, device_copies, device_bytes, host_copies, host_bytes, fills, fill_bytes,
  allocations, allocation_bytes, deallocations, n_fields
};
const char* const field_names[n_fields] = {
    "launches", "parallel_for", "parallel_reduce", "parallel_scan", "round_trips", "fences",
    "copies_host_to_device", "bytes_host_to_device", "copies_device_to_host", "bytes_device_to_host",
    "copies_device_to_device", "bytes_device_to_device", "copies_host_to_host", "bytes_host_to_host",
    "fills", "bytes_filled", "allocations", "bytes_allocated", "deallocations"};

struct Counts {
  std::array<double, n_fields> n{};
  // by name: "for|reduce|scan NAME", fences by name, copies "DIR dst <- src", allocations by label
  std::map<std::string, double> kernels, fence_names, copies, allocs;
  void add(const Counts& o) {
    for (int k = 0; k < n_fields; ++k) n[k] += o.n[k];
    using Names = std::map<std::string, double> Counts::*;
    for (const Names m : {&Counts::kernels, &Counts::fence_names, &Counts::copies, &Counts::allocs})
      for (const auto& [name, c] : o.*m) (this->*m)[name] += c;
  }
};

struct Kind {  // the steps of one kind: their sum, and each field's least and largest value in one step
  long steps = 0;
  Counts total;
  std::array<double, n_fields> lo{}, hi{};
  void add(const Counts& c) {
    for (int k = 0; k < n_fields; ++k) {
      lo[k] = steps == 0 ? c.n[k] : std::min(lo[k], c.n[k]);
      hi[k] = steps == 0 ? c.n[k] : std::max(hi[k], c.n[k]);
    }
    total.add(c);
    ++steps;
  }
};

Counts setup, stretch_ends, between, step, skipped;
Kind steady, rebuild;
long stretches = 0, n_steps = 0, skip = 1;
bool in_stretch = false, in_step = false, step_rebuilt = false, started = false;
std::vector<std::string> regions;
std::unordered_map<uint64_t, const char*> kernel_kind;  // running kernels (ids)
uint64_t next_id = 1;

Counts& current() {
  if (in_step) return step;
  if (in_stretch) return stretch_ends;
  return started ? between : setup;
}

bool host_space(const char* name) {
  return std::strcmp(name, "Host") == 0 || std::strstr(name, "HostPinned") || std::strstr(name, "HostUSM");
}

void launch(const char* kind, Field f, const char* name, uint64_t* id) {
  Counts& c = current();
  c.n[launches] += 1;
  c.n[f] += 1;
  if (f == reduces) c.n[round_trips] += 1;
  c.kernels[std::string(kind) + " " + name] += 1;
  *id = next_id++;
}

std::string json_string(const std::string& s) {
  std::string o = "\"";
  for (const char ch : s) {
    if (ch == '"' || ch == '\\') { o += '\\'; o += ch; }
    else if (static_cast<unsigned char>(ch) < 0x20) { char b[8]; std::snprintf(b, sizeof b, "\\u%04x", ch); o += b; }
    else o += ch;
  }
  return o + "\"";
}
std::string json_number(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", x);
  return b;
}
std::string json_map(const std::map<std::string, double>& m, double per) {
  std::string o = "{";
  for (const auto& [name, c] : m) o += (o.size() > 1 ? ", " : "") + json_string(name) + ": " + json_number(c / per);
  return o + "}";
}
std::string json_counts(const Counts& c, double per, const Kind* k) {
  std::string o = "{";
  for (int f = 0; f < n_fields; ++f) {
    o += std::string(f ? ", " : "") + json_string(field_names[f]) + ": ";
    if (k) o += "{\"mean\": " + json_number(c.n[f] / per) + ", \"min\": " + json_number(k->lo[f]) +
                ", \"max\": " + json_number(k->hi[f]) + "}";
    else o += json_number(c.n[f] / per);
  }
  o += ", \"kernels\": " + json_map(c.kernels, per) + ", \"fence_names\": " + json_map(c.fence_names, per) +
       ", \"copies\": " + json_map(c.copies, per) + ", \"allocation_labels\": " + json_map(c.allocs, per);
  return o + "}";
}

void print_counts(const char* title, const Counts& c, double per, const Kind* k) {
  std::fprintf(stderr, "kokkos counts: %s\n", title);
  const auto value = [&](Field f) {
    std::string s = json_number(c.n[f] / per);
    if (k && k->lo[f] != k->hi[f]) s += " (" + json_number(k->lo[f]) + ".." + json_number(k->hi[f]) + ")";
    return s;
  };
  std::fprintf(stderr, "  launches %s: for %s, reduce %s, scan %s; round trips %s; fences %s\n", value(launches).c_str(),
               value(fors).c_str(), value(reduces).c_str(), value(scans).c_str(), value(round_trips).c_str(),
               value(fences).c_str());
  std::fprintf(stderr, "  allocations %s (%s bytes), deallocations %s\n", value(allocations).c_str(),
               value(allocation_bytes).c_str(), value(deallocations).c_str());
  std::fprintf(stderr,
               "  deep copies: host->device %s (%s bytes), device->host %s (%s bytes), device->device %s (%s bytes), "
               "host->host %s (%s bytes), fills %s (%s bytes)\n",
               value(h2d).c_str(), value(h2d_bytes).c_str(), value(d2h).c_str(), value(d2h_bytes).c_str(),
               value(device_copies).c_str(), value(device_bytes).c_str(), value(host_copies).c_str(),
               value(host_bytes).c_str(), value(fills).c_str(), value(fill_bytes).c_str());
  const auto names = [&](const char* what, const std::map<std::string, double>& m) {
    for (const auto& [name, n] : m) std::fprintf(stderr, "  %8.3f  %s %s\n", n / per, what, name.c_str());
  };
  names("launch", c.kernels);
  names("fence", c.fence_names);
  names("copy", c.copies);
  names("allocation", c.allocs);
}

}  // namespace

extern "C" {
void kokkosp_request_tool_settings(const uint32_t, ToolSettings* settings) { settings->requires_global_fencing = false; }
void kokkosp_init_library(int, uint64_t, uint32_t, void*) {
  if (const char* s = std::getenv("TUMBLER_COUNTS_SKIP")) skip = std::max(0L, std::atol(s));
}

void kokkosp_push_profile_region(const char* name) {
  const std::string r = name;
  regions.push_back(r);
  if (r == "tumbler::run_steps") {
    in_stretch = started = true;
    ++stretches;
  } else if (r == "tumbler::step" && in_stretch) {
    in_step = true;
    step_rebuilt = false;
    step = Counts();
  } else if (r == "tumbler::rebuild" && in_step) {
    step_rebuilt = true;
  }
}
void kokkosp_pop_profile_region() {
  if (regions.empty()) return;
  const std::string r = regions.back();
  regions.pop_back();
  if (r == "tumbler::run_steps") {
    in_stretch = false;
  } else if (r == "tumbler::step" && in_step) {
    in_step = false;
    if (n_steps++ < skip) skipped.add(step);
    else (step_rebuilt ? rebuild : steady).add(step);
  }
}

void kokkosp_begin_parallel_for(const char* name, uint32_t, uint64_t* id) { launch("for", fors, name, id); }
void kokkosp_begin_parallel_reduce(const char* name, uint32_t, uint64_t* id) { launch("reduce", reduces, name, id); }
void kokkosp_begin_parallel_scan(const char* name, uint32_t, uint64_t* id) { launch("scan", scans, name, id); }
void kokkosp_end_parallel_for(uint64_t) {}
void kokkosp_end_parallel_reduce(uint64_t) {}
void kokkosp_end_parallel_scan(uint64_t) {}

void kokkosp_begin_fence(const char* name, uint32_t, uint64_t* id) {
  Counts& c = current();
  c.n[fences] += 1;
  c.fence_names[name] += 1;
  *id = next_id++;
}
void kokkosp_end_fence(uint64_t) {}

void kokkosp_begin_deep_copy(SpaceHandle dst_space, const char* dst_name, const void*, SpaceHandle src_space,
                             const char* src_name, const void*, uint64_t size) {
  const bool dst_host = host_space(dst_space.name), src_host = host_space(src_space.name);
  Field f = dst_host ? (src_host ? host_copies : d2h) : (src_host ? h2d : device_copies);
  const char* dir = dst_host ? (src_host ? "host->host" : "device->host") : (src_host ? "host->device" : "device->device");
  const bool from_value = std::strcmp(src_name, "Scalar") == 0 || std::strcmp(src_name, "(none)") == 0;
  if (from_value && std::strcmp(dst_name, "Scalar") != 0) { f = fills; dir = "fill"; }
  Counts& c = current();
  c.n[f] += 1;
  c.n[f + 1] += double(size);  // each count's bytes come next to it
  if (f == d2h) c.n[round_trips] += 1;
  c.copies[std::string(dir) + " " + dst_name + " <- " + src_name] += 1;
}
void kokkosp_end_deep_copy() {}

void kokkosp_allocate_data(const SpaceHandle space, const char* label, const void*, const uint64_t size) {
  Counts& c = current();
  c.n[allocations] += 1;
  c.n[allocation_bytes] += double(size);
  c.allocs[std::string(space.name) + " " + label] += 1;
}
void kokkosp_deallocate_data(const SpaceHandle, const char*, const void*, const uint64_t) { current().n[deallocations] += 1; }

void kokkosp_finalize_library() {
  const bool any_fence = setup.n[fences] + stretch_ends.n[fences] + between.n[fences] + skipped.n[fences] +
                             steady.total.n[fences] + rebuild.total.n[fences] > 0;
  char title[160];
  std::snprintf(title, sizeof title, "steady step, per step (%ld steps; the first %ld steps left out)", steady.steps,
                std::min(skip, n_steps));
  print_counts(title, steady.total, std::max(1L, steady.steps), &steady);
  std::snprintf(title, sizeof title, "rebuild step, per step (%ld steps)", rebuild.steps);
  print_counts(title, rebuild.total, std::max(1L, rebuild.steps), &rebuild);
  std::snprintf(title, sizeof title, "ends of stretches of steps, per stretch (%ld stretches)", stretches);
  print_counts(title, stretch_ends, std::max(1L, stretches), nullptr);
  std::snprintf(title, sizeof title, "the first %ld steps, in all", std::min(skip, n_steps));
  if (skip > 0) print_counts(title, skipped, 1, nullptr);
  print_counts("setup, in all", setup, 1, nullptr);
  print_counts("between stretches (outputs, checks), in all", between, 1, nullptr);
  if (!any_fence)
    std::fprintf(stderr, "kokkos counts: no fence was reported (Kokkos 3.4 does not call the fence hook; 4.x does)\n");
  const char* out = std::getenv("TUMBLER_COUNTS_OUT");
  if (!out || !*out) return;
  std::string path = out;
  for (const char* v : {"OMPI_COMM_WORLD_RANK", "PMI_RANK", "PMIX_RANK"})
    if (const char* r = std::getenv(v)) {
      if (std::atoi(r) > 0) path += "." + std::string(r);  // one file per rank; rank 0 keeps the name
      break;
    }
  FILE* f = std::fopen(path.c_str(), "w");
  if (!f) { std::fprintf(stderr, "kokkos counts: cannot write %s\n", path.c_str()); return; }
  const auto kind = [](const Kind& k) {
    return "{\"steps\": " + std::to_string(k.steps) + ", \"per_step\": " + json_counts(k.total, std::max(1L, k.steps), &k) + "}";
  };
  std::string o = "{\"fences_reported\": " + std::string(any_fence ? "true" : "false") +
                  ", \"steps_left_out\": " + std::to_string(std::min(skip, n_steps)) +
                  ",\n \"steady\": " + kind(steady) + ",\n \"rebuild\": " + kind(rebuild) +
                  ",\n \"stretch_end\": {\"stretches\": " + std::to_string(stretches) +
                  ", \"per_stretch\": " + json_counts(stretch_ends, std::max(1L, stretches), nullptr) + "}" +
                  ",\n \"first_steps\": " + json_counts(skipped, 1, nullptr) +
                  ",\n \"setup\": " + json_counts(setup, 1, nullptr) +
                  ",\n \"between_stretches\": " + json_counts(between, 1, nullptr) + "}\n";
  std::fputs(o.c_str(), f);
  std::fclose(f);
}
}
