// Three-phase induction motor: steady-state T-equivalent circuit, per phase, in the
// star equivalent of the motor's running connection.
//
//   U ── Rs ── jXls ──┬── jXlr ── Rr/s ──┐      U   = V_line/√3 (phase voltage of the star equivalent)
//                     │                  │      X   = 2π f L  (reactances scale with the supply frequency)
//                   jXm ∥ R_fe           │      s   = (ω_s − ω)/ω_s,  ω_s = 2π f/(poles/2)
//   ──────────────────┴──────────────────┘
//
//   Z_r = Rr/s + jXlr,  Z_m = (jXm ∥ R_fe),  Z = Rs + jXls + Z_m Z_r/(Z_m + Z_r)
//   I_s = U/Z,  I_r = I_s Z_m/(Z_m + Z_r),  E = I_r Z_r (air-gap voltage)
//   P_el = 3 Re(U I_s*),  P_cu,s = 3|I_s|² Rs,  P_fe = 3|E|²/R_fe,  P_ag = 3|I_r|² Rr/s
//   T = P_ag/ω_s,  P_cu,r = s P_ag,  P_mech = (1 − s) P_ag = T ω,  cos φ = P_el/(3|U||I_s|)
//   so P_el = P_cu,s + P_fe + P_cu,r + P_mech exactly, at every slip (motoring, generating
//   s < 0, plugging s > 1).  At s = 0 the rotor branch is open (T = 0).
//   Breakdown from the Thevenin equivalent seen by the rotor branch (exact for this circuit):
//   V_th = U Z_m/(Rs + jXls + Z_m),  Z_th = (Rs + jXls) Z_m/(Rs + jXls + Z_m),
//   s_b = Rr/|Z_th + jXlr|,  T_b = 3|V_th|²/(2 ω_s (Re Z_th + |Z_th + jXlr|)).
//   Deep-bar option (α or β > 0): current displacement in the rotor bars raises the rotor
//   resistance and lowers the rotor leakage inductance with the rotor frequency f_r = s f:
//     Rr(f_r) = Rr (1 + α x^q),  Llr(f_r) = Llr/(1 + β x^q),  x = |f_r|/f_rated,  q = 2 default
//   (a smooth stand-in for the double-cage / deep-bar rotor: at small slip Rr, Llr, at standstill
//   (1 + α) Rr and Llr/(1 + β); a VFD at low frequency keeps x small, as the real rotor does).
//   Needed for catalogue (IEC N / NEMA B) motors whose T_LR/T_N lies near T_b/T_N at a small
//   rated slip, or whose I_LR/I_N is large.  Breakdown is then found numerically (log scan +
//   golden section on (0, 1]).
//
// Quasi-static: the circuit is evaluated afresh for the supply and rotor speed of each time
// step (no flux or current transients; the electrical time constants, ~10–100 ms, are not
// resolved, so the DOL inrush torque pulsation and the star–delta switching spike are absent).
//
// Reference: A. E. Fitzgerald, C. Kingsley, S. Umans, Electric Machinery, 6th ed., ch. 6
// (equivalent circuit, Thevenin breakdown torque; deep-bar and double-cage rotors); parameter
// presets: Modelica Buildings library induction-machine records (from MATLAB presets),
// ../shared/reference/data/induction_motor_preset_*.csv, with Ls = Lls + Lm, Lr = Llr + Lm
// (this convention reproduces the computed characteristics there; Ls = Lls does not).
#pragma once

#include <limits>

namespace augur::machine {

struct InductionMotorCircuit {
  int poles = 4;
  double f_rated_Hz = 50;          // frequency at which the nameplate figures hold (base frequency)
  double V_line_rated_V = 400;     // rated line voltage (running connection)
  double P_rated_W = 0;            // rated shaft power (0: unknown; used for rated characteristics)
  double Rs_ohm = 0;               // stator resistance per phase
  double Rr_ohm = 0;               // rotor resistance per phase, referred to the stator
  double Lls_H = 0;                // stator leakage inductance
  double Llr_H = 0;                // rotor leakage inductance (referred)
  double Lm_H = 0;                 // magnetising inductance
  double R_fe_ohm = std::numeric_limits<double>::infinity();  // core-loss resistance ∥ Lm (inf: off)
  double deep_bar_factor = 0;      // α: Rr(f_r) = Rr (1 + α (|f_r|/f_rated)^q), f_r = s f (0: single cage)
  double deep_bar_reactance_factor = 0;  // β: Llr(f_r) = Llr/(1 + β (|f_r|/f_rated)^q)
  double deep_bar_exponent = 2;    // q
  double J_rotor_kg_m2 = 0;        // rotor inertia (for the multibody; not used by the circuit)
};

// From the Modelica Buildings / MATLAB record: total inductances Ls = Lls + Lm, Lr = Llr + Lm.
InductionMotorCircuit circuit_from_total_inductances(int poles, double J_kg_m2, double Ls_H, double Lr_H,
                                                     double Lm_H, double Rs_ohm, double Rr_ohm, double f_Hz,
                                                     double V_line_V, double P_rated_W = 0);

// Three-phase supply at the motor terminals.  star = true: windings that run in delta are
// connected in star (star–delta start).  Each winding then sees V_line/√3 instead of V_line,
// so the star-equivalent circuit is fed with U = V_line/3 (= (V_line/√3)/√3) and the line
// current (= winding current in star) is the circuit's current /√3: torque, line current and
// powers are all 1/3 of those in delta at the same line voltage.
struct Supply {
  double V_line_V = 0;
  double f_Hz = 0;
  bool star = false;
};

struct InductionOperatingPoint {
  double slip = 0;
  double omega_rad_s = 0;          // rotor speed
  double omega_sync_rad_s = 0;     // synchronous speed of the supply
  double torque_Nm = 0;            // electromagnetic torque on the rotor (positive: driving)
  double current_A = 0;            // line current (rms)
  double rotor_current_A = 0;      // referred rotor current (rms, star equivalent)
  double power_factor = 0;         // cos φ = P_el/(√3 V I) (negative when generating)
  double P_electrical_W = 0;       // active power drawn from the supply
  double Q_reactive_var = 0;       // reactive power drawn
  double P_airgap_W = 0;
  double P_mechanical_W = 0;       // T ω
  double P_stator_copper_W = 0;
  double P_rotor_copper_W = 0;
  double P_core_W = 0;
  double efficiency = 0;           // P_mech/P_el when motoring, else 0
};

double synchronous_speed_rad_s(const InductionMotorCircuit& m, double f_Hz);
void validate(const InductionMotorCircuit& m);  // throws DriveError

// Operating point at rotor speed omega for the given supply.  V = 0 or f = 0: all zero.
InductionOperatingPoint induction_operating_point(const InductionMotorCircuit& m, const Supply& supply,
                                                  double omega_rad_s);
// Same, at a given slip (ω = (1 − s) ω_s).
InductionOperatingPoint induction_at_slip(const InductionMotorCircuit& m, const Supply& supply, double slip);

struct Breakdown {
  double slip = 0;
  double torque_Nm = 0;
};
Breakdown induction_breakdown(const InductionMotorCircuit& m, const Supply& supply);
// Rotor resistance and leakage inductance at rotor frequency f_r = s f (deep-bar current
// displacement; Rr and Llr when α = β = 0).
double rotor_resistance_ohm(const InductionMotorCircuit& m, double f_rotor_Hz);
double rotor_leakage_inductance_H(const InductionMotorCircuit& m, double f_rotor_Hz);

// The usual figures at rated voltage and frequency; rated slip is where the shaft power
// T ω equals P_rated (no friction and windage in the circuit: those are the bearing parts).
struct InductionCharacteristics {
  double sync_speed_rpm = 0;
  double rated_slip = 0;
  double rated_speed_rpm = 0;
  double rated_torque_Nm = 0;
  double rated_current_A = 0;
  double rated_power_factor = 0;
  double rated_efficiency = 0;
  double locked_rotor_torque_Nm = 0;
  double locked_rotor_current_A = 0;
  double breakdown_torque_Nm = 0;
  double breakdown_slip = 0;
};
InductionCharacteristics induction_characteristics(const InductionMotorCircuit& m);

Supply rated_supply(const InductionMotorCircuit& m);

}  // namespace augur::machine
