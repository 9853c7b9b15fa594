#include "machine/shaft_train.hpp"

#include <btBulletDynamicsCommon.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace augur::machine {

double Bearing::torque(double omega) const {
  if (!enabled) return 0;
  return coulomb_Nm * std::tanh(omega / smooth_rad_s) + viscous_Nm_s * omega;
}

struct ShaftTrain::Impl {
  ShaftTrainParams p;
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  btMultiBodyDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  btMultiBody* body = nullptr;
  ShaftTrainEnergy e;
  static constexpr int kRotor = 0, kScrew = 1;

  explicit Impl(const ShaftTrainParams& params) : p(params) {
    world.setGravity(btVector3(0, 0, 0));  // both shafts are balanced about their axes
    body = new btMultiBody(2, 0, btVector3(0, 0, 0), /*fixedBase=*/true, /*canSleep=*/false);
    const btVector3 axis(1, 0, 0);
    // inertia about the joint axis; the transverse values only need to be positive
    auto inertia = [](double J) { return btVector3(J, J, J); };
    body->setupRevolute(kRotor, 1.0, inertia(p.rotor_inertia_kg_m2), -1, btQuaternion::getIdentity(), axis,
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

  double N() const { return p.gear_ratio; }
  double q(int i) const { return body->getJointPos(i); }
  double qd(int i) const { return body->getJointVel(i); }

  double coupling_torque() const {
    return p.coupling_stiffness_Nm_rad * (q(kRotor) / N() - q(kScrew)) +
           p.coupling_damping_Nm_s_rad * (qd(kRotor) / N() - qd(kScrew));
  }

  void step(double dt, double T_motor, double T_load) {
    const double wr = qd(kRotor), ws = qd(kScrew);
    double tau_r = T_motor - p.rotor_bearing.torque(wr);
    double tau_s = T_load - p.screw_bearing.torque(ws);
    double gear_loss_power = 0, damping_power = 0;
    {
      const double Tc = coupling_torque();
      const double w_out = wr / N();
      const double eta = p.gear.enabled ? p.gear.efficiency : 1.0;
      // power leaving the gearbox output: Tc w_out; the motor side supplies it / eta, or receives it * eta
      const double T_in = Tc * w_out >= 0 ? Tc / (N() * eta) : Tc * eta / N();
      tau_r -= T_in;
      tau_s += Tc;
      gear_loss_power = T_in * wr - Tc * w_out;
      damping_power = p.coupling_damping_Nm_s_rad * (w_out - ws) * (w_out - ws);
    }
    body->addJointTorque(kRotor, tau_r);
    body->addJointTorque(kScrew, tau_s);
    world.stepSimulation(dt, 0, dt);  // one explicit step of exactly dt
    // powers at the mid-step speed (trapezoid in time)
    const double wr_m = 0.5 * (wr + qd(kRotor)), ws_m = 0.5 * (ws + qd(kScrew));
    e.motor_work_J += T_motor * wr_m * dt;
    e.load_work_J += T_load * ws_m * dt;
    e.bearing_loss_J += (p.rotor_bearing.torque(wr) * wr_m + p.screw_bearing.torque(ws) * ws_m) * dt;
    e.gear_loss_J += gear_loss_power * dt;
    e.coupling_damping_loss_J += damping_power * dt;
  }
};

ShaftTrain::ShaftTrain(const ShaftTrainParams& p) {
  auto bad = [](const std::string& s) { throw std::invalid_argument("drive train: " + s); };
  if (!(p.gear_ratio > 0) || !std::isfinite(p.gear_ratio)) bad("gear ratio must be > 0 (got " + std::to_string(p.gear_ratio) + ")");
  if (!(p.rotor_inertia_kg_m2 > 0)) bad("rotor inertia must be > 0 kg m^2");
  if (!(p.screw_inertia_kg_m2 > 0)) bad("screw inertia must be > 0 kg m^2");
  if (p.gear.enabled && !(p.gear.efficiency > 0 && p.gear.efficiency <= 1)) bad("gear efficiency must be in (0, 1]");
  if (!(p.coupling_stiffness_Nm_rad > 0)) bad("coupling stiffness must be > 0 N m/rad (a rigid coupling is a stiff one)");
  if (!(p.coupling_damping_Nm_s_rad >= 0)) bad("coupling damping must be >= 0 N m s/rad");
  impl_ = std::make_unique<Impl>(p);
}
ShaftTrain::~ShaftTrain() = default;
ShaftTrain::ShaftTrain(ShaftTrain&&) noexcept = default;
ShaftTrain& ShaftTrain::operator=(ShaftTrain&&) noexcept = default;

void ShaftTrain::step(double dt, double motor_torque_Nm, double load_torque_Nm) { impl_->step(dt, motor_torque_Nm, load_torque_Nm); }
double ShaftTrain::step_at_speed(double dt, double target, double load_torque_Nm) {
  // Every other torque on the rotor is explicit in the speeds at the start of
  // the step, so the rotor's speed change is linear in the motor torque:
  // probe the other torques with a zero-motor-torque evaluation.
  Impl& I = *impl_;
  const double wr = I.qd(Impl::kRotor), ws = I.qd(Impl::kScrew);
  const double Tc = I.coupling_torque();
  const double w_out = wr / I.N();
  const double eta = I.p.gear.enabled ? I.p.gear.efficiency : 1.0;
  const double T_in = Tc * w_out >= 0 ? Tc / (I.N() * eta) : Tc * eta / I.N();
  const double others = -T_in - I.p.rotor_bearing.torque(wr);
  const double Tm = I.p.rotor_inertia_kg_m2 * (target - wr) / dt - others;
  (void)ws;
  I.step(dt, Tm, load_torque_Nm);
  return Tm;
}

std::vector<double> ShaftTrain::save() const {
  const Impl& I = *impl_;
  const ShaftTrainEnergy& e = I.e;
  return {I.q(Impl::kRotor), I.qd(Impl::kRotor), I.q(Impl::kScrew), I.qd(Impl::kScrew),
          e.motor_work_J, e.load_work_J, e.gear_loss_J, e.bearing_loss_J, e.coupling_damping_loss_J};
}

void ShaftTrain::load(const std::vector<double>& v) {
  if (v.size() != 9) throw std::invalid_argument("drive-train state: expected 9 numbers, got " + std::to_string(v.size()));
  Impl& I = *impl_;
  I.body->setJointPos(Impl::kRotor, v[0]);
  I.body->setJointVel(Impl::kRotor, v[1]);
  I.body->setJointPos(Impl::kScrew, v[2]);
  I.body->setJointVel(Impl::kScrew, v[3]);
  I.e.motor_work_J = v[4];
  I.e.load_work_J = v[5];
  I.e.gear_loss_J = v[6];
  I.e.bearing_loss_J = v[7];
  I.e.coupling_damping_loss_J = v[8];
}

void ShaftTrain::set_speed(double w) {
  impl_->body->setJointVel(Impl::kScrew, w);
  impl_->body->setJointVel(Impl::kRotor, w * impl_->N());
}
double ShaftTrain::rotor_angle_rad() const { return impl_->q(Impl::kRotor); }
double ShaftTrain::rotor_speed_rad_s() const { return impl_->qd(Impl::kRotor); }
double ShaftTrain::screw_angle_rad() const { return impl_->q(Impl::kScrew); }
double ShaftTrain::screw_speed_rad_s() const { return impl_->qd(Impl::kScrew); }
double ShaftTrain::coupling_torque_Nm() const { return impl_->coupling_torque(); }
const ShaftTrainParams& ShaftTrain::params() const { return impl_->p; }

double ShaftTrain::max_step_s() const {
  const ShaftTrainParams& p = impl_->p;
  const double N = p.gear_ratio;
  const double wc = std::sqrt(p.coupling_stiffness_Nm_rad * (1 / p.screw_inertia_kg_m2 + 1 / (N * N * p.rotor_inertia_kg_m2)));
  return 0.1 / wc;
}

ShaftTrainEnergy ShaftTrain::energy() const {
  ShaftTrainEnergy e = impl_->e;
  const ShaftTrainParams& p = impl_->p;
  const double wr = rotor_speed_rad_s(), ws = screw_speed_rad_s();
  e.kinetic_J = 0.5 * p.rotor_inertia_kg_m2 * wr * wr + 0.5 * p.screw_inertia_kg_m2 * ws * ws;
  const double twist = rotor_angle_rad() / p.gear_ratio - screw_angle_rad();
  e.coupling_elastic_J = 0.5 * p.coupling_stiffness_Nm_rad * twist * twist;
  return e;
}

}  // namespace augur::machine
