// augur lab: the perlite paper's lab tests run as scenarios (scenarios/lab/).
//
//   augur lab bulk-density SCENARIO   pour into the vessel of lab.bulk_density, strike off, weigh
//   augur lab repose SCENARIO         pour a heap on the base of lab.repose, fit its slope all around
//   augur lab shear SCENARIO          shear the sample of lab.shear over its plate: phi_z = F_S / F_N
//
// Each seed is a run of the case API (app/case.hpp) in DIR/seed_<seed>/; the
// measurement (lab/measure.hpp) is taken on its last state and the seeds give
// the uncertainty.  DIR gets lab.json, lab.csv (a row per seed), the fill, the
// profile or the shear curve as CSV and lab.png (scripts/plot_lab.py with /usr/bin/python3).
#pragma once

#include <cmath>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "app/case.hpp"
#include "app/runner.hpp"

namespace augur::app {

enum class LabTest { bulk_density, repose, shear };
// "bulk-density" (or bulk_density), "repose", "shear"; nullopt for any other name
std::optional<LabTest> lab_test_named(std::string_view name);
// Throws ScenarioError naming `file` and the lab: section the test needs when the scenario lacks it.
void need_lab_section(LabTest test, const Scenario& sc, const std::string& file);

struct LabOutcome {
  int exit = kExitOk;           // kExitOk when every seed completed (else the first failure's code)
  std::size_t seeds_done = 0;   // seeds measured
  double value = NAN;           // the test's figure, mean over the seeds: bulk density (kg/m^3), angle of repose
                                // (deg), outer friction at the peak
  double value_at = NAN;        // shear: the outer friction at lab.shear.at_displacement_m
};
// The test over `seeds` seeds (the scenario's seed, seed + 1, ...), each a run in out_dir/seed_<seed>/;
// writes out_dir's lab.json, lab.csv, its CSV and lab.png, and prints each seed's figures and the result.
LabOutcome run_lab(LabTest test, const Case& base, int seeds, RunOptions opt, const std::string& out_dir);

int lab_command(const std::vector<std::string>& args);

}  // namespace augur::app
