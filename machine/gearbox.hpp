// Gearbox (or belt / chain drive): speed ratio, load-dependent efficiency, inertias.
//
//   ω_out = ω_in/i,  i > 0 (a reversing stage is a sign convention of the mounting, not of i).
//   Massless mesh balance, T_in the torque on the input shaft (from the motor, positive along
//   ω_in), T_out the torque delivered to the load (positive along ω_out):
//       T_out/i = T_in − L·sgn_ε(ω_in),   L = T_0 + c·|T_drive|
//   T_drive is the torque of the driving side referred to the input: T_in when power flows in
//   → out, |T_out|/i when the load drives (overrunning).  The loss L always opposes the motion,
//   so P_out = P_in − L·sgn_ε(ω)·ω: the gearbox takes power whichever way it flows.  (Where the
//   driving side changes, T_in = 0, T_out jumps by i·c·T_0/(1 − c): none when T_0 = 0.)
//   c is set so that the efficiency equals η_rated at the rated output torque:
//       T_in,rated = T_out,rated/(i η_rated),  c = 1 − η_rated − T_0/T_in,rated  (must be ≥ 0)
//   η(T) = 1 − c − T_0/T_in: constant η_rated with T_0 = 0, falling at light load with T_0 > 0.
//   sgn_ε is the tanh regularisation of common.hpp (speed ε = regularisation_speed_rad_s).
//   Inertia reflected to the input: J_in + J_out/i².
// CEMA efficiencies (ANSI/CEMA 350, ../shared/reference/data/README.md): helical 0.95 / 0.94 /
// 0.93 for 1/2/3 stages; worm 0.90 (i ≤ 20), 0.70 (20 < i ≤ 60), 0.50 (60 < i ≤ 100); V-belt
// 0.94; roller chain 0.935 (0.93–0.94).
#pragma once

#include <string>

namespace augur::machine {

struct Gearbox {
  std::string name = "gearbox";
  double ratio = 1;                    // i = ω_in/ω_out
  bool losses_on = true;               // off: ideal (η = 1)
  double efficiency_rated = 1;         // at the rated output torque, power flowing in → out
  double rated_output_torque_Nm = 0;   // needed when no_load_loss_torque_Nm > 0
  double no_load_loss_torque_Nm = 0;   // T_0, at the input shaft
  double J_input_kg_m2 = 0;            // input side (pinion, input shaft)
  double J_output_kg_m2 = 0;           // output side (wheel, output shaft)
  double regularisation_speed_rad_s = 1e-3;  // input-shaft speed below which the loss fades linearly
};

struct GearboxFlow {
  double T_in_Nm = 0;
  double T_out_Nm = 0;
  double omega_in_rad_s = 0;
  double omega_out_rad_s = 0;
  double P_in_W = 0;    // T_in ω_in (motor → gearbox)
  double P_out_W = 0;   // T_out ω_out (gearbox → load)
  double P_loss_W = 0;  // P_in − P_out ≥ 0
};

void validate(const Gearbox& g);  // throws DriveError (ratio 0 or negative, ...)
double gearbox_load_coefficient(const Gearbox& g);  // c above
double gearbox_reflected_inertia_kg_m2(const Gearbox& g);  // J_in + J_out/i²
// Loss torque on the input shaft (opposes ω_in) for a driving-side torque T_drive (input-referred).
double gearbox_loss_torque_Nm(const Gearbox& g, double T_drive_in_Nm, double omega_in_rad_s);
// Quasi-static transmission given the motor-side torque ...
GearboxFlow gearbox_from_input(const Gearbox& g, double T_in_Nm, double omega_in_rad_s);
// ... or given the torque the load needs (T_out along ω_out; negative: the load drives).
GearboxFlow gearbox_from_output(const Gearbox& g, double T_out_Nm, double omega_in_rad_s);
// The same relation on one side of T_out = 0, as a line T_in = slope T_out + offset
// (motor_drives: T_out ω_in > 0).  Both slopes are > 0: T_in rises with T_out, with a step
// of the no-load loss where the driving side changes (a rigid coupling solves with it).
struct GearboxLine {
  double slope = 0, offset_Nm = 0;
};
GearboxLine gearbox_input_line(const Gearbox& g, bool motor_drives, double omega_in_rad_s);

// CEMA presets.
Gearbox gearbox_helical(double ratio, int stages, double rated_output_torque_Nm = 0);
int helical_stages_for_ratio(double ratio);  // typical: 1 up to 6.3, 2 up to 40, 3 up to 250
Gearbox gearbox_worm(double ratio, double rated_output_torque_Nm = 0);
Gearbox gearbox_v_belt(double ratio);
Gearbox gearbox_roller_chain(double ratio);

}  // namespace augur::machine
