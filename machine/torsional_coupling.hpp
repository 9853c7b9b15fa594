// Torsional coupling between two shafts (motor side a, load side b) and the torque limiter
// that may sit in it.
//
// Coupling (spring–damper; off: rigid, the multibody joins the shafts):
//   Δθ = θ_a − θ_b − θ_slip,  Δω = ω_a − ω_b
//   T = k Δθ + c Δω   (torque passed from a to b: −T on a, +T on b)
//   E = ½ k Δθ²,  P_damp = c Δω² ≥ 0
//   two-inertia natural frequency ω_n = √(k (J_a + J_b)/(J_a J_b)); an explicit integrator
//   needs dt < 2/ω_n (symplectic Euler / velocity Verlet, undamped), less with damping.
// Torque limiter (switchable):
//   slip clutch  the spring part is capped at T_slip: when |k Δθ| > T_slip the slip angle
//                θ_slip absorbs the excess (elastic–perfectly-plastic, like a Coulomb spring),
//                and the transmitted torque is clamped to ±T_slip; dissipation T_slip·|dθ_slip/dt|.
//   shear pin    transmits normally until |T| > T_shear once, then 0 for good (broken).
// With a rigid coupling the limiter is a bound on the joint's constraint torque: clutch →
// the constraint may transmit at most T_slip (max impulse T_slip·dt per step); pin → the
// joint is removed once the constraint torque exceeds T_shear.
// Reference: Modelica.Mechanics.Rotational.Components.SpringDamper, ElastoBacklash; IEC
// 60034 / DIN 740 for flexible coupling stiffness figures (catalogue values).
#pragma once

#include <limits>

namespace augur::machine {

struct TorsionalCoupling {
  bool compliant = true;            // false: rigid (handled by the multibody)
  double stiffness_Nm_rad = 0;      // k
  double damping_Nm_s_rad = 0;      // c
};

enum class TorqueLimiterKind { none, slip_clutch, shear_pin };

struct TorqueLimiter {
  TorqueLimiterKind kind = TorqueLimiterKind::none;
  double limit_Nm = std::numeric_limits<double>::infinity();  // T_slip or T_shear
};

struct TorqueLimiterState {
  double slip_angle_rad = 0;       // θ_slip
  double slipped_energy_J = 0;     // dissipated by clutch slip so far
  bool broken = false;             // shear pin
  bool slipping = false;           // clutch slipping at the last evaluation

  template <class Archive>
  void visit(Archive& ar) {  // checkpoints (machine/state_numbers.hpp)
    ar("slip_angle_rad", slip_angle_rad);
    ar("slipped_energy_J", slipped_energy_J);
    ar("broken", broken);
    ar("slipping", slipping);
  }
};

void validate(const TorsionalCoupling& c);  // throws DriveError
void validate(const TorqueLimiter& l);
// Torque passed from side a to side b for the relative angle θ_a − θ_b and speed ω_a − ω_b;
// updates the limiter state (slip angle, broken pin).
double coupling_torque_Nm(const TorsionalCoupling& c, const TorqueLimiter& l, TorqueLimiterState& st,
                          double dtheta_rad, double domega_rad_s);
double coupling_energy_J(const TorsionalCoupling& c, const TorqueLimiterState& st, double dtheta_rad);
double coupling_natural_frequency_rad_s(const TorsionalCoupling& c, double J_a_kg_m2, double J_b_kg_m2);
// For a rigid coupling: the torque the limiter lets through when the joint must carry
// `constraint_torque` (clutch: clamped; pin: 0 once broken).  Updates st.
double limit_rigid_torque_Nm(const TorqueLimiter& l, TorqueLimiterState& st, double constraint_torque_Nm);

}  // namespace augur::machine
