// The coupling overhead: a scenario with a machine section run twice,
// shortened, in the same invocation: once with its Bullet drive train coupled
// to the shaft wall, once with the same wall prescribed (motion: rotate at the
// drive's speed, machine section removed).  Both turn at full speed from t = 0
// (the drive's start time and ramp are set to 0), with output as configured
// but snapshots only at the first and the last step; the inlets' mass rates
// may be scaled (feed_factor) so that a short run holds a representative load.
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

Variants make_variants(const std::string& path, double end_s, double feed_factor) {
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
  for (YAML::Node in : doc["inlets"])
    if (in["mass_rate_kg_s"]) in["mass_rate_kg_s"] = in["mass_rate_kg_s"].as<double>() * feed_factor;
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
  doc.remove("estimates");  // the hand estimates need the machine's screw
  v.prescribed = YAML::Dump(doc);
  return v;
}

// one run: its times (set-up, fills and output included) and what it did
struct RunTimes {
  double wall_s = 1e300, cpu_s = 1e300;
  std::int64_t steps = 0, particles = 0, list_builds = 0;
};

RunTimes time_run(const std::string& text, const std::string& path, const std::string& dir) {
  const app::Scenario sc = app::parse_scenario(text, path);
  app::RunOptions opt;
  opt.out_dir = dir;
  opt.threads = 1;
  opt.progress = false;
  opt.checkpoint_interval_s = 0;
  opt.overwrite = true;  // the bench's scratch folder, one run after another
  const double c0 = cpu_seconds();
  const auto t0 = Clock::now();
  const app::Result res = app::run_cli(sc, opt);
  RunTimes r;
  r.wall_s = seconds_since(t0);
  r.cpu_s = cpu_seconds() - c0;
  const int rc = res.exit_code();
  if (rc != 0) throw std::runtime_error("the run of " + path + " failed (exit " + std::to_string(rc) + ")");
  r.steps = res.summary.step;
  r.particles = res.summary.particles;
  r.list_builds = res.summary.neighbour_list_builds;
  return r;
}

void keep_fastest(RunTimes& best, const RunTimes& r) {
  const RunTimes b = best;
  best = r;
  best.wall_s = std::min(b.wall_s, r.wall_s);
  best.cpu_s = std::min(b.cpu_s, r.cpu_s);
}

}  // namespace

int coupling_overhead(const std::string& path, double end_s, double feed_factor, int repeat,
                      const std::function<void(const std::string&)>& out) {
  Variants v;
  try {
    v = make_variants(path, end_s, feed_factor);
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
  RunTimes coupled, prescribed;
  const int rounds = std::max(2, repeat);
  try {
    // alternate the two, so both see the same machine; the fastest of each counts
    for (int rep = 0; rep < rounds; ++rep) {
      keep_fastest(prescribed, time_run(v.prescribed, path, dir.file("prescribed")));
      keep_fastest(coupled, time_run(v.coupled, path, dir.file("coupled")));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "augur bench screw: coupling runs: %s\n", e.what());
    return 1;
  }
  const std::string load1 = load_average();
  auto row = [&](const char* name, const RunTimes& r) {
    return std::string("| ") + name + " | " + fmt("%.3f", r.wall_s) + " | " + fmt("%.3f", r.cpu_s) + " | " +
           std::to_string(r.steps) + " | " + std::to_string(r.particles) + " | " + std::to_string(r.list_builds) + " |\n";
  };
  out("\n### coupling overhead: " + path + ", " + fmt("%.3g", end_s) + " s simulated, inlets at " + fmt("%.3g", feed_factor) + " x their mass rate, wall '" + v.wall + "' at " +
      fmt("%.4g", v.rpm) + " rpm from t = 0\n\nfastest of " + std::to_string(rounds) +
      " alternating rounds, 1 thread; load average before: " + load0 + ", after: " + load1 + "\n" + machine_line() + "\n\n" +
      "| shaft | run time (s) | CPU time (s) | steps | particles at the end | list builds |\n|---|---:|---:|---:|---:|---:|\n" +
      row("prescribed (motion: rotate)", prescribed) + row("coupled (Bullet drive train)", coupled) +
      "| overhead | " + fmt("%+.1f %%", 100 * (coupled.wall_s - prescribed.wall_s) / prescribed.wall_s) + " | " +
      fmt("%+.1f %%", 100 * (coupled.cpu_s - prescribed.cpu_s) / prescribed.cpu_s) + " | | | |\n");
  return 0;
}

}  // namespace augur::bench
