#include "app/sweep.hpp"

#include <signal.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <mutex>
#include <optional>
#include <thread>

#include "app/case.hpp"
#include "app/checkpoint.hpp"
#include "app/run_folder.hpp"
#include "app/runner.hpp"
#include "app/scenario.hpp"
#include "app/signals.hpp"
#include "io/run_output.hpp"

namespace augur::app {
namespace {

namespace fs = std::filesystem;

const char* kSweepHelp = R"(usage: augur sweep SCENARIO.yaml --vary KEY=a:b:step [--vary KEY2=v1,v2,...]
                   [--out DIR] [--jobs N] [--set key=value ...] [--reuse | --overwrite] [--no-plots]

Runs the cartesian product of the --vary values in this process, each case as
  augur run SCENARIO --set KEY=VALUE ... --threads 1 --quiet --out DIR/case_NNN
would (its messages in DIR/case_NNN/log.txt), N cases at a time (default: all cores),
then writes DIR/sweep.csv and DIR/sweep.json (the varied values and each case's figures: shaft speed, torque, powers, mass
flow, status) and DIR/mass_flow_vs_speed.png, DIR/power_vs_speed.png
(scripts/plot_sweep.py with /usr/bin/python3).

  KEY      any --set key (e.g. time.end_s, materials[0].density_kg_m3, materials[grains].density_kg_m3)
           or an alias:
           screw.rpm      the driven shaft's target speed (machine.drive.rpm of the ideal speed
                          source, machine.drive.starter.shaft_rpm of a VFD-fed induction motor)
           screw.pitch_m  the pitch of the driven screw wall (walls[k].params.pitch_m)
  a:b:step values a, a+step, ... up to b (a <= b, step > 0);  v1,v2,...  a list of numbers
  --out DIR   output folder (default runs/sweep_<scenario name>)
  --jobs N    cases run at once (default: the number of cores)
  --set k=v   an override for every case
  --reuse     keep the cases of DIR whose summary.json says completed with the same
              scenario file and overrides (DIR/case_NNN/sweep_case.txt) instead of running them again
  --overwrite run every case again in a DIR that holds an earlier sweep (without --reuse or
              --overwrite a DIR that is not empty is refused; one sweep at a time writes a DIR)
  --no-plots  skip the plotting script

Every case is validated before the first starts.  Ctrl-C or SIGTERM: the running cases stop
with their checkpoints (augur run --resume DIR/case_NNN continues one), the table is written
with the cases that finished, exit code 130.
)";

[[noreturn]] void bad(const std::string& arg, const std::string& what) { throw ScenarioError(arg + ": " + what); }

// A whole-string finite number, or nothing.
bool parse_number(const std::string& s, double& x) {
  if (s.empty() || std::isspace(static_cast<unsigned char>(s.front()))) return false;
  char* end = nullptr;
  errno = 0;
  x = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && errno == 0 && std::isfinite(x);
}

std::string format_number(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.12g", x);
  return buf;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

struct SweepCase {
  std::vector<std::string> values;  // one per axis
  fs::path dir;
  int exit_code = -1;               // -1: not run
  double wall_s = 0;
  std::optional<Summary> summary;   // of a case run in this invocation
};

// What a case runs: the scenario file (its name and a fingerprint of its text, so that an edited
// file is run again) and its overrides, one a line (DIR/case_NNN/sweep_case.txt).
std::string case_identity(const std::string& scenario, const std::string& file_text, const std::vector<std::string>& sets,
                          const std::vector<SweepAxis>& axes, const SweepCase& c) {
  char fp[40];
  std::snprintf(fp, sizeof fp, "%016llx", static_cast<unsigned long long>(scenario_fingerprint(file_text)));
  std::string id = scenario + "\nfile fingerprint " + fp + "\n";
  for (const std::string& s : sets) id += s + "\n";
  for (std::size_t a = 0; a < axes.size(); ++a) id += axes[a].resolved + "=" + c.values[a] + "\n";
  return id;
}

// --reuse: the case ran to the end before with the same overrides.
bool finished_before(const std::string& id, const SweepCase& c) {
  std::ifstream f(c.dir / "sweep_case.txt");
  std::stringstream old;
  old << f.rdbuf();
  if (!f || old.str() != id || !fs::exists(c.dir / "summary.json")) return false;
  try {
    const YAML::Node s = YAML::LoadFile((c.dir / "summary.json").string());
    return s["status"] && s["status"].Scalar() == "completed";
  } catch (const std::exception&) {
    return false;
  }
}

// The figures of one case (machine steady means, mass, status).
const std::vector<std::string> kFigures = {"shaft_speed_rpm",    "shaft_torque_Nm",    "shaft_torque_dem_Nm",
                                           "shaft_power_W",      "material_power_W",   "motor_torque_Nm",
                                           "motor_current_A",    "mechanical_power_W", "electrical_power_W",
                                           "mass_flow_kg_s",     "holdup_kg",          "particles",
                                           "lost_kg",            "wall_time_s"};

std::map<std::string, double> figures_of(const Summary& s) {
  std::map<std::string, double> f;
  if (const auto& m = s.machine) {
    f = {{"shaft_speed_rpm", m->shaft_speed_rpm},   {"shaft_torque_Nm", m->shaft_torque_Nm},
         {"shaft_torque_dem_Nm", m->shaft_torque_dem_Nm}, {"motor_torque_Nm", m->motor_torque_Nm},
         {"motor_current_A", m->motor_current_A},   {"mechanical_power_W", m->mechanical_power_W},
         {"electrical_power_W", m->electrical_power_W}, {"mass_flow_kg_s", m->mass_flow_kg_s},
         // power into the screw shaft (coupling torque) and into the material: mean torque x mean speed
         {"shaft_power_W", m->shaft_power_W()},     {"material_power_W", m->material_power_W()}};
    if (m->screw) f["holdup_kg"] = m->holdup_kg;
  }
  f["particles"] = static_cast<double>(s.particles);
  f["lost_kg"] = s.mass.lost_kg;
  f["wall_time_s"] = s.wall_time_s;
  return f;
}

// A case kept with --reuse ran in an earlier invocation: its figures are in its summary.json.
std::map<std::string, double> read_figures(const fs::path& summary, std::string& status, bool& tripped) {
  std::map<std::string, double> f;
  const YAML::Node s = YAML::LoadFile(summary.string());  // JSON is YAML
  status = s["status"] ? s["status"].as<std::string>() : "unknown";
  auto take = [&](const YAML::Node& n, const std::string& key, const std::string& name) {
    if (n && n[key] && n[key].IsScalar()) f[name] = n[key].as<double>();
  };
  const YAML::Node m = s["machine"];
  for (const char* k : {"shaft_speed_rpm", "shaft_torque_Nm", "shaft_torque_dem_Nm", "motor_torque_Nm", "motor_current_A",
                        "mechanical_power_W", "electrical_power_W", "mass_flow_kg_s", "holdup_kg"})
    take(m, k, k);
  const double w = f.count("shaft_speed_rpm") ? f["shaft_speed_rpm"] * 2 * std::numbers::pi / 60 : 0;
  if (f.count("shaft_torque_Nm")) f["shaft_power_W"] = f["shaft_torque_Nm"] * w;
  if (f.count("shaft_torque_dem_Nm")) f["material_power_W"] = -f["shaft_torque_dem_Nm"] * w;
  take(s, "particles", "particles");
  take(s["mass"], "lost_kg", "lost_kg");
  take(s, "wall_time_s", "wall_time_s");
  tripped = m && m["drive_tripped"] && m["drive_tripped"].as<bool>();
  return f;
}

// sweep.csv and sweep.json: one row per case that ran.
void write_table(const fs::path& out, const std::string& scenario, const std::vector<std::string>& sets,
                 const std::vector<SweepAxis>& axes, const std::vector<SweepCase>& cases) {
  std::ofstream csv(out / "sweep.csv");
  csv << "case";
  for (const SweepAxis& a : axes) csv << "," << a.key;
  csv << ",status,exit_code,drive_tripped";
  for (const std::string& k : kFigures) csv << "," << k;
  csv << "\n";
  io::JsonValue::Array rows;
  for (const SweepCase& c : cases) {
    if (c.exit_code < 0) continue;  // not run (interrupted sweep): an old summary there is not this case's
    std::string status = c.exit_code == 0 ? "completed" : "failed";
    bool tripped = false;
    std::map<std::string, double> f;
    if (c.summary) {
      status = name(c.summary->status);
      tripped = c.summary->machine && c.summary->machine->drive_tripped;
      f = figures_of(*c.summary);
    } else if (fs::exists(c.dir / "summary.json")) {
      try {
        f = read_figures(c.dir / "summary.json", status, tripped);
      } catch (const std::exception&) {
        status = "unreadable summary";
      }
    }
    if (c.exit_code != 0 && c.exit_code != kExitInterrupted) status = "failed";
    io::JsonValue::Object row{{"case", c.dir.filename().string()}};
    csv << c.dir.filename().string();
    for (std::size_t a = 0; a < axes.size(); ++a) {
      csv << "," << c.values[a];
      double x = 0;
      parse_number(c.values[a], x);
      row.emplace_back(axes[a].key, x);
    }
    csv << "," << status << "," << c.exit_code << "," << (tripped ? 1 : 0);
    row.emplace_back("status", status);
    row.emplace_back("exit_code", c.exit_code);
    row.emplace_back("drive_tripped", tripped);
    for (const std::string& k : kFigures) {
      const auto it = f.find(k);
      csv << ",";
      if (it != f.end()) {
        char buf[40];
        std::snprintf(buf, sizeof buf, "%.9g", it->second);
        csv << buf;
        row.emplace_back(k, it->second);
      } else {
        row.emplace_back(k, nullptr);
      }
    }
    csv << "\n";
    rows.emplace_back(std::move(row));
  }
  io::JsonValue::Array varied, set_list;
  for (const SweepAxis& a : axes) {
    io::JsonValue::Array vals;
    for (const std::string& v : a.values) {
      double x = 0;
      parse_number(v, x);
      vals.emplace_back(x);
    }
    varied.emplace_back(io::JsonValue::Object{{"key", a.key}, {"resolved", a.resolved}, {"values", vals}});
  }
  for (const std::string& s : sets) set_list.emplace_back(s);
  io::write_json(out / "sweep.json", io::JsonValue::Object{{"scenario", scenario},
                                                            {"varied", varied},
                                                            {"set", set_list},
                                                            {"cases", rows}});
}

}  // namespace

std::vector<std::string> parse_sweep_values(const std::string& spec, const std::string& arg) {
  std::vector<std::string> out;
  if (spec.find(':') != std::string::npos) {
    const std::vector<std::string> p = split(spec, ':');
    double a = 0, b = 0, step = 0;
    if (p.size() != 3) bad(arg, "expected a range a:b:step (e.g. 10:70:10) or a list v1,v2,...");
    if (!parse_number(p[0], a) || !parse_number(p[1], b) || !parse_number(p[2], step))
      bad(arg, "cannot parse '" + spec + "' as numbers a:b:step");
    if (!(step > 0)) bad(arg, "empty range: the step " + p[2] + " must be > 0");
    if (a > b) bad(arg, "empty range: the start " + p[0] + " is above the end " + p[1]);
    const double n = std::floor((b - a) / step * (1 + 1e-12) + 1e-9) + 1;
    if (n > 10000) bad(arg, "more than 10000 values; use a larger step");
    for (long i = 0; i < static_cast<long>(n); ++i) out.push_back(format_number(a + static_cast<double>(i) * step));
    return out;
  }
  for (const std::string& v : split(spec, ',')) {
    double x = 0;
    if (v.empty()) bad(arg, "an empty value in '" + spec + "'; expected v1,v2,... numbers");
    if (!parse_number(v, x)) bad(arg, "cannot parse '" + v + "' as a number");
    out.push_back(format_number(x));
  }
  if (out.empty()) bad(arg, "no values; expected a:b:step or v1,v2,...");
  return out;
}

std::string resolve_sweep_key(const std::string& scenario_text, const std::string& key, const std::string& arg) {
  if (key.rfind("screw.", 0) != 0) {
    try {
      return numbered_key_path(scenario_text, key);  // materials[steel] -> materials[1]
    } catch (const ScenarioError& e) {
      if (arg == key) throw;
      bad(arg, e.what());
    }
  }
  YAML::Node doc;
  try {
    doc = YAML::Load(scenario_text);
  } catch (const YAML::Exception& e) {
    bad(arg, std::string("the scenario is not YAML: ") + e.what());
  }
  const YAML::Node machine = doc.IsMap() ? doc["machine"] : YAML::Node();
  if (!machine || !machine.IsMap()) bad(arg, key + " needs a scenario with a machine: section (a driven shaft)");
  if (key == "screw.rpm") {
    const YAML::Node d = machine["drive"];
    const std::string type = d && d.IsMap() && d["type"] ? d["type"].Scalar() : "";
    if (type == "speed") return "machine.drive.rpm";
    const YAML::Node st = d && d.IsMap() ? d["starter"] : YAML::Node();
    if (type == "induction" && st && st.IsMap() && st["type"] && st["type"].Scalar() == "vfd")
      return "machine.drive.starter.shaft_rpm";
    bad(arg, "screw.rpm needs machine.drive.type: speed, or an induction drive with starter: {type: vfd} (the drive is '" +
                 type + "')");
  }
  if (key == "screw.pitch_m") {
    const YAML::Node sh = machine["shaft"];
    const std::string wall = sh && sh.IsMap() && sh["wall"] ? sh["wall"].Scalar() : "";
    const YAML::Node walls = doc["walls"];
    for (std::size_t k = 0; walls && walls.IsSequence() && k < walls.size(); ++k) {
      if (!walls[k].IsMap() || !walls[k]["name"] || walls[k]["name"].Scalar() != wall) continue;
      if (!walls[k]["type"] || walls[k]["type"].Scalar() != "screw")
        bad(arg, "screw.pitch_m needs the driven wall '" + wall + "' to be of type: screw");
      return "walls[" + std::to_string(k) + "].params.pitch_m";
    }
    bad(arg, "screw.pitch_m: the driven wall '" + wall + "' is not among the walls");
  }
  bad(arg, "unknown alias '" + key + "'; the aliases are screw.rpm and screw.pitch_m (or give a scenario key)");
}

int sweep_command(const std::vector<std::string>& a) {
  std::string scenario, out;
  std::vector<std::string> sets, vary;
  int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  bool plots = true, reuse = false, overwrite = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    auto value = [&]() -> std::string {
      if (i + 1 >= a.size()) bad(a[i], "needs a value (see augur sweep --help)");
      return a[++i];
    };
    if (a[i] == "--help" || a[i] == "-h") {
      std::fputs(kSweepHelp, stdout);
      return kExitOk;
    } else if (a[i] == "--vary") {
      vary.push_back(value());
    } else if (a[i] == "--set") {
      sets.push_back(value());
    } else if (a[i] == "--out") {
      out = value();
      if (out.empty()) bad("--out", "'' is not a folder (leave --out out for the default)");
    } else if (a[i] == "--jobs") {
      const std::string v = value();
      double x = 0;
      if (!parse_number(v, x) || x < 1 || x > 1024 || x != std::floor(x)) bad("--jobs " + v, "expected an integer in [1, 1024]");
      jobs = static_cast<int>(x);
    } else if (a[i] == "--reuse") {
      reuse = true;
    } else if (a[i] == "--overwrite") {
      overwrite = true;
    } else if (a[i] == "--no-plots") {
      plots = false;
    } else if (a[i].rfind("--", 0) == 0) {
      bad(a[i], "unknown option (see augur sweep --help)");
    } else if (scenario.empty()) {
      scenario = a[i];
    } else {
      bad(a[i], "one scenario file only (got " + scenario + " too)");
    }
  }
  if (scenario.empty()) bad("augur sweep", "give a scenario file: augur sweep SCENARIO.yaml --vary KEY=a:b:step");
  if (vary.empty()) bad("augur sweep", "give at least one --vary KEY=a:b:step or KEY=v1,v2,...");
  std::ifstream in(scenario);
  if (!in) bad(scenario, "cannot read the scenario file");
  std::stringstream text;
  text << in.rdbuf();

  // the axes and their values
  std::vector<SweepAxis> axes;
  for (const std::string& v : vary) {
    const std::string arg = "--vary " + v;
    const auto eq = v.find('=');
    if (eq == std::string::npos || eq == 0) bad(arg, "expected KEY=a:b:step or KEY=v1,v2,...");
    SweepAxis ax{v, v.substr(0, eq), "", parse_sweep_values(v.substr(eq + 1), arg)};
    ax.resolved = resolve_sweep_key(text.str(), ax.key, arg);
    for (const SweepAxis& o : axes)
      if (o.resolved == ax.resolved) bad(arg, "the key " + ax.resolved + " is varied twice");
    axes.push_back(std::move(ax));
  }

  // the cartesian product, first axis outermost; every case validated before any runs
  std::size_t total = 1;
  for (const SweepAxis& ax : axes) total *= ax.values.size();
  if (total > 100000) bad("--vary", std::to_string(total) + " cases; at most 100000");
  std::string name;
  std::vector<SweepCase> cases(total);
  for (std::size_t k = 0; k < total; ++k) {
    std::size_t rest = k;
    cases[k].values.resize(axes.size());
    for (std::size_t j = axes.size(); j-- > 0;) {
      cases[k].values[j] = axes[j].values[rest % axes[j].values.size()];
      rest /= axes[j].values.size();
    }
    std::vector<std::string> all = sets;
    for (std::size_t j = 0; j < axes.size(); ++j) all.push_back(axes[j].resolved + "=" + cases[k].values[j]);
    try {
      name = load_scenario(scenario, all).name;
    } catch (const ScenarioError& e) {
      std::string which;
      for (std::size_t j = 0; j < axes.size(); ++j) which += (j ? ", " : "") + axes[j].key + "=" + cases[k].values[j];
      // name the --vary argument whose key the message is about
      std::string arg = "sweep case " + which;
      for (const SweepAxis& ax : axes)
        if (std::string(e.what()).find(ax.resolved) != std::string::npos) arg = "--vary " + ax.arg + " (case " + which + ")";
      throw ScenarioError(arg + ": " + e.what());
    }
  }
  const fs::path dir = out.empty() ? fs::path("runs") / ("sweep_" + name) : fs::path(out);
  // one sweep at a time in a folder, and an earlier sweep there is kept (--reuse) or replaced (--overwrite), never mixed in
  std::error_code ec;
  if (!reuse && !overwrite && fs::exists(dir, ec))
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      const std::string n = e.path().filename().string();
      if (n == "sweep.csv" || n == "sweep.json" || n.rfind("case_", 0) == 0)
        throw ScenarioError(dir.string() + ": the folder holds an earlier sweep (" + n +
                            "); give --reuse to keep its finished cases, --overwrite to run every case again, or another --out");
    }
  const RunFolder folder_lock(dir, RunFolder::Use::resume);
  char buf[32];
  for (std::size_t k = 0; k < total; ++k) {
    std::snprintf(buf, sizeof buf, "case_%03zu", k);
    cases[k].dir = dir / buf;
  }
  std::fprintf(stderr, "augur sweep: %zu cases of %s, %d at a time -> %s\n", total, scenario.c_str(), jobs, dir.c_str());

  // the pool: `jobs` threads in this process, each running one case at a time with one thread
  StopSignalScope signals;
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  std::mutex mu;  // next, done, ran and the progress lines
  std::size_t next = 0, done = 0, ran = 0;  // ran: finished in this invocation (the ETA's rate)
  bool told = false;
  auto stopping = stop_requested;
  auto worker = [&] {
    for (;;) {
      SweepCase* c = nullptr;
      {
        std::lock_guard lock(mu);
        if (stopping() || next >= total) return;
        c = &cases[next++];
        if (reuse && finished_before(case_identity(scenario, text.str(), sets, axes, *c), *c)) {
          c->exit_code = kExitOk;
          ++done;
          std::fprintf(stderr, "augur sweep: %zu/%zu %s: kept (--reuse)\n", done, total, c->dir.filename().c_str());
          continue;
        }
      }
      fs::create_directories(c->dir);
      std::ofstream(c->dir / "sweep_case.txt") << case_identity(scenario, text.str(), sets, axes, *c);
      std::vector<std::string> all = sets;
      for (std::size_t j = 0; j < axes.size(); ++j) all.push_back(axes[j].resolved + "=" + c->values[j]);
      // the case's messages go to its log.txt
      std::FILE* log = std::fopen((c->dir / "log.txt").c_str(), "w");
      const auto started = clock::now();
      try {
        RunControl ctl;
        ctl.out_dir = c->dir.string();
        ctl.threads = 1;
        ctl.overwrite = true;  // the sweep's own folder: an earlier case there is this case's, rerun
        ctl.stop = stopping;
        ctl.log = log;
        Result r = run(Case::load(scenario, all), ctl);
        c->exit_code = r.exit_code();
        c->summary = std::move(r.summary);
      } catch (const ScenarioError& e) {
        if (log) std::fprintf(log, "augur: error: %s\n", e.what());
        c->exit_code = kExitBadInput;
      } catch (const std::exception& e) {
        if (log) std::fprintf(log, "augur: run failed: %s\n", e.what());
        c->exit_code = kExitFailed;
      }
      if (log) std::fclose(log);
      c->wall_s = std::chrono::duration<double>(clock::now() - started).count();
      std::lock_guard lock(mu);
      ++done;
      ++ran;
      const double el = std::chrono::duration<double>(clock::now() - t0).count();
      std::string which;
      for (std::size_t j = 0; j < axes.size(); ++j) which += (j ? " " : "") + axes[j].key + "=" + c->values[j];
      if (stopping() && !told) {
        told = true;
        std::fprintf(stderr, "augur sweep: interrupted; the running cases stop with their checkpoints\n");
      }
      std::fprintf(stderr, "augur sweep: %zu/%zu %s: %s (exit %d) in %s; elapsed %s, ETA %s\n", done, total,
                   c->dir.filename().c_str(), which.c_str(), c->exit_code, clock_text(c->wall_s).c_str(),
                   clock_text(el).c_str(),
                   stopping() ? "--:--" : clock_text(el * static_cast<double>(total - done) / static_cast<double>(ran)).c_str());
      if (c->exit_code != 0 && c->exit_code != kExitInterrupted)
        std::fprintf(stderr, "augur sweep: %s failed; see %s\n", c->dir.filename().c_str(), (c->dir / "log.txt").c_str());
    }
  };
  std::vector<std::thread> pool;
  for (int j = 0; j < std::min<int>(jobs, static_cast<int>(total)); ++j) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  write_table(dir, scenario, sets, axes, cases);
  std::fprintf(stderr, "augur sweep: wrote %s and %s\n", (dir / "sweep.csv").c_str(), (dir / "sweep.json").c_str());
  if (stop_requested()) return kExitInterrupted;
  if (plots) plot_folder("scripts/plot_sweep.py", dir.string(), "augur sweep");
  for (const SweepCase& c : cases)
    if (c.exit_code != 0) return kExitFailed;
  return kExitOk;
}

}  // namespace augur::app
