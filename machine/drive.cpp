#include "machine/drive.hpp"

namespace augur::machine {

namespace {

void validate_motor(const SpeedSource& s) { validate(s); }
void validate_motor(const InductionDrive& d) {
  validate(d.motor);
  validate(d.starter);
}
void validate_motor(const DcMotor& m) { validate(m); }

double inertia_of(const SpeedSource&) { return 0; }
double inertia_of(const InductionDrive& d) { return d.motor.J_rotor_kg_m2; }
double inertia_of(const DcMotor& m) { return m.J_rotor_kg_m2; }

DriveOutput output_of(const SpeedSource& s, DriveState&, double t, double, double) {
  DriveOutput o;
  o.speed_prescribed = true;
  o.target_speed_rad_s = speed_source_speed_rad_s(s, t);
  o.target_angle_rad = speed_source_angle_rad(s, t);
  o.max_torque_Nm = s.max_torque_Nm;
  return o;
}

DriveOutput output_of(const InductionDrive& d, DriveState& st, double t, double, double omega) {
  DriveOutput o;
  Supply sup = starter_supply(d.starter, st.starter, t, omega);
  if (st.protection.tripped) sup.V_line_V = 0;
  const InductionOperatingPoint op = induction_operating_point(d.motor, sup, omega);
  o.torque_Nm = op.torque_Nm;
  o.current_A = op.current_A;
  o.voltage_V = sup.V_line_V;
  o.frequency_Hz = sup.f_Hz;
  o.star = sup.star;
  o.slip = op.slip;
  o.power_factor = op.power_factor;
  o.P_electrical_W = op.P_electrical_W;
  o.P_mechanical_W = op.P_mechanical_W;
  o.P_loss_W = op.P_stator_copper_W + op.P_rotor_copper_W + op.P_core_W;
  return o;
}

DriveOutput output_of(const DcMotor& m, DriveState& st, double t, double dt, double omega) {
  DriveOutput o;
  if (st.protection.tripped) {
    st.dc.current_A = 0;  // contactor open: no armature current
    return o;
  }
  const DcOperatingPoint op = dc_step(m, st.dc, t, dt, omega);
  o.torque_Nm = op.torque_Nm;
  o.current_A = op.current_A;
  o.voltage_V = op.voltage_V;
  o.P_electrical_W = op.P_electrical_W;
  o.P_mechanical_W = op.P_mechanical_W;
  o.P_loss_W = op.P_copper_W;
  o.magnetic_energy_J = op.magnetic_energy_J;
  return o;
}

}  // namespace

void validate(const DriveParams& p) {
  std::visit([](const auto& m) { validate_motor(m); }, p.motor);
  validate(p.protection);
}

double drive_rotor_inertia_kg_m2(const DriveParams& p) {
  return std::visit([](const auto& m) { return inertia_of(m); }, p.motor);
}

DriveOutput drive_step(const DriveParams& p, DriveState& st, double t_s, double dt_s, double omega_rad_s) {
  DriveOutput o = std::visit([&](const auto& m) { return output_of(m, st, t_s, dt_s, omega_rad_s); }, p.motor);
  o.tripped = st.protection.tripped;
  if (!o.speed_prescribed && !st.protection.tripped) protection_step(p.protection, st.protection, o.current_A, t_s, dt_s);
  return o;
}

}  // namespace augur::machine
