#include "machine/dc_motor.hpp"

#include <algorithm>
#include <cmath>

#include "machine/common.hpp"

namespace augur::machine {

void validate(const DcMotor& m) {
  const char* part = "DC motor";
  require_positive(part, "V_armature_V", m.V_armature_V, true);
  require_positive(part, "R_armature_ohm", m.R_armature_ohm);
  require_positive(part, "k_torque_Nm_A", m.k_torque_Nm_A);
  require_positive(part, "L_armature_H", m.L_armature_H, true);
  require_positive(part, "J_rotor_kg_m2", m.J_rotor_kg_m2, true);
  require_positive(part, "ramp_time_s", m.ramp_time_s, true);
  if (!std::isfinite(m.t_on_s)) bad_drive_data(part, "t_on_s", m.t_on_s, "expected a finite time");
}

double dc_voltage_V(const DcMotor& m, double t_s) {
  if (t_s < m.t_on_s) return 0;
  if (m.ramp_time_s <= 0) return m.V_armature_V;
  return m.V_armature_V * std::min(1.0, (t_s - m.t_on_s) / m.ramp_time_s);
}

double dc_no_load_speed_rad_s(const DcMotor& m) { return m.V_armature_V / m.k_torque_Nm_A; }
double dc_stall_torque_Nm(const DcMotor& m) { return m.k_torque_Nm_A * m.V_armature_V / m.R_armature_ohm; }

namespace {
DcOperatingPoint point_at_current(const DcMotor& m, double V, double i, double omega) {
  DcOperatingPoint op;
  op.voltage_V = V;
  op.back_emf_V = m.k_torque_Nm_A * omega;
  op.current_A = i;
  op.torque_Nm = m.k_torque_Nm_A * i;
  op.P_electrical_W = V * i;
  op.P_copper_W = m.R_armature_ohm * i * i;
  op.P_mechanical_W = op.torque_Nm * omega;
  op.magnetic_energy_J = 0.5 * m.L_armature_H * i * i;
  return op;
}
}  // namespace

DcOperatingPoint dc_steady(const DcMotor& m, double V, double omega_rad_s) {
  return point_at_current(m, V, (V - m.k_torque_Nm_A * omega_rad_s) / m.R_armature_ohm, omega_rad_s);
}

DcOperatingPoint dc_step(const DcMotor& m, DcMotorState& state, double t_s, double dt_s, double omega_rad_s) {
  const double V = dc_voltage_V(m, t_s);
  if (m.L_armature_H <= 0) return dc_steady(m, V, omega_rad_s);
  const DcOperatingPoint op = point_at_current(m, V, state.current_A, omega_rad_s);
  const double i_inf = (V - m.k_torque_Nm_A * omega_rad_s) / m.R_armature_ohm;
  state.current_A = i_inf + (state.current_A - i_inf) * std::exp(-m.R_armature_ohm * dt_s / m.L_armature_H);
  return op;
}

}  // namespace augur::machine
