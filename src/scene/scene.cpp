// Scene file parsing (toml++) and validation. The schema is a table of key
// specifications; anything not in it is an error with a "did you mean".
#include "scene.hpp"

#include <sys/stat.h>
#include <toml++/toml.h>

#include <cerrno>
#include <cstring>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

namespace tumbler {
namespace {

enum class Kind { real, integer, text, boolean };

struct KeySpec {
  const char* key;     // path inside its section ("" section = top level)
  Kind kind;
  bool required;
  double lo, hi;       // allowed range for numbers (inclusive)
  const char* allowed; // allowed words for text, "|"-separated
  const char* help;
};

constexpr double kInf = 1e300;

// Section name -> keys. Species keys live under species.<name>.
const std::map<std::string, std::vector<KeySpec>>& schema() {
  static const std::map<std::string, std::vector<KeySpec>> s = {
      {"", {{"seed", Kind::integer, false, 0, 9e18, nullptr, "random seed of the insertion"},
            {"precision", Kind::text, false, 0, 0, "double|float", "floating-point type of the state"}}},
      {"tumbler",
       {{"diameter", Kind::real, true, 1e-3, 100, nullptr, "inner diameter D (m)"},
        {"length", Kind::real, true, 1e-3, 1000, nullptr, "axial length L (m)"},
        {"ends", Kind::text, false, 0, 0, "periodic|walls", "axial boundary"},
        {"end_plates", Kind::text, false, 0, 0, "rotating|static", "end plates' motion (ends = \"walls\")"},
        {"rpm", Kind::real, true, -1e4, 1e4, nullptr, "rotation speed about +x (rev/min)"},
        {"rotation_start", Kind::real, false, 0, kInf, nullptr, "time the rotation starts (s)"},
        {"fill", Kind::real, false, 1e-6, 1, nullptr, "bed volume / tumbler volume"},
        {"fill_packing", Kind::real, false, 0.05, 0.74, nullptr, "solid fraction of the bed"}}},
      {"species",
       {{"diameter", Kind::real, true, 1e-6, 1, nullptr, "nominal diameter (m)"},
        {"spread", Kind::real, false, 0, 0.5, nullptr, "relative half-width of the uniform size distribution"},
        {"density", Kind::real, true, 1, 1e7, nullptr, "particle density (kg/m^3; up to 1e7 for the heavy bodies of benchmarks)"},
        {"volume_fraction", Kind::real, true, 1e-9, 1, nullptr, "share of the solid volume"}}},
      {"material",
       {{"youngs_modulus", Kind::real, true, 1e2, 1e13, nullptr, "Young's modulus E (Pa)"},
        {"poisson_ratio", Kind::real, true, -0.99, 0.4999, nullptr, "Poisson ratio"},
        {"restitution", Kind::real, true, 1e-6, 1, nullptr, "normal restitution e, in (0, 1]"},
        {"friction", Kind::real, true, 0, 1e3, nullptr, "particle-particle Coulomb friction mu"},
        {"wall_youngs_modulus", Kind::real, false, 1e2, 1e13, nullptr, "wall E (Pa), default: particles' E"},
        {"wall_poisson_ratio", Kind::real, false, -0.99, 0.4999, nullptr, "wall Poisson ratio, default: particles'"},
        {"wall_restitution", Kind::real, false, 1e-6, 1, nullptr, "particle-wall restitution, default: restitution"},
        {"wall_friction", Kind::real, false, 0, 1e3, nullptr, "particle-wall friction, default: friction"},
        {"plate_restitution", Kind::real, false, 1e-6, 1, nullptr,
         "particle-end plate restitution (ends = \"walls\"), default: wall_restitution"},
        {"plate_friction", Kind::real, false, 0, 1e3, nullptr,
         "particle-end plate friction (ends = \"walls\"), default: wall_friction"},
        {"law", Kind::text, false, 0, 0, "hooke|hertz", "normal contact law (LIGGGHTS model hooke or hertz)"},
        {"characteristic_velocity", Kind::real, false, 1e-6, 1e4, nullptr,
         "V in kn (m/s; required by law = \"hooke\"; with \"hertz\", the impact speed of check's contact time)"},
        {"tangential", Kind::text, false, 0, 0, "history|none", "tangential model"},
        {"kt_ratio", Kind::real, false, 1e-3, 10, nullptr, "kt / kn (1 as LIGGGHTS; 2/7 option)"},
        {"tangential_damping", Kind::boolean, false, 0, 0, nullptr, "gamma_t = gamma_n (true) or 0"},
        {"rolling", Kind::text, false, 0, 0, "none|cdt|epsd2", "rolling resistance model (LIGGGHTS rolling_friction)"},
        {"rolling_friction", Kind::real, false, 0, 1e3, nullptr, "particle-particle rolling friction mu_r"},
        {"wall_rolling_friction", Kind::real, false, 0, 1e3, nullptr, "particle-wall mu_r, default: rolling_friction"}}},
      {"gravity",
       {{"g", Kind::real, false, 0, 1e4, nullptr, "gravity along -z (m/s^2)"},
        {"start", Kind::real, false, 0, kInf, nullptr, "time gravity switches on (s)"}}},
      {"time",
       {{"dt", Kind::real, true, 1e-12, 1, nullptr, "time step (s)"},
        {"start", Kind::real, false, 0, kInf, nullptr, "simulated time at the run's first step (s); run --from sets it"},
        {"duration", Kind::real, false, 0, kInf, nullptr, "simulated time of this run (s); or give turns"},
        {"turns", Kind::real, false, 0, kInf, nullptr, "run until this many turns after rotation_start"}}},
      {"neighbor",
       {{"skin", Kind::real, false, 0, 1, nullptr, "Verlet skin (m), default 0.25 x smallest diameter"},
        {"reorder", Kind::boolean, false, 0, 0, nullptr, "tuning: sort particles by cell at rebuilds (bitwise the same results)"},
        {"evaluate_pairs", Kind::text, false, 0, 0, "auto|once|both", "tuning: contact evaluation strategy (bitwise the same results)"},
        {"search", Kind::text, false, 0, 0, "auto|single|multi", "tuning: cell grids of the neighbor search, one or one per species (the same list)"},
        {"row_sort", Kind::text, false, 0, 0, "auto|fused|kokkos-kernels", "tuning, vestigial: kept for old scenes; rows are always sorted by the fused sort"}}},
      {"output",
       {{"dir", Kind::text, false, 0, 0, nullptr, "output directory"},
        {"series_every", Kind::real, false, 0, kInf, nullptr, "time-series interval (s)"},
        {"snapshot_every", Kind::real, false, 0, kInf, nullptr, "particle snapshot interval (s), 0: none"},
        {"checkpoint_every", Kind::real, false, 0, kInf, nullptr, "checkpoint interval in simulated s, 0: end only"},
        {"checkpoint_wall_seconds", Kind::real, false, 0, kInf, nullptr, "also checkpoint after this wall time (s)"},
        {"axial_slices", Kind::integer, false, 0, 1e7, nullptr, "slices of the axial profiles (0: auto)"}}},
      {"fields",
       {{"start", Kind::real, false, 0, kInf, nullptr, "time-averaged fields: window start (s); absent: no fields"},
        {"end", Kind::real, false, 0, kInf, nullptr, "window end (s), default: the run's end"},
        {"dx", Kind::real, false, 1e-6, 1000, nullptr, "axial cell width (m), default 0.01"},
        {"dy", Kind::real, false, 1e-6, 100, nullptr, "downhill (y') cell width (m), default 0.01"},
        {"dz", Kind::real, false, 1e-7, 100, nullptr, "depth (z') cell height (m), default: smallest diameter / 4"},
        {"dr", Kind::real, false, 1e-7, 100, nullptr, "radial cell width of the cylindrical grid (m), default: smallest diameter"},
        {"dtheta", Kind::real, false, 1e-4, 3.2, nullptr, "angular cell width of the cylindrical grid (rad), default: 2 pi / 72"}}},
      {"guards",
       {{"max_overlap_fraction", Kind::real, false, 1e-6, 1, nullptr, "stop above this overlap / smaller radius"}}},
      {"parallel",
       {{"balance_every", Kind::integer, false, 0, 1e9, nullptr, "tuning: MPI load check every this many neighbor rebuilds (0: never)"},
        {"balance_tolerance", Kind::real, false, 0, 10, nullptr, "tuning: rebalance above (1 + tol) x the mean particle count"},
        {"gpu_aware_mpi", Kind::boolean, false, 0, 0, nullptr, "tuning: pass device buffers to MPI (needs a GPU-aware MPI; bitwise the same results)"}}},
  };
  return s;
}

// Levenshtein distance for "did you mean".
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t prev = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cur = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, prev + (a[i - 1] == b[j - 1] ? 0 : 1)});
      prev = cur;
    }
  }
  return row[b.size()];
}

std::string lower(std::string s) {
  for (auto& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// A user's text in a message, cut short (a 1 MB key is not echoed whole).
std::string clip(const std::string& s, std::size_t n = 80) {
  return s.size() <= n ? s : s.substr(0, n) + "... (" + std::to_string(s.size()) + " characters)";
}

std::string suggest(const std::string& word, const std::vector<std::string>& options) {
  if (word.size() > 200) return "";
  std::string best;
  std::size_t best_d = 1000;
  for (const auto& o : options) {
    const std::size_t d = lower(word) == lower(o) ? 0 : edit_distance(lower(word), lower(o));
    if (d < best_d) { best_d = d; best = o; }
  }
  if (best.empty() || best_d > std::max<std::size_t>(2, word.size() / 3)) return "";
  return " (did you mean '" + best + "'?)";
}

std::string fmt(double v) {
  std::ostringstream o;
  o.precision(6);
  o << v;
  return o.str();
}

class Reader {
 public:
  Reader(toml::table& root, std::string file) : root_(root), file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw SceneError(file_ + ": key '" + clip(key) + "': " + what);
  }

  // Reject unknown sections and keys, and type errors, before reading values.
  void check_structure() {
    const auto& sch = schema();
    std::vector<std::string> sections;
    for (const auto& [name, keys] : sch) if (!name.empty()) sections.push_back(name);
    for (auto&& [k, node] : root_) {
      const std::string key(k.str());
      if (sch.count(key) && !key.empty()) {
        if (!node.is_table()) fail(key, "must be a table ([" + key + "])");
        if (key == "species") {
          for (auto&& [sname, snode] : *node.as_table()) {
            const std::string sp = "species." + std::string(sname.str());
            if (!snode.is_table()) fail(sp, "must be a table ([" + sp + "]) with diameter, density, volume_fraction");
            check_keys(*snode.as_table(), sp, sch.at("species"));
          }
        } else {
          check_keys(*node.as_table(), key, sch.at(key));
        }
        continue;
      }
      if (find_spec(sch.at(""), key)) { check_type(node, key, *find_spec(sch.at(""), key)); continue; }
      std::vector<std::string> all = sections;
      for (const auto& s : sch.at("")) all.push_back(s.key);
      fail(key, "unknown key or section" + suggest(key, all));
    }
  }

  const toml::node* get(const std::string& dotted) const {
    const toml::node* n = &root_;
    std::size_t pos = 0;
    while (n && pos <= dotted.size()) {
      const std::size_t dot = dotted.find('.', pos);
      const std::string part = dotted.substr(pos, dot == std::string::npos ? std::string::npos : dot - pos);
      if (!n->is_table()) return nullptr;
      n = n->as_table()->get(part);
      if (dot == std::string::npos) break;
      pos = dot + 1;
    }
    return n;
  }

  double real(const std::string& section, const std::string& key, double fallback) const {
    const std::string path = section.empty() ? key : section + "." + key;
    const KeySpec& spec = spec_of(section, key);
    const toml::node* n = get(path);
    if (!n) {
      if (spec.required) fail(path, "missing (required: " + std::string(spec.help) + ")");
      return fallback;
    }
    const double v = n->is_integer() ? double(n->as_integer()->get()) : n->as_floating_point()->get();
    if (!(v >= spec.lo && v <= spec.hi) || !std::isfinite(v))
      fail(path, "value " + fmt(v) + " outside the allowed range [" + fmt(spec.lo) + ", " +
                     (spec.hi >= kInf ? std::string("inf") : fmt(spec.hi)) + "] (" + spec.help + ")");
    return v;
  }
  bool has(const std::string& path) const { return get(path) != nullptr; }
  std::string text(const std::string& section, const std::string& key, const std::string& fallback) const {
    const std::string path = section.empty() ? key : section + "." + key;
    const toml::node* n = get(path);
    return n ? std::string(n->as_string()->get()) : fallback;
  }
  bool boolean(const std::string& section, const std::string& key, bool fallback) const {
    const toml::node* n = get(section + "." + key);
    return n ? n->as_boolean()->get() : fallback;
  }

  const std::string& file() const { return file_; }

 private:
  static const KeySpec* find_spec(const std::vector<KeySpec>& keys, const std::string& key) {
    for (const auto& s : keys) if (key == s.key) return &s;
    return nullptr;
  }
  const KeySpec& spec_of(const std::string& section, const std::string& key) const {
    const std::string sec = section.rfind("species.", 0) == 0 ? "species" : section;
    return *find_spec(schema().at(sec), key);
  }
  void check_keys(const toml::table& t, const std::string& section, const std::vector<KeySpec>& keys) {
    for (auto&& [k, node] : t) {
      const std::string key(k.str());
      const KeySpec* spec = find_spec(keys, key);
      if (!spec) {
        std::vector<std::string> names;
        for (const auto& s : keys) names.push_back(s.key);
        std::string known;
        for (const auto& s : names) known += (known.empty() ? "" : ", ") + s;
        fail(section + "." + key, "unknown key" + suggest(key, names) + "; known keys in [" + section + "]: " + known);
      }
      check_type(node, section + "." + key, *spec);
    }
  }
  void check_type(const toml::node& node, const std::string& path, const KeySpec& spec) const {
    switch (spec.kind) {
      case Kind::real:
        if (!node.is_number()) fail(path, "must be a number (" + std::string(spec.help) + ")");
        break;
      case Kind::integer:
        if (!node.is_integer()) fail(path, "must be an integer (" + std::string(spec.help) + ")");
        if (double(node.as_integer()->get()) < spec.lo || double(node.as_integer()->get()) > spec.hi)
          fail(path, "value " + std::to_string(node.as_integer()->get()) + " outside the allowed range [" +
                         fmt(spec.lo) + ", " + fmt(spec.hi) + "]");
        break;
      case Kind::boolean:
        if (!node.is_boolean()) fail(path, "must be true or false (" + std::string(spec.help) + ")");
        break;
      case Kind::text: {
        if (!node.is_string()) fail(path, "must be a string (" + std::string(spec.help) + ")");
        if (spec.allowed) {
          const std::string v(node.as_string()->get());
          std::string allowed(spec.allowed);
          std::vector<std::string> words;
          std::stringstream ss(allowed);
          for (std::string w; std::getline(ss, w, '|');) words.push_back(w);
          if (std::find(words.begin(), words.end(), v) == words.end()) {
            std::string list;
            for (const auto& w : words) list += (list.empty() ? "'" : ", '") + w + "'";
            fail(path, "'" + v + "' is not one of " + list + suggest(v, words));
          }
        }
        break;
      }
    }
  }

  toml::table& root_;
  std::string file_;
};

// "a.b.c=value": value parsed as TOML; a bare word that is not TOML is a string.
void apply_override(toml::table& root, const std::string& item, const std::string& file) {
  const std::size_t eq = item.find('=');
  if (eq == std::string::npos || eq == 0)
    throw SceneError(file + ": override '" + clip(item) + "': expected key.path=value, e.g. --set time.dt=2e-6");
  if (item.find_first_of("\n\r") != std::string::npos)
    throw SceneError(file + ": override '" + clip(item) + "': holds a line break; give one key=value per --set");
  const std::string path = item.substr(0, eq);
  const std::string value = item.substr(eq + 1);
  if (path.front() == '.' || path.back() == '.' || path.find("..") != std::string::npos)
    throw SceneError(file + ": override '" + clip(item) + "': the key '" + clip(path) +
                     "' has an empty part; write section.key, e.g. tumbler.rpm");
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    // a number TOML cannot hold (1e309) is out of range, not a word
    char* end = nullptr;
    const double x = std::strtod(value.c_str(), &end);
    if (!value.empty() && end && *end == '\0' && !std::isfinite(x))
      throw SceneError(file + ": key '" + clip(path) + "': value " + clip(value) +
                       " is out of the range of a double (about 1.8e308)");
    parsed = toml::table{};
    parsed.insert("v", value);
  }
  toml::table* t = &root;
  std::size_t pos = 0;
  for (;;) {
    const std::size_t dot = path.find('.', pos);
    const std::string part = path.substr(pos, dot == std::string::npos ? std::string::npos : dot - pos);
    if (dot == std::string::npos) {
      t->insert_or_assign(part, *parsed.get("v"));
      return;
    }
    toml::node* next = t->get(part);
    if (!next) {
      t->insert(part, toml::table{});
      next = t->get(part);
    }
    if (!next->is_table())
      throw SceneError(file + ": override '" + clip(item) + "': '" + clip(part) + "' is not a table");
    t = next->as_table();
    pos = dot + 1;
  }
}

Scene build(toml::table& root, const std::string& file) {
  Reader r(root, file);
  r.check_structure();
  Scene s;
  s.source = file;
  s.seed = std::uint64_t(r.real("", "seed", 1));
  s.precision = r.text("", "precision", "double");

  s.diameter = r.real("tumbler", "diameter", 0);
  s.length = r.real("tumbler", "length", 0);
  s.periodic = r.text("tumbler", "ends", "periodic") == "periodic";
  if (s.periodic && r.has("tumbler.end_plates"))
    r.fail("tumbler.end_plates", "applies to ends = \"walls\" only (a periodic tumbler has no end plates); remove the "
                                 "key or set tumbler.ends = \"walls\"");
  s.plates_turn = r.text("tumbler", "end_plates", "rotating") == "rotating";
  s.rpm = r.real("tumbler", "rpm", 0);
  s.rotation_start = r.real("tumbler", "rotation_start", 0);
  s.fill = r.real("tumbler", "fill", 0.5);
  s.fill_packing = r.real("tumbler", "fill_packing", 0.6);

  const toml::node* sp = r.get("species");
  if (!sp || sp->as_table()->empty()) r.fail("species", "missing: give at least one [species.NAME] table");
  double vf_sum = 0;
  for (auto&& [name, node] : *sp->as_table()) {
    (void)node;
    SpeciesSpec spec;
    spec.name = std::string(name.str());
    const std::string sec = "species." + spec.name;
    spec.diameter = r.real(sec, "diameter", 0);
    spec.spread = r.real(sec, "spread", 0.05);
    spec.density = r.real(sec, "density", 0);
    spec.volume_fraction = r.real(sec, "volume_fraction", 0);
    vf_sum += spec.volume_fraction;
    s.species.push_back(spec);
  }
  if (s.species.size() > 4) r.fail("species", "at most 4 species are supported, got " + std::to_string(s.species.size()));
  if (std::fabs(vf_sum - 1.0) > 1e-6)
    r.fail("species." + s.species.back().name + ".volume_fraction",
           "the species' volume_fraction values sum to " + fmt(vf_sum) + "; they must sum to 1");

  s.youngs_modulus = r.real("material", "youngs_modulus", 0);
  s.poisson_ratio = r.real("material", "poisson_ratio", 0);
  s.restitution = r.real("material", "restitution", 0);
  s.friction = r.real("material", "friction", 0);
  s.wall_youngs_modulus = r.real("material", "wall_youngs_modulus", s.youngs_modulus);
  s.wall_poisson_ratio = r.real("material", "wall_poisson_ratio", s.poisson_ratio);
  s.wall_restitution = r.real("material", "wall_restitution", s.restitution);
  s.wall_friction = r.real("material", "wall_friction", s.friction);
  for (const char* key : {"plate_restitution", "plate_friction"})
    if (s.periodic && r.has(std::string("material.") + key))
      r.fail(std::string("material.") + key, "applies to tumbler.ends = \"walls\" only (a periodic tumbler has no end "
                                             "plates); remove the key or set tumbler.ends = \"walls\"");
  s.plate_restitution = r.real("material", "plate_restitution", s.wall_restitution);
  s.plate_friction = r.real("material", "plate_friction", s.wall_friction);
  s.law = r.text("material", "law", "hooke") == "hertz" ? ContactLaw::hertz : ContactLaw::hooke;
  if (s.law == ContactLaw::hooke && !r.has("material.characteristic_velocity"))
    r.fail("material.characteristic_velocity",
           "missing (required by law = \"hooke\": kn is set by the impact speed V, m/s; or choose law = \"hertz\")");
  if (s.law == ContactLaw::hertz && r.has("material.kt_ratio"))
    r.fail("material.kt_ratio", "applies to law = \"hooke\" only: Hertz's kt is 8 G* sqrt(R* delta) from E and nu; "
                                "remove the key");
  s.characteristic_velocity = r.real("material", "characteristic_velocity", 1.0);
  s.tangential = r.text("material", "tangential", "history") == "history";
  s.kt_ratio = r.real("material", "kt_ratio", 1.0);
  s.tangential_damping = r.boolean("material", "tangential_damping", true);
  const std::string rolling = r.text("material", "rolling", "none");
  s.rolling = rolling == "cdt" ? RollingModel::cdt : rolling == "epsd2" ? RollingModel::epsd2 : RollingModel::none;
  if (s.rolling == RollingModel::none) {
    for (const char* key : {"rolling_friction", "wall_rolling_friction"})
      if (r.has(std::string("material.") + key))
        r.fail(std::string("material.") + key, "needs a rolling resistance model: add material.rolling = \"cdt\" or \"epsd2\", or "
                                               "remove the key");
  } else {
    if (!r.has("material.rolling_friction"))
      r.fail("material.rolling_friction", "missing (required by material.rolling: the rolling friction mu_r)");
    if (!s.tangential)
      r.fail("material.rolling", "rolling resistance needs tangential = \"history\" (without tangential friction a "
                                 "sphere does not roll)");
  }
  s.rolling_friction = r.real("material", "rolling_friction", 0.0);
  s.wall_rolling_friction = r.real("material", "wall_rolling_friction", s.rolling_friction);

  s.gravity = r.real("gravity", "g", 9.81);
  s.gravity_start = r.real("gravity", "start", 0);

  s.dt = r.real("time", "dt", 0);
  s.time_start = r.real("time", "start", 0);
  const bool has_duration = r.has("time.duration"), has_turns = r.has("time.turns");
  if (has_duration == has_turns) r.fail("time.duration", "give exactly one of time.duration (s) or time.turns");
  if (has_duration) s.duration = r.real("time", "duration", 0);
  else {
    if (s.rpm == 0) r.fail("time.turns", "needs tumbler.rpm != 0; give time.duration instead");
    const double end = s.rotation_start + r.real("time", "turns", 0) * 60.0 / std::fabs(s.rpm);
    if (!(end > s.time_start))
      r.fail("time.turns", "the run would end at t = " + fmt(end) + " s, not after its start (time.start = " +
                               fmt(s.time_start) + " s)");
    s.duration = end - s.time_start;
  }
  // Time is counted in steps: a run of more steps than a long can count, or of
  // none, is a typo (time.duration = 1e300, rpm = 1e-300 with turns)
  const double n_steps = s.duration / s.dt;
  const char* time_key = has_duration ? "time.duration" : "time.turns";
  if (!(n_steps < 1e15))
    r.fail(time_key, "the run would take " + fmt(n_steps) + " steps of dt = " + fmt(s.dt) +
                         " s (at most 1e15): check the value and its units");
  if (s.duration > 0 && n_steps < 0.5)
    r.fail(time_key, "the run (" + fmt(s.duration) + " s) is shorter than one time step (dt = " + fmt(s.dt) +
                         " s): lengthen it, or give 0 for a run of no steps");

  double d_min = 1e300;
  for (const auto& spc : s.species) d_min = std::min(d_min, spc.diameter * (1 - spc.spread));
  s.skin = r.real("neighbor", "skin", 0.25 * d_min);
  s.reorder = r.boolean("neighbor", "reorder", true);
  const std::string pairs = r.text("neighbor", "evaluate_pairs", "auto");
  s.pair_evaluation = pairs == "once" ? PairEvaluation::once
                      : pairs == "both" ? PairEvaluation::both : PairEvaluation::automatic;
  const std::string search = r.text("neighbor", "search", "auto");
  s.neighbor_grids = search == "single" ? NeighborGrids::single
                     : search == "multi" ? NeighborGrids::multi : NeighborGrids::automatic;
  // Rows get their gid order from the sort fused into the fill kernel only:
  // Kokkos Kernels' CRS sort, the other choice, was slower in 3 of 4
  // measurements and was removed (perf/results/changes.md, "Neighbor-list row
  // sort"). The key stays so that scenes and checkpoints naming it load.
  if (r.text("neighbor", "row_sort", "auto") == "kokkos-kernels")
    r.fail("neighbor.row_sort", "\"kokkos-kernels\" was removed (slower than the fused sort in 3 of "
                                "4 measurements); use \"fused\" or leave the key out");

  s.out_dir = r.text("output", "dir", "");
  s.series_every = r.real("output", "series_every", 0.01);
  s.snapshot_every = r.real("output", "snapshot_every", 0);
  s.checkpoint_every = r.real("output", "checkpoint_every", 0);
  s.checkpoint_wall_seconds = r.real("output", "checkpoint_wall_seconds", 600);
  s.axial_slices = int(r.real("output", "axial_slices", 0));
  // every particle adds to each slice it overlaps: slices much thinner than a
  // particle cost particles x slices per row and resolve nothing
  const double max_slices = std::floor(4 * s.length / d_min);
  if (s.axial_slices > max_slices)
    r.fail("output.axial_slices", std::to_string(s.axial_slices) + " slices would be thinner than a quarter of the "
                                  "smallest diameter; at most " + fmt(max_slices) + " for this tumbler (0: one per largest diameter)");
  s.max_overlap_fraction = r.real("guards", "max_overlap_fraction", 0.2);
  s.fields = r.has("fields.start");
  if (s.fields) {
    s.fields_start = r.real("fields", "start", 0);
    // without an explicit end the window closes with the run (a run shortened
    // below the start just takes no samples; the run says so)
    s.fields_end = r.real("fields", "end", std::max(s.time_start + s.duration, s.fields_start));
    if (r.has("fields.end") && s.fields_end <= s.fields_start)
      r.fail("fields.end", "must be after fields.start (" + fmt(s.fields_start) + " s); got " + fmt(s.fields_end) + " s");
    if (s.series_every <= 0)
      r.fail("fields.start", "fields are sampled at every series row: set output.series_every > 0");
  } else if (r.has("fields.end") || r.has("fields.dx") || r.has("fields.dy") || r.has("fields.dz") ||
             r.has("fields.dr") || r.has("fields.dtheta")) {
    r.fail("fields.start", "the [fields] window needs a start time (s); add fields.start");
  }
  s.fields_dx = r.real("fields", "dx", 0.01);
  s.fields_dy = r.real("fields", "dy", 0.01);
  s.fields_dz = r.real("fields", "dz", 0.5 * s.min_radius());
  s.fields_dr = r.real("fields", "dr", 2 * s.min_radius());
  s.fields_dtheta = r.real("fields", "dtheta", 2 * M_PI / 72);
  s.balance_every = int(r.real("parallel", "balance_every", 10));
  s.balance_tolerance = r.real("parallel", "balance_tolerance", 0.1);
  s.gpu_aware_mpi = r.boolean("parallel", "gpu_aware_mpi", false);

  // cross-key physics checks
  const double r_max = s.max_radius();
  if (2 * r_max >= s.cyl_radius())
    r.fail("tumbler.diameter", "the tumbler (D = " + fmt(s.diameter) + " m) must be wider than 4 particle radii (largest diameter " +
                                   fmt(2 * r_max) + " m)");
  const double range = s.interaction_range(s.skin);
  if (s.periodic && s.length < 4 * range)
    r.fail("tumbler.length", "a periodic tumbler must be at least 4 interaction ranges long (4 x " + fmt(range) +
                                 " m = " + fmt(4 * range) + " m); got " + fmt(s.length) + " m");
  // random insertion reaches about 0.3 solid fraction in the whole volume
  if (s.fill * s.fill_packing > 0.35)
    r.fail("tumbler.fill", "fill x fill_packing = " + fmt(s.fill * s.fill_packing) +
                               " is more solid than random insertion into the whole tumbler can place (at most 0.35)");
  if (s.skin <= 0) r.fail("neighbor.skin", "must be > 0");

  // the plates' motion is written out, since its default is new: a walled
  // scene saved without it predates the key (predates_end_plates)
  if (!s.periodic && !r.has("tumbler.end_plates")) root.get("tumbler")->as_table()->insert("end_plates", "rotating");
  std::ostringstream o;
  o << root;
  s.resolved_toml = o.str();
  return s;
}

}  // namespace

// Every key the scene uses, with the value it uses (defaults filled in,
// derived ones such as the skin and the run's duration resolved), as TOML
// that load_scene reads back into the same scene. Keys that do not apply
// are left out: kt_ratio under Hertz, rolling friction without a rolling
// model, the end plates' keys with periodic ends, the [fields] window when
// off, the vestigial neighbor.row_sort.
std::string resolved_scene_toml(const Scene& s) {
  const auto word = [](bool c, const char* yes, const char* no) { return std::string(c ? yes : no); };
  toml::table root;
  root.insert("seed", std::int64_t(s.seed));
  root.insert("precision", s.precision);
  toml::table tumbler{{"diameter", s.diameter}, {"length", s.length}, {"ends", word(s.periodic, "periodic", "walls")},
                      {"rpm", s.rpm}, {"rotation_start", s.rotation_start}, {"fill", s.fill},
                      {"fill_packing", s.fill_packing}};
  if (!s.periodic) tumbler.insert("end_plates", word(s.plates_turn, "rotating", "static"));
  root.insert("tumbler", std::move(tumbler));
  toml::table species;
  for (const auto& sp : s.species)
    species.insert(sp.name, toml::table{{"diameter", sp.diameter}, {"spread", sp.spread}, {"density", sp.density},
                                        {"volume_fraction", sp.volume_fraction}});
  root.insert("species", std::move(species));
  toml::table material{{"youngs_modulus", s.youngs_modulus},
                       {"poisson_ratio", s.poisson_ratio},
                       {"restitution", s.restitution},
                       {"friction", s.friction},
                       {"wall_youngs_modulus", s.wall_youngs_modulus},
                       {"wall_poisson_ratio", s.wall_poisson_ratio},
                       {"wall_restitution", s.wall_restitution},
                       {"wall_friction", s.wall_friction},
                       {"law", word(s.law == ContactLaw::hertz, "hertz", "hooke")},
                       {"characteristic_velocity", s.characteristic_velocity},
                       {"tangential", word(s.tangential, "history", "none")},
                       {"tangential_damping", s.tangential_damping},
                       {"rolling", std::string(s.rolling == RollingModel::cdt     ? "cdt"
                                               : s.rolling == RollingModel::epsd2 ? "epsd2"
                                                                                  : "none")}};
  if (!s.periodic) {  // the end plates' own coefficients
    material.insert("plate_restitution", s.plate_restitution);
    material.insert("plate_friction", s.plate_friction);
  }
  if (s.law == ContactLaw::hooke) material.insert("kt_ratio", s.kt_ratio);
  if (s.rolling != RollingModel::none) {
    material.insert("rolling_friction", s.rolling_friction);
    material.insert("wall_rolling_friction", s.wall_rolling_friction);
  }
  root.insert("material", std::move(material));
  root.insert("gravity", toml::table{{"g", s.gravity}, {"start", s.gravity_start}});
  root.insert("time", toml::table{{"dt", s.dt}, {"start", s.time_start}, {"duration", s.duration}});
  const char* pairs = s.pair_evaluation == PairEvaluation::once   ? "once"
                      : s.pair_evaluation == PairEvaluation::both ? "both"
                                                                  : "auto";
  const char* search = s.neighbor_grids == NeighborGrids::single  ? "single"
                       : s.neighbor_grids == NeighborGrids::multi ? "multi"
                                                                  : "auto";
  root.insert("neighbor", toml::table{{"skin", s.skin}, {"reorder", s.reorder}, {"evaluate_pairs", std::string(pairs)},
                                      {"search", std::string(search)}});
  toml::table output{{"series_every", s.series_every},
                     {"snapshot_every", s.snapshot_every},
                     {"checkpoint_every", s.checkpoint_every},
                     {"checkpoint_wall_seconds", s.checkpoint_wall_seconds},
                     {"axial_slices", std::int64_t(s.axial_slices)}};
  if (!s.out_dir.empty()) output.insert("dir", s.out_dir);
  root.insert("output", std::move(output));
  if (s.fields) {
    toml::table fields{{"start", s.fields_start}, {"dx", s.fields_dx}, {"dy", s.fields_dy}, {"dz", s.fields_dz},
                       {"dr", s.fields_dr}, {"dtheta", s.fields_dtheta}};
    if (s.fields_end > s.fields_start) fields.insert("end", s.fields_end);  // else: a window the run never reaches
    root.insert("fields", std::move(fields));
  }
  root.insert("guards", toml::table{{"max_overlap_fraction", s.max_overlap_fraction}});
  root.insert("parallel", toml::table{{"balance_every", std::int64_t(s.balance_every)},
                                      {"balance_tolerance", s.balance_tolerance},
                                      {"gpu_aware_mpi", s.gpu_aware_mpi}});
  std::ostringstream o;
  o << root << "\n";
  return o.str();
}

double Scene::omega() const { return rpm * 2.0 * M_PI / 60.0; }
double Scene::max_radius() const {
  double r = 0;
  for (const auto& s : species) r = std::max(r, 0.5 * s.diameter * (1 + s.spread));
  return r;
}
// auto: one grid per species when the species' own cutoffs (2 r_max + skin)
// span at least kMultiGridRatio (measured: perf/results/neighbor_grids.md).
constexpr double kMultiGridRatio = 3.0;
bool Scene::grid_per_species() const {
  if (species.size() < 2 || neighbor_grids == NeighborGrids::single) return false;
  if (neighbor_grids == NeighborGrids::multi) return true;
  double lo = 1e300, hi = 0;
  for (const auto& sp : species) {
    const double cut = sp.diameter * (1 + sp.spread) + skin;
    lo = std::min(lo, cut);
    hi = std::max(hi, cut);
  }
  return hi >= kMultiGridRatio * lo;
}
double Scene::min_radius() const {
  double r = 1e300;
  for (const auto& s : species) r = std::min(r, 0.5 * s.diameter * (1 - s.spread));
  return r;
}

Scene load_scene_from_string(const std::string& text, const std::string& name,
                             const std::vector<std::string>& overrides) {
  toml::table root;
  try {
    root = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    std::ostringstream o;
    o << name << ":" << e.source().begin.line << ":" << e.source().begin.column << ": TOML syntax error: " << e.description();
    throw SceneError(o.str());
  }
  for (const auto& ov : overrides) apply_override(root, ov, name);
  return build(root, name);
}

// A scene is a small regular file: a directory, a device (/dev/zero), a FIFO
// or a huge file is refused before it is opened or read, since reading one
// would hang or fill the memory. (stat() neither opens nor blocks.)
bool predates_end_plates(const std::string& resolved_toml) {
  toml::table root;
  try {
    root = toml::parse(resolved_toml);
  } catch (const toml::parse_error&) {
    return false;  // load_scene_from_string reports it
  }
  const toml::table* tumbler = root["tumbler"].as_table();
  return tumbler && tumbler->get("end_plates") == nullptr && (*tumbler)["ends"].value<std::string>() == "walls";
}

Scene load_scene(const std::string& path, const std::vector<std::string>& overrides) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    const int err = errno;
    if (err == ENOENT || err == ENOTDIR) throw SceneError(path + ": cannot open the scene file (check the path)");
    throw SceneError(path + ": cannot open the scene file (" + std::strerror(err) + ")");
  }
  if (S_ISDIR(st.st_mode)) throw SceneError(path + ": is a directory, not a scene file (give a .toml file)");
  if (!S_ISREG(st.st_mode))
    throw SceneError(path + ": is not a regular file (a device, FIFO or socket); give a scene file (.toml)");
  if (st.st_size > kMaxSceneBytes)
    throw SceneError(path + ": is " + std::to_string(st.st_size) + " bytes, more than a scene file may have (" +
                     std::to_string(kMaxSceneBytes / (1 << 20)) + " MB); give a scene file (.toml)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneError(path + ": cannot open the scene file (check the path)");
  // at most one byte past the limit: a file that grows while it is read is refused too
  std::string text;
  char chunk[1 << 16];
  while (text.size() <= std::size_t(kMaxSceneBytes) && in.read(chunk, sizeof chunk).gcount() > 0)
    text.append(chunk, std::size_t(in.gcount()));
  if (in.bad()) throw SceneError(path + ": cannot read the scene file");
  if (text.size() > std::size_t(kMaxSceneBytes))
    throw SceneError(path + ": holds more than a scene file may have (" + std::to_string(kMaxSceneBytes / (1 << 20)) +
                     " MB); give a scene file (.toml)");
  return load_scene_from_string(text, path, overrides);
}

}  // namespace tumbler
