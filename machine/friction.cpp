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

}  // namespace augur::machine
