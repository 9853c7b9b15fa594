// Starters of the induction motor: what the supply at the motor terminals is, at time t and
// rotor speed ω.  Quasi-static: the motor circuit is evaluated for that supply each step
// (induction_motor.hpp); switching transients are not modelled.
//
//   direct-on-line   V = V_line, f = f from t_on on (0 before).
//   star–delta       windings in star (Supply::star: torque and line current 1/3 of DOL at the
//                    same speed) from t_on until ω ≥ switch_speed or t − t_on ≥ switch_time,
//                    whichever first; then an optional open-transition dead time with V = 0;
//                    then delta, for good (the switch latches in StarterState).
//   VFD (V/f ramp)   f(t) = f_start + (f_target − f_start)·min(1, (t − t_on)/ramp_time);
//                    V(f) = V_boost + (V_base − V_boost)·f/f_base for f < f_base,
//                    V = V_base for f ≥ f_base (field weakening above base frequency).
//                    The boost compensates the stator-resistance drop that lowers the breakdown
//                    torque at low frequency (IR compensation).
// Reference: IEC 60947-4-1 (starter categories); B. K. Bose, Modern Power Electronics and AC
// Drives (2002), ch. 8 (open-loop V/f control with boost).
#pragma once

#include <limits>
#include <variant>

#include "machine/induction_motor.hpp"

namespace augur::machine {

struct DirectOnLine {
  double V_line_V = 400;
  double f_Hz = 50;
  double t_on_s = 0;
};

struct StarDelta {
  double V_line_V = 400;
  double f_Hz = 50;
  double t_on_s = 0;
  double switch_speed_rad_s = std::numeric_limits<double>::infinity();  // switch when reached ...
  double switch_time_s = std::numeric_limits<double>::infinity();       // ... or after this long in star
  double dead_time_s = 0;  // open transition: supply off for this long at the switch
};

struct VfdRamp {
  double V_base_V = 400;     // line voltage at and above base frequency
  double f_base_Hz = 50;
  double f_start_Hz = 0;     // frequency at t_on
  double f_target_Hz = 50;
  double ramp_time_s = 5;    // from f_start to f_target (0: step)
  double V_boost_V = 0;      // line voltage at 0 Hz (boost), falls linearly to V_base at f_base
  double t_on_s = 0;
};

using Starter = std::variant<DirectOnLine, StarDelta, VfdRamp>;

struct StarterState {
  bool switched = false;     // star–delta: switch-over has happened
  double t_switch_s = std::numeric_limits<double>::quiet_NaN();
};

void validate(const Starter& starter);  // throws DriveError
// The supply at time t for rotor speed ω; updates the star–delta latch.
Supply starter_supply(const Starter& starter, StarterState& state, double t_s, double omega_rad_s);
// V/f law alone (line voltage for a frequency).
double vfd_voltage_V(const VfdRamp& vfd, double f_Hz);
double vfd_frequency_Hz(const VfdRamp& vfd, double t_s);

}  // namespace augur::machine
