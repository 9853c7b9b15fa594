#include "geometry/mesh_command.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <stdexcept>

#include "geometry/inspect.hpp"
#include "geometry/mesh_io.hpp"
#include "geometry/screw.hpp"

namespace augur::geometry {

namespace {

constexpr int kOk = 0, kFailed = 1, kBad = 2;

const char* kMeshHelp = R"(usage: augur mesh <command> [options]

commands:
  screw     generate a screw (shaft and helical flights) as STL or OBJ   (augur mesh screw --help)
  housing   generate a tube or U-trough housing with inlet and outlet     (augur mesh housing --help)
  inspect   check a mesh or CAD file and report its axis and screw data  (augur mesh inspect --help)
)";

const char* kScrewHelp = R"(usage: augur mesh screw --out FILE.stl|.obj --outer-diameter D --shaft-diameter d
                         (--pitch P | --pitch-schedule z:p,z:p,...) --thickness t --length L [options]

Writes a watertight, outward-oriented screw: a shaft closed by end caps and 1-3 helical
flights of axial thickness t, the flights ending short of the shaft ends.  Coordinates in
the output file are metres (scenario: unit_scale: 1).

options (lengths in metres, or in --unit):
  --starts N             number of flights, 1, 2 or 3 (default 1)
  --hand right|left      (default right)
  --pitch-schedule ...   variable pitch: knots z:pitch along the axis, linear in between
  --cutout C             flight-free shaft length at the outlet end (default 0)
  --axis-point x,y,z     inlet end of the shaft (default 0,0,0)
  --axis x,y,z           direction towards the outlet end (default 0,0,1)
  --edge E               triangle edge length (default: --particle-diameter, else D/32)
  --particle-diameter d  size triangles to the particles: edge = d
  --unit mm|cm|m|in|F    unit of the numbers given (default m)
  --help                 this text
)";

const char* kHousingHelp = R"(usage: augur mesh housing --out FILE.stl|.obj --screw-diameter D --length L [options]

Writes a closed, thick-walled housing for a screw of outer diameter D: a tube or a U-trough
(half-round bottom, vertical sides, flat cover) with end plates at 0 and L along the axis,
an inlet opening in the top at the inlet end (optionally a hopper above it) and an outlet
opening in the bottom at the far end.  Output coordinates in metres.

options (lengths in metres, or in --unit):
  --shape tube|trough    (default trough)
  --clearance c          radial gap between flight tips and the inner wall (default D/20)
  --wall w               wall thickness (default D/30)
  --height h             trough: axis to inner cover (default: inner radius)
  --inlet-start s        axial start of the inlet (default D/4)
  --inlet-length l       (default D)      --inlet-width b    (default 0.7 of the inner width)
  --outlet-length l      (default D; ends D/4 before the far plate)  --outlet-width b
  --hopper-height h      rectangular hopper of this height above the inlet (trough only)
  --axis-point x,y,z     the screw's inlet end on the axis (default 0,0,0)
  --axis x,y,z           axis direction (default 0,0,1)
  --up x,y,z             direction of the cover and inlet (default 0,1,0)
  --edge E | --particle-diameter d    triangle size (default D/32)
  --unit mm|cm|m|in|F    unit of the numbers given (default m)
  --help                 this text
)";

const char* kInspectHelp = R"(usage: augur mesh inspect FILE [--unit mm|cm|m|in|F] [--json] [--particle-diameter D]
                          [--axis-point x,y,z --axis-dir x,y,z] [--no-axis] [--deflection M]

Reports what to confirm before a run: triangle count, bounds, watertightness (open and
non-manifold edges), normals (inconsistent or inward), degenerate and duplicate triangles,
connected bodies, triangle size against the particles, the rotation axis found from the
geometry (point and direction; never assumed to pass through the origin or the centroid)
and, for a screw, outer and shaft diameters, pitch, length, number of starts and hand.

FILE: STEP (.step/.stp) and IGES (.iges/.igs) through OpenCASCADE, in the file's own units;
STL, OBJ, PLY through assimp, which need --unit; glTF (metres) and 3MF (mm).

options:
  --unit U               file unit for STL/OBJ/PLY: mm, cm, m, in, ft or metres per unit
  --json                 the report as one JSON object on stdout
  --particle-diameter D  judge triangle sizes and the mesh size against particles of D metres;
                         STEP/IGES are tessellated with a deflection of D/5
  --axis-point, --axis-dir  use this axis instead of detecting one (metres, world frame)
  --no-axis              checks only (a fixed housing)
  --deflection M         STEP/IGES tessellation tolerance in metres
Exit code 2 for a missing, unreadable or unsupported file, a missing unit, no plausible
rotation axis, or a mesh far too large or small for the particles.
)";

struct BadArgs {
  std::string msg;
};

bool is_help(const std::string& a) { return a == "--help" || a == "-h" || a == "help"; }

std::string value_of(const std::vector<std::string>& a, std::size_t& i) {
  if (i + 1 >= a.size()) throw BadArgs{a[i] + " needs a value"};
  return a[++i];
}

double number(const std::string& opt, const std::string& v) {
  try {
    std::size_t used = 0;
    const double x = std::stod(v, &used);
    if (used == v.size() && std::isfinite(x)) return x;
  } catch (const std::exception&) {
  }
  throw BadArgs{opt + " " + v + ": expected a number"};
}

// multiplies every number in a list value ("x,y,z" or "z:p,z:p") by s
std::string scaled(const std::string& opt, const std::string& v, double s) {
  std::string out, tok;
  auto flush = [&]() {
    if (tok.empty()) return;
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", number(opt, tok) * s);
    out += b;
    tok.clear();
  };
  for (char c : v) {
    if (c == ',' || c == ':' || c == ' ') {
      flush();
      out += c;
    } else {
      tok += c;
    }
  }
  flush();
  return out;
}

enum class Kind { length, lengths, plain };
struct Flag {
  const char* flag;
  const char* key;
  Kind kind;
};

std::map<std::string, std::string> parse_params(const std::vector<std::string>& a, const std::vector<Flag>& flags,
                                                const char* help, std::string& out_path, const char* cmd) {
  double unit = 1;
  std::vector<std::pair<const Flag*, std::string>> given;
  double particle = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (is_help(a[i])) {
      std::fputs(help, stdout);
      throw kOk;
    }
    if (a[i] == "--out") {
      out_path = value_of(a, i);
      continue;
    }
    if (a[i] == "--unit") {
      try {
        unit = parse_unit(value_of(a, i));
      } catch (const GeometryError& e) {
        throw BadArgs{e.what()};
      }
      continue;
    }
    if (a[i] == "--particle-diameter") {
      const std::string v = value_of(a, i);
      particle = number("--particle-diameter", v);
      continue;
    }
    const Flag* f = nullptr;
    for (const auto& x : flags)
      if (a[i] == x.flag) f = &x;
    if (!f) throw BadArgs{"unknown option " + a[i] + " (see augur mesh " + cmd + " --help)"};
    given.push_back({f, value_of(a, i)});
  }
  if (out_path.empty()) throw BadArgs{std::string("give the output file: --out FILE.stl (see augur mesh ") + cmd + " --help)"};
  std::map<std::string, std::string> kv;
  for (const auto& [f, v] : given)
    kv[f->key] = f->kind == Kind::plain ? v : scaled(f->flag, v, unit);
  if (particle > 0 && !kv.count("target_edge_m")) {
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", particle * unit);
    kv["target_edge_m"] = b;
  }
  return kv;
}

void write_out(const dem::TriMesh& m, const std::string& path) {
  if (!m.issues().empty()) throw std::runtime_error("generated mesh has a problem: " + m.issues()[0].what);
  write_mesh(m, path);
}

int cmd_screw(const std::vector<std::string>& a) {
  static const std::vector<Flag> flags = {
      {"--outer-diameter", "outer_diameter_m", Kind::length}, {"--shaft-diameter", "shaft_diameter_m", Kind::length},
      {"--pitch", "pitch_m", Kind::length},                   {"--pitch-schedule", "pitch_schedule", Kind::lengths},
      {"--thickness", "flight_thickness_m", Kind::length},    {"--length", "length_m", Kind::length},
      {"--starts", "starts", Kind::plain},                    {"--hand", "hand", Kind::plain},
      {"--axis-point", "axis_point_m", Kind::lengths},        {"--axis", "axis", Kind::plain},
      {"--cutout", "flight_cutout_m", Kind::length},          {"--edge", "target_edge_m", Kind::length}};
  std::string out;
  const auto kv = parse_params(a, flags, kScrewHelp, out, "screw");
  for (const char* req : {"outer_diameter_m", "shaft_diameter_m", "flight_thickness_m", "length_m"})
    if (!kv.count(req)) throw BadArgs{std::string("missing ") + req + " (see augur mesh screw --help)"};
  if (!kv.count("pitch_m") && !kv.count("pitch_schedule")) throw BadArgs{"give --pitch P or --pitch-schedule z:p,..."};
  ScrewParams p;
  try {
    p = screw_params_from_map(kv);
  } catch (const std::invalid_argument& e) {
    throw BadArgs{std::string("screw parameter ") + e.what()};
  }
  const dem::TriMesh m = make_screw(p);
  write_out(m, out);
  std::printf("%s: screw, %zu triangles, watertight, metres (scenario: unit_scale: 1)\n", out.c_str(), m.num_triangles());
  return kOk;
}

int cmd_housing(const std::vector<std::string>& a) {
  static const std::vector<Flag> flags = {
      {"--shape", "shape", Kind::plain},
      {"--screw-diameter", "screw_outer_diameter_m", Kind::length},
      {"--clearance", "clearance_m", Kind::length},
      {"--length", "length_m", Kind::length},
      {"--wall", "wall_thickness_m", Kind::length},
      {"--height", "trough_height_m", Kind::length},
      {"--inlet-start", "inlet_start_m", Kind::length},
      {"--inlet-length", "inlet_length_m", Kind::length},
      {"--inlet-width", "inlet_width_m", Kind::length},
      {"--outlet-length", "outlet_length_m", Kind::length},
      {"--outlet-width", "outlet_width_m", Kind::length},
      {"--hopper-height", "hopper_height_m", Kind::length},
      {"--axis-point", "axis_point_m", Kind::lengths},
      {"--axis", "axis", Kind::plain},
      {"--up", "up", Kind::plain},
      {"--edge", "target_edge_m", Kind::length}};
  std::string out;
  auto kv = parse_params(a, flags, kHousingHelp, out, "housing");
  for (const char* req : {"screw_outer_diameter_m", "length_m"})
    if (!kv.count(req)) throw BadArgs{std::string("missing ") + req + " (see augur mesh housing --help)"};
  const double D = std::stod(kv["screw_outer_diameter_m"]);
  char b[40];
  if (!kv.count("clearance_m")) {
    std::snprintf(b, sizeof b, "%.17g", D / 20);
    kv["clearance_m"] = b;
  }
  if (!kv.count("wall_thickness_m")) {
    std::snprintf(b, sizeof b, "%.17g", D / 30);
    kv["wall_thickness_m"] = b;
  }
  HousingParams p;
  try {
    p = housing_params_from_map(kv);
  } catch (const std::invalid_argument& e) {
    throw BadArgs{std::string("housing parameter ") + e.what()};
  }
  const dem::TriMesh m = make_housing(p);
  write_out(m, out);
  std::printf("%s: %s housing, %zu triangles, watertight, metres (scenario: unit_scale: 1)\n", out.c_str(),
              p.shape == HousingParams::Shape::tube ? "tube" : "trough", m.num_triangles());
  return kOk;
}

Vec3 parse_vec(const std::string& opt, const std::string& v) {
  std::string s = v;
  for (char& c : s)
    if (c == ',') c = ' ';
  std::istringstream in(s);
  std::vector<double> x;
  for (std::string w; in >> w;) x.push_back(number(opt, w));
  if (x.size() != 3) throw BadArgs{opt + " " + v + ": expected x,y,z"};
  return {x[0], x[1], x[2]};
}

int cmd_inspect(const std::vector<std::string>& a) {
  std::string file;
  CadOptions co;
  InspectOptions io;
  bool json = false;
  std::optional<Vec3> ap, ad;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (is_help(a[i])) {
      std::fputs(kInspectHelp, stdout);
      return kOk;
    } else if (a[i] == "--unit") {
      try {
        co.unit_scale = parse_unit(value_of(a, i));
      } catch (const GeometryError& e) {
        throw BadArgs{e.what()};
      }
    } else if (a[i] == "--json") {
      json = true;
    } else if (a[i] == "--particle-diameter") {
      const std::string v = value_of(a, i);
      io.particle_diameter_m = co.particle_diameter_m = number("--particle-diameter", v);
      if (!(io.particle_diameter_m > 0)) throw BadArgs{"--particle-diameter " + v + ": expected a positive diameter in metres"};
    } else if (a[i] == "--deflection") {
      const std::string v = value_of(a, i);
      co.linear_deflection_m = number("--deflection", v);
      if (!(co.linear_deflection_m > 0))  // 0 would silently mean "the default" (issue 8 part 3, item 12)
        throw BadArgs{"--deflection " + v + ": expected a positive tessellation tolerance in metres"};
    } else if (a[i] == "--axis-point") {
      const std::string v = value_of(a, i);
      ap = parse_vec("--axis-point", v);
    } else if (a[i] == "--axis-dir") {
      const std::string v = value_of(a, i);
      ad = parse_vec("--axis-dir", v);
      if (!(norm(*ad) > 0)) throw BadArgs{"--axis-dir " + v + ": expected a non-zero direction"};
    } else if (a[i] == "--no-axis") {
      io.find_axis = false;
    } else if (a[i].rfind("--", 0) == 0) {
      throw BadArgs{"unknown option " + a[i] + " (see augur mesh inspect --help)"};
    } else if (file.empty()) {
      file = a[i];
    } else {
      throw BadArgs{"one file only (got " + file + " and " + a[i] + ")"};
    }
  }
  if (file.empty()) throw BadArgs{"give a file: augur mesh inspect FILE (see augur mesh inspect --help)"};
  if (ap.has_value() != ad.has_value()) throw BadArgs{"give both --axis-point and --axis-dir, or neither"};
  if (ap) io.axis = Axis{*ap, *ad};
  const dem::TriMesh m = load_cad(file, co);
  MeshReport r = inspect(m, io);
  r.source = file;
  std::fputs(json ? report_json(r).c_str() : report_text(r).c_str(), stdout);
  if (r.unusable) return std::fprintf(stderr, "augur: mesh inspect: %s: %s\n", file.c_str(), r.warnings.front().c_str()), kBad;
  if (r.size_mismatch) {
    std::fprintf(stderr, "augur: mesh inspect: %s: %s\n", file.c_str(), r.warnings.back().c_str());
    return kBad;
  }
  if (io.find_axis && !r.axis.found) {
    std::fprintf(stderr, "augur: mesh inspect: %s: %s\n", file.c_str(), r.axis.why_not.c_str());
    return kBad;
  }
  return kOk;
}

}  // namespace

int mesh_command(const std::vector<std::string>& args) {
  try {
    if (args.empty() || is_help(args[0])) {
      std::fputs(kMeshHelp, args.empty() ? stderr : stdout);
      return args.empty() ? kBad : kOk;
    }
    const std::vector<std::string> rest(args.begin() + 1, args.end());
    if (args[0] == "screw") return cmd_screw(rest);
    if (args[0] == "housing") return cmd_housing(rest);
    if (args[0] == "inspect") return cmd_inspect(rest);
    throw BadArgs{"unknown mesh command '" + args[0] + "' (see augur mesh --help)"};
  } catch (int code) {
    return code;
  } catch (const BadArgs& e) {
    std::fprintf(stderr, "augur: mesh: %s\n", e.msg.c_str());
    return kBad;
  } catch (const GeometryError& e) {
    std::fprintf(stderr, "augur: mesh: %s\n", e.what());
    return kBad;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "augur: mesh: %s\n", e.what());
    return kBad;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "augur: mesh: failed: %s\n", e.what());
    return kFailed;
  }
}

}  // namespace augur::geometry
