#include "app/lab.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <optional>

#include "app/args.hpp"
#include "app/case.hpp"
#include "app/runner.hpp"
#include "app/signals.hpp"
#include "dem/simulation.hpp"
#include "dem/team.hpp"
#include "io/run_output.hpp"
#include "lab/measure.hpp"

namespace augur::app {

namespace fs = std::filesystem;
using io::JsonValue;

namespace {

const char* kLabHelp = R"(usage: augur lab TEST SCENARIO.yaml [--set key=value ...] [--seeds N] [--out DIR]
                 [--threads N] [--overwrite] [--quiet]

The perlite paper's lab tests, run as scenarios (scenarios/lab/):
  bulk-density  the vessel of the scenario's lab.bulk_density is filled by the scenario's inlets or
                fills, the bed struck off level with the rim and weighed: rho_b = m / V
                (scenarios/lab/bulk_density.yaml: a 1 dm3 measuring cylinder)
  repose        a heap poured on the base of lab.repose: the angle of its surface, fitted by least
                squares in every azimuth sector (scenarios/lab/repose_heap.yaml)
  shear         the direct shear box of lab.shear: the sample pressed by the lid (a wall under a normal
                load) and sheared over the moving plate; the outer friction phi_z = F_S / F_N at the
                curve's peak and at lab.shear.at_displacement_m (scenarios/lab/shear_box.yaml)

Each seed is one run (seed, seed + 1, ... from the scenario's seed) in DIR/seed_<seed>/ (run.h5,
series.csv, summary.json); the measurement is taken on its last state.  The value printed is the
mean over the seeds with its standard error (the standard deviation over the seeds / sqrt(N));
with one seed no uncertainty is claimed.  A run ends at the scenario's time.end_s or, with
time.stop_at_rest, once the bed has come to rest.

Options:
  --set key=value  change a scenario value (as for augur run; materials[perlite].density_kg_m3=200)
  --seeds N        runs with seeds seed .. seed + N - 1 (default 3, as the paper's three measurements)
  --out DIR        output folder (default runs/lab/<scenario name>)
  --threads N      threads per run (default 1)
  --overwrite      replace an earlier lab run in DIR
  --quiet          no progress line

Writes DIR/lab.json (every figure), DIR/lab.csv (a row per seed), DIR/fill.csv (bulk density: the
last state's particles, struck off or not), DIR/profile.csv (repose: the surface points and the
fitted line of every sector and seed) or DIR/shear.csv (shear: the curve of every seed) and
DIR/lab.png (scripts/plot_lab.py, /usr/bin/python3).
Exit 0 when every run completed, 1 if one failed (the message says which), 2 on bad input,
130 when interrupted (the finished seeds are kept in lab.csv).
)";

using Test = LabTest;

struct Stats {
  double mean = 0, stdev = 0, stderr_ = 0;
};
Stats stats(const std::vector<double>& v) {
  Stats s;
  const double n = static_cast<double>(v.size());
  for (double x : v) s.mean += x / n;
  if (v.size() < 2) return s;
  double ss = 0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.stdev = std::sqrt(ss / (n - 1));
  s.stderr_ = s.stdev / std::sqrt(n);
  return s;
}
JsonValue stats_json(const Stats& s, std::size_t n) {
  return JsonValue::Object{{"mean", s.mean},
                           {"stdev", n > 1 ? JsonValue(s.stdev) : JsonValue(nullptr)},
                           {"standard_error", n > 1 ? JsonValue(s.stderr_) : JsonValue(nullptr)},
                           {"seeds", static_cast<std::int64_t>(n)}};
}

// The last state of a run: what the balance weighs or the camera sees.
struct Bed {
  std::vector<Vec3> x;
  std::vector<double> radius, mass;
};

struct SeedRun {
  std::uint64_t seed = 0;
  Summary summary;
  Bed bed;
  lab::VesselFill fill;
  lab::HeapFit heap;
  lab::ShearCurve shear;
};


JsonValue vec(const Vec3& v) { return JsonValue::Array{v.x, v.y, v.z}; }

// came_to_rest_s for the CSV: as the other columns (%.9g), empty when the run went to end_s
std::string rest_text(const Summary& s) {
  if (!s.came_to_rest_s) return "";
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", *s.came_to_rest_s);
  return b;
}

// lab.json, lab.csv and the test's CSV, from the seeds run so far
void write_results(const fs::path& out, Test test, const Scenario& sc, const std::vector<SeedRun>& runs, bool done) {
  JsonValue::Array rows;
  std::vector<double> values, second;
  std::ofstream csv(out / "lab.csv");
  if (test == Test::bulk_density) {
    const lab::Vessel& v = *sc.lab.bulk_density;
    csv << "seed,status,simulated_time_s,came_to_rest_s,bulk_density_kg_m3,bulk_density_by_volume_kg_m3,solid_fraction,"
           "interior_solid_fraction,mass_kg,particles_struck_off,particles_in_vessel\n";
    for (const SeedRun& r : runs) {
      const lab::VesselFill& f = r.fill;
      values.push_back(f.bulk_density_kg_m3);
      second.push_back(f.interior_solid_fraction);
      char line[512];
      std::snprintf(line, sizeof line, "%llu,%s,%.9g,%s,%.9g,%.9g,%.9g,%.9g,%.9g,%lld,%lld\n",
                    static_cast<unsigned long long>(r.seed), name(r.summary.status), r.summary.simulated_time_s,
                    rest_text(r.summary).c_str(),
                    f.bulk_density_kg_m3, f.bulk_density_by_volume_kg_m3, f.solid_fraction, f.interior_solid_fraction,
                    f.mass_kg, static_cast<long long>(f.below_rim), static_cast<long long>(f.in_vessel));
      csv << line;
      rows.push_back(JsonValue::Object{
          {"seed", static_cast<std::int64_t>(r.seed)},
          {"status", std::string(name(r.summary.status))},
          {"simulated_time_s", r.summary.simulated_time_s},
          {"came_to_rest_s", r.summary.came_to_rest_s ? JsonValue(*r.summary.came_to_rest_s) : JsonValue(nullptr)},
          {"bulk_density_kg_m3", f.bulk_density_kg_m3},
          {"bulk_density_by_volume_kg_m3", f.bulk_density_by_volume_kg_m3},
          {"solid_fraction", f.solid_fraction},
          {"interior_solid_fraction", f.interior_solid_fraction},
          {"mass_kg", f.mass_kg},
          {"particle_density_kg_m3", f.particle_density_kg_m3},
          {"mean_diameter_m", f.mean_diameter_m},
          {"particles_struck_off", f.below_rim},
          {"particles_in_vessel", f.in_vessel}});
    }
    std::ofstream fill(out / "fill.csv");
    fill << "seed,x_m,y_m,z_m,radius_m,radial_m,height_m,struck_off\n";
    for (const SeedRun& r : runs)
      for (std::size_t i = 0; i < r.bed.x.size(); ++i) {
        const Vec3 rel = r.bed.x[i] - v.base_centre_m;
        const double s = dot(rel, v.axis), radial = norm(rel - s * v.axis);
        const bool in = s >= 0 && s < v.height_m && radial <= v.radius_m;
        char line[256];
        std::snprintf(line, sizeof line, "%llu,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%d\n", static_cast<unsigned long long>(r.seed),
                      r.bed.x[i].x, r.bed.x[i].y, r.bed.x[i].z, r.bed.radius[i], radial, s, in ? 1 : 0);
        fill << line;
      }
    io::write_json(out / "lab.json",
                   JsonValue::Object{{"test", std::string("bulk_density")},
                                     {"scenario", sc.path},
                                     {"complete", done},
                                     {"vessel", JsonValue::Object{{"base_m", vec(v.base_centre_m)},
                                                                  {"axis", vec(v.axis)},
                                                                  {"radius_m", v.radius_m},
                                                                  {"height_m", v.height_m},
                                                                  {"volume_m3", v.volume_m3()}}},
                                     {"bulk_density_kg_m3", stats_json(stats(values), values.size())},
                                     {"interior_solid_fraction", stats_json(stats(second), second.size())},
                                     {"runs", rows}});
    return;
  }
  if (test == Test::shear) {
    const ShearLab& sh = *sc.lab.shear;
    csv << "seed,status,simulated_time_s,peak_phi,peak_at_m,phi_at,normal_stress_Pa\n";
    std::ofstream curve(out / "shear.csv");
    curve << "seed,displacement_m,shear_force_N,normal_force_N,phi\n";
    std::vector<double> third;
    for (const SeedRun& r : runs) {
      const lab::ShearCurve& c = r.shear;
      values.push_back(c.peak_phi);
      second.push_back(c.phi_at);
      third.push_back(c.normal_stress_Pa);
      char line[512];
      std::snprintf(line, sizeof line, "%llu,%s,%.9g,%.9g,%.9g,%.9g,%.9g\n", static_cast<unsigned long long>(r.seed),
                    name(r.summary.status), r.summary.simulated_time_s, c.peak_phi, c.peak_at_m, c.phi_at, c.normal_stress_Pa);
      csv << line;
      for (std::size_t k = 0; k < c.displacement_m.size(); ++k) {
        std::snprintf(line, sizeof line, "%llu,%.9g,%.9g,%.9g,%.9g\n", static_cast<unsigned long long>(r.seed),
                      c.displacement_m[k], c.shear_force_N[k], c.normal_force_N[k], c.phi[k]);
        curve << line;
      }
      rows.push_back(JsonValue::Object{{"seed", static_cast<std::int64_t>(r.seed)},
                                       {"status", std::string(name(r.summary.status))},
                                       {"simulated_time_s", r.summary.simulated_time_s},
                                       {"peak_phi", c.peak_phi},
                                       {"peak_at_m", c.peak_at_m},
                                       {"phi_at", c.phi_at},
                                       {"normal_stress_Pa", c.normal_stress_Pa}});
    }
    io::write_json(out / "lab.json",
                   JsonValue::Object{{"test", std::string("shear")},
                                     {"scenario", sc.path},
                                     {"complete", done},
                                     {"box", JsonValue::Object{{"plate", sh.plate},
                                                               {"lid", sh.lid},
                                                               {"load_N", sh.load_N},
                                                               {"area_m2", sh.box.area_m2},
                                                               {"speed_m_s", sh.box.speed_m_s},
                                                               {"start_s", sh.box.start_s},
                                                               {"at_displacement_m", sh.box.at_m},
                                                               {"smooth_m", sh.box.smooth_m}}},
                                     {"peak_phi", stats_json(stats(values), values.size())},
                                     {"phi_at", stats_json(stats(second), second.size())},
                                     {"normal_stress_Pa", stats_json(stats(third), third.size())},
                                     {"runs", rows}});
    return;
  }
  const lab::HeapBase& b = *sc.lab.repose;
  csv << "seed,status,simulated_time_s,came_to_rest_s,angle_deg,azimuth_spread_deg,sectors_fitted,on_base,top_m\n";
  std::ofstream prof(out / "profile.csv");
  prof << "seed,sector,azimuth_from_rad,azimuth_to_rad,r_m,top_m,fit_top_m\n";
  for (const SeedRun& r : runs) {
    const lab::HeapFit& h = r.heap;
    values.push_back(h.angle_deg);
    second.push_back(h.spread_deg);
    char line[512];
    std::snprintf(line, sizeof line, "%llu,%s,%.9g,%s,%.9g,%.9g,%d,%lld,%.9g\n", static_cast<unsigned long long>(r.seed),
                  name(r.summary.status), r.summary.simulated_time_s,
                  rest_text(r.summary).c_str(), h.angle_deg,
                  h.spread_deg, h.sectors_fitted, static_cast<long long>(h.on_base), h.top_m);
    csv << line;
    JsonValue::Array sectors;
    for (std::size_t k = 0; k < h.sectors.size(); ++k) {
      const lab::HeapSector& s = h.sectors[k];
      for (std::size_t j = 0; j < s.r_m.size(); ++j) {
        std::snprintf(line, sizeof line, "%llu,%zu,%.9g,%.9g,%.9g,%.9g,%.9g\n", static_cast<unsigned long long>(r.seed), k,
                      s.azimuth_from_rad, s.azimuth_to_rad, s.r_m[j], s.top_m[j],
                      s.fitted ? s.intercept_m + s.slope * s.r_m[j] : NAN);
        prof << line;
      }
      sectors.push_back(JsonValue::Object{{"azimuth_from_rad", s.azimuth_from_rad},
                                          {"azimuth_to_rad", s.azimuth_to_rad},
                                          {"fitted", s.fitted},
                                          {"angle_deg", s.fitted ? JsonValue(s.angle_deg) : JsonValue(nullptr)},
                                          {"points", static_cast<std::int64_t>(s.r_m.size())}});
    }
    rows.push_back(JsonValue::Object{
        {"seed", static_cast<std::int64_t>(r.seed)},
        {"status", std::string(name(r.summary.status))},
        {"simulated_time_s", r.summary.simulated_time_s},
        {"came_to_rest_s", r.summary.came_to_rest_s ? JsonValue(*r.summary.came_to_rest_s) : JsonValue(nullptr)},
        {"angle_deg", h.angle_deg},
        {"azimuth_spread_deg", h.spread_deg},
        {"sectors_fitted", h.sectors_fitted},
        {"on_base", h.on_base},
        {"top_m", h.top_m},
        {"mean_diameter_m", h.mean_diameter_m},
        {"sectors", sectors}});
  }
  io::write_json(out / "lab.json",
                 JsonValue::Object{{"test", std::string("repose")},
                                   {"scenario", sc.path},
                                   {"complete", done},
                                   {"base", JsonValue::Object{{"centre_m", vec(b.centre_m)},
                                                              {"up", vec(b.up)},
                                                              {"radius_m", b.radius_m},
                                                              {"sectors", b.sectors},
                                                              {"fit_from", b.fit_from},
                                                              {"fit_to", b.fit_to}}},
                                   {"angle_deg", stats_json(stats(values), values.size())},
                                   {"azimuth_spread_deg", stats_json(stats(second), second.size())},
                                   {"runs", rows}});
}

}  // namespace

std::optional<LabTest> lab_test_named(std::string_view name) {
  if (name == "bulk-density" || name == "bulk_density") return LabTest::bulk_density;
  if (name == "repose") return LabTest::repose;
  if (name == "shear") return LabTest::shear;
  return std::nullopt;
}

void need_lab_section(LabTest test, const Scenario& sc, const std::string& file) {
  if (test == Test::bulk_density && !sc.lab.bulk_density)
    throw ScenarioError(file + ": lab.bulk_density: the scenario has no measuring vessel; expected lab: {bulk_density: "
                        "{vessel: {base_m: [x, y, z], radius_m: R, height_m: H}}} (docs/scenario_format.md, "
                        "scenarios/lab/bulk_density.yaml)");
  if (test == Test::repose && !sc.lab.repose)
    throw ScenarioError(file + ": lab.repose: the scenario has no heap base; expected lab: {repose: {base: "
                        "{centre_m: [x, y, z], radius_m: R}}} (docs/scenario_format.md, scenarios/lab/repose_heap.yaml)");
  if (test == Test::shear && !sc.lab.shear)
    throw ScenarioError(file + ": lab.shear: the scenario has no shear box; expected lab: {shear: {plate: WALL, lid: WALL, "
                        "area_m2: A}} with the plate translating in its plane and the lid under motion: {type: load} "
                        "(docs/scenario_format.md, scenarios/lab/shear_box.yaml)");
}

LabOutcome run_lab(LabTest test, const Case& base, int seeds, RunOptions opt, const std::string& out_dir) {
  const Scenario& sc = base.scenario();
  need_lab_section(test, sc, sc.path);
  const fs::path out = out_dir;
  if (fs::exists(out / "lab.json") && !opt.overwrite)
    throw ArgsError(out.string() + " holds an earlier lab run (lab.json); --overwrite replaces it, or give another --out");
  fs::create_directories(out);
  LabOutcome outcome;

  std::vector<SeedRun> runs;
  int exit = kExitOk;
  for (int k = 0; k < seeds && exit == kExitOk; ++k) {
    Case c = base;
    const std::uint64_t seed = sc.seed + static_cast<std::uint64_t>(k);
    c.set("seed", std::to_string(seed));
    opt.out_dir = (out / ("seed_" + std::to_string(seed))).string();
    std::fprintf(stderr, "augur lab: seed %llu (%d of %d) -> %s\n", static_cast<unsigned long long>(seed), k + 1, seeds,
                 opt.out_dir.c_str());
    SeedRun r;
    r.seed = seed;
    const Result res = run_cli(c.scenario(), opt, [&r](const dem::State& s) {
      r.bed.x = s.particles.x;
      r.bed.radius = s.particles.radius;
      r.bed.mass = s.particles.mass;
    });
    r.summary = res.summary;
    exit = res.exit_code();
    if (exit != kExitOk) {
      std::fprintf(stderr, "augur lab: the run of seed %llu %s; the lab result has the seeds before it only\n",
                   static_cast<unsigned long long>(seed), name(res.status()));
      break;
    }
    if (test == Test::bulk_density) {
      r.fill = lab::measure_vessel(*sc.lab.bulk_density, r.bed.x, r.bed.radius, r.bed.mass);
      std::printf("seed %llu: bulk density %.2f kg/m^3 (by volume %.2f), solid fraction %.4f, interior %.4f; %lld particles, "
                  "%.4g kg struck off\n",
                  static_cast<unsigned long long>(seed), r.fill.bulk_density_kg_m3, r.fill.bulk_density_by_volume_kg_m3,
                  r.fill.solid_fraction, r.fill.interior_solid_fraction, static_cast<long long>(r.fill.below_rim), r.fill.mass_kg);
    } else if (test == Test::shear) {
      const ShearLab& sh = *sc.lab.shear;
      const std::string w = "wall." + sh.plate + ".force_";
      const std::vector<double>& t = res.series["time_s"];
      const std::vector<double>&fx = res.series[w + "x_N"], &fy = res.series[w + "y_N"], &fz = res.series[w + "z_N"];
      std::vector<Vec3> f(t.size());
      for (std::size_t j = 0; j < t.size(); ++j) f[j] = {fx[j], fy[j], fz[j]};
      r.shear = lab::measure_shear(sh.box, t, f);
      std::printf("seed %llu: outer friction phi_z %.4f at the peak (%.2f mm), %.4f at %.2f mm; normal stress %.4g kPa\n",
                  static_cast<unsigned long long>(seed), r.shear.peak_phi, 1e3 * r.shear.peak_at_m, r.shear.phi_at,
                  1e3 * sh.box.at_m, 1e-3 * r.shear.normal_stress_Pa);
      if (!r.shear.displacement_m.empty() && r.shear.peak_at_m >= r.shear.displacement_m.back() - sh.box.smooth_m)
        std::fprintf(stderr, "augur lab: warning: seed %llu: phi_z still rises at the run's end (%.2f mm): no peak yet; a "
                             "longer time.end_s shears further\n",
                     static_cast<unsigned long long>(seed), 1e3 * r.shear.displacement_m.back());
    } else {
      r.heap = lab::fit_heap(*sc.lab.repose, r.bed.x, r.bed.radius);
      std::printf("seed %llu: angle of repose %.2f deg, spread over %d sectors %.2f deg; heap top %.1f mm, %lld spheres on the base\n",
                  static_cast<unsigned long long>(seed), r.heap.angle_deg, r.heap.sectors_fitted, r.heap.spread_deg,
                  1e3 * r.heap.top_m, static_cast<long long>(r.heap.on_base));
      if (r.heap.sectors_fitted == 0) {
        std::fprintf(stderr, "augur lab: seed %llu: no sector has 4 surface points: no angle (is the heap on the base of "
                             "lab.repose?); the run is counted as failed\n",
                     static_cast<unsigned long long>(seed));
        exit = kExitFailed;
        break;
      }
      if (r.heap.sectors_fitted < sc.lab.repose->sectors)
        std::fprintf(stderr, "augur lab: warning: %d of %d sectors had fewer than 4 surface points and were not fitted\n",
                     sc.lab.repose->sectors - r.heap.sectors_fitted, sc.lab.repose->sectors);
    }
    std::fflush(stdout);
    runs.push_back(std::move(r));
    write_results(out, test, sc, runs, false);
  }
  outcome.exit = exit;
  outcome.seeds_done = runs.size();
  if (runs.empty()) return outcome;
  write_results(out, test, sc, runs, exit == kExitOk && static_cast<int>(runs.size()) == seeds);
  auto result = [&](const char* what, const char* unit, int digits, auto value) {
    std::vector<double> v;
    for (const SeedRun& r : runs) v.push_back(value(r));
    const Stats s = stats(v);
    (std::isnan(outcome.value) ? outcome.value : outcome.value_at) = s.mean;
    if (v.size() > 1)
      std::printf("%s: %.*f +- %.*f %s (standard error over %zu seeds; standard deviation %.*f)\n", what, digits, s.mean,
                  digits, s.stderr_, unit, v.size(), digits, s.stdev);
    else
      std::printf("%s: %.*f %s (one seed: no uncertainty; --seeds 3 gives it)\n", what, digits, s.mean, unit);
  };
  const char* table = "fill.csv";
  if (test == Test::bulk_density) {
    result("bulk density", "kg/m^3", 2, [](const SeedRun& r) { return r.fill.bulk_density_kg_m3; });
  } else if (test == Test::repose) {
    result("angle of repose", "deg", 2, [](const SeedRun& r) { return r.heap.angle_deg; });
    table = "profile.csv";
  } else {
    result("outer friction at the peak", "", 4, [](const SeedRun& r) { return r.shear.peak_phi; });
    char at[64];
    std::snprintf(at, sizeof at, "outer friction at %.2f mm", 1e3 * sc.lab.shear->box.at_m);
    result(at, "", 4, [](const SeedRun& r) { return r.shear.phi_at; });
    table = "shear.csv";
  }
  std::printf("results: %s/lab.json, lab.csv, %s, lab.png\n", out.c_str(), table);
  std::fflush(stdout);
  plot_folder("scripts/plot_lab.py", out.string(), "augur lab");
  return outcome;
}

int lab_command(const std::vector<std::string>& args) {
  Args a(args, "augur lab");
  if (a.help()) {
    std::fputs(kLabHelp, stdout);
    return kExitOk;
  }
  const std::vector<std::string> sets = a.values("--set");
  const int seeds = a.integer("--seeds", 3, 1, 1000);
  const std::optional<std::string> out_arg = a.value("--out");
  if (out_arg && out_arg->empty()) throw ArgsError("--out '': expected a folder (leave --out out for runs/lab/<scenario name>)");
  RunOptions opt;
  opt.threads = a.integer("--threads", 1, 1, 1024);
  opt.overwrite = a.flag("--overwrite");
  opt.progress = !a.flag("--quiet");
  const std::vector<std::string> pos = a.positional(2);
  if (pos.size() < 2)
    throw ArgsError("give a test and a scenario: augur lab bulk-density|repose|shear SCENARIO.yaml (see augur lab --help)");
  const std::optional<LabTest> test = lab_test_named(pos[0]);
  if (!test) throw ArgsError("unknown lab test '" + pos[0] + "': expected bulk-density, repose or shear (see augur lab --help)");

  const Case base = Case::load(pos[1], sets);
  need_lab_section(*test, base.scenario(), pos[1]);
  StopSignalScope signals;  // a Ctrl-C between two seeds stops too (the finished seeds are written)
  return run_lab(*test, base, seeds, opt, out_arg.value_or("runs/lab/" + base.scenario().name)).exit;
}

}  // namespace augur::app
