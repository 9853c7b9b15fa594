// The auger's drive train as a Bullet multibody (btMultiBodyDynamicsWorld,
// double precision).  Bullet stays behind this header.
//
//   base (housing, fixed)
//    ├─ link 0: motor rotor, revolute   (rotor + gearbox inertia reflected to the motor side)
//    └─ link 1: screw shaft, revolute   (the DEM's moving mesh)
//
// The gearbox output turns at theta_r / N; a torsional coupling joins it to
// the screw:  T_c = k (theta_r / N - theta_s) + c (omega_r / N - omega_s).
// Joint torques each step (every part separately switchable):
//   rotor:  T_motor - T_in(T_c) + friction(omega_r)
//   screw:  T_c + T_load(DEM) + friction(omega_s)
// T_in is the gearbox input torque that delivers T_c at its output with its
// load-dependent losses (machine/gearbox.hpp); friction is bearing and seal
// friction (machine/friction.hpp); T_c passes a torque limiter (slip clutch
// or shear pin, machine/torsional_coupling.hpp).
// Parts (ShaftTrainParams::parts, machine/parts.hpp): each adds its torque on
// the rotor and/or the screw to those above (evaluated at the start of the
// step, like the friction) and books its own loss; a gear backlash opens a
// dead band in the transmission (compliant: the spring and damper act beyond
// it; rigid: free shafts inside it, a plastic impact at its end).  No parts:
// the train as without them, bitwise.
// Rigid coupling (coupling.compliant = false): no torsional mode.  The joint is
// the constraint omega_r = N omega_s; each step T_c is solved exactly from both
// shafts' equations with the load-dependent gearbox loss (piecewise linear in
// T_c), which is the rotor's inertia reflected onto the screw, J_s + N^2 J_r,
// with every torque, loss and speed still shaft by shaft.  A slip clutch lets
// the shafts part at T_slip (Coulomb slip) until their speeds meet again (then
// a momentum-conserving grip); a shear pin frees them for good.
// Bullet advances with explicit fixed steps (stepSimulation(dt, 0, dt): no
// hidden sub-steps), the joint-speed clamp lifted and link damping off.
// Bullet's multibody integrator is semi-implicit Euler, stable for the
// coupling while omega_c dt < 2, omega_c = sqrt(k (1/J_s + 1/(N^2 J_r)));
// ShaftTrain::max_step_s() reports 0.1 / omega_c (rigid: no such bound), or less
// where the regularised Coulomb friction (slope T_c / eps) would make the step unstable.
#pragma once

#include <memory>
#include <vector>

#include "machine/friction.hpp"
#include "machine/gearbox.hpp"
#include "machine/parts.hpp"
#include "machine/torsional_coupling.hpp"

namespace augur::machine {

struct ShaftTrainParams {
  double rotor_inertia_kg_m2 = 0.0131;   // motor rotor (the gearbox's reflected inertia is added)
  double screw_inertia_kg_m2 = 1.0;      // screw about its axis
  Gearbox gear;                          // ratio = motor speed / screw speed; losses (machine/gearbox.hpp)
  TorsionalCoupling coupling{true, 1e4, 1.0};  // gearbox output to screw (machine/torsional_coupling.hpp); compliant = false: rigid
  TorqueLimiter limiter;                 // slip clutch or shear pin in the coupling
  RotaryFriction rotor_bearing = no_friction(), screw_bearing = no_friction();  // machine/friction.hpp
  std::vector<Part> parts;               // plug-ins: seals, load-dependent bearings, drag, backlash (machine/parts.hpp)

  static RotaryFriction no_friction() {
    RotaryFriction f;
    f.coulomb_on = f.viscous_on = false;
    return f;
  }
};

// Energy bookkeeping (J), integrated with the same steps as the motion.
struct ShaftTrainEnergy {
  double motor_work_J = 0;        // integral T_motor omega_r
  double load_work_J = 0;         // integral T_load omega_s (negative when the material takes energy)
  double gear_loss_J = 0;
  double bearing_loss_J = 0;
  double coupling_damping_loss_J = 0;
  double clutch_slip_loss_J = 0;
  double kinetic_J = 0;           // of rotor and screw now
  double coupling_elastic_J = 0;  // now
};

// Everything of the train that evolves (checkpoints), listed once in visit():
// the joints, the energy integrals (ShaftTrainEnergy less its two terms of now,
// which follow from the joints), the limiter, the last coupling torque, and
// then each part's state in the order of ShaftTrainParams::parts (none: the
// fields as without parts).
struct ShaftTrainState {
  double rotor_angle_rad = 0, rotor_speed_rad_s = 0;
  double screw_angle_rad = 0, screw_speed_rad_s = 0;
  double motor_work_J = 0, load_work_J = 0, gear_loss_J = 0, bearing_loss_J = 0;
  double coupling_damping_loss_J = 0, clutch_slip_loss_J = 0;
  TorqueLimiterState limiter;
  double coupling_torque_Nm = 0;  // T_c of the last step
  std::vector<PartState> parts;   // one per ShaftTrainParams::parts, the same alternative

  template <class Archive>
  void visit(Archive& ar) {
    ar("rotor_angle_rad", rotor_angle_rad);
    ar("rotor_speed_rad_s", rotor_speed_rad_s);
    ar("screw_angle_rad", screw_angle_rad);
    ar("screw_speed_rad_s", screw_speed_rad_s);
    ar("motor_work_J", motor_work_J);
    ar("load_work_J", load_work_J);
    ar("gear_loss_J", gear_loss_J);
    ar("bearing_loss_J", bearing_loss_J);
    ar("coupling_damping_loss_J", coupling_damping_loss_J);
    ar("clutch_slip_loss_J", clutch_slip_loss_J);
    limiter.visit(ar);
    ar("coupling_torque_Nm", coupling_torque_Nm);
    for (PartState& p : parts) std::visit([&ar](auto& st) { st.visit(ar); }, p);
  }
};

class ShaftTrain {
 public:
  explicit ShaftTrain(const ShaftTrainParams& p);  // throws std::invalid_argument on bad parameters
  ~ShaftTrain();
  ShaftTrain(ShaftTrain&&) noexcept;
  ShaftTrain& operator=(ShaftTrain&&) noexcept;

  // Advances by dt (one Bullet step).  motor_torque_Nm acts on the rotor,
  // the load on the screw: its torque about the axis (from the DEM) and, for
  // the parts that need it, its forces (ShaftLoad).
  void step(double dt, double motor_torque_Nm, const ShaftLoad& load);
  void step(double dt, double motor_torque_Nm, double load_torque_Nm) { step(dt, motor_torque_Nm, ShaftLoad{load_torque_Nm}); }
  // Ideal speed source: applies the motor torque that brings the rotor to
  // rotor_speed_rad_s exactly at the end of the step; returns that torque.
  double step_at_speed(double dt, double rotor_speed_rad_s, const ShaftLoad& load);
  double step_at_speed(double dt, double rotor_speed_rad_s, double load_torque_Nm) {
    return step_at_speed(dt, rotor_speed_rad_s, ShaftLoad{load_torque_Nm});
  }
  // Sets both speeds consistently (screw speed omega_s, rotor N omega_s), coupling relaxed.
  void set_speed(double screw_omega_rad_s);

  // Everything that evolves (checkpoints): joint angles and speeds, energy integrals, limiter, parts.
  ShaftTrainState state() const;
  void set_state(const ShaftTrainState& s);  // throws std::invalid_argument unless its parts are this train's
  // The same as numbers, in ShaftTrainState::visit order (machine/state_numbers.hpp).
  std::vector<double> save() const;
  void load(const std::vector<double>& v);  // throws std::invalid_argument on a wrong size

  double rotor_angle_rad() const;
  double rotor_speed_rad_s() const;
  double screw_angle_rad() const;
  double screw_speed_rad_s() const;
  double coupling_torque_Nm() const;     // T_c of the last step
  bool limiter_broken() const;           // shear pin broken
  double limiter_slip_rad() const;       // slip clutch: angle slipped so far
  double max_step_s() const { return max_step_s(ShaftLoad{}); }
  double max_step_s(const ShaftLoad& load) const;  // a load-dependent bearing's bound rises with the load
  const ShaftTrainParams& params() const;
  ShaftTrainEnergy energy() const;

  // The parts (machine/parts.hpp): whether one reads the load's forces (the exchange then
  // averages them over its interval), their time-series columns (each part's own, then its
  // NAME.loss_J and, where it stores energy, NAME.stored_J), and their energy terms (those
  // loss and stored channels: the energy balance takes the change of each).
  bool uses_load_forces() const;
  std::vector<Channel> channels() const;
  std::vector<Channel> energy_terms() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace augur::machine
