// Ideal speed source: the shaft follows a prescribed speed profile whatever the load (as
// codes that prescribe mesh rotation do); the coupling enforces it (a velocity constraint on
// the joint, or a prescribed angle), and the torque it needs is the measured result.
//
//   ω(t) = 0 before t_on; ω_target·(t − t_on)/t_ramp during the ramp; ω_target after.
//   θ(t) = ∫ω dt (analytic), α(t) = dω/dt.
// max_torque bounds the enforcing torque (the constraint's impulse per step / dt); infinite
// by default (a truly ideal source).
#pragma once

#include <limits>

namespace augur::machine {

struct SpeedSource {
  double target_speed_rad_s = 0;
  double ramp_time_s = 0;
  double t_on_s = 0;
  double max_torque_Nm = std::numeric_limits<double>::infinity();
};

void validate(const SpeedSource& s);  // throws DriveError
double speed_source_speed_rad_s(const SpeedSource& s, double t_s);
double speed_source_angle_rad(const SpeedSource& s, double t_s);
double speed_source_acceleration_rad_s2(const SpeedSource& s, double t_s);

}  // namespace augur::machine
