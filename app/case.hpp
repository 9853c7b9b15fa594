// The case API: a loaded scenario that can be copied and changed, run in-process.
//
//   Case c = Case::load("scenarios/perlite_screw.yaml");
//   c.set("machine.drive.rpm", "50");           // any scenario key path (augur params lists them)
//   RunControl rc;  rc.threads = 2;  rc.out_dir = "";   // "" : in memory only, no files
//   Result r = run(c, rc);
//   r.summary.machine->shaft_torque_Nm;  r.series["coupling_torque_Nm"];
//
// `augur run`, `sweep` and `size` and the Python module are shells over run();
// it installs no signal handler and has no global state: cancellation, progress
// and output rows are the caller's observers in RunControl.
#pragma once

#include <cstdint>
#include <cstdio>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "app/scenario.hpp"
#include "app/summary.hpp"

namespace augur::dem {
struct State;
}

namespace augur::app {

class Case {
 public:
  // A scenario file with "key.path=value" overrides (ScenarioError on bad input, naming file:line:key).
  static Case load(const std::string& path, std::vector<std::string> overrides = {});
  // The same from text (`path` names the source in messages; mesh files resolve relative to its folder).
  static Case parse(std::string text, std::string path, std::vector<std::string> overrides = {});
  // The scenario of a run folder, starting from that folder's checkpoint instead of its fills
  // (a settled fill, an interrupted run): run() with out_dir = the same folder continues it
  // (augur run --resume); another out_dir starts a new run there from the saved state.
  static Case from_checkpoint(const std::string& dir);

  const Scenario& scenario() const { return *sc_; }
  // Replaces the value at a key path (as --set; a default too) and validates the whole
  // scenario again; throws ScenarioError and leaves the case unchanged on bad input.
  // Aliases as for augur sweep: screw.rpm, screw.pitch_m.
  void set(const std::string& key, const std::string& value);
  // The value at a key path as the loader read it (given or default); throws ScenarioError if no such parameter.
  const ScenarioParam& param(const std::string& key) const;
  // the key path an alias stands for, with named list elements numbered (materials[steel] ->
  // materials[1]: numbered_key_path, app/scenario.hpp); other keys as given
  std::string resolve(const std::string& key) const;
  const std::vector<ScenarioParam>& params() const { return sc_->params; }
  const std::vector<std::string>& overrides() const { return overrides_; }
  // non-empty: the run folder whose checkpoint is the initial state
  const std::string& checkpoint_dir() const { return checkpoint_dir_; }

 private:
  std::string text_, path_;              // the file's text as given, before overrides
  std::vector<std::string> overrides_;
  std::shared_ptr<const Scenario> sc_;   // cases copy cheaply; set() makes a new one
  std::string checkpoint_dir_;
};

// What the progress observer sees.
struct Progress {
  double time_s = 0, end_s = 0;
  std::int64_t step = 0, total_steps = 0;
  double steps_per_s = 0, particle_steps_per_s = 0;
  std::size_t particles = 0;
  double eta_s = 0;
  bool last = false;  // the final call of the run
};

struct RunControl {
  std::string out_dir;  // the output folder (run.h5, series.csv, summary.json, checkpoints); "": in memory only
  int threads = 1;      // same case, seed and thread count: bitwise-identical results
  // called about every progress_interval_s of wall time and once at the end
  std::function<void(const Progress&)> on_progress;
  double progress_interval_s = 1.0;
  // called after every series row with the channel names and the row's values
  std::function<void(std::span<const std::string>, std::span<const double>)> on_row;
  // called at every snapshot (output.snapshot_interval_s, the first state and the last) with
  // the whole DEM state, in memory as in run.h5: measurements of the particles themselves
  std::function<void(const dem::State&)> on_snapshot;
  // polled after every step: true stops the run as interrupted (a checkpoint is written with out_dir)
  std::function<bool()> stop;
  std::int64_t interrupt_after_steps = -1;  // stop as if interrupted after this many steps (tests; -1: never)
  double checkpoint_interval_s = 600;       // wall-clock seconds between safety checkpoints (0: only at the end)
  // out_dir holds an earlier run: replace its files (false: refuse a folder that is not empty)
  bool overwrite = false;
  std::FILE* log = stderr;                  // warnings and the failure line; nullptr: silent
};

struct Result {
  Summary summary;
  Series series;
  RunStatus status() const { return summary.status; }
  int exit_code() const;  // 0 completed, 1 failed, 130 interrupted
};

// Runs a case in this process.  Throws ScenarioError on input the loader could not check
// (a fill that does not fit, a checkpoint of another scenario).
Result run(const Case& c, const RunControl& control);

}  // namespace augur::app
