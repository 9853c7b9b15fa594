#include "coupling/dem_shaft_exchange.hpp"

#include <cmath>
#include <stdexcept>

#include "machine/state_numbers.hpp"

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
  forces_ = train_.uses_load_forces();
}

void ShaftCoupling::begin() {
  st_.omega_rad_s = train_.screw_speed_rad_s();
  st_.angle_rad = 0;
  dem::set_rotation(sim_.mutable_state().walls[p_.wall], p_.axis_point_m, p_.axis, st_.angle_rad, st_.omega_rad_s);
  sim_.refresh_forces();
  st_.last_torque_Nm = axial_torque();
  if (forces_) wall_force(force_.last_axial_N, force_.last_radial_N);
}

double ShaftCoupling::axial_torque() const {
  const auto& loads = sim_.report().wall_loads;
  return p_.wall < loads.size() ? dot(loads[p_.wall].torque_Nm, p_.axis) : 0.0;
}

void ShaftCoupling::wall_force(double& axial_N, double& radial_N) const {
  const auto& loads = sim_.report().wall_loads;
  const Vec3 F = p_.wall < loads.size() ? loads[p_.wall].force_N : Vec3{};
  const double Fa = dot(F, p_.axis);
  axial_N = std::fabs(Fa);
  radial_N = norm(F - Fa * p_.axis);
}

void ShaftCoupling::step() {
  const double dt = sim_.model().dt_s;
  // 1. the wall at t + dt, turning at this interval's speed
  st_.angle_rad += st_.omega_rad_s * dt;
  dem::set_rotation(sim_.mutable_state().walls[p_.wall], p_.axis_point_m, p_.axis, st_.angle_rad, st_.omega_rad_s);
  sim_.step();
  // 2. impulse with velocity-Verlet weights
  const double T = axial_torque();
  st_.impulse_Nms += 0.5 * dt * (st_.last_torque_Nm + T);
  st_.dem_work_J += 0.5 * dt * (st_.last_torque_Nm + T) * st_.omega_rad_s;
  st_.last_torque_Nm = T;
  if (forces_) {
    double Fa = 0, Fr = 0;
    wall_force(Fa, Fr);
    force_.axial_impulse_Ns += 0.5 * dt * (force_.last_axial_N + Fa);
    force_.radial_impulse_Ns += 0.5 * dt * (force_.last_radial_N + Fr);
    force_.last_axial_N = Fa;
    force_.last_radial_N = Fr;
  }
  if (++st_.steps == p_.interval_steps) exchange();
}

void ShaftCoupling::exchange() {
  const double span = st_.steps * sim_.model().dt_s;
  machine::ShaftLoad load{st_.impulse_Nms / span};
  if (forces_) {
    force_.axial_N = load.axial_force_N = force_.axial_impulse_Ns / span;
    force_.radial_N = load.radial_force_N = force_.radial_impulse_Ns / span;
    force_.axial_impulse_Ns = force_.radial_impulse_Ns = 0;
  }
  const int sub = std::max(1, static_cast<int>(std::ceil(span / train_.max_step_s(load) - 1e-12)));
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
  st_.load_torque_Nm = load.torque_Nm;
  st_.motor_torque_Nm = motor_mean;
  st_.omega_rad_s = train_.screw_speed_rad_s();
  st_.impulse_Nms = 0;
  st_.steps = 0;
}

std::vector<double> ShaftCoupling::save() const {
  std::vector<double> v = machine::to_numbers(st_);
  if (forces_) {
    const std::vector<double> f = machine::to_numbers(force_);
    v.insert(v.end(), f.begin(), f.end());
  }
  return v;
}

void ShaftCoupling::load(const std::vector<double>& v) {
  const std::size_t n = machine::field_count<ShaftCouplingState>(), nf = forces_ ? machine::field_count<WallForceState>() : 0;
  if (v.size() != n + nf)
    throw std::invalid_argument("coupling state: expected " + std::to_string(n + nf) + " numbers, got " + std::to_string(v.size()));
  st_ = machine::from_numbers<ShaftCouplingState>(std::vector<double>(v.begin(), v.begin() + static_cast<long>(n)), "coupling state");
  if (forces_) force_ = machine::from_numbers<WallForceState>(std::vector<double>(v.begin() + static_cast<long>(n), v.end()), "coupling state");
}

}  // namespace augur::coupling
