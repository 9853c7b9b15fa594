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
//
// Seal friction with a Stribeck breakaway (StribeckFriction):
//   T_f = −[ sgn_ε(ω)·(T_C + (T_S − T_C)·exp(−(ω/ω_S)²)) + b ω ]
// T_S: breakaway (static) torque, T_C ≤ T_S: Coulomb (sliding) torque, ω_S: Stribeck speed
// over which the friction falls from T_S to T_C; sgn_ε as above.  A shaft starts once the
// torque on it exceeds the largest friction of the creep branch (|ω| ≲ a few ε), the
// breakaway torque: T_S(1 − O((ε/ω_S)² ln²(ω_S/ε))) → T_S for ε ≪ ω_S.  Reference: B. Armstrong-Hélouvry,
// P. Dupont, C. Canudas de Wit, Automatica 30(7) (1994), the Gaussian Stribeck curve;
// H. Olsson et al., European J. Control 4 (1998).
//
// Fluid drag on a shaft (FluidDragLaw): T_f = −(c₁ ω + c₂ ω|ω|), a laminar (viscous film) and
// a turbulent (windage, stirred fluid) part; a free shaft of inertia J spins down as
// ω₀ exp(−c₁ t/J) (c₂ = 0) or ω₀/(1 + c₂ ω₀ t/J) (c₁ = 0).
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

struct StribeckFriction {
  double coulomb_torque_Nm = 0;              // T_C (sliding)
  double breakaway_torque_Nm = 0;            // T_S ≥ T_C (at rest)
  double stribeck_speed_rad_s = 0.1;         // ω_S
  double viscous_Nm_s_rad = 0;               // b
  double regularisation_speed_rad_s = 1e-3;  // ε (0: discontinuous sign)
};

void validate(const StribeckFriction& f, const std::string& part);  // throws DriveError
double stribeck_torque_Nm(const StribeckFriction& f, double omega_rad_s);  // on the shaft, opposes ω
// The steepest fall of T_f with ω (its largest −dT_f/dω, at ω = 0: T_S/ε + b): the step bound's slope.
double stribeck_max_slope_Nm_s_rad(const StribeckFriction& f);

struct FluidDragLaw {
  double linear_Nm_s_rad = 0;        // c₁
  double quadratic_Nm_s2_rad2 = 0;   // c₂
};

void validate(const FluidDragLaw& d, const std::string& part);  // throws DriveError
double drag_torque_Nm(const FluidDragLaw& d, double omega_rad_s);

}  // namespace augur::machine
