// Two-way coupling of the DEM and the Bullet drive train (coupling/dem_shaft_exchange.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "coupling/dem_shaft_exchange.hpp"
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
  tp.gear.ratio = 1;
  tp.gear.losses_on = false;
  tp.coupling = {true, 5, 1e-4};
  machine::ShaftTrain train(tp);
  train.set_speed(20.0);
  coupling::ShaftCouplingParams cp;
  cp.wall = 0;
  cp.axis_point_m = {0, 0, 0};
  cp.axis = {0, 0, 1};
  cp.interval_steps = 10;
  coupling::ShaftCoupling c(sim, train, cp, {[](double, double, double) { return 0.0; }, {}});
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
  p.gear = machine::gearbox_helical(20, 2);  // CEMA: 0.94
  p.coupling = {true, 2e4, 20};
  p.rotor_bearing = {"rotor", true, 0.05, 0, 0, true, 0.01, 1e-3};
  p.screw_bearing = {"screw", true, 1.0, 0, 0, true, 0.5, 1e-3};
  machine::ShaftTrain t(p);
  const double h = t.max_step_s();
  for (int k = 0; k < 200000; ++k) t.step(h, 20.0, -5.0);
  const auto e = t.energy();
  const double out = e.kinetic_J + e.coupling_elastic_J + e.gear_loss_J + e.bearing_loss_J + e.coupling_damping_loss_J +
                     e.clutch_slip_loss_J;
  const double in = e.motor_work_J + e.load_work_J;
  EXPECT_GT(t.screw_speed_rad_s(), 1.0);
  EXPECT_GT(e.gear_loss_J, 0);
  EXPECT_NEAR(out, in, 1e-3 * e.motor_work_J) << "in " << in << " out " << out;
  // no 100 rad/s clamp: a light free rotor passes 100 rad/s
  machine::ShaftTrainParams q = p;
  q.rotor_bearing = q.screw_bearing = machine::ShaftTrainParams::no_friction();
  machine::ShaftTrain fast(q);
  fast.set_speed(10.0);  // rotor at 200 rad/s
  fast.step(fast.max_step_s(), 0, 0);
  EXPECT_NEAR(fast.rotor_speed_rad_s(), 200.0, 1e-9);
}

// Overload protection in the coupling: a slip clutch never passes more than
// its limit and slips while the screw is blocked; a shear pin breaks once.
TEST(ShaftTrain, TorqueLimiters) {
  machine::ShaftTrainParams p;
  p.rotor_inertia_kg_m2 = 0.0131;
  p.screw_inertia_kg_m2 = 2.0;
  p.gear = machine::gearbox_helical(20, 2);
  p.coupling = {true, 2e4, 20};
  p.screw_bearing = {"screw", true, 500.0, 0, 0, false, 0, 1e-2};  // a blocked screw: 500 N m of friction
  for (auto kind : {machine::TorqueLimiterKind::slip_clutch, machine::TorqueLimiterKind::shear_pin}) {
    p.limiter = {kind, 150.0};
    machine::ShaftTrain t(p);
    double peak = 0;
    const double h = t.max_step_s();
    for (int k = 0; k < 20000; ++k) {
      t.step(h, 20.0, 0.0);  // 20 N m x 20 x 0.94 = 376 N m would reach the screw
      peak = std::max(peak, std::fabs(t.coupling_torque_Nm()));
    }
    EXPECT_LE(peak, 150.0 * (1 + 1e-9));
    EXPECT_LT(std::fabs(t.screw_speed_rad_s()), 0.01) << "the screw stays blocked";
    if (kind == machine::TorqueLimiterKind::slip_clutch) {
      EXPECT_GT(t.limiter_slip_rad(), 1.0) << "the clutch slips";
      EXPECT_GT(t.energy().clutch_slip_loss_J, 0);
    } else {
      EXPECT_TRUE(t.limiter_broken());
      EXPECT_EQ(t.coupling_torque_Nm(), 0.0);
    }
  }
}

// Rigid coupling (no torsional mode) against ever stiffer compliant ones, same
// train: gearbox with load-dependent and no-load losses, Coulomb + viscous
// bearings, a motor with a falling torque-speed line and a soft start, a
// speed-dependent load.  A stiff coupling differs from the rigid joint by its
// twist dynamics: once the start transient has decayed (the torque ramps over
// 0.2 s, 100 periods of the stiffest mode), the twist follows the load
// quasi-statically and the difference in speed and torque falls as 1/k
// (it must fall by at least 5x per decade of k, and be below 1e-4 at k = 1e6).
// Each run's energy balance closes to round-off (1e-9 of the motor work).
namespace {
machine::ShaftTrainParams rigid_test_train() {
  machine::ShaftTrainParams p;
  p.rotor_inertia_kg_m2 = 0.0131;
  p.screw_inertia_kg_m2 = 2.0;
  p.gear = machine::gearbox_helical(20, 2, 400.0);
  p.gear.no_load_loss_torque_Nm = 0.1;
  p.rotor_bearing = {"rotor", true, 0.05, 0, 0, true, 0.01, 1e-3};
  p.screw_bearing = {"screw", true, 1.0, 0, 0, true, 0.5, 1e-3};
  return p;
}
struct History {
  std::vector<double> ws, Tc;
  double imbalance = 0, motor_work = 0;
};
History run_train(machine::ShaftTrain& t, double h, double end_s) {
  History r;
  const int n = static_cast<int>(end_s / h);
  for (int k = 0; k < n; ++k) {
    const double time = k * h, ramp = std::min(1.0, time / 0.2);
    const double Tm = ramp * 40.0 * (1 - t.rotor_speed_rad_s() / 150.0);  // 40 N m stall, 150 rad/s no load
    t.step(h, Tm, -(10.0 + 2.0 * t.screw_speed_rad_s()));
    r.ws.push_back(t.screw_speed_rad_s());
    r.Tc.push_back(t.coupling_torque_Nm());
  }
  const auto e = t.energy();
  r.motor_work = e.motor_work_J;
  r.imbalance = e.motor_work_J + e.load_work_J - (e.kinetic_J + e.coupling_elastic_J + e.gear_loss_J + e.bearing_loss_J +
                                                  e.coupling_damping_loss_J + e.clutch_slip_loss_J);
  return r;
}
}  // namespace

TEST(ShaftTrain, RigidCouplingIsTheStiffLimit) {
  machine::ShaftTrainParams p = rigid_test_train();
  const double N = 20, Jred = p.screw_inertia_kg_m2 * N * N * p.rotor_inertia_kg_m2 / (p.screw_inertia_kg_m2 + N * N * p.rotor_inertia_kg_m2);
  const std::vector<double> ks = {1e4, 1e5, 1e6};
  // one step for all runs: the stiffest mode's bound
  double h = 0;
  {
    machine::ShaftTrainParams q = p;
    q.coupling = {true, ks.back(), 0};
    h = machine::ShaftTrain(q).max_step_s();
  }
  p.coupling = {false, 0, 0};
  machine::ShaftTrain rigid(p);
  EXPECT_GE(machine::ShaftTrain(p).max_step_s(), h) << "only the bearings' friction bounds the step";
  {
    machine::ShaftTrainParams q = p;
    q.rotor_bearing = q.screw_bearing = machine::ShaftTrainParams::no_friction();
    EXPECT_TRUE(std::isinf(machine::ShaftTrain(q).max_step_s())) << "a rigid coupling sets no torsional bound";
  }
  const History R = run_train(rigid, h, 2.0);
  EXPECT_NEAR(R.imbalance, 0, 1e-9 * R.motor_work);
  EXPECT_NEAR(rigid.rotor_speed_rad_s(), N * rigid.screw_speed_rad_s(), 1e-12 * rigid.rotor_speed_rad_s()) << "locked";
  EXPECT_GT(rigid.energy().gear_loss_J, 0);
  EXPECT_GT(rigid.energy().bearing_loss_J, 0);
  EXPECT_GT(rigid.screw_speed_rad_s(), 3.0);
  std::vector<double> err;
  for (double k : ks) {
    machine::ShaftTrainParams q = p;
    q.coupling = {true, k, 2 * 0.5 * std::sqrt(k * Jred)};  // damping ratio 0.5
    machine::ShaftTrain t(q);
    const History C = run_train(t, h, 2.0);
    EXPECT_NEAR(C.imbalance, 0, 1e-6 * C.motor_work) << "k " << k;
    // after the start (t > 0.5 s): largest difference relative to the rigid values' range
    double dw = 0, dT = 0, wmax = 0, Tmax = 0;
    for (std::size_t i = static_cast<std::size_t>(0.5 / h); i < R.ws.size(); ++i) {
      dw = std::max(dw, std::fabs(C.ws[i] - R.ws[i]));
      dT = std::max(dT, std::fabs(C.Tc[i] - R.Tc[i]));
      wmax = std::max(wmax, std::fabs(R.ws[i]));
      Tmax = std::max(Tmax, std::fabs(R.Tc[i]));
    }
    err.push_back(std::max(dw / wmax, dT / Tmax));
    std::printf("k %.0e N m/rad: max relative difference to rigid %.3e (speed %.3e, torque %.3e)\n", k, err.back(), dw / wmax, dT / Tmax);
  }
  for (std::size_t i = 1; i < err.size(); ++i) EXPECT_LT(err[i], err[i - 1] / 5) << "converges to the rigid joint";
  EXPECT_LT(err.back(), 1e-4);
}

// The drive train's torsional mode against the two-inertia closed form: a twist rate
// phi' = 1 rad/s set between the rotor (J_r = 0.01 kg m^2, through N = 10) and the screw
// (J_s = 0.5), no motor, no load, no friction, a lossless gearbox.  With a = 1/J_s + 1/(N^2 J_r)
//   phi'' = -a (k phi + c phi'),  omega_c = sqrt(k a),  decay rate sigma = c a / 2,
//   damped frequency omega_d = sqrt(omega_c^2 - sigma^2)
// (k = 2000 N m/rad: omega_c = 77.46 rad/s, period 81 ms).  Undamped, the period measured
// over 10 cycles (upward zero crossings of T_c, interpolated) matches 2 pi / omega_c within
// 1e-3 at the train's own step 0.1 / omega_c, converging at second order (semi-implicit Euler:
// omega_h = omega_c (1 + (omega_c h)^2 / 24 + ...), 4.2e-4 at that step; the ratio of the errors
// at h and h/2 within 3-5), and the peaks neither grow nor decay (explicit Euler would grow them
// by (1 + (omega h)^2)^(1/2) a step: 65 % over 10 cycles).  Damped (c = 2 zeta sqrt(k / a),
// zeta = 0.05), the peaks of T_c fall by exp(-sigma T_d) a cycle within 1 %, and the period
// is the scheme's closed form (below) within 1e-4, which converges to T_d at first order (the
// damper is taken at the start of the step): within 5e-3 at the train's step.
TEST(ShaftTrain, TorsionalModeMatchesTheTwoInertiaFormula) {
  const double Jr = 0.01, Js = 0.5, N = 10, k = 2000;
  const double a = 1 / Js + 1 / (N * N * Jr), wc = std::sqrt(k * a);
  struct Cycle {
    double period_s = 0, first_peak_Nm = 0, last_peak_Nm = 0, peak_ratio = 0;
  };
  auto run = [&](double c, double h, int cycles) {
    machine::ShaftTrainParams p;
    p.rotor_inertia_kg_m2 = Jr;
    p.screw_inertia_kg_m2 = Js;
    p.gear.ratio = N;
    p.gear.losses_on = false;
    p.coupling = {true, k, c};
    machine::ShaftTrain t(p);
    machine::ShaftTrainState st = t.state();
    st.rotor_speed_rad_s = N * 1.0;  // gearbox output at 1 rad/s, the screw at rest
    t.set_state(st);
    std::vector<double> up, peaks;  // upward zero crossings (s); |T_c| peak of each cycle
    double prev = 0, peak = 0, time = 0;
    while (static_cast<int>(up.size()) <= cycles) {
      t.step(h, 0.0, 0.0);
      time += h;
      const double T = t.coupling_torque_Nm();
      peak = std::max(peak, std::fabs(T));
      if (prev < 0 && T >= 0) {
        up.push_back(time - h * T / (T - prev));
        peaks.push_back(peak);
        peak = 0;
      }
      prev = T;
    }
    Cycle r;
    r.period_s = (up.back() - up.front()) / static_cast<double>(cycles);
    r.first_peak_Nm = peaks[1];  // the first full cycle's
    r.last_peak_Nm = peaks.back();
    r.peak_ratio = std::pow(r.last_peak_Nm / r.first_peak_Nm, 1.0 / static_cast<double>(peaks.size() - 2));
    return r;
  };
  const double h = 0.1 / wc;
  {
    machine::ShaftTrainParams p;
    p.rotor_inertia_kg_m2 = Jr;
    p.screw_inertia_kg_m2 = Js;
    p.gear.ratio = N;
    p.gear.losses_on = false;
    p.coupling = {true, k, 0};
    EXPECT_NEAR(machine::ShaftTrain(p).max_step_s(), h, 1e-12 * h) << "the train's own bound is 0.1 / omega_c";
  }
  const double T0 = 2 * std::numbers::pi / wc;
  const Cycle c1 = run(0, h, 10), c2 = run(0, h / 2, 10);
  const double e1 = c1.period_s / T0 - 1, e2 = c2.period_s / T0 - 1;
  std::printf("torsional mode: period %.6f s at h, %.6f s at h/2 (closed form %.6f s): %+.2e, %+.2e; peaks %.4f -> %.4f N m\n",
              c1.period_s, c2.period_s, T0, e1, e2, c1.first_peak_Nm, c1.last_peak_Nm);
  EXPECT_LT(std::fabs(e1), 1e-3);
  EXPECT_GT(e1 / e2, 3.0) << "second order";
  EXPECT_LT(e1 / e2, 5.0) << "second order";
  EXPECT_NEAR(c1.last_peak_Nm / c1.first_peak_Nm, 1.0, 1e-3) << "no growth, no decay";
  EXPECT_NEAR(c1.first_peak_Nm, k / wc, 0.01 * k / wc) << "T_c peak k phi'_0 / omega_c";
  const double zeta = 0.05, c = 2 * zeta * std::sqrt(k / a), sigma = c * a / 2, wd = std::sqrt(wc * wc - sigma * sigma);
  const double Td = 2 * std::numbers::pi / wd, ratio_ref = std::exp(-sigma * Td);
  // the scheme's own damped mode: v' = v (1 - 2 sigma h) - omega_c^2 h x, x' = x + h v' has
  // eigenvalues r e^(+-i th), r^2 = 1 - 2 sigma h, 2 r cos(th) = 2 - (omega_c h)^2 - 2 sigma h
  auto scheme_period = [&](double step) {
    const double r = std::sqrt(1 - 2 * sigma * step);
    return 2 * std::numbers::pi * step / std::acos((2 - wc * wc * step * step - 2 * sigma * step) / (2 * r));
  };
  const Cycle d1 = run(c, h, 6), d2 = run(c, h / 2, 6);
  const double f1 = d1.period_s / Td - 1, f2 = d2.period_s / Td - 1;
  std::printf("damped (zeta 0.05): period %.6f s at h, %.6f at h/2 (closed form %.6f s; the scheme's %.6f, %.6f): %+.2e, "
              "%+.2e; peak ratio a cycle %.5f (%.5f)\n",
              d1.period_s, d2.period_s, Td, scheme_period(h), scheme_period(h / 2), f1, f2, d1.peak_ratio, ratio_ref);
  // the damper is explicit (first order: -2.9e-3 at the train's step, half that at h/2)
  EXPECT_NEAR(d1.period_s / scheme_period(h), 1.0, 1e-4) << "Bullet integrates the train as semi-implicit Euler";
  EXPECT_NEAR(d2.period_s / scheme_period(h / 2), 1.0, 1e-4);
  EXPECT_LT(std::fabs(f1), 5e-3);
  EXPECT_GT(f1 / f2, 1.7) << "first order with the damper";
  EXPECT_LT(f1 / f2, 2.6);
  EXPECT_NEAR(d1.peak_ratio / ratio_ref, 1.0, 0.01);
}

// The staggered exchange converges as its interval K shrinks: a light drum (J_s = 1e-4 kg m^2,
// radius 0.1 m, axis y) with one sphere (R = 10 mm, 10.5 g: m R_d^2 = 1e-4, as heavy as the
// drum) at its bottom, driven by a constant 0.01 N m through a compliant coupling
// (k = 12.5 N m/rad, damping ratio 0.2, rotor 1e-4 kg m^2: omega_c = 500 rad/s) from rest;
// dt = 2e-5 s, so omega_c K dt = 0.01 K.  The sphere slides, is carried up and rolls: a
// smooth, non-chaotic load.  Within an interval the wall turns at the speed Bullet gave at its
// start, and Bullet then advances the train K dt in one step while K dt is below its own bound
// (ShaftTrain::max_step_s = 0.1 / omega_c = 10 DEM steps here): the drum's angle after 0.307 s
// (a whole number of intervals for every K) differs from K = 1's in proportion to K - 1
// (measured +1.49e-4, +4.49e-4, +1.05e-3 rad at K = 2, 4, 8: 1 : 3.01 : 7.04; checked within
// 10 %), and at K = 10 (omega_c K dt = 0.1, half the loader's bound) by less than 1e-3 of the
// angle turned.  A scan of K = 2..32 at three run lengths shows what the difference is: it
// grows linearly with the time run (a drift, not a transient), as (K - 1) up to K = 10, and
// its rate per (K - 1) halves at K = 12, where Bullet starts to sub-step (two steps of 6 dt):
// the first-order error of the train's own semi-implicit step h = K dt (a T h / 2 under an
// acceleration a), which the interval sets, dominates the lag of the held wall speed.
TEST(ShaftCoupling, TheExchangeConvergesWithItsInterval) {
  const double Rd = 0.1, R = 0.01, dt = 2e-5, T_m = 0.01;
  auto run = [&](int K) {
    dem::Model m;
    dem::Interaction in;
    in.friction = 0.5;
    in.restitution = 0.5;
    m.materials.add({"glass", 1e8, 0.3, 2500}, in);
    m.materials.add({"rigid", 1e30, 0.3, 7800}, in);
    m.materials.set_all_interactions(in);
    m.gravity_m_s2 = {0, 0, -9.81};
    m.dt_s = dt;
    m.max_radius_m = R;
    m.domain.lo = {-0.15, -0.05, -0.15};
    m.domain.hi = {0.15, 0.05, 0.15};
    dem::Wall drum = dem::Wall::cylinder("drum", {0, 0, 0}, {0, 1, 0}, Rd, true, 1);
    drum.motion.kind = dem::WallMotion::Kind::external;
    m.walls.push_back(drum);
    dem::Simulation sim(m, 1);
    sim.add_particle(0, R, {0, 0, -(Rd - R)});
    machine::ShaftTrainParams tp;
    tp.rotor_inertia_kg_m2 = 1e-4;
    tp.screw_inertia_kg_m2 = 1e-4;
    tp.gear.ratio = 1;
    tp.gear.losses_on = false;
    tp.coupling = {true, 12.5, 0.01};  // damping ratio 0.2
    machine::ShaftTrain train(tp);
    coupling::ShaftCouplingParams cp;
    cp.wall = 0;
    cp.axis_point_m = {0, 0, 0};
    cp.axis = {0, 1, 0};
    cp.interval_steps = K;
    coupling::ShaftCoupling c(sim, train, cp, {[&](double, double, double) { return T_m; }, {}});
    c.begin();
    for (int k = 0; k < 15360; ++k) c.step();  // 0.307 s: a whole number of intervals for every K
    return train.screw_angle_rad();
  };
  const double a1 = run(1), e2 = run(2) - a1, e4 = run(4) - a1, e8 = run(8) - a1, e10 = run(10) - a1;
  std::printf("exchange interval: drum angle %.6f rad at K = 1; difference at K = 2, 4, 8: %+.3e, %+.3e, %+.3e "
              "(1 : %.2f : %.2f; K - 1 gives 1 : 3 : 7); K = 10: %+.3e (%.2e of the angle)\n",
              a1, e2, e4, e8, e4 / e2, e8 / e2, e10, std::fabs(e10 / a1));
  EXPECT_GT(std::fabs(a1), 0.5) << "the drum turns";
  EXPECT_NE(e2, 0.0);
  EXPECT_NEAR(e4 / e2, 3.0, 0.3) << "first order in the lag (K - 1) dt";
  EXPECT_NEAR(e8 / e2, 7.0, 0.7);
  EXPECT_LT(std::fabs(e10), 1e-3 * std::fabs(a1));
}

// Rigid coupling with a torque limiter: a blocked screw.  The slip clutch passes
// at most its limit and slips; the shear pin breaks once; the energy balance
// closes with the slip loss.  The ideal speed source drives a rigid train onto
// its target exactly.
TEST(ShaftTrain, RigidCouplingLimitersAndSpeedSource) {
  machine::ShaftTrainParams p = rigid_test_train();
  p.coupling = {false, 0, 0};
  p.screw_bearing = {"screw", true, 500.0, 0, 0, false, 0, 1e-2};  // blocked: 500 N m of friction
  const double h = 1e-4;
  for (auto kind : {machine::TorqueLimiterKind::slip_clutch, machine::TorqueLimiterKind::shear_pin}) {
    p.limiter = {kind, 150.0};
    machine::ShaftTrain t(p);
    double peak = 0;
    for (int k = 0; k < 20000; ++k) {
      t.step(h, 20.0, 0.0);  // 20 N m x 20 x 0.94 = 376 N m would reach the screw
      peak = std::max(peak, std::fabs(t.coupling_torque_Nm()));
    }
    const auto e = t.energy();
    EXPECT_LE(peak, 150.0 * (1 + 1e-12));
    EXPECT_LT(std::fabs(t.screw_speed_rad_s()), 0.02) << "the screw stays blocked";
    EXPECT_NEAR(e.motor_work_J + e.load_work_J, e.kinetic_J + e.gear_loss_J + e.bearing_loss_J + e.clutch_slip_loss_J,
                1e-9 * e.motor_work_J);
    if (kind == machine::TorqueLimiterKind::slip_clutch) {
      EXPECT_GT(t.limiter_slip_rad(), 1.0);
      EXPECT_NEAR(e.clutch_slip_loss_J, 150.0 * t.limiter_slip_rad(), 1e-9 * e.clutch_slip_loss_J) << "T_slip x slip angle";
    } else {
      EXPECT_TRUE(t.limiter_broken());
      EXPECT_EQ(t.coupling_torque_Nm(), 0.0);
    }
  }
  // the clutch grips again once the overload is gone: a short overload torque then a free run
  p.screw_bearing = {"screw", true, 1.0, 0, 0, true, 0.5, 1e-3};
  p.limiter = {machine::TorqueLimiterKind::slip_clutch, 150.0};
  machine::ShaftTrain c(p);
  for (int k = 0; k < 20000; ++k) c.step(h, k < 2000 ? 40.0 : 5.0, k < 2000 ? -400.0 : -5.0);
  EXPECT_GT(c.limiter_slip_rad(), 0.0);
  EXPECT_NEAR(c.rotor_speed_rad_s(), 20 * c.screw_speed_rad_s(), 1e-9 * std::fabs(c.rotor_speed_rad_s())) << "gripped again";
  // ideal speed source: the screw lands on target / N every step
  p.limiter = {};
  machine::ShaftTrain s(p);
  for (int k = 0; k < 5000; ++k) s.step_at_speed(h, 100.0 * std::min(1.0, k / 2000.0), -20.0);
  EXPECT_NEAR(s.screw_speed_rad_s(), 5.0, 1e-12);
  EXPECT_NEAR(s.rotor_speed_rad_s(), 100.0, 1e-12);
  const auto e = s.energy();
  EXPECT_NEAR(e.motor_work_J + e.load_work_J, e.kinetic_J + e.gear_loss_J + e.bearing_loss_J, 1e-9 * e.motor_work_J);
}

TEST(ShaftTrain, BadParametersAreRefused) {
  machine::ShaftTrainParams p;
  p.gear.ratio = 0;
  try {
    machine::ShaftTrain t(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ratio"), std::string::npos) << e.what();
  }
}

}  // namespace

// ---------------------------------------------------------------------------
// A stiff induction motor at (nearly) constant speed and the ideal speed
// source give the same mean DEM torque on the drum within the noise.  Both
// runs are the demo drum (fewer beads), driven at 30 rpm from t = 0.2 s; the
// mean is taken over 0.45-0.9 s and compared against 3 standard errors from
// block averages (blocks of 0.03 s, longer than the torque's correlation time).
#include <filesystem>

#include "app/runner.hpp"
#include "app/scenario.hpp"
#include "io/run_output.hpp"

namespace {

struct MeanSe {
  double mean = 0, se = 0, rpm = 0;
};

MeanSe window_mean(const std::filesystem::path& csv, double t0, double t1, double block_s) {
  const augur::io::SeriesTable t = augur::io::read_series_csv(csv);
  const std::size_t it = t.column("time_s"), iq = t.column("shaft_torque_dem_Nm"), ir = t.column("shaft_speed_rpm");
  EXPECT_LT(std::max({it, iq, ir}), t.names.size()) << "series.csv lacks a column";
  std::vector<double> blocks;
  double sum = 0, rpm = 0;
  int n = 0, nrpm = 0;
  double block_end = t0 + block_s;
  for (const std::vector<double>& v : t.rows) {
    if (v[it] < t0 || v[it] > t1) continue;
    rpm += v[ir];
    ++nrpm;
    if (v[it] > block_end) {
      if (n) blocks.push_back(sum / n);
      sum = 0;
      n = 0;
      block_end += block_s;
    }
    sum += v[iq];
    ++n;
  }
  if (n) blocks.push_back(sum / n);
  MeanSe r;
  for (double b : blocks) r.mean += b / static_cast<double>(blocks.size());
  double var = 0;
  for (double b : blocks) var += (b - r.mean) * (b - r.mean) / static_cast<double>(blocks.size() - 1);
  r.se = std::sqrt(var / static_cast<double>(blocks.size()));
  r.rpm = rpm / nrpm;
  return r;
}

TEST(ShaftCoupling, StiffMotorAndIdealSpeedSourceGiveTheSameTorque) {
  const std::string file = std::string(AUGUR_SOURCE_DIR) + "/scenarios/drum.yaml";
  const std::vector<std::string> common = {"time.end_s=0.7", "fill[0].count=500", "output.series_interval_s=0.002",
                                           "output.snapshot_interval_s=0"};
  std::vector<std::string> ideal = common, motor = common;
  ideal.push_back("machine.drive={type: speed, rpm: 30, ramp_s: 0.1, start_s: 0.2, rotor_inertia_kg_m2: 2.0e-6}");
  // a 370 W 4-pole motor through the 50:1 gearbox: its slip at this load is ~1e-4, i.e. "stiff"
  motor.push_back("machine.drive={type: induction, start_s: 0.2, nameplate: {power_W: 370, voltage_V: 400, frequency_Hz: 50, "
                  "poles: 4, rated_speed_rpm: 1380, breakdown_torque_ratio: 2.6, locked_rotor_torque_ratio: 2.3, "
                  "efficiency: 0.7, power_factor: 0.72, rotor_inertia_kg_m2: 0.0009}, starter: {type: direct, start_s: 0.2}}");
  const auto base = std::filesystem::temp_directory_path() / ("augur_test_coupling_" + std::to_string(::getpid()));
  MeanSe r[2];
  int k = 0;
  for (const auto& sets : {ideal, motor}) {
    const augur::app::Scenario sc = augur::app::load_scenario(file, sets);
    augur::app::RunOptions opt;
    opt.progress = false;
    opt.threads = 2;
    opt.out_dir = (base / std::to_string(k)).string();
    ASSERT_EQ(augur::app::run_scenario(sc, opt), 0);
    r[k] = window_mean(base / std::to_string(k) / "series.csv", 0.4, 0.7, 0.03);
    ++k;
  }
  std::filesystem::remove_all(base);
  EXPECT_LT(r[0].mean, 0) << "the bed resists the drum";
  EXPECT_NEAR(r[1].rpm, 30.0, 0.05) << "a stiff motor runs at (nearly) the set speed";
  EXPECT_NEAR(r[0].mean, r[1].mean, 3 * (r[0].se + r[1].se))
      << "ideal " << r[0].mean << " +- " << r[0].se << ", motor " << r[1].mean << " +- " << r[1].se;
}

}  // namespace
