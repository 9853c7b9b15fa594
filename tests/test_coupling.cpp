// Two-way coupling of the DEM and the Bullet drive train (coupling/shaft_coupling.hpp).
#include <gtest/gtest.h>

#include <cmath>

#include "coupling/shaft_coupling.hpp"
#include "dem/simulation.hpp"
#include "machine/shaft_train.hpp"

using namespace augur;

namespace {

// Angular momentum about the z axis through the origin: particles (orbital + spin).
double particle_Lz(const dem::Simulation& s) {
  const auto& P = s.state().particles;
  double L = 0;
  for (std::size_t i = 0; i < P.size(); ++i)
    L += P.mass[i] * (P.x[i].x * P.v[i].y - P.x[i].y * P.v[i].x) + P.omega[i].z / P.inv_inertia[i];
  return L;
}

// A free drum (frictionless bearings, no motor) with particles inside: the
// total angular momentum of rotor + drum + particles about the axis is
// conserved to 1e-6 relative (round-off is ~1e-12; the bound leaves room for
// the summation order over ~1e5 steps).  Periodic along the axis, so no end
// walls take torque; gravity off, so nothing external acts about the axis.
TEST(ShaftCoupling, FreeDrumConservesAngularMomentum) {
  dem::Model m;
  dem::Interaction in;
  in.friction = 0.5;
  in.restitution = 0.6;
  m.materials.add({"grains", 1e7, 0.3, 1000}, in);
  m.domain.lo = {-0.06, -0.06, 0};
  m.domain.hi = {0.06, 0.06, 0.02};
  m.domain.periodic = {false, false, true};
  m.gravity_m_s2 = {0, 0, 0};
  dem::Wall drum = dem::Wall::cylinder("drum", {0, 0, 0}, {0, 0, 1}, 0.05, true, 0);
  drum.motion.kind = dem::WallMotion::Kind::external;
  m.walls.push_back(drum);
  m.dt_s = 5e-6;
  m.max_radius_m = 0.002;
  dem::Simulation sim(m, 5);
  dem::Fill f;
  f.region = dem::Region::cylinder({0, 0, 0}, {0, 0, 1}, 0.045, 0.02);
  f.count = 400;
  f.size.kind = dem::SizeDistribution::Kind::fixed;
  f.size.diameter_m = 0.004;
  f.velocity_jitter_m_s = 0.5;
  sim.fill(f);

  machine::ShaftTrainParams tp;
  tp.rotor_inertia_kg_m2 = 2e-4;
  tp.screw_inertia_kg_m2 = 1e-4;
  tp.gear_ratio = 1;
  tp.gear.enabled = false;
  tp.coupling_stiffness_Nm_rad = 5;
  tp.coupling_damping_Nm_s_rad = 1e-4;
  tp.rotor_bearing.enabled = tp.screw_bearing.enabled = false;
  machine::ShaftTrain train(tp);
  train.set_speed(20.0);
  coupling::ShaftCouplingParams cp;
  cp.wall = 0;
  cp.axis_point_m = {0, 0, 0};
  cp.axis = {0, 0, 1};
  cp.interval_steps = 10;
  coupling::ShaftCoupling c(sim, train, cp, {[](double, double) { return 0.0; }, {}});
  c.begin();

  auto total = [&] {
    return particle_Lz(sim) + tp.rotor_inertia_kg_m2 * train.rotor_speed_rad_s() + tp.screw_inertia_kg_m2 * train.screw_speed_rad_s();
  };
  const double L0 = total();
  const double shafts0 = L0 - particle_Lz(sim);
  for (int k = 0; k < 20000; ++k) c.step();
  const double L1 = total();
  const double exchanged = std::fabs(L1 - particle_Lz(sim) - shafts0);
  EXPECT_GT(exchanged, 1e3 * 1e-6 * std::fabs(L0)) << "the particles must exchange far more momentum with the drum than the bound";
  EXPECT_LT(std::fabs(L1 - L0), 1e-6 * std::fabs(L0)) << "L0 " << L0 << " L1 " << L1 << " exchanged " << exchanged;
}

// Bullet integration of the drive train alone: a constant motor torque
// accelerates rotor + screw (ratio N, efficiency eta) as one body with
// J = J_r + J_s / (N^2 eta) seen from the motor; the coupling settles to the
// twist T_c = eta N T_m J_s/(N^2 eta J_r + J_s) ... checked through energies.
TEST(ShaftTrain, EnergyBalanceUnderConstantTorque) {
  machine::ShaftTrainParams p;
  p.rotor_inertia_kg_m2 = 0.0131;
  p.screw_inertia_kg_m2 = 2.0;
  p.gear_ratio = 20;
  p.gear.efficiency = 0.94;
  p.coupling_stiffness_Nm_rad = 2e4;
  p.coupling_damping_Nm_s_rad = 20;
  p.rotor_bearing = {true, 0.05, 0.01, 1e-3};
  p.screw_bearing = {true, 1.0, 0.5, 1e-3};
  machine::ShaftTrain t(p);
  const double h = t.max_step_s();
  for (int k = 0; k < 200000; ++k) t.step(h, 20.0, -5.0);
  const auto e = t.energy();
  const double out = e.kinetic_J + e.coupling_elastic_J + e.gear_loss_J + e.bearing_loss_J + e.coupling_damping_loss_J;
  const double in = e.motor_work_J + e.load_work_J;
  EXPECT_GT(t.screw_speed_rad_s(), 1.0);
  EXPECT_GT(e.gear_loss_J, 0);
  EXPECT_NEAR(out, in, 1e-3 * e.motor_work_J) << "in " << in << " out " << out;
  // no 100 rad/s clamp: a light free rotor passes 100 rad/s
  machine::ShaftTrainParams q = p;
  q.rotor_bearing.enabled = q.screw_bearing.enabled = false;
  machine::ShaftTrain fast(q);
  fast.set_speed(10.0);  // rotor at 200 rad/s
  fast.step(fast.max_step_s(), 0, 0);
  EXPECT_NEAR(fast.rotor_speed_rad_s(), 200.0, 1e-9);
}

TEST(ShaftTrain, BadParametersAreRefused) {
  machine::ShaftTrainParams p;
  p.gear_ratio = 0;
  try {
    machine::ShaftTrain t(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("gear ratio must be > 0"), std::string::npos);
  }
}

}  // namespace
