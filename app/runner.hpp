// Running a scenario from the command line: run() of app/case.hpp with the
// progress line and interruption (SIGINT / SIGTERM finish the step, checkpoint, close files).
//
// Files in the output folder (docs/output_schema.md):
//   scenario.yaml   the scenario as run (after --set overrides)
//   run.h5, run.xmf, series.csv   snapshots and time series (io/run_output.hpp)
//   summary.json    key figures of the run
//   checkpoint.bin, checkpoint.json   state to resume from (augur run --resume DIR)
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "app/case.hpp"
#include "app/scenario.hpp"

namespace augur::app {

// Exit codes of augur.
constexpr int kExitOk = 0;
constexpr int kExitFailed = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitInterrupted = 130;

struct RunOptions {
  std::string out_dir = "out";
  int threads = 1;
  bool progress = true;
  // stop as if interrupted after this many steps of this invocation (tests; -1: never)
  std::int64_t interrupt_after_steps = -1;
  // wall-clock seconds between safety checkpoints (0: only at the end or on interruption)
  double checkpoint_interval_s = 600;
  bool overwrite = false;  // replace the earlier run in out_dir (false: refuse a folder that is not empty)
};

// Runs a scenario from the start; returns an exit code.  Throws ScenarioError on bad input.
// A file shipped with Augur (assets/, scripts/): REL under the working directory when it
// exists there, else the source tree's copy.
std::string shipped_file(const std::string& rel);
// Runs the shipped plotting script `script_rel` (scripts/...) on `dir` with /usr/bin/python3; when
// it cannot, says on stderr (prefixed by `who`) what to run.  Plots never change an exit code.
void plot_folder(const std::string& script_rel, const std::string& dir, const char* who);

// h:mm:ss of a duration in seconds ("--:--" when not finite or negative): progress lines and ETAs
std::string clock_text(double s);

// The command-line shell over run() (app/case.hpp): SIGINT / SIGTERM stop the run with a
// checkpoint, and the progress line goes to stderr.
// on_snapshot: RunControl::on_snapshot (the lab measures the last state).
Result run_cli(const Scenario& sc, const RunOptions& opt, std::function<void(const dem::State&)> on_snapshot = {});
int run_scenario(const Scenario& sc, const RunOptions& opt);  // run_cli(...).exit_code()

// The fills placed as a run places them, without a step (augur check): what run refuses, check
// refuses, with the fill's file and line.
struct FillCheck {
  std::size_t particles = 0;
  double mass_kg = 0;
};
FillCheck place_fills(const Scenario& sc);
// Continues the run in dir from its checkpoint (threads default to the saved count when opt.threads <= 0).
int resume_run(const std::string& dir, RunOptions opt);

}  // namespace augur::app
