#include "machine/torsional_coupling.hpp"

#include <algorithm>
#include <cmath>

#include "machine/common.hpp"

namespace augur::machine {

void validate(const TorsionalCoupling& c) {
  if (!c.compliant) return;
  require_positive("torsional coupling", "stiffness_Nm_rad", c.stiffness_Nm_rad);
  require_positive("torsional coupling", "damping_Nm_s_rad", c.damping_Nm_s_rad, true);
}

void validate(const TorqueLimiter& l) {
  if (l.kind == TorqueLimiterKind::none) return;
  const char* part = l.kind == TorqueLimiterKind::slip_clutch ? "slip clutch" : "shear pin";
  if (!(l.limit_Nm > 0) || !std::isfinite(l.limit_Nm))
    bad_drive_data(part, "limit_Nm", l.limit_Nm, "expected a finite torque > 0");
}

double coupling_torque_Nm(const TorsionalCoupling& c, const TorqueLimiter& l, TorqueLimiterState& st,
                          double dtheta, double domega) {
  if (st.broken) return 0;
  const double k = c.stiffness_Nm_rad;
  double T_spring = k * (dtheta - st.slip_angle_rad);
  const double T_damp = c.damping_Nm_s_rad * domega;
  st.slipping = false;
  if (l.kind == TorqueLimiterKind::slip_clutch) {
    if (std::abs(T_spring) > l.limit_Nm) {
      const double capped = std::copysign(l.limit_Nm, T_spring);
      const double new_slip = dtheta - capped / k;
      st.slipped_energy_J += l.limit_Nm * std::abs(new_slip - st.slip_angle_rad);
      st.slip_angle_rad = new_slip;
      T_spring = capped;
      st.slipping = true;
    }
    return std::clamp(T_spring + T_damp, -l.limit_Nm, l.limit_Nm);
  }
  const double T = T_spring + T_damp;
  if (l.kind == TorqueLimiterKind::shear_pin && std::abs(T) > l.limit_Nm) {
    st.broken = true;
    return 0;
  }
  return T;
}

double coupling_energy_J(const TorsionalCoupling& c, const TorqueLimiterState& st, double dtheta) {
  if (st.broken) return 0;
  const double d = dtheta - st.slip_angle_rad;
  return 0.5 * c.stiffness_Nm_rad * d * d;
}

double coupling_natural_frequency_rad_s(const TorsionalCoupling& c, double Ja, double Jb) {
  return std::sqrt(c.stiffness_Nm_rad * (1 / Ja + 1 / Jb));  // Ja = inf: a held side
}

double limit_rigid_torque_Nm(const TorqueLimiter& l, TorqueLimiterState& st, double T) {
  if (st.broken) return 0;
  st.slipping = false;
  switch (l.kind) {
    case TorqueLimiterKind::none: return T;
    case TorqueLimiterKind::slip_clutch:
      st.slipping = std::abs(T) > l.limit_Nm;
      return std::clamp(T, -l.limit_Nm, l.limit_Nm);
    case TorqueLimiterKind::shear_pin:
      if (std::abs(T) > l.limit_Nm) {
        st.broken = true;
        return 0;
      }
      return T;
  }
  return T;
}

}  // namespace augur::machine
