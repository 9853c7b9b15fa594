// augur size (app/size.hpp): the motor catalogue, the selection rules on given requirements
// (known answers), and the command's bad-input exit codes.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>

#include "app/scenario.hpp"
#include "app/size.hpp"
#include "machine/nameplate.hpp"
#include "machine/induction_motor.hpp"

#include <yaml-cpp/yaml.h>

namespace {

namespace fs = std::filesystem;
using augur::app::CatalogueMotor;
using augur::app::SizeRequirements;
using augur::app::SizeRules;

const std::string kCatalogue = std::string(AUGUR_SOURCE_DIR) + "/assets/iec_motors.csv";

fs::path scratch() {
  const fs::path p = fs::temp_directory_path() / ("augur_test_size_" + std::to_string(::getpid()));
  fs::create_directories(p);
  return p;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The shipped table: 19 IEC outputs x 2/4/6 poles, IE3 minimum efficiencies (IEC 60034-30-1).
TEST(SizeCatalogue, ShippedTableIsCompleteAndConsistent) {
  const std::vector<CatalogueMotor> c = augur::app::read_motor_catalogue(kCatalogue);
  ASSERT_EQ(c.size(), 57u);
  std::set<double> powers;
  for (const auto& m : c) powers.insert(m.power_kW);
  EXPECT_EQ(powers.size(), 19u);
  EXPECT_DOUBLE_EQ(*powers.begin(), 0.37);
  EXPECT_DOUBLE_EQ(*powers.rbegin(), 75);
  for (const auto& m : c) {
    if (m.power_kW == 11 && m.poles == 4) {
      EXPECT_DOUBLE_EQ(m.efficiency, 0.914);  // IE3, 4 poles, 11 kW
    }
    if (m.power_kW == 0.75 && m.poles == 2) {
      EXPECT_DOUBLE_EQ(m.efficiency, 0.807);
    }
    EXPECT_LT(m.rated_speed_rpm, 6000.0 / m.poles);
  }
}

// Every catalogue motor gives a nameplate the circuit fit accepts (rated power, speed, η, cos φ,
// T_LR/T_N, T_b/T_N): the start-up that augur size simulates is always possible.
TEST(SizeCatalogue, EveryMotorHasAFittableNameplate) {
  for (const auto& m : augur::app::read_motor_catalogue(kCatalogue)) {
    augur::machine::InductionNameplate np;
    np.P_rated_W = m.power_kW * 1e3;
    np.V_line_V = m.voltage_V;
    np.f_Hz = m.frequency_Hz;
    np.poles = m.poles;
    np.n_rated_rpm = m.rated_speed_rpm;
    np.breakdown_torque_ratio = m.breakdown_torque_ratio;
    np.locked_rotor_torque_ratio = m.locked_rotor_torque_ratio;
    np.efficiency = m.efficiency;
    np.power_factor = m.power_factor;
    np.J_rotor_kg_m2 = m.rotor_inertia_kg_m2;
    EXPECT_NO_THROW(augur::machine::fit_induction_nameplate(np)) << m.power_kW << " kW " << m.poles << " poles";
  }
}

std::string catalogue_error(const std::string& text) {
  const fs::path f = scratch() / "bad.csv";
  std::ofstream(f) << text;
  try {
    augur::app::read_motor_catalogue(f.string());
  } catch (const augur::app::ScenarioError& e) {
    return e.what();
  }
  return "(no error)";
}

const char* kHeader =
    "power_kW,poles,frame,voltage_V,frequency_Hz,rated_speed_rpm,efficiency,power_factor,rated_current_A,"
    "locked_rotor_torque_ratio,pull_up_torque_ratio,breakdown_torque_ratio,locked_rotor_current_ratio,rotor_inertia_kg_m2\n";
const char* kGood = "1.1,4,90S,400,50,1407,0.841,0.75,2.52,2.3,1.95,2.7,5.2,0.0035\n";

TEST(SizeCatalogue, BadRowsNameFileLineColumnAndValue) {
  const std::string h = std::string("# comment\n") + kHeader, g = kGood;
  const fs::path f = scratch() / "bad.csv";
  auto has = [&](const std::string& text, const std::string& want) {
    const std::string e = catalogue_error(text);
    EXPECT_NE(e.find(want), std::string::npos) << "got: " << e << "\nwanted: " << want;
  };
  has("# only a comment\n", f.string() + ":1: empty catalogue");
  has(h, f.string() + ":2: no motors");
  has("power_kW,poles\n" + g, f.string() + ":1: header: no column voltage_V");
  has(h + g + "1.5,4,90L,400,50,1415,abc,0.76,3.34,2.4,2.04,2.7,5.4,0.0045\n", f.string() + ":4: efficiency: 'abc'; expected an efficiency in (0, 1)");
  has(h + "1.5,4,90L,400,50,1515,0.853,0.76,3.34,2.4,2.04,2.7,5.4,0.0045\n", ":3: rated_speed_rpm: 1515; expected a rated speed in (0, synchronous");
  has(h + "1.5,3,90L,400,50,1415,0.853,0.76,3.34,2.4,2.04,2.7,5.4,0.0045\n", ":3: poles: 3; expected an even number of poles");
  has(h + "1.5,4,90L,400,50,1415,0.853,0.76,3.34,2.4,2.04,0.9,5.4,0.0045\n", ":3: breakdown_torque_ratio: 0.9; expected T_b/T_N > 1 (breakdown torque below rated torque)");
  has(h + "1.5,4,90L,400,50,1415,0.853,0.76,3.34,2.8,2.04,2.7,5.4,0.0045\n", ":3: locked_rotor_torque_ratio: 2.8; expected T_LR/T_N > 0 and below the breakdown ratio");
  has(h + "1.5,4,90L,400,50,1415,0.853,0.76,4.0,2.4,2.04,2.7,5.4,0.0045\n", ":3: rated_current_A: 4; expected a rated current > 0 (A); P/(sqrt(3) V efficiency power_factor)");
  has(h + "1.5,4,90L,400,50,1415\n", ":3: 6 fields; expected 14 as in the header");
  has(h + "1.5,4,90L,400,50,1415,0.853,0.76,3.34,2.4,2.04,2.7,5.4,0\n", ":3: rotor_inertia_kg_m2: 0; expected a rotor inertia > 0");
  EXPECT_EQ(catalogue_error(h + g), "(no error)");
  const std::string missing = catalogue_error("");
  EXPECT_NE(missing.find(":1: empty catalogue"), std::string::npos) << missing;
}

TEST(SizeSelection, NearestStandardRatio) {
  EXPECT_DOUBLE_EQ(augur::app::nearest_standard_ratio(14.5, 0.06), 14);
  EXPECT_DOUBLE_EQ(augur::app::nearest_standard_ratio(15.2, 0.06), 16);
  EXPECT_DOUBLE_EQ(augur::app::nearest_standard_ratio(250, 0.06), 250);
  EXPECT_DOUBLE_EQ(augur::app::nearest_standard_ratio(300, 0.06), 0);  // 250 is 17 % off
  EXPECT_DOUBLE_EQ(augur::app::nearest_standard_ratio(0.5, 0.06), 0);
}

CatalogueMotor motor(double kW, int poles, double rpm, double lr = 2.3, double pu = 1.95, double bd = 2.8) {
  CatalogueMotor m;
  m.power_kW = kW;
  m.poles = poles;
  m.rated_speed_rpm = rpm;
  m.locked_rotor_torque_ratio = lr;
  m.pull_up_torque_ratio = pu;
  m.breakdown_torque_ratio = bd;
  return m;
}

// Four motors; 100 rpm at the screw.  Through the gearbox (i = 14, 2 helical stages, η = 0.94)
// rated torques are: 0.75 kW/1400 rpm 67.3 N m, 1.1 kW/1420 rpm 97.3 N m, 1.5 kW/1430 rpm
// 131.8 N m; the 2-pole 1.1 kW at 2850 rpm (i = 28, η = 0.94) 97.0 N m.
TEST(SizeSelection, SmallestMotorThatRunsAndStarts) {
  const std::vector<CatalogueMotor> cat = {motor(1.5, 4, 1430), motor(1.1, 2, 2850, 2.3, 2.0), motor(1.1, 4, 1420),
                                           motor(0.75, 4, 1400)};
  const double k = 14 * 0.94;
  SizeRules rules;  // SF 1.15, start margin 1.3, breakdown margin 1.25
  SizeRequirements req{100, 60, 100, 100};
  auto c = augur::app::select_motor(cat, req, rules);
  ASSERT_TRUE(c.found);
  // 0.75 kW: 1.15 x 60 / 67.3 = 1.025: overloaded; the 4-pole 1.1 kW is tried before the 2-pole one
  ASSERT_EQ(c.considered.size(), 2u);
  EXPECT_NE(c.considered[0].verdict.find("overloaded"), std::string::npos);
  EXPECT_NEAR(c.considered[0].run_load_factor, 1.15 * 60 / (750 / (1400 * std::numbers::pi / 30) * k), 1e-12);
  EXPECT_EQ(c.chosen.motor->power_kW, 1.1);
  EXPECT_EQ(c.chosen.motor->poles, 4);
  EXPECT_DOUBLE_EQ(c.chosen.ratio, 14);
  EXPECT_DOUBLE_EQ(c.chosen.gear_efficiency, 0.94);
  const double TN = 1100 / (1420 * std::numbers::pi / 30);
  EXPECT_NEAR(c.chosen.start_torque_ratio, 1.95 * TN * k / 100, 1e-12);  // pull-up is the smaller
  EXPECT_NEAR(c.chosen.screw_speed_rpm, 1420.0 / 14, 1e-12);

  // a heavier breakaway: the 4-pole 1.1 kW (1.90x) and the 2-pole (2.0 x 97.0/160 = 1.21x) cannot
  // start it with the 1.3 margin; the 1.5 kW can (1.95 x 131.8/160 = 1.61x)
  req.breakaway_torque_Nm = 160;
  c = augur::app::select_motor(cat, req, rules);
  ASSERT_TRUE(c.found);
  ASSERT_EQ(c.considered.size(), 4u);
  EXPECT_NE(c.considered[1].verdict.find("cannot start"), std::string::npos);
  EXPECT_NE(c.considered[2].verdict.find("cannot start"), std::string::npos);
  EXPECT_DOUBLE_EQ(c.considered[2].ratio, 28);
  EXPECT_EQ(c.chosen.motor->power_kW, 1.5);

  // a lower start margin lets the 2-pole start it (1.21 >= 1.2)
  rules.start_margin = 1.2;
  c = augur::app::select_motor(cat, req, rules);
  ASSERT_TRUE(c.found);
  EXPECT_EQ(c.chosen.motor->poles, 2);

  // peaks above breakdown / 1.25 are refused; nothing fits a 1000 N m load
  req = {100, 10, 300, 10};
  c = augur::app::select_motor(cat, req, SizeRules{});
  EXPECT_NE(c.considered[0].verdict.find("stalls on peaks"), std::string::npos);  // 2.8 x 67.3 = 188 < 1.25 x 300
  req = {100, 1000, 1000, 1000};
  EXPECT_FALSE(augur::app::select_motor(cat, req, SizeRules{}).found);
  // a screw speed no standard ratio reaches from any motor
  req = {5000, 1, 1, 1};
  c = augur::app::select_motor(cat, req, SizeRules{});
  EXPECT_FALSE(c.found);
  EXPECT_NE(c.considered[0].verdict.find("no standard ratio"), std::string::npos);
}

// Bad input never starts a run: exit code 2 with the reason.
TEST(SizeCommand, BadInputExitCodes) {
  const std::string augur = std::string(AUGUR_BINARY_DIR) + "/app/augur", src = AUGUR_SOURCE_DIR;
  const fs::path d = scratch();
  std::ofstream(d / "bad.csv") << kHeader << "1.1,4,90S,400,50,1407,0.841,0.75,2.52,2.3,1.95,0.7,5.2,0.0035\n";
  auto rc = [&](const std::string& args) {
    const int s = std::system(("cd " + src + " && " + augur + " size " + args + " >" + (d / "out.txt").string() + " 2>&1").c_str());
    return WIFEXITED(s) ? WEXITSTATUS(s) : -1;
  };
  const std::string dol = "scenarios/screw_startup_dol.yaml";
  EXPECT_EQ(rc("--help"), 0);
  EXPECT_EQ(rc(""), 2);
  EXPECT_EQ(rc(dol + " --service-factor 0.9"), 2);
  EXPECT_NE(slurp(d / "out.txt").find("--service-factor 0.9: expected a number >= 1"), std::string::npos) << slurp(d / "out.txt");
  EXPECT_EQ(rc(dol + " --service-factor"), 2);
  EXPECT_EQ(rc(dol + " --frobnicate"), 2);
  EXPECT_EQ(rc("no_such.yaml"), 2);
  EXPECT_EQ(rc(dol + " --catalogue " + (d / "bad.csv").string()), 2);
  EXPECT_NE(slurp(d / "out.txt").find((d / "bad.csv").string() + ":2: breakdown_torque_ratio: 0.7"), std::string::npos)
      << slurp(d / "out.txt");
  EXPECT_EQ(rc(dol + " --catalogue " + (d / "none.csv").string()), 2);
  EXPECT_EQ(rc("scenarios/settle.yaml"), 2);  // no machine: section
  EXPECT_NE(slurp(d / "out.txt").find("machine: missing"), std::string::npos) << slurp(d / "out.txt");
  fs::remove_all(d);
}

}  // namespace

namespace {

// The whole command on a shortened full conveyor: both runs, size.json, and the chosen motor's
// DOL current peak equal to its fitted circuit's locked-rotor current (the first rows after
// switch-on are at standstill; 2 %: the row is up to 2 ms in, the rotor turning).
TEST(SizeCommand, ShortRunChoosesTheSmallestMotorAndReportsItsStart) {
  const std::string augur = std::string(AUGUR_BINARY_DIR) + "/app/augur", src = AUGUR_SOURCE_DIR;
  const fs::path d = scratch() / "short";
  const std::string cmd = "cd " + src + " && " + augur +
                          " size scenarios/screw_startup_dol.yaml --quiet --set time.end_s=0.3 --set fill[0].mass_kg=0.5"
                          " --set machine.drive.start_s=0.05 --out " + d.string() + " >" + (d.parent_path() / "short.txt").string() + " 2>&1";
  const int s = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(s) && WEXITSTATUS(s) == 0) << slurp(d.parent_path() / "short.txt");
  const YAML::Node j = YAML::LoadFile((d / "size.json").string());
  EXPECT_GT(j["requirement"]["mean_torque_Nm"].as<double>(), 0);
  EXPECT_GT(j["requirement"]["breakaway_torque_Nm"].as<double>(), 0);
  // the CEMA / ISO 7119 hand calculation at the steady run's fill and at the loading class (30A)
  const YAML::Node hand = j["hand_calculation"];
  ASSERT_TRUE(hand.IsMap());
  const YAML::Node hm = hand["at_measured_fill"], hc = hand["at_loading_class"];
  EXPECT_DOUBLE_EQ(hc["fill_level"].as<double>(), 0.30);
  EXPECT_GT(hm["fill_level"].as<double>(), 0);
  EXPECT_NEAR(hm["speed_rpm"].as<double>(), j["requirement"]["screw_speed_rpm"].as<double>(), 1e-9);
  EXPECT_NEAR(hc["mass_flow_kg_s"].as<double>() / hm["mass_flow_kg_s"].as<double>(),
              hc["fill_level"].as<double>() / hm["fill_level"].as<double>(), 1e-9);  // capacity ∝ fill
  EXPECT_GT(hc["iso7119"]["shaft_power_W"].as<double>(), hc["iso7119"]["no_load_power_W"].as<double>());
  EXPECT_DOUBLE_EQ(j["chosen"]["power_kW"].as<double>(), 0.37);  // a few W of load: the smallest
  EXPECT_EQ(j["chosen"]["poles"].as<int>(), 4);
  EXPECT_DOUBLE_EQ(j["chosen"]["gear_ratio"].as<double>(), 14);  // 1380 rpm to 96 rpm: 14.3 -> 14
  const double t95 = j["startup"]["time_to_95pct_speed_s"].as<double>();
  EXPECT_GT(t95, 0);
  EXPECT_LT(t95, 0.2);
  // the chosen motor's circuit, fitted as augur size fits it
  const auto cat = augur::app::read_motor_catalogue(kCatalogue);
  const CatalogueMotor* m = nullptr;
  for (const auto& c : cat)
    if (c.power_kW == 0.37 && c.poles == 4) m = &c;
  ASSERT_NE(m, nullptr);
  augur::machine::InductionNameplate np;
  np.P_rated_W = 370;
  np.V_line_V = 400;
  np.f_Hz = 50;
  np.poles = 4;
  np.n_rated_rpm = m->rated_speed_rpm;
  np.breakdown_torque_ratio = m->breakdown_torque_ratio;
  np.locked_rotor_torque_ratio = m->locked_rotor_torque_ratio;
  np.efficiency = m->efficiency;
  np.power_factor = m->power_factor;
  np.J_rotor_kg_m2 = m->rotor_inertia_kg_m2;
  if (j["startup"]["locked_rotor_current_fitted"].as<bool>()) np.locked_rotor_current_ratio = m->locked_rotor_current_ratio;
  const auto circuit = augur::machine::fit_induction_nameplate(np).circuit;
  const double I_lr = augur::machine::induction_at_slip(circuit, augur::machine::rated_supply(circuit), 1.0).current_A;
  EXPECT_NEAR(j["startup"]["peak_current_A"].as<double>(), I_lr, 0.02 * I_lr);
  fs::remove_all(d);
}

}  // namespace

namespace {

// The load decides the motor: a catalogue of small motors (4 to 80 W, the 0.37 kW row's
// ratios, current and inertia scaled with power) and the shortened conveyor with two beds.
// The heavier bed needs more torque at the shaft, so a larger motor; each chosen motor
// meets the three rules on the requirement size.json reports, recomputed here from the
// catalogue row, and the next smaller motor fails one.  A torque wrong by 70x either way
// would choose the smallest motor for both beds or none.
TEST(SizeCommand, TheLoadDecidesTheMotor) {
  const std::string augur = std::string(AUGUR_BINARY_DIR) + "/app/augur", src = AUGUR_SOURCE_DIR;
  const fs::path d = scratch() / "load";
  fs::create_directories(d);
  const std::vector<double> watts{4, 6, 9, 12, 18, 25, 37, 55, 80};
  {
    std::ofstream f(d / "small.csv");
    f << kHeader;
    for (double p : watts) {
      const double s = p / 370.0;
      f << p / 1000 << ",4,56,400,50,1380,0.773,0.70," << 0.987 * s << ",2.2,1.87,2.5,4.2," << 0.0012 * std::pow(s, 1.2)
        << "\n";
    }
  }
  struct Choice {
    YAML::Node j;
    double power_W = 0;
  };
  auto size = [&](double mass_kg) {
    const fs::path o = d / ("bed" + std::to_string(static_cast<int>(mass_kg * 10)));
    const std::string cmd = "cd " + src + " && " + augur + " size scenarios/screw_startup_dol.yaml --quiet" +
                            " --catalogue " + (d / "small.csv").string() +
                            " --set time.end_s=0.3 --set fill[0].mass_kg=" + std::to_string(mass_kg) +
                            " --set machine.drive.start_s=0.05 --out " + o.string() + " >" + (d / "out.txt").string() +
                            " 2>&1";
    const int s = std::system(cmd.c_str());
    EXPECT_TRUE(WIFEXITED(s) && WEXITSTATUS(s) == 0) << slurp(d / "out.txt");
    Choice c;
    c.j = YAML::LoadFile((o / "size.json").string());
    c.power_W = 1000 * c.j["chosen"]["power_kW"].as<double>();
    return c;
  };
  const Choice light = size(0.5), heavy = size(1.6);
  const YAML::Node rl = light.j["requirement"], rh = heavy.j["requirement"];
  EXPECT_GT(rh["mean_torque_Nm"].as<double>(), 1.5 * rl["mean_torque_Nm"].as<double>());
  // (the breakaway is the same for both here: with the drive started at 0.05 s the screw's
  // own acceleration under the ideal speed source sets it, before the bed has settled)
  EXPECT_GT(heavy.power_W, light.power_W);
  EXPECT_GT(light.power_W, watts.front());  // not the smallest by default
  EXPECT_LT(heavy.power_W, watts.back());
  const SizeRules rules;
  for (const Choice* c : {&light, &heavy}) {
    const YAML::Node r = c->j["requirement"], ch = c->j["chosen"];
    const double i = ch["gear_ratio"].as<double>(), eta = ch["gear_efficiency"].as<double>();
    // rated torque of a catalogue row at power P (W): P / omega_N
    auto tn = [](double p) { return p / (1380 * 2 * std::numbers::pi / 60); };
    auto passes = [&](double p) {
      const double TN = tn(p) * i * eta;
      return rules.service_factor * r["mean_torque_Nm"].as<double>() <= TN &&
             1.87 * TN >= rules.start_margin * r["breakaway_torque_Nm"].as<double>() &&
             2.5 * TN >= rules.breakdown_margin * r["peak_torque_Nm"].as<double>();
    };
    EXPECT_TRUE(passes(c->power_W)) << c->power_W << " W";
    const auto it = std::find(watts.begin(), watts.end(), std::round(c->power_W));
    ASSERT_NE(it, watts.end()) << c->power_W;
    if (it != watts.begin()) {
      EXPECT_FALSE(passes(*(it - 1))) << *(it - 1) << " W";
    }
  }
  fs::remove_all(d);
}

}  // namespace
