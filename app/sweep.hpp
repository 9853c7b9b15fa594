// `augur sweep`: a parameter study.  The cartesian product of the --vary
// values, each case the scenario with --set KEY=VALUE ... run in this process
// (one thread each, N at a time), then one table of the cases' Summary
// figures: DIR/sweep.csv and DIR/sweep.json, and the plots of
// scripts/plot_sweep.py (docs/scenario_format.md, "Parameter sweeps").
#pragma once

#include <string>
#include <vector>

namespace augur::app {

// One --vary argument: the key as given, the scenario key it resolves to, its values.
struct SweepAxis {
  std::string arg;                  // "screw.rpm=10:70:10" as given (messages)
  std::string key;                  // "screw.rpm" as given (table column)
  std::string resolved;             // "machine.drive.starter.shaft_rpm" (the --set key)
  std::vector<std::string> values;  // formatted numbers, in order
};

// "a:b:step" (a <= b, step > 0; a, a+step, ... up to b) or "v1,v2,..." -> the values
// as text for --set.  Throws ScenarioError naming `arg` on an empty range or an unparsable number.
std::vector<std::string> parse_sweep_values(const std::string& spec, const std::string& arg);

// Aliases of a scenario (YAML text): screw.rpm -> the driven shaft's target speed
// (machine.drive.rpm for the ideal speed source, machine.drive.starter.shaft_rpm for a VFD),
// screw.pitch_m -> walls[k].params.pitch_m of the driven wall.  Other keys are returned as given.
// Throws ScenarioError when an alias does not apply to the scenario.
std::string resolve_sweep_key(const std::string& scenario_text, const std::string& key, const std::string& arg);

// The command: augur sweep SCENARIO --vary KEY=SPEC [--vary ...] [--out DIR] [--jobs N] [--set k=v]
// [--no-plots].  The cases run in this process (app/case.hpp run()), `--jobs` at a time.  Returns an exit code.
int sweep_command(const std::vector<std::string>& args);

}  // namespace augur::app
