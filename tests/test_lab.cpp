// The virtual lab (issue 12): the measurements against beds whose answer is known, the
// scenario's lab: section and time.stop_at_rest, and `augur lab` end to end.
//
//   vessel  a simple cubic lattice of spheres (solid fraction pi/6) in the measuring
//           cylinder: the strike-off weighs the layers below the rim, the caps cut by
//           a rim through a layer's middle are half spheres, the interior grid finds
//           pi/6; the same bed and vessel turned by any rotation give the same figures
//   heap    spheres whose tops lie on a cone of known angle: the fit returns it in every
//           sector; a heap whose slope varies with azimuth gives the per-sector angles
//   rest    a bed dropped into a box ends once its rms speed has stayed below the
//           threshold for hold_s, at the first row that satisfies it; a run continued
//           from its own folder's checkpoint stops at the same step
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <regex>
#include <sstream>
#include <string>

#include "app/case.hpp"
#include "app/runner.hpp"
#include "lab/measure.hpp"

namespace fs = std::filesystem;
using augur::Vec3;
using augur::app::Case;
using augur::app::Result;
using augur::app::RunControl;
using augur::app::RunStatus;
using augur::app::ScenarioError;

namespace {

constexpr double kPi = std::numbers::pi;

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("augur_test_lab_" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// rotation of v by angle a about the unit axis u (Rodrigues)
Vec3 turn(const Vec3& v, const Vec3& u, double a) {
  return std::cos(a) * v + std::sin(a) * cross(u, v) + (1 - std::cos(a)) * dot(u, v) * u;
}

struct Lattice {
  std::vector<Vec3> x;
  std::vector<double> r, m;
};

// Simple cubic spheres of diameter d touching, layer k centred at height (k + 1/2) d, columns on
// the grid (i + 1/2) d within the circle of radius R - d/2 (each touching the wall at most).
Lattice cubic(double d, double R, int layers, double rho) {
  Lattice L;
  const double r = 0.5 * d, m = rho * 4.0 / 3.0 * kPi * r * r * r;
  const int n = static_cast<int>(R / d) + 1;
  for (int k = 0; k < layers; ++k)
    for (int i = -n; i < n; ++i)
      for (int j = -n; j < n; ++j) {
        const Vec3 p{(i + 0.5) * d, (j + 0.5) * d, (k + 0.5) * d};
        if (p.x * p.x + p.y * p.y > (R - r) * (R - r)) continue;
        L.x.push_back(p);
        L.r.push_back(r);
        L.m.push_back(m);
      }
  return L;
}

}  // namespace

// Simple cubic packing: every figure the vessel reports, from the lattice's own count.
TEST(LabVessel, CubicLatticeGivesItsDensity) {
  const double d = 0.01, R = 0.0542, rho = 200;
  const int layers = 12;
  const Lattice L = cubic(d, R, layers, rho);
  const auto per_layer = static_cast<std::int64_t>(L.x.size() / layers);
  const double n_layer = static_cast<double>(per_layer);
  const double m1 = L.m[0];
  // a rim at 10.5 d: ten layers below it, the eleventh's centres on the rim (swept off, half below)
  augur::lab::Vessel v;
  v.radius_m = R;
  v.height_m = 10.5 * d;
  const augur::lab::VesselFill f = augur::lab::measure_vessel(v, L.x, L.r, L.m);
  EXPECT_EQ(f.in_vessel, static_cast<std::int64_t>(L.x.size()));
  EXPECT_EQ(f.below_rim, 10 * per_layer);
  EXPECT_NEAR(f.mass_kg, 10 * n_layer * m1, 1e-12 * f.mass_kg);
  EXPECT_NEAR(f.bulk_density_kg_m3, 10 * n_layer * m1 / (kPi * R * R * v.height_m), 1e-9 * f.bulk_density_kg_m3);
  // by volume: ten whole layers and the half spheres of the eleventh
  EXPECT_NEAR(f.bulk_density_by_volume_kg_m3, 10.5 * n_layer * m1 / (kPi * R * R * v.height_m), 1e-9 * f.bulk_density_kg_m3);
  EXPECT_NEAR(f.particle_density_kg_m3, rho, 1e-9 * rho);
  EXPECT_NEAR(f.solid_fraction, f.bulk_density_kg_m3 / rho, 1e-12);
  EXPECT_NEAR(f.mean_diameter_m, d, 1e-15);
  // the interior grid (a tenth of d apart) samples the unit cell's pi/6: its error is the grid's
  // share of the sphere's surface, ~ (0.1 d)^2-scaled; 0.005 is a tenth of what a lattice
  // step changes (pi/6 = 0.524 against bcc 0.680)
  EXPECT_NEAR(f.interior_solid_fraction, kPi / 6, 0.005);

  // the bed and the vessel turned together: the same figures (the vessel's own frame); the rim a
  // nanometre above the eleventh layer's centres, so that rounding moves none across it
  v.height_m = 10.5 * d + 1e-9;
  const augur::lab::VesselFill f2 = augur::lab::measure_vessel(v, L.x, L.r, L.m);
  EXPECT_EQ(f2.below_rim, 11 * per_layer);
  const Vec3 u = augur::normalized(Vec3{1, -2, 0.5});
  const double a = 0.7;
  augur::lab::Vessel vt = v;
  vt.base_centre_m = Vec3{0.3, -0.1, 0.2};
  vt.axis = turn(v.axis, u, a);
  std::vector<Vec3> xt;
  for (const Vec3& p : L.x) xt.push_back(vt.base_centre_m + turn(p, u, a));
  const augur::lab::VesselFill g = augur::lab::measure_vessel(vt, xt, L.r, L.m);
  EXPECT_EQ(g.below_rim, f2.below_rim);
  EXPECT_NEAR(g.bulk_density_by_volume_kg_m3, f2.bulk_density_by_volume_kg_m3, 1e-9 * f2.bulk_density_kg_m3);
  // the turned grid cuts the lattice's cells at the interior's boundary differently: a boundary
  // share of the ~600 interior spheres (1.3 % measured), not a bias of the sampling
  EXPECT_NEAR(g.interior_solid_fraction, kPi / 6, 0.01);
  // a sphere whose centre is outside the wall is not in the vessel
  std::vector<Vec3> out = L.x;
  std::vector<double> r = L.r, m = L.m;
  out.push_back({R + 1e-4, 0, 0.02});
  r.push_back(0.005);
  m.push_back(m1);
  EXPECT_EQ(augur::lab::measure_vessel(v, out, r, m).in_vessel, f.in_vessel);
}

// A heap whose sphere tops lie on a cone of angle alpha: the fit returns alpha in every sector;
// with the slope varying with azimuth, each sector's own.
TEST(LabHeap, ConeOfKnownAngle) {
  const double d = 0.004, R = 0.06, top = 0.04;
  for (double alpha_deg : {25.0, 35.5, 42.0}) {
    const double t = std::tan(alpha_deg * kPi / 180);
    std::vector<Vec3> x;
    std::vector<double> r;
    // a dense grid of spheres (a quarter diameter apart) whose tops are on the cone
    for (double px = -R; px <= R; px += 0.25 * d)
      for (double py = -R; py <= R; py += 0.25 * d) {
        const double rr = std::hypot(px, py);
        const double h = top - t * rr;
        if (rr > R || h < 0.5 * d) continue;
        x.push_back({px, py, h - 0.5 * d});
        r.push_back(0.5 * d);
      }
    augur::lab::HeapBase b;
    b.radius_m = R;
    const augur::lab::HeapFit f = augur::lab::fit_heap(b, x, r);
    EXPECT_EQ(f.sectors_fitted, 16);
    // the highest top in a bin lies at its inner edge, half a bin from the bin's centre: an offset
    // of the surface, not of its slope; what is left is the grid's placement within a bin
    EXPECT_NEAR(f.angle_deg, alpha_deg, 0.3) << alpha_deg;
    EXPECT_LT(f.spread_deg, 0.5) << alpha_deg;
    EXPECT_NEAR(f.top_m, top, 0.25 * d * t + 1e-9);
    EXPECT_NEAR(f.mean_diameter_m, d, 1e-12);
  }
  // the slope tan(35 + 5 cos(phi)) degrees: each sector's fit follows its azimuth
  std::vector<Vec3> x;
  std::vector<double> r;
  for (double px = -R; px <= R; px += 0.25 * d)
    for (double py = -R; py <= R; py += 0.25 * d) {
      const double rr = std::hypot(px, py), phi = std::atan2(py, px);
      const double h = top - std::tan((35 + 5 * std::cos(phi)) * kPi / 180) * rr;
      if (rr > R || h < 0.5 * d) continue;
      x.push_back({px, py, h - 0.5 * d});
      r.push_back(0.5 * d);
    }
  augur::lab::HeapBase b;
  b.radius_m = R;
  const augur::lab::HeapFit f = augur::lab::fit_heap(b, x, r);
  ASSERT_EQ(f.sectors_fitted, 16);
  // a sector's surface is the upper envelope of its spheres (the highest top per bin): where the
  // slope varies across the sector, the envelope follows its shallowest azimuth
  double mean = 0;
  for (const augur::lab::HeapSector& s : f.sectors) {
    double shallowest = 90;
    for (int k = 0; k <= 100; ++k)
      shallowest = std::min(shallowest, 35 + 5 * std::cos(s.azimuth_from_rad + 0.01 * k * (s.azimuth_to_rad - s.azimuth_from_rad)));
    EXPECT_NEAR(s.angle_deg, shallowest, 0.3) << s.azimuth_from_rad;
    mean += shallowest / 16;
  }
  EXPECT_NEAR(f.angle_deg, mean, 0.15);
  EXPECT_NEAR(f.spread_deg, 5 / std::sqrt(2.0), 0.5);  // about the rms of 5 cos(phi)
}

namespace {

const std::string kDrop = R"(augur: 1
name: drop
seed: 5
time:
  end_s: 0.6
  step_s: 2.0e-5
  stop_at_rest: {rms_speed_m_s: 0.003, hold_s: 0.02, after_s: 0.05}
contact: {normal: hertz, damping: restitution, tangential: mindlin, rolling: cdt}
materials:
  - {name: grains, youngs_modulus_Pa: 5.0e6, poisson_ratio: 0.3, density_kg_m3: 1000}
interactions:
  default: {friction: 0.5, rolling_friction: 0.2, restitution: 0.3}
domain:
  lo_m: [0, 0, 0]
  hi_m: [0.02, 0.02, 0.03]
walls:
  - {name: box, type: box, material: grains, lo_m: [0, 0, 0], hi_m: [0.02, 0.02, 0.03]}
fill:
  - name: bed
    region: {box: {lo_m: [0, 0, 0.005], hi_m: [0.02, 0.02, 0.025]}}
    count: 60
    material: grains
    size: {diameter_m: 0.002}
output:
  snapshot_interval_s: 0
  series_interval_s: 0.002
)";

RunControl quiet(const std::string& out = "") {
  RunControl c;
  c.out_dir = out;
  c.log = nullptr;
  c.checkpoint_interval_s = 0;
  return c;
}

// true if the rest criterion holds at row k of the series (the definition of docs/scenario_format.md)
bool at_rest(const augur::app::Series& s, std::size_t k, double v_max, double hold, double after) {
  const std::vector<double>& t = s["time_s"];
  const std::vector<double>& v = s["rms_speed_m_s"];
  if (t[k] - hold < after) return false;
  for (std::size_t j = k + 1; j-- > 0 && t[j] >= t[k] - hold;)
    if (!(v[j] < v_max)) return false;
  return true;
}

}  // namespace

TEST(LabRest, StopsAtTheFirstRowAtRest) {
  const fs::path d = scratch("rest");
  const Case c = Case::parse(kDrop, (d / "drop.yaml").string());
  const Result r = run(c, quiet());
  ASSERT_EQ(r.status(), RunStatus::completed);
  ASSERT_TRUE(r.summary.came_to_rest_s.has_value());
  const double t_rest = *r.summary.came_to_rest_s;
  EXPECT_LT(t_rest, 0.4) << "the bed comes to rest long before end_s";
  EXPECT_GE(t_rest, 0.05 + 0.02);
  EXPECT_EQ(r.summary.simulated_time_s, t_rest);
  const std::size_t n = r.series.rows();
  ASSERT_GT(n, 10u);
  EXPECT_TRUE(at_rest(r.series, n - 1, 0.003, 0.02, 0.05));
  for (std::size_t k = 0; k + 1 < n; ++k) EXPECT_FALSE(at_rest(r.series, k, 0.003, 0.02, 0.05)) << "row " << k;
  // the rms speed column is the particles' own: at the first row they fall from rest
  EXPECT_EQ(r.series["rms_speed_m_s"].front(), 0.0);

  // later after_s: not before it plus the hold
  Case late = c;
  late.set("time.stop_at_rest.after_s", "0.3");
  const Result l = run(late, quiet());
  ASSERT_TRUE(l.summary.came_to_rest_s.has_value());
  EXPECT_GE(*l.summary.came_to_rest_s, 0.32 - 1e-9);
  EXPECT_LT(*l.summary.came_to_rest_s, 0.33);
  // an end before the bed is at rest: the run goes to end_s
  Case never = c;
  never.set("time.end_s", "0.15");
  const Result e = run(never, quiet());
  EXPECT_FALSE(e.summary.came_to_rest_s.has_value());
  EXPECT_NEAR(e.summary.simulated_time_s, 0.15, 1e-9);

  // interrupted and resumed in its folder: the same stop, the same state
  RunControl half = quiet((d / "half").string());
  half.interrupt_after_steps = r.summary.step - 300;  // inside the hold window's rows
  ASSERT_EQ(run(c, half).status(), RunStatus::interrupted);
  const Result resumed = run(Case::from_checkpoint((d / "half").string()), quiet((d / "half").string()));
  ASSERT_TRUE(resumed.summary.came_to_rest_s.has_value());
  EXPECT_EQ(*resumed.summary.came_to_rest_s, t_rest);
  EXPECT_EQ(resumed.summary.state_hash, r.summary.state_hash);
  EXPECT_NE(slurp(d / "half" / "summary.json").find("\"came_to_rest_s\": "), std::string::npos);
  // resumed after it had come to rest: nothing more is run
  const Result again = run(Case::from_checkpoint((d / "half").string()), quiet((d / "half").string()));
  ASSERT_TRUE(again.summary.came_to_rest_s.has_value());
  EXPECT_EQ(*again.summary.came_to_rest_s, t_rest);
  EXPECT_EQ(again.summary.state_hash, r.summary.state_hash);
  // started from another folder's checkpoint inside the hold window: its own rows must span the hold
  RunControl early = quiet((d / "early").string());
  early.interrupt_after_steps = r.summary.step - 300;
  ASSERT_EQ(run(c, early).status(), RunStatus::interrupted);
  const double t0 = static_cast<double>(r.summary.step - 300) * 2.0e-5;
  const Result elsewhere = run(Case::from_checkpoint((d / "early").string()), quiet((d / "elsewhere").string()));
  ASSERT_TRUE(elsewhere.summary.came_to_rest_s.has_value());
  EXPECT_GE(*elsewhere.summary.came_to_rest_s, t0 + 0.02 - 1e-9) << "the hold counts from its own first row";
}

// The lab: section and stop_at_rest refuse what they cannot measure, naming the key.
TEST(LabScenario, BadLabSectionsAreRefusedWithTheirKey) {
  auto message = [](const std::string& text) {
    try {
      Case::parse(text, "lab.yaml");
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  const std::string vessel = "lab:\n  bulk_density:\n    vessel: {base_m: [0.01, 0.01, 0], radius_m: 0.008, height_m: 0.02}\n";
  EXPECT_NO_THROW(Case::parse(kDrop + vessel, "lab.yaml"));
  const Case ok = Case::parse(kDrop + vessel, "lab.yaml");
  ASSERT_TRUE(ok.scenario().lab.bulk_density.has_value());
  EXPECT_EQ(ok.scenario().lab.bulk_density->axis.z, 1.0) << "the axis defaults to up, against gravity";
  EXPECT_NE(ok.param("lab.bulk_density.vessel.radius_m").value.find("0.008"), std::string::npos);
  struct Row {
    std::string text, key;
  };
  const Row rows[] = {
      {"lab:\n  bulk_density:\n    vessel: {base_m: [0.01, 0.01, 0], height_m: 0.02}\n", "lab.bulk_density.vessel.radius_m"},
      {"lab:\n  bulk_density:\n    vessel: {base_m: [0.01, 0.01, 0], axis: [1, 0, 0], radius_m: 0.008, height_m: 0.02}\n",
       "lab.bulk_density.vessel.axis"},
      {"lab:\n  bulk_density:\n    vessel: {base_m: [0.5, 0.01, 0], radius_m: 0.008, height_m: 0.02}\n", "lab.bulk_density.vessel.base_m"},
      {"lab:\n  bulk_density: {}\n", "lab.bulk_density.vessel"},
      {"lab:\n  repose: {base: {centre_m: [0.01, 0.01, 0]}}\n", "lab.repose.base.radius_m"},
      {"lab:\n  repose: {base: {centre_m: [0.01, 0.01, 0], radius_m: 0.01}, fit_from: 0.5, fit_to: 0.4}\n", "lab.repose.fit_to"},
      {"lab:\n  repose: {base: {centre_m: [0.01, 0.01, 0], radius_m: 0.01}, sectors: 2}\n", "lab.repose.sectors"},
      {"lab:\n  shear: {}\n", "lab.shear"},
  };
  for (const Row& r : rows) {
    const std::string m = message(kDrop + r.text);
    EXPECT_NE(m.find("lab.yaml:"), std::string::npos) << m;
    EXPECT_NE(m.find(r.key), std::string::npos) << r.key << ": " << m;
  }
  std::string no_g = kDrop + "gravity_m_s2: [0, 0, 0]\nlab:\n  repose: {base: {centre_m: [0.01, 0.01, 0], radius_m: 0.01}}\n";
  EXPECT_NE(message(no_g).find("gravity"), std::string::npos) << message(no_g);
  std::string bad_rest = kDrop;
  bad_rest.replace(bad_rest.find("after_s: 0.05"), 13, "after_s: 0.6");
  EXPECT_NE(message(bad_rest).find("time.stop_at_rest.after_s"), std::string::npos) << message(bad_rest);
  bad_rest = kDrop;
  bad_rest.replace(bad_rest.find("hold_s: 0.02"), 12, "hold_s: 0");
  EXPECT_NE(message(bad_rest).find("time.stop_at_rest.hold_s"), std::string::npos) << message(bad_rest);
}

// augur lab bulk-density end to end on a small vessel: every seed's run folder, lab.json's
// statistics from its runs, fill.csv's struck-off spheres, the refusals (exit 2).
TEST(LabCli, BulkDensityOfTwoSeeds) {
  const fs::path d = scratch("cli");
  const std::string augur = std::string(AUGUR_BINARY_DIR) + "/app/augur";
  const std::string vessel = "lab:\n  bulk_density:\n    vessel: {base_m: [0.01, 0.01, 0], radius_m: 0.008, height_m: 0.012}\n";
  std::string text = kDrop;
  text.replace(text.find("  - {name: box"), std::string::npos, "");
  text.replace(text.find("  hi_m: [0.02, 0.02, 0.03]\nwalls"), 26, "  hi_m: [0.02, 0.02, 0.06]");
  text += "  - {name: floor, type: plane, material: grains, point_m: [0, 0, 0], normal: [0, 0, 1]}\n"
          "  - {name: vessel, type: cylinder, material: grains, axis_point_m: [0.01, 0.01, 0], axis: [0, 0, 1], radius_m: 0.008}\n"
          "fill:\n  - name: bed\n    region: {cylinder: {base_m: [0.01, 0.01, 0.002], axis: [0, 0, 1], radius_m: 0.007, height_m: 0.05}}\n"
          "    count: 400\n    material: grains\n    size: {diameter_m: 0.002}\n"
          "output:\n  snapshot_interval_s: 0\n  series_interval_s: 0.002\n" + vessel;
  std::ofstream(d / "vessel.yaml") << text;
  auto rc = [&](const std::string& args) {
    const int s = std::system((augur + " lab " + args + " >" + (d / "out.txt").string() + " 2>&1").c_str());
    return WIFEXITED(s) ? WEXITSTATUS(s) : -1;
  };
  ASSERT_EQ(rc("bulk-density " + (d / "vessel.yaml").string() + " --seeds 2 --quiet --out " + (d / "lab").string()), 0)
      << slurp(d / "out.txt");
  const std::string out = slurp(d / "out.txt");
  EXPECT_NE(out.find("bulk density: "), std::string::npos) << out;
  EXPECT_NE(out.find("standard error over 2 seeds"), std::string::npos) << out;
  EXPECT_TRUE(fs::exists(d / "lab" / "seed_5" / "summary.json"));
  EXPECT_TRUE(fs::exists(d / "lab" / "seed_6" / "run.h5"));
  // lab.json's mean and standard error are those of its runs
  const std::string js = slurp(d / "lab" / "lab.json");
  std::vector<double> rho;
  const std::regex per_run(R"re("seed": \d+,\s*"status": "completed",[^}]*?"bulk_density_kg_m3": ([-0-9.e+]+))re");
  for (std::sregex_iterator i(js.begin(), js.end(), per_run), e; i != e; ++i) rho.push_back(std::stod((*i)[1].str()));
  ASSERT_EQ(rho.size(), 2u) << js;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(js, m, std::regex(R"re("bulk_density_kg_m3": \{\s*"mean": ([-0-9.e+]+),\s*"stdev": ([-0-9.e+]+),\s*"standard_error": ([-0-9.e+]+))re")))
      << js;
  EXPECT_NEAR(std::stod(m[1].str()), 0.5 * (rho[0] + rho[1]), 1e-9 * rho[0]);
  EXPECT_NEAR(std::stod(m[3].str()), std::fabs(rho[0] - rho[1]) / 2, 1e-9 * rho[0]);  // s / sqrt(2) for two values
  EXPECT_GT(rho[0], 0);
  EXPECT_NE(rho[0], rho[1]) << "two seeds, two pours";
  // fill.csv: the struck-off spheres of the first seed weigh what lab.json says
  std::ifstream fill(d / "lab" / "fill.csv");
  std::string line;
  std::getline(fill, line);
  double kg = 0;
  while (std::getline(fill, line))
    if (line.rfind("5,", 0) == 0 && line.back() == '1') kg += 1000 * kPi / 6 * 8e-9;
  EXPECT_NEAR(kg / (kPi * 0.008 * 0.008 * 0.012), rho[0], 1e-6 * rho[0]);
  // refusals: an earlier run without --overwrite, a scenario without the vessel, an unknown test
  EXPECT_EQ(rc("bulk-density " + (d / "vessel.yaml").string() + " --seeds 1 --quiet --out " + (d / "lab").string()), 2);
  EXPECT_NE(slurp(d / "out.txt").find("--overwrite"), std::string::npos);
  std::ofstream(d / "plain.yaml") << kDrop;
  EXPECT_EQ(rc("bulk-density " + (d / "plain.yaml").string() + " --quiet --out " + (d / "plain").string()), 2);
  EXPECT_NE(slurp(d / "out.txt").find("lab.bulk_density"), std::string::npos) << slurp(d / "out.txt");
  EXPECT_EQ(rc("repose " + (d / "plain.yaml").string() + " --quiet --out " + (d / "plain").string()), 2);
  EXPECT_NE(slurp(d / "out.txt").find("lab.repose"), std::string::npos) << slurp(d / "out.txt");
  EXPECT_EQ(rc("shear " + (d / "vessel.yaml").string()), 2);
  EXPECT_EQ(rc("--help"), 0);
}

namespace {

// One sphere between the floor and a servo lid pressing it with 10 N, no gravity.
const std::string kPressed = R"(augur: 1
name: pressed
seed: 1
time: {end_s: 0.03, step_s: 1.0e-6}
contact: {normal: hertz, damping: restitution, tangential: mindlin, rolling: none}
materials:
  - {name: g, youngs_modulus_Pa: 1.0e8, poisson_ratio: 0.3, density_kg_m3: 2500}
interactions:
  default: {friction: 0.5, restitution: 0.3}
gravity_m_s2: [0, 0, 0]
domain:
  lo_m: [-0.01, -0.01, -0.001]
  hi_m: [0.01, 0.01, 0.012]
walls:
  - {name: floor, type: plane, material: g, point_m: [0, 0, 0], normal: [0, 0, 1]}
  - {name: lid, type: plane, material: g, point_m: [0, 0, 0.0101], normal: [0, 0, -1],
     motion: {type: load, axis: [0, 0, -1], force_N: 10, max_speed_m_s: 0.5, ramp_s: 0.002}}
fill:
  - {name: s, region: {box: {lo_m: [-0.0051, -0.0051, 0], hi_m: [0.0051, 0.0051, 0.0101]}}, count: 1, material: g,
     size: {diameter_m: 0.01}}
output: {snapshot_interval_s: 0, series_interval_s: 0.0005}
)";

}  // namespace

// The servo lid (motion: load) against Hertz's law: at rest the lid carries its load, the floor
// the same, and the lid stands 2 R - 2 delta above the floor with delta = (3 F / (4 E* sqrt(R)))^(2/3)
// (a sphere on a plane, E* = E / (2 (1 - nu^2)) for like materials).  A run interrupted and
// resumed in its folder ends with the same state (the servo's speed is all it carries).
TEST(LabLoadWall, ServoLidOnASphereFollowsHertz) {
  const fs::path d = scratch("pressed");
  const Case c = Case::parse(kPressed, (d / "pressed.yaml").string());
  double lid_z = 0, sphere_z = 0;
  RunControl rc = quiet();
  rc.on_snapshot = [&](const augur::dem::State& s) {
    lid_z = 0.0101 + s.walls[1].X_WB.p.z;
    sphere_z = s.particles.x[0].z;
  };
  const Result r = run(c, rc);
  ASSERT_EQ(r.status(), RunStatus::completed);
  const double F = 10, R = 0.005, E_star = 1e8 / (2 * (1 - 0.09));
  const double delta = std::pow(3 * F / (4 * E_star * std::sqrt(R)), 2.0 / 3.0);
  EXPECT_NEAR(r.series["wall.lid.force_z_N"].back(), F, 1e-6 * F);
  EXPECT_NEAR(r.series["wall.floor.force_z_N"].back(), -F, 1e-6 * F);
  // the overlaps: 1e-6 of delta (the servo's residual force error, 1e-6 F, moves delta by 2/3 of it)
  EXPECT_NEAR(lid_z, 2 * R - 2 * delta, 1e-6 * delta) << "delta " << delta;
  EXPECT_NEAR(sphere_z, R - delta, 1e-6 * delta);
  // the load ramps: halfway through the ramp the lid has not yet pressed more than half of it
  const std::vector<double>& t = r.series["time_s"];
  const std::vector<double>& f = r.series["wall.lid.force_z_N"];
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t[k] <= 0.001 + 1e-12) {
      EXPECT_LE(f[k], 0.5 * F + 1e-9) << t[k];
    }
  // a checkpoint in the middle of the approach: the resumed run ends bitwise where the whole one did
  RunControl half = quiet((d / "half").string());
  half.interrupt_after_steps = 1500;
  ASSERT_EQ(run(c, half).status(), RunStatus::interrupted);
  const Result resumed = run(Case::from_checkpoint((d / "half").string()), quiet((d / "half").string()));
  EXPECT_EQ(resumed.summary.state_hash, r.summary.state_hash);
  // refused: a load without its force or top speed
  std::string bad = kPressed;
  bad.replace(bad.find("force_N: 10, "), 13, "");
  EXPECT_THROW(Case::parse(bad, "pressed.yaml"), ScenarioError);
  try {
    Case::parse(bad, "pressed.yaml");
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("walls[1].motion.force_N"), std::string::npos) << e.what();
  }
}

// measure_shear on a made-up curve: phi = F_S / F_N (moving means), its peak and the reading at
// at_m interpolated between rows, the normal stress; only rows after the plate's start count.
TEST(LabShear, CurveOfKnownForces) {
  augur::lab::ShearBox b;
  b.normal = {0, 0, 1};
  b.direction = {1, 0, 0};
  b.speed_m_s = 0.1;
  b.start_s = 0.05;
  b.area_m2 = 0.0036;
  b.at_m = 0.006;
  b.smooth_m = 1e-9;  // no averaging: each row its own
  std::vector<double> t;
  std::vector<Vec3> f;
  // before the start: anything; after: F_N = 1800 N, F_S rising to 0.5 F_N at u = 5 mm then 0.4 F_N
  for (int k = 0; k <= 1600; ++k) {
    const double tk = 1e-4 * k, u = 0.1 * (tk - 0.05);
    const double fs = u <= 0 ? 123.0 : (u < 0.005 ? 900 * u / 0.005 : 720.0);
    t.push_back(tk);
    f.push_back({-fs, 0, -1800});  // the sample holds the plate back (-x) and presses it down (-z)
  }
  const augur::lab::ShearCurve c = augur::lab::measure_shear(b, t, f);
  ASSERT_EQ(c.displacement_m.size(), 1100u);
  EXPECT_NEAR(c.displacement_m.front(), 1e-5, 1e-12);
  EXPECT_NEAR(c.peak_phi, 0.5, 0.5 * 1e-5 / 0.005 + 1e-12);
  EXPECT_NEAR(c.peak_at_m, 0.005, 1e-5);
  EXPECT_NEAR(c.phi_at, 0.4, 1e-12);
  EXPECT_NEAR(c.normal_stress_Pa, 1800 / 0.0036, 1e-6);
  // a moving mean over 1 mm: a step in F_S is spread over +-0.5 mm, the plateau untouched
  b.smooth_m = 0.001;
  const augur::lab::ShearCurve m = augur::lab::measure_shear(b, t, f);
  EXPECT_NEAR(m.phi_at, 0.4, 1e-9);
  // the window centred at u0 averages the ramp and the plateau: 0.05 (25 - (u0 - 0.5)^2) + 0.4 (u0 - 4.5)
  // (u in mm), largest at u0 = 4.5 mm, 0.45
  EXPECT_NEAR(m.peak_phi, 0.45, 1e-3);
  EXPECT_NEAR(m.peak_at_m, 0.0045, 5e-5);  // the maximum is flat: a row or two either side
  // the run ends before at_m: NaN, never a made-up reading
  b.at_m = 0.2;
  EXPECT_TRUE(std::isnan(augur::lab::measure_shear(b, t, f).phi_at));
}

// augur calibrate on the small vessel: a bulk-density target met by the particle density, the
// finished runs reused when run again, a target out of the range's reach named with the nearest
// value found (exit 1), a bad targets file refused with file:line:key (exit 2).
TEST(LabCalibrate, MeetsABulkDensityTargetAndResumes) {
  const fs::path d = scratch("calibrate");
  const std::string augur = std::string(AUGUR_BINARY_DIR) + "/app/augur";
  std::string text = kDrop;
  text.replace(text.find("  step_s: 2.0e-5"), 16, "  rayleigh_fraction: 0.2");  // the step follows the density
  text.replace(text.find("  - {name: box"), std::string::npos, "");
  text.replace(text.find("  hi_m: [0.02, 0.02, 0.03]\nwalls"), 26, "  hi_m: [0.02, 0.02, 0.06]");
  text += "  - {name: floor, type: plane, material: grains, point_m: [0, 0, 0], normal: [0, 0, 1]}\n"
          "  - {name: vessel, type: cylinder, material: grains, axis_point_m: [0.01, 0.01, 0], axis: [0, 0, 1], radius_m: 0.008}\n"
          "fill:\n  - name: bed\n    region: {cylinder: {base_m: [0.01, 0.01, 0.002], axis: [0, 0, 1], radius_m: 0.007, height_m: 0.05}}\n"
          "    count: 400\n    material: grains\n    size: {diameter_m: 0.002}\n"
          "output:\n  snapshot_interval_s: 0\n  series_interval_s: 0.002\n"
          "lab:\n  bulk_density:\n    vessel: {base_m: [0.01, 0.01, 0], radius_m: 0.008, height_m: 0.012}\n";
  std::ofstream(d / "vessel.yaml") << text;
  auto targets = [&](double value, const std::string& range) {
    std::ofstream(d / "targets.yaml") << "augur_calibrate: 1\nname: tiny\ntargets:\n  - test: bulk_density\n    scenario: vessel.yaml\n"
                                         "    value: " << value << "\n    adjust: {key: \"materials[grains].density_kg_m3\", " << range << "}\n";
  };
  auto rc = [&](const std::string& args) {
    const int s = std::system((augur + " calibrate " + args + " --quiet >" + (d / "out.txt").string() + " 2>&1").c_str());
    return WIFEXITED(s) ? WEXITSTATUS(s) : -1;
  };
  targets(450, "min: 600, max: 1500");
  const std::string out = (d / "cal").string();
  ASSERT_EQ(rc((d / "targets.yaml").string() + " --out " + out), 0) << slurp(d / "out.txt");
  const std::string js = slurp(d / "cal" / "calibration.json");
  EXPECT_NE(js.find("\"status\": \"met\""), std::string::npos) << js;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(js, m, std::regex(R"re("lab_runs": (\d+))re")));
  const int runs = std::stoi(m[1].str());
  EXPECT_LE(runs, 6) << "the first step is proportional (rho_b = phi rho_p): a few runs meet 2 %";
  // the last run met the target at the value calibrated.yaml holds
  const std::string cal = slurp(d / "cal" / "calibrated.yaml");
  ASSERT_TRUE(std::regex_search(cal, m, std::regex(R"re(materials\[grains\]\.density_kg_m3: ([0-9.e+]+))re"))) << cal;
  const double rho_p = std::stod(m[1].str());
  EXPECT_GT(rho_p, 600);
  EXPECT_LT(rho_p, 1000) << "450 kg/m3 of bulk at a solid fraction of about 0.5";
  EXPECT_NE(slurp(d / "cal" / "calibrated" / "vessel.yaml").find("density_kg_m3: " + m[1].str()), std::string::npos);
  // run again: every run is reused, none is run
  ASSERT_EQ(rc((d / "targets.yaml").string() + " --out " + out), 0) << slurp(d / "out.txt");
  const std::string again = slurp(d / "out.txt");
  int reused = 0;
  for (std::size_t at = again.find("(reused)"); at != std::string::npos; at = again.find("(reused)", at + 1)) ++reused;
  EXPECT_EQ(reused, runs) << again;
  EXPECT_EQ(again.find("augur lab: seed"), std::string::npos) << again;
  // an edited scenario (another restitution): nothing is reused
  std::string edited = text;
  edited.replace(edited.find("restitution: 0.3"), 16, "restitution: 0.35");
  std::ofstream(d / "vessel.yaml") << edited;
  ASSERT_EQ(rc((d / "targets.yaml").string() + " --out " + out), 0) << slurp(d / "out.txt");
  EXPECT_NE(slurp(d / "out.txt").find("they are not reused"), std::string::npos) << slurp(d / "out.txt");
  EXPECT_EQ(slurp(d / "out.txt").find("(reused)"), std::string::npos);
  // out of reach: the nearest value found, exit 1
  targets(2000, "min: 600, max: 1500");
  EXPECT_EQ(rc((d / "targets.yaml").string() + " --out " + (d / "far").string()), 1) << slurp(d / "out.txt");
  EXPECT_NE(slurp(d / "out.txt").find("out of reach"), std::string::npos) << slurp(d / "out.txt");
  EXPECT_NE(slurp(d / "out.txt").find("nearest value found"), std::string::npos);
  // bad files: an empty range, an unknown key
  targets(450, "min: 900, max: 900");
  EXPECT_EQ(rc((d / "targets.yaml").string() + " --out " + (d / "bad").string()), 2);
  EXPECT_NE(slurp(d / "out.txt").find("targets.yaml:7: targets[0].adjust.max"), std::string::npos) << slurp(d / "out.txt");
  targets(450, "min: 600, max: 1500, step: 3");
  EXPECT_EQ(rc((d / "targets.yaml").string() + " --out " + (d / "bad").string()), 2);
  EXPECT_NE(slurp(d / "out.txt").find("targets[0].adjust.step: unknown key"), std::string::npos) << slurp(d / "out.txt");
}
