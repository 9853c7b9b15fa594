// `augur bench threads`: threads on shared cores.
//
// A scenario (default: 0.6 s of scenarios/screw_startup_dol.yaml) run with 1
// and with N threads (default 2), first on the machine as it is, then with
// `--busy B` other processes (default 1) each keeping a core busy (a spinning
// child process pinned to a core, in a session of its own: the "other job"
// beside a run).  Each run goes through
// app::run_scenario (set-up, output included) in this process; the rounds
// alternate 1 and N threads, and the fastest of each counts.  The N-thread
// state hash must be the same with and without the busy processes (the
// results depend on the thread count only, not on scheduling), and N threads
// must not be slower than one.  Also printed: the default thread count
// (dem::free_cores) each condition gives.
#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "app/runner.hpp"
#include "app/scenario.hpp"
#include "bench/bench.hpp"
#include "bench/common.hpp"
#include "dem/team.hpp"

namespace augur::bench {

namespace {

struct Options {
  std::string scenario = std::string(AUGUR_SOURCE_DIR) + "/scenarios/screw_startup_dol.yaml";
  double end_s = 0.6;
  int threads = 2;
  int busy = 1;
  int repeat = 2;
  std::string out;
};

const char* kHelp =
    "usage: augur bench threads [options]\n"
    "\n"
    "Threads on shared cores: a scenario run with 1 and N threads, on the machine as it is and with B\n"
    "other processes each keeping a core busy; N threads must never be slower than one, and give the\n"
    "same state hash with and without the busy processes.\n"
    "\n"
    "options:\n"
    "  --scenario FILE   the scenario (scenarios/screw_startup_dol.yaml of the source tree)\n"
    "  --end S           simulated time (0.6 s)\n"
    "  --threads N       the multi-threaded runs' thread count (2)\n"
    "  --busy B          busy processes of the loaded runs (1; 0 skips them)\n"
    "  --repeat R        alternating rounds per condition; the fastest counts (2)\n"
    "  --out FILE.md     also write the tables as Markdown\n"
    "  --help            this text\n"
    "\n"
    "exit status: 0 more threads are not slower and the hashes agree; 3 the runs completed but one of\n"
    "those is missed (the verdict says which); 1 a run failed; 2 bad options.\n";

int parse(const std::vector<std::string>& args, Options& o) {
  ArgReader r(args, "augur bench threads");
  while (r.next()) {
    if (r.help()) return -1;
    bool ok = true;
    if (r.is("--scenario")) ok = r.text(o.scenario);
    else if (r.is("--end")) ok = r.positive(o.end_s);
    else if (r.is("--threads")) ok = r.integer(o.threads, 2);
    else if (r.is("--busy")) ok = r.integer(o.busy, 0);
    else if (r.is("--repeat")) ok = r.integer(o.repeat, 1);
    else if (r.is("--out")) ok = r.text(o.out);
    else return r.unknown();
    if (!ok) return 2;
  }
  return 0;
}

// Processes that each keep a core busy until stopped (and die with this
// process): the k-th pinned to the k-th last CPU of this process's set, each
// in a session of its own, as another job is (with the kernel's autogroup
// scheduling a child in this session would share this process's CPU share
// instead of competing with it as another job does).
class BusyCores {
 public:
  explicit BusyCores(int n) {
    cpu_set_t set;
    CPU_ZERO(&set);
    std::vector<int> cpus;
    if (sched_getaffinity(0, sizeof set, &set) == 0)
      for (int c = 0; c < CPU_SETSIZE; ++c)
        if (CPU_ISSET(c, &set)) cpus.push_back(c);
    for (int k = 0; k < n; ++k) {
      std::fflush(stdout);
      std::fflush(stderr);
      const pid_t pid = fork();
      if (pid == 0) {
        setsid();
        prctl(PR_SET_PDEATHSIG, SIGKILL);
        if (k < static_cast<int>(cpus.size())) {
          cpu_set_t one;
          CPU_ZERO(&one);
          CPU_SET(cpus[cpus.size() - 1 - static_cast<std::size_t>(k)], &one);
          sched_setaffinity(0, sizeof one, &one);
        }
        volatile unsigned long x = 0;
        for (;;) x = x + 1;
      }
      if (pid > 0) pids_.push_back(pid);
    }
  }
  ~BusyCores() {
    for (const pid_t p : pids_) kill(p, SIGKILL);
    for (const pid_t p : pids_) waitpid(p, nullptr, 0);
  }
  BusyCores(const BusyCores&) = delete;
  BusyCores& operator=(const BusyCores&) = delete;
  int count() const { return static_cast<int>(pids_.size()); }

 private:
  std::vector<pid_t> pids_;
};

struct Timed {
  double wall_s = 1e300, cpu_s = 1e300;
  std::int64_t steps = 0, particles = 0;
  std::string hash;
  bool same_hash = true;  // every round gave the same hash
};

Timed run_once(const app::Scenario& sc, int threads, const std::string& dir) {
  app::RunOptions opt;
  opt.out_dir = dir;
  opt.threads = threads;
  opt.progress = false;
  opt.checkpoint_interval_s = 0;
  opt.overwrite = true;  // the bench's scratch folder, one run after another
  const double c0 = cpu_seconds();
  const auto t0 = Clock::now();
  const app::Result res = app::run_cli(sc, opt);
  Timed t;
  t.wall_s = seconds_since(t0);
  t.cpu_s = cpu_seconds() - c0;
  const int rc = res.exit_code();
  if (rc != 0) throw std::runtime_error("the run failed (exit " + std::to_string(rc) + ")");
  t.steps = res.summary.step;
  t.particles = res.summary.particles;
  t.hash = res.summary.state_hash_hex();
  return t;
}

void keep_fastest(Timed& best, const Timed& t) {
  const bool first = best.hash.empty();
  const Timed b = best;
  best = t;
  best.wall_s = std::min(b.wall_s, t.wall_s);
  best.cpu_s = std::min(b.cpu_s, t.cpu_s);
  best.same_hash = first || (b.same_hash && b.hash == t.hash);
}

}  // namespace

int threads_command(const std::vector<std::string>& args) {
  Options o;
  const int pr = parse(args, o);
  if (pr == -1) {
    std::fputs(kHelp, stdout);
    return 0;
  }
  if (pr != 0) return 2;
  app::Scenario sc;
  try {
    sc = app::load_scenario(o.scenario, {"time.end_s=" + fmt("%.17g", o.end_s)});
  } catch (const std::exception& e) {
    std::fprintf(stderr, "augur bench threads: %s\n", e.what());
    return 2;
  }
  WorkDir dir("", "threads");
  if (!dir.ok()) {
    std::fprintf(stderr, "augur bench threads: cannot create a temporary folder\n");
    return 1;
  }
  std::ostringstream md;
  auto out = [&](const std::string& s) {
    std::fputs(s.c_str(), stdout);
    std::fflush(stdout);
    md << s;
  };
  out("## threads on shared cores: " + o.scenario + ", " + fmt("%.3g", o.end_s) + " s simulated, 1 and " +
      std::to_string(o.threads) + " threads, then with " + std::to_string(o.busy) + " busy process(es)\n\n" +
      machine_line() + "\n\n");
  out("| condition | threads | run time (s) | CPU time (s) | steps | particles at the end | state hash | load average before |\n"
      "|---|---:|---:|---:|---:|---:|---|---|\n");
  struct Row {
    std::string condition;
    int free = 0;
    Timed one, many;
  };
  std::vector<Row> rows;
  std::vector<int> conditions{0};
  if (o.busy > 0) conditions.push_back(o.busy);
  for (const int busy : conditions) {
    Row r;
    r.condition = busy == 0 ? "as it is" : std::to_string(busy) + " core(s) busy";
    std::string load0;
    try {
      BusyCores cores(busy);
      r.free = dem::free_cores(200);
      load0 = load_average();
      for (int rep = 0; rep < o.repeat; ++rep) {
        keep_fastest(r.one, run_once(sc, 1, dir.file("t1")));
        keep_fastest(r.many, run_once(sc, o.threads, dir.file("tn")));
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "augur bench threads: %s\n", e.what());
      return 1;
    }
    auto line = [&](int threads, const Timed& t) {
      out("| " + r.condition + " | " + std::to_string(threads) + " | " + fmt("%.3f", t.wall_s) + " | " +
          fmt("%.3f", t.cpu_s) + " | " + std::to_string(t.steps) + " | " + std::to_string(t.particles) + " | " + t.hash +
          (t.same_hash ? "" : " (DIFFERS between rounds)") + " | " + load0 + " |\n");
    };
    line(1, r.one);
    line(o.threads, r.many);
    rows.push_back(r);
  }
  out("\nfastest of " + std::to_string(o.repeat) + " alternating rounds per condition; load average after: " +
      load_average() + "\n\n| condition | default threads (free cores) | " + std::to_string(o.threads) +
      " threads / 1 thread, run time | verdict |\n|---|---:|---:|---|\n");
  int rc = 0;
  for (const Row& r : rows) {
    const double ratio = r.many.wall_s / r.one.wall_s;
    const bool ok = ratio <= 1.0;
    if (!ok || !r.one.same_hash || !r.many.same_hash) rc = 3;
    out("| " + r.condition + " | " + std::to_string(r.free) + " | " + fmt("%.2f", ratio) + " | " +
        (ok ? "not slower" : "SLOWER with more threads") + " |\n");
  }
  if (rows.size() == 2) {
    const bool same = rows[0].many.hash == rows[1].many.hash && rows[0].one.hash == rows[1].one.hash;
    if (!same) rc = 3;
    out(std::string("\nstate hashes ") + (same ? "the same" : "DIFFER") + " with and without the busy processes (" +
        std::to_string(o.threads) + " threads: " + rows[0].many.hash + " / " + rows[1].many.hash + ")\n");
  }
  if (!o.out.empty()) {
    std::ofstream f(o.out);
    f << md.str();
    if (!f) {
      std::fprintf(stderr, "augur bench threads: cannot write %s\n", o.out.c_str());
      return 1;
    }
  }
  return rc;
}

}  // namespace augur::bench
