#include "app/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <numbers>
#include <set>
#include <limits>
#include <sstream>
#include <utility>
#include <variant>

#include "app/strict_yaml.hpp"
#include "dem/contact/registry.hpp"
#include "dem/rng.hpp"
#include "dem/trimesh.hpp"
#include "dem/walls.hpp"
#include "geometry/inspect.hpp"
#include "geometry/mesh_io.hpp"
#include "geometry/screw.hpp"
#include "machine/mass_properties.hpp"

namespace augur::app {
namespace {

using augur::Vec3;

constexpr double kDefaultSolidFraction = 0.6;   // bulk density / density when not given (loose random packing)

// Where values come from: the file, and the keys replaced on the command line.
struct Source {
  std::string file;
  std::set<std::string> overridden;  // key paths given with --set
  mutable std::vector<ScenarioParam> params;  // every scalar read (Scenario::params)
};

std::string number_text(double x) {
  char b[40];
  std::snprintf(b, sizeof b, "%.12g", x);
  return b;
}

// The SI unit a key's suffix names (the suffixes of docs/scenario_format.md), longest first.
std::string unit_of(const std::string& key) {
  static const std::pair<const char*, const char*> kSuffix[] = {
      {"_Nm_s_rad", "N m s/rad"}, {"_Nm_s2", "N m s^2/rad^2"}, {"_Nm_s", "N m s/rad"}, {"_Nm_rad", "N m/rad"}, {"_kg_m3", "kg/m^3"}, {"_kg_m2", "kg m^2"}, {"_kg_s", "kg/s"},
      {"_rad_s", "rad/s"},        {"_m_s2", "m/s^2"},     {"_m_s", "m/s"},      {"_A2s", "A^2 s"},    {"_J_m2", "J/m^2"}, {"_J_m3", "J/m^3"},
      {"_N_m", "N/m"},            {"_Nm", "N m"},         {"_rpm", "rev/min"},  {"_deg", "deg"},     {"_rad", "rad"},
      {"_kW", "kW"},              {"_Pa", "Pa"},          {"_ohm", "ohm"},      {"_Hz", "Hz"},       {"_kg", "kg"},
      {"_W", "W"},                {"_J", "J"},            {"_A", "A"},          {"_V", "V"},         {"_H", "H"},
      {"_K", "K"},                {"_N", "N"},            {"_m", "m"},          {"_s", "s"}};
  const std::string leaf = key.substr(key.find_last_of('.') == std::string::npos ? 0 : key.find_last_of('.') + 1);
  for (const auto& [suffix, unit] : kSuffix) {
    const std::string x = suffix;
    if (leaf.size() > x.size() && leaf.compare(leaf.size() - x.size(), x.size(), x) == 0) return unit;
  }
  for (const char* ratio : {"ratio", "friction", "restitution", "fraction", "efficiency", "factor", "level", "margin"})
    if (leaf.find(ratio) != std::string::npos) return "1";
  return "";
}

std::string show(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "(nothing)";
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  return "a mapping";
}

// One YAML mapping being read.  Every key asked for, present or not, becomes
// known, so finish() can name the keys that were not expected.
class Obj {
 public:
  Obj(const Source& src, YAML::Node node, std::string path, const YAML::Node& parent_for_line = YAML::Node())
      : src_(src), n_(std::move(node)), path_(std::move(path)) {
    if (!n_.IsMap()) fail_at(n_.IsDefined() ? n_ : parent_for_line, path_, show(n_), "a mapping of keys");
  }

  const std::string& path() const { return path_; }
  std::string key_path(const std::string& k) const { return path_.empty() ? k : path_ + "." + k; }
  bool has(const std::string& k) {
    known_.insert(k);
    return n_[k].IsDefined() && !n_[k].IsNull();
  }
  YAML::Node node(const std::string& k) {
    known_.insert(k);
    return n_[k];
  }
  int line() const { return n_.Mark().line + 1; }

  // A required key is absent (or a choice among keys fails): a present key that is a near miss of
  // it or of a key already asked for is named first -- the typo, not what it hid.
  [[noreturn]] void missing(const std::string& k, const std::string& expected) {
    near_miss(k, expected);
    fail(k, expected);
  }
  void near_miss(const std::string& k, const std::string& expected) const {
    for (const auto& kv : n_) {
      const std::string x = kv.first.IsScalar() ? kv.first.Scalar() : "";
      if (x.empty() || known_.count(x) || x == k) continue;
      std::string best = near(x, k) ? k : "";
      for (const std::string& n : known_)
        if (near(x, n) && (best.empty() || edit_distance(x, n) < edit_distance(x, best))) best = n;
      if (!best.empty())
        throw ScenarioError(location(kv.first, key_path(x)) + ": " + key_path(x) + ": unknown key; did you mean '" + best +
                            "'? (else " + key_path(k) + ": expected " + expected + ")");
    }
  }
  // a near miss: edits (insert, delete, replace, swap two neighbours) within 1 for keys of up to
  // 5 characters, 2 for longer ones
  static bool near(const std::string& a, const std::string& b) {
    return edit_distance(a, b) <= (std::min(a.size(), b.size()) <= 5 ? 1u : 2u);
  }
  // optimal string alignment distance (Damerau-Levenshtein without repeated edits of a substring)
  static std::size_t edit_distance(const std::string& a, const std::string& b) {
    std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
    for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
    for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i)
      for (std::size_t j = 1; j <= b.size(); ++j) {
        d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
        if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    return d[a.size()][b.size()];
  }

  [[noreturn]] void fail(const std::string& k, const std::string& expected) {
    if (!n_[k].IsDefined()) near_miss(k, expected);
    fail_at(n_[k].IsDefined() ? n_[k] : n_, key_path(k), show(n_[k]), expected);
  }
  [[noreturn]] void fail_at(const YAML::Node& where, const std::string& key, const std::string& value,
                            const std::string& expected) const {
    throw ScenarioError(location(where, key) + ": " + key + ": " + value + "; expected " + expected);
  }
  std::string location(const YAML::Node& where, const std::string& key) const {
    for (const auto& o : src_.overridden)
      if (key == o || key.rfind(o + ".", 0) == 0 || key.rfind(o + "[", 0) == 0) return "--set " + o;
    const int line = where.IsDefined() ? where.Mark().line : -1;
    return line >= 0 ? src_.file + ":" + std::to_string(line + 1) : src_.file;
  }

  // --- scalars (each noted in Scenario::params) ---------------------------------
  double num(const std::string& k, const std::string& expected, const std::function<bool(double)>& ok) {
    if (!has(k)) missing(k, "a number (required): " + expected);
    return note(k, num_value(k, expected, ok), expected);
  }
  double num(const std::string& k, double dflt, const std::string& expected, const std::function<bool(double)>& ok) {
    return note(k, has(k) ? num_value(k, expected, ok) : dflt, expected);
  }
  std::int64_t integer(const std::string& k, std::int64_t dflt, std::int64_t lo, std::int64_t hi) {
    if (!has(k)) {
      note_text(k, std::to_string(dflt), "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
      return dflt;
    }
    const YAML::Node v = node(k);
    long long x = 0;
    const std::string expected = "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    if (!v.IsScalar() || !YAML::convert<long long>::decode(v, x) || x < lo || x > hi) fail(k, expected);
    note_text(k, std::to_string(x), expected);
    return x;
  }
  bool boolean(const std::string& k, bool dflt) {
    bool b = dflt;
    if (has(k) && (!node(k).IsScalar() || !YAML::convert<bool>::decode(node(k), b))) fail(k, "true or false");
    note_text(k, b ? "true" : "false", "true or false");
    return b;
  }
  std::string str(const std::string& k, const std::string& dflt, bool required = false) {
    return note_text(k, text(k, dflt, required), "a string");
  }
  std::string choice(const std::string& k, const std::string& dflt, const std::vector<std::string>& options) {
    const std::string s = text(k, dflt, false);
    if (std::find(options.begin(), options.end(), s) == options.end()) fail(k, "one of " + join(options));
    return note_text(k, s, "one of " + join(options));
  }
  Vec3 vec3(const std::string& k, const Vec3& dflt, bool required = false) {
    if (!has(k)) {
      if (required) missing(k, "a list of three numbers [x, y, z] (required)");
      note_vec3(k, dflt);
      return dflt;
    }
    const YAML::Node v = node(k);
    Vec3 out;
    if (!v.IsSequence() || v.size() != 3) fail(k, "a list of three numbers [x, y, z]");
    for (int d = 0; d < 3; ++d) {
      double x = 0;
      if (!v[d].IsScalar() || !YAML::convert<double>::decode(v[d], x) || !std::isfinite(x))
        fail_at(v[d], key_path(k) + "[" + std::to_string(d) + "]", show(v[d]), "a finite number");
      out[d] = x;
    }
    note_vec3(k, out);
    return out;
  }
  Vec3 direction(const std::string& k, const Vec3& dflt, bool required = false) {
    const Vec3 a = vec3(k, dflt, required);
    if (!(augur::norm(a) > 1e-12)) fail(k, "a non-zero direction");
    return augur::normalized(a);
  }
  std::vector<double> numbers(const std::string& k, const std::string& expected, const std::function<bool(double)>& ok) {
    const YAML::Node v = node(k);
    if (!v.IsSequence() || v.size() == 0) fail(k, "a non-empty list of numbers, each " + expected);
    std::vector<double> out;
    for (std::size_t i = 0; i < v.size(); ++i) {
      double x = 0;
      if (!v[i].IsScalar() || !YAML::convert<double>::decode(v[i], x) || !std::isfinite(x) || !ok(x))
        fail_at(v[i], key_path(k) + "[" + std::to_string(i) + "]", show(v[i]), expected);
      out.push_back(x);
    }
    return out;
  }
  // A list of mappings under k (possibly absent).
  std::vector<Obj> list(const std::string& k, bool required = false) {
    std::vector<Obj> out;
    if (!has(k)) {
      if (required) missing(k, "a list (required)");
      return out;
    }
    const YAML::Node v = node(k);
    if (!v.IsSequence()) fail(k, "a list");
    for (std::size_t i = 0; i < v.size(); ++i) out.emplace_back(src_, v[i], key_path(k) + "[" + std::to_string(i) + "]", v);
    return out;
  }
  Obj child(const std::string& k, bool required) {
    if (!has(k)) {
      if (required) missing(k, "a mapping (required)");
      return Obj(src_, YAML::Node(YAML::NodeType::Map), key_path(k));
    }
    return Obj(src_, node(k), key_path(k), n_);
  }

  // Every key present must have been asked for.
  void finish() const {
    for (const auto& kv : n_) {
      const std::string k = kv.first.IsScalar() ? kv.first.Scalar() : "?";
      if (!known_.count(k)) {
        std::vector<std::string> names(known_.begin(), known_.end());
        std::string closest;
        for (const std::string& n : names)
          if (Obj::near(n, k) && (closest.empty() || edit_distance(n, k) < edit_distance(closest, k))) closest = n;
        throw ScenarioError(location(kv.first, key_path(k)) + ": " + key_path(k) + ": unknown key; expected one of " +
                            join(names) + (closest.empty() ? "" : " (did you mean '" + closest + "'?)"));
      }
    }
  }

  static std::string join(const std::vector<std::string>& v) {
    std::string s;
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
    return s;
  }

 private:
  // a scalar's text without noting it (str and choice note it)
  std::string text(const std::string& k, const std::string& dflt, bool required) {
    if (!has(k)) {
      if (required) missing(k, "a string (required)");
      return dflt;
    }
    if (!node(k).IsScalar()) fail(k, "a string");
    return node(k).Scalar();
  }
  // the value read at k, for Scenario::params (the first reading of a key path counts)
  const std::string& note_text(const std::string& k, const std::string& value, const std::string& expected) {
    const std::string path = key_path(k);
    const YAML::Node v = n_[k];
    const bool given = v.IsDefined() && !v.IsNull();
    const bool overridden = location(v, path).rfind("--set ", 0) == 0;
    src_.params.push_back({path, value, unit_of(path), expected, given, given && !overridden ? v.Mark().line + 1 : 0});
    return value;
  }
  double note(const std::string& k, double x, const std::string& expected) {
    note_text(k, number_text(x), expected);
    return x;
  }
  void note_vec3(const std::string& k, const Vec3& v) {
    // (appended, not "[" + ...: GCC 12's false -Wrestrict on a literal + string)
    std::string text = "[";
    text.append(number_text(v.x)).append(", ").append(number_text(v.y)).append(", ").append(number_text(v.z)).append("]");
    note_text(k, text, "a list of three numbers [x, y, z]");
  }
  double num_value(const std::string& k, const std::string& expected, const std::function<bool(double)>& ok) {
    const YAML::Node v = node(k);
    double x = 0;
    if (!v.IsScalar() || !YAML::convert<double>::decode(v, x) || !std::isfinite(x)) fail(k, "a number: " + expected);
    if (!ok(x)) fail(k, expected);
    return x;
  }

  const Source& src_;
  YAML::Node n_;
  std::string path_;
  std::set<std::string> known_;
};

bool fs_exists(const std::filesystem::path& p) {
  std::error_code ec;
  return std::filesystem::exists(p, ec);
}

// Names become time-series columns (wall.NAME.force_x_N, outlet.NAME.mass_flow_kg_s).
constexpr const char* kNameRule = "a name of letters, digits and _ . + - (it becomes a column name)";
bool valid_name(const std::string& n) {
  if (n.empty()) return false;
  for (char c : n)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '+' || c == '-')) return false;
  return true;
}

const auto positive = [](double x) { return x > 0; };
const auto non_negative = [](double x) { return x >= 0; };
const auto any = [](double) { return true; };

// --- pieces -------------------------------------------------------------------

dem::Region read_region(Obj& parent, const std::string& key) {
  Obj r = parent.child(key, true);
  const bool box = r.has("box"), cyl = r.has("cylinder");
  if (box == cyl) r.fail("box", "exactly one of 'box' or 'cylinder' under " + r.path());
  dem::Region out;
  if (box) {
    Obj b = r.child("box", true);
    const Vec3 lo = b.vec3("lo_m", {}, true), hi = b.vec3("hi_m", {}, true);
    for (int d = 0; d < 3; ++d)
      if (!(hi[d] > lo[d])) b.fail("hi_m", "every component larger than lo_m's");
    b.finish();
    out = dem::Region::box(lo, hi);
  } else {
    Obj c = r.child("cylinder", true);
    const Vec3 base = c.vec3("base_m", {}, true);
    const Vec3 axis = c.direction("axis", {0, 0, 1});
    const double radius = c.num("radius_m", "a radius > 0 (m)", positive);
    const double height = c.num("height_m", "a height > 0 (m)", positive);
    c.finish();
    out = dem::Region::cylinder(base, axis, radius, height);
  }
  r.finish();
  return out;
}

dem::SizeDistribution read_size(Obj& parent) {
  Obj s = parent.child("size", true);
  dem::SizeDistribution d;
  int kinds = 0;
  if (s.has("diameter_m")) {
    ++kinds;
    d.kind = dem::SizeDistribution::Kind::fixed;
    d.diameter_m = s.num("diameter_m", "a diameter > 0 (m)", positive);
  }
  if (s.has("uniform")) {
    ++kinds;
    Obj u = s.child("uniform", true);
    d.kind = dem::SizeDistribution::Kind::uniform;
    d.min_m = u.num("min_m", "a diameter > 0 (m)", positive);
    d.max_m = u.num("max_m", "a diameter >= min_m (m)", [&](double x) { return x >= d.min_m; });
    u.finish();
  }
  if (s.has("normal")) {
    ++kinds;
    Obj u = s.child("normal", true);
    d.kind = dem::SizeDistribution::Kind::normal;
    d.mean_m = u.num("mean_m", "a mean diameter > 0 (m)", positive);
    d.std_m = u.num("std_m", "a standard deviation >= 0 (m)", non_negative);
    d.min_m = u.num("min_m", std::max(d.mean_m - 3 * d.std_m, 0.5 * d.mean_m), "a diameter in (0, mean_m] (m)",
                    [&](double x) { return x > 0 && x <= d.mean_m; });
    d.max_m = u.num("max_m", d.mean_m + 3 * d.std_m, "a diameter >= mean_m (m)", [&](double x) { return x >= d.mean_m; });
    u.finish();
  }
  if (s.has("list")) {
    ++kinds;
    Obj u = s.child("list", true);
    d.kind = dem::SizeDistribution::Kind::list;
    d.values_m = u.numbers("diameters_m", "a diameter > 0 (m)", positive);
    const bool by_number = u.has("number_fractions"), by_mass = u.has("mass_fractions");
    if (by_number == by_mass) u.fail("number_fractions", "exactly one of number_fractions or mass_fractions");
    const std::string key = by_number ? "number_fractions" : "mass_fractions";
    std::vector<double> f = u.numbers(key, "a fraction >= 0", non_negative);
    if (f.size() != d.values_m.size()) u.fail(key, std::to_string(d.values_m.size()) + " fractions, one per diameter");
    double sum = 0;
    for (double x : f) sum += x;
    if (std::fabs(sum - 1) > 1e-6) u.fail(key, "fractions that sum to 1 (they sum to " + std::to_string(sum) + ")");
    d.fractions = by_number ? f : dem::SizeDistribution::mass_to_number_fractions(d.values_m, f);
    u.finish();
  }
  if (kinds != 1) s.fail("diameter_m", "exactly one of diameter_m, uniform, normal or list under " + s.path());
  s.finish();
  return d;
}

int read_material_ref(Obj& o, const dem::MaterialTable& t, const std::string& key = "material") {
  const std::string name = o.str(key, "", true);
  const int id = t.find(name);
  if (id < 0) {
    std::vector<std::string> names;
    for (int i = 0; i < t.size(); ++i) names.push_back(t.material(i).name);
    o.fail(key, "a material defined under materials: " + Obj::join(names));
  }
  return id;
}

// An interaction: `base` with the keys `o` gives (the default's base is dem::Interaction{}).
dem::Interaction read_interaction(Obj& o, const dem::Interaction& base, const dem::ContactModelSpec& law, bool is_default) {
  const bool hooke = law.normal == "hooke";
  dem::Interaction in = base;
  in.friction = o.num("friction", base.friction, "a sliding friction coefficient >= 0", non_negative);
  in.rolling_friction = o.num("rolling_friction", base.rolling_friction, "a rolling friction coefficient >= 0", non_negative);
  in.rolling_damping = o.num("rolling_damping", base.rolling_damping, "a rolling damping ratio >= 0", non_negative);
  in.restitution = o.num("restitution", base.restitution, "a coefficient of restitution in (0, 1]",
                         [](double e) { return e > 0 && e <= 1; });
  in.normal_stiffness_N_m = o.num("normal_stiffness_N_m", base.normal_stiffness_N_m, "a stiffness > 0 (N/m)", positive);
  in.tangential_stiffness_N_m =
      o.num("tangential_stiffness_N_m", base.tangential_stiffness_N_m, "a stiffness > 0 (N/m)", positive);
  if (hooke && !(in.normal_stiffness_N_m > 0))
    o.fail("normal_stiffness_N_m", "a stiffness > 0 (N/m): the hooke normal law needs it");
  // a cohesion piece's coefficient (dem/contact/cohesion.hpp): read where contact.cohesion chooses
  // the piece, and then required in the default; refused with any other piece
  auto cohesion = [&](const std::string& piece, const std::string& key, double base_value, const std::string& expected) {
    if (law.cohesion != piece) {
      if (o.has(key))
        o.fail(key, "no " + key + " with contact.cohesion: " + law.cohesion + " (it is the coefficient of contact: {cohesion: " +
                        piece + "})");
      return base_value;
    }
    if (is_default && !o.has(key)) o.fail(key, expected + " (required with contact.cohesion: " + piece + ")");
    return o.num(key, base_value, expected, non_negative);
  };
  in.cohesion_energy_density_J_m3 = cohesion("sjkr", "cohesion_energy_density_J_m3", base.cohesion_energy_density_J_m3,
                                             "a cohesion energy density >= 0 (J/m^3)");
  in.surface_energy_J_m2 =
      cohesion("jkr", "surface_energy_J_m2", base.surface_energy_J_m2, "a surface energy (work of adhesion) >= 0 (J/m^2)");
  return in;
}

dem::WallMotion read_motion(Obj& w) {
  dem::WallMotion m;
  if (!w.has("motion")) return m;
  Obj o = w.child("motion", true);
  const std::string type = o.choice("type", "fixed", {"fixed", "rotate", "translate", "external", "load"});
  m.start_s = o.num("start_s", 0.0, "a time >= 0 (s)", non_negative);
  if (type == "rotate") {
    m.kind = dem::WallMotion::Kind::rotate;
    m.axis_point_m = o.vec3("axis_point_m", {}, true);
    m.axis = o.direction("axis", {}, true);
    const bool rad = o.has("omega_rad_s"), rpm = o.has("rpm");
    if (rad == rpm) o.fail("omega_rad_s", "exactly one of omega_rad_s or rpm");
    m.omega_rad_s = rad ? o.num("omega_rad_s", "an angular speed (rad/s)", any)
                        : o.num("rpm", "a speed (rev/min)", any) * 2 * std::numbers::pi / 60;
  } else if (type == "translate") {
    m.kind = dem::WallMotion::Kind::translate;
    m.velocity_m_s = o.vec3("velocity_m_s", {}, true);
  } else if (type == "external") {
    m.kind = dem::WallMotion::Kind::external;
  } else if (type == "load") {
    // a lid pressed by a force: free along its axis, held across it (dem::WallMotion::Kind::load)
    m.kind = dem::WallMotion::Kind::load;
    m.axis = o.direction("axis", {}, true);
    m.force_N = o.num("force_N", "the normal load > 0 (N) pressing the wall along axis", positive);
    m.max_speed_m_s = o.num("max_speed_m_s", "the servo's top speed > 0 (m/s), reached when the force is off by force_N",
                            positive);
    m.ramp_s = o.num("ramp_s", 0.0, "a time >= 0 (s) over which the load rises from 0 (0: at once)", non_negative);
  }
  o.finish();
  return m;
}


// pose: {rotation: {axis: [x, y, z], angle_deg: a}, translation_m: [x, y, z]}:
// where a CAD part sits in the scenario (rotation about the file's origin, then translation).
dem::TriMesh place_mesh(Obj& w, const dem::TriMesh& in) {
  Obj pose = w.child("pose", true);
  augur::Quat q;
  if (pose.has("rotation")) {
    Obj r = pose.child("rotation", true);
    const Vec3 axis = r.direction("axis", {}, true);
    const double deg = r.num("angle_deg", "an angle (degrees)", any);
    q = augur::Quat::from_axis_angle(axis, deg * std::numbers::pi / 180);
    r.finish();
  }
  const Vec3 t = pose.vec3("translation_m", {});
  pose.finish();
  std::vector<Vec3> v = in.vertices();
  for (Vec3& x : v) x = augur::rotate(q, x) + t;
  return dem::TriMesh(std::move(v), in.triangles());
}

// Where each mesh wall was given (index into model.walls, its line, its source), for size checks.
struct MeshOrigin {
  std::size_t wall;
  int line;
  std::string what;
  std::optional<geometry::ScrewParams> screw;  // type: screw
};

void read_walls(Obj& root, dem::Model& model, const std::filesystem::path& base_dir, std::vector<MeshOrigin>& meshes) {
  std::set<std::string> names;
  for (Obj& w : root.list("walls")) {
    const std::string type = w.choice("type", "", {"plane", "cylinder", "mesh", "box", "screw", "housing"});
    const std::string name = w.str("name", "", true);
    if (!valid_name(name)) w.fail("name", kNameRule);
    if (!names.insert(name).second) w.fail("name", "a wall name not used before");
    const int mat = read_material_ref(w, model.materials);
    if (type == "box") {
      // a closed box: six planes facing inward
      const Vec3 lo = w.vec3("lo_m", {}, true), hi = w.vec3("hi_m", {}, true);
      for (int d = 0; d < 3; ++d)
        if (!(hi[d] > lo[d])) w.fail("hi_m", "every component larger than lo_m's");
      const char* axes = "xyz";
      for (int d = 0; d < 3; ++d)
        for (const char* side : {"-", "+"})
          if (!names.insert(name + "." + axes[d] + side).second) w.fail("name", "a name whose box faces (NAME.x-, ...) are not taken");
      for (int d = 0; d < 3; ++d) {
        Vec3 n;
        n[d] = 1;
        model.walls.push_back(dem::Wall::plane(name + "." + axes[d] + "-", lo, n, mat));
        model.walls.push_back(dem::Wall::plane(name + "." + axes[d] + "+", hi, -1.0 * n, mat));
      }
      w.finish();
      continue;
    }
    dem::Wall wall;
    std::optional<geometry::ScrewParams> screw;
    if (type == "plane") {
      wall = dem::Wall::plane(name, w.vec3("point_m", {}, true), w.direction("normal", {}, true), mat);
    } else if (type == "cylinder") {
      const Vec3 p = w.vec3("axis_point_m", {}, true);
      const Vec3 a = w.direction("axis", {0, 0, 1});
      const double r = w.num("radius_m", "a radius > 0 (m)", positive);
      wall = dem::Wall::cylinder(name, p, a, r, w.boolean("inside", true), mat);
      if (w.has("thickness_m")) {
        wall.thickness = w.num("thickness_m", "a wall thickness > 0 and below the diameter (m)",
                               [r](double t) { return t > 0 && t < 2 * r; });
        if (w.has("inside"))
          w.fail("inside", "no 'inside' with thickness_m: a tube has particles on both sides (leave out one of the two)");
      }
      if (w.has("extent_m")) {
        const std::vector<double> e = w.numbers("extent_m", "an axial distance from axis_point_m (m)", any);
        if (e.size() != 2 || !(e[1] > e[0])) w.fail("extent_m", "[lo, hi] with hi > lo (m, along the axis from axis_point_m)");
        wall.extent_lo = e[0];
        wall.extent_hi = e[1];
      }
    } else if (type == "screw" || type == "housing") {
      // parametric geometry built at load time (geometry/screw.hpp; keys as in `augur mesh screw --help`)
      const YAML::Node pn = w.node("params");
      if (!pn.IsMap()) w.fail("params", "a mapping of " + type + " parameters (see augur mesh " + type + " --help)");
      std::map<std::string, std::string> kv;
      for (const auto& e : pn) {
        std::string v;
        if (e.second.IsSequence()) {
          for (std::size_t i = 0; i < e.second.size(); ++i) {
            const YAML::Node x = e.second[i];
            v += (i ? "," : "") + (x.IsScalar() ? x.Scalar() : std::string("?"));
          }
        } else if (e.second.IsScalar()) {
          v = e.second.Scalar();
        } else {
          w.fail_at(e.second, w.key_path("params." + e.first.as<std::string>("?")), show(e.second), "a number, a word or a list");
        }
        kv[e.first.IsScalar() ? e.first.Scalar() : "?"] = v;
      }
      auto mesh = std::make_shared<dem::TriMesh>();
      try {
        if (type == "screw") screw = geometry::screw_params_from_map(kv);
        *mesh = screw ? geometry::make_screw(*screw) : geometry::make_housing(geometry::housing_params_from_map(kv));
      } catch (const std::exception& e) {
        w.fail("params", std::string("valid ") + type + " parameters: " + e.what());
      }
      if (!mesh->issues().empty()) w.fail("params", "parameters giving a clean mesh, but: " + mesh->issues().front().what);
      wall = dem::Wall::from_mesh(name, mesh, mat);
      wall.moment_point = {};
    } else {
      const std::string file = w.str("file", "", true);
      std::filesystem::path p(file);
      if (p.is_relative()) p = base_dir / p;
      const geometry::CadFormat fmt = geometry::cad_format(p.string());
      geometry::CadOptions cad;
      const std::string unit_expect = "a factor > 0 from file units to metres (e.g. 0.001 for mm)";
      if (fmt == geometry::CadFormat::mesh_unitless)
        cad.unit_scale = w.num("unit_scale", unit_expect + "; STL, OBJ and PLY files carry no units", positive);
      else
        cad.unit_scale = w.num("unit_scale", 0.0, unit_expect + " (STEP, IGES, glTF and 3MF carry their own)", positive);
      cad.linear_deflection_m = w.num("deflection_m", 0.0, "a tessellation tolerance > 0 (m; STEP and IGES)", positive);
      std::error_code ec;
      if (fs_exists(p) && !std::filesystem::is_regular_file(p, ec))
        w.fail("file", "a regular mesh file, but " + p.string() + " is a folder or a device");
      auto mesh = std::make_shared<dem::TriMesh>();
      try {
        *mesh = geometry::load_cad(p.string(), cad);
      } catch (const std::exception& e) {
        w.fail("file", "a readable mesh or CAD file (STL, OBJ, PLY, glTF, 3MF, STEP, IGES): " + std::string(e.what()));
      }
      if (!mesh->issues().empty()) {
        const auto& is = mesh->issues().front();
        w.fail("file", "a clean mesh, but " + p.string() + " has " + std::to_string(mesh->issues().size()) +
                           " problem(s), first: " + is.what + " (triangle " + std::to_string(is.triangle) +
                           "); repair it in a mesh tool");
      }
      if (w.has("pose")) *mesh = place_mesh(w, *mesh);
      wall = dem::Wall::from_mesh(name, mesh, mat);
      wall.moment_point = {};
    }
    if (wall.kind == dem::Wall::Kind::mesh)
      wall.smooth_angle_deg = w.num("smooth_angle_deg", dem::kDefaultSmoothAngleDeg,
                                    "an angle in degrees in [0, 90): contacts whose normals lie within it of a nearer "
                                    "one's touch one smooth surface and count once (0: every face contact counts)",
                                    [](double a) { return a >= 0 && a < 90; });
    wall.moment_point = w.vec3("moment_point_m", wall.moment_point);
    wall.motion = read_motion(w);
    w.finish();
    if (wall.kind == dem::Wall::Kind::mesh)
      meshes.push_back({model.walls.size(), w.line(), type == "mesh" ? w.str("file", "") : type + " parameters", screw});
    model.walls.push_back(std::move(wall));
  }
}

// Rayleigh and Hertz times for the smallest particle of each material in use.
StepBound step_bound(const dem::Model& m, double min_radius, double impact_speed, const std::vector<int>& used) {
  StepBound b;
  b.impact_speed_m_s = impact_speed;
  b.rayleigh_time_s = b.contact_time_s = 1e300;
  const bool hooke = m.contact.normal == "hooke";
  for (int a : used) {
    const dem::Material& mat = m.materials.material(a);
    const double G = mat.shear_modulus_Pa();
    const double tR = std::numbers::pi * min_radius * std::sqrt(mat.density_kg_m3 / G) / (0.1631 * mat.poisson_ratio + 0.8766);
    b.rayleigh_time_s = std::min(b.rayleigh_time_s, tR);
    const double mass = mat.density_kg_m3 * 4.0 / 3.0 * std::numbers::pi * min_radius * min_radius * min_radius;
    for (int c = 0; c < m.materials.size(); ++c) {
      const dem::PairCoeffs& pc = m.materials.pair(a, c);
      // a sphere on a rigid wall is the stiffest and lightest case: m* = m, R* = R
      double t = 0;
      if (hooke)
        t = std::numbers::pi * std::sqrt(mass / pc.kn);
      else
        t = 2.87 * std::pow(mass * mass / (min_radius * pc.E_star * pc.E_star * impact_speed), 0.2);
      b.contact_time_s = std::min(b.contact_time_s, t);
    }
  }
  b.bound_s = std::min(0.5 * b.rayleigh_time_s, b.contact_time_s / 10);
  return b;
}

// numbered_key_path on a parsed scenario; `what` starts each message ("--set KEY")
std::string numbered_path(const YAML::Node& root, const std::string& key, const std::string& what) {
  std::string out;
  // the node the path has reached (undefined past a key the file does not have); moved on with
  // reset(): a YAML::Node's operator= would write into the node it refers to
  YAML::Node n;
  n.reset(root);
  auto move_to = [&n](const YAML::Node& next) {  // (a missing key's node is invalid: reset refuses it)
    n.reset(next.IsDefined() ? next : YAML::Node(YAML::NodeType::Undefined));
  };
  std::string name;  // the key being read between dots
  auto step_key = [&] {
    if (name.empty()) return;
    move_to(n.IsDefined() && n.IsMap() ? std::as_const(n)[name] : YAML::Node(YAML::NodeType::Undefined));
    name.clear();
  };
  for (std::size_t i = 0; i < key.size(); ++i) {
    const char c = key[i];
    if (c != '[') {
      if (c == '.') step_key();
      else name += c;
      out += c;
      continue;
    }
    step_key();
    const auto close = key.find(']', i);
    if (close == std::string::npos) return out + key.substr(i);  // the loader's parse refuses it
    const std::string idx = key.substr(i + 1, close - i - 1);
    std::size_t k = 0;
    if (!idx.empty() && idx.find_first_not_of("0123456789") == std::string::npos) {
      k = idx.size() <= 6 ? static_cast<std::size_t>(std::stoul(idx)) : 0;
    } else {
      if (idx.empty()) return out + key.substr(i);
      const std::string list = key.substr(0, i);
      if (!n.IsDefined() || !n.IsSequence())
        throw ScenarioError(what + ": '" + list + "' is not a list of the scenario, so it has no element named '" + idx + "'");
      // an interaction pair "a,b" (either order), else an element's name
      const auto comma = idx.find(',');
      const std::string a = idx.substr(0, comma), b = comma == std::string::npos ? "" : idx.substr(comma + 1);
      std::string names;
      bool found = false;
      for (std::size_t e = 0; e < n.size() && !found; ++e) {
        const YAML::Node el = std::as_const(n)[e];
        if (!el.IsMap()) continue;
        if (comma == std::string::npos && el["name"] && el["name"].IsScalar()) {
          names += (names.empty() ? "" : ", ") + el["name"].Scalar();
          if (el["name"].Scalar() == idx) k = e, found = true;
        } else if (comma != std::string::npos && el["materials"] && el["materials"].IsSequence() && el["materials"].size() == 2) {
          const std::string m0 = el["materials"][0].Scalar(), m1 = el["materials"][1].Scalar();
          names += (names.empty() ? "" : "; ") + m0 + "," + m1;
          if ((m0 == a && m1 == b) || (m0 == b && m1 == a)) k = e, found = true;
        }
      }
      if (!found)
        throw ScenarioError(what + ": no element of '" + list + "' is named '" + idx + "'; " +
                            (names.empty() ? "its elements have no names: give the index, e.g. " + list + "[0]"
                                           : "the names there: " + names));
    }
    move_to(n.IsDefined() && n.IsSequence() && k < n.size() ? std::as_const(n)[k] : YAML::Node(YAML::NodeType::Undefined));
    out += "[" + (idx.find_first_not_of("0123456789") == std::string::npos ? idx : std::to_string(k)) + "]";
    i = close;
  }
  return out;
}

// Applies "a.b[2].c=value" (or a.b[name].c=value) to the document.
void apply_override(YAML::Node root, const std::string& kv, Source& src) {
  const auto eq = kv.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ScenarioError("--set " + kv + ": expected key.path=value, e.g. --set time.end_s=0.5");
  const std::string key = numbered_path(root, kv.substr(0, eq), "--set " + kv.substr(0, eq)), value = kv.substr(eq + 1);
  // split into names and indices
  std::vector<std::variant<std::string, std::size_t>> parts;
  std::string cur;
  for (std::size_t i = 0; i < key.size(); ++i) {
    const char c = key[i];
    // a name between two dots, before the first or after the last is empty: "time..end_s", ".a", "a."
    const bool after_index = i > 0 && key[i - 1] == ']';
    if ((c == '.' && cur.empty() && !after_index) || (c == '.' && i + 1 == key.size()))
      throw ScenarioError("--set " + key + ": an empty name in the key path; expected key.path=value, e.g. --set time.end_s=0.5");
    if (c == '.' || c == '[') {
      if (!cur.empty()) parts.emplace_back(cur);
      cur.clear();
      if (c == '[') {
        const auto close = key.find(']', i);
        const std::string idx = close == std::string::npos ? "" : key.substr(i + 1, close - i - 1);
        if (idx.empty() || idx.find_first_not_of("0123456789") != std::string::npos || idx.size() > 6)
          throw ScenarioError("--set " + key + ": bad list index; expected e.g. materials[0].poisson_ratio");
        parts.emplace_back(static_cast<std::size_t>(std::stoul(idx)));
        i = close;
      }
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) parts.emplace_back(cur);
  if (parts.empty()) throw ScenarioError("--set " + kv + ": empty key");
  std::vector<YAML::Node> chain{root};
  std::string where;
  for (std::size_t p = 0; p + 1 < parts.size(); ++p) {
    YAML::Node n = chain.back();
    if (auto* name = std::get_if<std::string>(&parts[p])) {
      where += (where.empty() ? "" : ".") + *name;
      if (!n.IsMap() || !n[*name].IsDefined()) throw ScenarioError("--set " + key + ": the scenario has no '" + where + "'");
      chain.push_back(n[*name]);
    } else {
      const std::size_t idx = std::get<std::size_t>(parts[p]);
      where += "[" + std::to_string(idx) + "]";
      if (!n.IsSequence() || idx >= n.size()) throw ScenarioError("--set " + key + ": the scenario has no '" + where + "'");
      chain.push_back(n[idx]);
    }
  }
  YAML::Node parsed;
  try {
    parsed = YAML::Load(value);
  } catch (const YAML::Exception& e) {
    throw ScenarioError("--set " + key + ": cannot parse value '" + value + "': " + e.msg);
  }
  YAML::Node last = chain.back();
  if (auto* name = std::get_if<std::string>(&parts.back())) {
    if (!last.IsMap()) throw ScenarioError("--set " + key + ": '" + where + "' is not a mapping");
    last[*name] = parsed;
  } else {
    const std::size_t idx = std::get<std::size_t>(parts.back());
    if (!last.IsSequence() || idx >= last.size()) throw ScenarioError("--set " + key + ": no list element " + std::to_string(idx));
    last[idx] = parsed;
  }
  src.overridden.insert(key);
}

// yaml-cpp recurses per nesting level; refuse absurd depth before parsing.
void check_nesting(const std::string& text, const std::string& file) {
  int depth = 0, line = 1;
  for (char c : text) {
    if (c == '\n') ++line;
    if (c == '[' || c == '{') ++depth;
    if (c == ']' || c == '}') depth = std::max(0, depth - 1);
    if (depth > 64) throw ScenarioError(file + ":" + std::to_string(line) + ": nesting deeper than 64 levels; expected a scenario file");
  }
  std::size_t indent_max = 0, pos = 0;
  while (pos < text.size()) {
    const std::size_t start = pos;
    while (pos < text.size() && (text[pos] == ' ' || text[pos] == '-')) ++pos;
    indent_max = std::max(indent_max, pos - start);
    pos = text.find('\n', pos);
    if (pos == std::string::npos) break;
    ++pos;
  }
  if (indent_max > 256) throw ScenarioError(file + ": indentation deeper than 256 columns; expected a scenario file");
}


machine::RotaryFriction read_bearing(Obj& parent, const std::string& key) {
  machine::RotaryFriction b = machine::ShaftTrainParams::no_friction();
  if (!parent.has(key)) return b;
  Obj o = parent.child(key, true);
  const bool on = o.boolean("enabled", true);
  b.name = parent.key_path(key);
  b.coulomb_torque_Nm = o.num("coulomb_Nm", 0.0, "a friction torque >= 0 (N m)", non_negative);
  b.viscous_Nm_s_rad = o.num("viscous_Nm_s", 0.0, "a viscous coefficient >= 0 (N m s/rad)", non_negative);
  b.regularisation_speed_rad_s = o.num("smooth_rad_s", 1e-3, "a regularisation speed > 0 (rad/s)", positive);
  b.coulomb_on = on && b.coulomb_torque_Nm > 0;
  b.viscous_on = on && b.viscous_Nm_s_rad > 0;
  o.finish();
  return b;
}

// --- drive-train parts (machine/parts.hpp), each off unless its section is given ---------------
// A part's name is its section's path below machine: ("shaft.seal"): its channels are NAME.torque_Nm, ...

std::string sci3(double x);

std::string part_name(const Obj& parent, const std::string& key) {
  std::string n = parent.key_path(key);
  return n.rfind("machine.", 0) == 0 ? n.substr(8) : n;
}

// shaft.seal or drive.seal: {coulomb_Nm, breakaway_Nm, stribeck_speed_rad_s, viscous_Nm_s, smooth_rad_s, enabled}
void read_seal(Obj& parent, machine::Shaft shaft, std::vector<machine::Part>& parts) {
  if (!parent.has("seal")) return;
  Obj o = parent.child("seal", true);
  const bool on = o.boolean("enabled", true);
  machine::ShaftSeal seal;
  seal.name = part_name(parent, "seal");
  seal.shaft = shaft;
  machine::StribeckFriction& f = seal.friction;
  f.coulomb_torque_Nm = o.num("coulomb_Nm", 0.0, "a sliding (Coulomb) friction torque >= 0 (N m)", non_negative);
  f.breakaway_torque_Nm = o.num("breakaway_Nm", f.coulomb_torque_Nm,
                                "a breakaway torque >= coulomb_Nm (N m; default coulomb_Nm: no Stribeck peak)", non_negative);
  if (f.breakaway_torque_Nm < f.coulomb_torque_Nm)
    o.fail("breakaway_Nm", "a breakaway torque >= coulomb_Nm = " + sci3(f.coulomb_torque_Nm) + " N m (the friction at rest is the larger)");
  f.viscous_Nm_s_rad = o.num("viscous_Nm_s", 0.0, "a viscous coefficient >= 0 (N m s/rad)", non_negative);
  f.regularisation_speed_rad_s = o.num("smooth_rad_s", 1e-3, "a regularisation speed > 0 (rad/s)", positive);
  f.stribeck_speed_rad_s = o.num("stribeck_speed_rad_s", std::max(0.1, 10 * f.regularisation_speed_rad_s),
                                 "a Stribeck speed > 0 (rad/s), at least 10 x smooth_rad_s", positive);
  if (f.stribeck_speed_rad_s < 10 * f.regularisation_speed_rad_s)
    o.fail("stribeck_speed_rad_s", "a Stribeck speed >= 10 x smooth_rad_s = " + sci3(10 * f.regularisation_speed_rad_s) +
                                       " rad/s (the breakaway peak must be resolved; lower smooth_rad_s)");
  if (!(f.breakaway_torque_Nm > 0 || f.viscous_Nm_s_rad > 0))
    o.fail("breakaway_Nm", "a seal with some friction: coulomb_Nm, breakaway_Nm or viscous_Nm_s > 0 (or enabled: false)");
  o.finish();
  if (on) parts.push_back(seal);
}

// shaft.load_bearing: {friction_coefficient, bore_diameter_m, radial_factor, axial_factor, coulomb_Nm, viscous_Nm_s,
// smooth_rad_s, enabled}: the SKF moment with the DEM's load on the shaft wall
void read_load_bearing(Obj& parent, std::vector<machine::Part>& parts) {
  if (!parent.has("load_bearing")) return;
  Obj o = parent.child("load_bearing", true);
  const bool on = o.boolean("enabled", true);
  machine::LoadBearing b;
  b.name = part_name(parent, "load_bearing");
  machine::RotaryFriction& f = b.friction;
  f.name = parent.key_path("load_bearing");
  f.friction_coefficient = o.num("friction_coefficient", "a friction coefficient in (0, 1] (SKF: 0.001-0.005 for rolling bearings)",
                                 [](double x) { return x > 0 && x <= 1; });
  f.bore_diameter_m = o.num("bore_diameter_m", "the bearing's bore diameter > 0 (m)", positive);
  b.radial_factor = o.num("radial_factor", 1.0, "a radial load factor X >= 0 (P = X F_r + Y F_a)", non_negative);
  b.axial_factor = o.num("axial_factor", 1.0, "an axial load factor Y >= 0 (P = X F_r + Y F_a)", non_negative);
  if (!(b.radial_factor > 0 || b.axial_factor > 0))
    o.fail("radial_factor", "a load the bearing carries: radial_factor or axial_factor > 0");
  f.coulomb_torque_Nm = o.num("coulomb_Nm", 0.0, "a load-independent friction torque >= 0 (N m)", non_negative);
  f.viscous_Nm_s_rad = o.num("viscous_Nm_s", 0.0, "a viscous coefficient >= 0 (N m s/rad)", non_negative);
  f.regularisation_speed_rad_s = o.num("smooth_rad_s", 1e-3, "a regularisation speed > 0 (rad/s)", positive);
  f.coulomb_on = true;
  f.viscous_on = f.viscous_Nm_s_rad > 0;
  o.finish();
  if (on) parts.push_back(b);
}

// shaft.drag or drive.drag: {linear_Nm_s, quadratic_Nm_s2, enabled}: T = -(c1 w + c2 w |w|)
void read_drag(Obj& parent, machine::Shaft shaft, std::vector<machine::Part>& parts) {
  if (!parent.has("drag")) return;
  Obj o = parent.child("drag", true);
  const bool on = o.boolean("enabled", true);
  machine::FluidDrag d;
  d.name = part_name(parent, "drag");
  d.shaft = shaft;
  d.law.linear_Nm_s_rad = o.num("linear_Nm_s", 0.0, "a linear drag coefficient c1 >= 0 (N m s/rad)", non_negative);
  d.law.quadratic_Nm_s2_rad2 = o.num("quadratic_Nm_s2", 0.0, "a quadratic drag coefficient c2 >= 0 (N m s^2/rad^2)", non_negative);
  if (!(d.law.linear_Nm_s_rad > 0 || d.law.quadratic_Nm_s2_rad2 > 0))
    o.fail("linear_Nm_s", "a drag: linear_Nm_s or quadratic_Nm_s2 > 0 (or enabled: false)");
  o.finish();
  if (on) parts.push_back(d);
}

// coupling.backlash: {play_rad, enabled}: a dead band of 2 beta = play_rad at the gearbox output
void read_backlash(Obj& parent, std::vector<machine::Part>& parts) {
  if (!parent.has("backlash")) return;
  Obj o = parent.child("backlash", true);
  const bool on = o.boolean("enabled", true);
  machine::GearBacklash g;
  g.name = part_name(parent, "backlash");
  g.play_rad = o.num("play_rad", "the dead band 2 beta in (0, 1] rad, at the gearbox output (screw side)",
                     [](double x) { return x > 0 && x <= 1; });
  o.finish();
  if (on) parts.push_back(g);
}


// drive: {type: induction, nameplate: {...} | circuit: {...}, starter: {...}}
void read_induction(Obj& d, MachineSpec& ms) {
  machine::InductionDrive drive;
  const bool np = d.has("nameplate"), ci = d.has("circuit");
  if (np == ci) d.fail("nameplate", "exactly one of nameplate (rated data, fitted) or circuit (equivalent-circuit parameters)");
  if (np) {
    Obj n = d.child("nameplate", true);
    machine::InductionNameplate p;
    p.P_rated_W = n.num("power_W", "the rated shaft power > 0 (W)", positive);
    p.V_line_V = n.num("voltage_V", "the rated line voltage > 0 (V)", positive);
    p.f_Hz = n.num("frequency_Hz", "the rated frequency > 0 (Hz)", positive);
    p.poles = static_cast<int>(n.integer("poles", 0, 2, 64));
    if (p.poles == 0) n.fail("poles", "the number of poles (2, 4, 6, ...), required");
    p.n_rated_rpm = n.num("rated_speed_rpm", "the rated speed > 0 (rev/min)", positive);
    p.breakdown_torque_ratio = n.num("breakdown_torque_ratio", "T_b/T_N > 1: the breakdown torque above the rated torque (typically 2-3.5)",
                                     [](double x) { return x > 1; });
    p.locked_rotor_torque_ratio = n.num("locked_rotor_torque_ratio", "T_LR/T_N > 0: a motor that starts (typically 1.5-3)", positive);
    p.I_rated_A = n.num("rated_current_A", 0.0, "a current > 0 (A)", positive);
    p.efficiency = n.num("efficiency", 0.0, "an efficiency in (0, 1)", [](double x) { return x > 0 && x < 1; });
    p.power_factor = n.num("power_factor", 0.0, "a power factor in (0, 1)", [](double x) { return x > 0 && x < 1; });
    p.locked_rotor_current_ratio = n.num("locked_rotor_current_ratio", 0.0, "I_LR/I_N > 1", [](double x) { return x > 1; });
    p.J_rotor_kg_m2 = n.num("rotor_inertia_kg_m2", "the motor rotor inertia > 0 (kg m^2)", positive);
    try {
      drive.motor = machine::fit_induction_nameplate(p).circuit;
    } catch (const machine::DriveError& e) {
      // name the scenario key of the figure at fault (the fit itself: the nameplate as a whole)
      static const std::map<std::string, std::string> key = {
          {"P_rated_W", "power_W"}, {"V_line_V", "voltage_V"}, {"f_Hz", "frequency_Hz"}, {"poles", "poles"},
          {"n_rated_rpm", "rated_speed_rpm"}, {"breakdown_torque_ratio", "breakdown_torque_ratio"},
          {"locked_rotor_torque_ratio", "locked_rotor_torque_ratio"}, {"I_rated_A", "rated_current_A"},
          {"efficiency", "efficiency"}, {"power_factor", "power_factor"},
          {"locked_rotor_current_ratio", "locked_rotor_current_ratio"}, {"J_rotor_kg_m2", "rotor_inertia_kg_m2"}};
      const auto k = key.find(e.field());
      if (k == key.end()) d.fail("nameplate", std::string("a nameplate an equivalent circuit can reproduce: ") + e.what());
      n.fail(k->second, std::string("a consistent nameplate: ") + e.what());
    }
    n.finish();
  } else {
    Obj c = d.child("circuit", true);
    machine::InductionMotorCircuit m;
    m.poles = static_cast<int>(c.integer("poles", 4, 2, 64));
    m.f_rated_Hz = c.num("frequency_Hz", "the rated frequency > 0 (Hz)", positive);
    m.V_line_rated_V = c.num("voltage_V", "the rated line voltage > 0 (V)", positive);
    m.P_rated_W = c.num("power_W", 0.0, "the rated power > 0 (W)", positive);
    m.Rs_ohm = c.num("Rs_ohm", "the stator resistance per phase > 0 (ohm)", positive);
    m.Rr_ohm = c.num("Rr_ohm", "the rotor resistance per phase > 0 (ohm)", positive);
    m.Lls_H = c.num("Lls_H", "the stator leakage inductance > 0 (H)", positive);
    m.Llr_H = c.num("Llr_H", "the rotor leakage inductance > 0 (H)", positive);
    m.Lm_H = c.num("Lm_H", "the magnetising inductance > 0 (H)", positive);
    m.J_rotor_kg_m2 = c.num("rotor_inertia_kg_m2", "the motor rotor inertia > 0 (kg m^2)", positive);
    c.finish();
    drive.motor = m;
  }
  const double V = drive.motor.V_line_rated_V, f = drive.motor.f_rated_Hz;
  Obj st = d.child("starter", false);
  const std::string type = st.choice("type", "direct", {"direct", "star_delta", "vfd"});
  const double t_on = st.num("start_s", ms.start_s, "a time >= 0 (s; default drive.start_s)", non_negative);
  if (type == "direct") {
    drive.starter = machine::DirectOnLine{V, f, t_on};
  } else if (type == "star_delta") {
    machine::StarDelta sd;
    sd.V_line_V = V;
    sd.f_Hz = f;
    sd.t_on_s = t_on;
    sd.switch_speed_rad_s = st.num("switch_speed_rpm", 1e300, "a motor speed > 0 (rev/min)", positive) * 2 * std::numbers::pi / 60;
    sd.switch_time_s = st.num("switch_time_s", 1e300, "a time > 0 (s)", positive);
    sd.dead_time_s = st.num("dead_time_s", 0.0, "a time >= 0 (s)", non_negative);
    drive.starter = sd;
  } else {
    machine::VfdRamp v;
    v.V_base_V = V;
    v.f_base_Hz = f;
    v.f_start_Hz = st.num("start_frequency_Hz", 0.0, "a frequency >= 0 (Hz)", non_negative);
    v.f_target_Hz = st.num("frequency_Hz", f, "a frequency > 0 (Hz)", positive);
    // shaft_rpm: the frequency whose synchronous speed, through the gearbox, is this shaft speed
    // (the shaft then runs below it by the load's slip)
    if (st.has("shaft_rpm")) {
      if (st.has("frequency_Hz")) st.fail("shaft_rpm", "either frequency_Hz or shaft_rpm, not both");
      const double n = st.num("shaft_rpm", "a target shaft speed > 0 (rev/min)", positive);
      v.f_target_Hz = n * ms.train.gear.ratio * drive.motor.poles / 120.0;
    }
    v.ramp_time_s = st.num("ramp_s", 5.0, "a ramp time >= 0 (s)", non_negative);
    v.V_boost_V = st.num("boost_V", 0.0, "a boost voltage >= 0 (V)", non_negative);
    v.t_on_s = t_on;
    drive.starter = v;
  }
  st.finish();
  ms.motor.motor = drive;
}

void read_protection(Obj& d, machine::Protection& p) {
  if (!d.has("protection")) return;
  Obj o = d.child("protection", true);
  if (o.has("overcurrent")) {
    Obj c = o.child("overcurrent", true);
    p.overcurrent.enabled = true;
    p.overcurrent.I_rated_A = c.num("rated_current_A", "the rated current > 0 (A)", positive);
    p.overcurrent.multiple = c.num("multiple", 10.0, "a multiple of the rated current > 1", [](double x) { return x > 1; });
    p.overcurrent.delay_s = c.num("delay_s", 0.0, "a delay >= 0 (s)", non_negative);
    c.finish();
  }
  if (o.has("thermal")) {
    Obj c = o.child("thermal", true);
    p.thermal.enabled = true;
    p.thermal.I_set_A = c.num("rated_current_A", "the current setting > 0 (A)", positive);
    p.thermal.trip_class_s = c.num("class_s", 10.0, "a trip class (10, 20, 30 s at 7.2 I_set)", positive);
    c.finish();
  }
  o.finish();
}

// The shaft's inertia about its axis from the driven wall's closed mesh and a
// density (machine/mass_properties.hpp): exact for the polyhedron.
void shaft_inertia_from_mesh(Obj& sh, const dem::Wall& w, const dem::MaterialTable& mats, MachineSpec& ms) {
  if (w.kind != dem::Wall::Kind::mesh)
    sh.fail("inertia_kg_m2", "the shaft's moment of inertia about its axis > 0 (kg m^2): wall '" + w.name +
                                 "' has no mesh to compute it from (a density does so only for a mesh, screw or housing wall)");
  const std::string key = sh.has("density_kg_m3") ? "density_kg_m3" : "inertia_kg_m2";
  const double rho = sh.num("density_kg_m3", mats.material(w.material).density_kg_m3,
                            "the density of the shaft's solid > 0 (kg/m^3; default: the wall material's)", positive);
  const machine::MeshMassProperties mp = machine::mesh_mass_properties(w.mesh->vertices(), w.mesh->triangles());
  if (!mp.closed())
    sh.fail(key, "a closed mesh to compute the inertia from, but wall '" + w.name + "' has " + std::to_string(mp.unpaired_edges) +
                     " edges without their opposite (open or inconsistently wound): it encloses no volume; give "
                     "inertia_kg_m2, or close the mesh in a mesh tool");
  if (!(mp.volume_m3 > 0))
    sh.fail(key, "a mesh with outward normals, but wall '" + w.name + "' encloses a negative volume; flip its normals, or give inertia_kg_m2");
  ms.shaft_density_kg_m3 = rho;
  ms.shaft_mass_kg = rho * mp.volume_m3;
  ms.train.screw_inertia_kg_m2 = machine::moment_about_axis_kg_m2(mp, rho, ms.coupling.axis_point_m, ms.coupling.axis);
}

std::string sci3(double x) {
  std::ostringstream s;
  s.precision(3);
  s << x;
  return s.str();
}

// The machine's axis must be the driven wall's own: a cylinder's axis, or the
// rotation axis found from a mesh's geometry (geometry/inspect.hpp; a mesh with
// none found is not checked).  Limits: 1 degree between the directions (the
// finder's error on a triangulated CAD auger is ~0.3 degrees), and half the
// smallest particle radius between the lines at the wall's two ends (an offset
// e makes the wall's surface wobble by +-e each turn, so the clearance to the
// housing that the particles see pulses by 2e).
void check_shaft_axis(Obj& sh, const dem::Wall& w, const coupling::ShaftCouplingParams& c, double rmin) {
  Vec3 p, d;
  std::vector<Vec3> ends;  // points on the wall's axis at its ends
  std::string what;
  if (w.kind == dem::Wall::Kind::cylinder) {
    p = w.axis_point;
    d = w.axis;
    ends = {p};
    if (std::isfinite(w.extent_lo) && std::fabs(w.extent_lo) < 1e299) ends = {p + w.extent_lo * d, p + w.extent_hi * d};
    what = "the cylinder's axis";
  } else if (w.kind == dem::Wall::Kind::mesh) {
    geometry::InspectOptions opt;
    const geometry::MeshReport rep = geometry::inspect(*w.mesh, opt);
    if (!rep.axis.found) return;
    p = rep.axis.axis.point_m;
    d = rep.axis.axis.direction;
    double lo = 1e300, hi = -1e300;
    for (const Vec3& x : w.mesh->vertices()) {
      lo = std::min(lo, dot(x - p, d));
      hi = std::max(hi, dot(x - p, d));
    }
    ends = {p + lo * d, p + hi * d};
    what = "the rotation axis found in its mesh";
  } else {
    return;
  }
  auto shown = [](const Vec3& v) {
    auto x = [](double a) { return sci3(std::fabs(a) < 1e-12 ? 0.0 : a); };
    std::string s = "[";  // appended, not "[" + ...: GCC 12 reports a false -Wrestrict for literal + string&&
    s += x(v.x) + ", " + x(v.y) + ", " + x(v.z) + "]";
    return s;
  };
  const std::string found = what + " (through " + shown(p) + " m along " + shown(d) +
                            "); set axis_point_m and axis to that axis (augur mesh inspect shows a mesh's axis)";
  const double angle_deg = std::acos(std::min(1.0, std::fabs(dot(normalized(c.axis), d)))) * 180 / std::numbers::pi;
  if (angle_deg > 1.0)
    sh.fail("axis", "the axis of wall '" + w.name + "' within 1 degree, but " + shown(c.axis) + " is " + sci3(angle_deg) +
                        " degrees off " + found);
  double off = 0;
  for (const Vec3& e : ends) off = std::max(off, norm(cross(e - c.axis_point_m, normalized(c.axis))));
  if (off > 0.5 * rmin)
    sh.fail("axis_point_m", "the axis of wall '" + w.name + "' within half the smallest particle radius (" + sci3(0.5 * rmin) +
                                " m), but the axis through " + shown(c.axis_point_m) + " passes " + sci3(off) +
                                " m (at the wall's end) from " + found);
}

// A turning mesh must be a fine enough polygon for the particles: a facet of its
// outer envelope (the flight tips, within 10 % of the largest radius about the
// axis) cuts inside the swept circle by its sagitta s = (r_a + r_b)/2 - r_mid (an
// edge of length l at radius R: s = l^2 / (8R)), so the clearance to the housing
// that the particles see pulses by s as the wall turns.  Edges whose two
// triangles face radially (within 30 degrees) are measured; s must stay below a
// fifth of the smallest particle radius.
void check_faceting(Obj& sh, const dem::Wall& w, const coupling::ShaftCouplingParams& c, double rmin) {
  if (w.kind != dem::Wall::Kind::mesh) return;
  const dem::TriMesh& m = *w.mesh;
  const Vec3 d = normalized(c.axis), p = c.axis_point_m;
  auto radial = [&](const Vec3& x) { return x - p - dot(x - p, d) * d; };
  auto unit_normal = [&](int t) { return normalized(cross(m.vertex(t, 1) - m.vertex(t, 0), m.vertex(t, 2) - m.vertex(t, 0))); };
  double r_out = 0;
  for (const Vec3& x : m.vertices()) r_out = std::max(r_out, norm(radial(x)));
  double worst = 0, worst_len = 0, worst_r = 0;
  for (int t = 0; t < static_cast<int>(m.num_triangles()); ++t)
    for (int k = 0; k < 3; ++k) {
      const auto [b, e] = m.edge_triangles(m.edge_id(t, k));
      if (e - b != 2 || b[0] != t) continue;  // each interior edge once
      const Vec3 xa = m.vertex(t, k), xb = m.vertex(t, (k + 1) % 3);
      const Vec3 rm = radial(0.5 * (xa + xb));
      if (std::min(norm(radial(xa)), norm(radial(xb))) < 0.9 * r_out || !(norm(rm) > 0)) continue;
      const Vec3 u = normalized(rm);
      if (std::fabs(dot(unit_normal(b[0]), u)) < 0.866 || std::fabs(dot(unit_normal(b[1]), u)) < 0.866) continue;
      const double s = std::fabs(0.5 * (norm(radial(xa)) + norm(radial(xb))) - norm(rm));
      if (s > worst) {
        worst = s;
        worst_len = norm(xb - xa);
        worst_r = norm(rm);
      }
    }
  if (worst > 0.2 * rmin)
    sh.fail("wall", "a mesh fine enough for the particles, but wall '" + w.name + "''s facets cut " + sci3(worst) +
                        " m inside its surface of revolution (an edge of " + sci3(worst_len) + " m at radius " + sci3(worst_r) +
                        " m), above a fifth of the smallest particle radius (" + sci3(0.2 * rmin) +
                        " m); refine it to edges <= sqrt(1.6 R r) = " + sci3(std::sqrt(1.6 * worst_r * rmin)) +
                        " m there (target_edge_m, or a finer export / deflection_m)");
}

// machine: the driven shaft, its drive train and drive (docs/scenario_format.md).
// rmin: the smallest particle radius (axis and mesh checks).
void read_machine(Obj& root, Scenario& sc, double rmin) {
  if (!root.has("machine")) return;
  Obj mo = root.child("machine", true);
  MachineSpec ms;
  dem::Model& m = sc.model;
  {
    Obj sh = mo.child("shaft", true);
    ms.wall_name = sh.str("wall", "", true);
    std::size_t w = m.walls.size();
    for (std::size_t k = 0; k < m.walls.size(); ++k)
      if (m.walls[k].name == ms.wall_name) w = k;
    if (w == m.walls.size()) sh.fail("wall", "the name of a wall defined under walls");
    if (m.walls[w].motion.kind != dem::WallMotion::Kind::external)
      sh.fail("wall", "a wall with motion: {type: external} (the drive train moves it)");
    ms.coupling.wall = w;
    ms.coupling.axis_point_m = sh.vec3("axis_point_m", {}, true);
    ms.coupling.axis = sh.direction("axis", {}, true);
    check_shaft_axis(sh, m.walls[w], ms.coupling, rmin);
    check_faceting(sh, m.walls[w], ms.coupling, rmin);
    m.walls[w].moment_point = ms.coupling.axis_point_m;  // its torque is reported about the axis
    m.walls[w].motion.axis_point_m = ms.coupling.axis_point_m;  // the train turns it about this axis: the
    m.walls[w].motion.axis = ms.coupling.axis;                   // tight bound of dem::surface_travel
    // the shaft's inertia: given, or from the wall's mesh and a density
    if (sh.has("inertia_kg_m2")) {
      if (sh.has("density_kg_m3"))
        sh.fail("density_kg_m3", "no density with inertia_kg_m2 given: one of the two (a density computes the inertia from the wall's mesh)");
      ms.train.screw_inertia_kg_m2 = sh.num("inertia_kg_m2", "the shaft's moment of inertia about its axis > 0 (kg m^2)", positive);
    } else {
      shaft_inertia_from_mesh(sh, m.walls[w], m.materials, ms);
    }
    ms.train.screw_bearing = read_bearing(sh, "bearing");
    read_seal(sh, machine::Shaft::screw, ms.train.parts);
    read_load_bearing(sh, ms.train.parts);
    read_drag(sh, machine::Shaft::screw, ms.train.parts);
    sh.finish();
  }
  {
    Obj g = mo.child("gearbox", false);
    machine::Gearbox& gb = ms.train.gear;
    gb.ratio = g.num("ratio", 1.0, "a gear ratio > 0 (motor speed / shaft speed; the sense of rotation is the sign of shaft.axis)", positive);
    gb.efficiency_rated = g.num("efficiency", 1.0, "an efficiency in (0, 1] at the rated torque", [](double e) { return e > 0 && e <= 1; });
    gb.no_load_loss_torque_Nm = g.num("no_load_loss_Nm", 0.0, "a loss torque >= 0 at the input (N m)", non_negative);
    gb.rated_output_torque_Nm = g.num("rated_output_torque_Nm", 0.0, "a torque > 0 (N m)", positive);
    gb.J_input_kg_m2 = g.num("input_inertia_kg_m2", 0.0, "an inertia >= 0 (kg m^2)", non_negative);
    gb.J_output_kg_m2 = g.num("output_inertia_kg_m2", 0.0, "an inertia >= 0 (kg m^2)", non_negative);
    gb.losses_on = g.boolean("losses", gb.efficiency_rated < 1 || gb.no_load_loss_torque_Nm > 0);
    try {
      machine::validate(gb);
    } catch (const machine::DriveError& e) {
      const std::string k = e.field() == "no_load_loss_torque_Nm" ? "no_load_loss_Nm"
                            : e.field() == "rated_output_torque_Nm" ? "rated_output_torque_Nm"
                                                                    : "efficiency";
      g.fail(k, std::string("consistent gearbox data: ") + e.what());
    }
    g.finish();
  }
  Obj c = mo.child("coupling", true);
  {
    const std::string type = c.choice("type", "torsional", {"torsional", "rigid"});
    if (type == "rigid") {
      ms.train.coupling = {false, 0, 0};  // no torsional mode: rotor and screw turn as one through the gearbox
      for (const char* k : {"stiffness_Nm_rad", "damping_Nm_s_rad"})
        if (c.has(k)) c.fail(k, "no torsional parameters with type: rigid (remove it, or use type: torsional)");
    } else {
      ms.train.coupling.compliant = true;
      ms.train.coupling.stiffness_Nm_rad = c.num("stiffness_Nm_rad", "a torsional stiffness > 0 (N m/rad), or type: rigid", positive);
      ms.train.coupling.damping_Nm_s_rad = c.num("damping_Nm_s_rad", 0.0, "a torsional damping >= 0 (N m s/rad)", non_negative);
    }
    ms.coupling.interval_steps = static_cast<int>(c.integer("interval_steps", 10, 1, 100000));
    if (c.has("limiter")) {
      Obj l = c.child("limiter", true);
      const std::string kind = l.choice("type", "", {"slip_clutch", "shear_pin"});
      ms.train.limiter.kind = kind == "slip_clutch" ? machine::TorqueLimiterKind::slip_clutch : machine::TorqueLimiterKind::shear_pin;
      ms.train.limiter.limit_Nm = l.num("limit_Nm", "the slip or shear torque > 0 (N m)", positive);
      l.finish();
    }
    read_backlash(c, ms.train.parts);
  }
  {
    Obj d = mo.child("drive", true);
    const std::string type = d.choice("type", "", {"speed", "induction", "dc"});
    ms.drive = type == "speed" ? DriveKind::speed : type == "induction" ? DriveKind::induction : DriveKind::dc;
    ms.train.rotor_bearing = read_bearing(d, "bearing");
    read_seal(d, machine::Shaft::rotor, ms.train.parts);
    read_drag(d, machine::Shaft::rotor, ms.train.parts);
    ms.start_s = d.num("start_s", 0.0, "a time >= 0 (s)", non_negative);
    double rotor_J = 0;
    if (ms.drive == DriveKind::speed) {
      ms.speed_rpm = d.num("rpm", "the shaft speed (rev/min)", any);
      ms.ramp_s = d.num("ramp_s", 0.0, "a ramp time >= 0 (s)", non_negative);
    } else if (ms.drive == DriveKind::induction) {
      read_induction(d, ms);
      rotor_J = ms.motor.motor.index() == 1 ? std::get<machine::InductionDrive>(ms.motor.motor).motor.J_rotor_kg_m2 : 0;
    } else {
      machine::DcMotor dc;
      dc.V_armature_V = d.num("voltage_V", "the armature voltage > 0 (V)", positive);
      dc.R_armature_ohm = d.num("resistance_ohm", "the armature resistance > 0 (ohm)", positive);
      dc.k_torque_Nm_A = d.num("torque_constant_Nm_A", "the torque constant > 0 (N m/A = V s/rad)", positive);
      dc.L_armature_H = d.num("inductance_H", 0.0, "the armature inductance >= 0 (H)", non_negative);
      dc.J_rotor_kg_m2 = d.num("motor_inertia_kg_m2", 0.0, "the armature inertia >= 0 (kg m^2)", non_negative);
      dc.ramp_time_s = d.num("ramp_s", 0.0, "a voltage ramp time >= 0 (s)", non_negative);
      dc.t_on_s = ms.start_s;
      rotor_J = dc.J_rotor_kg_m2;
      ms.motor.motor = dc;
    }
    if (ms.drive != DriveKind::speed) read_protection(d, ms.motor.protection);
    // the rotor side of the train: motor rotor plus gearbox input, if given apart
    ms.train.rotor_inertia_kg_m2 = d.num("rotor_inertia_kg_m2", rotor_J,
                                         "the motor rotor's moment of inertia > 0 (kg m^2; the gearbox's input_inertia_kg_m2 and output_inertia_kg_m2 are added to it)", positive);
    if (!(ms.train.rotor_inertia_kg_m2 > 0)) d.fail("rotor_inertia_kg_m2", "the rotor-side moment of inertia > 0 (kg m^2)");
    try {
      if (ms.drive != DriveKind::speed) machine::validate(ms.motor);
    } catch (const std::exception& e) {
      d.fail("type", std::string("consistent drive data: ") + e.what());
    }
    d.finish();
  }
  // The staggered exchange holds the screw speed for K dt while the DEM steps
  // (coupling/dem_shaft_exchange.hpp): a torsional mode omega_c = sqrt(k (1/J_s + 1/(N^2 J_r)))
  // sees it through a zero-order hold, with a phase lag omega_c K dt / 2 that feeds
  // energy into the mode.  omega_c K dt <= 0.2 keeps the lag below 0.1 rad (6 degrees)
  // and the held amplitude within 0.2 % (sinc(0.1)).  Bullet's own step is bounded apart
  // (ShaftTrain::max_step_s sub-steps it); sub-steps cannot shorten the exchange.
  if (ms.train.coupling.compliant) {
    constexpr double kMaxOmegaDt = 0.2;
    const double N = ms.train.gear.ratio, Jr = ms.train.rotor_inertia_kg_m2 + machine::gearbox_reflected_inertia_kg_m2(ms.train.gear);
    // an ideal speed source holds the rotor: the mode is then the screw's on the spring alone
    const double Jr_out = ms.drive == DriveKind::speed ? std::numeric_limits<double>::infinity() : N * N * Jr;
    const double wc = machine::coupling_natural_frequency_rad_s(ms.train.coupling, Jr_out, ms.train.screw_inertia_kg_m2);
    const double span = ms.coupling.interval_steps * m.dt_s;
    ms.coupling_omega_dt = wc * span;
    if (ms.coupling_omega_dt > kMaxOmegaDt) {
      const int k_ok = static_cast<int>(std::floor(kMaxOmegaDt / (wc * m.dt_s)));
      const double stiff_ok = ms.train.coupling.stiffness_Nm_rad * std::pow(kMaxOmegaDt / ms.coupling_omega_dt, 2);
      c.fail(c.has("interval_steps") ? "interval_steps" : "stiffness_Nm_rad",
             "an exchange interval short against the torsional mode: omega_c K dt = " + sci3(ms.coupling_omega_dt) + " > " +
                 sci3(kMaxOmegaDt) + (ms.drive == DriveKind::speed ? " (omega_c = sqrt(k / J_s), the speed source holding the rotor, = " : " (omega_c = sqrt(k (1/J_s + 1/(N^2 J_r))) = ") + sci3(wc) + " rad/s, K dt = " + sci3(span) +
                 " s); " + (k_ok >= 1 ? "lower interval_steps to " + std::to_string(k_ok) + ", " : std::string()) +
                 "lower stiffness_Nm_rad to " + sci3(stiff_ok) + ", or use type: rigid");
    }
  }
  c.finish();
  mo.finish();
  sc.machine = ms;
}

Vec3 region_centre(const dem::Region& r) {
  return r.kind == dem::Region::Kind::box ? 0.5 * (r.lo + r.hi) : r.base_center + 0.5 * r.height * r.axis;
}

// The driven screw: its swept cylinder about the shaft axis (from the mesh's
// vertices), its shaft diameter and pitch (the parameters of a type: screw
// wall, or the inspection of a mesh file); then the estimates: section.
void read_screw(Obj& root, Scenario& sc, const std::vector<MeshOrigin>& meshes) {
  const MeshOrigin* mo = nullptr;
  if (sc.machine)
    for (const MeshOrigin& m : meshes)
      if (m.wall == sc.machine->coupling.wall) mo = &m;
  if (mo) {
    const dem::TriMesh& tm = *sc.model.walls[mo->wall].mesh;
    const Vec3 p = sc.machine->coupling.axis_point_m, a = sc.machine->coupling.axis;
    // axial extent and outer radius about the shaft axis
    double lo = 1e300, hi = -1e300, r2 = 0;
    for (const Vec3& v : tm.vertices()) {
      const double s = dot(v - p, a);
      lo = std::min(lo, s);
      hi = std::max(hi, s);
      r2 = std::max(r2, norm2(v - p - s * a));
    }
    ScrewSpec spec;
    double d = 0, pitch = 0;
    if (mo->screw) {
      const geometry::ScrewParams& sp = *mo->screw;
      d = sp.shaft_diameter_m;
      // variable pitch: the mean over the length
      constexpr int kSamples = 64;
      if (sp.pitch_schedule.empty())
        pitch = sp.pitch_m;
      else
        for (int k = 0; k < kSamples; ++k) pitch += sp.pitch_at((k + 0.5) / kSamples * sp.length_m) / kSamples;
      spec.source = "params";
    } else {
      geometry::InspectOptions io;
      io.axis = geometry::Axis{p, a};
      const geometry::MeshReport rep = geometry::inspect(tm, io);
      if (rep.screw.is_screw) {
        d = rep.screw.shaft_diameter_m;
        pitch = rep.screw.pitch_m;
      }
      spec.source = "inspection";
    }
    if (pitch > 0 && hi > lo) {
      spec.swept = {p + lo * a, a, std::sqrt(r2), hi - lo, 0.5 * d};
      // conveying direction: towards the first outlet; incline: above the horizontal
      Vec3 dir = a;
      if (!sc.model.outlets.empty() && dot(region_centre(sc.model.outlets[0].region) - (p + 0.5 * (lo + hi) * a), a) < 0)
        dir = -1.0 * a;
      const double g = norm(sc.model.gravity_m_s2);
      const double up = g > 0 ? -dot(dir, sc.model.gravity_m_s2) / g : 0.0;
      spec.geometry = {2 * std::sqrt(r2), d, pitch, hi - lo, std::asin(std::clamp(up, -1.0, 1.0)) + 0.0};  // + 0: no -0
      sc.screw = spec;
    }
  }
  BulkMaterial& b = sc.estimates;
  // the conveyed material: the first inlet's, else the first fill's
  const int mat = !sc.model.inlets.empty() ? sc.model.inlets[0].material : sc.fills.empty() ? 0 : sc.fills[0].material;
  b.bulk_density_kg_m3 = sc.bulk_density_kg_m3[static_cast<std::size_t>(mat)];
  if (sc.machine) b.drive_efficiency = sc.machine->train.gear.efficiency_rated;
  if (!root.has("estimates")) return;
  if (!sc.screw)
    root.fail("estimates", "no estimates: section, or a machine whose shaft wall is a screw (type: screw, or a mesh file "
                           "that `augur mesh inspect` reads as a screw about the shaft axis)");
  Obj e = root.child("estimates", false);
  b.bulk_density_kg_m3 = e.num("bulk_density_kg_m3", b.bulk_density_kg_m3, "a bulk density > 0 (kg/m^3)", positive);
  b.loading_class = e.choice("loading_class", b.loading_class, {"15", "30A", "30B", "45", "95"});
  b.material_factor = e.num("material_factor", b.material_factor, "the CEMA material factor F_m > 0", positive);
  b.progress_resistance = e.num("progress_resistance", b.progress_resistance, "the ISO 7119 progress resistance lambda > 0", positive);
  b.hanger_bearing_factor = e.num("hanger_bearing_factor", b.hanger_bearing_factor, "the CEMA hanger bearing factor F_b > 0", positive);
  b.flight_factor = e.num("flight_factor", b.flight_factor, "the CEMA flight factor F_f > 0", positive);
  b.paddle_factor = e.num("paddle_factor", b.paddle_factor, "the CEMA paddle factor F_p > 0", positive);
  b.diameter_factor = e.num("diameter_factor", b.diameter_factor, "the CEMA diameter factor F_d > 0", positive);
  b.overload_factor = e.num("overload_factor", b.overload_factor, "the CEMA overload factor F_o >= 1", [](double x) { return x >= 1; });
  b.drive_efficiency = e.num("drive_efficiency", b.drive_efficiency, "a drive efficiency in (0, 1]", [](double x) { return x > 0 && x <= 1; });
  e.finish();
}
}  // namespace

// The lab: section (augur lab): the bulk-density test's vessel, the repose test's base.
void read_lab(Obj& root, Scenario& sc) {
  if (!root.has("lab")) return;
  Obj l = root.child("lab", true);
  sc.lab.line = l.line();
  const Vec3 g = sc.model.gravity_m_s2;
  const bool has_g = norm(g) > 0;
  const Vec3 up = has_g ? -1.0 / norm(g) * g : Vec3{0, 0, 1};
  if (l.has("bulk_density")) {
    Obj b = l.child("bulk_density", true);
    Obj v = b.child("vessel", true);
    lab::Vessel ves;
    ves.base_centre_m = v.vec3("base_m", {}, true);
    ves.axis = v.direction("axis", up);
    if (has_g && dot(ves.axis, up) < 0.999)
      v.fail("axis", "the vessel's axis pointing up, against gravity (within 2.5 degrees): the rim is level");
    ves.radius_m = v.num("radius_m", "the vessel's inner radius > 0 (m)", positive);
    ves.height_m = v.num("height_m", "the rim's height above the base > 0 (m)", positive);
    const Vec3 top = ves.base_centre_m + ves.height_m * ves.axis;
    if (!sc.model.domain.contains(ves.base_centre_m) || !sc.model.domain.contains(top))
      v.fail("base_m", "a vessel inside the domain (its base and rim centre)");
    v.finish();
    b.finish();
    sc.lab.bulk_density = ves;
  }
  if (l.has("repose")) {
    Obj r = l.child("repose", true);
    if (!has_g) r.fail("base", "a heap needs gravity (the base is level, across it)");
    Obj base = r.child("base", true);
    lab::HeapBase hb;
    hb.up = up;
    hb.centre_m = base.vec3("centre_m", {}, true);
    hb.radius_m = base.num("radius_m", "the base disc's radius > 0 (m)", positive);
    if (!sc.model.domain.contains(hb.centre_m)) base.fail("centre_m", "a base centre inside the domain");
    base.finish();
    hb.sectors = static_cast<int>(r.integer("sectors", 16, 3, 360));
    hb.fit_from = r.num("fit_from", hb.fit_from, "a fraction in [0, 1) of the base radius", [](double x) { return x >= 0 && x < 1; });
    const double from = hb.fit_from;
    hb.fit_to = r.num("fit_to", hb.fit_to, "a fraction of the base radius in (fit_from, 1.5]",
                      [from](double x) { return x > from && x <= 1.5; });
    r.finish();
    sc.lab.repose = hb;
  }
  if (l.has("shear")) {
    Obj r = l.child("shear", true);
    ShearLab sh;
    auto wall = [&](const std::string& key) {
      const std::string name = r.str(key, "", true);
      for (std::size_t w = 0; w < sc.model.walls.size(); ++w)
        if (sc.model.walls[w].name == name) return w;
      r.fail(key, "the name of a wall of the scenario");
    };
    sh.plate_wall = wall("plate");
    sh.plate = sc.model.walls[sh.plate_wall].name;
    const dem::Wall& plate = sc.model.walls[sh.plate_wall];
    const dem::WallMotion& pm = plate.motion;
    if (plate.kind != dem::Wall::Kind::plane || pm.kind != dem::WallMotion::Kind::translate || norm(pm.velocity_m_s) == 0 ||
        std::fabs(dot(pm.velocity_m_s, plate.normal)) > 1e-9 * norm(pm.velocity_m_s))
      r.fail("plate", "a plane wall with motion: {type: translate, velocity_m_s: ...} in its own plane (the sheared plate)");
    sh.box.normal = plate.normal;
    sh.box.speed_m_s = norm(pm.velocity_m_s);
    sh.box.direction = (1.0 / sh.box.speed_m_s) * pm.velocity_m_s;
    sh.box.start_s = pm.start_s;
    const std::size_t lid = wall("lid");
    sh.lid = sc.model.walls[lid].name;
    if (sc.model.walls[lid].motion.kind != dem::WallMotion::Kind::load)
      r.fail("lid", "a wall with motion: {type: load, axis: ..., force_N: ..., max_speed_m_s: ...}: a shear box needs a normal load");
    if (sc.model.walls[lid].kind == dem::Wall::Kind::plane && dot(sc.model.walls[lid].motion.axis, sc.model.walls[lid].normal) <= 0)
      r.fail("lid", "a lid whose motion.axis points along its normal, into the sample (it would back away from it)");
    sh.load_N = sc.model.walls[lid].motion.force_N;
    sh.box.area_m2 = r.num("area_m2", "the box's cross-section > 0 (m^2): the normal stress is F_N / area_m2", positive);
    sh.box.at_m = r.num("at_displacement_m", sh.box.at_m, "a displacement > 0 (m) of the second reading (the paper: 10 % of the box)",
                        positive);
    sh.box.smooth_m = r.num("smooth_m", sh.box.smooth_m, "a displacement > 0 (m) over which the curve is averaged", positive);
    const double travel = sh.box.speed_m_s * (sc.end_s - sh.box.start_s);
    if (travel < sh.box.at_m)
      r.fail("at_displacement_m", "a displacement the plate reaches by time.end_s (it travels " + number_text(travel) + " m)");
    r.finish();
    sc.lab.shear = sh;
  }
  l.finish();
}

Scenario parse_scenario(const std::string& text, const std::string& path, const std::vector<std::string>& overrides) {
  Source src{path, {}, {}};
  check_nesting(text, path);
  if (auto e = strict_yaml_error(text, path)) throw ScenarioError(*e);
  YAML::Node doc;
  try {
    doc = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(path + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
  if (!doc.IsMap()) throw ScenarioError(path + ":1: expected a mapping of keys (augur: 1, time:, materials:, ...)");
  for (const auto& kv : overrides) apply_override(doc, kv, src);

  Scenario sc;
  sc.path = path;
  try {
    YAML::Emitter em;
    em << doc;
    sc.text = em.c_str();
  } catch (const YAML::Exception&) {
    sc.text = text;
  }
  Obj root(src, doc, "");
  const std::int64_t version = root.integer("augur", -1, std::numeric_limits<std::int64_t>::min(), std::numeric_limits<std::int64_t>::max());
  if (version != 1) root.fail("augur", "the scenario format version this program reads: augur: 1 (required)");
  // the run's name names its folder runs/<name>: one path component of plain characters
  const bool named = root.has("name");
  sc.name = root.str("name", std::filesystem::path(path).stem().string());
  if (!valid_name(sc.name) || sc.name == "." || sc.name == "..") {
    const std::string rule = "a run name of letters, digits and _ . + - other than '.' and '..' (it names the folder runs/<name>)";
    if (named) root.fail("name", rule);
    throw ScenarioError(path + ": the file name gives the run name '" + sc.name + "', which cannot name a folder: give name: " +
                        rule);
  }
  sc.seed = static_cast<std::uint64_t>(root.integer("seed", 1, 0, std::numeric_limits<std::int64_t>::max()));
  dem::Model& m = sc.model;

  // contact law
  {
    Obj c = root.child("contact", false);
    m.contact.normal = c.choice("normal", "hertz", dem::normal_law_names());
    m.contact.damping = c.choice("damping", "restitution", dem::damping_law_names());
    m.contact.tangential = c.choice("tangential", "mindlin", dem::tangential_law_names());
    m.contact.rolling = c.choice("rolling", "none", dem::rolling_law_names());
    m.contact.cohesion = c.choice("cohesion", "none", dem::cohesion_law_names());
    m.contact.rolling_torque_on_walls = c.boolean("rolling_torque_on_walls", true);
    // which normal force caps the sliding friction (dem/material.hpp CoulombLimit): elastic, the
    // rigid-body result (the default), or total, the peer codes' (LIGGGHTS, LAMMPS, EDEM)
    m.contact.coulomb_limit = c.choice("coulomb_limit", "elastic", {"elastic", "total"}) == "total" ? dem::CoulombLimit::total
                                                                                                     : dem::CoulombLimit::elastic;
    if (const std::string why = dem::composition_problem(m.contact); !why.empty()) {
      if (m.contact.rolling != "none" && m.contact.tangential == "none")
        c.fail("rolling", "rolling: none with tangential: none (" + why + ")");
      c.fail("cohesion", "a cohesion law that composes with normal: " + m.contact.normal + " (" + why + ")");
    }
    c.finish();
  }

  // materials and interactions
  {
    std::vector<Obj> mats = root.list("materials", true);
    if (mats.empty()) root.fail("materials", "at least one material");
    for (Obj& o : mats) {
      dem::Material mat;
      mat.name = o.str("name", "", true);
      if (m.materials.find(mat.name) >= 0) o.fail("name", "a material name not used before");
      mat.youngs_modulus_Pa = o.num("youngs_modulus_Pa", "a Young's modulus > 0 (Pa)", positive);
      mat.poisson_ratio = o.num("poisson_ratio", "a Poisson ratio in (-1, 0.5)", [](double v) { return v > -1 && v < 0.5; });
      mat.density_kg_m3 = o.num("density_kg_m3", "a density > 0 (kg/m^3)", positive);
      // bulk density of a heap of these particles (hold-up, fill level, estimates): default a loose random packing
      sc.bulk_density_kg_m3.push_back(o.num("bulk_density_kg_m3", kDefaultSolidFraction * mat.density_kg_m3,
                                            "a bulk density in (0, density_kg_m3] (kg/m^3)",
                                            [&](double b) { return b > 0 && b <= mat.density_kg_m3; }));
      o.finish();
      m.materials.add(mat);
    }
    Obj inter = root.child("interactions", false);
    dem::Interaction dflt;
    {
      Obj d = inter.child("default", false);
      dflt = read_interaction(d, dem::Interaction{}, m.contact, true);
      d.finish();
    }
    m.materials.set_all_interactions(dflt);
    std::map<std::pair<int, int>, std::string> given;  // each pair once: a second would silently win
    for (Obj& p : inter.list("pairs")) {
      const YAML::Node names = p.node("materials");
      if (!names.IsSequence() || names.size() != 2) p.fail("materials", "two material names [a, b]");
      int id[2];
      for (int k = 0; k < 2; ++k) {
        id[k] = names[k].IsScalar() ? m.materials.find(names[k].Scalar()) : -1;
        if (id[k] < 0) p.fail("materials", "two names defined under materials");
      }
      const auto [at, fresh] = given.emplace(std::minmax(id[0], id[1]), p.path());
      if (!fresh) p.fail("materials", "a pair not given already (" + at->second + " sets the same two materials)");
      m.materials.set_interaction(id[0], id[1], read_interaction(p, dflt, m.contact, false));
      p.finish();
    }
    inter.finish();
  }

  // domain, gravity, walls
  {
    Obj d = root.child("domain", true);
    m.domain.lo = d.vec3("lo_m", {}, true);
    m.domain.hi = d.vec3("hi_m", {}, true);
    for (int k = 0; k < 3; ++k)
      if (!(m.domain.hi[k] > m.domain.lo[k])) d.fail("hi_m", "every component larger than lo_m's");
    if (d.has("periodic")) {
      const YAML::Node p = d.node("periodic");
      if (!p.IsSequence() || p.size() != 3) d.fail("periodic", "three booleans [x, y, z]");
      for (int k = 0; k < 3; ++k) {
        bool b = false;
        if (!p[k].IsScalar() || !YAML::convert<bool>::decode(p[k], b)) d.fail("periodic", "three booleans [x, y, z]");
        m.domain.periodic[static_cast<std::size_t>(k)] = b;
      }
    }
    d.finish();
  }
  m.gravity_m_s2 = root.vec3("gravity_m_s2", {0, 0, -9.81});
  std::vector<MeshOrigin> meshes;
  read_walls(root, m, std::filesystem::path(path).parent_path(), meshes);

  // particles: fills, inlets, outlets
  double rmax = 0, rmin = 1e300, vmax = 0;
  std::set<int> used;
  auto note_size = [&](const dem::SizeDistribution& s, int mat, const Vec3& v, double jitter) {
    rmax = std::max(rmax, 0.5 * s.max_diameter());
    rmin = std::min(rmin, 0.5 * s.min_diameter());
    used.insert(mat);
    vmax = std::max(vmax, augur::norm(v) + std::sqrt(3.0) * jitter);
  };
  // a fill or inlet region must lie in the domain (along its closed axes): what it places
  // outside is lost at once
  std::vector<std::pair<Obj, dem::Region>> placed;
  auto inside_domain = [&](Obj& o, const dem::Region& r) {
    Vec3 lo, hi;
    r.bounds(lo, hi);
    const double tol = 1e-9 * augur::norm(m.domain.hi - m.domain.lo);
    for (int k = 0; k < 3; ++k)
      if (!m.domain.periodic[static_cast<std::size_t>(k)] && (lo[k] < m.domain.lo[k] - tol || hi[k] > m.domain.hi[k] + tol))
        o.fail("region", "a region inside the domain (lo_m [" + number_text(m.domain.lo.x) + ", " + number_text(m.domain.lo.y) +
                             ", " + number_text(m.domain.lo.z) + "], hi_m [" + number_text(m.domain.hi.x) + ", " +
                             number_text(m.domain.hi.y) + ", " + number_text(m.domain.hi.z) +
                             "]): the particles it places outside are lost at once");
    placed.emplace_back(o, r);  // checked against the walls' sides once the meshes are checked (below)
  };
  // a fill or inlet region must not lie wholly on a wall's solid side (inside a
  // closed mesh, behind a plane), where nothing can be placed
  auto on_particle_side = [&](Obj& o, const dem::Region& r) {
    augur::Rng rng(0x5eed);
    const dem::WallState at_start;  // t = 0: every body frame is the world frame
    for (const dem::Wall& w : m.walls) {
      int solid = 0;
      constexpr int kSamples = 256;
      for (int k = 0; k < kSamples; ++k) solid += dem::on_solid_side(w, at_start, r.sample(rng)) ? 1 : 0;
      if (solid == kSamples)
        o.fail("region", "a region on the particles' side of wall '" + w.name + "': every point of it lies " +
                             (w.kind == dem::Wall::Kind::mesh ? "inside the solid that the closed mesh bounds"
                                                              : "on the wall's far side") +
                             " (the particles live where a mesh's normals and a plane's normal point, inside or "
                             "outside a cylinder as it says), so nothing can be placed there");
    }
  };
  std::set<std::string> names;
  for (Obj& o : root.list("fill")) {
    dem::Fill f;
    f.name = o.str("name", "fill" + std::to_string(sc.fills.size()));
    if (!names.insert(f.name).second) o.fail("name", "a name not used before");
    f.region = read_region(o, "region");
    inside_domain(o, f.region);
    const bool count = o.has("count"), mass = o.has("mass_kg");
    if (count == mass) o.fail("count", "exactly one of count (particles) or mass_kg");
    if (count) f.count = o.integer("count", 0, 1, 100'000'000);
    if (mass) f.mass_kg = o.num("mass_kg", "a mass > 0 (kg)", positive);
    f.material = read_material_ref(o, m.materials);
    f.size = read_size(o);
    f.pattern = o.choice("pattern", "random", {"random", "lattice"}) == "lattice" ? dem::Fill::Pattern::lattice
                                                                                  : dem::Fill::Pattern::random;
    f.lattice_jitter_m = o.num("lattice_jitter_m", 0.0, "a distance >= 0 (m)", non_negative);
    f.velocity_m_s = o.vec3("velocity_m_s", {});
    f.velocity_jitter_m_s = o.num("velocity_jitter_m_s", 0.0, "a speed >= 0 (m/s)", non_negative);
    note_size(f.size, f.material, f.velocity_m_s, f.velocity_jitter_m_s);
    sc.fill_lines.push_back(o.line());
    o.finish();
    sc.fills.push_back(std::move(f));
  }
  for (Obj& o : root.list("inlets")) {
    dem::Inlet in;
    in.name = o.str("name", "inlet" + std::to_string(m.inlets.size()));
    if (!names.insert(in.name).second) o.fail("name", "a name not used before");
    in.region = read_region(o, "region");
    inside_domain(o, in.region);
    in.mass_rate_kg_s = o.num("mass_rate_kg_s", "a mass rate > 0 (kg/s)", positive);
    in.start_s = o.num("start_s", 0.0, "a time >= 0 (s)", non_negative);
    in.stop_s = o.num("stop_s", 1e300, "a time > start_s (s)", [&](double t) { return t > in.start_s; });
    in.total_mass_kg = o.num("total_mass_kg", 1e300, "a mass > 0 (kg)", positive);
    in.interval_s = o.num("interval_s", 0.0, "a time >= 0 (s; 0: automatic)", non_negative);
    in.material = read_material_ref(o, m.materials);
    in.size = read_size(o);
    in.velocity_m_s = o.vec3("velocity_m_s", {});
    in.velocity_jitter_m_s = o.num("velocity_jitter_m_s", 0.0, "a speed >= 0 (m/s)", non_negative);
    in.fall_from_top = o.boolean("fall_from_top", false);
    double fall_m_s = 0;  // the most a fall from the region's top adds (its bounding box's diagonal)
    if (in.fall_from_top) {
      Vec3 lo, hi;
      in.region.bounds(lo, hi);
      fall_m_s = std::sqrt(2 * augur::norm(m.gravity_m_s2) * augur::norm(hi - lo));
    }
    note_size(in.size, in.material, in.velocity_m_s, in.velocity_jitter_m_s + fall_m_s / std::sqrt(3.0));
    o.finish();
    m.inlets.push_back(std::move(in));
  }
  for (Obj& o : root.list("outlets")) {
    dem::Outlet out;
    out.name = o.str("name", "outlet" + std::to_string(m.outlets.size()));
    if (!valid_name(out.name)) o.fail("name", kNameRule);
    if (!names.insert(out.name).second) o.fail("name", "a name not used before");
    out.region = read_region(o, "region");
    sc.load_cell_tau_s.push_back(o.num("load_cell_tau_s", kDefaultLoadCellTau_s, "a load-cell time constant > 0 (s)", positive));
    o.finish();
    m.outlets.push_back(std::move(out));
  }
  if (used.empty()) root.fail("fill", "at least one fill or inlet that creates particles");
  m.max_radius_m = rmax;
  // a mesh must be of a size the particles can meet: not far smaller than one
  // particle, not thousands of kilometres of particles across, not finer than
  // a hundredth of a particle on average (a wrong unit scale does all three)
  for (const MeshOrigin& mo : meshes) {
    const dem::TriMesh& tm = *m.walls[mo.wall].mesh;
    const Vec3 ext = tm.bounds_hi() - tm.bounds_lo();
    const double size = std::max({ext.x, ext.y, ext.z});
    auto fail = [&](const std::string& why) {
      throw ScenarioError(path + ":" + std::to_string(mo.line) + ": walls: '" + m.walls[mo.wall].name + "' (" + mo.what +
                          "): " + why + "; check unit_scale (file units to metres) or the particle sizes");
    };
    std::ostringstream d;
    d.precision(3);
    d << "the mesh is " << size << " m across and the particles " << 2 * rmin << "-" << 2 * rmax << " m";
    if (size < 2 * rmin) fail(d.str() + ": far too small for the particles");
    if (size > 1e4 * 2 * rmax) fail(d.str() + ": far too large for the particles");
    if (auto why = geometry::mesh_domain_mismatch(tm, m.domain.lo, m.domain.hi)) fail(*why);
    if (tm.mean_edge_length() < 0.01 * 2 * rmin)
      fail("its mean triangle edge (" + std::to_string(tm.mean_edge_length()) + " m) is below a hundredth of the smallest particle");
  }
  for (auto& [o, r] : placed) on_particle_side(o, r);

  // neighbour search
  {
    Obj nb = root.child("neighbour", false);
    m.skin_m = nb.num("skin_m", 0.4 * rmax, "a Verlet skin > 0 (m)", positive);
    nb.finish();
  }

  // time
  {
    Obj t = root.child("time", true);
    sc.end_s = t.num("end_s", "a simulated duration > 0 (s)", positive);
    double fall = 0;
    for (int k = 0; k < 3; ++k) fall += std::fabs(m.gravity_m_s2[k]) * (m.domain.hi[k] - m.domain.lo[k]);
    // the fastest prescribed wall surface moves particles as fast (a coupled shaft's speed is checked as it runs)
    for (const dem::Wall& w : m.walls) {
      if (w.motion.kind == dem::WallMotion::Kind::rotate)
        vmax = std::max(vmax, std::fabs(w.motion.omega_rad_s) * w.reach(m.domain.lo, m.domain.hi).radial_m);
      else if (w.motion.kind == dem::WallMotion::Kind::translate)
        vmax = std::max(vmax, augur::norm(w.motion.velocity_m_s));
    }
    const double v_default = std::max({vmax, std::sqrt(2 * fall), 0.1});
    const double v_impact = t.num("impact_speed_m_s", v_default, "a speed > 0 (m/s) for the Hertz contact time", positive);
    sc.step_bound = step_bound(m, rmin, v_impact, std::vector<int>(used.begin(), used.end()));
    const StepBound& b = sc.step_bound;
    const bool by_fraction = t.has("rayleigh_fraction"), by_value = t.has("step_s");
    if (by_fraction == by_value) t.fail("step_s", "exactly one of step_s (s) or rayleigh_fraction (of the Rayleigh time)");
    auto sci = [](double x) {
      std::ostringstream s;
      s.precision(3);
      s << x;
      return s.str();
    };
    const std::string why = "; the bound is min(0.5 t_R, t_H/10) = " + sci(b.bound_s) + " s from the Rayleigh time t_R = " +
                            sci(b.rayleigh_time_s) + " s and the Hertz contact time t_H = " + sci(b.contact_time_s) +
                            " s at " + sci(b.impact_speed_m_s) + " m/s; a larger step makes contacts unstable or inaccurate";
    if (by_fraction) {
      const double f = t.num("rayleigh_fraction", "a fraction in (0, 0.5] of the Rayleigh time" + why,
                             [](double x) { return x > 0 && x <= 0.5; });
      m.dt_s = f * b.rayleigh_time_s;
      if (m.dt_s > b.bound_s) t.fail("rayleigh_fraction", "a fraction giving a step <= " + sci(b.bound_s) + " s" + why);
    } else {
      m.dt_s = t.num("step_s", "a time step in (0, " + sci(b.bound_s) + "] s" + why,
                     [&](double x) { return x > 0 && x <= b.bound_s; });
    }
    if (sc.end_s / m.dt_s > 1e12) t.fail("end_s", "fewer than 1e12 steps");
    // t_H(v) = t_H(v0) (v0 / v)^(1/5) reaches 10 dt at this speed
    sc.step_bound.speed_limit_m_s = m.contact.normal == "hooke"
                                        ? INFINITY
                                        : b.impact_speed_m_s * std::pow(b.contact_time_s / (10 * m.dt_s), 5);
    const double end = sc.end_s;
    sc.steady_from_s = t.num("steady_from_s", 0.5 * end, "a start of the steady-state window in [0, end_s) (s)",
                             [end](double x) { return x >= 0 && x < end; });
    if (t.has("stop_at_rest")) {
      Obj r = t.child("stop_at_rest", true);
      RestCriterion c;
      c.rms_speed_m_s = r.num("rms_speed_m_s", "an rms particle speed > 0 (m/s): below it the bed is at rest", positive);
      c.hold_s = r.num("hold_s", "a time > 0 (s) for which the rms speed must stay below rms_speed_m_s", positive);
      c.after_s = r.num("after_s", 0.0, "a time in [0, end_s) (s) before which the run does not stop (the pour's end)",
                        [end](double x) { return x >= 0 && x < end; });
      r.finish();
      sc.stop_at_rest = c;
    }
    t.finish();
  }

  read_machine(root, sc, rmin);
  read_screw(root, sc, meshes);

  // output
  {
    Obj o = root.child("output", false);
    sc.snapshot_interval_s = o.num("snapshot_interval_s", sc.end_s / 50, "an interval >= 0 (s; 0: first and last only)", non_negative);
    sc.series_interval_s = o.num("series_interval_s", sc.end_s / 1000, "an interval > 0 (s)", positive);
    // the contact-dissipation tally of the energy balance (a force kernel of its own, ~10 % slower)
    sc.model.energy_tally = o.boolean("energy_balance", false);
    o.finish();
  }

  read_lab(root, sc);

  // health: a run that breaks a limit ends "failed" (app/health.hpp)
  {
    Obj h = root.child("health", false);
    HealthLimits& l = sc.health;
    const std::string off = " (1e300 switches the check off)";
    l.max_overlap_ratio = h.num("max_overlap_ratio", l.max_overlap_ratio, "a ratio > 0 of the particle radius" + off, positive);
    l.max_lost_fraction = h.num("max_lost_fraction", l.max_lost_fraction, "a fraction > 0 of the mass inserted" + off, positive);
    l.max_energy_residual =
        h.num("max_energy_residual", l.max_energy_residual, "a fraction > 0 of the energy exchanged" + off, positive);
    l.max_speed_ratio = h.num("max_speed_ratio", l.max_speed_ratio,
                              "a ratio > 0 of the speed at which the Hertz contact time is 10 steps" + off, positive);
    h.finish();
  }

  // sensors: observers of any series column (app/sensors.hpp Sensor)
  {
    std::set<std::string> taken;
    for (Obj& o : root.list("sensors")) {
      SensorSpec s;
      s.name = o.str("name", "", true);
      if (!valid_name(s.name)) o.fail("name", kNameRule);
      if (!taken.insert(s.name).second) o.fail("name", "a sensor name not used before");
      s.channel = o.str("channel", "", true);
      s.tau_s = o.num("tau_s", 0.0, "a first-order filter time constant >= 0 (s; 0: none)", non_negative);
      s.delay_s = o.num("delay_s", 0.0, "a delay >= 0 (s; whole series rows)", non_negative);
      s.gain = o.num("gain", 1.0, "a finite gain", any);
      s.offset = o.num("offset", 0.0, "a finite offset in the channel's unit", any);
      s.noise_std = o.num("noise_std", 0.0, "a standard deviation >= 0 in the channel's unit", non_negative);
      s.resolution = o.num("resolution", 0.0, "a quantisation step >= 0 in the channel's unit (0: none)", non_negative);
      s.seed = static_cast<std::uint64_t>(o.integer("seed", static_cast<std::int64_t>(sc.seed * 1000 + sc.sensors.size() + 1), 0,
                                                    std::numeric_limits<std::int64_t>::max()));
      sc.sensor_lines.push_back(o.line());
      o.finish();
      sc.sensors.push_back(std::move(s));
    }
  }
  root.finish();
  // Scenario::params: the first reading of each key path
  std::set<std::string> seen;
  for (ScenarioParam& p : src.params)
    if (seen.insert(p.path).second) sc.params.push_back(std::move(p));
  return sc;
}

Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw ScenarioError(path + ": no such scenario file; expected a YAML file (see scenarios/ for examples)");
  if (auto e = scenario_file_error(path)) throw ScenarioError(*e);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(path + ": cannot be opened for reading; check its permissions");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_scenario(ss.str(), path, overrides);
}

std::string numbered_key_path(const std::string& scenario_text, const std::string& key) {
  if (key.find('[') == std::string::npos) return key;
  YAML::Node doc;
  try {
    doc = YAML::Load(scenario_text);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(key + ": the scenario is not YAML: " + e.msg);
  }
  return numbered_path(doc, key, key);
}

std::string fill_location(const Scenario& s, std::size_t k) {
  const int line = k < s.fill_lines.size() ? s.fill_lines[k] : 0;
  return s.path + ":" + std::to_string(line) + ": fill[" + std::to_string(k) + "]";
}

}  // namespace augur::app
