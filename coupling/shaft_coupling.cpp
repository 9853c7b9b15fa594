#include "coupling/shaft_coupling.hpp"

#include <cmath>
#include <stdexcept>

namespace augur::coupling {

ShaftCoupling::ShaftCoupling(dem::Simulation& sim, machine::ShaftTrain& train, const ShaftCouplingParams& p, Drive drive)
    : sim_(sim), train_(train), p_(p), drive_(std::move(drive)) {
  if (!drive_.torque && !drive_.speed) throw std::invalid_argument("coupling: the drive gives neither a torque nor a speed");
  if (p_.wall >= sim_.model().walls.size()) throw std::invalid_argument("coupling: no wall with index " + std::to_string(p_.wall));
  if (sim_.model().walls[p_.wall].motion.kind != dem::WallMotion::Kind::external)
    throw std::invalid_argument("coupling: wall '" + sim_.model().walls[p_.wall].name + "' must have motion: external");
  if (p_.interval_steps < 1) throw std::invalid_argument("coupling: interval_steps must be >= 1");
  if (std::fabs(sim_.model().walls[p_.wall].moment_point.x - p_.axis_point_m.x) +
          std::fabs(sim_.model().walls[p_.wall].moment_point.y - p_.axis_point_m.y) +
          std::fabs(sim_.model().walls[p_.wall].moment_point.z - p_.axis_point_m.z) > 0)
    throw std::invalid_argument("coupling: the wall's moment point must be the axis point");
  p_.axis = normalized(p_.axis);
}

void ShaftCoupling::begin() {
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
    const double t = t0 + s * h;
    double Tm = 0;
    if (drive_.speed) {
      Tm = train_.step_at_speed(h, drive_.speed(t + h), load);
    } else {
      Tm = drive_.torque(t, h, train_.rotor_speed_rad_s());
      train_.step(h, Tm, load);
    }
    motor_mean += Tm / sub;
  }
  last_load_Nm_ = load;
  last_motor_Nm_ = motor_mean;
  omega_ = train_.screw_speed_rad_s();
  impulse_ = 0;
  k_ = 0;
}

std::vector<double> ShaftCoupling::save() const {
  return {omega_, angle_, impulse_, last_torque_, static_cast<double>(k_), last_load_Nm_, last_motor_Nm_, dem_work_J_};
}

void ShaftCoupling::load(const std::vector<double>& v) {
  if (v.size() != 8) throw std::invalid_argument("coupling state: expected 8 numbers, got " + std::to_string(v.size()));
  omega_ = v[0];
  angle_ = v[1];
  impulse_ = v[2];
  last_torque_ = v[3];
  k_ = static_cast<int>(v[4]);
  last_load_Nm_ = v[5];
  last_motor_Nm_ = v[6];
  dem_work_J_ = v[7];
}

}  // namespace augur::coupling
