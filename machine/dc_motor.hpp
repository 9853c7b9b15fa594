// Permanent-magnet (or separately excited, constant field) DC motor.
//
//   V = R_a i + L_a di/dt + k ω,   T = k i      (k = torque constant = back-emf constant, SI)
//   steady (L_a = 0 or settled): i = (V − k ω)/R_a
//   no-load speed ω_0 = V/k, stall torque T_s = k V/R_a, stall current V/R_a
//   P_el = V i = R_a i² + k i ω + d(½ L_a i²)/dt
// With L_a > 0 the current is integrated over a step with ω and V held (exact exponential
// update i ← i_∞ + (i − i_∞) e^{−R_a dt/L_a}, unconditionally stable); the torque of the step is
// the one at the start of the step.  Supply voltage: 0 before t_on, then V_a, reached linearly
// over ramp_time (soft start; 0: step).
// Reference: Fitzgerald, Kingsley, Umans, Electric Machinery, 6th ed., ch. 7.
#pragma once

namespace augur::machine {

struct DcMotor {
  double V_armature_V = 24;
  double R_armature_ohm = 1;
  double k_torque_Nm_A = 0.05;  // = back-emf constant in V s/rad
  double L_armature_H = 0;      // 0: algebraic current (no electrical dynamics)
  double J_rotor_kg_m2 = 0;
  double t_on_s = 0;
  double ramp_time_s = 0;
};

struct DcMotorState {
  double current_A = 0;  // used only with L_armature_H > 0
};

struct DcOperatingPoint {
  double voltage_V = 0;
  double back_emf_V = 0;
  double current_A = 0;
  double torque_Nm = 0;
  double P_electrical_W = 0;
  double P_copper_W = 0;
  double P_mechanical_W = 0;
  double magnetic_energy_J = 0;
};

void validate(const DcMotor& m);  // throws DriveError
double dc_voltage_V(const DcMotor& m, double t_s);
double dc_no_load_speed_rad_s(const DcMotor& m);
double dc_stall_torque_Nm(const DcMotor& m);
// Steady state at armature voltage V and speed ω.
DcOperatingPoint dc_steady(const DcMotor& m, double V, double omega_rad_s);
// One step: operating point at the start of [t, t+dt] (state current when L_a > 0), then the
// current advanced to t + dt.
DcOperatingPoint dc_step(const DcMotor& m, DcMotorState& state, double t_s, double dt_s, double omega_rad_s);

}  // namespace augur::machine
