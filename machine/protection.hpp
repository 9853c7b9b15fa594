// Motor protection: overcurrent (magnetic) trip and thermal I²t overload relay.  A trip
// latches: the drive then disconnects the supply (zero torque) until reset.
//
// Overcurrent: trips when I > k·I_N without a break for longer than delay_s (0: the first
//   step above; the start-up inrush of a DOL start is ~6–8 I_N, so k is typically 8–12).
// Thermal overload (IEC 60947-4-1 trip classes, I²t image of the winding temperature):
//   dθ/dt = I² − (p I_set)²  while heating (I > p I_set),
//   dθ/dt = −r·((p I_set)² − I²) while cooling, θ ≥ 0,
//   trip when θ ≥ C,  C = t_class·(7.2² − p²)·I_set²,
// so that from cold at 7.2 I_set the relay trips after t_class (the upper limit of the
// class: 10 A → 10 s, 10 → 10 s, 20 → 20 s, 30 → 30 s; the standard's lower limits are 2, 4,
// 6, 9 s).  Constant overload I from cold: t_trip = C/(I² − (p I_set)²).  p (pickup, default
// 1) = the current that never trips; 1.05 < p < 1.2 (e.g. 1.125) meets the standard's "no trip
// at 1.05 I_set in 2 h, trip at 1.2 I_set within 2 h".  r: cooling rate factor (default 1).
// Reference: IEC 60947-4-1:2018, 8.2.1.5.1 (trip classes, Table 3).
#pragma once

#include <limits>
#include <string>

namespace augur::machine {

struct OvercurrentTrip {
  bool enabled = false;
  double I_rated_A = 0;
  double multiple = 10;   // k
  double delay_s = 0;
};

struct ThermalOverload {
  bool enabled = false;
  double I_set_A = 0;     // setting (the motor's rated current)
  double trip_class_s = 10;  // t_class: trip time at 7.2 I_set from cold (10, 20, 30)
  double pickup = 1.0;    // p
  double cooling_factor = 1.0;  // r
};

struct Protection {
  OvercurrentTrip overcurrent;
  ThermalOverload thermal;
};

struct ProtectionState {
  double time_over_s = 0;     // continuous time above k I_N
  double i2t_A2s = 0;         // θ
  bool tripped = false;
  std::string reason;         // "overcurrent" / "thermal overload"
  double t_trip_s = std::numeric_limits<double>::quiet_NaN();
};

void validate(const Protection& p);  // throws DriveError
double thermal_capacity_A2s(const ThermalOverload& th);  // C
// Analytic trip time from cold for a constant current (infinity if it never trips).
double thermal_trip_time_s(const ThermalOverload& th, double I_A);
// Advance the relays over [t, t + dt] with current I (rms, line); latches a trip.
void protection_step(const Protection& p, ProtectionState& st, double I_A, double t_s, double dt_s);
void protection_reset(ProtectionState& st);  // manual reset (keeps the thermal image)

}  // namespace augur::machine
