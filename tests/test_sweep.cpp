// augur sweep: value ranges, the screw.* aliases, the VFD's target shaft speed, bad input
// (exit 2 with the argument named) and a tiny 2 x 2 sweep of the small screw conveyor whose
// table must hold one row per case with the overrides applied.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <variant>

#include "app/scenario.hpp"
#include "app/sweep.hpp"

namespace fs = std::filesystem;
using augur::app::parse_sweep_values;
using augur::app::resolve_sweep_key;
using augur::app::ScenarioError;

namespace {

const std::string kAugur = std::string(AUGUR_BINARY_DIR) + "/app/augur";
const std::string kScenarios = std::string(AUGUR_SOURCE_DIR) + "/scenarios/";

std::string read(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string message_of(const std::string& spec, const std::string& arg) {
  try {
    parse_sweep_values(spec, arg);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

// Runs augur with the arguments; returns the exit code, output in `out`.
int run_augur(const std::string& args, std::string& out) {
  FILE* p = ::popen((kAugur + " " + args + " 2>&1").c_str(), "r");
  if (!p) return -1;
  char buf[4096];
  out.clear();
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  const int st = ::pclose(p);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("augur_test_sweep_" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

}  // namespace

TEST(Sweep, RangesAndLists) {
  const std::vector<std::string> rpm = parse_sweep_values("10:70:10", "--vary screw.rpm=10:70:10");
  EXPECT_EQ(rpm, (std::vector<std::string>{"10", "20", "30", "40", "50", "60", "70"}));
  // decimal steps end at b despite rounding (0.1 + 2 * 0.1 = 0.30000000000000004)
  EXPECT_EQ(parse_sweep_values("0.1:0.3:0.1", "a"), (std::vector<std::string>{"0.1", "0.2", "0.3"}));
  EXPECT_EQ(parse_sweep_values("5:5:1", "a"), (std::vector<std::string>{"5"}));
  EXPECT_EQ(parse_sweep_values("0:1:0.4", "a"), (std::vector<std::string>{"0", "0.4", "0.8"}));
  EXPECT_EQ(parse_sweep_values("0.15,0.25", "a"), (std::vector<std::string>{"0.15", "0.25"}));
  EXPECT_EQ(parse_sweep_values("1e-3", "a"), (std::vector<std::string>{"0.001"}));
}

TEST(Sweep, BadValuesNameTheArgument) {
  const std::string arg = "--vary screw.rpm=X";
  for (const char* spec : {"70:10:10", "10:70:0", "10:70:-5"})
    EXPECT_NE(message_of(spec, arg).find(arg + ": empty range"), std::string::npos) << spec << ": " << message_of(spec, arg);
  for (const char* spec : {"", "10:70", "1:2:3:4", "a:b:c", "10,abc", "1,,2", "inf", "nan,1", "10 ,20"})
    EXPECT_EQ(message_of(spec, arg).rfind(arg + ": ", 0), 0u) << "'" << spec << "' accepted or unnamed: " << message_of(spec, arg);
}

TEST(Sweep, AliasesResolveToTheDrivenScrew) {
  const std::string conveyor = read(kScenarios + "screw_conveyor.yaml"), perlite = read(kScenarios + "perlite_screw.yaml");
  EXPECT_EQ(resolve_sweep_key(conveyor, "screw.rpm", "a"), "machine.drive.rpm");  // ideal speed source
  EXPECT_EQ(resolve_sweep_key(conveyor, "screw.pitch_m", "a"), "walls[0].params.pitch_m");
  EXPECT_EQ(resolve_sweep_key(perlite, "screw.rpm", "a"), "machine.drive.starter.shaft_rpm");  // VFD
  EXPECT_EQ(resolve_sweep_key(perlite, "screw.pitch_m", "a"), "walls[0].params.pitch_m");
  EXPECT_EQ(resolve_sweep_key(perlite, "time.end_s", "a"), "time.end_s");  // not an alias: as given
  auto msg = [](const std::string& text, const std::string& key) {
    try {
      resolve_sweep_key(text, key, "--vary " + key + "=1");
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(msg(conveyor, "screw.speed").find("unknown alias"), std::string::npos);
  const std::string drum = read(kScenarios + "drum.yaml");  // its driven wall is a cylinder
  EXPECT_NE(msg(drum, "screw.pitch_m").find("type: screw"), std::string::npos) << msg(drum, "screw.pitch_m");
  EXPECT_NE(msg(read(kScenarios + "settle.yaml"), "screw.rpm").find("machine"), std::string::npos);
  EXPECT_NE(msg(read(kScenarios + "fish_feeder.yaml"), "screw.rpm").find("vfd"), std::string::npos);  // a DC drive
}

TEST(Sweep, VfdFollowsTheTargetShaftSpeed) {
  // f = n_shaft * gear ratio * poles / 120: synchronous speed through the 20:1 gearbox, 4 poles
  const augur::app::Scenario sc =
      augur::app::load_scenario(kScenarios + "perlite_screw.yaml", {"machine.drive.starter.shaft_rpm=35"});
  const auto& drive = std::get<augur::machine::InductionDrive>(sc.machine->motor.motor);
  EXPECT_NEAR(std::get<augur::machine::VfdRamp>(drive.starter).f_target_Hz, 35.0 * 20 * 4 / 120, 1e-12);
  try {
    augur::app::load_scenario(kScenarios + "perlite_screw.yaml", {"machine.drive.starter.frequency_Hz=40"});
    ADD_FAILURE() << "frequency_Hz and shaft_rpm together accepted";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("shaft_rpm"), std::string::npos) << e.what();
  }
}

TEST(Sweep, BadInputExitsWithTwo) {
  const std::string sc = kScenarios + "screw_conveyor.yaml";
  std::string out;
  struct Case {
    std::string args, expect;
  };
  for (const Case& c : std::vector<Case>{
           {"--vary screw.rpm=70:10:10", "--vary screw.rpm=70:10:10: empty range"},
           {"--vary screw.rpm=10:70:0", "--vary screw.rpm=10:70:0: empty range"},
           {"--vary screw.rpm=", "--vary screw.rpm=: "},
           {"--vary screw.rpm=10,fast", "cannot parse 'fast'"},
           {"--vary nosuch.key=1,2", "--vary nosuch.key=1,2"},
           {"--vary time.nosuch_s=1,2", "--vary time.nosuch_s=1,2"},
           {"--vary screw.rpm=10,20 --vary machine.drive.rpm=5", "varied twice"},
           {"--vary time.end_s=-1,0.1", "--vary time.end_s=-1,0.1"},
           {"--jobs 0 --vary screw.rpm=10", "--jobs 0"},
           {"", "at least one --vary"}}) {
    EXPECT_EQ(run_augur("sweep " + sc + " " + c.args + " --out " + scratch("bad").string(), out), 2) << c.args << "\n" << out;
    EXPECT_NE(out.find(c.expect), std::string::npos) << c.args << "\n" << out;
  }
  EXPECT_EQ(run_augur("sweep /nonexistent.yaml --vary screw.rpm=10", out), 2) << out;
}

TEST(Sweep, TwoByTwoTableHasOneRowPerCase) {
  // 4 cases of the small conveyor, 30 ms each, the speed source started at once
  const fs::path dir = scratch("grid");
  const std::string args = "sweep " + kScenarios + "screw_conveyor.yaml --vary screw.rpm=30,60 --vary screw.pitch_m=0.05,0.06" +
                           " --set time.end_s=0.03 --set machine.drive.start_s=0 --set machine.drive.ramp_s=0.005" +
                           " --jobs 2 --no-plots --out " + dir.string();
  std::string out;
  ASSERT_EQ(run_augur(args, out), 0) << out;
  std::istringstream csv(read(dir / "sweep.csv"));
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("case,screw.rpm,screw.pitch_m,status,exit_code,drive_tripped,shaft_speed_rpm,", 0), 0u) << header;
  std::vector<std::vector<std::string>> rows;
  while (std::getline(csv, line)) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
    rows.push_back(cells);
  }
  ASSERT_EQ(rows.size(), 4u);
  const char* expect[4][2] = {{"30", "0.05"}, {"30", "0.06"}, {"60", "0.05"}, {"60", "0.06"}};  // first key outermost
  for (std::size_t k = 0; k < 4; ++k) {
    ASSERT_GE(rows[k].size(), 7u);
    EXPECT_EQ(rows[k][1], expect[k][0]);
    EXPECT_EQ(rows[k][2], expect[k][1]);
    EXPECT_EQ(rows[k][3], "completed");
    // the override reached the drive: the shaft turns at the case's speed (coupling compliance:
    // a few per cent over the second half of 30 ms)
    EXPECT_NEAR(std::stod(rows[k][6]), std::stod(expect[k][0]), 0.1 * std::stod(expect[k][0])) << line;
    // and the geometry: each case's scenario as run has its pitch
    EXPECT_NE(read(dir / ("case_00" + std::to_string(k)) / "scenario.yaml").find("pitch_m: " + std::string(expect[k][1])),
              std::string::npos);
  }
  const YAML::Node json = YAML::LoadFile((dir / "sweep.json").string());
  EXPECT_EQ(json["cases"].size(), 4u);
  EXPECT_EQ(json["varied"][1]["resolved"].as<std::string>(), "walls[0].params.pitch_m");
  // --reuse keeps the finished cases and writes the same table
  const std::string before = read(dir / "sweep.csv");
  ASSERT_EQ(run_augur(args + " --reuse", out), 0) << out;
  EXPECT_NE(out.find("4/4 case_003: kept"), std::string::npos) << out;
  EXPECT_EQ(read(dir / "sweep.csv"), before);
}

TEST(Sweep, SigtermStopsTheCasesWithCheckpointsAndWritesTheTable) {
  const fs::path dir = scratch("stop");
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string sc = kScenarios + "screw_conveyor.yaml", out = dir.string(), log = (dir / "sweep_log.txt").string();
    if (!std::freopen(log.c_str(), "w", stderr)) ::_exit(126);
    ::execl(kAugur.c_str(), "augur", "sweep", sc.c_str(), "--vary", "screw.rpm=30,60", "--set", "time.end_s=5",
            "--jobs", "1", "--no-plots", "--out", out.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // wait until the first case is under way (a few series rows), then stop the sweep
  const fs::path series = dir / "case_000" / "series.csv";
  for (int k = 0; k < 600; ++k) {
    std::ifstream f(series);
    std::string line;
    int n = 0;
    while (std::getline(f, line)) ++n;
    if (n >= 3) break;
    ::usleep(100000);
  }
  ::kill(pid, SIGTERM);
  int st = 0;
  ASSERT_EQ(::waitpid(pid, &st, 0), pid);
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 130) << read(dir / "sweep_log.txt");
  EXPECT_TRUE(fs::exists(dir / "case_000" / "checkpoint.bin"));  // augur run --resume continues it
  EXPECT_FALSE(fs::exists(dir / "case_001"));                   // not started
  const std::string csv = read(dir / "sweep.csv");
  EXPECT_NE(csv.find("\ncase_000,30,interrupted,130,"), std::string::npos) << csv;
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 2) << csv;
}
