// Drive-train parts as plug-ins: pieces that act on the two shafts beyond the train's fixed
// chain (motor rotor, gearbox, torsional or rigid coupling with its limiter, screw).
// ShaftTrainParams::parts lists them; an empty list is the train as it was, bitwise.
//
// A part is a type with (the ShaftPart concept below):
//   members       its parameters (constant during a run); `name` prefixes its channels
//                 ("shaft.seal" gives shaft.seal.torque_Nm, shaft.seal.loss_J)
//   State         what evolves, listed once in visit(Archive&): ShaftTrainState::visit visits
//                 every part's state after its own fields, so the checkpoint and the state
//                 hash cover it
//   torque(s, kin, load)  its torque on the rotor and/or the screw for the step, from the
//                 shafts at the start of the step and the material's load; explicit, like
//                 the bearings' friction (the train adds it to each shaft's torques)
//   book(s, T, wr, ws, dt)  its energy after the step: the dissipated work −T·ω dt at the
//                 mid-step speeds wr, ws (the trapezoid the train uses for every power, exact
//                 for the kinetic energy of Bullet's semi-implicit step)
//   max_step_s(kin, load, J_r, J_s)  the longest stable explicit step it allows
//   energy(s)     {dissipated_J: integral so far, stored_J: now}: the train makes them the
//                 channels NAME.loss_J (and NAME.stored_J where kStoresEnergy), and the run's
//                 energy balance takes the change of each over its window (app/runner.cpp)
//   channels(s, out)  its other time-series columns: name with the SI suffix, unit, value
// The gear backlash acts in the transmission, not as a torque: its torque is 0 and the train
// asks it for the coupling's dead band (machine/shaft_train.cpp).
//
// Parts (equations in machine/friction.hpp and machine/torsional_coupling.hpp):
//   ShaftSeal     Coulomb + Stribeck breakaway + viscous friction (lip seal, packing gland)
//   LoadBearing   the SKF frictional moment T_0 + ½ μ P d with the bearing load P from the
//                 DEM's force on the screw wall (P = X F_r + Y F_a)
//   FluidDrag     T = −(c₁ ω + c₂ ω|ω|): a fluid or windage drag
//   GearBacklash  a dead band of 2β = play_rad in the transmission, at the gearbox output
#pragma once

#include <concepts>
#include <string>
#include <variant>
#include <vector>

#include "machine/friction.hpp"

namespace augur::machine {

enum class Shaft { rotor, screw };

// The shafts at the start of a step.
struct ShaftKinematics {
  double rotor_angle_rad = 0, rotor_speed_rad_s = 0;
  double screw_angle_rad = 0, screw_speed_rad_s = 0;
  double speed(Shaft s) const { return s == Shaft::rotor ? rotor_speed_rad_s : screw_speed_rad_s; }
};

// The material's load on the screw over a step (the DEM exchange's interval means,
// coupling/dem_shaft_exchange.hpp).
struct ShaftLoad {
  double torque_Nm = 0;       // about the axis (T_load of the train)
  double axial_force_N = 0;   // |F·a|: the thrust on the screw, mean magnitude
  double radial_force_N = 0;  // |F − (F·a) a|: the force across the axis, mean magnitude
};

struct PartTorque {
  double rotor_Nm = 0, screw_Nm = 0;  // along each shaft's positive rotation
  double on(Shaft s) const { return s == Shaft::rotor ? rotor_Nm : screw_Nm; }
};

struct PartEnergy {
  double dissipated_J = 0;  // taken from the shafts so far (≥ 0)
  double stored_J = 0;      // held now
};

// One time-series column of a part: name with the SI suffix, unit, value now.
struct Channel {
  std::string name, unit;
  double value = 0;
};

// --- shaft seal ---------------------------------------------------------------------

struct ShaftSealState {
  double torque_Nm = 0;  // on its shaft, in the last step
  double loss_J = 0;

  template <class Archive>
  void visit(Archive& ar) {
    ar("torque_Nm", torque_Nm);
    ar("loss_J", loss_J);
  }
};

struct ShaftSeal {
  using State = ShaftSealState;
  static constexpr bool kStoresEnergy = false;
  std::string name = "seal";
  Shaft shaft = Shaft::screw;
  StribeckFriction friction;  // machine/friction.hpp

  void validate() const;
  PartTorque torque(State& s, const ShaftKinematics& kin, const ShaftLoad& load) const;
  void book(State& s, const PartTorque& T, double wr_mid, double ws_mid, double dt) const;
  double max_step_s(const ShaftKinematics& kin, const ShaftLoad& load, double J_rotor, double J_screw) const;
  PartEnergy energy(const State& s) const { return {s.loss_J, 0}; }
  void channels(const State& s, std::vector<Channel>& out) const;
};

// --- load-dependent bearing friction ----------------------------------------------------

struct LoadBearingState {
  double load_N = 0;     // equivalent load P of the last step
  double torque_Nm = 0;  // on the screw, in the last step
  double loss_J = 0;

  template <class Archive>
  void visit(Archive& ar) {
    ar("load_N", load_N);
    ar("torque_Nm", torque_Nm);
    ar("loss_J", loss_J);
  }
};

// On the screw shaft, whose load the DEM gives: P = X F_r + Y F_a (SKF's equivalent
// load, with the bearing type's factors; X = Y = 1 by default: both loads in full), then
// T = −[(T_c0 + ½ μ P d) sgn_ε(ω) + b ω] (friction_torque_Nm).
struct LoadBearing {
  using State = LoadBearingState;
  static constexpr bool kStoresEnergy = false;
  std::string name = "load_bearing";
  RotaryFriction friction;    // T_c0, μ, d, b, ε (machine/friction.hpp)
  double radial_factor = 1;   // X
  double axial_factor = 1;    // Y

  void validate() const;
  double equivalent_load_N(const ShaftLoad& load) const { return radial_factor * load.radial_force_N + axial_factor * load.axial_force_N; }
  PartTorque torque(State& s, const ShaftKinematics& kin, const ShaftLoad& load) const;
  void book(State& s, const PartTorque& T, double wr_mid, double ws_mid, double dt) const;
  double max_step_s(const ShaftKinematics& kin, const ShaftLoad& load, double J_rotor, double J_screw) const;
  PartEnergy energy(const State& s) const { return {s.loss_J, 0}; }
  void channels(const State& s, std::vector<Channel>& out) const;
};

// --- fluid / windage drag -------------------------------------------------------------

struct FluidDragState {
  double torque_Nm = 0;
  double loss_J = 0;

  template <class Archive>
  void visit(Archive& ar) {
    ar("torque_Nm", torque_Nm);
    ar("loss_J", loss_J);
  }
};

struct FluidDrag {
  using State = FluidDragState;
  static constexpr bool kStoresEnergy = false;
  std::string name = "drag";
  Shaft shaft = Shaft::screw;
  FluidDragLaw law;  // machine/friction.hpp

  void validate() const;
  PartTorque torque(State& s, const ShaftKinematics& kin, const ShaftLoad& load) const;
  void book(State& s, const PartTorque& T, double wr_mid, double ws_mid, double dt) const;
  double max_step_s(const ShaftKinematics& kin, const ShaftLoad& load, double J_rotor, double J_screw) const;
  PartEnergy energy(const State& s) const { return {s.loss_J, 0}; }
  void channels(const State& s, std::vector<Channel>& out) const;
};

// --- gear-mesh backlash ---------------------------------------------------------------

// The gap g is the transmission's angle at the gearbox output, θ_r/N − θ_s, less the
// limiter's slip and the offset below, within [−β, β]; contact is the side the teeth touch
// (+1: the motor side drives forward, −1: backward, 0: free in the band).
struct GearBacklashState {
  double gap_rad = 0;        // g at the last step
  int contact = 0;           // −1, 0, +1
  double offset_rad = 0;     // rigid coupling: where the band sits (each impact's overshoot moves it)
  double impact_loss_J = 0;  // rigid coupling: the plastic impacts' loss so far

  template <class Archive>
  void visit(Archive& ar) {
    ar("gap_rad", gap_rad);
    ar("contact", contact);
    ar("offset_rad", offset_rad);
    ar("impact_loss_J", impact_loss_J);
  }
};

// A dead band of 2β (play_rad) between the gearbox and the screw (machine/torsional_coupling.hpp):
// compliant coupling: the spring and damper act only beyond the band (the impact at its end is
// the spring–damper contact: its loss is the coupling's damping); rigid coupling: free shafts
// inside the band, a plastic, momentum-conserving impact at its end, then locked until the
// torque through the teeth would have to pull.
struct GearBacklash {
  using State = GearBacklashState;
  static constexpr bool kStoresEnergy = false;
  std::string name = "backlash";
  double play_rad = 0;  // 2β

  void validate() const;
  double half_play_rad() const { return 0.5 * play_rad; }
  PartTorque torque(State&, const ShaftKinematics&, const ShaftLoad&) const { return {}; }
  void book(State&, const PartTorque&, double, double, double) const {}
  double max_step_s(const ShaftKinematics&, const ShaftLoad&, double, double) const;
  PartEnergy energy(const State& s) const { return {s.impact_loss_J, 0}; }
  void channels(const State& s, std::vector<Channel>& out) const;
};

// --- the list ---------------------------------------------------------------------------

template <class P>
concept ShaftPart = requires(const P p, typename P::State s, const ShaftKinematics kin, const ShaftLoad load,
                             std::vector<Channel> out) {
  { p.name } -> std::convertible_to<std::string>;
  { P::kStoresEnergy } -> std::convertible_to<bool>;
  p.validate();
  { p.torque(s, kin, load) } -> std::same_as<PartTorque>;
  p.book(s, PartTorque{}, 0.0, 0.0, 0.0);
  { p.max_step_s(kin, load, 1.0, 1.0) } -> std::same_as<double>;
  { p.energy(s) } -> std::same_as<PartEnergy>;
  p.channels(s, out);
};

using Part = std::variant<ShaftSeal, LoadBearing, FluidDrag, GearBacklash>;
// the state of each part, the same alternative as its Part
using PartState = std::variant<ShaftSealState, LoadBearingState, FluidDragState, GearBacklashState>;

PartState initial_state(const Part& p);
const std::string& part_name(const Part& p);
// throws DriveError: a part's own data; two parts of one name (their channels would collide);
// more than one backlash
void validate(const std::vector<Part>& parts);

}  // namespace augur::machine
