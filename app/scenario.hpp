// Scenario files: YAML in, a validated dem::Model plus run settings out.
//
// The format is documented in docs/scenario_format.md.  Every value is
// checked where it is read; the first problem raises ScenarioError whose
// message names the file, line, key, the value and what was expected:
//   settle.yaml:14: materials[0].poisson_ratio: 0.7; expected a number in (-1, 0.5)
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <optional>

#include "app/estimates.hpp"
#include "app/health.hpp"
#include "app/sensors.hpp"
#include "coupling/dem_shaft_exchange.hpp"
#include "dem/model.hpp"
#include "lab/measure.hpp"
#include "machine/drive.hpp"
#include "machine/shaft_train.hpp"

namespace augur::app {

class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Why the time step is what it is (reported to the user).
struct StepBound {
  double rayleigh_time_s = 0;   // t_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766), smallest particle
  double contact_time_s = 0;    // Hertz t_H = 2.87 (m*^2 / (R* E*^2 v))^(1/5) at the impact speed (Hooke: pi sqrt(m*/k))
  double impact_speed_m_s = 0;  // v used for t_H
  double bound_s = 0;           // largest accepted step: min(0.5 t_R, t_H / 10)
  // the relative speed at which t_H(v) = 10 dt for the chosen step (t_H ~ v^(-1/5); infinite for Hooke):
  // the health check of moving walls and particles (app/health.hpp)
  double speed_limit_m_s = 0;
};

// What turns the shaft: an ideal speed source, an induction motor (with its starter), a DC motor.
enum class DriveKind { speed, induction, dc };

// The driven shaft: which wall it is, its drive train and its drive.
struct MachineSpec {
  std::string wall_name;
  machine::ShaftTrainParams train;
  coupling::ShaftCouplingParams coupling;
  DriveKind drive = DriveKind::speed;
  double speed_rpm = 0;            // drive speed: screw speed reached after the ramp (rev/min)
  double ramp_s = 0;               // linear ramp from 0 (s)
  double start_s = 0;              // the drive starts (s)
  machine::DriveParams motor;      // induction and dc (machine/drive.hpp)
  double shaft_mass_kg = 0;        // computed from the wall's mesh and a density (0: inertia given)
  double shaft_density_kg_m3 = 0;  // the density used for it
  double coupling_omega_dt = 0;    // torsional mode x exchange interval, omega_c K dt (0: rigid)
};

// The driven screw (a machine whose shaft wall is a screw): hold-up sensor and hand estimates.
struct ScrewSpec {
  SweptCylinder swept;       // about the shaft axis, from the mesh's vertices
  ScrewGeometry geometry;    // D and L of the swept cylinder; d and pitch from the parameters or mesh inspection
  std::string source;        // "params" (type: screw) or "inspection" (a mesh file)
};

// One scalar parameter as the loader read it: every value a scenario can set, given or
// default (augur params, Case::param, Python's Case.params()).
struct ScenarioParam {
  std::string path;      // the key path, as for --set: "materials[0].friction", "machine.drive.rpm"
  std::string value;     // as read; the default when not given (vectors as [x, y, z])
  std::string unit;      // SI unit from the key's suffix ("m", "kg/m^3", "N m"; "1" for a ratio; "" when the key has none)
  std::string expected;  // what the loader accepts, in its own words (bounds, choices)
  bool given = false;    // in the file or an override (false: the default)
  int line = 0;          // line in the file (0: default or override)
};

// time.stop_at_rest: the run ends, completed, once the bed has come to rest: the particles'
// rms speed below rms_speed_m_s at every series row for hold_s, all of it after after_s.
struct RestCriterion {
  double rms_speed_m_s = 0;
  double hold_s = 0;
  double after_s = 0;
};

// lab.shear: the walls of the direct shear box and how its curve is read.
struct ShearLab {
  std::string plate, lid;  // wall names: the plate the sample is sheared over, the lid under load
  std::size_t plate_wall = 0;
  lab::ShearBox box;
  double load_N = 0;       // the lid's applied normal load
};

// The lab: section: the vessel or base a lab test measures (augur lab, app/lab.hpp).
struct LabSpec {
  std::optional<lab::Vessel> bulk_density;  // lab.bulk_density.vessel
  std::optional<lab::HeapBase> repose;      // lab.repose
  std::optional<ShearLab> shear;            // lab.shear
  int line = 0;                             // of the lab: key (0: none)
};

struct Scenario {
  std::string path;        // file as given (messages)
  std::string text;        // the YAML text after --set overrides (stored in the output)
  std::string name;
  std::uint64_t seed = 1;
  dem::Model model;
  std::vector<dem::Fill> fills;
  std::vector<int> fill_lines;        // source line of each fill (1-based), for insertion errors
  double end_s = 0;                   // simulated duration
  double steady_from_s = 0;           // steady-state window [steady_from_s, end_s] of the summary means (default end_s / 2)
  double snapshot_interval_s = 0;     // particle snapshots (0: first and last only)
  double series_interval_s = 0;       // time-series rows
  std::optional<RestCriterion> stop_at_rest;  // time.stop_at_rest: end once at rest (before end_s)
  StepBound step_bound;
  std::optional<MachineSpec> machine;  // a motor-driven shaft coupled to one wall
  std::vector<double> bulk_density_kg_m3;  // per material (default 0.6 x density_kg_m3)
  std::vector<double> load_cell_tau_s;     // per outlet: load-cell filter time constant
  std::optional<ScrewSpec> screw;          // with a machine turning a screw
  BulkMaterial estimates;                  // the estimates: section (with a screw)
  HealthLimits health;                     // the health: section: when a run has gone wrong
  std::vector<SensorSpec> sensors;         // the sensors: section (app/sensors.hpp)
  std::vector<int> sensor_lines;           // source line of each (messages)
  LabSpec lab;                             // the lab: section
  std::vector<ScenarioParam> params;       // every scalar the loader read, in reading order
};

// Reads and validates a scenario.  `overrides` are "key.path=value" strings
// (e.g. "time.end_s=0.5", "materials[0].friction=0.3") applied before validation.
Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides = {});
// Same from text (`path` only names the source in messages; mesh files resolve relative to its folder).
Scenario parse_scenario(const std::string& text, const std::string& path, const std::vector<std::string>& overrides = {});

// A key path whose list elements are named instead of numbered, turned into the numbered
// path the loader reads and `augur params` lists: an element of a list by its `name:`
// (materials[steel].density_kg_m3 -> materials[1].density_kg_m3, walls[screw].params.pitch_m),
// an interaction pair by its two materials in either order (interactions.pairs[grains,steel].friction).
// Numbered elements and keys without brackets come back as given.  `scenario_text` is the
// scenario's YAML; a name that no element has throws ScenarioError, naming the names there are.
std::string numbered_key_path(const std::string& scenario_text, const std::string& key);

// Location of fill k for messages ("file:line: fill[k]").
std::string fill_location(const Scenario& s, std::size_t k);

}  // namespace augur::app
