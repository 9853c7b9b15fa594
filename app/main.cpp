// augur: the command-line tool.  Subcommands dispatch to small functions;
// each prints its own --help.  Exit codes: 0 ok, 1 failed run, 2 bad input,
// 130 interrupted (checkpoint written; continue with --resume).
#include <cstdio>
#include <cstring>
#include <numbers>
#include <exception>
#include <string>
#include <vector>

#include "app/runner.hpp"
#include "app/scenario.hpp"
#include "app/sweep.hpp"
#include "app/size.hpp"
#include "bench/bench.hpp"
#include "dem/team.hpp"
#include "dem/isa.hpp"
#include "geometry/mesh_command.hpp"

namespace {

using augur::app::kExitBadInput;
using augur::app::kExitFailed;
using augur::app::kExitOk;

const char* kMainHelp = R"(augur - coupled DEM / machine simulator for bulk-material handling

usage: augur <command> [options]

commands:
  run SCENARIO.yaml   run a scenario (augur run --help)
  bench settle        settle benchmark, Augur vs LAMMPS side by side (augur bench settle --help)
  bench screw         moving-mesh benchmark, Augur vs LIGGGHTS side by side (augur bench screw --help)
  bench perlite       the perlite screw conveyor (coupled drive), Augur vs LIGGGHTS (augur bench perlite --help)
  bench threads       1 and 2 threads with a core busy with another process (augur bench threads --help)
  check SCENARIO.yaml validate a scenario and print the derived time step, without running
  sweep SCENARIO.yaml run a parameter study, --vary KEY=a:b:step ... (augur sweep --help)
  size SCENARIO.yaml  size the drive motor and gearbox of a conveyor (augur size --help)
  mesh                generate screws and housings, inspect mesh and CAD files (augur mesh --help)
  version             print the version and the instruction-set path of the kernels

Exit codes: 0 success, 1 failed run, 2 bad input, 130 interrupted (a checkpoint was written).
Environment: AUGUR_ISA=baseline|avx2 lowers the kernels' instruction-set path (default: the best
this CPU supports, augur --version); every path gives bitwise-identical results.
)";

const char* kRunHelp = R"(usage: augur run SCENARIO.yaml [--out DIR] [--set key=value ...] [--threads N]
       augur run --resume DIR [--threads N]

Runs a scenario and writes DIR/run.h5 (snapshots, time series), DIR/run.xmf (open in
ParaView), DIR/series.csv, DIR/summary.json (layout: docs/output_schema.md).

options:
  --out DIR          output folder (default: runs/<scenario name>)
  --set key=value    replace a scenario value before validation, e.g. --set time.end_s=0.5
                     or --set materials[0].poisson_ratio=0.25 (repeatable)
  --threads N        threads of the step (default: the cores not busy with other processes,
                     sampled from /proc/stat at the start); same scenario, seed and thread
                     count give bitwise-identical results, however the threads are scheduled
  --resume DIR       continue an interrupted run from DIR/checkpoint.bin; the result equals
                     an uninterrupted run bitwise (with the same thread count)
  --checkpoint-every S  wall-clock seconds between safety checkpoints (default 600)
  --quiet            no progress line
  --help             this text

Ctrl-C or SIGTERM: the step in progress finishes, a checkpoint is written and every file is
closed valid; exit code 130.
)";

const char* kCheckHelp = R"(usage: augur check SCENARIO.yaml [--set key=value ...]

Validates the scenario (every key, value and mesh) and prints the time step with its
Rayleigh and Hertz bounds.  Exit code 0 if valid, 2 with a message naming file, line and key otherwise.
)";

const char* kBenchHelp = R"(usage: augur bench <case> [options]

cases:
  settle   4096 spheres settling in a closed box, Augur and LAMMPS in the same invocation,
           plus scaling with particle count and the 2-thread speed-up (augur bench settle --help)
  screw    a screw turning in a bed of 4000 spheres, Augur and LIGGGHTS in the same invocation;
           --coupling SCENARIO adds the drive-train coupling overhead (augur bench screw --help)
  perlite  the perlite screw conveyor (~10 000 spheres, coupled drive train, output) in Augur and in
           LIGGGHTS on the same case (augur bench perlite --help)
  threads  a scenario with 1 and 2 threads, as the machine is and with a core busy with another
           process: 2 threads must never be slower than one (augur bench threads --help)
)";

bool is_help(const std::string& a) { return a == "--help" || a == "-h" || a == "help"; }

struct BadArgs {
  std::string msg;
};

std::string value_of(const std::vector<std::string>& a, std::size_t& i) {
  if (i + 1 >= a.size()) throw BadArgs{a[i] + " needs a value"};
  return a[++i];
}

int parse_int(const std::string& opt, const std::string& v, int lo, int hi) {
  try {
    std::size_t used = 0;
    const int n = std::stoi(v, &used);
    if (used == v.size() && n >= lo && n <= hi) return n;
  } catch (const std::exception&) {
  }
  throw BadArgs{opt + " " + v + ": expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]"};
}

int cmd_run(const std::vector<std::string>& a) {
  std::string scenario, out, resume;
  std::vector<std::string> sets;
  augur::app::RunOptions opt;
  opt.threads = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (is_help(a[i])) {
      std::fputs(kRunHelp, stdout);
      return kExitOk;
    } else if (a[i] == "--out") {
      out = value_of(a, i);
      if (out.empty()) throw BadArgs{"--out '': expected a folder (leave --out out for runs/<scenario name>)"};
    } else if (a[i] == "--set") {
      sets.push_back(value_of(a, i));
    } else if (a[i] == "--threads") {
      opt.threads = parse_int("--threads", value_of(a, i), 1, 1024);
    } else if (a[i] == "--resume") {
      resume = value_of(a, i);
    } else if (a[i] == "--checkpoint-every") {
      opt.checkpoint_interval_s = parse_int("--checkpoint-every", value_of(a, i), 0, 1 << 30);
    } else if (a[i] == "--quiet") {
      opt.progress = false;
    } else if (a[i].rfind("--", 0) == 0) {
      throw BadArgs{"unknown option " + a[i] + " (see augur run --help)"};
    } else if (scenario.empty()) {
      scenario = a[i];
    } else {
      throw BadArgs{"one scenario file only (got " + scenario + " and " + a[i] + ")"};
    }
  }
  if (!resume.empty()) {
    if (!scenario.empty() || !sets.empty() || !out.empty())
      throw BadArgs{"--resume DIR continues the run in DIR with its saved scenario; give no scenario, --set or --out"};
    return augur::app::resume_run(resume, opt);
  }
  if (scenario.empty()) throw BadArgs{"give a scenario file: augur run SCENARIO.yaml (see augur run --help)"};
  const augur::app::Scenario sc = augur::app::load_scenario(scenario, sets);
  opt.out_dir = out.empty() ? "runs/" + sc.name : out;
  if (opt.threads <= 0) {
    opt.threads = augur::dem::free_cores();
    std::fprintf(stderr, "augur: %d thread(s), the cores free now (--threads N chooses)\n", opt.threads);
  }
  std::fprintf(stderr, "augur: %s: %zu fill(s), dt = %.4g s (bound %.4g s), %.4g s simulated -> %s\n", scenario.c_str(),
               sc.fills.size(), sc.model.dt_s, sc.step_bound.bound_s, sc.end_s, opt.out_dir.c_str());
  return augur::app::run_scenario(sc, opt);
}

int cmd_check(const std::vector<std::string>& a) {
  std::string scenario;
  std::vector<std::string> sets;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (is_help(a[i])) {
      std::fputs(kCheckHelp, stdout);
      return kExitOk;
    } else if (a[i] == "--set") {
      sets.push_back(value_of(a, i));
    } else if (a[i].rfind("--", 0) == 0) {
      throw BadArgs{"unknown option " + a[i] + " (see augur check --help)"};
    } else {
      scenario = a[i];
    }
  }
  if (scenario.empty()) throw BadArgs{"give a scenario file: augur check SCENARIO.yaml"};
  const augur::app::Scenario sc = augur::app::load_scenario(scenario, sets);
  const auto& b = sc.step_bound;
  std::printf("%s: valid\n  time step %.4g s = %.3f t_R; Rayleigh time t_R = %.4g s, Hertz contact time t_H = %.4g s at %.3g m/s\n"
              "  bound min(0.5 t_R, t_H/10) = %.4g s; %.0f steps for %.4g s\n",
              scenario.c_str(), sc.model.dt_s, sc.model.dt_s / b.rayleigh_time_s, b.rayleigh_time_s, b.contact_time_s,
              b.impact_speed_m_s, b.bound_s, std::ceil(sc.end_s / sc.model.dt_s), sc.end_s);
  if (std::isfinite(b.speed_limit_m_s))
    std::printf("  health: a wall surface or particle faster than %.3g m/s (t_H = 10 steps) x %.3g ends the run as failed\n",
                b.speed_limit_m_s, sc.health.max_speed_ratio);
  if (sc.machine) {
    const auto& ms = *sc.machine;
    std::printf("  machine: shaft '%s', J = %.4g kg m^2", ms.wall_name.c_str(), ms.train.screw_inertia_kg_m2);
    if (ms.shaft_mass_kg > 0)
      std::printf(" (from its mesh: %.4g kg at %.4g kg/m^3)", ms.shaft_mass_kg, ms.shaft_density_kg_m3);
    if (ms.train.coupling.compliant)
      std::printf("; torsional coupling, omega_c K dt = %.3g (limit 0.2)\n", ms.coupling_omega_dt);
    else
      std::printf("; rigid coupling\n");
  }
  if (sc.screw) {
    const augur::app::ScrewGeometry& g = sc.screw->geometry;
    std::printf("  screw (%s): outer diameter %.4g m, shaft %.4g m, pitch %.4g m, length %.4g m, incline %.3g deg; "
                "hold-up and fill level in the time series, CEMA / ISO 7119 estimates in summary.json\n",
                sc.screw->source.c_str(), g.outer_diameter_m, g.shaft_diameter_m, g.pitch_m, g.length_m,
                g.incline_rad * 180 / std::numbers::pi);
  }
  return kExitOk;
}

int cmd_bench(const std::vector<std::string>& a) {
  if (a.empty() || is_help(a[0])) {
    std::fputs(kBenchHelp, a.empty() ? stderr : stdout);
    return a.empty() ? kExitBadInput : kExitOk;
  }
  if (a[0] == "settle") return augur::bench::settle_command(std::vector<std::string>(a.begin() + 1, a.end()));
  if (a[0] == "screw") return augur::bench::screw_command(std::vector<std::string>(a.begin() + 1, a.end()));
  if (a[0] == "threads") return augur::bench::threads_command(std::vector<std::string>(a.begin() + 1, a.end()));
  if (a[0] == "perlite") return augur::bench::perlite_command(std::vector<std::string>(a.begin() + 1, a.end()));
  throw BadArgs{"unknown benchmark '" + a[0] + "' (see augur bench --help)"};
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) {
    std::fputs(kMainHelp, stderr);
    return kExitBadInput;
  }
  const std::string cmd = args[0];
  args.erase(args.begin());
  try {
    augur::isa::active();  // an AUGUR_ISA the CPU lacks or that is misspelt is bad input
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "augur: error: %s\n", e.what());
    return kExitBadInput;
  }
  try {
    if (is_help(cmd)) {
      std::fputs(kMainHelp, stdout);
      return kExitOk;
    }
    if (cmd == "version" || cmd == "--version") {
      std::printf("augur %s\nkernels: %s\n", AUGUR_VERSION, augur::isa::describe().c_str());
      return kExitOk;
    }
    if (cmd == "run") return cmd_run(args);
    if (cmd == "check") return cmd_check(args);
    if (cmd == "sweep") return augur::app::sweep_command(args);
    if (cmd == "bench") return cmd_bench(args);
    if (cmd == "size") return augur::app::size_command(args);
    if (cmd == "mesh") return augur::geometry::mesh_command(args);
    throw BadArgs{"unknown command '" + cmd + "' (see augur --help)"};
  } catch (const BadArgs& e) {
    std::fprintf(stderr, "augur: %s\n", e.msg.c_str());
    return kExitBadInput;
  } catch (const augur::app::ScenarioError& e) {
    std::fprintf(stderr, "augur: error: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "augur: run failed: %s\n", e.what());
    return kExitFailed;
  }
}
