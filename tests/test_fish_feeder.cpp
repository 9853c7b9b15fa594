// A DEM run of the third-party fish-feeder auger (issue #3).
//
// The auger STL (millimetres, Meshmixer) is imported, its rotation axis is
// detected by `inspect` (not assumed), and it turns at a prescribed speed as a
// rotating mesh wall inside a U-trough housing generated around that axis
// (radial clearance 0.6 mm, a hopper above the inlet, an outlet in the bottom
// at the far end).  The supplied fish_feeder_body.stl is a printable part in
// its own print frame (not placed round the auger), so the run uses the
// generated housing; see docs/geometry.md.  A free-flowing material (2 mm
// beads, friction 0.3) falls from the hopper onto the flights; the test asserts
// that material is discharged through the outlet, that the mass ledger closes,
// and that the auger needs a positive drive torque about its axis.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <stdexcept>

#include "dem/simulation.hpp"
#include "geometry/inspect.hpp"
#include "geometry/mesh_io.hpp"
#include "geometry/screw.hpp"

namespace g = augur::geometry;
using namespace augur::dem;
using augur::Vec3;

namespace {

struct Result {
  MassLedger ledger;
  double present_kg = 0, drive_torque_Nm = 0;
};

Result run(double omega_rad_s, double t_end_s) {
  const std::string file = std::string(AUGUR_SOURCE_DIR) + "/assets/third_party/fish_feeder/fish_feeder_auger.stl";
  const double d_p = 0.002;
  auto auger = std::make_shared<TriMesh>(g::load_cad(file, 1e-3));
  const g::MeshReport rep = g::inspect(*auger, {.particle_diameter_m = d_p, .axis = {}, .find_axis = true});
  EXPECT_TRUE(rep.axis.found && rep.screw.is_screw);
  if (!rep.axis.found) throw std::runtime_error("no axis found for " + file);
  const Vec3 d = rep.axis.axis.direction;  // about +x
  const Vec3 p0 = rep.axis.axis.point_m;   // on the axis at the x = -40 mm end
  EXPECT_GT(d.x, 0.99);

  g::HousingParams h;
  h.shape = g::HousingParams::Shape::trough;
  h.screw_outer_diameter_m = rep.screw.outer_diameter_m;
  h.clearance_m = 0.0006;
  h.wall_thickness_m = 0.001;
  h.length_m = rep.screw.length_m + 0.001;
  h.axis_point_m = p0 - 0.0005 * d;
  h.axis = d;
  h.up = {0, 0, 1};
  h.inlet_start_m = 0.004;
  h.inlet_length_m = 0.02;
  h.inlet_width_m = 0.016;
  h.outlet_length_m = 0.022;
  h.outlet_width_m = 0.016;
  h.hopper_height_m = 0.03;
  h.target_edge_m = d_p;
  auto housing = std::make_shared<TriMesh>(g::make_housing(h));
  EXPECT_TRUE(housing->issues().empty());
  const double Ri = 0.5 * h.screw_outer_diameter_m + h.clearance_m;

  Model m;
  Interaction in;
  in.friction = 0.3;
  in.restitution = 0.3;
  m.materials.add(Material{"pellets", 1e6, 0.3, 1000}, in);
  m.materials.add(Material{"pla", 1e6, 0.3, 1250}, in);
  m.materials.set_all_interactions(in);
  m.dt_s = 2e-5;
  m.max_radius_m = 0.5 * d_p;
  m.domain.lo = {-0.05, -0.03, -0.04};
  m.domain.hi = {0.05, 0.03, 0.08};
  const double omega = omega_rad_s;
  Wall wa = Wall::from_mesh("auger", auger, 1);
  wa.motion.kind = WallMotion::Kind::rotate;
  wa.motion.axis_point_m = p0;
  wa.motion.axis = d;
  wa.motion.omega_rad_s = omega;
  wa.moment_point = p0;
  m.walls.push_back(wa);
  m.walls.push_back(Wall::from_mesh("housing", housing, 1));
  // discharge: below the outlet opening, outside the housing
  const double x_out1 = h.axis_point_m.x + h.length_m - 0.25 * h.screw_outer_diameter_m;
  const double z_bottom = p0.z - Ri - h.wall_thickness_m;
  m.outlets.push_back(Outlet{"outlet", Region::box({x_out1 - 0.024, -0.02, -0.035}, {x_out1 + 0.002, 0.02, z_bottom - 0.001})});

  Simulation sim(m, 7);
  // the hopper's inside: inlet footprint, from the cover up
  const double x_in0 = h.axis_point_m.x + h.inlet_start_m;
  const double z_cover = p0.z + Ri + h.wall_thickness_m;
  Fill f;
  f.name = "hopper";
  f.region = Region::box({x_in0 + 0.0005, -0.0075, z_cover + 0.002}, {x_in0 + 0.0195, 0.0075, z_cover + 0.029});
  f.count = 400;
  f.size.kind = SizeDistribution::Kind::fixed;
  f.size.diameter_m = d_p;
  sim.fill(f);
  const double m0 = sim.particle_mass_kg();

  const double t_end = t_end_s;
  const auto steps = static_cast<std::int64_t>(t_end / m.dt_s);
  double torque_sum = 0;
  std::int64_t torque_n = 0;
  for (std::int64_t k = 0; k < steps; ++k) {
    sim.step();
    if (sim.state().time_s > 0.3) {
      torque_sum += -dot(sim.report().wall_loads[0].torque_Nm, d);  // drive torque = -(load about +axis)
      ++torque_n;
    }
  }
  Result r;
  r.ledger = sim.state().ledger;
  r.present_kg = sim.particle_mass_kg();
  r.drive_torque_Nm = torque_sum / static_cast<double>(std::max<std::int64_t>(1, torque_n));
  EXPECT_NEAR(r.ledger.inserted_kg, m0, 1e-12);
  std::printf("  %.0f rev/s, %lld steps: inserted %.4g g, discharged %.4g g (%lld particles), lost %lld, present "
              "%.4g g; mean drive torque after 0.3 s %.3g N m\n",
              omega / (2 * std::numbers::pi), static_cast<long long>(steps), 1e3 * r.ledger.inserted_kg,
              1e3 * r.ledger.discharged_kg, static_cast<long long>(r.ledger.discharged),
              static_cast<long long>(r.ledger.lost), 1e3 * r.present_kg, r.drive_torque_Nm);
  return r;
}

}  // namespace

// 4 rev/s for 1 s: most of the material leaves; at rest for 0.5 s: none does (the
// outlet is 35 mm downstream of the hopper, so only the flights can carry it there).
TEST(FishFeeder, AugerConveysMaterialToTheOutlet) {
  const Result still = run(0.0, 0.5);
  EXPECT_EQ(still.ledger.discharged, 0);
  const Result r = run(4 * 2 * std::numbers::pi, 1.0);  // left-handed flight turning +x: conveys towards +x
  const auto& L = r.ledger;
  EXPECT_NEAR(L.inserted_kg, r.present_kg + L.discharged_kg + L.lost_kg, 1e-9 * L.inserted_kg);
  EXPECT_GT(L.discharged_kg, 0.5 * L.inserted_kg) << "material must leave through the outlet";
  EXPECT_LT(L.lost, 5) << "particles escaped the housing";
  EXPECT_GT(r.drive_torque_Nm, 0) << "the bed must resist the auger's rotation";
}

// The same auger in its own housing (fish_feeder_body.stl placed by the
// scenario's pose), driven by a 12 V DC gear motor through the Bullet drive
// train: material fed through the slot leaves through the discharge hole, the
// bed resists the auger (negative DEM torque about the axis), and the motor
// draws more than its no-load current.
#include <filesystem>

#include "app/runner.hpp"
#include "app/scenario.hpp"
#include "io/run_output.hpp"

struct FeederRun {
  double torque = 0, current = 0, discharged = 0, lost = 0, inserted = 0;
};

FeederRun run_feeder(const std::vector<std::string>& extra) {
  const std::string file = std::string(AUGUR_SOURCE_DIR) + "/scenarios/fish_feeder.yaml";
  std::vector<std::string> sets = {"time.end_s=1.3", "output.snapshot_interval_s=0"};
  sets.insert(sets.end(), extra.begin(), extra.end());
  const augur::app::Scenario sc = augur::app::load_scenario(file, sets);
  const auto dir = std::filesystem::temp_directory_path() / ("augur_fish_" + std::to_string(::getpid()));
  augur::app::RunOptions opt;
  opt.out_dir = dir.string();
  opt.threads = 2;
  opt.progress = false;
  EXPECT_EQ(augur::app::run_scenario(sc, opt), 0);
  const augur::io::SeriesTable t = augur::io::read_series_csv(dir / "series.csv");
  auto col = [&](const std::string& name) {
    const std::size_t i = t.column(name);
    EXPECT_LT(i, t.names.size()) << "no column " << name;
    return i < t.names.size() ? i : 0;
  };
  const std::size_t it = col("time_s"), iq = col("shaft_torque_dem_Nm"), ii = col("motor_current_A"),
                    id = col("outlet.discharge.discharged_kg"), il = col("mass_lost_kg"), iin = col("mass_inserted_kg");
  double torque = 0, current = 0, discharged = 0, lost = 0, inserted = 0;
  int n = 0;
  for (const std::vector<double>& v : t.rows) {
    discharged = v[id];
    lost = v[il];
    inserted = v[iin];
    if (v[it] < 0.8) continue;
    torque += v[iq];
    current += v[ii];
    ++n;
  }
  std::filesystem::remove_all(dir);
  EXPECT_GT(n, 10);
  return {torque / std::max(n, 1), current / std::max(n, 1), discharged, lost, inserted};
}

TEST(FishFeederValidation, ScenarioWithItsOwnHousingAndDcMotor) {
  const FeederRun r = run_feeder({});
  const double torque = r.torque, current = r.current, discharged = r.discharged, lost = r.lost, inserted = r.inserted;
  // no-load current: bearing friction 1e-4 N m / (30 x 0.8) / 0.02 N m/A = 0.21 mA
  EXPECT_GT(discharged, 0.1 * inserted) << "material leaves through the discharge hole";
  EXPECT_LT(lost, 0.02 * inserted) << "almost nothing escapes the housing";
  EXPECT_LT(torque, 0) << "the bed resists the auger";
  EXPECT_GT(current, 0.21e-3) << "the motor carries the load";
  EXPECT_LT(current, 0.6) << "far below the 6 A stall current";
}

// The same at a prescribed speed (the ideal speed source, as codes that prescribe rotation do).
TEST(FishFeederValidation, ScenarioWithItsOwnHousingAtPrescribedSpeed) {
  const FeederRun r = run_feeder({"machine.drive={type: speed, rpm: 191, ramp_s: 0.05, start_s: 0.1, rotor_inertia_kg_m2: 1.0e-6}"});
  EXPECT_GT(r.discharged, 0.1 * r.inserted);
  EXPECT_LT(r.lost, 0.02 * r.inserted);
  EXPECT_LT(r.torque, 0) << "positive drive torque: the bed resists the auger";
}
