// augur size: the drive motor and gearbox a conveyor needs.
//
//   1. the steady case: the scenario with an ideal speed source at the target screw speed
//      (its fill is the full conveyor at the start, so the same run gives the breakaway);
//      from its series: the shaft (coupling) torque, mean and peak over the steady window
//      [end/2, end], and the breakaway torque (app/transient.hpp)
//   2. the selection (select_motor): the smallest catalogue motor, with a standard gear ratio,
//      that runs within its rating at the service factor and starts the full conveyor
//   3. the chosen motor's start-up: the scenario again, direct-on-line through that gearbox
//      (time to speed, current peak)
// Output: DIR/size.json, DIR/size.md, the two runs in DIR/steady and DIR/startup.
#pragma once

#include <string>
#include <vector>

namespace augur::app {

// One catalogue row (assets/iec_motors.csv; columns in assets/README.md).
struct CatalogueMotor {
  double power_kW = 0;
  int poles = 4;
  std::string frame;
  double voltage_V = 400, frequency_Hz = 50;
  double rated_speed_rpm = 0;
  double efficiency = 0, power_factor = 0, rated_current_A = 0;
  double locked_rotor_torque_ratio = 0;  // T_LR/T_N
  double pull_up_torque_ratio = 0;       // T_u/T_N: least torque between standstill and breakdown
  double breakdown_torque_ratio = 0;     // T_b/T_N
  double locked_rotor_current_ratio = 0; // I_LR/I_N
  double rotor_inertia_kg_m2 = 0;
  int line = 0;                          // source line (messages)
  double rated_torque_Nm() const;        // P/ω_N
};

// Reads and validates a catalogue; throws ScenarioError "file:line: column: value; expected ...".
std::vector<CatalogueMotor> read_motor_catalogue(const std::string& path);

// What the screw needs at its shaft (gearbox output).
struct SizeRequirements {
  double screw_speed_rpm = 0;
  double mean_torque_Nm = 0;       // steady window mean
  double peak_torque_Nm = 0;       // steady window peak
  double breakaway_torque_Nm = 0;  // full conveyor from rest
};

struct SizeRules {
  double service_factor = 1.15;    // SF · T_mean ≤ T_N · i η
  double start_margin = 1.3;       // min(T_LR, T_u) · i η ≥ margin · T_breakaway
  double breakdown_margin = 1.25;  // T_b · i η ≥ margin · T_peak
  double max_speed_error = 0.06;   // |screw speed at rated motor speed / target − 1| with the standard ratio
};

// Standard nominal gear ratios (R20 preferred numbers 1.25 … 250, helical gear units).
const std::vector<double>& standard_gear_ratios();
// The standard ratio nearest (in log) to `exact`; 0 if exact is outside the series by more than max_error.
double nearest_standard_ratio(double exact, double max_error);

struct SizeCandidate {
  const CatalogueMotor* motor = nullptr;
  double ratio = 0, gear_efficiency = 0;
  double screw_speed_rpm = 0;      // at rated motor speed
  double run_load_factor = 0;      // SF · T_mean / (T_N i η): ≤ 1 to pass
  double start_torque_ratio = 0;   // min(T_LR, T_u) i η / T_breakaway
  double breakdown_torque_ratio = 0;  // T_b i η / T_peak
  bool ok = false;
  std::string verdict;             // why it passes or fails
};

struct SizeChoice {
  bool found = false;
  SizeCandidate chosen;
  std::vector<SizeCandidate> considered;  // in catalogue order of trial, up to the chosen one
};

// Smallest power first; at equal power 4, 6, then 2 poles (4-pole motors are the usual
// conveyor drive), then catalogue order.  The gearbox is helical with the CEMA efficiency of
// its stage count (machine/gearbox.hpp).
SizeChoice select_motor(const std::vector<CatalogueMotor>& catalogue, const SizeRequirements& req, const SizeRules& rules);

// The command: augur size SCENARIO [options]; returns an exit code.
int size_command(const std::vector<std::string>& args);

}  // namespace augur::app
