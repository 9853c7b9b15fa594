// augur lab: the perlite paper's lab tests run as scenarios (scenarios/lab/).
//
//   augur lab bulk-density SCENARIO   pour into the vessel of lab.bulk_density, strike off, weigh
//   augur lab repose SCENARIO         pour a heap on the base of lab.repose, fit its slope all around
//
// Each seed is a run of the case API (app/case.hpp) in DIR/seed_<seed>/; the
// measurement (lab/measure.hpp) is taken on its last state and the seeds give
// the uncertainty.  DIR gets lab.json, lab.csv (a row per seed), the profile or
// the fill as CSV and lab.png (scripts/plot_lab.py with /usr/bin/python3).
#pragma once

#include <string>
#include <vector>

namespace augur::app {

int lab_command(const std::vector<std::string>& args);

}  // namespace augur::app
