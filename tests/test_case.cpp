// The case API (app/case.hpp): one case run through the command line, through
// run() with files and through run() in memory gives one state hash and one
// series; a parameter set by path takes effect (a default too) and a bad one
// leaves the case as it was; every committed scenario survives the round trip
// scenario -> parameters -> overrides -> scenario; a run continued from another
// folder's checkpoint ends where the uninterrupted run ends; many in-process
// runs in one process (the debug preset's LeakSanitizer finds what they leak).
#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "app/case.hpp"
#include "app/runner.hpp"
#include "io/run_output.hpp"

namespace fs = std::filesystem;
using augur::app::Case;
using augur::app::Result;
using augur::app::RunControl;
using augur::app::RunStatus;
using augur::app::ScenarioError;
using augur::app::Scenario;
using augur::app::load_scenario;

namespace {

const std::string kSmall = R"(augur: 1
name: small
seed: 3
time: {end_s: 0.006, rayleigh_fraction: 0.2}
materials:
  - {name: grains, youngs_modulus_Pa: 5.0e6, poisson_ratio: 0.3, density_kg_m3: 1000}
interactions:
  default: {friction: 0.5, restitution: 0.5}
domain: {lo_m: [0, 0, 0], hi_m: [0.02, 0.02, 0.04]}
walls:
  - {name: box, type: box, material: grains, lo_m: [0, 0, 0], hi_m: [0.02, 0.02, 0.04]}
fill:
  - {name: bed, region: {box: {lo_m: [0, 0, 0], hi_m: [0.02, 0.02, 0.04]}}, count: 300, material: grains,
     size: {diameter_m: 0.002}, velocity_jitter_m_s: 0.1}
output: {snapshot_interval_s: 0, series_interval_s: 0.0005, energy_balance: true}
)";

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("augur_test_case_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string hash_in(const fs::path& summary) {
  std::smatch m;
  const std::string s = slurp(summary);
  return std::regex_search(s, m, std::regex(R"re("state_hash": "([0-9a-f]+)")re")) ? m[1].str() : "";
}

RunControl quiet(const std::string& out = "", int threads = 1) {
  RunControl c;
  c.out_dir = out;
  c.threads = threads;
  c.log = nullptr;
  return c;
}

}  // namespace

// The command line, run() with an output folder and run() in memory: one hash, one series.
TEST(Case, CommandLineRunAndInMemoryRunAreBitwiseEqual) {
  const fs::path d = scratch("same");
  std::ofstream(d / "small.yaml") << kSmall;
  const std::string augur = std::string(AUGUR_BINARY_DIR) + "/app/augur";
  ASSERT_EQ(std::system((augur + " run " + (d / "small.yaml").string() + " --out " + (d / "cli").string() +
                         " --threads 1 --quiet 2>/dev/null").c_str()),
            0);
  const Case c = Case::load((d / "small.yaml").string());
  const Result files = run(c, quiet((d / "api").string()));
  const Result memory = run(c, quiet());
  EXPECT_EQ(files.status(), RunStatus::completed);
  EXPECT_EQ(files.summary.state_hash_hex(), hash_in(d / "cli" / "summary.json"));
  EXPECT_EQ(memory.summary.state_hash_hex(), hash_in(d / "cli" / "summary.json"));
  EXPECT_EQ(hash_in(d / "api" / "summary.json"), files.summary.state_hash_hex()) << "summary.json is the Summary";
  EXPECT_FALSE(fs::exists(d / "small")) << "an in-memory run writes nothing";
  // the series in memory is series.csv, bitwise, with units
  const augur::io::SeriesTable t = augur::io::read_series_csv(d / "cli" / "series.csv");
  ASSERT_EQ(memory.series.rows(), t.rows.size());
  ASSERT_EQ(memory.series.channels.size(), t.names.size());
  for (std::size_t k = 0; k < t.names.size(); ++k) {
    EXPECT_EQ(memory.series.channels[k].name, t.names[k]);
    for (std::size_t r = 0; r < t.rows.size(); ++r) ASSERT_EQ(memory.series.channels[k].values[r], t.rows[r][k]) << t.names[k];
  }
  EXPECT_EQ(memory.series.find("kinetic_energy_J")->unit, "J");
  EXPECT_THROW(memory.series["no_such_channel"], std::out_of_range);
  // the typed summary is what summary.json says
  ASSERT_TRUE(memory.summary.energy_balance && memory.summary.energy_balance->tallied);
  EXPECT_LT(std::fabs(memory.summary.energy_balance->residual_of_exchanged), 0.05);
  EXPECT_EQ(memory.summary.particles, 300);
}

// A parameter by path: set, read back, in effect; a default is settable; bad input is refused
// with the loader's message and the case stays as it was; copies change apart.
TEST(Case, ParametersByPath) {
  Case c = Case::parse(kSmall, "small.yaml");
  EXPECT_EQ(c.param("materials[0].density_kg_m3").value, "1000");
  EXPECT_EQ(c.param("materials[0].density_kg_m3").unit, "kg/m^3");
  EXPECT_TRUE(c.param("materials[0].density_kg_m3").given);
  EXPECT_EQ(c.param("materials[0].density_kg_m3").line, 6);
  EXPECT_NE(c.param("materials[0].poisson_ratio").expected.find("(-1, 0.5)"), std::string::npos);
  // a default: health: is not in the file
  EXPECT_FALSE(c.param("health.max_speed_ratio").given);
  EXPECT_EQ(c.param("health.max_speed_ratio").value, "1");
  c.set("health.max_speed_ratio", "2.5");
  EXPECT_EQ(c.scenario().health.max_speed_ratio, 2.5);
  EXPECT_TRUE(c.param("health.max_speed_ratio").given);

  Case d = c;
  d.set("materials[0].density_kg_m3", "2000");
  EXPECT_EQ(c.scenario().model.materials.material(0).density_kg_m3, 1000);
  EXPECT_EQ(d.scenario().model.materials.material(0).density_kg_m3, 2000);
  const Result a = run(c, quiet()), b = run(d, quiet());
  EXPECT_NEAR(b.summary.mass.present_kg, 2 * a.summary.mass.present_kg, 1e-12);
  d.set("time.end_s", "0.003");
  EXPECT_EQ(run(d, quiet()).summary.step, std::llround(std::ceil(0.003 / d.scenario().model.dt_s - 1e-9)));

  try {
    c.set("materials[0].poisson_ratio", "0.7");
    ADD_FAILURE() << "a Poisson ratio of 0.7 was accepted";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("--set materials[0].poisson_ratio: materials[0].poisson_ratio: '0.7'; expected"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(c.param("materials[0].poisson_ratio").value, "0.3");
  EXPECT_THROW(c.param("materials[0].frobnication"), ScenarioError);
  EXPECT_THROW(c.set("tiem.end_s", "1"), ScenarioError);
}

// A list element by its name: materials[steel], walls[screw], fill[...], an interaction pair by
// its materials in either order; the same parameter as by its index, set and read, through
// Case::set/param and --set; an unknown name is refused with the names there are.
TEST(Case, ListElementsByName) {
  const std::string file = std::string(AUGUR_SOURCE_DIR) + "/scenarios/screw_conveyor.yaml";
  Case c = Case::load(file);
  EXPECT_EQ(c.resolve("materials[steel].density_kg_m3"), "materials[1].density_kg_m3");
  EXPECT_EQ(c.resolve("walls[screw].params.pitch_m"), "walls[0].params.pitch_m");
  EXPECT_EQ(c.resolve("interactions.pairs[steel,grains].friction"), "interactions.pairs[0].friction");
  EXPECT_EQ(c.resolve("interactions.pairs[grains,steel].friction"), "interactions.pairs[0].friction");
  EXPECT_EQ(c.resolve("materials[1].density_kg_m3"), "materials[1].density_kg_m3");
  EXPECT_EQ(&c.param("walls[trough].smooth_angle_deg"), &c.param("walls[1].smooth_angle_deg"));
  EXPECT_EQ(c.param("materials[steel].density_kg_m3").value, "7800");

  c.set("interactions.pairs[grains,steel].friction", "0.3");
  EXPECT_EQ(c.param("interactions.pairs[0].friction").value, "0.3");
  EXPECT_EQ(c.scenario().model.materials.interaction(0, 1).friction, 0.3);
  // one override per parameter, however it was named
  c.set("walls[screw].params.pitch_m", "0.05");
  c.set("walls[0].params.pitch_m", "0.055");
  c.set("interactions.pairs[0].friction", "0.35");
  EXPECT_EQ(c.param("interactions.pairs[steel,grains].friction").value, "0.35");
  const std::vector<std::string> want = {"walls[0].params.pitch_m=0.055", "interactions.pairs[0].friction=0.35"};
  EXPECT_EQ(c.overrides(), want);
  // --set (parse_scenario's overrides) takes names too; a bad value's message names the numbered key
  const Scenario by_name = load_scenario(file, {"materials[grains].density_kg_m3=1100"});
  EXPECT_EQ(by_name.model.materials.material(0).density_kg_m3, 1100);
  try {
    (void)load_scenario(file, {"materials[grains].poisson_ratio=0.7"});
    ADD_FAILURE() << "a Poisson ratio of 0.7 was accepted";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("--set materials[0].poisson_ratio"), std::string::npos) << e.what();
  }
  for (const std::string bad : {"materials[granite].density_kg_m3", "interactions.pairs[grains,granite].friction",
                                "time[x].end_s"}) {
    try {
      c.set(bad, "1");
      ADD_FAILURE() << bad << " was accepted";
    } catch (const ScenarioError& e) {
      std::printf("%s: %s\n", bad.c_str(), e.what());
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
  try {
    c.set("materials[granite].density_kg_m3", "1");
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("the names there: grains, steel"), std::string::npos) << e.what();
  }
  // a pair given twice is refused (the second would win, and a path by name would find the first)
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  std::string twice = text.str();
  const std::string pair = "    - {materials: [grains, steel], friction: 0.4}\n";
  ASSERT_NE(twice.find(pair), std::string::npos);
  twice.insert(twice.find(pair) + pair.size(), "    - {materials: [steel, grains], friction: 0.5}\n");
  try {
    (void)augur::app::parse_scenario(twice, file);
    ADD_FAILURE() << "a pair given twice was accepted";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("interactions.pairs[1].materials: "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("expected a pair not given already (interactions.pairs[0] sets the same two materials)"),
              std::string::npos)
        << e.what();
  }
}

// Every committed scenario: its text as run (scenario.yaml of a run folder) loads to the same
// parameters, and so does the file with every given parameter set again by path (defaults are
// set by path in ParametersByPath).
TEST(Case, EveryCommittedScenarioRoundTrips) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(fs::path(AUGUR_SOURCE_DIR) / "scenarios")) {
    if (e.path().extension() != ".yaml") continue;
    ++n;
    const Case c = Case::load(e.path().string());
    const Case again = Case::parse(c.scenario().text, c.scenario().path);
    std::vector<std::string> given;
    for (const auto& p : c.params())
      if (p.given) given.push_back(p.path + "=" + p.value);
    const Case every = Case::parse(c.scenario().text, c.scenario().path, given);
    ASSERT_EQ(c.params().size(), again.params().size()) << e.path();
    ASSERT_EQ(c.params().size(), every.params().size()) << e.path();
    for (std::size_t k = 0; k < c.params().size(); ++k) {
      EXPECT_EQ(c.params()[k].path, again.params()[k].path) << e.path();
      EXPECT_EQ(c.params()[k].value, again.params()[k].value) << e.path() << ": " << c.params()[k].path;
      EXPECT_EQ(c.params()[k].path, every.params()[k].path) << e.path();
      EXPECT_EQ(c.params()[k].value, every.params()[k].value) << e.path() << ": " << c.params()[k].path;
    }
    EXPECT_GT(given.size(), 10u) << e.path();
    EXPECT_EQ(every.scenario().step_bound.bound_s, c.scenario().step_bound.bound_s) << e.path();
  }
  EXPECT_GE(n, 8);
}

// A run started from another folder's checkpoint (a settled fill, say) ends with the state of
// the uninterrupted run; so does the resumed folder itself.
TEST(Case, RunFromACheckpointEndsLikeTheWholeRun) {
  const fs::path d = scratch("from");
  const Case c = Case::parse(kSmall, (d / "small.yaml").string());
  const Result whole = run(c, quiet());
  RunControl half = quiet((d / "half").string());
  half.interrupt_after_steps = whole.summary.step / 2;
  const Result h = run(c, half);
  ASSERT_EQ(h.status(), RunStatus::interrupted);
  const Case from = Case::from_checkpoint((d / "half").string());
  EXPECT_EQ(from.checkpoint_dir(), (d / "half").string());
  const Result elsewhere = run(from, quiet((d / "elsewhere").string()));
  EXPECT_EQ(elsewhere.status(), RunStatus::completed);
  EXPECT_EQ(elsewhere.summary.state_hash, whole.summary.state_hash);
  EXPECT_LT(elsewhere.series.rows(), whole.series.rows()) << "its series starts at the checkpoint";
  EXPECT_EQ(elsewhere.series["time_s"].front(), h.summary.simulated_time_s);
  const Result in_memory = run(from, quiet());
  EXPECT_EQ(in_memory.summary.state_hash, whole.summary.state_hash);
  const Result resumed = run(from, quiet((d / "half").string()));
  EXPECT_EQ(resumed.summary.state_hash, whole.summary.state_hash);
  EXPECT_EQ(resumed.series.rows(), whole.series.rows()) << "the resumed folder keeps its earlier rows";
  // a changed parameter after the saved state: the fit's use
  Case slippery = from;
  slippery.set("interactions.default.friction", "0.2");
  EXPECT_NE(run(slippery, quiet()).summary.state_hash, whole.summary.state_hash);
}

// Observers: progress reaches its last call, rows arrive in order, stop() interrupts.
TEST(Case, ObserversSeeProgressRowsAndStop) {
  const Case c = Case::parse(kSmall, "small.yaml");
  RunControl ctl = quiet();
  int rows = 0, last = 0;
  double t_prev = -1;
  ctl.on_row = [&](std::span<const std::string> names, std::span<const double> v) {
    EXPECT_EQ(names[0], "time_s");
    EXPECT_GT(v[0], t_prev);
    t_prev = v[0];
    ++rows;
  };
  ctl.on_progress = [&](const augur::app::Progress& p) { last += p.last; };
  const Result r = run(c, ctl);
  EXPECT_EQ(static_cast<std::size_t>(rows), r.series.rows());
  EXPECT_EQ(last, 1);
  int polls = 0;
  ctl.on_row = nullptr;
  ctl.stop = [&] { return ++polls >= 100; };
  const Result stopped = run(c, ctl);
  EXPECT_EQ(stopped.status(), RunStatus::interrupted);
  EXPECT_EQ(stopped.exit_code(), augur::app::kExitInterrupted);
  EXPECT_EQ(stopped.summary.step, 100);
}

// Many in-process runs in one process: the same result every time (and, in the debug
// preset, LeakSanitizer reports anything they leak).
TEST(Case, HundredInProcessRunsInOneProcess) {
  Case c = Case::parse(kSmall, "small.yaml");
  c.set("time.end_s", "0.0005");
  c.set("fill[0].count", "50");
  const std::uint64_t first = run(c, quiet()).summary.state_hash;
  for (int k = 0; k < 99; ++k) ASSERT_EQ(run(c, quiet()).summary.state_hash, first) << "run " << k + 2;
}
