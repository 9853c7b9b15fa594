#include "machine/speed_source.hpp"

#include <cmath>

#include "machine/common.hpp"

namespace augur::machine {

void validate(const SpeedSource& s) {
  const char* part = "speed source";
  if (!std::isfinite(s.target_speed_rad_s))
    bad_drive_data(part, "target_speed_rad_s", s.target_speed_rad_s, "expected a finite speed");
  require_positive(part, "ramp_time_s", s.ramp_time_s, true);
  if (!std::isfinite(s.t_on_s)) bad_drive_data(part, "t_on_s", s.t_on_s, "expected a finite time");
  if (!(s.max_torque_Nm > 0)) bad_drive_data(part, "max_torque_Nm", s.max_torque_Nm, "expected > 0 (infinity: unbounded)");
}

double speed_source_speed_rad_s(const SpeedSource& s, double t_s) {
  const double t = t_s - s.t_on_s;
  if (t <= 0) return 0;
  if (t >= s.ramp_time_s) return s.target_speed_rad_s;
  return s.target_speed_rad_s * t / s.ramp_time_s;
}

double speed_source_angle_rad(const SpeedSource& s, double t_s) {
  const double t = t_s - s.t_on_s;
  if (t <= 0) return 0;
  if (t >= s.ramp_time_s) return s.target_speed_rad_s * (t - 0.5 * s.ramp_time_s);
  return 0.5 * s.target_speed_rad_s * t * t / s.ramp_time_s;
}

double speed_source_acceleration_rad_s2(const SpeedSource& s, double t_s) {
  const double t = t_s - s.t_on_s;
  if (t <= 0 || t >= s.ramp_time_s) return 0;
  return s.target_speed_rad_s / s.ramp_time_s;
}

}  // namespace augur::machine
