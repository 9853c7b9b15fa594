// Induction motor from its nameplate: fit the T-circuit (induction_motor.hpp) so that it
// reproduces the nameplate figures.
//
// Unknowns (log-transformed, so they stay positive): Rs, Rr, X_l = Xls + Xlr (split by
// leakage_split, default 1/2 as in IEEE 112 for design-B/IEC-N motors), Xm, and the core-loss
// resistance R_fe only when two of {rated current, efficiency, power factor} are given (they
// fix the input power, hence the losses beyond copper).  Targets, each as a relative residual
// model/target − 1, at rated voltage and frequency and at the rated slip s_N = 1 − n_N/n_s:
//   T(s_N) = T_N = P_N/ω_N          (P_N is shaft power: friction and windage are the bearing parts)
//   max_s T = T_b = k_b T_N          (Thevenin breakdown, induction_breakdown)
//   T(1) = T_LR = k_LR T_N
//   I(s_N) = I_N, η(s_N) = η_N, cos φ(s_N) = cos φ_N      (those given)
//   I(1) = k_I I_N                   (optional)
// Solved by Levenberg–Marquardt with a forward-difference Jacobian from the Kloss / Thevenin
// start (Rs = Rr/2, X_l from T_b, s_b from the Kloss formula through (s_N, T_N)).
// If the single cage misses (typical of catalogue IEC N / NEMA B motors: T_LR/T_N near
// T_b/T_N at a small rated slip, I_LR/I_N ~ 7), and allow_deep_bar, the deep-bar rotor of
// induction_motor.hpp is fitted instead: unknowns Rr, X_l, Xm, α, then β if I_LR is given,
// then Rs if figures remain (else Rs = Rr), then R_fe if figures still remain; several starts
// (α, β ∈ {0.5, 2, 8}, Rr scaled 1, 0.5, 0.2), the best kept.  A fit whose largest residual
// exceeds `tolerance` is refused with the residual table (the figures are not those of any
// motor of this circuit family: check the ratios and the rated speed; small motors, under
// ~5 kW, with I_LR given often fail: leave I_LR out there).
// References: IEEE Std 112 (equivalent-circuit determination), IEC 60034-28 (parameters
// from nameplate data); Kloss formula T/T_b = 2/(s/s_b + s_b/s).
#pragma once

#include <string>
#include <vector>

#include "machine/induction_motor.hpp"

namespace augur::machine {

struct InductionNameplate {
  double P_rated_W = 0;            // rated shaft power
  double V_line_V = 0;             // rated line voltage
  double f_Hz = 0;
  int poles = 0;
  double n_rated_rpm = 0;          // rated speed
  double breakdown_torque_ratio = 0;    // T_b/T_N (> 1)
  double locked_rotor_torque_ratio = 0; // T_LR/T_N (< T_b/T_N)
  double I_rated_A = 0;            // 0: not given
  double efficiency = 0;           // 0: not given
  double power_factor = 0;         // 0: not given
  double locked_rotor_current_ratio = 0;  // I_LR/I_N, 0: not given
  double J_rotor_kg_m2 = 0;
  double leakage_split = 0.5;      // Xls/(Xls + Xlr)
  double tolerance = 1e-3;         // largest accepted relative residual
  bool allow_deep_bar = true;      // if the single cage fails, fit the deep-bar rotor (α > 0)
};

struct NameplateResidual {
  std::string figure;
  double target = 0;
  double fitted = 0;
};

struct NameplateFit {
  InductionMotorCircuit circuit;
  std::vector<NameplateResidual> residuals;
  double max_relative_residual = 0;
  int iterations = 0;
  bool deep_bar = false;           // the deep-bar circuit was needed (circuit.deep_bar_factor > 0)
};

void validate(const InductionNameplate& np);  // throws DriveError with the inconsistency
NameplateFit fit_induction_nameplate(const InductionNameplate& np);  // throws DriveError

}  // namespace augur::machine
