// Sensors and hand estimates: the CEMA 350 / ISO 7119 formulas against the
// reference table of the perlite paper's screws and the CEMA capacity table;
// the outlet load cell against its analytic step and ramp responses; the
// hold-up and fill-level columns of a screw run against the particles placed
// inside the screw; the load cells' state across a resume; bad input.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <regex>
#include <sstream>
#include <string>

#include "app/estimates.hpp"
#include "app/runner.hpp"
#include "app/scenario.hpp"
#include "app/sensors.hpp"
#include "io/run_output.hpp"
#include "verification_helpers.hpp"

namespace fs = std::filesystem;
using namespace augur::app;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("augur_test_sensors_" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

// half a unit of the last printed digit of a table entry: the table's rounding
double rounding_of(const std::string& cell) {
  const auto dot = cell.find('.');
  const int decimals = dot == std::string::npos ? 0 : static_cast<int>(cell.size() - dot - 1);
  return 0.5 * std::pow(10.0, -decimals);
}

std::string error_of(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    parse_scenario(text, std::string(AUGUR_SOURCE_DIR) + "/scenarios/screw_conveyor.yaml", sets);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string screw_conveyor() { return slurp(std::string(AUGUR_SOURCE_DIR) + "/scenarios/screw_conveyor.yaml"); }

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("test setup: '" + from + "' not in the scenario");
  return text.replace(at, from.size(), to);
}

}  // namespace

// Every row of project_screw_D250_d139_analytical_capacity_power.csv (D = 0.25 m,
// d = 0.139 m, per metre of length), within the rounding of its printed digits.
TEST(Estimates, ReproduceTheProjectScrewTable) {
  const auto csv = augur::dem::testing::read_reference_csv("project_screw_D250_d139_analytical_capacity_power.csv");
  ASSERT_EQ(csv.header.size(), 11u);
  ASSERT_GE(csv.rows.size(), 84u);
  for (const auto& row : csv.rows) {
    const ScrewGeometry g{0.25, 0.139, std::stod(row[0]), 1.0, 0};
    BulkMaterial m;
    m.bulk_density_kg_m3 = std::stod(row[3]);
    m.material_factor = 0.6;  // the table's F_m; F_d from the diameter (37 for 10 in), F_b = 1
    const double rpm = std::stod(row[1]), fill = std::stod(row[2]);
    const ScrewEstimates e = screw_estimates(g, m, rpm, fill);
    m.progress_resistance = 4;
    const ScrewEstimates e4 = screw_estimates(g, m, rpm, fill);
    const std::string at = row[0] + " m, " + row[1] + " rpm, fill " + row[2] + ", " + row[3] + " kg/m3";
    EXPECT_NEAR(e.volume_flow_m3_s * 3600, std::stod(row[4]), rounding_of(row[4])) << at;
    EXPECT_NEAR(e.mass_flow_kg_s * 3600, std::stod(row[5]), rounding_of(row[5])) << at;
    EXPECT_NEAR(e.iso.progress_W, std::stod(row[6]), rounding_of(row[6])) << at;
    EXPECT_NEAR(e4.iso.progress_W, std::stod(row[7]), rounding_of(row[7])) << at;
    EXPECT_NEAR(e.iso.no_load_W, std::stod(row[8]), rounding_of(row[8])) << at;
    EXPECT_DOUBLE_EQ(e.iso.lift_W, 0.0);
    EXPECT_NEAR(e.cema.material_W, std::stod(row[9]), rounding_of(row[9])) << at;
    EXPECT_NEAR(e.cema.friction_W, std::stod(row[10]), rounding_of(row[10])) << at;
    EXPECT_EQ(e.cema.diameter_factor, 37);
  }
}

// CEMA 350 capacity per rpm of a standard 12-in screw (3-in schedule-40 pipe,
// 3.5 in outside; full pitch) at 15, 30 and 45 % loading: the formula gives the
// table's figure within its printed rounding (0.05 ft^3/h per rpm).
TEST(Estimates, CemaCapacityTableSpotCheck) {
  const auto csv = augur::dem::testing::read_reference_csv("cema350_capacity_per_rpm_by_trough_loading.csv");
  const double in = 0.0254, ft3 = std::pow(0.3048, 3);
  const ScrewGeometry g{12 * in, 3.5 * in, 12 * in, 1.0, 0};
  int checked = 0;
  for (const auto& row : csv.rows) {
    if (row[1] != "12" || (row[0] != "15" && row[0] != "30A" && row[0] != "45")) continue;
    const ScrewEstimates e = screw_estimates(g, BulkMaterial{}, 1.0, cema_loading_fraction(row[0]));
    EXPECT_NEAR(e.volume_flow_m3_s * 3600 / ft3, std::stod(row[3]), 0.05) << "class " << row[0];
    ++checked;
  }
  EXPECT_EQ(checked, 3);
}

TEST(Estimates, FactorsAndLiftPower) {
  EXPECT_DOUBLE_EQ(cema_loading_fraction("30B"), 0.30);
  EXPECT_DOUBLE_EQ(cema_loading_fraction("45"), 0.45);
  EXPECT_THROW(cema_loading_fraction("30C"), std::invalid_argument);
  EXPECT_EQ(cema_diameter_factor(0.25), 37);    // 9.8 in: the 10-in screw
  EXPECT_EQ(cema_diameter_factor(0.06), 18);    // below the table: its smallest (6 in)
  EXPECT_EQ(cema_diameter_factor(0.3048), 55);  // 12 in
  // ISO P_st = I_m H / 367 is the potential energy rate m g H (367 ~ 3600 / 9.81)
  BulkMaterial m;
  m.bulk_density_kg_m3 = 800;
  const double incline = 20 * std::numbers::pi / 180;
  const ScrewEstimates e = screw_estimates({0.2, 0.06, 0.2, 5.0, incline}, m, 40, 0.3);
  EXPECT_NEAR(e.iso.lift_W, e.mass_flow_kg_s * 9.81 * 5.0 * std::sin(incline), 2e-4 * e.iso.lift_W);
  EXPECT_DOUBLE_EQ(e.iso.total_W, e.iso.progress_W + e.iso.no_load_W + e.iso.lift_W);
  EXPECT_DOUBLE_EQ(screw_estimates({0.2, 0.06, 0.2, 5.0, incline}, m, -40, 0.3).mass_flow_kg_s, e.mass_flow_kg_s);
}

// The two lags advance by their exact solution with the input held over a
// step, so a unit step is reproduced to rounding at any step size:
// y = 1 - (1 + t/tau) e^(-t/tau), y' = (t/tau^2) e^(-t/tau).
TEST(LoadCell, StepResponseIsExact) {
  for (double h : {1e-5, 1e-3, 0.05}) {
    const double tau = 0.1;
    LoadCell lc(tau);
    double t = 0;
    for (int k = 0; k < static_cast<int>(1.0 / h); ++k) {
      lc.advance(1.0, h);
      t += h;
      const double x = t / tau, ex = std::exp(-x);
      ASSERT_NEAR(lc.mass_kg(), 1 - (1 + x) * ex, 1e-12) << h << " s steps, t = " << t;
      ASSERT_NEAR(lc.flow_kg_s(), x / tau * ex, 1e-10) << h << " s steps, t = " << t;
    }
  }
}

// A ramp m = q t: y = q (t - 2 tau + (t + 2 tau) e^(-t/tau)), y' = q (1 - (1 + t/tau) e^(-t/tau)).
// The input held over each step leads the ramp by at most one step h, so y is
// within q h and y' within q h / tau; the flow settles to q (lag 2 tau).
TEST(LoadCell, RampResponse) {
  const double tau = 0.2, q = 0.05, h = 1e-4;
  LoadCell lc(tau);
  double t = 0;
  for (int k = 0; k < 20000; ++k) {
    t += h;
    lc.advance(q * t, h);
    const double x = t / tau, ex = std::exp(-x);
    ASSERT_NEAR(lc.mass_kg(), q * (t - 2 * tau + (t + 2 * tau) * ex), q * h) << t;
    ASSERT_NEAR(lc.flow_kg_s(), q * (1 - (1 + x) * ex), q * h / tau) << t;
  }
  EXPECT_NEAR(lc.flow_kg_s(), q, 1e-3 * q);
}

// The screw conveyor with 30 beads placed between the flights (inside the swept
// cylinder) and 30 in the hopper (outside): the first row's hold-up is the
// first 30 exactly, its fill level their bulk volume over the free annulus;
// afterwards the hold-up stays within the particles present.
TEST(Sensors, HoldupAndFillLevelInAScrewRun) {
  std::string text = replace(screw_conveyor(), "inlets:\n",
                             "fill:\n"
                             "  - {name: in_screw, material: grains, count: 30, size: {diameter_m: 0.005},\n"
                             "     region: {box: {lo_m: [0.08, -0.018, -0.018], hi_m: [0.2, 0.018, 0.018]}}}\n"
                             "  - {name: in_hopper, material: grains, count: 30, size: {diameter_m: 0.005},\n"
                             "     region: {box: {lo_m: [0.015, -0.015, 0.05], hi_m: [0.055, 0.015, 0.09]}}}\n"
                             "inlets:\n");
  const fs::path dir = scratch("holdup");
  const Scenario sc = parse_scenario(text, std::string(AUGUR_SOURCE_DIR) + "/scenarios/screw_conveyor.yaml",
                                     {"time.end_s=0.02", "output.series_interval_s=0.002", "estimates.loading_class=30B",
                                      "estimates.material_factor=0.6", "materials[0].bulk_density_kg_m3=550"});
  ASSERT_TRUE(sc.screw.has_value());
  EXPECT_EQ(sc.screw->source, "params");
  EXPECT_NEAR(sc.screw->geometry.outer_diameter_m, 0.06, 1e-12);
  EXPECT_DOUBLE_EQ(sc.screw->geometry.shaft_diameter_m, 0.024);
  EXPECT_DOUBLE_EQ(sc.screw->geometry.pitch_m, 0.06);
  EXPECT_NEAR(sc.screw->geometry.length_m, 0.234, 1e-12);
  EXPECT_DOUBLE_EQ(sc.screw->geometry.incline_rad, 0.0);
  RunOptions opt;
  opt.out_dir = dir.string();
  opt.progress = false;
  ASSERT_EQ(run_scenario(sc, opt), kExitOk);
  const augur::io::SeriesTable t = augur::io::read_series_csv(dir / "series.csv");
  const std::size_t ih = t.column("holdup_kg"), ifl = t.column("fill_level"), ip = t.column("mass_present_kg");
  ASSERT_LT(ih, t.names.size());
  ASSERT_LT(ifl, t.names.size());
  const double m_bead = 1000 * std::numbers::pi / 6 * std::pow(0.005, 3);
  const double annulus = std::numbers::pi / 4 * (0.06 * 0.06 - 0.024 * 0.024) * 0.234;
  EXPECT_NEAR(t.rows[0][ip], 60 * m_bead, 1e-12 * m_bead);
  EXPECT_NEAR(t.rows[0][ih], 30 * m_bead, 1e-12 * m_bead);
  EXPECT_NEAR(t.rows[0][ifl], 30 * m_bead / 550 / annulus, 1e-9 * t.rows[0][ifl]);
  for (const auto& r : t.rows) {
    EXPECT_GE(r[ih], 0);
    EXPECT_LE(r[ih], r[ip] + 1e-15);
  }
  const std::string summary = slurp(dir / "summary.json");
  for (const char* key : {"\"holdup_kg\"", "\"fill_level\"", "\"estimates\"", "\"at_measured_fill\"", "\"at_loading_class\"",
                          "\"loading_class\": \"30B\"", "\"material_factor\": 0.6", "\"bulk_density_kg_m3\": 550"})
    EXPECT_NE(summary.find(key), std::string::npos) << key;
}

// Beads shot down into an outlet: the load cells' filter state goes into the
// checkpoint, so a run interrupted between rows resumes bitwise.
TEST(Sensors, LoadCellStateResumesBitwise) {
  const std::string text = R"(augur: 1
name: weigh
seed: 5
time: {end_s: 0.02, rayleigh_fraction: 0.2}
materials:
  - {name: grains, youngs_modulus_Pa: 5.0e6, poisson_ratio: 0.3, density_kg_m3: 1000}
domain: {lo_m: [0, 0, 0], hi_m: [0.02, 0.02, 0.04]}
walls:
  - {name: box, type: box, material: grains, lo_m: [0, 0, 0], hi_m: [0.02, 0.02, 0.04]}
fill:
  - {name: bed, region: {box: {lo_m: [0, 0, 0.01], hi_m: [0.02, 0.02, 0.04]}}, count: 200, material: grains,
     size: {diameter_m: 0.002}, velocity_m_s: [0, 0, -1.5], velocity_jitter_m_s: 0.1}
outlets:
  - {name: bin, region: {box: {lo_m: [0, 0, 0], hi_m: [0.02, 0.02, 0.008]}}, load_cell_tau_s: 0.004}
output: {snapshot_interval_s: 0.01, series_interval_s: 0.001}
)";
  const fs::path a = scratch("whole"), b = scratch("resumed");
  const Scenario sc = parse_scenario(text, (a / "in.yaml").string());
  RunOptions opt;
  opt.progress = false;
  opt.out_dir = a.string();
  ASSERT_EQ(run_scenario(sc, opt), kExitOk);
  opt.out_dir = b.string();
  opt.interrupt_after_steps = 411;  // between series rows
  ASSERT_EQ(run_scenario(sc, opt), kExitInterrupted);
  opt.interrupt_after_steps = -1;
  opt.threads = 0;
  ASSERT_EQ(resume_run(b.string(), opt), kExitOk);
  EXPECT_EQ(slurp(a / "series.csv"), slurp(b / "series.csv"));
  const std::regex hash(R"re("state_hash": "([0-9a-f]+)")re");
  std::smatch ha, hb;
  const std::string sa = slurp(a / "summary.json"), sb = slurp(b / "summary.json");
  ASSERT_TRUE(std::regex_search(sa, ha, hash));
  ASSERT_TRUE(std::regex_search(sb, hb, hash));
  EXPECT_EQ(ha[1].str(), hb[1].str());
  // the beads arrived: the load cell read a flow, and no machine means no estimates
  const augur::io::SeriesTable t = augur::io::read_series_csv(a / "series.csv");
  double peak = 0;
  for (const auto& r : t.rows) peak = std::max(peak, r[t.column("outlet.bin.load_cell_kg_s")]);
  EXPECT_GT(peak, 0);
  EXPECT_NE(sa.find("\"estimates\": null"), std::string::npos);
}

TEST(Sensors, BadInputIsNamed) {
  const std::string sc = screw_conveyor();
  EXPECT_NE(error_of(sc, {"estimates.loading_class=31"}).find("estimates.loading_class: '31'; expected one of"), std::string::npos)
      << error_of(sc, {"estimates.loading_class=31"});
  EXPECT_NE(error_of(sc, {"estimates.progress_resistance=0"}).find("expected the ISO 7119 progress resistance"), std::string::npos);
  EXPECT_NE(error_of(sc, {"outlets[0].load_cell_tau_s=0"}).find("outlets[0].load_cell_tau_s: '0'; expected a load-cell time constant"),
            std::string::npos);
  EXPECT_NE(error_of(sc, {"materials[0].bulk_density_kg_m3=2000"}).find("expected a bulk density in (0, density_kg_m3]"),
            std::string::npos);
  // estimates need a screw on the shaft
  const std::string drum = slurp(std::string(AUGUR_SOURCE_DIR) + "/scenarios/drum.yaml") + "estimates: {material_factor: 1}\n";
  EXPECT_NE(error_of(drum).find("estimates: a mapping; expected no estimates: section, or a machine whose shaft wall is a screw"),
            std::string::npos)
      << error_of(drum);
}
