// Issue 8 part 3, the output folder and the command line: one run writes a folder at a
// time (items 5, 10), a run folder is not silently overwritten (5), a typo'd key is named
// with its nearest valid key (11), an empty name in a --set key path is refused (12), and a
// SIGTERM while the scenario loads or a burst of SIGINTs ends with exit 130, never by the
// signal (13).
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

namespace fs = std::filesystem;

namespace {

const std::string kAugur = std::string(AUGUR_BINARY_DIR) + "/app/augur";

const std::string kSmall = R"(augur: 1
name: small
seed: 3
time: {end_s: 0.004, rayleigh_fraction: 0.2}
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
output: {snapshot_interval_s: 0.001, series_interval_s: 0.0005}
)";

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("augur_test_guards_" + std::to_string(::getpid())) / name;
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

// the process has its SIGINT and SIGTERM handlers (/proc/PID/status SigCgt)
bool catches_signals(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/status");
  for (std::string l; std::getline(f, l);)
    if (l.rfind("SigCgt:", 0) == 0) {
      const unsigned long long m = std::stoull(l.substr(7), nullptr, 16);
      return (m >> (SIGINT - 1) & 1) && (m >> (SIGTERM - 1) & 1);
    }
  return false;
}

// augur ARGS with stdout and stderr to d/out.txt; the exit code (-signal if killed)
int augur(const fs::path& d, const std::string& args) {
  const int s = std::system((kAugur + " " + args + " >" + (d / "out.txt").string() + " 2>&1").c_str());
  return WIFEXITED(s) ? WEXITSTATUS(s) : -WTERMSIG(s);
}

}  // namespace

// --out on an earlier run: refused without --overwrite; with it, no stale file of the earlier run stays.
TEST(OutputFolder, AnEarlierRunIsReplacedOnlyWithOverwrite) {
  const fs::path d = scratch("overwrite");
  std::ofstream(d / "small.yaml") << kSmall;
  const std::string run = "run " + (d / "small.yaml").string() + " --out " + (d / "run").string() + " --threads 1 --quiet";
  ASSERT_EQ(augur(d, run), 0) << slurp(d / "out.txt");
  const std::size_t snaps = std::distance(fs::directory_iterator(d / "run" / "particles"), fs::directory_iterator());
  EXPECT_EQ(augur(d, run), 2);
  EXPECT_NE(slurp(d / "out.txt").find("the output folder is not empty"), std::string::npos) << slurp(d / "out.txt");
  EXPECT_NE(slurp(d / "out.txt").find("give --overwrite to replace the earlier run"), std::string::npos);
  // a shorter run with --overwrite: fewer snapshots, and none of the earlier run's is left
  ASSERT_EQ(augur(d, run + " --overwrite --set time.end_s=0.002"), 0) << slurp(d / "out.txt");
  const std::size_t now = std::distance(fs::directory_iterator(d / "run" / "particles"), fs::directory_iterator());
  EXPECT_LT(now, snaps);
  // a folder with somebody else's files is never cleared
  fs::create_directories(d / "mine");
  std::ofstream(d / "mine" / "thesis.tex") << "keep";
  EXPECT_EQ(augur(d, "run " + (d / "small.yaml").string() + " --out " + (d / "mine").string() + " --overwrite --quiet"), 2);
  EXPECT_NE(slurp(d / "out.txt").find("thesis.tex"), std::string::npos) << slurp(d / "out.txt");
  EXPECT_TRUE(fs::exists(d / "mine" / "thesis.tex"));
}

// Two runs on one folder: the second is refused at once while the first writes; the first is intact.
TEST(OutputFolder, OneRunAtATimeWritesAFolder) {
  const fs::path d = scratch("lock");
  std::ofstream(d / "long.yaml") << [] {
    std::string t = kSmall;
    t.replace(t.find("end_s: 0.004"), 12, "end_s: 0.2");
    return t;
  }();
  const std::string out = (d / "run").string();
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    execl(kAugur.c_str(), kAugur.c_str(), "run", (d / "long.yaml").c_str(), "--out", out.c_str(), "--threads", "1", "--quiet",
          nullptr);
    _exit(99);
  }
  for (int k = 0; k < 3000 && !fs::exists(fs::path(out) / "series.csv"); ++k) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const int second = augur(d, "run " + (d / "long.yaml").string() + " --out " + out + " --overwrite --threads 1 --quiet");
  const std::string msg = slurp(d / "out.txt");
  kill(pid, SIGTERM);
  int st = 0;
  waitpid(pid, &st, 0);
  EXPECT_EQ(second, 2);
  EXPECT_NE(msg.find("another augur run (process " + std::to_string(pid) + ") is writing this folder"), std::string::npos) << msg;
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 130);
  // the lock went with the first run: the folder can be resumed now
  EXPECT_NE(augur(d, "run --resume " + out + " --quiet"), 2) << slurp(d / "out.txt");
}

// An --out that cannot be a folder: exit 2 and one message, not a raw filesystem error with exit 1.
TEST(OutputFolder, AnUnusableOutIsBadInput) {
  const fs::path d = scratch("unusable");
  std::ofstream(d / "small.yaml") << kSmall;
  std::ofstream(d / "a_file") << "x";
  const std::string run = "run " + (d / "small.yaml").string() + " --quiet --out ";
  EXPECT_EQ(augur(d, run + (d / "a_file").string()), 2);
  EXPECT_NE(slurp(d / "out.txt").find("the output folder is a file"), std::string::npos) << slurp(d / "out.txt");
  EXPECT_EQ(augur(d, run + "/proc/augur_out"), 2);
  EXPECT_NE(slurp(d / "out.txt").find("cannot create the output folder"), std::string::npos) << slurp(d / "out.txt");
}

// A typo'd key is named, with the key it was likely meant to be.
TEST(Messages, ATypoIsNamedWithTheNearestKey) {
  const fs::path d = scratch("typo");
  std::string t = kSmall;
  t.replace(t.find("end_s: 0.004"), 12, "end_ss: 0.004");
  std::ofstream(d / "typo.yaml") << t;
  EXPECT_EQ(augur(d, "check " + (d / "typo.yaml").string()), 2);
  EXPECT_NE(slurp(d / "out.txt").find("typo.yaml:4: time.end_ss: unknown key; did you mean 'end_s'? (else time.end_s: expected a number (required)"),
            std::string::npos)
      << slurp(d / "out.txt");
  std::string u = kSmall;
  u.replace(u.find("rayleigh_fraction"), 17, "rayleigh_fractoin");
  std::ofstream(d / "typo2.yaml") << u;
  EXPECT_EQ(augur(d, "check " + (d / "typo2.yaml").string()), 2);
  EXPECT_NE(slurp(d / "out.txt").find("time.rayleigh_fractoin: unknown key; did you mean 'rayleigh_fraction'?"), std::string::npos) << slurp(d / "out.txt");
}

// "time..end_s", ".x" and "x." name nothing.
TEST(Messages, AnEmptyNameInASetKeyIsRefused) {
  const fs::path d = scratch("dots");
  std::ofstream(d / "small.yaml") << kSmall;
  for (const char* key : {"time..end_s=1", ".time.end_s=1", "time.end_s.=1"}) {
    EXPECT_EQ(augur(d, "check " + (d / "small.yaml").string() + " --set " + key), 2) << key;
    EXPECT_NE(slurp(d / "out.txt").find("an empty name in the key path"), std::string::npos) << key << ": " << slurp(d / "out.txt");
  }
}

// SIGTERM while the scenario loads and a burst of SIGINTs during a run: exit 130, not death by the signal.
TEST(Signals, WhileLoadingAndInBurstsTheExitIs130) {
  const fs::path d = scratch("signals");
  std::string t = kSmall;
  t.replace(t.find("end_s: 0.004"), 12, "end_s: 0.5");
  std::ofstream(d / "long.yaml") << t;
  // a SIGTERM and a burst of 50 SIGINTs a millisecond apart, from the moment the process can
  // catch them (before: nothing can) -- while it loads the scenario -- to well into the run
  for (int delay_ms : {0, 2, 20, 200}) {
    const std::string out = (d / ("burst" + std::to_string(delay_ms))).string();
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      execl(kAugur.c_str(), kAugur.c_str(), "run", (d / "long.yaml").c_str(), "--out", out.c_str(), "--threads", "1", "--quiet",
            nullptr);
      _exit(99);
    }
    for (int k = 0; k < 5000 && !catches_signals(pid); ++k) std::this_thread::sleep_for(std::chrono::microseconds(200));
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    for (int k = 0; k < 50; ++k) {
      kill(pid, k == 0 ? SIGTERM : SIGINT);
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    int st = 0;
    waitpid(pid, &st, 0);
    EXPECT_TRUE(WIFEXITED(st)) << "ended by signal " << (WIFSIGNALED(st) ? WTERMSIG(st) : 0) << " after " << delay_ms << " ms";
    if (WIFEXITED(st)) {
      EXPECT_EQ(WEXITSTATUS(st), 130) << delay_ms << " ms";
    }
  }
}

// augur check refuses what augur run refuses: a fill that does not fit, a fill or inlet outside the domain (item 9).
TEST(Check, RefusesWhatRunRefuses) {
  const fs::path d = scratch("check");
  std::string full = kSmall;
  full.replace(full.find("count: 300"), 10, "count: 30000");
  std::ofstream(d / "full.yaml") << full;
  EXPECT_EQ(augur(d, "check " + (d / "full.yaml").string()), 2);
  EXPECT_NE(slurp(d / "out.txt").find("full.yaml:13: fill[0]: fill 'bed': placed only"), std::string::npos) << slurp(d / "out.txt");
  EXPECT_EQ(augur(d, "run " + (d / "full.yaml").string() + " --quiet --out " + (d / "full").string()), 2);
  std::string inlet = kSmall + "inlets:\n  - {name: feed, region: {box: {lo_m: [0, 0, 0.05], hi_m: [0.02, 0.02, 0.06]}}, mass_rate_kg_s: 0.01,\n"
                               "     material: grains, size: {diameter_m: 0.002}}\n";
  std::ofstream(d / "inlet.yaml") << inlet;
  EXPECT_EQ(augur(d, "check " + (d / "inlet.yaml").string()), 2);
  EXPECT_NE(slurp(d / "out.txt").find("inlets[0].region: a mapping; expected a region inside the domain"), std::string::npos)
      << slurp(d / "out.txt");
  std::ofstream(d / "ok.yaml") << kSmall;
  EXPECT_EQ(augur(d, "check " + (d / "ok.yaml").string()), 0);
  EXPECT_NE(slurp(d / "out.txt").find("valid; the fills place 300 particles"), std::string::npos) << slurp(d / "out.txt");
}

// A sweep folder holds one sweep: a second sweep into it is refused unless it keeps (--reuse)
// or replaces (--overwrite) the first; --reuse runs again a case whose scenario file changed (items 1, 5).
TEST(OutputFolder, ASweepIsKeptOrReplacedNeverMixedIn) {
  const fs::path d = scratch("sweep");
  std::ofstream(d / "small.yaml") << kSmall;
  const std::string sweep = "sweep " + (d / "small.yaml").string() + " --vary seed=1,2 --jobs 2 --no-plots --out " + (d / "s").string();
  ASSERT_EQ(augur(d, sweep), 0) << slurp(d / "out.txt");
  EXPECT_EQ(augur(d, sweep), 2);
  EXPECT_NE(slurp(d / "out.txt").find("the folder holds an earlier sweep"), std::string::npos) << slurp(d / "out.txt");
  ASSERT_EQ(augur(d, sweep + " --reuse"), 0);
  EXPECT_NE(slurp(d / "out.txt").find("2/2 case_001: kept (--reuse)"), std::string::npos) << slurp(d / "out.txt");
  // the scenario file edited: its cases run again
  std::string edited = kSmall;
  edited.replace(edited.find("count: 300"), 10, "count: 200");
  std::ofstream(d / "small.yaml") << edited;
  ASSERT_EQ(augur(d, sweep + " --reuse"), 0);
  EXPECT_EQ(slurp(d / "out.txt").find("kept (--reuse)"), std::string::npos) << slurp(d / "out.txt");
  EXPECT_NE(slurp(d / "s" / "sweep.csv").find(",200,"), std::string::npos) << slurp(d / "s" / "sweep.csv");
  ASSERT_EQ(augur(d, sweep + " --overwrite"), 0) << slurp(d / "out.txt");
}

// Impossible nameplates are refused with the key at fault (item 12): efficiency x power factor of
// 1e-4, and 10 A for 15 W at 230 V.
TEST(Messages, AnImpossibleNameplateIsRefused) {
  const fs::path d = scratch("nameplate");
  const std::string dol = std::string(AUGUR_SOURCE_DIR) + "/scenarios/screw_startup_dol.yaml";
  EXPECT_EQ(augur(d, "check " + dol + " --set machine.drive.nameplate.efficiency=0.001 --set machine.drive.nameplate.power_factor=0.1"), 2);
  EXPECT_NE(slurp(d / "out.txt").find("machine.drive.nameplate.efficiency: '0.001'; expected a consistent nameplate"), std::string::npos)
      << slurp(d / "out.txt");
  EXPECT_NE(slurp(d / "out.txt").find("below 0.1"), std::string::npos) << slurp(d / "out.txt");
  EXPECT_EQ(augur(d, "check " + dol + " --set machine.drive.nameplate.rated_current_A=10 --set machine.drive.nameplate.power_factor=0.65"
                                      " --set machine.drive.nameplate.efficiency=0.55"),
            2);
  EXPECT_NE(slurp(d / "out.txt").find("machine.drive.nameplate.rated_current_A: '10'; expected a consistent nameplate"),
            std::string::npos)
      << slurp(d / "out.txt");
  EXPECT_EQ(augur(d, "check " + dol), 0) << slurp(d / "out.txt");
}
