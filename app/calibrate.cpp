#include "app/calibrate.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "app/args.hpp"
#include "app/case.hpp"
#include "app/checkpoint.hpp"  // scenario_fingerprint
#include "app/lab.hpp"
#include "app/runner.hpp"
#include "app/signals.hpp"
#include "app/strict_yaml.hpp"
#include "io/run_output.hpp"

namespace augur::app {

namespace fs = std::filesystem;
using io::JsonValue;

namespace {

const char* kCalibrateHelp = R"(usage: augur calibrate TARGETS.yaml [--out DIR] [--threads N] [--quiet]

Fits a DEM material to lab targets by running the lab tests (augur lab) with changed parameters
until every target is met, and writes the calibrated values.  TARGETS.yaml:

  augur_calibrate: 1
  name: perlite                       # the output folder's default name: runs/calibrate/<name>
  seeds: 1                            # seeds per lab run (default 1)
  max_runs: 15                        # lab runs in all (default 15)
  set: [contact.rolling=edem_standard]   # applied to every test's scenario (each must have the key)
  targets:                            # in the order they are fitted
    - test: repose                    # bulk_density, repose or shear
      scenario: repose.yaml           # relative to this file's folder
      value: 35.5                     # deg for repose, kg/m^3 for bulk density, 1 for shear
      tolerance: 1.0                  # default: 2 % of value (bulk density), 1 deg, 0.02
      adjust: {key: interactions.default.friction, min: 0.1, max: 0.9}
    - test: shear
      reading: peak                   # or at_displacement (lab.shear.at_displacement_m)
      adjust: {key: "interactions.pairs[perlite,steel].friction", min: 0.1, max: 1.2}
      ...                             # (quote a key with brackets inside {...})

Each adjusted parameter is applied to every test whose scenario has its key.  A target is met
when its last run, at the current values of every parameter its scenario has, is within its
tolerance.  The next run is always of the first target not met, in the file's order (put first
the target whose parameter moves the others' figures): a stale target (met, but at other values)
is run again as it is, an unmet one moves its own parameter by a secant step (the bulk
density's first step is proportional to the particle density; others start with a quarter of
the range, the figure assumed to rise with the parameter).  A target whose range cannot reach
it is reported with the nearest value found.

Writes DIR/calibration.csv (every run), DIR/calibration.json (the result), DIR/calibrated.yaml
(the values found, as key paths), DIR/calibrated/<scenario>.yaml (each test's scenario with
them) and DIR/run_<k>_<test>/ (the lab folders).  Run again, it reuses the finished runs of
DIR/calibration.csv (an interrupted calibration resumes).  Exit 0 when every target is met, 1
when a target is out of reach or the run budget is spent, 2 on bad input, 130 interrupted.
)";

struct Target {
  LabTest test;
  std::string test_name, scenario;  // the scenario as resolved (relative to the targets file)
  double value = 0, tolerance = 0;
  bool at_displacement = false;     // shear: the reading at at_displacement_m, not the peak
  std::string key;                  // the adjusted parameter (numbered key path in its scenario)
  double lo = 0, hi = 0;
  Case base;                        // the scenario with the file's `set:`
  std::vector<std::string> keys;    // every adjusted key this scenario has
};

struct Plan {
  std::string path, name;
  int seeds = 1, max_runs = 15;
  std::vector<std::string> sets;
  std::vector<Target> targets;
};

[[noreturn]] void fail(const std::string& file, const YAML::Node& at, const std::string& key, const std::string& what) {
  throw ScenarioError(file + ":" + std::to_string(at.Mark().line + 1) + ": " + key + ": " + what);
}

std::string scalar(const std::string& file, const YAML::Node& map, const std::string& key, const std::string& where,
                   const std::string& expected, bool required = true) {
  const YAML::Node n = map[key];
  if (!n.IsDefined() || n.IsNull()) {
    if (required) fail(file, map, where + key, "missing; expected " + expected);
    return "";
  }
  if (!n.IsScalar()) fail(file, n, where + key, "expected " + expected);
  return n.Scalar();
}

double number(const std::string& file, const YAML::Node& map, const std::string& key, const std::string& where,
              const std::string& expected, std::optional<double> dflt = std::nullopt) {
  const std::string s = scalar(file, map, key, where, expected, !dflt);
  if (s.empty()) return *dflt;
  try {
    std::size_t used = 0;
    const double x = std::stod(s, &used);
    if (used == s.size() && std::isfinite(x)) return x;
  } catch (const std::exception&) {
  }
  fail(file, map[key], where + key, s + "; expected " + expected);
}

void only_keys(const std::string& file, const YAML::Node& map, const std::string& where, const std::set<std::string>& known) {
  for (const auto& kv : map)
    if (!known.count(kv.first.Scalar())) {
      std::string list;
      for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
      fail(file, kv.first, where + kv.first.Scalar(), "unknown key; expected one of " + list);
    }
}

std::string num17(double x) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}

// a scalar parameter's value; a parameter that is not a number (a choice, a file) is refused
double value_of(const Case& c, const std::string& key) {
  const std::string v = c.param(key).value;
  try {
    std::size_t used = 0;
    const double x = std::stod(v, &used);
    if (used == v.size() && std::isfinite(x)) return x;
  } catch (const std::exception&) {
  }
  throw ScenarioError(key + " is '" + v + "': not a number, it cannot be adjusted");
}

Plan read_plan(const std::string& path) {
  if (auto why = scenario_file_error(path)) throw ScenarioError(*why);
  std::ifstream in(path);
  if (!in) throw ScenarioError(path + ": cannot read the targets file");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  if (auto why = strict_yaml_error(text, path)) throw ScenarioError(*why);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (!root.IsMap()) throw ScenarioError(path + ": expected a mapping with augur_calibrate: 1 and targets:");
  only_keys(path, root, "", {"augur_calibrate", "name", "seeds", "max_runs", "set", "targets"});
  if (scalar(path, root, "augur_calibrate", "", "1 (the format version)") != "1")
    fail(path, root["augur_calibrate"], "augur_calibrate", "expected 1 (the format version)");
  Plan p;
  p.path = path;
  p.name = scalar(path, root, "name", "", "a name", false);
  if (p.name.empty()) p.name = fs::path(path).stem().string();
  const double seeds = number(path, root, "seeds", "", "seeds per lab run, an integer in [1, 100]", 1.0);
  if (seeds != std::floor(seeds) || seeds < 1 || seeds > 100) fail(path, root["seeds"], "seeds", "expected an integer in [1, 100]");
  p.seeds = static_cast<int>(seeds);
  const double runs = number(path, root, "max_runs", "", "lab runs in all, an integer in [1, 1000]", 15.0);
  if (runs != std::floor(runs) || runs < 1 || runs > 1000) fail(path, root["max_runs"], "max_runs", "expected an integer in [1, 1000]");
  p.max_runs = static_cast<int>(runs);
  if (const YAML::Node s = root["set"]; s.IsDefined() && !s.IsNull()) {
    if (!s.IsSequence()) fail(path, s, "set", "expected a list of key.path=value");
    for (const auto& x : s) p.sets.push_back(x.Scalar());
  }
  const YAML::Node ts = root["targets"];
  if (!ts.IsDefined() || !ts.IsSequence() || ts.size() == 0) fail(path, root, "targets", "expected a list of targets");
  const fs::path dir = fs::path(path).parent_path();
  std::set<std::string> adjusted;
  for (std::size_t k = 0; k < ts.size(); ++k) {
    const YAML::Node t = ts[k];
    const std::string at = "targets[" + std::to_string(k) + "].";
    if (!t.IsMap()) fail(path, t, at, "expected a mapping: test, scenario, value, tolerance, adjust");
    only_keys(path, t, at, {"test", "scenario", "value", "tolerance", "reading", "adjust"});
    Target g;
    g.test_name = scalar(path, t, "test", at, "bulk_density, repose or shear");
    const std::optional<LabTest> test = lab_test_named(g.test_name);
    if (!test) fail(path, t["test"], at + "test", g.test_name + "; expected bulk_density, repose or shear");
    g.test = *test;
    const std::string sc = scalar(path, t, "scenario", at, "a lab scenario file");
    g.scenario = (fs::path(sc).is_absolute() ? fs::path(sc) : dir / sc).lexically_normal().string();
    g.value = number(path, t, "value", at, "the target value");
    const double dflt = g.test == LabTest::bulk_density ? 0.02 * std::fabs(g.value) : g.test == LabTest::repose ? 1.0 : 0.02;
    g.tolerance = number(path, t, "tolerance", at, "a tolerance > 0 in the value's unit", dflt);
    if (!(g.tolerance > 0)) fail(path, t["tolerance"], at + "tolerance", "expected a tolerance > 0 in the value's unit");
    const std::string reading = scalar(path, t, "reading", at, "peak or at_displacement", false);
    if (!reading.empty() && (g.test != LabTest::shear || (reading != "peak" && reading != "at_displacement")))
      fail(path, t["reading"], at + "reading", reading + "; expected peak or at_displacement (shear only)");
    g.at_displacement = reading == "at_displacement";
    const YAML::Node a = t["adjust"];
    if (!a.IsDefined() || !a.IsMap()) fail(path, t, at + "adjust", "expected {key: PATH, min: A, max: B}");
    only_keys(path, a, at + "adjust.", {"key", "min", "max"});
    g.key = scalar(path, a, "key", at + "adjust.", "a key path of the scenario (augur params lists them)");
    g.lo = number(path, a, "min", at + "adjust.", "the range's lower end");
    g.hi = number(path, a, "max", at + "adjust.", "the range's upper end");
    if (!(g.hi > g.lo)) fail(path, a["max"], at + "adjust.max", "expected max > min (an empty range)");
    try {
      g.base = Case::load(g.scenario, p.sets);
      need_lab_section(g.test, g.base.scenario(), g.scenario);
      // the key as written: each scenario resolves its names itself (materials[perlite] may be
      // element 0 in one scenario and element 1 in another)
      const double now = value_of(g.base, g.key);
      if (now < g.lo || now > g.hi)
        fail(path, a, at + "adjust", g.key + " is " + g.base.param(g.key).value + " in " + sc + ", outside [min, max]");
      // the physical bounds: the loader's own check of every value in the range
      Case probe = g.base;
      probe.set(g.key, num17(g.lo));
      probe.set(g.key, num17(g.hi));
    } catch (const ScenarioError& e) {
      fail(path, t, at.substr(0, at.size() - 1), e.what());
    }
    if (!adjusted.insert(g.key).second) fail(path, a["key"], at + "adjust.key", g.key + " is adjusted by an earlier target");
    p.targets.push_back(std::move(g));
  }
  // every adjusted key in every scenario that has it
  for (Target& g : p.targets)
    for (const Target& o : p.targets) try {
        g.base.param(o.key);
        g.keys.push_back(o.key);
      } catch (const ScenarioError&) {
      }
  return p;
}


struct RunRecord {
  std::size_t target = 0;
  std::map<std::string, double> params;  // the target's keys at the run
  double value = NAN;
};

// the target's keys at the current values (what makes two runs the same run)
std::map<std::string, double> params_of(const Target& g, const std::map<std::string, double>& now) {
  std::map<std::string, double> m;
  for (const std::string& k : g.keys) m[k] = now.at(k);
  return m;
}

std::string params_text(const std::map<std::string, double>& m) {
  std::string s;
  for (const auto& [k, v] : m) s += (s.empty() ? "" : ";") + k + "=" + num17(v);
  return s;
}

}  // namespace

int calibrate_command(const std::vector<std::string>& args) {
  Args a(args, "augur calibrate");
  if (a.help()) {
    std::fputs(kCalibrateHelp, stdout);
    return kExitOk;
  }
  const std::optional<std::string> out_arg = a.value("--out");
  RunOptions opt;
  opt.threads = a.integer("--threads", 1, 1, 1024);
  opt.progress = !a.flag("--quiet");
  opt.overwrite = true;  // a run folder of an unfinished run is redone
  const std::vector<std::string> pos = a.positional(1);
  if (pos.empty()) throw ArgsError("give a targets file: augur calibrate TARGETS.yaml (see augur calibrate --help)");
  const Plan plan = read_plan(pos[0]);
  const fs::path out = out_arg.value_or("runs/calibrate/" + plan.name);
  fs::create_directories(out);

  // finished runs of an earlier invocation: reused when the same run comes up again, if its
  // scenario (its text after the file's set:, its test and the seeds) is as it was
  std::vector<std::string> fingerprint;
  for (const Target& g : plan.targets) {
    char b[32];
    const std::string what = g.test_name + (g.at_displacement ? " at_displacement" : " peak") + "\n" + std::to_string(plan.seeds) +
                             "\n" + g.scenario + "\n" + g.base.scenario().text;
    std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(scenario_fingerprint(what)));
    fingerprint.emplace_back(b);
  }
  std::vector<RunRecord> done;
  int foreign = 0;
  if (std::ifstream old(out / "calibration.csv"); old) {
    std::string line;
    std::getline(old, line);
    while (std::getline(old, line)) {
      std::stringstream ls(line);
      std::string run, target, test, params, value, skip, fp;
      std::getline(ls, run, ',');
      std::getline(ls, target, ',');
      std::getline(ls, test, ',');
      std::getline(ls, params, ',');
      std::getline(ls, value, ',');
      for (int k = 0; k < 3; ++k) std::getline(ls, skip, ',');
      std::getline(ls, fp, ',');
      RunRecord r;
      try {
        r.target = std::stoul(target);
        r.value = std::stod(value);
      } catch (const std::exception&) {
        continue;
      }
      if (r.target >= fingerprint.size() || fp != fingerprint[r.target]) {
        ++foreign;
        continue;
      }
      std::stringstream ps(params);
      for (std::string kv; std::getline(ps, kv, ';');)
        if (const auto eq = kv.find('='); eq != std::string::npos) r.params[kv.substr(0, eq)] = std::stod(kv.substr(eq + 1));
      done.push_back(std::move(r));
    }
  }
  if (foreign > 0)
    std::fprintf(stderr, "augur calibrate: %d earlier runs in %s/calibration.csv are of other scenarios or settings: they are not reused\n",
                 foreign, out.c_str());

  std::map<std::string, double> now;  // the current value of every adjusted key
  for (const Target& g : plan.targets) now[g.key] = value_of(g.base, g.key);
  std::vector<std::vector<std::pair<double, double>>> tried(plan.targets.size());  // per target: (x, y)
  std::vector<std::optional<RunRecord>> last(plan.targets.size());
  std::vector<RunRecord> runs;
  // appended to: the rows of earlier invocations stay (a second one interrupted early loses none)
  const bool fresh = !fs::exists(out / "calibration.csv");
  std::ofstream csv(out / "calibration.csv", std::ios::app);
  if (fresh) csv << "run,target,test,params,value,target_value,error,met,scenario_fingerprint\n";
  int exit = kExitOk;
  std::string reach;  // a target out of reach of its range
  auto met = [&](std::size_t t) {
    const Target& g = plan.targets[t];
    return last[t] && last[t]->params == params_of(g, now) && std::fabs(last[t]->value - g.value) <= g.tolerance;
  };
  auto all_met = [&] {
    for (std::size_t t = 0; t < plan.targets.size(); ++t)
      if (!met(t)) return false;
    return true;
  };
  // the next value of target t's parameter
  auto propose = [&](std::size_t t) {
    const Target& g = plan.targets[t];
    const auto& h = tried[t];
    const double x0 = now.at(g.key);
    double x;
    if (h.empty()) return x0;
    if (h.size() == 1) {
      const double y = h[0].second;
      if (g.test == LabTest::bulk_density && g.key.find("density_kg_m3") != std::string::npos && y > 0)
        x = h[0].first * g.value / y;  // rho_b = phi rho_p
      else
        x = h[0].first + (g.value > y ? 0.25 : -0.25) * (g.hi - g.lo);
    } else {
      // the two points nearest the target value (a bracket when there is one), a secant between them
      auto best = h;
      std::sort(best.begin(), best.end(), [&](const auto& p, const auto& q) {
        return std::fabs(p.second - g.value) < std::fabs(q.second - g.value);
      });
      std::pair<double, double> p = best[0], q = best[1];
      for (std::size_t k = 1; k < best.size(); ++k)
        if ((best[k].second - g.value) * (p.second - g.value) < 0) {
          q = best[k];
          break;
        }
      x = q.second != p.second && q.first != p.first
              ? p.first + (g.value - p.second) * (q.first - p.first) / (q.second - p.second)
              : p.first + (g.value > p.second ? 0.25 : -0.25) * (g.hi - g.lo);
    }
    return std::clamp(x, g.lo, g.hi);
  };

  StopSignalScope signals;
  int count = 0;
  // one run at a time, of the first target not met: the targets in order, each met before the next
  // is moved (an earlier one's parameter moves the later ones' figures), then any made stale again
  while (!all_met() && count < plan.max_runs && reach.empty()) {
    std::size_t t = 0;
    while (met(t)) ++t;
    const Target& g = plan.targets[t];
    const bool stale = last[t] && last[t]->params != params_of(g, now) && std::fabs(last[t]->value - g.value) <= g.tolerance;
    if (!stale) {  // off target: move its own parameter (a stale met target is only run again)
      const double x = propose(t);
      if (!tried[t].empty() && x == now.at(g.key) && (x == g.lo || x == g.hi)) {
        const auto nearest = *std::min_element(tried[t].begin(), tried[t].end(), [&](const auto& p, const auto& q) {
          return std::fabs(p.second - g.value) < std::fabs(q.second - g.value);
        });
        char b[512];
        std::snprintf(b, sizeof b,
                      "target %zu (%s %.6g +- %.3g) is out of reach of %s in [%.6g, %.6g]: the nearest value found is %.6g at %s = "
                      "%.6g; widen the range or adjust another parameter",
                      t, g.test_name.c_str(), g.value, g.tolerance, g.key.c_str(), g.lo, g.hi, nearest.second, g.key.c_str(),
                      nearest.first);
        reach = b;
        continue;
      }
      now[g.key] = x;
    }
    RunRecord r;
    r.target = t;
    r.params = params_of(g, now);
    if (!stale && std::any_of(runs.begin(), runs.end(), [&](const RunRecord& d) { return d.target == t && d.params == r.params; })) {
      reach = "target " + std::to_string(t) + " (" + g.test_name + "): the next step repeats a run (" + params_text(r.params) +
              "): the figure does not move with " + g.key + " there; widen the tolerance, use more seeds or another parameter";
      continue;
    }
    const auto reuse = std::find_if(done.begin(), done.end(), [&](const RunRecord& d) { return d.target == t && d.params == r.params; });
    ++count;
    if (reuse != done.end()) {
      r.value = reuse->value;
      std::printf("run %d (reused): %s with %s: %.6g\n", count, g.test_name.c_str(), params_text(r.params).c_str(), r.value);
    } else {
      Case c = g.base;
      for (const auto& [k, v] : r.params) c.set(k, num17(v));
      std::fprintf(stderr, "augur calibrate: run %d: %s with %s\n", count, g.test_name.c_str(), params_text(r.params).c_str());
      const LabOutcome o =
          run_lab(g.test, c, plan.seeds, opt, (out / ("run_" + std::to_string(count) + "_" + g.test_name)).string());
      if (o.exit != kExitOk) {
        exit = o.exit;
        std::fprintf(stderr, "augur calibrate: run %d did not complete; the finished runs are in %s/calibration.csv\n", count,
                     out.c_str());
        break;
      }
      r.value = g.at_displacement ? o.value_at : o.value;
      if (!std::isfinite(r.value)) {
        exit = kExitFailed;
        std::fprintf(stderr, "augur calibrate: run %d measured no value (%s: the reading lies beyond the run?); stopped\n", count,
                     g.test_name.c_str());
        break;
      }
    }
    if (stale) tried[t].clear();  // the others' parameters moved: its earlier points are of another curve
    tried[t].emplace_back(now.at(g.key), r.value);
    last[t] = r;
    const bool ok = std::fabs(r.value - g.value) <= g.tolerance;
    std::printf("run %d: %s %.6g (target %.6g +- %.3g) %s; %s = %.6g\n", count, g.test_name.c_str(), r.value, g.value,
                g.tolerance, ok ? "met" : "off", g.key.c_str(), now.at(g.key));
    std::fflush(stdout);
    if (reuse == done.end()) {
      csv << count << "," << t << "," << g.test_name << "," << params_text(r.params) << "," << num17(r.value) << ","
          << num17(g.value) << "," << num17(r.value - g.value) << "," << (ok ? 1 : 0) << "," << fingerprint[t] << "\n";
      csv.flush();
    }
    runs.push_back(r);
  }

  // the result: calibrated values, each target's last figure, the scenarios with the values
  const bool success = exit == kExitOk && all_met();
  JsonValue::Array targets;
  for (std::size_t t = 0; t < plan.targets.size(); ++t) {
    const Target& g = plan.targets[t];
    targets.push_back(JsonValue::Object{{"test", g.test_name},
                                        {"scenario", g.scenario},
                                        {"key", g.key},
                                        {"value", g.value},
                                        {"tolerance", g.tolerance},
                                        {"measured", last[t] ? JsonValue(last[t]->value) : JsonValue(nullptr)},
                                        {"met", met(t)},
                                        {"runs", static_cast<std::int64_t>(tried[t].size())}});
  }
  JsonValue::Object values;
  std::ofstream cal(out / "calibrated.yaml");
  cal << "# augur calibrate " << plan.path << ": " << (success ? "every target met" : "NOT every target met") << " in "
      << count << " lab runs\n# use: augur run SCENARIO --set KEY=VALUE for each line, or DIR/calibrated/<scenario>.yaml\n";
  for (const auto& [k, v] : now) {
    values.emplace_back(k, v);
    cal << k << ": " << num17(v) << "\n";
  }
  fs::create_directories(out / "calibrated");
  for (const Target& g : plan.targets) {
    Case c = g.base;
    for (const std::string& k : g.keys) c.set(k, num17(now.at(k)));
    std::ofstream(out / "calibrated" / fs::path(g.scenario).filename()) << c.scenario().text;
  }
  io::write_json(out / "calibration.json",
                 JsonValue::Object{{"targets_file", plan.path},
                                   {"status", std::string(success ? "met" : exit == kExitInterrupted ? "interrupted" : "not met")},
                                   {"lab_runs", static_cast<std::int64_t>(count)},
                                   {"max_runs", static_cast<std::int64_t>(plan.max_runs)},
                                   {"seeds_per_run", static_cast<std::int64_t>(plan.seeds)},
                                   {"out_of_reach", reach.empty() ? JsonValue(nullptr) : JsonValue(reach)},
                                   {"values", values},
                                   {"targets", targets}});
  if (!reach.empty()) std::fprintf(stderr, "augur calibrate: %s\n", reach.c_str());
  std::printf("%s in %d lab runs (%d seed(s) each; the paper's angle of repose alone took 27 simulations):\n",
              success ? "every target met" : "NOT every target met", count, plan.seeds);
  for (std::size_t t = 0; t < plan.targets.size(); ++t) {
    const Target& g = plan.targets[t];
    std::printf("  %-12s %.6g (target %.6g +- %.3g, error %+.3g) %s\n", g.test_name.c_str(), last[t] ? last[t]->value : NAN, g.value,
                g.tolerance, last[t] ? last[t]->value - g.value : NAN, met(t) ? "met" : "NOT met");
  }
  for (const auto& [k, v] : now) std::printf("  %s = %.6g\n", k.c_str(), v);
  std::printf("results: %s/calibration.json, calibration.csv, calibrated.yaml, calibrated/\n", out.c_str());
  if (exit != kExitOk) return exit;
  return success ? kExitOk : kExitFailed;
}

}  // namespace augur::app
