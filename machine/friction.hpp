// Bearing and seal friction on a rotating shaft: Coulomb + viscous, each switchable.
//
//   T_f = −[ (T_c0 + μ F d/2)·sgn_ε(ω) + b ω ]        (torque on the shaft, opposes ω)
//   P_f = −T_f ω ≥ 0 (dissipated)
// T_c0: load-independent Coulomb torque (seals, grease churning at rest); μ F d/2: the
// load-dependent part of the SKF simplified bearing model (μ constant friction coefficient,
// F bearing load, d bore diameter); b: viscous coefficient (lubricant drag, windage
// linearised).  sgn_ε(ω) = tanh(ω/ε) regularises the Coulomb term near ω = 0 so that an
// explicit integrator sees a smooth torque (below |ω| ~ ε it acts as a viscous term of slope
// T_c/ε; with ε → 0 the exact, discontinuous sign).  A shaft held by a load below T_c
// creeps at |ω| ≲ ε instead of sticking; choose ε well below the speeds of interest.
// Reference: SKF rolling bearings catalogue, "Friction: estimating the frictional moment"
// (M = 0.5 μ P d); regularised Coulomb friction as in Modelica.Mechanics.Rotational.
#pragma once

#include <string>

namespace augur::machine {

struct RotaryFriction {
  std::string name = "bearing";
  bool coulomb_on = true;
  double coulomb_torque_Nm = 0;       // T_c0
  double friction_coefficient = 0;    // μ (load-dependent part, with bore_diameter_m)
  double bore_diameter_m = 0;         // d
  bool viscous_on = true;
  double viscous_Nm_s_rad = 0;        // b
  double regularisation_speed_rad_s = 1e-3;  // ε (0: discontinuous sign)
};

void validate(const RotaryFriction& f);  // throws DriveError
// Torque on the shaft at speed ω with bearing load F (N; ignored without μ and d).
double friction_torque_Nm(const RotaryFriction& f, double omega_rad_s, double bearing_load_N = 0);
double friction_power_W(const RotaryFriction& f, double omega_rad_s, double bearing_load_N = 0);  // ≥ 0

}  // namespace augur::machine
