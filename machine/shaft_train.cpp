#include "machine/shaft_train.hpp"

#include <btBulletDynamicsCommon.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "machine/state_numbers.hpp"

namespace augur::machine {

struct ShaftTrain::Impl {
  ShaftTrainParams p;
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  btMultiBodyDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  btMultiBody* body = nullptr;
  ShaftTrainEnergy e;
  TorqueLimiterState lim;
  double Tc_last = 0;
  static constexpr int kRotor = 0, kScrew = 1;
  // parts (machine/parts.hpp): their states, and this step's torques (scratch)
  std::vector<PartState> ps;
  std::vector<PartTorque> part_T;
  PartTorque parts_T;    // their sum
  int backlash = -1;     // index of the gear backlash in p.parts (-1: none)
  double backlash_damp_Nm = 0;  // compliant coupling with backlash: the damper's share of T_c this step

  explicit Impl(const ShaftTrainParams& params) : p(params) {
    for (std::size_t i = 0; i < p.parts.size(); ++i) {
      ps.push_back(initial_state(p.parts[i]));
      if (std::holds_alternative<GearBacklash>(p.parts[i])) backlash = static_cast<int>(i);
    }
    part_T.resize(p.parts.size());
    world.setGravity(btVector3(0, 0, 0));  // both shafts are balanced about their axes
    body = new btMultiBody(2, 0, btVector3(0, 0, 0), /*fixedBase=*/true, /*canSleep=*/false);
    const btVector3 axis(1, 0, 0);
    // inertia about the joint axis; the transverse values only need to be positive
    auto inertia = [](double J) { return btVector3(J, J, J); };
    body->setupRevolute(kRotor, 1.0, inertia(rotor_J()), -1, btQuaternion::getIdentity(), axis,
                        btVector3(0, 1, 0), btVector3(0, 0, 0), true);
    body->setupRevolute(kScrew, 1.0, inertia(p.screw_inertia_kg_m2), -1, btQuaternion::getIdentity(), axis,
                        btVector3(0, -1, 0), btVector3(0, 0, 0), true);
    body->finalizeMultiDof();
    body->setLinearDamping(0);
    body->setAngularDamping(0);
    body->setMaxCoordinateVelocity(std::numeric_limits<double>::max());  // Bullet clamps at 100 rad/s by default
    body->setUseGyroTerm(false);  // fixed axes: no gyroscopic coupling
    body->setCanSleep(false);
    world.addMultiBody(body);
  }
  ~Impl() {
    world.removeMultiBody(body);
    delete body;
  }

  double N() const { return p.gear.ratio; }
  bool rigid() const { return !p.coupling.compliant; }
  double rotor_J() const { return p.rotor_inertia_kg_m2 + gearbox_reflected_inertia_kg_m2(p.gear); }
  double q(int i) const { return body->getJointPos(i); }
  double qd(int i) const { return body->getJointVel(i); }
  double slip_speed() const { return qd(kRotor) / N() - qd(kScrew); }  // gearbox output minus screw
  bool has_parts() const { return !ps.empty(); }
  ShaftKinematics kinematics() const { return {q(kRotor), qd(kRotor), q(kScrew), qd(kScrew)}; }
  const GearBacklash& backlash_part() const { return std::get<GearBacklash>(p.parts[backlash]); }
  GearBacklashState& backlash_state() { return std::get<GearBacklashState>(ps[backlash]); }
  bool backlash_free() const { return backlash >= 0 && std::get<GearBacklashState>(ps[backlash]).contact == 0; }

  // every part's torque for this step, from the shafts now and the load (updates their states)
  void eval_parts(const ShaftLoad& load) {
    if (!has_parts()) return;
    const ShaftKinematics kin = kinematics();
    parts_T = {};
    for (std::size_t i = 0; i < ps.size(); ++i) {
      part_T[i] = std::visit(
          [&](const auto& part) {
            using P = std::decay_t<decltype(part)>;
            return part.torque(std::get<typename P::State>(ps[i]), kin, load);
          },
          p.parts[i]);
      parts_T.rotor_Nm += part_T[i].rotor_Nm;
      parts_T.screw_Nm += part_T[i].screw_Nm;
    }
  }
  // the friction-like torques on each shaft: its bearing and its parts
  double rotor_friction(double wr) const {
    double f = friction_torque_Nm(p.rotor_bearing, wr);
    if (has_parts()) f += parts_T.rotor_Nm;
    return f;
  }
  double screw_friction(double ws) const {
    double f = friction_torque_Nm(p.screw_bearing, ws);
    if (has_parts()) f += parts_T.screw_Nm;
    return f;
  }

  // Torques at the start of a step, except the motor's.
  struct Torques {
    double rotor = 0, screw = 0, Tc = 0;
    double slip_loss_J = 0;  // dissipated by clutch slip in this evaluation (compliant coupling)
    GearboxFlow flow;
  };
  // given the coupling torque T_c: the gearbox input that delivers it, and the bearings
  Torques from_coupling(double Tc, double T_load) const {
    Torques t;
    const double wr = qd(kRotor), ws = qd(kScrew);
    t.Tc = Tc;
    t.flow = gearbox_from_output(p.gear, Tc, wr);
    t.rotor = -t.flow.T_in_Nm + rotor_friction(wr);
    t.screw = Tc + T_load + screw_friction(ws);
    return t;
  }
  // compliant coupling: T_c from the twist (updates the limiter)
  Torques compliant(double T_load) {
    const double slipped0 = lim.slipped_energy_J;
    const double twist = q(kRotor) / N() - q(kScrew);
    const double Tc = backlash >= 0 ? compliant_backlash_torque(twist)
                                    : machine::coupling_torque_Nm(p.coupling, p.limiter, lim, twist, slip_speed());
    Torques t = from_coupling(Tc, T_load);
    t.slip_loss_J = lim.slipped_energy_J - slipped0;
    return t;
  }
  // compliant coupling behind a dead band of ±β (machine/torsional_coupling.hpp): nothing
  // inside it; beyond it the spring and damper on the twist past the band's end, and never a
  // pull (the damper cannot hold the teeth together: they part at T_c = 0)
  double compliant_backlash_torque(double twist) {
    GearBacklashState& s = backlash_state();
    const double beta = backlash_part().half_play_rad();
    const double x = twist - lim.slip_angle_rad;
    s.gap_rad = std::clamp(x, -beta, beta);
    backlash_damp_Nm = 0;
    s.contact = lim.broken || std::fabs(x) <= beta ? 0 : (x > 0 ? 1 : -1);
    if (s.contact == 0) {
      lim.slipping = false;
      return 0;
    }
    double T = machine::coupling_torque_Nm(p.coupling, p.limiter, lim, twist - s.contact * beta, slip_speed());
    if (T * s.contact < 0) T = 0;
    // what is not the spring's (after the limiter moved its slip) is the damper's: its power is the loss
    backlash_damp_Nm = lim.broken ? 0.0 : T - p.coupling.stiffness_Nm_rad * (twist - s.contact * beta - lim.slip_angle_rad);
    return T;
  }

  // Rigid coupling, locked: the T_c that keeps a_r = N a_s for the motor torque T_m.
  //   rotor  J_r N a_s = T_m + f_r - T_in(T_c),   screw  J_s a_s = T_c + T_load + f_s
  // T_in(T_c) is a rising line on each side of T_c = 0 (gearbox_input_line), so the
  // residual falls monotonically: the root lies on one side, or in the step at T_c = 0
  // (the no-load loss holds the train; nothing passes).
  double rigid_coupling_torque(double T_m, double T_load) const {
    const double wr = qd(kRotor), Jr = rotor_J(), Js = p.screw_inertia_kg_m2;
    const double fr = rotor_friction(wr), fs = screw_friction(qd(kScrew));
    const double rhs = T_m + fr - Jr * N() * (T_load + fs) / Js;  // residual = rhs - T_in(T_c) - J_r N T_c / J_s
    for (bool motor_drives : {true, false}) {
      const GearboxLine l = gearbox_input_line(p.gear, motor_drives, wr);
      const double Tc = (rhs - l.offset_Nm) / (l.slope + Jr * N() / Js);
      if ((Tc * wr > 0) == motor_drives) return Tc;
    }
    return 0;
  }
  // Locked torques for a given T_c: the gearbox input closes the rotor equation exactly
  // (equal to T_in(T_c) on either side; inside the no-load step, whatever holds the train).
  Torques locked(double Tc, double T_m, double T_load) const {
    Torques t = from_coupling(Tc, T_load);
    const double fr = rotor_friction(qd(kRotor));
    t.flow.T_in_Nm = T_m + fr - rotor_J() * N() * t.screw / p.screw_inertia_kg_m2;
    t.rotor = -t.flow.T_in_Nm + fr;
    return t;
  }
  // Rigid coupling: locked unless the limiter lets go (slip clutch: Coulomb slip at T_slip
  // until the speeds meet again; shear pin: free shafts for good).  Updates the limiter.
  // With a backlash: free shafts inside the band; in contact, locked until T_c would pull.
  Torques rigid(double T_m, double T_load) {
    if (lim.broken) return from_coupling(0, T_load);
    if (backlash_free()) return from_coupling(0, T_load);
    if (lim.slipping) return from_coupling(std::copysign(p.limiter.limit_Nm, Tc_last), T_load);  // slips one way until it grips
    const double Tc = rigid_coupling_torque(T_m, T_load);
    if (backlash >= 0 && Tc * backlash_state().contact < 0) {  // the teeth part
      backlash_state().contact = 0;
      return from_coupling(0, T_load);
    }
    const double passed = limit_rigid_torque_Nm(p.limiter, lim, Tc);
    if (lim.slipping || lim.broken) return from_coupling(passed, T_load);
    return locked(Tc, T_m, T_load);
  }

  void step(double dt, double T_motor, const Torques& t, double T_load) {
    const double wr = qd(kRotor), ws = qd(kScrew), dw0 = slip_speed();
    body->addJointTorque(kRotor, T_motor + t.rotor);
    body->addJointTorque(kScrew, t.screw);
    world.stepSimulation(dt, 0, dt);  // one explicit step of exactly dt
    Tc_last = t.Tc;
    // powers at the mid-step speed (trapezoid in time)
    const double wr_m = 0.5 * (wr + qd(kRotor)), ws_m = 0.5 * (ws + qd(kScrew));
    e.motor_work_J += T_motor * wr_m * dt;
    e.load_work_J += T_load * ws_m * dt;
    e.bearing_loss_J -= (friction_torque_Nm(p.rotor_bearing, wr) * wr_m + friction_torque_Nm(p.screw_bearing, ws) * ws_m) * dt;
    e.gear_loss_J += (t.flow.T_in_Nm * wr_m - t.Tc * wr_m / N()) * dt;
    for (std::size_t i = 0; i < ps.size(); ++i)
      std::visit(
          [&](const auto& part) {
            using P = std::decay_t<decltype(part)>;
            part.book(std::get<typename P::State>(ps[i]), part_T[i], wr_m, ws_m, dt);
          },
          p.parts[i]);
    if (!rigid()) {
      if (backlash >= 0)
        e.coupling_damping_loss_J += backlash_damp_Nm * dw0 * dt;
      else
        e.coupling_damping_loss_J += (lim.broken ? 0.0 : p.coupling.damping_Nm_s_rad * dw0 * dw0) * dt;
      e.clutch_slip_loss_J += t.slip_loss_J;
    } else if (lim.slipping) {
      // the clutch takes T_c (slip speed) over the step; it grips again once the slip speed
      // has turned against T_c (the slip it drives has stopped)
      const double dw1 = slip_speed(), loss = t.Tc * 0.5 * (dw0 + dw1) * dt;
      lim.slip_angle_rad += 0.5 * (dw0 + dw1) * dt;
      lim.slipped_energy_J += loss;
      e.clutch_slip_loss_J += loss;
      if (dw1 * t.Tc <= 0) relock();
    }
    if (rigid() && backlash >= 0) backlash_after_step();
  }

  // Rigid coupling with a backlash, after the step: the gap from the joints; free shafts that
  // reach the band's end while closing meet in a plastic impact (the common speed that keeps
  // J_s ω_s + N J_r ω_r, as the clutch's grip), which puts the teeth in contact.  The band is
  // moved by the step's overshoot past its end, so that contact is at g = ±β exactly.
  void backlash_after_step() {
    GearBacklashState& s = backlash_state();
    if (lim.broken) {
      s.contact = 0;
      return;
    }
    const double beta = backlash_part().half_play_rad();
    s.gap_rad = q(kRotor) / N() - q(kScrew) - s.offset_rad - lim.slip_angle_rad;
    if (s.contact != 0 || std::fabs(s.gap_rad) < beta) return;
    const int side = s.gap_rad > 0 ? 1 : -1;
    if (slip_speed() * side < 0) return;  // parting already (the teeth let go this step): free
    s.offset_rad += s.gap_rad - side * beta;
    s.gap_rad = side * beta;
    s.impact_loss_J += meet_at_common_speed();
    s.contact = side;
  }

  // both shafts take the common speed that keeps their momentum; returns the kinetic energy lost
  double meet_at_common_speed() {
    const double Jr = rotor_J(), Js = p.screw_inertia_kg_m2, wr = qd(kRotor), ws = qd(kScrew);
    const double w = (Js * ws + N() * Jr * wr) / (Js + N() * N() * Jr);
    const double loss = 0.5 * (Jr * wr * wr + Js * ws * ws) - 0.5 * (Jr * N() * N() + Js) * w * w;
    body->setJointVel(kScrew, w);
    body->setJointVel(kRotor, N() * w);
    return loss;
  }

  // the clutch grips: both shafts take the common speed that keeps their momentum
  // (a plastic impact, its small energy loss booked as slip)
  void relock() {
    const double Jr = rotor_J(), Js = p.screw_inertia_kg_m2, wr = qd(kRotor), ws = qd(kScrew);
    const double w = (Js * ws + N() * Jr * wr) / (Js + N() * N() * Jr);
    const double loss = 0.5 * (Jr * wr * wr + Js * ws * ws) - 0.5 * (Jr * N() * N() + Js) * w * w;
    body->setJointVel(kScrew, w);
    body->setJointVel(kRotor, N() * w);
    lim.slipped_energy_J += loss;
    e.clutch_slip_loss_J += loss;
    lim.slipping = false;
  }
};

ShaftTrain::ShaftTrain(const ShaftTrainParams& p) {
  auto bad = [](const std::string& s) { throw std::invalid_argument("drive train: " + s); };
  if (!(p.rotor_inertia_kg_m2 > 0)) bad("rotor inertia must be > 0 kg m^2");
  if (!(p.screw_inertia_kg_m2 > 0)) bad("screw inertia must be > 0 kg m^2");
  try {
    validate(p.gear);
    validate(p.coupling);
    validate(p.limiter);
    validate(p.rotor_bearing);
    validate(p.screw_bearing);
    validate(p.parts);
  } catch (const std::exception& e) {
    bad(e.what());
  }
  impl_ = std::make_unique<Impl>(p);
}
ShaftTrain::~ShaftTrain() = default;
ShaftTrain::ShaftTrain(ShaftTrain&&) noexcept = default;
ShaftTrain& ShaftTrain::operator=(ShaftTrain&&) noexcept = default;

void ShaftTrain::step(double dt, double motor_torque_Nm, const ShaftLoad& load) {
  Impl& I = *impl_;
  const double load_torque_Nm = load.torque_Nm;
  I.eval_parts(load);
  const Impl::Torques t = I.rigid() ? I.rigid(motor_torque_Nm, load_torque_Nm) : I.compliant(load_torque_Nm);
  I.step(dt, motor_torque_Nm, t, load_torque_Nm);
}

double ShaftTrain::step_at_speed(double dt, double target, const ShaftLoad& load) {
  // every other torque is explicit in the state at the start of the step, so
  // the motor torque that lands the rotor on the target speed is direct
  Impl& I = *impl_;
  const double load_torque_Nm = load.torque_Nm;
  I.eval_parts(load);
  Impl::Torques t;
  if (I.rigid() && !I.lim.broken && !I.lim.slipping && !I.backlash_free()) {
    // locked: the screw lands on target / N; T_c from its equation, the motor torque from the rotor's
    const double Tc = I.p.screw_inertia_kg_m2 * (target / I.N() - I.qd(Impl::kScrew)) / dt - load_torque_Nm -
                      I.screw_friction(I.qd(Impl::kScrew));
    if (I.backlash >= 0 && Tc * I.backlash_state().contact < 0) {  // the teeth part
      I.backlash_state().contact = 0;
      t = I.from_coupling(0, load_torque_Nm);
    } else {
      t = I.from_coupling(limit_rigid_torque_Nm(I.p.limiter, I.lim, Tc), load_torque_Nm);
    }
  } else {
    t = I.rigid() ? I.rigid(0, load_torque_Nm) : I.compliant(load_torque_Nm);
  }
  const double Tm = I.rotor_J() * (target - I.qd(Impl::kRotor)) / dt - t.rotor;
  I.step(dt, Tm, t, load_torque_Nm);
  return Tm;
}

ShaftTrainState ShaftTrain::state() const {
  const Impl& I = *impl_;
  const ShaftTrainEnergy& e = I.e;
  ShaftTrainState s;
  s.rotor_angle_rad = I.q(Impl::kRotor);
  s.rotor_speed_rad_s = I.qd(Impl::kRotor);
  s.screw_angle_rad = I.q(Impl::kScrew);
  s.screw_speed_rad_s = I.qd(Impl::kScrew);
  s.motor_work_J = e.motor_work_J;
  s.load_work_J = e.load_work_J;
  s.gear_loss_J = e.gear_loss_J;
  s.bearing_loss_J = e.bearing_loss_J;
  s.coupling_damping_loss_J = e.coupling_damping_loss_J;
  s.clutch_slip_loss_J = e.clutch_slip_loss_J;
  s.limiter = I.lim;
  s.coupling_torque_Nm = I.Tc_last;
  s.parts = I.ps;
  return s;
}

void ShaftTrain::set_state(const ShaftTrainState& s) {
  Impl& I = *impl_;
  bool same_parts = s.parts.size() == I.ps.size();
  for (std::size_t i = 0; same_parts && i < I.ps.size(); ++i) same_parts = s.parts[i].index() == I.ps[i].index();
  if (!same_parts) throw std::invalid_argument("drive-train state: its parts are not this train's (machine.shaft, drive and coupling parts)");
  I.body->setJointPos(Impl::kRotor, s.rotor_angle_rad);
  I.body->setJointVel(Impl::kRotor, s.rotor_speed_rad_s);
  I.body->setJointPos(Impl::kScrew, s.screw_angle_rad);
  I.body->setJointVel(Impl::kScrew, s.screw_speed_rad_s);
  I.e.motor_work_J = s.motor_work_J;
  I.e.load_work_J = s.load_work_J;
  I.e.gear_loss_J = s.gear_loss_J;
  I.e.bearing_loss_J = s.bearing_loss_J;
  I.e.coupling_damping_loss_J = s.coupling_damping_loss_J;
  I.e.clutch_slip_loss_J = s.clutch_slip_loss_J;
  I.lim = s.limiter;
  I.Tc_last = s.coupling_torque_Nm;
  I.ps = s.parts;
}

std::vector<double> ShaftTrain::save() const { return to_numbers(state()); }

void ShaftTrain::load(const std::vector<double>& v) {
  ShaftTrainState s = state();  // the shape: this train's parts
  read_numbers(s, v, "drive-train state");
  set_state(s);
}

void ShaftTrain::set_speed(double w) {
  impl_->body->setJointVel(Impl::kScrew, w);
  impl_->body->setJointVel(Impl::kRotor, w * impl_->N());
}
double ShaftTrain::rotor_angle_rad() const { return impl_->q(Impl::kRotor); }
double ShaftTrain::rotor_speed_rad_s() const { return impl_->qd(Impl::kRotor); }
double ShaftTrain::screw_angle_rad() const { return impl_->q(Impl::kScrew); }
double ShaftTrain::screw_speed_rad_s() const { return impl_->qd(Impl::kScrew); }
double ShaftTrain::coupling_torque_Nm() const { return impl_->Tc_last; }
bool ShaftTrain::limiter_broken() const { return impl_->lim.broken; }
double ShaftTrain::limiter_slip_rad() const { return impl_->lim.slip_angle_rad; }
const ShaftTrainParams& ShaftTrain::params() const { return impl_->p; }

double ShaftTrain::max_step_s(const ShaftLoad& load) const {
  // explicit limits: the torsional mode (omega_c h <= 0.1), and the slope of
  // the regularised friction, T_c / eps + b, acting as a damper on each shaft (h slope / J <= 0.5),
  // and each part's own
  const ShaftTrainParams& p = impl_->p;
  const double N = impl_->N();
  double h = impl_->rigid() ? std::numeric_limits<double>::infinity()  // no torsional mode
                            : 0.1 / coupling_natural_frequency_rad_s(p.coupling, N * N * impl_->rotor_J(), p.screw_inertia_kg_m2);
  auto slope = [](const RotaryFriction& f) {
    double s = f.viscous_on ? f.viscous_Nm_s_rad : 0.0;
    if (f.coulomb_on && f.regularisation_speed_rad_s > 0) s += f.coulomb_torque_Nm / f.regularisation_speed_rad_s;
    return s;
  };
  if (slope(p.rotor_bearing) > 0) h = std::min(h, 0.5 * impl_->rotor_J() / slope(p.rotor_bearing));
  if (slope(p.screw_bearing) > 0) h = std::min(h, 0.5 * p.screw_inertia_kg_m2 / slope(p.screw_bearing));
  if (impl_->has_parts()) {
    const ShaftKinematics kin = impl_->kinematics();
    for (const Part& part : p.parts)
      h = std::min(h, std::visit([&](const auto& x) { return x.max_step_s(kin, load, impl_->rotor_J(), p.screw_inertia_kg_m2); }, part));
  }
  return h;
}

ShaftTrainEnergy ShaftTrain::energy() const {
  ShaftTrainEnergy e = impl_->e;
  const ShaftTrainParams& p = impl_->p;
  const double wr = rotor_speed_rad_s(), ws = screw_speed_rad_s();
  e.kinetic_J = 0.5 * impl_->rotor_J() * wr * wr + 0.5 * p.screw_inertia_kg_m2 * ws * ws;
  const double twist = rotor_angle_rad() / impl_->N() - screw_angle_rad();
  if (impl_->rigid()) {
    e.coupling_elastic_J = 0.0;
  } else if (impl_->backlash >= 0) {  // the spring holds only the twist beyond the band
    const double x = twist - impl_->lim.slip_angle_rad, beta = std::get<GearBacklash>(p.parts[impl_->backlash]).half_play_rad();
    const double d = std::fabs(x) > beta ? x - std::copysign(beta, x) : 0.0;
    e.coupling_elastic_J = impl_->lim.broken ? 0.0 : 0.5 * p.coupling.stiffness_Nm_rad * d * d;
  } else {
    e.coupling_elastic_J = coupling_energy_J(p.coupling, impl_->lim, twist);
  }
  return e;
}

bool ShaftTrain::uses_load_forces() const {
  for (const Part& part : impl_->p.parts)
    if (std::holds_alternative<LoadBearing>(part)) return true;
  return false;
}

namespace {
// each part's channels: its own (unless energy_only), then NAME.loss_J and, where it stores energy, NAME.stored_J
std::vector<Channel> part_channels(const std::vector<Part>& parts, const std::vector<PartState>& states, bool energy_only) {
  std::vector<Channel> out;
  for (std::size_t i = 0; i < parts.size(); ++i)
    std::visit(
        [&](const auto& part) {
          using P = std::decay_t<decltype(part)>;
          const typename P::State& s = std::get<typename P::State>(states[i]);
          if (!energy_only) part.channels(s, out);
          const PartEnergy en = part.energy(s);
          out.push_back({part.name + ".loss_J", "J", en.dissipated_J});
          if constexpr (P::kStoresEnergy) out.push_back({part.name + ".stored_J", "J", en.stored_J});
        },
        parts[i]);
  return out;
}
}  // namespace

std::vector<Channel> ShaftTrain::channels() const { return part_channels(impl_->p.parts, impl_->ps, false); }
std::vector<Channel> ShaftTrain::energy_terms() const { return part_channels(impl_->p.parts, impl_->ps, true); }

}  // namespace augur::machine
