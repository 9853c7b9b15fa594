// The moving-mesh benchmark (`augur bench screw`) and the list-rebuild bound
// of moving walls.
//
//  * The LIGGGHTS input generator writes a complete case: the mesh file reads
//    back as the same screw, the data file holds every particle, the input
//    turns the mesh at the case's speed about its axis.
//  * The Augur side builds, settles and turns a few steps: no particle lost,
//    the screw at angle omega t, a finite load torque.
//  * surface_travel bounds the displacement of every mesh vertex for random
//    rigid motions, and is the exact arc (theta rho) for a rotation about the
//    wall's axis.
//  * With LIGGGHTS installed: the command runs end to end on a small case.
//  * The coupling overhead runs the conveyor scenario coupled and prescribed.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include "bench/bench.hpp"
#include "bench/common.hpp"
#include "bench/screw_case.hpp"
#include "dem/rng.hpp"
#include "dem/simulation.hpp"
#include "geometry/screw.hpp"

using namespace augur;
namespace fs = std::filesystem;

namespace {

bench::ScrewCase small_case() {
  bench::ScrewCase c;
  c.count = 300;
  c.settle_steps = 300;
  c.steps = 40;
  c.window_steps = 20;
  return c;
}

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace

TEST(BenchScrew, LiggghtsInputIsComplete) {
  const bench::ScrewCase c = small_case();
  const bench::ScrewStart s = bench::settle_screw_bed(c);
  ASSERT_EQ(static_cast<std::int64_t>(s.x.size()), c.count);
  bench::WorkDir dir("", "test-screw");
  ASSERT_TRUE(dir.ok());
  bench::write_liggghts_case(c, s, dir.path());
  // the mesh file is the screw, triangle for triangle
  const dem::TriMesh screw = geometry::make_screw(bench::screw_params(c));
  const dem::TriMesh back = dem::load_mesh(dir.file("screw.stl"), 1.0);
  EXPECT_EQ(back.num_triangles(), screw.num_triangles());
  // (assimp reads coordinates in single precision; LIGGGHTS reads all 17 digits)
  EXPECT_NEAR(back.bounds_hi().x, screw.bounds_hi().x, 1e-7);
  EXPECT_NEAR(back.bounds_lo().z, screw.bounds_lo().z, 1e-7);
  // every particle in the data file, inside the box
  std::ifstream data(dir.file("data.screw"));
  std::string line;
  int atoms = 0, velocities = 0, section = 0;
  while (std::getline(data, line)) {
    if (line == "Atoms") { section = 1; continue; }
    if (line == "Velocities") { section = 2; continue; }
    long long id = 0, type = 0;
    double d = 0, rho = 0, x = 0, y = 0, z = 0;
    if (section == 1 && std::sscanf(line.c_str(), "%lld %lld %lf %lf %lf %lf %lf", &id, &type, &d, &rho, &x, &y, &z) == 7) {
      ++atoms;
      EXPECT_DOUBLE_EQ(d, c.diameter_m);
      EXPECT_TRUE(x > 0 && x < c.box_length_m && std::fabs(y) < c.box_half_width_m && z > c.box_z_lo_m && z < c.box_z_hi_m);
    }
    if (section == 2 && !line.empty()) ++velocities;
  }
  EXPECT_EQ(atoms, c.count);
  EXPECT_EQ(velocities, c.count);
  // the input: the mesh turns about -x at the case's period, forces on it are tallied
  const std::string in = slurp(dir.file("in.screw"));
  EXPECT_NE(in.find("read_data data.screw"), std::string::npos);
  EXPECT_NE(in.find("mesh/surface/stress file screw.stl"), std::string::npos);
  EXPECT_NE(in.find("wall/gran model hertz tangential history mesh n_meshes 1 meshes screw"), std::string::npos);
  EXPECT_NE(in.find("move/mesh mesh screw rotate origin 0 0 0 axis -1 0 0 period 1\n"), std::string::npos);
  EXPECT_NE(in.find("run " + std::to_string(c.steps) + "\n"), std::string::npos);
  EXPECT_EQ(in.find("velocity create"), std::string::npos);  // not in LIGGGHTS 3.8
}

// The Augur side of the bench turns the screw in a settled bed and conveys it: 2000 spheres
// settled 0.1 s, then 0.2 s (1/5 of a turn) at 60 rpm about -x.  The bed resists the turning
// (its mean torque on the screw about the rotation axis is negative), and its centre of mass
// moves towards +x, the conveying direction of the flights, by less than the flights' own
// axial travel p n t = 12 mm (no material outruns the pitch); a reversed hand, a wall
// velocity of the wrong sign or a mesh that drags material faster than its kinematics
// would fail one of these.  Nothing is lost from the closed box.
TEST(BenchScrew, AugurSideTurnsTheScrewAndConveysTheBed) {
  bench::ScrewCase c = small_case();
  c.count = 2000;
  c.settle_steps = 5000;
  c.steps = 10000;
  const bench::ScrewStart s = bench::settle_screw_bed(c);
  dem::Simulation sim(bench::screw_model(c, true), c.seed);
  for (std::size_t i = 0; i < s.x.size(); ++i) sim.add_particle(0, 0.5 * c.diameter_m, s.x[i], s.v[i], s.w[i]);
  const std::size_t w = sim.model().walls.size() - 1;
  ASSERT_EQ(sim.model().walls[w].name, "screw");
  auto xcm = [&] {
    double sx = 0;
    for (std::size_t i = 0; i < sim.state().particles.size(); ++i) sx += sim.state().particles.x[i].x;
    return sx / static_cast<double>(sim.state().particles.size());
  };
  const double x0 = xcm();
  double torque = 0;
  for (std::int64_t k = 0; k < c.steps; ++k) {
    sim.step();
    if (k >= c.steps / 2) torque += dot(sim.report().wall_loads[w].torque_Nm, c.rotation_axis());
  }
  torque /= static_cast<double>(c.steps - c.steps / 2);
  const double moved = xcm() - x0, bound = c.pitch_m * c.rpm / 60 * static_cast<double>(c.steps) * c.dt_s;
  std::printf("bench screw, Augur side: torque about the rotation axis %.4g N m, centre of mass moved %.3f mm (bound %.1f mm)\n",
              torque, moved * 1e3, bound * 1e3);
  EXPECT_EQ(static_cast<std::int64_t>(sim.state().particles.size()), c.count);
  EXPECT_EQ(sim.state().ledger.lost, 0);
  EXPECT_LT(torque, 0) << "the bed resists the screw";
  EXPECT_GT(moved, 0.1 * bound) << "the bed moves the way the flights convey (measured 0.30 of the bound)";
  EXPECT_LT(moved, bound) << "no faster than the flights' axial travel";
}

TEST(SurfaceTravel, BoundsEveryVertexAndIsTightAboutTheAxis) {
  const bench::ScrewCase c = small_case();
  dem::Model m = bench::screw_model(c, true);
  const dem::Wall& w = m.walls.back();
  const dem::Wall::Reach r = w.reach(m.domain.lo, m.domain.hi);
  // the screw's outer radius about its axis, its length along it
  EXPECT_NEAR(r.radial_m, 0.5 * c.outer_diameter_m, 1e-3 * c.outer_diameter_m);
  EXPECT_NEAR(r.axial_m, c.screw_start_x_m + c.screw_length_m, 1e-9);
  auto max_vertex_travel = [&](const dem::WallState& s) {
    double d = 0;
    for (const Vec3& v : w.mesh->vertices()) d = std::max(d, norm(s.X_WB.to_world(v) - s.X_WB_build.to_world(v)));
    return d;
  };
  // rotation about the wall's axis: the bound is the arc of the outermost point
  dem::WallState s;
  dem::set_rotation(s, w.motion.axis_point_m, w.motion.axis, 0.3, 1.0);
  s.X_WB_build = s.X_WB;
  dem::set_rotation(s, w.motion.axis_point_m, w.motion.axis, 0.32, 1.0);
  EXPECT_NEAR(dem::surface_travel(r, s), 0.02 * r.radial_m, 1e-12);
  EXPECT_GE(dem::surface_travel(r, s), max_vertex_travel(s));
  EXPECT_GT(max_vertex_travel(s), 0.98 * dem::surface_travel(r, s));
  // arbitrary rigid motions: still an upper bound
  Rng rng(7);
  for (int k = 0; k < 200; ++k) {
    auto vec = [&](double a) { return Vec3{a * (2 * rng.uniform() - 1), a * (2 * rng.uniform() - 1), a * (2 * rng.uniform() - 1)}; };
    dem::WallState q;
    q.X_WB_build = {vec(0.05), Quat::from_rotation_vector(vec(3.0))};
    q.X_WB = {q.X_WB_build.p + vec(0.002), Quat::from_rotation_vector(vec(0.05)) * q.X_WB_build.q};
    EXPECT_GE(dem::surface_travel(r, q), max_vertex_travel(q) * (1 - 1e-12)) << "motion " << k;
  }
}

// The command against LIGGGHTS on a short case, twice (--repeat 2): its exit status is its
// verdict, 0 when every goal line agrees and the rounds' hashes are the same, 3 when a line
// says DIFFERS or NOT MEASURED.  At 40 steps LIGGGHTS's log has no travel sample yet, so its
// figures are NaN, and a NaN must miss the goal (it passed it before: NaN > 0.05 is false).
TEST(BenchScrew, CommandRunsAgainstLiggghtsAndItsExitStatusIsItsVerdict) {
  if (!bench::program_available("liggghts")) GTEST_SKIP() << "liggghts not installed";
  const auto md = std::filesystem::temp_directory_path() / ("augur_bench_screw_" + std::to_string(::getpid()) + ".md");
  const int rc = bench::screw_command({"--count", "300", "--settle-steps", "300", "--steps", "40", "--repeat", "2", "--out",
                                       md.string()});
  std::ifstream f(md);
  std::stringstream text;
  text << f.rdbuf();
  std::filesystem::remove(md);
  ASSERT_NE(text.str().find("conveyed material"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("(identical in every round)"), std::string::npos) << "deterministic: " << text.str();
  const bool differs =
      text.str().find("DIFFERS") != std::string::npos || text.str().find("NOT MEASURED") != std::string::npos;
  EXPECT_EQ(rc, differs ? 3 : 0) << text.str();
}

TEST(BenchScrew, CouplingOverheadOfTheConveyor) {
  std::string text;
  const int rc = bench::coupling_overhead(std::string(AUGUR_SOURCE_DIR) + "/scenarios/screw_conveyor.yaml", 0.004, 2, 1,
                                          [&](const std::string& s) { text += s; });
  EXPECT_EQ(rc, 0);
  EXPECT_NE(text.find("| overhead |"), std::string::npos) << text;
  // not a scenario with a machine section (exit 2)
  EXPECT_EQ(bench::coupling_overhead(std::string(AUGUR_SOURCE_DIR) + "/scenarios/settle.yaml", 0.004, 1, 1,
                                     [](const std::string&) {}),
            2);
}
