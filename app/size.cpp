#include "app/size.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>

#include "app/estimates.hpp"
#include "app/runner.hpp"
#include "app/scenario.hpp"
#include "app/transient.hpp"
#include "io/run_output.hpp"
#include "machine/gearbox.hpp"
#include "machine/induction_motor.hpp"
#include "machine/nameplate.hpp"

namespace augur::app {
namespace fs = std::filesystem;

double CatalogueMotor::rated_torque_Nm() const { return power_kW * 1e3 / (rated_speed_rpm * std::numbers::pi / 30); }

// --- catalogue ------------------------------------------------------------------

namespace {

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r"), b = s.find_last_not_of(" \t\r");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream ss(line);
  for (std::string x; std::getline(ss, x, ',');) f.push_back(trim(x));
  if (!line.empty() && line.back() == ',') f.emplace_back();
  return f;
}

}  // namespace

std::vector<CatalogueMotor> read_motor_catalogue(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ScenarioError(path + ": cannot read the motor catalogue; expected a CSV file such as assets/iec_motors.csv (--catalogue FILE)");
  // column -> what it must be
  const std::vector<std::pair<std::string, std::string>> cols = {
      {"power_kW", "a rated power > 0 (kW)"},
      {"poles", "an even number of poles 2 .. 64"},
      {"voltage_V", "a rated line voltage > 0 (V)"},
      {"frequency_Hz", "a rated frequency > 0 (Hz)"},
      {"rated_speed_rpm", "a rated speed in (0, synchronous speed 120 f/poles) (rev/min)"},
      {"efficiency", "an efficiency in (0, 1)"},
      {"power_factor", "a power factor in (0, 1]"},
      {"rated_current_A", "a rated current > 0 (A)"},
      {"locked_rotor_torque_ratio", "T_LR/T_N > 0 and below the breakdown ratio"},
      {"pull_up_torque_ratio", "T_u/T_N > 0, at most the breakdown ratio"},
      {"breakdown_torque_ratio", "T_b/T_N > 1"},
      {"locked_rotor_current_ratio", "I_LR/I_N > 1"},
      {"rotor_inertia_kg_m2", "a rotor inertia > 0 (kg m^2)"}};
  std::map<std::string, std::size_t> at;
  std::size_t frame_col = std::string::npos, ncols = 0;
  std::vector<CatalogueMotor> out;
  std::string line;
  int ln = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++ln;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const std::vector<std::string> f = split_csv(t);
    const std::string where = path + ":" + std::to_string(ln) + ": ";
    if (!header) {
      header = true;
      ncols = f.size();
      for (std::size_t k = 0; k < f.size(); ++k) {
        at[f[k]] = k;
        if (f[k] == "frame") frame_col = k;
      }
      for (const auto& [name, what] : cols)
        if (!at.count(name)) throw ScenarioError(where + "header: no column " + name + "; expected the columns of assets/README.md (" + what + ")");
      continue;
    }
    if (f.size() != ncols)
      throw ScenarioError(where + std::to_string(f.size()) + " fields; expected " + std::to_string(ncols) + " as in the header");
    std::map<std::string, double> v;
    for (const auto& [name, what] : cols) {
      const std::string& s = f[at[name]];
      char* end = nullptr;
      const double x = std::strtod(s.c_str(), &end);
      if (s.empty() || *end != '\0' || !std::isfinite(x)) throw ScenarioError(where + name + ": '" + s + "'; expected " + what);
      v[name] = x;
    }
    auto bad = [&](const std::string& name, const std::string& why = "") {
      char num[64];
      std::snprintf(num, sizeof num, "%.6g", v[name]);
      std::string what;
      for (const auto& c : cols)
        if (c.first == name) what = c.second;
      throw ScenarioError(where + name + ": " + num + "; expected " + what + why);
    };
    CatalogueMotor m;
    m.line = ln;
    m.power_kW = v["power_kW"];
    m.voltage_V = v["voltage_V"];
    m.frequency_Hz = v["frequency_Hz"];
    m.rated_speed_rpm = v["rated_speed_rpm"];
    m.efficiency = v["efficiency"];
    m.power_factor = v["power_factor"];
    m.rated_current_A = v["rated_current_A"];
    m.locked_rotor_torque_ratio = v["locked_rotor_torque_ratio"];
    m.pull_up_torque_ratio = v["pull_up_torque_ratio"];
    m.breakdown_torque_ratio = v["breakdown_torque_ratio"];
    m.locked_rotor_current_ratio = v["locked_rotor_current_ratio"];
    m.rotor_inertia_kg_m2 = v["rotor_inertia_kg_m2"];
    if (frame_col != std::string::npos) m.frame = f[frame_col];
    const double p = v["poles"];
    if (!(p >= 2 && p <= 64 && p == std::floor(p) && static_cast<int>(p) % 2 == 0)) bad("poles");
    m.poles = static_cast<int>(p);
    if (!(m.power_kW > 0)) bad("power_kW");
    if (!(m.voltage_V > 0)) bad("voltage_V");
    if (!(m.frequency_Hz > 0)) bad("frequency_Hz");
    const double n_sync = 120 * m.frequency_Hz / m.poles;
    if (!(m.rated_speed_rpm > 0 && m.rated_speed_rpm < n_sync)) bad("rated_speed_rpm", " (" + std::to_string(static_cast<int>(n_sync)) + " rev/min here)");
    if (!(m.efficiency > 0 && m.efficiency < 1)) bad("efficiency");
    if (!(m.power_factor > 0 && m.power_factor <= 1)) bad("power_factor");
    if (!(m.rated_current_A > 0)) bad("rated_current_A");
    if (!(m.breakdown_torque_ratio > 1)) bad("breakdown_torque_ratio", " (breakdown torque below rated torque)");
    if (!(m.locked_rotor_torque_ratio > 0 && m.locked_rotor_torque_ratio < m.breakdown_torque_ratio)) bad("locked_rotor_torque_ratio");
    if (!(m.pull_up_torque_ratio > 0 && m.pull_up_torque_ratio <= m.breakdown_torque_ratio)) bad("pull_up_torque_ratio");
    if (!(m.locked_rotor_current_ratio > 1)) bad("locked_rotor_current_ratio");
    if (!(m.rotor_inertia_kg_m2 > 0)) bad("rotor_inertia_kg_m2");
    // the three rated figures must describe one input power (as the nameplate fit requires)
    const double I = m.power_kW * 1e3 / (std::sqrt(3.0) * m.voltage_V * m.efficiency * m.power_factor);
    if (std::abs(m.rated_current_A / I - 1) > 0.02)
      bad("rated_current_A", "; P/(sqrt(3) V efficiency power_factor) = " + std::to_string(I) + " A (more than 2 % apart)");
    out.push_back(m);
  }
  if (!header) throw ScenarioError(path + ":1: empty catalogue; expected a header line and one motor per line");
  if (out.empty()) throw ScenarioError(path + ":" + std::to_string(ln) + ": no motors; expected one motor per line after the header");
  return out;
}

// --- selection -------------------------------------------------------------------

const std::vector<double>& standard_gear_ratios() {
  static const std::vector<double> r = {1.25, 1.4,  1.6, 1.8, 2,   2.24, 2.5, 2.8, 3.15, 3.55, 4,   4.5, 5,   5.6,
                                        6.3,  7.1,  8,   9,   10,  11.2, 12.5, 14, 16,   18,   20,  22.4, 25, 28,
                                        31.5, 35.5, 40,  45,  50,  56,   63,  71,  80,   90,   100, 112, 125, 140,
                                        160,  180,  200, 224, 250};
  return r;
}

double nearest_standard_ratio(double exact, double max_error) {
  if (!(exact > 0)) return 0;
  double best = 0, err = std::numeric_limits<double>::infinity();
  for (double r : standard_gear_ratios())
    if (std::abs(std::log(r / exact)) < err) err = std::abs(std::log(r / exact)), best = r;
  return std::abs(exact / best - 1) <= max_error ? best : 0;
}

SizeChoice select_motor(const std::vector<CatalogueMotor>& catalogue, const SizeRequirements& req, const SizeRules& rules) {
  // trial order: power, then 4, 6, 2 poles (others after), then catalogue order
  std::vector<const CatalogueMotor*> order;
  for (const auto& m : catalogue) order.push_back(&m);
  auto pole_rank = [](int p) { return p == 4 ? 0 : p == 6 ? 1 : p == 2 ? 2 : 3 + p; };
  std::stable_sort(order.begin(), order.end(), [&](const CatalogueMotor* a, const CatalogueMotor* b) {
    if (a->power_kW != b->power_kW) return a->power_kW < b->power_kW;
    return pole_rank(a->poles) < pole_rank(b->poles);
  });
  SizeChoice choice;
  char buf[256];
  for (const CatalogueMotor* m : order) {
    SizeCandidate c;
    c.motor = m;
    c.ratio = nearest_standard_ratio(m->rated_speed_rpm / req.screw_speed_rpm, rules.max_speed_error);
    if (c.ratio == 0) {
      std::snprintf(buf, sizeof buf, "no standard ratio within %.0f %% of %.4g", 100 * rules.max_speed_error,
                    m->rated_speed_rpm / req.screw_speed_rpm);
      c.verdict = buf;
      choice.considered.push_back(c);
      continue;
    }
    c.gear_efficiency = machine::gearbox_helical(c.ratio, machine::helical_stages_for_ratio(c.ratio)).efficiency_rated;
    c.screw_speed_rpm = m->rated_speed_rpm / c.ratio;
    const double k = c.ratio * c.gear_efficiency, TN = m->rated_torque_Nm();  // motor torque → shaft torque
    c.run_load_factor = rules.service_factor * req.mean_torque_Nm / (TN * k);
    c.start_torque_ratio = req.breakaway_torque_Nm > 0
                               ? std::min(m->locked_rotor_torque_ratio, m->pull_up_torque_ratio) * TN * k / req.breakaway_torque_Nm
                               : std::numeric_limits<double>::infinity();
    c.breakdown_torque_ratio = req.peak_torque_Nm > 0 ? m->breakdown_torque_ratio * TN * k / req.peak_torque_Nm
                                                      : std::numeric_limits<double>::infinity();
    if (c.run_load_factor > 1) {
      std::snprintf(buf, sizeof buf, "overloaded: SF x mean torque = %.3g of rated", c.run_load_factor);
    } else if (c.start_torque_ratio < rules.start_margin) {
      std::snprintf(buf, sizeof buf, "cannot start: min(locked-rotor, pull-up) torque = %.3g x breakaway (need %.3g)",
                    c.start_torque_ratio, rules.start_margin);
    } else if (c.breakdown_torque_ratio < rules.breakdown_margin) {
      std::snprintf(buf, sizeof buf, "stalls on peaks: breakdown torque = %.3g x peak (need %.3g)", c.breakdown_torque_ratio,
                    rules.breakdown_margin);
    } else {
      c.ok = true;
      std::snprintf(buf, sizeof buf, "fits: load %.3g of rated at SF %.3g, start torque %.3g x breakaway", c.run_load_factor,
                    rules.service_factor, c.start_torque_ratio);
    }
    c.verdict = buf;
    choice.considered.push_back(c);
    if (c.ok) {
      choice.found = true;
      choice.chosen = c;
      break;
    }
  }
  return choice;
}

// --- the command ------------------------------------------------------------------

namespace {

const char* kSizeHelp = R"(usage: augur size SCENARIO.yaml [--service-factor 1.15] [--catalogue assets/iec_motors.csv]
                  [--out DIR] [--rpm N] [--ramp S] [--start-margin 1.3] [--set key=value ...]
                  [--threads N] [--quiet]

Sizes the drive motor and gearbox of the scenario's conveyor (the scenario needs a machine:
section; its fill is taken as the full conveyor at the start):
  1. runs the scenario with an ideal speed source at the target screw speed (DIR/steady):
     shaft torque and power, mean and peak over the steady window (time.steady_from_s), and the breakaway torque
  2. picks the smallest catalogue motor and standard gear ratio (helical, CEMA efficiency)
     that runs within rating at the service factor (SF x mean torque <= rated torque through
     the gearbox), starts the full conveyor (min(locked-rotor, pull-up) torque through the
     gearbox >= start margin x breakaway) and does not stall on peaks (breakdown torque
     >= 1.25 x peak)
  3. runs the chosen motor's direct-on-line start-up (DIR/startup): time to speed, current peak
Writes DIR/size.json and DIR/size.md and prints the result.

options:
  --service-factor F   >= 1 (default 1.15)
  --catalogue FILE     motor table (default assets/iec_motors.csv, else the source tree's; columns in assets/README.md)
  --out DIR            output folder (default runs/<scenario name>_size)
  --rpm N              target screw speed (default: the scenario's drive: speed rpm, or the
                       motor's rated speed / gear ratio)
  --ramp S             speed-source ramp from rest for the steady case (default: the scenario's
                       speed ramp, else 0.2 s)
  --start-margin M     >= 1 (default 1.3: covers a 12 % mains voltage dip, T ~ V^2)
  --set key=value      scenario override for both runs (e.g. --set time.end_s=1.5)
  --threads N, --quiet, --overwrite as for augur run (--overwrite: replace DIR/steady and DIR/startup)
Exit codes: 0 a motor was chosen, 1 none in the catalogue fits (or a run failed), 2 bad input.
)";

double parse_number(const std::string& opt, const std::string& v, double lo) {
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || !std::isfinite(x) || x < lo) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", lo);
    throw ScenarioError("augur size " + opt + " " + v + ": expected a number >= " + b);
  }
  return x;
}

// Target screw speed of the scenario's own drive.
double scenario_screw_rpm(const Scenario& sc) {
  const MachineSpec& ms = *sc.machine;
  const double N = ms.train.gear.ratio;
  if (ms.drive == DriveKind::speed) return ms.speed_rpm;
  if (const auto* ind = std::get_if<machine::InductionDrive>(&ms.motor.motor)) {
    double f_scale = 1;
    if (const auto* v = std::get_if<machine::VfdRamp>(&ind->starter)) f_scale = v->f_target_Hz / ind->motor.f_rated_Hz;
    return machine::induction_characteristics(ind->motor).rated_speed_rpm * f_scale / N;
  }
  return machine::rad_s_to_rpm(machine::dc_no_load_speed_rad_s(std::get<machine::DcMotor>(ms.motor.motor))) / N;
}

// The scenario text with machine.drive (and optionally machine.gearbox) replaced.
std::string with_drive(const Scenario& sc, const YAML::Node& drive, const YAML::Node& gearbox) {
  YAML::Node doc = YAML::Load(sc.text);
  YAML::Node old = doc["machine"]["drive"];
  YAML::Node d = YAML::Clone(drive);
  if (old["bearing"]) d["bearing"] = YAML::Clone(old["bearing"]);
  doc["machine"]["drive"] = d;
  if (gearbox) doc["machine"]["gearbox"] = gearbox;
  YAML::Emitter em;
  em << doc;
  return em.c_str();
}

struct RunResult {
  io::SeriesTable series;
  TransientMetrics transient;
  int status = 0;
};

RunResult run_case(const std::string& text, const std::string& path, const std::string& dir, RunOptions opt) {
  const Scenario sc = parse_scenario(text, path);
  opt.out_dir = dir;
  const Result res = run_cli(sc, opt);
  RunResult r;
  r.status = res.exit_code();
  if (r.status != kExitOk) return r;
  r.series = res.series.table();
  if (!res.summary.machine) throw ScenarioError(path + ": augur size needs a scenario with a machine: section (a driven shaft)");
  r.transient = res.summary.machine->transient;
  return r;
}

// Mean and peak of a column over t >= t0.
std::pair<double, double> mean_peak(const io::SeriesTable& t, const char* name, double t0) {
  const std::size_t it = t.column("time_s"), ic = t.column(name);
  double sum = 0, peak = -std::numeric_limits<double>::infinity();
  long n = 0;
  for (const auto& r : t.rows)
    if (r[it] >= t0) sum += r[ic], peak = std::max(peak, r[ic]), ++n;
  return {n ? sum / static_cast<double>(n) : 0.0, n ? peak : 0.0};
}

// ---- CEMA / ISO 7119 hand calculation ---------------------------------------------------
// app/estimates.hpp for the scenario's screw at the target speed: at the fill level the steady
// run measured and at the CEMA loading class of the scenario's estimates: section.
struct HandCalculation {
  bool available = false;
  ScrewEstimates measured_fill, loading_class;
};
HandCalculation hand_calculation(const Scenario& sc, double screw_rpm, double measured_fill) {
  if (!sc.screw) return {};
  const ScrewGeometry& g = sc.screw->geometry;
  return {true, screw_estimates(g, sc.estimates, screw_rpm, measured_fill),
          screw_estimates(g, sc.estimates, screw_rpm, cema_loading_fraction(sc.estimates.loading_class))};
}
io::JsonValue hand_calculation_json(const HandCalculation& h) {
  if (!h.available) return nullptr;
  return io::JsonValue::Object{{"at_measured_fill", estimates_json(h.measured_fill)},
                               {"at_loading_class", estimates_json(h.loading_class)}};
}
std::string hand_calculation_md(const HandCalculation& h, const std::string& loading_class) {
  if (!h.available) return "No screw on the driven shaft: no hand calculation.\n\n";
  std::string md = "| | fill | capacity (kg/s) | CEMA shaft power (W) | CEMA motor power (W) | ISO 7119 power (W) |\n|---|---|---|---|---|---|\n";
  char buf[512];
  for (const auto& [label, e] : {std::pair{std::string("measured fill"), &h.measured_fill},
                                 std::pair{"CEMA class " + loading_class, &h.loading_class}}) {
    std::snprintf(buf, sizeof buf, "| %s | %.3g | %.4g | %.4g | %.4g | %.4g |\n", label.c_str(), e->fill, e->mass_flow_kg_s,
                  e->cema.shaft_W, e->cema.motor_W, e->iso.total_W);
    md += buf;
  }
  return md + "\n";
}
// ------------------------------------------------------------------------------------------

}  // namespace

int size_command(const std::vector<std::string>& a) {
  std::string scenario, out, catalogue = "assets/iec_motors.csv";
  bool catalogue_given = false;
  std::vector<std::string> sets;
  SizeRules rules;
  double rpm = 0, ramp = -1;
  RunOptions opt;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::string arg = a[i];
    auto value = [&]() {
      if (i + 1 >= a.size()) throw ScenarioError("augur size " + a[i] + " needs a value (see augur size --help)");
      return a[++i];
    };
    if (a[i] == "--help" || a[i] == "-h") {
      std::fputs(kSizeHelp, stdout);
      return kExitOk;
    } else if (a[i] == "--service-factor") {
      rules.service_factor = parse_number(arg, value(), 1.0);
    } else if (a[i] == "--start-margin") {
      rules.start_margin = parse_number(arg, value(), 1.0);
    } else if (a[i] == "--catalogue") {
      catalogue = value();
      catalogue_given = true;
    } else if (a[i] == "--out") {
      out = value();
      if (out.empty()) throw ScenarioError("augur size --out '': expected a folder (leave --out out for the default)");
    } else if (a[i] == "--rpm") {
      rpm = parse_number(arg, value(), 1e-9);
    } else if (a[i] == "--ramp") {
      ramp = parse_number(arg, value(), 0.0);
    } else if (a[i] == "--set") {
      sets.push_back(value());
    } else if (a[i] == "--threads") {
      opt.threads = static_cast<int>(parse_number(arg, value(), 1.0));
    } else if (a[i] == "--quiet") {
      opt.progress = false;
    } else if (a[i] == "--overwrite") {
      opt.overwrite = true;
    } else if (a[i].rfind("--", 0) == 0) {
      throw ScenarioError("augur size: unknown option " + a[i] + " (see augur size --help)");
    } else if (scenario.empty()) {
      scenario = a[i];
    } else {
      throw ScenarioError("augur size: one scenario file only (got " + scenario + " and " + a[i] + ")");
    }
  }
  if (scenario.empty()) throw ScenarioError("augur size: give a scenario file: augur size SCENARIO.yaml (see augur size --help)");
  if (!catalogue_given) catalogue = shipped_file(catalogue);  // the default: ./assets, else the source tree's
  const std::vector<CatalogueMotor> motors = read_motor_catalogue(catalogue);
  const Scenario sc = load_scenario(scenario, sets);
  if (!sc.machine)
    throw ScenarioError(scenario + ": machine: missing; expected a machine: section with the driven shaft (docs/scenario_format.md)");
  const MachineSpec& ms = *sc.machine;
  if (rpm == 0) rpm = scenario_screw_rpm(sc);
  if (ramp < 0) ramp = ms.drive == DriveKind::speed ? ms.ramp_s : 0.2;
  if (out.empty()) out = "runs/" + sc.name + "_size";
  if (sc.fills.empty())
    std::fprintf(stderr, "augur size: warning: %s has no fill: the breakaway is that of the screw as it starts, not of a full conveyor\n",
                 scenario.c_str());
  fs::create_directories(out);

  // 1. steady case: ideal speed source at the target screw speed
  YAML::Node speed;
  speed["type"] = "speed";
  speed["rpm"] = rpm;
  speed["ramp_s"] = ramp;
  speed["start_s"] = ms.start_s;
  speed["rotor_inertia_kg_m2"] = ms.train.rotor_inertia_kg_m2;
  std::fprintf(stderr, "augur size: 1/2 steady case, ideal speed source at %.4g rpm -> %s/steady\n", rpm, out.c_str());
  const RunResult steady = run_case(with_drive(sc, speed, YAML::Node()), sc.path, out + "/steady", opt);
  if (steady.status != kExitOk) return steady.status;
  SizeRequirements req;
  req.screw_speed_rpm = rpm;
  const auto [mean_T, peak_T] = mean_peak(steady.series, "coupling_torque_Nm", sc.steady_from_s);
  req.mean_torque_Nm = mean_T;
  req.peak_torque_Nm = peak_T;
  req.breakaway_torque_Nm = steady.transient.breakaway_torque_Nm;
  const double w = rpm * std::numbers::pi / 30;
  const HandCalculation hand =
      hand_calculation(sc, rpm, sc.screw ? mean_peak(steady.series, "fill_level", sc.steady_from_s).first : 0.0);

  // 2. selection
  const SizeChoice choice = select_motor(motors, req, rules);
  io::JsonValue::Array considered;
  for (const SizeCandidate& c : choice.considered)
    considered.push_back(io::JsonValue::Object{{"power_kW", c.motor->power_kW}, {"poles", c.motor->poles},
                                               {"ratio", c.ratio}, {"verdict", c.verdict}});
  io::JsonValue::Object requirement{{"screw_speed_rpm", rpm},
                                    {"mean_torque_Nm", req.mean_torque_Nm},
                                    {"peak_torque_Nm", req.peak_torque_Nm},
                                    {"breakaway_torque_Nm", req.breakaway_torque_Nm},
                                    {"mean_power_W", req.mean_torque_Nm * w},
                                    {"peak_power_W", req.peak_torque_Nm * w},
                                    {"window_s", io::JsonValue::Array{sc.steady_from_s, sc.end_s}}};
  io::JsonValue::Object report{{"scenario", sc.name},
                               {"catalogue", catalogue},
                               {"rules", io::JsonValue::Object{{"service_factor", rules.service_factor},
                                                               {"start_margin", rules.start_margin},
                                                               {"breakdown_margin", rules.breakdown_margin},
                                                               {"max_speed_error", rules.max_speed_error}}},
                               {"requirement", requirement},
                               {"hand_calculation", hand_calculation_json(hand)},
                               {"considered", considered}};
  std::printf("requirement at the screw shaft (%.4g rpm, ideal speed source, %s/steady):\n"
              "  torque  mean %.4g N m, peak %.4g N m, breakaway %.4g N m (full conveyor from rest)\n"
              "  power   mean %.4g W, peak %.4g W\n",
              rpm, out.c_str(), req.mean_torque_Nm, req.peak_torque_Nm, req.breakaway_torque_Nm, req.mean_torque_Nm * w,
              req.peak_torque_Nm * w);
  std::string md = "# Drive sizing: " + sc.name + "\n\n";
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "## Requirement at the screw shaft\n\nIdeal speed source at %.4g rpm (`steady/`), window %.4g–%.4g s.\n\n"
                "| | torque (N m) | power (W) |\n|---|---|---|\n| mean | %.4g | %.4g |\n| peak | %.4g | %.4g |\n"
                "| breakaway (full conveyor) | %.4g | |\n\n",
                rpm, sc.steady_from_s, sc.end_s, req.mean_torque_Nm, req.mean_torque_Nm * w, req.peak_torque_Nm,
                req.peak_torque_Nm * w, req.breakaway_torque_Nm);
  md += buf;
  md += "## Hand calculation (CEMA 350 / ISO 7119, app/estimates.hpp)\n\n" + hand_calculation_md(hand, sc.estimates.loading_class);
  if (!choice.found) {
    report.emplace_back("chosen", nullptr);
    io::write_json(fs::path(out) / "size.json", report);
    io::write_file_atomic(fs::path(out) / "size.md", md + "No motor in the catalogue fits.\n");
    std::fprintf(stderr, "augur size: no motor in %s fits (the largest: %s); see %s/size.json\n", catalogue.c_str(),
                 choice.considered.empty() ? "none" : choice.considered.back().verdict.c_str(), out.c_str());
    return kExitFailed;
  }
  const SizeCandidate& c = choice.chosen;
  const CatalogueMotor& m = *c.motor;

  // 3. the chosen motor's direct-on-line start-up through the chosen gearbox
  YAML::Node np;
  np["power_W"] = m.power_kW * 1e3;
  np["voltage_V"] = m.voltage_V;
  np["frequency_Hz"] = m.frequency_Hz;
  np["poles"] = m.poles;
  np["rated_speed_rpm"] = m.rated_speed_rpm;
  np["breakdown_torque_ratio"] = m.breakdown_torque_ratio;
  np["locked_rotor_torque_ratio"] = m.locked_rotor_torque_ratio;
  np["efficiency"] = m.efficiency;
  np["power_factor"] = m.power_factor;
  np["rotor_inertia_kg_m2"] = m.rotor_inertia_kg_m2;
  machine::InductionNameplate fit{m.power_kW * 1e3, m.voltage_V, m.frequency_Hz, m.poles, m.rated_speed_rpm,
                                  m.breakdown_torque_ratio, m.locked_rotor_torque_ratio, 0, m.efficiency, m.power_factor,
                                  m.locked_rotor_current_ratio, m.rotor_inertia_kg_m2};
  bool with_ilr = true;
  try {
    machine::fit_induction_nameplate(fit);
    np["locked_rotor_current_ratio"] = m.locked_rotor_current_ratio;
  } catch (const std::exception&) {
    with_ilr = false;  // small motors: the circuit family cannot also match I_LR (docs/drives.md)
  }
  YAML::Node drive, starter, gear;
  drive["type"] = "induction";
  drive["start_s"] = ms.start_s;
  drive["nameplate"] = np;
  starter["type"] = "direct";
  drive["starter"] = starter;
  gear["ratio"] = c.ratio;
  gear["efficiency"] = c.gear_efficiency;
  std::fprintf(stderr, "augur size: 2/2 start-up of the chosen motor, direct-on-line -> %s/startup\n", out.c_str());
  const RunResult start = run_case(with_drive(sc, drive, gear), sc.path, out + "/startup", opt);
  if (start.status != kExitOk) return start.status;
  const double IN = m.rated_current_A;
  report.emplace_back("chosen", io::JsonValue::Object{{"power_kW", m.power_kW},
                                                      {"poles", m.poles},
                                                      {"frame", m.frame},
                                                      {"rated_speed_rpm", m.rated_speed_rpm},
                                                      {"rated_torque_Nm", m.rated_torque_Nm()},
                                                      {"rated_current_A", IN},
                                                      {"catalogue_line", m.line},
                                                      {"gear_ratio", c.ratio},
                                                      {"gear_efficiency", c.gear_efficiency},
                                                      {"screw_speed_at_rated_rpm", c.screw_speed_rpm},
                                                      {"run_load_factor", c.run_load_factor},
                                                      {"start_torque_over_breakaway", c.start_torque_ratio},
                                                      {"breakdown_torque_over_peak", c.breakdown_torque_ratio},
                                                      {"verdict", c.verdict}});
  report.emplace_back("startup", io::JsonValue::Object{{"starter", "direct-on-line"},
                                                       {"time_to_95pct_speed_s", start.transient.time_to_95pct_speed_s},
                                                       {"peak_current_A", start.transient.peak_current_A},
                                                       {"peak_current_over_rated", start.transient.peak_current_A / IN},
                                                       {"peak_motor_torque_Nm", start.transient.peak_motor_torque_Nm},
                                                       {"peak_shaft_torque_Nm", start.transient.peak_shaft_torque_Nm},
                                                       {"breakaway_torque_Nm", start.transient.breakaway_torque_Nm},
                                                       {"screw_speed_rpm", start.transient.reference_speed_rpm},
                                                       {"locked_rotor_current_fitted", with_ilr}});
  io::write_json(fs::path(out) / "size.json", report);
  std::snprintf(buf, sizeof buf,
                "## Chosen drive\n\n%.4g kW %d-pole IEC motor (frame %s, %.4g rpm, %.4g N m, %.4g A at %.0f V), "
                "helical gearbox i = %.4g (efficiency %.3g): screw at %.4g rpm.\n\n"
                "| check | value | limit |\n|---|---|---|\n| SF x mean torque / rated (through the gearbox) | %.3g | <= 1 |\n"
                "| min(locked-rotor, pull-up) torque / breakaway | %.3g | >= %.3g |\n| breakdown torque / peak | %.3g | >= %.3g |\n\n"
                "## Start-up, direct-on-line (`startup/`)\n\ntime to 95 %% speed %.4g s, current peak %.4g A (%.3g x rated), "
                "peak motor torque %.4g N m, peak shaft torque %.4g N m.\n\n",
                m.power_kW, m.poles, m.frame.c_str(), m.rated_speed_rpm, m.rated_torque_Nm(), IN, m.voltage_V, c.ratio,
                c.gear_efficiency, c.screw_speed_rpm, c.run_load_factor, c.start_torque_ratio, rules.start_margin,
                c.breakdown_torque_ratio, rules.breakdown_margin, start.transient.time_to_95pct_speed_s,
                start.transient.peak_current_A, start.transient.peak_current_A / IN, start.transient.peak_motor_torque_Nm,
                start.transient.peak_shaft_torque_Nm);
  md += buf;
  if (c.run_load_factor < 0.1) {
    std::snprintf(buf, sizeof buf,
                  "Note: the smallest catalogue motor is %.0fx the running need (SF x mean torque); a smaller gear motor "
                  "would do (add it to the catalogue).\n\n", 1 / c.run_load_factor);
    md += buf;
    std::fputs(buf, stdout);
  }
  if (!with_ilr) md += "The circuit fitted to this nameplate leaves out the locked-rotor current ratio (small motors: docs/drives.md); the current peak is the circuit's.\n\n";
  md += "## Motors considered\n\n| kW | poles | ratio | verdict |\n|---|---|---|---|\n";
  for (const SizeCandidate& k : choice.considered) {
    std::snprintf(buf, sizeof buf, "| %.4g | %d | %.4g | %s |\n", k.motor->power_kW, k.motor->poles, k.ratio, k.verdict.c_str());
    md += buf;
  }
  io::write_file_atomic(fs::path(out) / "size.md", md);
  std::printf("chosen: %.4g kW %d-pole (frame %s, %.4g rpm, %.4g A), gearbox i = %.4g (eta %.3g), screw %.4g rpm\n"
              "  %s\n  start-up DOL: time to 95 %% speed %.4g s, current peak %.4g A (%.3g x rated)\n"
              "  report: %s/size.json, %s/size.md\n",
              m.power_kW, m.poles, m.frame.c_str(), m.rated_speed_rpm, IN, c.ratio, c.gear_efficiency, c.screw_speed_rpm,
              c.verdict.c_str(), start.transient.time_to_95pct_speed_s, start.transient.peak_current_A,
              start.transient.peak_current_A / IN, out.c_str(), out.c_str());
  return kExitOk;
}

}  // namespace augur::app
