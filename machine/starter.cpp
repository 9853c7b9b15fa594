#include "machine/starter.hpp"

#include <algorithm>
#include <cmath>

#include "machine/common.hpp"

namespace augur::machine {

namespace {

void validate_one(const DirectOnLine& s) {
  require_positive("direct-on-line starter", "V_line_V", s.V_line_V);
  require_positive("direct-on-line starter", "f_Hz", s.f_Hz);
  if (!std::isfinite(s.t_on_s)) bad_drive_data("direct-on-line starter", "t_on_s", s.t_on_s, "expected a finite time");
}

void validate_one(const StarDelta& s) {
  const char* part = "star-delta starter";
  require_positive(part, "V_line_V", s.V_line_V);
  require_positive(part, "f_Hz", s.f_Hz);
  if (!std::isfinite(s.t_on_s)) bad_drive_data(part, "t_on_s", s.t_on_s, "expected a finite time");
  if (!(s.switch_speed_rad_s > 0)) bad_drive_data(part, "switch_speed_rad_s", s.switch_speed_rad_s, "expected > 0");
  if (!(s.switch_time_s > 0)) bad_drive_data(part, "switch_time_s", s.switch_time_s, "expected > 0");
  if (std::isinf(s.switch_speed_rad_s) && std::isinf(s.switch_time_s))
    bad_drive_data(part, "switch_time_s", s.switch_time_s,
                   "give a switch-over speed or time (the motor would stay in star)");
  require_positive(part, "dead_time_s", s.dead_time_s, true);
}

void validate_one(const VfdRamp& s) {
  const char* part = "VFD";
  require_positive(part, "V_base_V", s.V_base_V);
  require_positive(part, "f_base_Hz", s.f_base_Hz);
  require_positive(part, "f_start_Hz", s.f_start_Hz, true);
  require_positive(part, "f_target_Hz", s.f_target_Hz);
  require_positive(part, "ramp_time_s", s.ramp_time_s, true);
  require_positive(part, "V_boost_V", s.V_boost_V, true);
  if (s.V_boost_V >= s.V_base_V)
    bad_drive_data(part, "V_boost_V", s.V_boost_V, "expected below V_base_V (typically 0-5 % of it)");
  if (!std::isfinite(s.t_on_s)) bad_drive_data(part, "t_on_s", s.t_on_s, "expected a finite time");
}

Supply supply_of(const DirectOnLine& s, StarterState&, double t, double) {
  if (t < s.t_on_s) return {};
  return {s.V_line_V, s.f_Hz, false};
}

Supply supply_of(const StarDelta& s, StarterState& st, double t, double omega) {
  if (t < s.t_on_s) return {};
  if (!st.switched && (omega >= s.switch_speed_rad_s || t - s.t_on_s >= s.switch_time_s)) {
    st.switched = true;
    st.t_switch_s = t;
  }
  if (!st.switched) return {s.V_line_V, s.f_Hz, true};
  if (t < st.t_switch_s + s.dead_time_s) return {0, s.f_Hz, false};
  return {s.V_line_V, s.f_Hz, false};
}

Supply supply_of(const VfdRamp& s, StarterState&, double t, double) {
  if (t < s.t_on_s) return {};
  const double f = vfd_frequency_Hz(s, t);
  return {vfd_voltage_V(s, f), f, false};
}

}  // namespace

void validate(const Starter& starter) {
  std::visit([](const auto& s) { validate_one(s); }, starter);
}

Supply starter_supply(const Starter& starter, StarterState& state, double t_s, double omega_rad_s) {
  return std::visit([&](const auto& s) { return supply_of(s, state, t_s, omega_rad_s); }, starter);
}

double vfd_voltage_V(const VfdRamp& vfd, double f_Hz) {
  if (f_Hz <= 0) return 0;
  if (f_Hz >= vfd.f_base_Hz) return vfd.V_base_V;
  return vfd.V_boost_V + (vfd.V_base_V - vfd.V_boost_V) * f_Hz / vfd.f_base_Hz;
}

double vfd_frequency_Hz(const VfdRamp& vfd, double t_s) {
  if (t_s < vfd.t_on_s) return 0;
  const double x = vfd.ramp_time_s > 0 ? std::min(1.0, (t_s - vfd.t_on_s) / vfd.ramp_time_s) : 1.0;
  return vfd.f_start_Hz + (vfd.f_target_Hz - vfd.f_start_Hz) * x;
}

}  // namespace augur::machine
