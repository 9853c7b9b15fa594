#include "coupling/shaft_coupling.hpp"

#include <cmath>
#include <stdexcept>

namespace augur::coupling {

ShaftCoupling::ShaftCoupling(dem::Simulation& sim, machine::ShaftTrain& train, const ShaftCouplingParams& p, MotorTorque motor)
    : sim_(sim), train_(train), p_(p), motor_(std::move(motor)) {
  if (p_.wall >= sim_.model().walls.size()) throw std::invalid_argument("coupling: no wall with index " + std::to_string(p_.wall));
  if (sim_.model().walls[p_.wall].motion.kind != dem::WallMotion::Kind::external)
    throw std::invalid_argument("coupling: wall '" + sim_.model().walls[p_.wall].name + "' must have motion: external");
  if (p_.interval_steps < 1) throw std::invalid_argument("coupling: interval_steps must be >= 1");
  if (std::fabs(sim_.model().walls[p_.wall].moment_point.x - p_.axis_point_m.x) +
          std::fabs(sim_.model().walls[p_.wall].moment_point.y - p_.axis_point_m.y) +
          std::fabs(sim_.model().walls[p_.wall].moment_point.z - p_.axis_point_m.z) > 0)
    throw std::invalid_argument("coupling: the wall's moment point must be the axis point");
  p_.axis = normalized(p_.axis);
  omega_ = train_.screw_speed_rad_s();
  angle_ = 0;
  dem::set_rotation(sim_.mutable_state().walls[p_.wall], p_.axis_point_m, p_.axis, angle_, omega_);
  sim_.refresh_forces();
  last_torque_ = axial_torque();
}

double ShaftCoupling::axial_torque() const {
  const auto& loads = sim_.report().wall_loads;
  return p_.wall < loads.size() ? dot(loads[p_.wall].torque_Nm, p_.axis) : 0.0;
}

void ShaftCoupling::step() {
  const double dt = sim_.model().dt_s;
  // 1. the wall at t + dt, turning at this interval's speed
  angle_ += omega_ * dt;
  dem::set_rotation(sim_.mutable_state().walls[p_.wall], p_.axis_point_m, p_.axis, angle_, omega_);
  sim_.step();
  // 2. impulse with velocity-Verlet weights
  const double T = axial_torque();
  impulse_ += 0.5 * dt * (last_torque_ + T);
  dem_work_J_ += 0.5 * dt * (last_torque_ + T) * omega_;
  last_torque_ = T;
  if (++k_ == p_.interval_steps) exchange();
}

void ShaftCoupling::exchange() {
  const double span = k_ * sim_.model().dt_s;
  const double load = impulse_ / span;
  const int sub = std::max(1, static_cast<int>(std::ceil(span / train_.max_step_s() - 1e-12)));
  const double h = span / sub;
  const double t0 = sim_.state().time_s - span;
  double motor_mean = 0;
  for (int s = 0; s < sub; ++s) {
    const double Tm = motor_(t0 + s * h, train_.rotor_speed_rad_s());
    motor_mean += Tm / sub;
    train_.step(h, Tm, load);
  }
  last_load_Nm_ = load;
  last_motor_Nm_ = motor_mean;
  omega_ = train_.screw_speed_rad_s();
  impulse_ = 0;
  k_ = 0;
}

}  // namespace augur::coupling
