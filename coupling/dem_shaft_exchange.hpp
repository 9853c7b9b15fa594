// Two-way coupling of a DEM moving wall (the screw mesh) and the Bullet drive
// train (machine/shaft_train.hpp).
//
// Scheme (explicit, staggered, one exchange per coupling interval of K DEM steps):
//   1. During the interval the wall turns at the screw speed omega_s Bullet
//      gave at its start; its angle advances by omega_s dt every DEM step
//      (continuous, consistent with the wall velocity the contacts see).
//   2. After every DEM step the particles' torque on the wall about the shaft
//      axis, T_k, is accumulated with velocity-Verlet weights (1/2 at both
//      ends of the interval, 1 inside), so the impulse handed to Bullet is
//      exactly the impulse the particles received: angular momentum of shaft
//      plus particles is conserved to round-off at every exchange.  When a
//      drive-train part needs the bearing load (ShaftTrain::uses_load_forces:
//      a load-dependent bearing), the magnitudes of the wall force's axial
//      part |F·a| and radial part |F − (F·a)a| are accumulated with the same
//      weights (WallForceState; the force through the axis only: the moment
//      across the axis, which a pair of bearings also carries, is not counted).
//   3. At the end of the interval Bullet advances K dt with the mean load
//      (torque, and those forces), in fixed sub-steps no longer than
//      ShaftTrain::max_step_s(load); the motor torque is re-evaluated every
//      sub-step from the rotor speed.
//   4. The new omega_s goes to the wall for the next interval.
// Stability: the lag of one interval acts on the DEM load like a delay; it is
// harmless while K dt is far below the period of the shaft's torsional mode
// loaded by the bed (K dt omega_c << 1; the default K = 10 DEM steps is of order
// 1e-4 s against drive-train periods of 1e-2 s and more).  The wall angle
// differs from Bullet's screw angle by at most K dt |Delta omega| (bounded, not drifting).
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include "dem/simulation.hpp"
#include "machine/shaft_train.hpp"

namespace augur::coupling {

struct ShaftCouplingParams {
  std::size_t wall = 0;        // index of the moving wall in the DEM model (motion: external)
  Vec3 axis_point_m;           // a point on the shaft axis (world)
  Vec3 axis{1, 0, 0};          // unit axis; positive rotation right-handed about it
  int interval_steps = 10;     // DEM steps per exchange (K)
};

// The drive: given time t (s) and the rotor speed (rad/s), either a motor
// torque on the rotor (N m), or, for an ideal speed source, the rotor speed
// it imposes (rad/s).
struct Drive {
  std::function<double(double t_s, double dt_s, double rotor_speed_rad_s)> torque;  // motor, over [t, t + dt]
  std::function<double(double t_s)> speed;                             // ideal speed source (used if set)
};

// The coupling's own evolving numbers (checkpoints; the drive train saves its own), listed once in visit().
struct ShaftCouplingState {
  double omega_rad_s = 0;      // wall speed during this interval
  double angle_rad = 0;        // wall angle
  double impulse_Nms = 0;      // weighted torque sum of this interval
  double last_torque_Nm = 0;   // T of the previous DEM step
  int steps = 0;               // steps done in this interval
  double load_torque_Nm = 0;   // mean particle torque over the last interval
  double motor_torque_Nm = 0;  // mean motor torque over the last interval
  double dem_work_J = 0;       // work the particles did on the screw so far

  template <class Archive>
  void visit(Archive& ar) {
    ar("omega_rad_s", omega_rad_s);
    ar("angle_rad", angle_rad);
    ar("impulse_Nms", impulse_Nms);
    ar("last_torque_Nm", last_torque_Nm);
    ar("steps", steps);
    ar("load_torque_Nm", load_torque_Nm);
    ar("motor_torque_Nm", motor_torque_Nm);
    ar("dem_work_J", dem_work_J);
  }
};

// The wall force's interval sums, kept only when the train uses the load's forces
// (ShaftTrain::uses_load_forces); save() appends them to ShaftCouplingState's numbers then.
struct WallForceState {
  double axial_impulse_Ns = 0, radial_impulse_Ns = 0;  // weighted sums of |F_a| dt, |F_r| dt over this interval
  double last_axial_N = 0, last_radial_N = 0;          // of the previous DEM step
  double axial_N = 0, radial_N = 0;                    // means over the last interval

  template <class Archive>
  void visit(Archive& ar) {
    ar("axial_impulse_Ns", axial_impulse_Ns);
    ar("radial_impulse_Ns", radial_impulse_Ns);
    ar("last_axial_N", last_axial_N);
    ar("last_radial_N", last_radial_N);
    ar("axial_N", axial_N);
    ar("radial_N", radial_N);
  }
};

class ShaftCoupling {
 public:
  ShaftCoupling(dem::Simulation& sim, machine::ShaftTrain& train, const ShaftCouplingParams& p, Drive drive);

  // Starts a new run: the wall at angle 0 turning at the train's screw speed,
  // forces refreshed.  (A resumed run calls load() instead.)
  void begin();
  // One DEM step; every K steps the drive train advances.
  void step();

  // mean torque of the particles on the screw about the axis over the last interval (N m)
  double load_torque_Nm() const { return st_.load_torque_Nm; }
  double motor_torque_Nm() const { return st_.motor_torque_Nm; }
  // mean magnitudes of the wall force along and across the axis over the last interval (N;
  // 0 unless the train uses them)
  double axial_force_N() const { return force_.axial_N; }
  double radial_force_N() const { return force_.radial_N; }
  // work the particles did on the screw so far, from the DEM side (J)
  double dem_work_on_screw_J() const { return st_.dem_work_J; }
  // Energy the staggered exchange lost (> 0) or made (< 0) so far (J): what the
  // drive train delivered, -integral T_load omega_s at Bullet's own speed, less
  // what the particles received, -integral T omega at the wall speed of each
  // interval (dem_work_on_screw_J).  It includes the work of the interval in
  // progress, not yet handed to Bullet.
  double coupling_lag_J() const { return st_.dem_work_J - train_.energy().load_work_J; }
  const ShaftCouplingParams& params() const { return p_; }

  // The coupling's own evolving numbers (checkpoints; the drive train saves its own).
  const ShaftCouplingState& state() const { return st_; }
  void set_state(const ShaftCouplingState& s) { st_ = s; }
  // The same as numbers, in ShaftCouplingState::visit order (machine/state_numbers.hpp),
  // then WallForceState's when the train uses the load's forces.
  std::vector<double> save() const;
  void load(const std::vector<double>& v);  // throws std::invalid_argument on a wrong size

 private:
  double axial_torque() const;   // particles' torque on the wall about the axis, this step
  void wall_force(double& axial_N, double& radial_N) const;  // magnitudes of their force on it, this step
  void exchange();

  dem::Simulation& sim_;
  machine::ShaftTrain& train_;
  ShaftCouplingParams p_;
  Drive drive_;
  ShaftCouplingState st_;
  bool forces_ = false;  // the train uses the load's forces
  WallForceState force_;
};

}  // namespace augur::coupling
