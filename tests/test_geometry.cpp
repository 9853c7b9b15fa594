// Screw geometry (issue #3): parametric screws and housings are watertight and
// outward; inspection recovers the generating parameters within 1 %; the
// third-party fish-feeder auger and a STEP file of our own are read and
// measured correctly; bad input gives exit code 2 with a message naming the
// file and the fix.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <regex>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "geometry/inspect.hpp"
#include "geometry/mesh_command.hpp"
#include "geometry/mesh_io.hpp"
#include "geometry/screw.hpp"

namespace g = augur::geometry;
using augur::Vec3;
using augur::dem::TriMesh;

namespace {

const std::string kSrc = AUGUR_SOURCE_DIR;
const std::string kFish = kSrc + "/assets/third_party/fish_feeder/fish_feeder_auger.stl";
const std::string kFishBody = kSrc + "/assets/third_party/fish_feeder/fish_feeder_body.stl";

std::string tmp(const std::string& name) {
  const auto dir = std::filesystem::path(AUGUR_BINARY_DIR) / "test_geometry";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

double rel(double got, double want) { return std::fabs(got - want) / std::fabs(want); }

// distance from point q to the line (p, unit d)
double line_dist(const Vec3& q, const Vec3& p, const Vec3& d) { return norm(cross(q - p, d)); }

void expect_closed(const TriMesh& m, const char* what) {
  EXPECT_TRUE(m.issues().empty()) << what << ": " << (m.issues().empty() ? "" : m.issues()[0].what);
  EXPECT_EQ(m.num_open_edges(), 0) << what;
  const g::MeshReport r = g::inspect(m, {.particle_diameter_m = 0, .axis = {}, .find_axis = false});
  EXPECT_EQ(r.nonmanifold_edges, 0) << what;
  EXPECT_EQ(r.duplicate, 0) << what;
  EXPECT_EQ(r.bodies, 1) << what;
  EXPECT_GT(r.volume_m3, 0) << what << ": normals must point outward";
}

// run `augur mesh ...` and capture its exit code and stderr
[[maybe_unused]] int run_mesh(const std::vector<std::string>& args, std::string* err = nullptr) {
  testing::internal::CaptureStderr();
  testing::internal::CaptureStdout();
  const int rc = g::mesh_command(args);
  const std::string e = testing::internal::GetCapturedStderr();
  testing::internal::GetCapturedStdout();
  if (err) *err = e;
  return rc;
}

struct Case {
  const char* name;
  g::ScrewParams p;
};

std::vector<Case> sweep() {
  std::vector<Case> cs;
  g::ScrewParams a;  // catalogue-like, on the z axis through the origin
  a.outer_diameter_m = 0.1;
  a.shaft_diameter_m = 0.04;
  a.pitch_m = 0.1;
  a.flight_thickness_m = 0.005;
  a.length_m = 0.5;
  a.target_edge_m = 0.006;
  cs.push_back({"one start, right, z axis", a});
  g::ScrewParams b = a;  // two starts, left hand, tilted axis far off the origin
  b.outer_diameter_m = 0.2;
  b.shaft_diameter_m = 0.06;
  b.pitch_m = 0.15;
  b.flight_thickness_m = 0.008;
  b.length_m = 0.6;
  b.starts = 2;
  b.hand = g::Hand::left;
  b.axis_point_m = {1.2, -0.5, 0.3};
  b.axis = normalized(Vec3{1, 0.3, -0.2});
  b.target_edge_m = 0.01;
  cs.push_back({"two starts, left, tilted off-origin axis", b});
  g::ScrewParams c = a;  // small, three starts, short pitch, flight cut out at the outlet
  c.outer_diameter_m = 0.05;
  c.shaft_diameter_m = 0.025;
  c.pitch_m = 0.06;
  c.flight_thickness_m = 0.003;
  c.length_m = 0.2;
  c.starts = 3;
  c.axis_point_m = {-0.3, 0.2, 1.0};
  c.axis = normalized(Vec3{0.2, 1, 0.1});
  c.flight_cutout_m = 0.03;
  c.target_edge_m = 0.003;
  cs.push_back({"three starts, cut-out, tilted", c});
  g::ScrewParams d = a;  // short and fat: shorter than its diameter
  d.outer_diameter_m = 0.3;
  d.shaft_diameter_m = 0.1;
  d.pitch_m = 0.12;
  d.flight_thickness_m = 0.01;
  d.length_m = 0.25;
  d.axis_point_m = {0.05, 0.4, -0.2};
  d.axis = normalized(Vec3{0, 1, 1});
  d.target_edge_m = 0.015;
  cs.push_back({"shorter than its diameter", d});
  return cs;
}

}  // namespace

// Every generated screw is one closed, outward, manifold surface, and inspect
// gives back its axis and parameters.  Tolerance 1 % (issue #3); starts and
// hand exactly; the axis within 0.5 % of the radius and 0.3 degrees.
TEST(Geometry, ScrewParametersAreRecovered) {
  for (const auto& [name, p] : sweep()) {
    SCOPED_TRACE(name);
    const TriMesh m = g::make_screw(p);
    expect_closed(m, name);
    const g::MeshReport r = g::inspect(m);
    ASSERT_TRUE(r.axis.found) << r.axis.why_not;
    ASSERT_TRUE(r.screw.is_screw) << r.screw.why_not;
    const Vec3 d = normalized(p.axis);
    const double R = 0.5 * p.outer_diameter_m;
    const double off = line_dist(r.axis.axis.point_m, p.axis_point_m, d);
    const double ang = std::acos(std::min(1.0, std::fabs(dot(r.axis.axis.direction, d))));
    const auto& s = r.screw;
    std::printf("  %-42s axis off %.2e R, %.2e rad; D %+.3f%%, d %+.3f%%, pitch %+.3f%%, L %+.3f%%, starts %d, %s\n",
                name, off / R, ang, 100 * (s.outer_diameter_m / p.outer_diameter_m - 1),
                100 * (s.shaft_diameter_m / p.shaft_diameter_m - 1), 100 * (s.pitch_m / p.pitch_m - 1),
                100 * (s.length_m / p.length_m - 1), s.starts, s.hand == g::Hand::right ? "right" : "left");
    EXPECT_LT(off, 0.005 * R);
    EXPECT_LT(ang, 0.3 * std::numbers::pi / 180);
    EXPECT_LT(rel(s.outer_diameter_m, p.outer_diameter_m), 0.01);
    EXPECT_LT(rel(s.shaft_diameter_m, p.shaft_diameter_m), 0.01);
    EXPECT_LT(rel(s.pitch_m, p.pitch_m), 0.01);
    EXPECT_LT(rel(s.length_m, p.length_m), 0.01);
    EXPECT_EQ(s.starts, p.starts);
    EXPECT_EQ(s.hand, p.hand);
    EXPECT_FALSE(s.variable_pitch);
    // the reported point is on the axis at the inlet end
    EXPECT_LT(std::fabs(dot(r.axis.axis.point_m - p.axis_point_m, d)), 0.01 * p.length_m);
  }
}

// Variable pitch: a schedule from 0.06 m to 0.12 m; the report shows the range.
TEST(Geometry, VariablePitchIsReported) {
  g::ScrewParams p;
  p.outer_diameter_m = 0.1;
  p.shaft_diameter_m = 0.03;
  p.pitch_schedule = {{0.0, 0.06}, {0.6, 0.12}};
  p.flight_thickness_m = 0.004;
  p.length_m = 0.6;
  p.hand = g::Hand::left;
  p.target_edge_m = 0.006;
  const TriMesh m = g::make_screw(p);
  expect_closed(m, "variable pitch");
  const g::MeshReport r = g::inspect(m);
  ASSERT_TRUE(r.screw.is_screw);
  EXPECT_TRUE(r.screw.variable_pitch);
  EXPECT_EQ(r.screw.hand, g::Hand::left);
  EXPECT_EQ(r.screw.starts, 1);
  EXPECT_LT(r.screw.pitch_min_m, 0.075);
  EXPECT_GT(r.screw.pitch_max_m, 0.105);
  EXPECT_LT(rel(r.screw.outer_diameter_m, 0.1), 0.01);
}

// The resolution flag sets the triangle size.
TEST(Geometry, EdgeLengthFollowsTheTarget) {
  g::ScrewParams p = sweep()[0].p;
  for (const double e : {0.004, 0.01}) {
    p.target_edge_m = e;
    const TriMesh m = g::make_screw(p);
    EXPECT_LT(m.max_edge_length(), 2.0 * e);
    EXPECT_GT(m.mean_edge_length(), 0.3 * e);
    EXPECT_LT(m.mean_edge_length(), 1.2 * e);
  }
}

TEST(Geometry, HousingsAreClosed) {
  g::HousingParams h;
  h.screw_outer_diameter_m = 0.1;
  h.clearance_m = 0.005;
  h.length_m = 0.5;
  h.wall_thickness_m = 0.004;
  h.target_edge_m = 0.008;
  h.shape = g::HousingParams::Shape::tube;
  expect_closed(g::make_housing(h), "tube");
  h.shape = g::HousingParams::Shape::trough;
  expect_closed(g::make_housing(h), "trough");
  h.hopper_height_m = 0.1;
  h.axis_point_m = {0.3, -0.1, 0.2};
  h.axis = {1, 0, 0};
  h.up = {0, 0, 1};
  const TriMesh m = g::make_housing(h);
  expect_closed(m, "trough with hopper");
  // the inner wall clears the flight tips by the clearance: no vertex inside radius R + c
  double rmin = INFINITY;
  for (const auto& v : m.vertices()) {
    const Vec3 q = v - h.axis_point_m;
    if (q.x > 0.001 && q.x < h.length_m - 0.001) rmin = std::min(rmin, std::hypot(q.y, q.z));
  }
  EXPECT_NEAR(rmin, 0.055, 1e-9);
  // the hopper rises above the cover
  EXPECT_NEAR(m.bounds_hi().z - h.axis_point_m.z, 0.055 + 0.004 + 0.1, 1e-9);
  // round a tilted screw: closed, and no screw vertex outside the housing's inner radius
  const g::ScrewParams s = sweep()[1].p;
  g::HousingParams a = g::housing_around(s, 0.004);
  a.shape = g::HousingParams::Shape::tube;
  a.wall_thickness_m = 0.005;
  expect_closed(g::make_housing(a), "tube round a tilted screw");
  const TriMesh sm = g::make_screw(s);
  double rmax = 0;
  for (const auto& v : sm.vertices()) rmax = std::max(rmax, line_dist(v, s.axis_point_m, normalized(s.axis)));
  EXPECT_LE(rmax, 0.5 * a.screw_outer_diameter_m + 1e-12);
}

TEST(Geometry, WritersRoundTrip) {
  const TriMesh m = g::make_screw(sweep()[2].p);
  g::write_stl(m, tmp("screw.stl"));
  g::write_obj(m, tmp("screw.obj"));
  for (const char* f : {"screw.stl", "screw.obj"}) {
    const TriMesh b = g::load_cad(tmp(f), 1.0);
    EXPECT_EQ(b.num_triangles(), m.num_triangles()) << f;
    EXPECT_EQ(b.num_open_edges(), 0) << f;
    EXPECT_TRUE(b.issues().empty()) << f;
  }
}

TEST(Geometry, ParametersFromAKeyValueMap) {
  const g::ScrewParams p = g::screw_params_from_map({{"outer_diameter_m", "0.2"},
                                                     {"shaft_diameter_m", "0.05"},
                                                     {"pitch_schedule", "0:0.1, 0.5:0.2"},
                                                     {"flight_thickness_m", "0.01"},
                                                     {"length_m", "1"},
                                                     {"starts", "2"},
                                                     {"hand", "left"},
                                                     {"axis_point_m", "[1, 2, 3]"},
                                                     {"axis", "1,0,0"}});
  EXPECT_EQ(p.starts, 2);
  EXPECT_EQ(p.hand, g::Hand::left);
  EXPECT_DOUBLE_EQ(p.pitch_at(0.25), 0.15);
  EXPECT_DOUBLE_EQ(p.axis_point_m.z, 3);
  auto msg = [](const std::map<std::string, std::string>& kv) {
    try {
      g::screw_params_from_map(kv);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(msg({{"hand", "sideways"}}).find("hand: expected right or left"), std::string::npos);
  EXPECT_NE(msg({{"pitch_mm", "3"}}).find("pitch_mm: unknown screw parameter"), std::string::npos);
  EXPECT_NE(msg({{"starts", "4"}}).find("starts: must be 1, 2 or 3"), std::string::npos);
  EXPECT_NE(msg({{"shaft_diameter_m", "0.2"}}).find("smaller than outer_diameter_m"), std::string::npos);
  const g::HousingParams h = g::housing_params_from_map({{"shape", "tube"}, {"screw_outer_diameter_m", "0.1"}});
  EXPECT_EQ(h.shape, g::HousingParams::Shape::tube);
}

namespace {

// hit parameters of the ray o + t d with the mesh (brute force), for measuring truth
std::vector<double> ray_hits(const TriMesh& m, const Vec3& o, const Vec3& d) {
  std::vector<double> ts;
  for (std::size_t t = 0; t < m.num_triangles(); ++t) {
    const Vec3 a = m.vertex(static_cast<int>(t), 0), e1 = m.vertex(static_cast<int>(t), 1) - a,
               e2 = m.vertex(static_cast<int>(t), 2) - a;
    const Vec3 p = cross(d, e2);
    const double det = dot(e1, p);
    if (std::fabs(det) < 1e-30) continue;
    const Vec3 s = o - a, q = cross(s, e1);
    const double u = dot(s, p) / det, v = dot(d, q) / det;
    if (u >= 0 && v >= 0 && u + v <= 1) ts.push_back(dot(e2, q) / det);
  }
  std::sort(ts.begin(), ts.end());
  return ts;
}

double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

}  // namespace

// The fish-feeder auger (Meshmixer export, millimetres, axis along x near y = 0,
// z = 10.7 mm).  Truth measured here independently of inspect: the tip and
// shaft radii from the vertex radii about the nominal axis, the pitch from the
// spacing of the flight crossings along lines parallel to the axis.
TEST(Geometry, FishFeederAugerIsMeasured) {
  ASSERT_TRUE(std::filesystem::exists(kFish)) << kFish;
  const TriMesh m = g::load_cad(kFish, 1e-3);
  const Vec3 p0{0, 0, 0.0107}, x{1, 0, 0};
  std::vector<double> r;
  double rmax = 0;
  for (const auto& v : m.vertices()) {
    r.push_back(line_dist(v, p0, x));
    rmax = std::max(rmax, r.back());
  }
  // tip: median radius of the outermost vertices; shaft: the most frequent vertex radius
  // (25 um bins) between 4 and 6 mm in the middle part (the flight roots have fillets above it)
  std::vector<double> tip;
  std::vector<int> hist(80, 0);
  for (std::size_t i = 0; i < r.size(); ++i) {
    if (r[i] > 0.97 * rmax) tip.push_back(r[i]);
    if (std::fabs(m.vertices()[i].x) < 0.025 && r[i] > 0.004 && r[i] < 0.006)
      ++hist[static_cast<std::size_t>((r[i] - 0.004) / 25e-6)];
  }
  const double D_true = 2 * median_of(tip);
  const double d_true = 2 * (0.004 + 25e-6 * (0.5 + static_cast<double>(std::max_element(hist.begin(), hist.end()) - hist.begin())));
  std::vector<double> gaps;
  for (int k = 0; k < 8; ++k) {
    const double a = 2 * std::numbers::pi * k / 8;
    const std::vector<double> h = ray_hits(m, p0 + Vec3{-0.05, 0.0078 * std::cos(a), 0.0078 * std::sin(a)}, x);
    for (std::size_t i = 0; i + 3 < h.size(); i += 2) gaps.push_back(0.5 * (h[i + 2] + h[i + 3] - h[i] - h[i + 1]));
  }
  const double pitch_true = median_of(gaps);

  const g::MeshReport rep = g::inspect(m, {.particle_diameter_m = 0.002, .axis = {}, .find_axis = true});
  ASSERT_TRUE(rep.axis.found) << rep.axis.why_not;
  ASSERT_TRUE(rep.screw.is_screw) << rep.screw.why_not;
  const auto& a = rep.axis.axis;
  const auto& s = rep.screw;
  std::printf("  truth D %.4f mm, d %.4f mm, pitch %.4f mm; inspect D %.4f, d %.4f, pitch %.4f, L %.3f mm,\n"
              "  axis through x = 0 at (y, z) = (%.4f, %.4f) mm, %.3f deg from x\n",
              1e3 * D_true, 1e3 * d_true, 1e3 * pitch_true, 1e3 * s.outer_diameter_m, 1e3 * s.shaft_diameter_m,
              1e3 * s.pitch_m, 1e3 * s.length_m, 1e3 * (a.point_m.y - a.point_m.x * a.direction.y / a.direction.x),
              1e3 * (a.point_m.z - a.point_m.x * a.direction.z / a.direction.x),
              std::acos(std::fabs(a.direction.x)) * 180 / std::numbers::pi);
  // The axis: the nominal description (along x through y = 0, z = 10.7 mm) is rounded; the
  // flight tips lie on a cylinder tilted about 0.27 degree from x.  Required: within 0.5 degree
  // of x, within 2 % of the diameter of the nominal line over the whole length, and the tip
  // vertices at least as round about the reported axis as about the nominal one.
  EXPECT_LT(std::acos(std::fabs(a.direction.x)), 0.5 * std::numbers::pi / 180);
  for (const double xe : {-0.04, 0.0, 0.04}) {
    const Vec3 q = a.point_m + ((xe - a.point_m.x) / a.direction.x) * a.direction;
    EXPECT_LT(line_dist(q, p0, x), 0.02 * D_true) << "at x = " << xe;
  }
  double s_nom = 0, s_rep = 0, m_nom = 0, m_rep = 0;
  std::size_t n_tip = 0;
  for (const auto& v : m.vertices())
    if (line_dist(v, p0, x) > 0.97 * rmax) {
      const double rn = line_dist(v, p0, x), rr = line_dist(v, a.point_m, a.direction);
      m_nom += rn;
      s_nom += rn * rn;
      m_rep += rr;
      s_rep += rr * rr;
      ++n_tip;
    }
  const double nn = static_cast<double>(n_tip);
  const double sd_nom = std::sqrt(s_nom / nn - (m_nom / nn) * (m_nom / nn)),
               sd_rep = std::sqrt(s_rep / nn - (m_rep / nn) * (m_rep / nn));
  std::printf("  tip radius spread: %.1f um about the nominal axis, %.1f um about the reported one\n", 1e6 * sd_nom,
              1e6 * sd_rep);
  EXPECT_LE(sd_rep, sd_nom);
  EXPECT_LT(rel(s.outer_diameter_m, D_true), 0.01);
  EXPECT_LT(rel(s.shaft_diameter_m, d_true), 0.01);
  EXPECT_LT(rel(s.pitch_m, pitch_true), 0.01);
  EXPECT_LT(rel(s.length_m, 0.080), 0.01);
  EXPECT_EQ(s.starts, 1);
  EXPECT_EQ(s.hand, g::Hand::left);  // the flight turns clockwise about +x as x grows
  EXPECT_EQ(rep.open_edges, 0);
  EXPECT_EQ(rep.bodies, 1);
}

// assets/screw_sample.step is built by geometry/make_step_sample.cpp (OpenCASCADE:
// cylinder fused with a swept rectangular flight; R 20 mm, shaft 8 mm, pitch 30 mm,
// flight 4 mm, length 100 mm, right-handed); assets/screw_sample.stl is its
// tessellation in millimetres, assets/screw_sample.igs the same solid as IGES.  All
// must give the same inspection, and the truth.
TEST(Geometry, StepAndItsStlAgree) {
  const std::string step = kSrc + "/assets/screw_sample.step", stl = kSrc + "/assets/screw_sample.stl";
  const TriMesh ms = g::load_cad(step, g::CadOptions{});  // STEP: units from the file
  const TriMesh ml = g::load_cad(stl, g::parse_unit("mm"));
  for (const TriMesh* m : {&ms, &ml}) {
    EXPECT_TRUE(m->issues().empty());
    EXPECT_EQ(m->num_open_edges(), 0);
  }
  const g::MeshReport a = g::inspect(ms), b = g::inspect(ml);
  ASSERT_TRUE(a.screw.is_screw && b.screw.is_screw);
  auto same = [](double x, double y) { return std::fabs(x - y) <= 0.005 * std::fabs(y); };
  EXPECT_TRUE(same(a.screw.outer_diameter_m, b.screw.outer_diameter_m));
  EXPECT_TRUE(same(a.screw.shaft_diameter_m, b.screw.shaft_diameter_m));
  EXPECT_TRUE(same(a.screw.pitch_m, b.screw.pitch_m));
  EXPECT_TRUE(same(a.screw.length_m, b.screw.length_m));
  EXPECT_TRUE(same(a.screw.flight_thickness_m, b.screw.flight_thickness_m));
  EXPECT_EQ(a.screw.starts, b.screw.starts);
  EXPECT_EQ(a.screw.hand, b.screw.hand);
  EXPECT_LT(norm(a.axis.axis.point_m - b.axis.axis.point_m), 1e-5);
  EXPECT_GT(std::fabs(dot(a.axis.axis.direction, b.axis.axis.direction)), 1 - 1e-8);
  // and the generating values (STEP read in its own unit, millimetres, converted to metres)
  EXPECT_LT(rel(a.screw.outer_diameter_m, 0.040), 0.01);
  EXPECT_LT(rel(a.screw.shaft_diameter_m, 0.016), 0.01);
  EXPECT_LT(rel(a.screw.pitch_m, 0.030), 0.01);
  EXPECT_LT(rel(a.screw.length_m, 0.100), 0.01);
  EXPECT_LT(rel(a.screw.flight_thickness_m, 0.004), 0.02);
  EXPECT_EQ(a.screw.starts, 1);
  EXPECT_EQ(a.screw.hand, g::Hand::right);
  // the same solid written as IGES
  const g::MeshReport c = g::inspect(g::load_cad(kSrc + "/assets/screw_sample.igs", g::CadOptions{}));
  ASSERT_TRUE(c.screw.is_screw);
  EXPECT_TRUE(same(c.screw.outer_diameter_m, a.screw.outer_diameter_m));
  EXPECT_TRUE(same(c.screw.shaft_diameter_m, a.screw.shaft_diameter_m));
  EXPECT_TRUE(same(c.screw.pitch_m, a.screw.pitch_m));
  EXPECT_TRUE(same(c.screw.length_m, a.screw.length_m));
  EXPECT_EQ(c.screw.starts, 1);
  EXPECT_EQ(c.screw.hand, g::Hand::right);
  EXPECT_EQ(c.open_edges, 0);
}

// Tessellation follows the particle size: a smaller particle gives a finer STEP mesh.
TEST(Geometry, StepDeflectionFollowsTheParticles) {
  const std::string step = kSrc + "/assets/screw_sample.step";
  g::CadOptions coarse, fine;
  coarse.particle_diameter_m = 0.004;
  fine.particle_diameter_m = 0.0005;
  EXPECT_GT(static_cast<double>(g::load_cad(step, fine).num_triangles()),
            1.5 * static_cast<double>(g::load_cad(step, coarse).num_triangles()));
}

// Bad input: exit code 2 and a message naming the file and the fix.
TEST(Geometry, BadInputIsNamed) {
  std::string err;
  EXPECT_EQ(run_mesh({"inspect", "no/such/screw.stl", "--unit", "mm"}, &err), 2);
  EXPECT_NE(err.find("no/such/screw.stl"), std::string::npos) << err;
  EXPECT_NE(err.find("does not exist"), std::string::npos) << err;

  {
    std::ofstream(tmp("garbage.step")) << "this is not ISO-10303-21\n";
    std::ofstream(tmp("garbage.stl")) << "solid x\n facet normal 0 0 1\n outer loop\n vertex 0 0\n";
    std::ofstream(tmp("model.xyz")) << "1 2 3\n";
  }
  EXPECT_EQ(run_mesh({"inspect", tmp("garbage.step")}, &err), 2);
  EXPECT_NE(err.find("garbage.step"), std::string::npos) << err;
  EXPECT_NE(err.find("re-export"), std::string::npos) << err;
  EXPECT_EQ(run_mesh({"inspect", tmp("garbage.stl"), "--unit", "mm"}, &err), 2);
  EXPECT_NE(err.find("garbage.stl"), std::string::npos) << err;
  EXPECT_EQ(run_mesh({"inspect", tmp("model.xyz")}, &err), 2);
  EXPECT_NE(err.find("unsupported format '.xyz'"), std::string::npos) << err;
  EXPECT_NE(err.find("export STEP"), std::string::npos) << err;

  // STL without a unit
  EXPECT_EQ(run_mesh({"inspect", kFish}, &err), 2);
  EXPECT_NE(err.find("fish_feeder_auger.stl' has no units"), std::string::npos) << err;
  EXPECT_NE(err.find("--unit mm"), std::string::npos) << err;
  EXPECT_EQ(run_mesh({"inspect", kFish, "--unit", "furlong"}, &err), 2);
  EXPECT_NE(err.find("unit 'furlong'"), std::string::npos) << err;

  // no plausible rotation axis: a box
  {
    std::vector<Vec3> v;
    for (int i = 0; i < 8; ++i) v.push_back({0.1 * (i & 1), 0.2 * ((i >> 1) & 1), 0.3 * ((i >> 2) & 1)});
    std::vector<std::array<int, 3>> t = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                                         {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
    g::write_stl(TriMesh(v, t), tmp("box.stl"));
  }
  EXPECT_EQ(run_mesh({"inspect", tmp("box.stl"), "--unit", "m"}, &err), 2);
  EXPECT_NE(err.find("box.stl"), std::string::npos) << err;
  EXPECT_NE(err.find("no plausible rotation axis"), std::string::npos) << err;
  EXPECT_NE(err.find("--axis-point"), std::string::npos) << err;
  EXPECT_EQ(run_mesh({"inspect", tmp("box.stl"), "--unit", "m", "--no-axis"}, &err), 0) << err;

  // far too large or small for the particles (millimetre file read as metres, and the reverse)
  EXPECT_EQ(run_mesh({"inspect", kFish, "--unit", "m", "--particle-diameter", "0.000002"}, &err), 2);
  EXPECT_NE(err.find("fish_feeder_auger.stl"), std::string::npos) << err;
  EXPECT_NE(err.find("far too large"), std::string::npos) << err;
  EXPECT_NE(err.find("--unit"), std::string::npos) << err;
  EXPECT_EQ(run_mesh({"inspect", kFish, "--unit", "1e-6", "--particle-diameter", "0.002"}, &err), 2);
  EXPECT_NE(err.find("far too small"), std::string::npos) << err;
  EXPECT_EQ(run_mesh({"inspect", kFish, "--unit", "mm", "--particle-diameter", "0.002"}, &err), 0) << err;

  // generator parameters
  EXPECT_EQ(run_mesh({"screw", "--out", tmp("s.stl"), "--outer-diameter", "0.1", "--shaft-diameter", "0.2",
                      "--pitch", "0.1", "--thickness", "0.005", "--length", "0.5"},
                     &err),
            2);
  EXPECT_NE(err.find("shaft_diameter_m: must be smaller than outer_diameter_m"), std::string::npos) << err;
  EXPECT_EQ(run_mesh({"screw", "--out", tmp("s.stl"), "--outer-diameter", "0.1"}, &err), 2);
  EXPECT_NE(err.find("missing"), std::string::npos) << err;
  EXPECT_EQ(run_mesh({"housing", "--out", tmp("h.stl"), "--screw-diameter", "0.1", "--length", "0.5", "--shape",
                      "tube", "--hopper-height", "0.1"},
                     &err),
            2);
  EXPECT_NE(err.find("hopper_height_m: a hopper needs the trough shape"), std::string::npos) << err;
  EXPECT_EQ(run_mesh({"inspect", "--help"}), 0);
  EXPECT_EQ(run_mesh({"screw", "--help"}), 0);
  EXPECT_EQ(run_mesh({"housing", "--help"}), 0);
  EXPECT_EQ(run_mesh({"bogus"}, &err), 2);
}

// Our STL, OBJ and PLY readers (issue 8 part 3, items 4 and fuzzing): the same
// 10 mm cube in every format and encoding reads as the same closed, outward
// mesh of 8 vertices and 12 triangles; ASCII coordinates are exact doubles.
TEST(MeshReaders, EveryFormatReadsTheSameCube) {
  const std::string c = kSrc + "/fuzz/corpus/";
  for (const char* f : {"stl/cube_ascii.stl", "stl/cube_binary.stl", "stl/cube_binary_solid_header.stl",
                        "obj/cube_quads.obj", "ply/cube_ascii.ply", "ply/cube_binary_little_endian.ply",
                        "ply/cube_binary_big_endian.ply"}) {
    const TriMesh m = g::load_cad(c + f, 1e-3);
    EXPECT_TRUE(m.issues().empty()) << f << ": " << (m.issues().empty() ? "" : m.issues()[0].what);
    EXPECT_EQ(m.vertices().size(), 8u) << f;
    EXPECT_EQ(m.num_triangles(), 12u) << f;
    EXPECT_EQ(m.num_open_edges(), 0) << f;
    const g::MeshReport r = g::inspect(m, {.particle_diameter_m = 0, .axis = {}, .find_axis = false});
    EXPECT_NEAR(r.volume_m3, 1e-6, 1e-18) << f << ": closed and outward";
    EXPECT_EQ(m.bounds_hi().x, 0.01) << f;
  }
  // ASCII STL written at %.17g reads back bitwise (assimp read floats)
  const TriMesh screw = g::make_screw(g::screw_params_from_map({{"outer_diameter_m", "0.1"}, {"shaft_diameter_m", "0.03"},
                                                                {"pitch_m", "0.08"}, {"flight_thickness_m", "0.006"},
                                                                {"length_m", "0.3"}}));
  g::write_stl_ascii(screw, tmp("exact.stl"));
  const TriMesh back = g::load_cad(tmp("exact.stl"), 1.0);
  ASSERT_EQ(back.num_triangles(), screw.num_triangles());
  for (std::size_t t = 0; t < screw.num_triangles(); ++t)
    for (int k = 0; k < 3; ++k)
      ASSERT_EQ(norm(back.vertex(static_cast<int>(t), k) - screw.vertex(static_cast<int>(t), k)), 0.0) << t;
}

// One row per broken file: each is refused with one message naming the file,
// where in it, and the fix, before anything large is allocated.
TEST(MeshReaders, BrokenFilesGiveOneMessage) {
  std::string huge_stl(84, '\0');
  const std::uint32_t n = 1000000000;
  std::memcpy(&huge_stl[80], &n, 4);
  std::string big_list = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                         "property float z\nelement face 1\nproperty list int int vertex_indices\nend_header\n" +
                         std::string(36, '\0');
  const std::int32_t count = 1000000000;
  big_list.append(reinterpret_cast<const char*>(&count), 4).append(12, '\0');
  const std::string tri_ply = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                              "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n";
  struct Row {
    const char* file;
    std::string bytes, expect;
  };
  const std::vector<Row> rows = {
      {"huge.stl", huge_stl, R"('.*huge\.stl': the header says 1000000000 triangles \(50000000084 bytes\) but the file has 84 bytes: it is truncated)"},
      {"empty.stl", "", R"(only 0 bytes: too short for a binary STL)"},
      {"two.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0\n", R"(two\.stl': line 4: expected 'vertex X Y Z')"},
      {"open.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n", R"(line 3: a loop without 'endloop': the file is truncated)"},
      {"word.stl", "solid x\nfacet normal 0 0 1\nbanana\n", R"(line 3: unexpected 'banana' in an ASCII STL)"},
      {"range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", R"(range\.obj': line 4: face index 9 but the file has 3 vertices)"},
      {"zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", R"(line 4: face vertex '0': expected an index 1, 2, \.\.\.)"},
      {"back.obj", "v 0 0 0\nf -2 -1 -3\n", R"(line 2: face index -2 but only 1 vertices so far)"},
      {"concave.obj", "v 0 0 0\nv 2 0 0\nv 2 2 0\nv 1 0.5 0\nf 1 2 3 4\n", R"(line 5: a concave, non-planar or degenerate polygon of 4 vertices)"},
      {"short.obj", "v 1 2\n", R"(line 1: expected 'v X Y Z')"},
      {"none.obj", "# nothing\n", R"(none\.obj': the file holds no triangles)"},
      {"huge.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\nproperty float x\nproperty float y\n"
                   "property float z\nend_header\n" + std::string(30, '\0'),
       R"(huge\.ply': header: claims 1000000000 vertex \(at least 12000000000 bytes\) but the file holds 30 bytes)"},
      {"format.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n", R"(line 2: unknown format 'binary_middle_endian')"},
      {"index.ply", tri_ply + "3 0 1 9\n", R"(face 0: vertex index 9\.0+ but the file has 3 vertices)"},
      {"list.ply", big_list, R"(face 0: a list of 1000000000\.0+ values; expected a count 0\.\.1000)"},
      {"header.ply", "ply\nformat ascii 1.0\nelement vertex 3\n", R"(no 'end_header')"},
      {"early.ply", tri_ply.substr(0, tri_ply.size() - 18) + "0.000 0.000 0.000\n1.000 0.000 0.000\n",
       R"(vertex 2: the file ends early: it is truncated)"},
      {"noxyz.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float u\nend_header\n1\n", R"(element vertex: needs properties x, y and z)"},
      {"nan.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 nan 0\n", R"(line 5: a vertex coordinate is not a finite number \(1\.0+, nan, 0\.0+\))"},
      {"inf.obj", "v 0 0 0\nv inf 0 0\n", R"(line 2: a vertex coordinate is not a finite number)"},
      {"nan.ply", tri_ply.substr(0, tri_ply.size() - 6) + "0 nan 0\n3 0 1 2\n", R"(vertex 2: a vertex coordinate is not a finite number)"},
  };
  for (const Row& r : rows) {
    {
      std::ofstream f(tmp(r.file), std::ios::binary | std::ios::trunc);
      f.write(r.bytes.data(), static_cast<std::streamsize>(r.bytes.size()));
    }
    std::string msg = "(no error)";
    try {
      g::load_cad(tmp(r.file), 1e-3);
    } catch (const g::GeometryError& e) {
      msg = e.what();
    }
    EXPECT_TRUE(std::regex_search(msg, std::regex(r.expect))) << r.file << ":\n  got      " << msg << "\n  expected " << r.expect;
    EXPECT_NE(msg.find(r.file), std::string::npos) << msg;
  }
}

// What the fuzzers found (inputs kept in fuzz/regressions/, replayed by
// tests/test_fuzz_regressions.cpp): each is one clear message and exit 2.
TEST(MeshReaders, FuzzFindingsGiveOneMessage) {
  const std::string reg = kSrc + "/fuzz/regressions/";
  // fuzz_ply: a binary PLY with coordinates near +-1e300 (finite, but the extent overflows): TriMesh cast
  // infinity to int (UBSan), then `mesh inspect` exited 2 with an empty message
  std::filesystem::copy_file(reg + "ply/crash-1feb08806fb3f4398c63eea10840a02f85e4ad36", tmp("huge_coordinates.ply"),
                             std::filesystem::copy_options::overwrite_existing);
  const TriMesh m = g::load_cad(tmp("huge_coordinates.ply"), 1e-3);
  ASSERT_FALSE(m.issues().empty());
  EXPECT_EQ(m.issues()[0].what, "coordinates so large that the mesh's extent overflows");
  std::string err;
  EXPECT_EQ(run_mesh({"inspect", tmp("huge_coordinates.ply"), "--unit", "mm", "--no-axis"}, &err), 2);
  EXPECT_NE(err.find("huge_coordinates.ply: coordinates so large that the mesh's extent overflows: the mesh cannot be used"),
            std::string::npos) << err;
  // fuzz_step: a damaged STEP file on which OpenCASCADE 7.6 dereferences a null handle
  // (StepToTopoDS_TranslateFace::Init): it killed the process; now OpenCASCADE runs in a child
  std::filesystem::copy_file(reg + "step/crash-1651e2212fcc8dfe9eeb2f444ac1bd50b86f7ae4", tmp("occt_crash.step"),
                             std::filesystem::copy_options::overwrite_existing);
  EXPECT_EQ(run_mesh({"inspect", tmp("occt_crash.step")}, &err), 2);
  EXPECT_TRUE(std::regex_search(err, std::regex(R"(occt_crash\.step': OpenCASCADE, reading it in a child process, (was killed by|stopped with exit code) .*; the file is damaged or holds what OpenCASCADE 7\.6 cannot read: re-export it)")))
      << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
}

// Tiny inputs with unbounded cost (issue 8 part 3, item 4) and STEP units (item 8):
// refused with exit 2 and one message, before the memory or time is spent.
TEST(MeshReaders, TinyInputsWithUnboundedCostAreRefused) {
  const std::string step = kSrc + "/assets/screw_sample.step", inch = kSrc + "/fuzz/corpus/step/cylinder_inch.step";
  std::filesystem::remove(tmp("pipe.stl"));
  ASSERT_EQ(mkfifo(tmp("pipe.stl").c_str(), 0600), 0);
  struct Row {
    std::vector<std::string> args;
    std::string expect;
  };
  const std::vector<Row> rows = {
      // aborted on an uncaught OpenCASCADE out-of-memory
      {{"inspect", step, "--particle-diameter", "1e-9"},
       R"(screw_sample\.step': a tessellation deflection of 2e-10 m would give about .* triangles \(more than 1000000\); give a deflection of at least .* m \(--deflection)"},
      // ran for minutes
      {{"inspect", step, "--deflection", "1e-7"}, R"(a tessellation deflection of 1e-07 m would give about)"},
      // silently accepted (item 12): 0 meant "the default", -1 the same
      {{"inspect", step, "--deflection", "0"}, R"(--deflection 0: expected a positive tessellation tolerance in metres)"},
      {{"inspect", step, "--deflection", "-1"}, R"(--deflection -1: expected a positive tessellation tolerance in metres)"},
      // blocked forever
      {{"inspect", tmp("pipe.stl"), "--unit", "mm"}, R"(pipe\.stl' is not a regular file \(a FIFO, device or socket\))"},
      // STEP carries its units: a contradicting scale is refused
      {{"inspect", step, "--unit", "m"}, R"(a unit scale of 1 m per unit \(unit_scale:, --unit\) contradicts the file's own unit \(0\.001 m\))"},
      {{"inspect", inch, "--unit", "mm"}, R"(cylinder_inch\.step': a unit scale of 0\.001 .* contradicts the file's own unit \(0\.025 m\))"},
  };
  for (const Row& r : rows) {
    std::string err;
    const auto t0 = std::chrono::steady_clock::now();
    EXPECT_EQ(run_mesh(r.args, &err), 2) << r.args[1] << " " << r.args.back() << ": " << err;
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_TRUE(std::regex_search(err, std::regex(r.expect))) << "got      " << err << "\n  expected " << r.expect;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << "one message: " << err;
    EXPECT_LT(s, 60) << "refused only after " << s << " s";  // a hang guard, not a timing
  }
  // a scale equal to the file's own unit is accepted and changes nothing
  const TriMesh a = g::load_cad(inch, g::CadOptions{}), b = g::load_cad(inch, 0.0254);
  EXPECT_EQ(a.vertices(), b.vertices());
  EXPECT_NEAR(a.bounds_hi().z - a.bounds_lo().z, 0.020, 1e-9);  // a 20 mm cylinder, written in inches
}

// `augur mesh screw` in millimetres -> file in metres -> `augur mesh inspect`: the
// command-line path recovers the parameters within 1 % (the STL stores floats).
TEST(Geometry, CommandLineRoundTrip) {
  std::string err;
  ASSERT_EQ(run_mesh({"screw", "--out", tmp("cli.stl"), "--unit", "mm", "--outer-diameter", "150",
                      "--shaft-diameter", "48", "--pitch", "120", "--thickness", "6", "--length", "700", "--starts",
                      "2", "--hand", "left", "--axis-point", "100,-50,20", "--axis", "0,0.6,0.8", "--edge", "8"},
                     &err),
            0)
      << err;
  const TriMesh m = g::load_cad(tmp("cli.stl"), 1.0);
  expect_closed(m, "cli screw");
  const g::MeshReport r = g::inspect(m);
  ASSERT_TRUE(r.screw.is_screw);
  EXPECT_LT(rel(r.screw.outer_diameter_m, 0.150), 0.01);
  EXPECT_LT(rel(r.screw.shaft_diameter_m, 0.048), 0.01);
  EXPECT_LT(rel(r.screw.pitch_m, 0.120), 0.01);
  EXPECT_LT(rel(r.screw.length_m, 0.700), 0.01);
  EXPECT_EQ(r.screw.starts, 2);
  EXPECT_EQ(r.screw.hand, g::Hand::left);
  EXPECT_LT(line_dist(r.axis.axis.point_m, {0.1, -0.05, 0.02}, {0, 0.6, 0.8}), 1e-4);
  ASSERT_EQ(run_mesh({"housing", "--out", tmp("cli_housing.obj"), "--unit", "mm", "--screw-diameter", "150",
                      "--length", "700", "--hopper-height", "100", "--edge", "10"},
                     &err),
            0)
      << err;
  expect_closed(g::load_cad(tmp("cli_housing.obj"), 1.0), "cli housing");
}

// Mesh checks: each problem is counted and comes with a fix.
TEST(Geometry, ChecksAreReported) {
  const TriMesh good = g::make_screw(sweep()[2].p);
  auto has = [](const g::MeshReport& r, const std::string& s) {
    for (const auto& w : r.warnings)
      if (w.find(s) != std::string::npos) return true;
    return false;
  };
  std::vector<Vec3> v = good.vertices();
  std::vector<std::array<int, 3>> t = good.triangles();
  {  // all normals inward
    auto f = t;
    for (auto& x : f) std::swap(x[1], x[2]);
    const g::MeshReport r = g::inspect(TriMesh(v, f));
    EXPECT_TRUE(r.inward_normals);
    EXPECT_TRUE(has(r, "flip all normals"));
  }
  {  // a hole, one flipped triangle, a duplicate
    auto f = t;
    f.erase(f.begin() + 10);
    std::swap(f[100][1], f[100][2]);
    f.push_back(f[200]);
    const g::MeshReport r = g::inspect(TriMesh(v, f));
    EXPECT_EQ(r.open_edges, 3);
    EXPECT_GE(r.inconsistent_normals, 1);
    EXPECT_EQ(r.duplicate, 1);
    EXPECT_TRUE(has(r, "not watertight"));
    EXPECT_TRUE(has(r, "recompute normals"));
    EXPECT_TRUE(has(r, "duplicate triangles"));
  }
  {  // two bodies, one of them degenerate somewhere
    auto f = t;
    auto w = v;
    const int n = static_cast<int>(v.size());
    for (const auto& p : v) w.push_back(p + Vec3{1, 0, 0});
    for (const auto& x : t) f.push_back({x[0] + n, x[1] + n, x[2] + n});
    w.push_back(w[0]);
    f.push_back({0, 1, static_cast<int>(w.size()) - 1});
    const g::MeshReport r = g::inspect(TriMesh(w, f), {.particle_diameter_m = 0.0001, .axis = {}, .find_axis = false});
    EXPECT_EQ(r.bodies, 2);
    EXPECT_GE(r.degenerate, 1);
    EXPECT_TRUE(has(r, "separate bodies"));
    EXPECT_TRUE(has(r, "degenerate"));
    EXPECT_TRUE(has(r, "longer than 10 particle diameters"));
  }
}
