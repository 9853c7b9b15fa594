#include "machine/parts.hpp"

#include <cmath>
#include <limits>
#include <set>

#include "machine/common.hpp"

namespace augur::machine {

static_assert(ShaftPart<ShaftSeal> && ShaftPart<LoadBearing> && ShaftPart<FluidDrag> && ShaftPart<GearBacklash>);

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// the shaft's inertia for a step bound
double inertia(Shaft s, double J_rotor, double J_screw) { return s == Shaft::rotor ? J_rotor : J_screw; }

// an explicit step on a shaft of inertia J under a torque of slope dT/dω = −slope: h slope / J <= 0.5
// (the bound ShaftTrain::max_step_s keeps for the bearings)
double slope_bound_s(double slope, double J) { return slope > 0 ? 0.5 * J / slope : kInf; }

PartTorque on_shaft(Shaft s, double T) {
  PartTorque t;
  (s == Shaft::rotor ? t.rotor_Nm : t.screw_Nm) = T;
  return t;
}

// the dissipated work of a torque over the step at the mid-step speeds
double work_taken_J(const PartTorque& T, double wr_mid, double ws_mid, double dt) {
  return -(T.rotor_Nm * wr_mid + T.screw_Nm * ws_mid) * dt;
}

}  // namespace

// --- shaft seal ---------------------------------------------------------------------

void ShaftSeal::validate() const { machine::validate(friction, name); }

PartTorque ShaftSeal::torque(State& s, const ShaftKinematics& kin, const ShaftLoad&) const {
  s.torque_Nm = stribeck_torque_Nm(friction, kin.speed(shaft));
  return on_shaft(shaft, s.torque_Nm);
}

void ShaftSeal::book(State& s, const PartTorque& T, double wr, double ws, double dt) const { s.loss_J += work_taken_J(T, wr, ws, dt); }

double ShaftSeal::max_step_s(const ShaftKinematics&, const ShaftLoad&, double Jr, double Js) const {
  return slope_bound_s(stribeck_max_slope_Nm_s_rad(friction), inertia(shaft, Jr, Js));
}

void ShaftSeal::channels(const State& s, std::vector<Channel>& out) const {
  out.push_back({name + ".torque_Nm", "N m", s.torque_Nm});
}

// --- load-dependent bearing friction ----------------------------------------------------

void LoadBearing::validate() const {
  machine::validate(friction);
  if (!(friction.friction_coefficient > 0)) bad_drive_data(name, "friction_coefficient", friction.friction_coefficient, "expected a value > 0");
  require_positive(name, "radial_factor", radial_factor, true);
  require_positive(name, "axial_factor", axial_factor, true);
}

PartTorque LoadBearing::torque(State& s, const ShaftKinematics& kin, const ShaftLoad& load) const {
  s.load_N = equivalent_load_N(load);
  s.torque_Nm = friction_torque_Nm(friction, kin.screw_speed_rad_s, s.load_N);
  return on_shaft(Shaft::screw, s.torque_Nm);
}

void LoadBearing::book(State& s, const PartTorque& T, double wr, double ws, double dt) const { s.loss_J += work_taken_J(T, wr, ws, dt); }

double LoadBearing::max_step_s(const ShaftKinematics&, const ShaftLoad& load, double, double Js) const {
  // the regularised Coulomb term at the step's load: slope (T_c0 + ½ μ P d) / ε, plus b
  const RotaryFriction& f = friction;
  double slope = f.viscous_on ? f.viscous_Nm_s_rad : 0.0;
  if (f.coulomb_on && f.regularisation_speed_rad_s > 0)
    slope += (f.coulomb_torque_Nm + 0.5 * f.friction_coefficient * equivalent_load_N(load) * f.bore_diameter_m) /
             f.regularisation_speed_rad_s;
  return slope_bound_s(slope, Js);
}

void LoadBearing::channels(const State& s, std::vector<Channel>& out) const {
  out.push_back({name + ".load_N", "N", s.load_N});
  out.push_back({name + ".torque_Nm", "N m", s.torque_Nm});
}

// --- fluid / windage drag -------------------------------------------------------------

void FluidDrag::validate() const { machine::validate(law, name); }

PartTorque FluidDrag::torque(State& s, const ShaftKinematics& kin, const ShaftLoad&) const {
  s.torque_Nm = drag_torque_Nm(law, kin.speed(shaft));
  return on_shaft(shaft, s.torque_Nm);
}

void FluidDrag::book(State& s, const PartTorque& T, double wr, double ws, double dt) const { s.loss_J += work_taken_J(T, wr, ws, dt); }

double FluidDrag::max_step_s(const ShaftKinematics& kin, const ShaftLoad&, double Jr, double Js) const {
  // dT/dω = −(c₁ + 2 c₂ |ω|), at the speed of the step's start
  return slope_bound_s(law.linear_Nm_s_rad + 2 * law.quadratic_Nm_s2_rad2 * std::fabs(kin.speed(shaft)), inertia(shaft, Jr, Js));
}

void FluidDrag::channels(const State& s, std::vector<Channel>& out) const {
  out.push_back({name + ".torque_Nm", "N m", s.torque_Nm});
}

// --- gear-mesh backlash ---------------------------------------------------------------

void GearBacklash::validate() const {
  if (!(play_rad > 0) || !(play_rad <= 1)) bad_drive_data(name, "play_rad", play_rad, "expected a dead band 2 beta in (0, 1] rad");
}

double GearBacklash::max_step_s(const ShaftKinematics&, const ShaftLoad&, double, double) const { return kInf; }

void GearBacklash::channels(const State& s, std::vector<Channel>& out) const {
  out.push_back({name + ".gap_rad", "rad", s.gap_rad});
  out.push_back({name + ".contact", "1", static_cast<double>(s.contact)});
}

// --- the list ---------------------------------------------------------------------------

PartState initial_state(const Part& p) {
  return std::visit([](const auto& part) -> PartState { return typename std::decay_t<decltype(part)>::State{}; }, p);
}

const std::string& part_name(const Part& p) {
  return std::visit([](const auto& part) -> const std::string& { return part.name; }, p);
}

void validate(const std::vector<Part>& parts) {
  std::set<std::string> names;
  int backlash = 0;
  for (const Part& p : parts) {
    std::visit([](const auto& part) { part.validate(); }, p);
    if (!names.insert(part_name(p)).second)
      throw DriveError("drive-train parts: two parts named '" + part_name(p) + "' (their channels would collide)", "name");
    if (std::holds_alternative<GearBacklash>(p) && ++backlash > 1)
      throw DriveError("drive-train parts: more than one gear backlash (one dead band in the transmission)", "play_rad");
  }
}

}  // namespace augur::machine
