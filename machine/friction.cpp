#include "machine/friction.hpp"

#include <cmath>

#include "machine/common.hpp"

namespace augur::machine {

void validate(const RotaryFriction& f) {
  const std::string part = f.name.empty() ? "friction" : f.name;
  require_positive(part, "coulomb_torque_Nm", f.coulomb_torque_Nm, true);
  require_positive(part, "friction_coefficient", f.friction_coefficient, true);
  require_positive(part, "bore_diameter_m", f.bore_diameter_m, true);
  require_positive(part, "viscous_Nm_s_rad", f.viscous_Nm_s_rad, true);
  require_positive(part, "regularisation_speed_rad_s", f.regularisation_speed_rad_s, true);
  if (f.friction_coefficient > 0 && f.bore_diameter_m <= 0)
    bad_drive_data(part, "bore_diameter_m", f.bore_diameter_m, "needed (> 0) with a friction coefficient");
}

double friction_torque_Nm(const RotaryFriction& f, double omega, double load_N) {
  double T = 0;
  if (f.coulomb_on) {
    const double Tc = f.coulomb_torque_Nm + 0.5 * f.friction_coefficient * std::abs(load_N) * f.bore_diameter_m;
    T -= Tc * smooth_sign(omega, f.regularisation_speed_rad_s);
  }
  if (f.viscous_on) T -= f.viscous_Nm_s_rad * omega;
  return T;
}

double friction_power_W(const RotaryFriction& f, double omega, double load_N) {
  return -friction_torque_Nm(f, omega, load_N) * omega;
}

void validate(const StribeckFriction& f, const std::string& part) {
  require_positive(part, "coulomb_torque_Nm", f.coulomb_torque_Nm, true);
  require_positive(part, "breakaway_torque_Nm", f.breakaway_torque_Nm, true);
  if (f.breakaway_torque_Nm < f.coulomb_torque_Nm)
    bad_drive_data(part, "breakaway_torque_Nm", f.breakaway_torque_Nm, "expected a breakaway torque >= the Coulomb torque");
  require_positive(part, "stribeck_speed_rad_s", f.stribeck_speed_rad_s);
  require_positive(part, "viscous_Nm_s_rad", f.viscous_Nm_s_rad, true);
  require_positive(part, "regularisation_speed_rad_s", f.regularisation_speed_rad_s, true);
}

double stribeck_torque_Nm(const StribeckFriction& f, double omega) {
  const double x = omega / f.stribeck_speed_rad_s;
  const double level = f.coulomb_torque_Nm + (f.breakaway_torque_Nm - f.coulomb_torque_Nm) * std::exp(-x * x);
  return -(level * smooth_sign(omega, f.regularisation_speed_rad_s) + f.viscous_Nm_s_rad * omega);
}

double stribeck_max_slope_Nm_s_rad(const StribeckFriction& f) {
  const double coulomb = f.regularisation_speed_rad_s > 0 ? f.breakaway_torque_Nm / f.regularisation_speed_rad_s : 0.0;
  return coulomb + f.viscous_Nm_s_rad;
}

void validate(const FluidDragLaw& d, const std::string& part) {
  require_positive(part, "linear_Nm_s_rad", d.linear_Nm_s_rad, true);
  require_positive(part, "quadratic_Nm_s2_rad2", d.quadratic_Nm_s2_rad2, true);
  if (!(d.linear_Nm_s_rad > 0 || d.quadratic_Nm_s2_rad2 > 0))
    bad_drive_data(part, "linear_Nm_s_rad", d.linear_Nm_s_rad, "expected a linear or a quadratic coefficient > 0");
}

double drag_torque_Nm(const FluidDragLaw& d, double omega) {
  return -(d.linear_Nm_s_rad * omega + d.quadratic_Nm_s2_rad2 * omega * std::fabs(omega));
}

}  // namespace augur::machine
