// augur: the command-line tool.  Sub-commands are rows of one table (kCommands
// below: name, one line of help, function); each reads its options with
// app::Args (app/args.hpp) and prints its own --help.  Exit codes: 0 ok,
// 1 failed run, 2 bad input, 130 interrupted (checkpoint written; continue with --resume).
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <exception>
#include <optional>
#include <string>
#include <vector>

#include "app/args.hpp"
#include "app/runner.hpp"
#include "app/signals.hpp"
#include "app/scenario.hpp"
#include "app/sweep.hpp"
#include "app/size.hpp"
#include "app/lab.hpp"
#include "app/calibrate.hpp"
#include "io/run_output.hpp"
#include "bench/bench.hpp"
#include "dem/team.hpp"
#include "dem/isa.hpp"
#include "geometry/mesh_command.hpp"

namespace {

using augur::app::kExitBadInput;
using augur::app::kExitFailed;
using augur::app::kExitOk;

const char* kMainHead = R"(augur - coupled DEM / machine simulator for bulk-material handling

usage: augur <command> [options]

commands:
)";
const char* kMainTail = R"(
Exit codes: 0 success, 1 failed run, 2 bad input, 130 interrupted (a checkpoint was written).
Environment: AUGUR_ISA=baseline|avx2 lowers the kernels' instruction-set path (default: the best
this CPU supports, augur --version); every path gives bitwise-identical results.
)";

const char* kRunHelp = R"(usage: augur run SCENARIO.yaml [--out DIR] [--set key=value ...] [--threads N] [--overwrite]
       augur run --resume DIR [--threads N]

Runs a scenario and writes DIR/run.h5 (snapshots, time series), DIR/run.xmf (open in
ParaView), DIR/series.csv, DIR/summary.json (layout: docs/output_schema.md).

options:
  --out DIR          output folder (default: runs/<scenario name>)
  --set key=value    replace a scenario value before validation, e.g. --set time.end_s=0.5
                     or --set materials[0].poisson_ratio=0.25; a list element by its name too:
                     --set materials[grains].poisson_ratio=0.25 (repeatable)
  --threads N        threads of the step (default: the cores not busy with other processes,
                     sampled from /proc/stat at the start); same scenario, seed and thread
                     count give bitwise-identical results, however the threads are scheduled
  --resume DIR       continue an interrupted run from DIR/checkpoint.bin; the result equals
                     an uninterrupted run bitwise (with the same thread count)
  --checkpoint-every S  wall-clock seconds between safety checkpoints (default 600)
  --overwrite        DIR holds an earlier run: replace it (its files are removed first);
                     without it a folder that is not empty is refused.  One run at a time
                     writes a folder (DIR/.augur.lock): a second one is refused
  --quiet            no progress line
  --help             this text

Ctrl-C or SIGTERM: the step in progress finishes, a checkpoint is written and every file is
closed valid; exit code 130.
)";

const char* kCheckHelp = R"(usage: augur check SCENARIO.yaml [--set key=value ...]

Validates the scenario (every key, value and mesh) and prints the time step with its
Rayleigh and Hertz bounds.  Exit code 0 if valid, 2 with a message naming file, line and key otherwise.
)";

const char* kParamsHelp = R"(usage: augur params SCENARIO.yaml [--set key=value ...] [--json]

Lists every parameter of the scenario: its key path (as for --set, augur sweep --vary and
Python's Case[...]), value (given or default), SI unit, where the value comes from (file:line,
--set or default) and what the loader accepts.  Aliases: screw.rpm, screw.pitch_m (augur sweep --help).
  --json   one JSON array of {path, value, unit, given, line, expected}
)";

const char* kBenchHelp = R"(usage: augur bench <case> [options]

cases:
  settle   4096 spheres settling in a closed box, Augur and LAMMPS in the same invocation,
           plus scaling with particle count and the 2-thread speed-up (augur bench settle --help)
  screw    a screw turning in a bed of 4000 spheres, Augur and LIGGGHTS in the same invocation;
           --coupling SCENARIO adds the drive-train coupling overhead (augur bench screw --help)
  perlite  the perlite screw conveyor (~10 000 spheres, coupled drive train, output) in Augur and in
           LIGGGHTS on the same case (augur bench perlite --help)
  pour     a 1 dm3 measuring cylinder filled by pouring, Augur and LAMMPS from the very same pour
           (particles, places, velocities, insertion steps): bulk density and interior solid
           fraction over three seeds (augur bench pour --help)
  threads  a scenario with 1 and 2 threads, as the machine is and with a core busy with another
           process: 2 threads must never be slower than one (augur bench threads --help)
)";

using augur::app::Args;
using augur::app::ArgsError;

bool is_help(const std::string& a) { return a == "--help" || a == "-h" || a == "help"; }

int cmd_run(const std::vector<std::string>& args) {
  Args a(args, "augur run");
  if (a.help()) {
    std::fputs(kRunHelp, stdout);
    return kExitOk;
  }
  augur::app::RunOptions opt;
  const std::optional<std::string> out_arg = a.value("--out");
  const std::string out = out_arg.value_or("");
  if (out_arg && out.empty()) throw ArgsError("--out '': expected a folder (leave --out out for runs/<scenario name>)");
  const std::vector<std::string> sets = a.values("--set");
  opt.threads = a.integer("--threads", 0, 1, 1024);
  const std::string resume = a.value("--resume").value_or("");
  opt.checkpoint_interval_s = a.integer("--checkpoint-every", 600, 0, 1 << 30);
  opt.progress = !a.flag("--quiet");
  opt.overwrite = a.flag("--overwrite");
  const std::vector<std::string> files = a.positional(1);
  const std::string scenario = files.empty() ? "" : files[0];
  if (!resume.empty()) {
    if (!scenario.empty() || !sets.empty() || !out.empty())
      throw ArgsError("--resume DIR continues the run in DIR with its saved scenario; give no scenario, --set or --out");
    return augur::app::resume_run(resume, opt);
  }
  if (scenario.empty()) throw ArgsError("give a scenario file: augur run SCENARIO.yaml (see augur run --help)");
  const augur::app::Scenario sc = augur::app::load_scenario(scenario, sets);
  if (augur::app::stop_requested()) {  // a SIGINT or SIGTERM while the scenario (and its meshes) loaded
    std::fprintf(stderr, "augur: interrupted while loading %s; nothing was run\n", scenario.c_str());
    return augur::app::kExitInterrupted;
  }
  opt.out_dir = out.empty() ? "runs/" + sc.name : out;
  if (opt.threads <= 0) {
    opt.threads = augur::dem::free_cores();
    std::fprintf(stderr, "augur: %d thread(s), the cores free now (--threads N chooses)\n", opt.threads);
  }
  std::fprintf(stderr, "augur: %s: %zu fill(s), dt = %.4g s (bound %.4g s), %.4g s simulated -> %s\n", scenario.c_str(),
               sc.fills.size(), sc.model.dt_s, sc.step_bound.bound_s, sc.end_s, opt.out_dir.c_str());
  for (const augur::dem::Wall& w : sc.model.walls)  // walls have a side (docs/scenario_format.md)
    if (w.kind == augur::dem::Wall::Kind::mesh && w.mesh->closed() && w.mesh->enclosed_volume_m3() < 0)
      std::fprintf(stderr,
                   "augur: note: wall '%s' is a closed mesh whose normals point inward: a container, its particles "
                   "inside and all outside it solid (for a solid body, flip its normals in the CAD tool)\n",
                   w.name.c_str());
  return augur::app::run_scenario(sc, opt);
}

int cmd_check(const std::vector<std::string>& args) {
  Args a(args, "augur check");
  if (a.help()) {
    std::fputs(kCheckHelp, stdout);
    return kExitOk;
  }
  const std::vector<std::string> sets = a.values("--set");
  const std::vector<std::string> files = a.positional(1);
  const std::string scenario = files.empty() ? "" : files[0];
  if (scenario.empty()) throw ArgsError("give a scenario file: augur check SCENARIO.yaml");
  const augur::app::Scenario sc = augur::app::load_scenario(scenario, sets);
  const augur::app::FillCheck fills = augur::app::place_fills(sc);
  const auto& b = sc.step_bound;
  std::printf("%s: valid; the fills place %zu particles (%.4g kg)\n  time step %.4g s = %.3f t_R; Rayleigh time t_R = %.4g s, Hertz contact time t_H = %.4g s at %.3g m/s\n"
              "  bound min(0.5 t_R, t_H/10) = %.4g s; %.0f steps for %.4g s\n",
              scenario.c_str(), fills.particles, fills.mass_kg, sc.model.dt_s, sc.model.dt_s / b.rayleigh_time_s, b.rayleigh_time_s, b.contact_time_s,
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

int cmd_params(const std::vector<std::string>& args) {
  Args a(args, "augur params");
  if (a.help()) {
    std::fputs(kParamsHelp, stdout);
    return kExitOk;
  }
  const std::vector<std::string> sets = a.values("--set");
  const bool json = a.flag("--json");
  const std::vector<std::string> files = a.positional(1);
  const std::string scenario = files.empty() ? "" : files[0];
  if (scenario.empty()) throw ArgsError("give a scenario file: augur params SCENARIO.yaml");
  const augur::app::Scenario sc = augur::app::load_scenario(scenario, sets);
  using augur::io::JsonValue;
  JsonValue::Array rows;
  std::size_t w = 4;
  for (const auto& p : sc.params) w = std::max(w, p.path.size());
  if (!json) std::printf("%-*s  %-14s %-10s %-22s %s\n", static_cast<int>(w), "path", "value", "unit", "from", "accepts");
  for (const auto& p : sc.params) {
    const std::string from = !p.given ? "default" : p.line > 0 ? scenario + ":" + std::to_string(p.line) : "--set";
    if (json)
      rows.emplace_back(JsonValue::Object{{"path", p.path}, {"value", p.value}, {"unit", p.unit}, {"given", p.given},
                                          {"line", p.line}, {"expected", p.expected}});
    else
      std::printf("%-*s  %-14s %-10s %-22s %s\n", static_cast<int>(w), p.path.c_str(), p.value.c_str(),
                  p.unit.empty() ? "-" : p.unit.c_str(), from.c_str(), p.expected.c_str());
  }
  if (json) std::printf("%s\n", augur::io::to_json(JsonValue(rows)).c_str());
  return kExitOk;
}

int cmd_bench(const std::vector<std::string>& a) {
  if (a.empty() || is_help(a[0])) {
    std::fputs(kBenchHelp, a.empty() ? stderr : stdout);
    return a.empty() ? kExitBadInput : kExitOk;
  }
  if (a[0] == "settle") return augur::bench::settle_command(std::vector<std::string>(a.begin() + 1, a.end()));
  if (a[0] == "screw") return augur::bench::screw_command(std::vector<std::string>(a.begin() + 1, a.end()));
  if (a[0] == "pour") return augur::bench::pour_command(std::vector<std::string>(a.begin() + 1, a.end()));
  if (a[0] == "threads") return augur::bench::threads_command(std::vector<std::string>(a.begin() + 1, a.end()));
  if (a[0] == "perlite") return augur::bench::perlite_command(std::vector<std::string>(a.begin() + 1, a.end()));
  throw ArgsError("unknown benchmark '" + a[0] + "' (see augur bench --help)");
}

int cmd_version(const std::vector<std::string>&) {
  std::printf("augur %s\nkernels: %s\n", AUGUR_VERSION, augur::isa::describe().c_str());
  return kExitOk;
}

// The sub-commands: a new one is a function and a row here.
struct Command {
  const char* name;
  const char* help;  // one line for augur --help
  int (*run)(const std::vector<std::string>&);
};
constexpr Command kCommands[] = {
    {"run", "SCENARIO.yaml   run a scenario (augur run --help)", cmd_run},
    {"check", "SCENARIO.yaml validate a scenario and print the derived time step, without running", cmd_check},
    {"params", "SCENARIO.yaml list every parameter: key path, value, unit, source, bounds (augur params --help)", cmd_params},
    {"sweep", "SCENARIO.yaml run a parameter study, --vary KEY=a:b:step ... (augur sweep --help)", augur::app::sweep_command},
    {"size", "SCENARIO.yaml  size the drive motor and gearbox of a conveyor (augur size --help)", augur::app::size_command},
    {"lab", "TEST SCENARIO  the lab tests: bulk-density, repose, shear (augur lab --help)", augur::app::lab_command},
    {"calibrate", "TARGETS.yaml fit a material to lab targets by running the lab tests (augur calibrate --help)",
     augur::app::calibrate_command},
    {"bench", "<case>        benchmarks side by side with LAMMPS and LIGGGHTS: settle, screw, perlite, threads "
              "(augur bench --help)", cmd_bench},
    {"mesh", "              generate screws and housings, inspect mesh and CAD files (augur mesh --help)",
     augur::geometry::mesh_command},
    {"version", "           print the version and the instruction-set path of the kernels", cmd_version},
};

void main_help(std::FILE* to) {
  std::fputs(kMainHead, to);
  for (const Command& c : kCommands) std::fprintf(to, "  %s %s\n", c.name, c.help);
  std::fputs(kMainTail, to);
}

}  // namespace

int main(int argc, char** argv) {
  // SIGINT / SIGTERM only ask to stop, from the first instruction to the last (app/signals.hpp)
  augur::app::install_stop_signals();
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) {
    main_help(stderr);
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
      main_help(stdout);
      return kExitOk;
    }
    if (cmd == "--version") return cmd_version(args);
    for (const Command& c : kCommands)
      if (cmd == c.name) return c.run(args);
    throw ArgsError("unknown command '" + cmd + "' (see augur --help)");
  } catch (const ArgsError& e) {
    std::fprintf(stderr, "augur: %s\n", e.what());
    return kExitBadInput;
  } catch (const augur::app::ScenarioError& e) {
    std::fprintf(stderr, "augur: error: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "augur: run failed: %s\n", e.what());
    return kExitFailed;
  }
}
