// The coupling overhead: a scenario with a machine section run twice,
// shortened, in the same invocation: once with its Bullet drive train coupled
// to the shaft wall, once with the same wall prescribed (motion: rotate at the
// drive's speed, machine section removed).  Both turn at full speed from t = 0
// (the drive's start time and ramp are set to 0), with output as configured
// but snapshots only at the first and the last step.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "app/runner.hpp"
#include "app/scenario.hpp"
#include "bench/bench.hpp"
#include "bench/common.hpp"

namespace augur::bench {

namespace {

// the scenario text of both variants
struct Variants {
  std::string coupled, prescribed;
  std::string wall;  // the shaft wall
  double rpm = 0;
};

Variants make_variants(const std::string& path, double end_s) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot read " + path);
  std::stringstream ss;
  ss << f.rdbuf();
  YAML::Node doc = YAML::Load(ss.str());
  YAML::Node m = doc["machine"];
  if (!m || !m["shaft"] || !m["shaft"]["wall"] || !m["drive"] || !m["drive"]["rpm"])
    throw std::runtime_error(path + ": the coupling benchmark needs a scenario with machine.shaft.wall and a drive with rpm");
  Variants v;
  v.wall = m["shaft"]["wall"].as<std::string>();
  v.rpm = m["drive"]["rpm"].as<double>();
  doc["time"]["end_s"] = end_s;
  doc["output"]["snapshot_interval_s"] = 0;
  m["drive"]["start_s"] = 0;
  m["drive"]["ramp_s"] = 0;
  v.coupled = YAML::Dump(doc);
  // prescribed: the shaft wall turns at the drive's speed about the shaft axis
  YAML::Node motion;
  motion["type"] = "rotate";
  motion["axis_point_m"] = m["shaft"]["axis_point_m"];
  motion["axis"] = m["shaft"]["axis"];
  motion["rpm"] = v.rpm;
  bool found = false;
  for (YAML::Node w : doc["walls"])
    if (w["name"] && w["name"].as<std::string>() == v.wall) {
      w["motion"] = motion;
      found = true;
    }
  if (!found) throw std::runtime_error(path + ": machine.shaft.wall '" + v.wall + "' is not among the walls");
  doc.remove("machine");
  v.prescribed = YAML::Dump(doc);
  return v;
}

// wall-clock seconds of one run (set-up, fills and output included)
double time_run(const std::string& text, const std::string& path, const std::string& dir) {
  const app::Scenario sc = app::parse_scenario(text, path);
  app::RunOptions opt;
  opt.out_dir = dir;
  opt.threads = 1;
  opt.progress = false;
  opt.checkpoint_interval_s = 0;
  const auto t0 = Clock::now();
  const int rc = app::run_scenario(sc, opt);
  const double s = seconds_since(t0);
  if (rc != 0) throw std::runtime_error("the run of " + path + " failed (exit " + std::to_string(rc) + ")");
  return s;
}

}  // namespace

int coupling_overhead(const std::string& path, double end_s, int repeat,
                      const std::function<void(const std::string&)>& out) {
  Variants v;
  try {
    v = make_variants(path, end_s);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "augur bench screw: %s\n", e.what());
    return 2;
  }
  WorkDir dir("", "coupling");
  if (!dir.ok()) {
    std::fprintf(stderr, "augur bench screw: cannot create a temporary folder\n");
    return 1;
  }
  const std::string load0 = load_average();
  double coupled = 1e300, prescribed = 1e300;
  try {
    // alternate the two, so both see the same machine; the fastest of each counts
    for (int rep = 0; rep < std::max(2, repeat); ++rep) {
      prescribed = std::min(prescribed, time_run(v.prescribed, path, dir.file("prescribed")));
      coupled = std::min(coupled, time_run(v.coupled, path, dir.file("coupled")));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "augur bench screw: coupling runs: %s\n", e.what());
    return 1;
  }
  const std::string load1 = load_average();
  out("\n### coupling overhead: " + path + ", " + fmt("%.3g", end_s) + " s simulated, wall '" + v.wall + "' at " +
      fmt("%.4g", v.rpm) + " rpm from t = 0\n\nfastest of " + std::to_string(std::max(2, repeat)) +
      " alternating rounds; load average before: " + load0 + ", after: " + load1 + "\n\n" +
      "| shaft | run time (s) |\n|---|---:|\n| prescribed (motion: rotate) | " + fmt("%.3f", prescribed) +
      " |\n| coupled (Bullet drive train) | " + fmt("%.3f", coupled) + " |\n| overhead | " +
      fmt("%+.1f %%", 100 * (coupled - prescribed) / prescribed) + " |\n");
  return 0;
}

}  // namespace augur::bench
