// Augur drive-train component models (pure C++, no Bullet in the interface).  This header
// gathers them and composes the motor side into one call per time step:
//
//   DriveParams  what drives the shaft (ideal speed source, induction motor + starter, DC
//                motor) and its protection relays: constant during the run
//   DriveState   what evolves (star–delta latch, DC current, relay images, trip): a checkpoint
//                holds exactly this
//   drive_step(params, state, t, dt, ω_rotor) → DriveOutput: the electromagnetic torque to
//                apply to the rotor over [t, t + dt] (explicit: evaluated at the start of the
//                step), the supply, current and powers; then advances the state over dt.
//                Once a relay trips the supply is off (zero torque) for good (until reset).
//
// The mechanical parts (gearbox.hpp, friction.hpp, torsional_coupling.hpp) are separate calls:
// each loss and compliance is a separately parameterised part that can be switched off.
// Quasi-static electrical models throughout (see each header); SI units in every name.
// Documentation: docs/drives.md.
#pragma once

#include <variant>

#include "machine/common.hpp"
#include "machine/dc_motor.hpp"
#include "machine/friction.hpp"
#include "machine/gearbox.hpp"
#include "machine/induction_motor.hpp"
#include "machine/nameplate.hpp"
#include "machine/protection.hpp"
#include "machine/torsional_coupling.hpp"
#include "machine/speed_source.hpp"
#include "machine/starter.hpp"

namespace augur::machine {

struct InductionDrive {
  InductionMotorCircuit motor;
  Starter starter = DirectOnLine{};
};

using Motor = std::variant<SpeedSource, InductionDrive, DcMotor>;

struct DriveParams {
  Motor motor = SpeedSource{};
  Protection protection;
};

struct DriveState {
  StarterState starter;
  DcMotorState dc;
  ProtectionState protection;
};

struct DriveOutput {
  // speed source: the coupling enforces these (torque_Nm is then 0: the constraint supplies it)
  bool speed_prescribed = false;
  double target_speed_rad_s = 0;
  double target_angle_rad = 0;
  double max_torque_Nm = 0;
  // motors
  double torque_Nm = 0;          // electromagnetic torque on the rotor
  double current_A = 0;          // line current (induction, rms) or armature current (DC)
  double voltage_V = 0;          // line (induction) or armature (DC) voltage
  double frequency_Hz = 0;       // supply frequency (induction)
  bool star = false;             // star–delta in star
  double slip = 0;
  double power_factor = 0;
  double P_electrical_W = 0;     // drawn from the supply
  double P_mechanical_W = 0;     // torque_Nm × ω
  double P_loss_W = 0;           // motor losses (copper + core); P_el = P_mech + P_loss (+ dE_mag/dt, DC with L)
  double magnetic_energy_J = 0;  // DC armature inductance
  bool tripped = false;          // supply off (a relay has tripped, at this or an earlier step)
};

void validate(const DriveParams& p);  // throws DriveError
double drive_rotor_inertia_kg_m2(const DriveParams& p);
DriveOutput drive_step(const DriveParams& p, DriveState& st, double t_s, double dt_s, double omega_rad_s);

}  // namespace augur::machine
