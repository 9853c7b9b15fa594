// augur calibrate TARGETS.yaml: a DEM material fitted to lab targets by running the lab's
// tests (app/lab.hpp) with changed parameters until every target is met.
//
// Each target names a lab test and its scenario, the value to reach with its tolerance, and
// the one parameter that mostly sets it (its key path and range): the bulk density the
// particle density, the angle of repose the particle friction, the outer friction the
// particle-wall friction.  Every adjusted parameter is applied to every test whose scenario
// has it (one material).  The next run is always of the first target not met in the file's
// order: a secant step on its own parameter (the bulk density's first step is proportional,
// rho_b = phi rho_p), or, for a target met at other values of a parameter its scenario has,
// the same run again.  The file format: augur calibrate --help; the figures: docs/validation/lab.md.
#pragma once

#include <string>
#include <vector>

namespace augur::app {

int calibrate_command(const std::vector<std::string>& args);

}  // namespace augur::app
