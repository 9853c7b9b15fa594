// Drive-train parts (machine/parts.hpp) against analytic results: the shaft seal's breakaway
// and its Stribeck curve, the load-dependent bearing at a known load (on the train, and
// through the DEM exchange from a particle's weight), the spin-down of a shaft under fluid
// drag, and the gear backlash (rigid: free flight across the band, a plastic impact; compliant:
// the restitution of the no-tension spring–dashpot contact); their states in the checkpoint,
// their scenario keys and bounds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "app/runner.hpp"
#include "app/scenario.hpp"
#include "coupling/dem_shaft_exchange.hpp"
#include "dem/simulation.hpp"
#include "machine/parts.hpp"
#include "machine/shaft_train.hpp"
#include "machine/state_numbers.hpp"

using namespace augur;
using machine::Shaft;

namespace {

// An ideal train: no losses, no bearings, the given coupling (rigid unless k > 0).
machine::ShaftTrainParams ideal_train(double Jr, double Js, double N, double k = 0, double c = 0) {
  machine::ShaftTrainParams p;
  p.rotor_inertia_kg_m2 = Jr;
  p.screw_inertia_kg_m2 = Js;
  p.gear.ratio = N;
  p.gear.losses_on = false;
  p.coupling = {k > 0, k, c};
  return p;
}

double channel(const machine::ShaftTrain& t, const std::string& name) {
  for (const machine::Channel& c : t.channels())
    if (c.name == name) return c.value;
  ADD_FAILURE() << "no channel " << name;
  return 0;
}

template <class S>
S part_state(const machine::ShaftTrain& t, std::size_t i) {
  return std::get<S>(t.state().parts.at(i));
}

// the seal's law, written out here apart from machine/friction.cpp
double seal_law_Nm(double Tc, double Ts, double ws, double b, double eps, double w) {
  return -(std::tanh(w / eps) * (Tc + (Ts - Tc) * std::exp(-(w / ws) * (w / ws))) + b * w);
}

}  // namespace

// --- shaft seal ---------------------------------------------------------------------

// A slowly rising motor torque on a shaft held by the seal (rigid train, N = 1; from 0.95 T_S
// at 0.02 N m/s): the shaft creeps (|ω| of a few ε) until the torque reaches the breakaway
// torque T_S, then runs away.  The torque at which it passes 10 ε is T_S within 1 % (the creep
// branch's peak is T_S (1 − O((ε/ω_S)² ln²)), 0.9987 T_S here; the rest is the ramp's lead
// while the shaft gathers speed, √(2 J Δω r) with the Stribeck fall ΔT (10 ε/ω_S)² = Δω's
// torque, 0.5 %).  Then the steady torque at several speeds, driven by the speed source through a
// 3:1 gearbox, against the law: the motor supplies −T_seal(ω_s)/N, to round-off.
TEST(ShaftSeal, BreakawayTorqueStartsTheShaftAndTheSteadyTorqueIsTheLaw) {
  const double Tc = 0.5, Ts = 1.0, ws = 0.1, b = 0.01, eps = 1e-3;
  machine::ShaftSeal seal;
  seal.name = "shaft.seal";
  seal.friction = {Tc, Ts, ws, b, eps};
  machine::ShaftTrainParams p = ideal_train(0.01, 0.1, 1.0);
  p.parts = {seal};
  {
    machine::ShaftTrain t(p);
    const double h = t.max_step_s();
    EXPECT_NEAR(h, 0.5 * 0.1 / (Ts / eps + b), 1e-15) << "the seal bounds the step: h (T_S/eps + b) / J_s = 0.5";
    const double rate = 0.02;  // N m/s
    double T_break = 0, creep_max = 0;
    for (int k = 1; k <= static_cast<int>(5.0 / h); ++k) {
      const double T = 0.95 * Ts + rate * k * h;
      t.step(h, T, 0.0);
      if (T < 0.97 * Ts) creep_max = std::max(creep_max, std::fabs(t.screw_speed_rad_s()));
      if (t.screw_speed_rad_s() > 10 * eps) {
        T_break = T;
        break;
      }
    }
    std::printf("seal: breakaway at %.5f N m (T_S %.3g), creep below 0.97 T_S at most %.3g rad/s\n", T_break, Ts, creep_max);
    EXPECT_NEAR(T_break, Ts, 0.01 * Ts);
    EXPECT_LT(creep_max, 3 * eps) << "below the breakaway the shaft only creeps";
    // the runaway: once broken away the friction falls towards T_C and the shaft accelerates
    for (int k = 0; k < 20000 && t.screw_speed_rad_s() < ws; ++k) t.step(h, T_break, 0.0);
    EXPECT_GT(t.screw_speed_rad_s(), ws);
  }
  // steady torque at several speeds through a 3:1 gearbox
  p.gear.ratio = 3;
  for (double w : {0.005, 0.02, 0.05, 0.1, 0.2, 0.5, 2.0, -0.3}) {
    machine::ShaftTrain t(p);
    const double h = 1e-4;
    double Tm = 0;
    for (int k = 0; k < 100; ++k) Tm = t.step_at_speed(h, 3 * w, 0.0);
    const double law = seal_law_Nm(Tc, Ts, ws, b, eps, w);
    EXPECT_NEAR(Tm, -law / 3, 1e-12 * std::fabs(law)) << "speed " << w;
    EXPECT_NEAR(channel(t, "shaft.seal.torque_Nm"), law, 1e-12 * std::fabs(law));
  }
  // on the rotor: the same law at the rotor's speed, and the loss is its work
  seal.shaft = Shaft::rotor;
  seal.name = "drive.seal";
  p.parts = {seal};
  machine::ShaftTrain t(p);
  double Tm = 0;
  for (int k = 0; k < 1000; ++k) Tm = t.step_at_speed(1e-4, 0.6, 0.0);
  EXPECT_NEAR(Tm, -seal_law_Nm(Tc, Ts, ws, b, eps, 0.6), 1e-12);
  const auto e = t.energy();
  EXPECT_NEAR(e.motor_work_J, e.kinetic_J + channel(t, "drive.seal.loss_J"), 1e-12 * e.motor_work_J);
}

// --- load-dependent bearing -------------------------------------------------------------

// A constant known load on the screw, F_r = 300 N across the axis and F_a = 120 N along it,
// equivalent load P = X F_r + Y F_a (X = 1, Y = 0.5): (1) driven at constant speed, the bearing
// takes T = (T_0 + ½ μ P d) tanh(ω/ε) + b ω; (2) a free train spins down at the constant rate
// M / (J_s + N² J_r), M = T_0 + ½ μ P d, and stops at t = J ω₀ / M; its loss is the kinetic
// energy it had.
TEST(LoadBearing, TorqueOfAConstantKnownLoadIsTheSkfMoment) {
  machine::LoadBearing brg;
  brg.name = "shaft.load_bearing";
  brg.friction.name = brg.name;
  brg.friction.coulomb_torque_Nm = 0.02;
  brg.friction.friction_coefficient = 0.004;
  brg.friction.bore_diameter_m = 0.05;
  brg.friction.viscous_Nm_s_rad = 0.001;
  brg.friction.regularisation_speed_rad_s = 1e-3;
  brg.radial_factor = 1;
  brg.axial_factor = 0.5;
  const machine::ShaftLoad load{0.0, 120.0, 300.0};
  const double P = 300 + 0.5 * 120, M = 0.02 + 0.5 * 0.004 * P * 0.05;
  machine::ShaftTrainParams p = ideal_train(0.002, 0.05, 4.0);
  p.parts = {brg};
  for (double w : {0.01, 0.3, 3.0}) {
    machine::ShaftTrain t(p);
    double Tm = 0;
    for (int k = 0; k < 100; ++k) Tm = t.step_at_speed(1e-4, 4 * w, load);
    const double T = -(M * std::tanh(w / 1e-3) + 0.001 * w);
    EXPECT_NEAR(Tm, -T / 4, 1e-12 * std::fabs(T)) << "speed " << w;
    EXPECT_NEAR(channel(t, "shaft.load_bearing.load_N"), P, 1e-12 * P);
    EXPECT_NEAR(channel(t, "shaft.load_bearing.torque_Nm"), T, 1e-12 * std::fabs(T));
  }
  // free spin-down (viscous off: a constant deceleration)
  std::get<machine::LoadBearing>(p.parts[0]).friction.viscous_on = false;
  machine::ShaftTrain t(p);
  const double w0 = 2.0, J = 0.05 + 16 * 0.002, t_stop = J * w0 / M, h = 1e-4;
  t.set_speed(w0);
  EXPECT_LE(h, t.max_step_s(load));
  EXPECT_LT(t.max_step_s(load), t.max_step_s()) << "the load's friction bounds the step";
  const int n = static_cast<int>(0.5 * t_stop / h);
  for (int k = 0; k < n; ++k) t.step(h, 0.0, load);
  EXPECT_NEAR(t.screw_speed_rad_s(), w0 - M * n * h / J, 1e-9 * w0) << "constant deceleration M / J";
  for (int k = 0; k < n + static_cast<int>(0.05 * t_stop / h); ++k) t.step(h, 0.0, load);
  EXPECT_LT(std::fabs(t.screw_speed_rad_s()), 1e-3 * w0) << "stopped at t = J w0 / M = " << t_stop << " s";
  EXPECT_NEAR(channel(t, "shaft.load_bearing.loss_J"), 0.5 * J * w0 * w0 - t.energy().kinetic_J, 1e-12);
}

// Through the DEM exchange: one frictionless sphere resting on the inside of a drum (axis z,
// gravity −y) loads the drum's shaft with its weight m g across the axis; the exchange's mean
// radial force and the bearing's equivalent load are m g (the contact's settling aside: 1e-3).
TEST(LoadBearing, TheExchangeHandsTheWallForceToTheBearing) {
  dem::Model m;
  dem::Interaction in;
  in.friction = 0;
  in.restitution = 0.2;
  m.materials.add({"grains", 1e7, 0.3, 2500}, in);
  m.materials.set_all_interactions(in);
  m.domain.lo = {-0.06, -0.06, 0};
  m.domain.hi = {0.06, 0.06, 0.04};
  m.domain.periodic = {false, false, true};
  m.gravity_m_s2 = {0, -9.81, 0};
  dem::Wall drum = dem::Wall::cylinder("drum", {0, 0, 0}, {0, 0, 1}, 0.05, true, 0);
  drum.motion.kind = dem::WallMotion::Kind::external;
  m.walls.push_back(drum);
  m.dt_s = 5e-6;
  m.max_radius_m = 0.004;
  dem::Simulation sim(m, 5);
  const double R = 0.004, mass = 2500 * 4.0 / 3.0 * std::numbers::pi * R * R * R;
  sim.add_particle(0, R, {0, -0.05 + R, 0.02}, {0, 0, 0}, {0, 0, 0});

  machine::ShaftTrainParams tp = ideal_train(2e-4, 1e-4, 1.0, 5.0, 1e-4);
  machine::LoadBearing brg;
  brg.name = "shaft.load_bearing";
  brg.friction.name = brg.name;
  brg.friction.friction_coefficient = 0.005;
  brg.friction.bore_diameter_m = 0.02;
  brg.radial_factor = 1;
  brg.axial_factor = 3;  // nothing along the axis: no part of the load
  tp.parts = {brg};
  machine::ShaftTrain train(tp);
  ASSERT_TRUE(train.uses_load_forces());
  coupling::ShaftCouplingParams cp;
  cp.wall = 0;
  cp.axis_point_m = {0, 0, 0};
  cp.axis = {0, 0, 1};
  coupling::ShaftCoupling c(sim, train, cp, {[](double, double, double) { return 0.0; }, {}});
  c.begin();
  EXPECT_EQ(c.save().size(), machine::field_count<coupling::ShaftCouplingState>() + machine::field_count<coupling::WallForceState>());
  for (int k = 0; k < 20000; ++k) c.step();
  const double W = mass * 9.81;
  EXPECT_NEAR(c.radial_force_N(), W, 1e-3 * W);
  EXPECT_LT(c.axial_force_N(), 1e-9 * W);
  EXPECT_NEAR(channel(train, "shaft.load_bearing.load_N"), W, 1e-3 * W);
  std::printf("exchange: radial force %.9g N, weight %.9g N\n", c.radial_force_N(), W);
}

// --- fluid drag ----------------------------------------------------------------------

// A free rigid train (N = 5) spins down under the drag alone: linear drag c₁ on the screw,
// ω_s(t) = ω₀ exp(−c₁ t / J) with J = J_s + N² J_r; quadratic c₂, ω₀ / (1 + c₂ ω₀ t / J);
// drag on the rotor, the same with J = J_r + J_s / N² and the rotor's speed.  The explicit
// step's error is t h (c/J)²/2 (linear), 2e-4 here; the loss is the kinetic energy given up,
// to round-off (the trapezoid of the train's powers).
TEST(FluidDrag, FreeShaftSpinsDownAsTheAnalyticDecay) {
  const double Jr = 0.002, Js = 0.05, N = 5, h = 1e-4;
  struct Case {
    Shaft shaft;
    double c1, c2;
  };
  for (const Case& cs : {Case{Shaft::screw, 0.2, 0}, Case{Shaft::screw, 0, 0.05}, Case{Shaft::rotor, 0.004, 0}, Case{Shaft::rotor, 0, 1e-4}}) {
    machine::FluidDrag d;
    d.name = cs.shaft == Shaft::screw ? "shaft.drag" : "drive.drag";
    d.shaft = cs.shaft;
    d.law = {cs.c1, cs.c2};
    machine::ShaftTrainParams p = ideal_train(Jr, Js, N);
    p.parts = {d};
    machine::ShaftTrain t(p);
    const double J = cs.shaft == Shaft::screw ? Js + N * N * Jr : Jr + Js / (N * N);
    const double w0 = cs.shaft == Shaft::screw ? 10.0 : 50.0;
    t.set_speed(cs.shaft == Shaft::screw ? w0 : w0 / N);
    const double E0 = t.energy().kinetic_J;
    double worst = 0;
    for (int k = 1; k <= 10000; ++k) {
      t.step(h, 0.0, 0.0);
      if (k % 1000) continue;
      const double time = k * h, w = cs.shaft == Shaft::screw ? t.screw_speed_rad_s() : t.rotor_speed_rad_s();
      const double exact = cs.c1 > 0 ? w0 * std::exp(-cs.c1 * time / J) : w0 / (1 + cs.c2 * w0 * time / J);
      worst = std::max(worst, std::fabs(w / exact - 1));
    }
    std::printf("drag on the %s, c1 %g c2 %g: spin-down within %.2e of the analytic decay\n",
                cs.shaft == Shaft::screw ? "screw" : "rotor", cs.c1, cs.c2, worst);
    EXPECT_LT(worst, 1e-3);
    EXPECT_GT(E0 - t.energy().kinetic_J, 0.5 * E0) << "the drag has taken most of the energy";
    EXPECT_NEAR(channel(t, d.name + ".loss_J"), E0 - t.energy().kinetic_J, 1e-12 * E0);
  }
}

// --- gear backlash ------------------------------------------------------------------------

// Rigid coupling, play 2β = 0.02 rad at the gearbox output (4:1), a screw held by Coulomb
// bearing friction T_f = 0.3 N m, motor torque +T then −T (T = 0.1 N m; N T = 0.4 > T_f):
//  1. from the middle of the band the rotor turns alone (a = T/J_r) and the screw stays
//     exactly still until θ_r/N = β, at t₁ = √(2 N β J_r / T); the teeth meet in a plastic
//     impact: momentum J_s ω_s + N J_r ω_r kept, the loss ½ J_red (ω_r/N)², J_red = N² J_r J_s/(N² J_r + J_s);
//     then both turn as one (ω_r = N ω_s);
//  2. the torque reverses: the teeth part at once, the screw stops on its bearing, and stays
//     still while the rotor crosses the whole band back; at −β the teeth meet again and the
//     screw follows backwards.
// Energy: motor work = kinetic energy + bearing loss + impact losses, to round-off.
TEST(GearBacklash, RigidTrainCrossesTheBandThenFollows) {
  const double Jr = 0.002, Js = 0.05, N = 4, play = 0.02, beta = 0.01, T = 0.1, Tf = 0.3, h = 1e-5;
  machine::ShaftTrainParams p = ideal_train(Jr, Js, N);
  p.screw_bearing = {"screw", true, Tf, 0, 0, false, 0, 1e-3};
  machine::GearBacklash g;
  g.name = "coupling.backlash";
  g.play_rad = play;
  p.parts = {g};
  machine::ShaftTrain t(p);
  ASSERT_GE(t.max_step_s(), h);
  auto bl = [&] { return part_state<machine::GearBacklashState>(t, 0); };
  // 1. across the band from its middle
  const double t1 = std::sqrt(2 * N * beta * Jr / T);
  int k = 0;
  while (bl().contact == 0 && k < 100000) {
    const double wr_before = t.rotor_speed_rad_s();
    t.step(h, T, 0.0);
    ++k;
    if (bl().contact == 0) {
      ASSERT_EQ(t.screw_angle_rad(), 0.0) << "step " << k;
      ASSERT_EQ(t.screw_speed_rad_s(), 0.0) << "step " << k;
    } else {  // the impact, in this step
      const double wr = wr_before + T / Jr * h;  // the rotor's speed at the end of the step, before the impact
      const double Jred = N * N * Jr * Js / (N * N * Jr + Js);
      EXPECT_NEAR(Js * t.screw_speed_rad_s() + N * Jr * t.rotor_speed_rad_s(), N * Jr * wr, 1e-12 * N * Jr * wr) << "momentum";
      EXPECT_NEAR(bl().impact_loss_J, 0.5 * Jred * (wr / N) * (wr / N), 1e-12) << "plastic impact";
      EXPECT_EQ(bl().contact, 1);
      EXPECT_NEAR(bl().gap_rad, beta, 1e-15);
    }
  }
  std::printf("backlash (rigid): contact at %.6f s, free flight %.6f s\n", k * h, t1);
  EXPECT_NEAR(k * h, t1, 2 * h);
  for (int i = 0; i < 2000; ++i) t.step(h, T, 0.0);  // following
  EXPECT_EQ(bl().contact, 1);
  EXPECT_NEAR(t.rotor_speed_rad_s(), N * t.screw_speed_rad_s(), 1e-12 * t.rotor_speed_rad_s());
  EXPECT_GT(t.screw_speed_rad_s(), 0.2);
  // 2. reversed
  double t_part = -1, t_still = -1, t_contact = -1, angle_still = 0, creep = 0;
  for (int i = 1; i <= 30000; ++i) {
    t.step(h, -T, 0.0);
    const double time = i * h;
    if (t_part < 0 && bl().contact == 0) t_part = time;
    if (t_still < 0 && t_part >= 0 && std::fabs(t.screw_speed_rad_s()) < 1e-3) t_still = time, angle_still = t.screw_angle_rad();
    if (t_still >= 0 && t_contact < 0) creep = std::max(creep, std::fabs(t.screw_angle_rad() - angle_still));
    if (t_contact < 0 && bl().contact == -1) t_contact = time;
  }
  std::printf("backlash (rigid) reversed: teeth part at %.5f s, screw still at %.5f s, contact again at %.5f s; "
              "the screw turned %.2e rad meanwhile\n", t_part, t_still, t_contact, creep);
  EXPECT_NEAR(t_part, h, 0.5 * h) << "the teeth part at once";
  ASSERT_GT(t_still, 0);
  ASSERT_GT(t_contact, t_still) << "the screw stops before the rotor has crossed the band";
  EXPECT_LT(creep, 1e-4) << "the output stays still while the input crosses the band";
  EXPECT_NEAR(bl().gap_rad, -beta, 1e-15);
  EXPECT_LT(t.screw_speed_rad_s(), -0.05) << "then it follows backwards";
  EXPECT_NEAR(t.rotor_speed_rad_s(), N * t.screw_speed_rad_s(), 1e-12 * std::fabs(t.rotor_speed_rad_s()));
  const auto e = t.energy();
  const double loss = bl().impact_loss_J;
  EXPECT_GT(loss, 0);
  EXPECT_NEAR(e.motor_work_J, e.kinetic_J + e.bearing_loss_J + loss, 1e-9 * e.motor_work_J);
  EXPECT_EQ(channel(t, "coupling.backlash.loss_J"), loss);
}

// Compliant coupling (k, c) behind the band: the impact at its end is the spring–dashpot
// contact that cannot pull.  (1) An isolated impact, the rotor coasting into a screw at rest:
// the relative speed at the gearbox output comes back reversed by the restitution of the
// no-tension linear dashpot, e = exp(−ζ/√(1−ζ²) (π − atan(2ζ√(1−ζ²)/(1 − 2ζ²)))) for ζ < 1/√2
// (Schwager & Pöschel, Granular Matter 9 (2007) 465), ζ = c / (2√(k J_red)); momentum is kept;
// the relative kinetic energy lost, ½ J_red Δω₀² (1 − e²), is the coupling damper's loss (the
// energy balance of the impact), the spring gives back all it took.  (2) The motor torque
// reversing as for the rigid train: the screw stays exactly still until the twist reaches the
// band's end, then follows; motor work = kinetic + spring + damping + bearing within 1e-4.
TEST(GearBacklash, CompliantImpactHasTheDashpotRestitution) {
  const double Jr = 0.002, Js = 0.05, N = 4, play = 0.02, beta = 0.01, k = 500, h = 2e-6;
  const double Jred = N * N * Jr * Js / (N * N * Jr + Js);
  machine::GearBacklash g;
  g.name = "coupling.backlash";
  g.play_rad = play;
  for (double zeta : {0.1, 0.4}) {
    const double c = 2 * zeta * std::sqrt(k * Jred);
    machine::ShaftTrainParams p = ideal_train(Jr, Js, N, k, c);
    p.parts = {g};
    machine::ShaftTrain t(p);
    ASSERT_GE(t.max_step_s(), h);
    const double dw0 = 1.0;
    machine::ShaftTrainState s = t.state();
    s.rotor_speed_rad_s = N * dw0;  // the gearbox output at 1 rad/s, the screw at rest, the teeth mid-band
    t.set_state(s);
    const double L0 = Js * t.screw_speed_rad_s() + N * Jr * t.rotor_speed_rad_s();
    bool touched = false;
    int steps = 0;
    auto contact = [&] { return part_state<machine::GearBacklashState>(t, 0).contact; };
    while (steps < 200000 && !(touched && contact() == 0)) {
      t.step(h, 0.0, 0.0);
      ++steps;
      touched = touched || contact() != 0;
    }
    for (int i = 0; i < 10; ++i) t.step(h, 0.0, 0.0);  // apart
    const double dw1 = t.rotor_speed_rad_s() / N - t.screw_speed_rad_s();
    const double r = zeta / std::sqrt(1 - zeta * zeta);
    const double e = std::exp(-r * (std::numbers::pi - std::atan(2 * zeta * std::sqrt(1 - zeta * zeta) / (1 - 2 * zeta * zeta))));
    const auto en = t.energy();
    const double lost = 0.5 * Jred * (dw0 * dw0 - dw1 * dw1);
    std::printf("backlash (compliant) zeta %.2f: restitution %.5f, analytic %.5f; relative energy lost %.6g J, damper %.6g J\n",
                zeta, -dw1 / dw0, e, lost, en.coupling_damping_loss_J);
    EXPECT_NEAR(-dw1 / dw0, e, 2e-3);
    EXPECT_NEAR(Js * t.screw_speed_rad_s() + N * Jr * t.rotor_speed_rad_s(), L0, 1e-10 * L0) << "momentum";
    EXPECT_NEAR(en.coupling_damping_loss_J, lost, 2e-3 * lost) << "the impact's loss is the damper's";
    EXPECT_EQ(en.coupling_elastic_J, 0.0) << "apart: the spring holds nothing";
    EXPECT_NEAR(en.kinetic_J + en.coupling_damping_loss_J, 0.5 * N * N * Jr * dw0 * dw0, 1e-3 * en.coupling_damping_loss_J);
  }
  // (2) reversing motor torque
  const double T = 0.1, Tf = 0.3, c = 2 * 0.5 * std::sqrt(k * Jred);
  machine::ShaftTrainParams p = ideal_train(Jr, Js, N, k, c);
  p.parts = {g};
  p.screw_bearing = {"screw", true, Tf, 0, 0, false, 0, 1e-3};
  machine::ShaftTrain t(p);
  const double h2 = std::min(1e-5, t.max_step_s());
  const double t1 = std::sqrt(2 * N * beta * Jr / T);
  int n = 0;
  while (part_state<machine::GearBacklashState>(t, 0).contact == 0) {
    t.step(h2, T, 0.0);
    ++n;
    if (part_state<machine::GearBacklashState>(t, 0).contact == 0) {
      ASSERT_EQ(t.screw_speed_rad_s(), 0.0);
    }
  }
  EXPECT_NEAR(n * h2, t1, 2 * h2);
  for (int i = 0; i < 6000; ++i) t.step(h2, T, 0.0);
  EXPECT_GT(t.screw_speed_rad_s(), 0.05) << "it follows";
  for (int i = 0; i < 30000; ++i) t.step(h2, -T, 0.0);
  EXPECT_LT(t.screw_speed_rad_s(), -0.02) << "it follows backwards after the band";
  const auto e = t.energy();
  EXPECT_NEAR(e.motor_work_J, e.kinetic_J + e.coupling_elastic_J + e.coupling_damping_loss_J + e.bearing_loss_J,
              1e-4 * std::fabs(e.motor_work_J));
}

// --- the list: state, checkpoint, bounds --------------------------------------------------

// Every part's state is in the train's save() after its own 15 numbers, and load() restores
// it: a train loaded from another's numbers continues bitwise.  No parts: 15 numbers as before.
TEST(MachineParts, StatesAreInTheTrainsCheckpoint) {
  machine::ShaftTrainParams p = ideal_train(0.002, 0.05, 4.0, 300, 0.5);
  EXPECT_EQ(machine::ShaftTrain(p).save().size(), 15u);
  machine::ShaftSeal seal;
  seal.name = "shaft.seal";
  seal.friction = {0.05, 0.08, 0.2, 0.001, 1e-3};
  machine::FluidDrag drag;
  drag.name = "drive.drag";
  drag.shaft = Shaft::rotor;
  drag.law = {1e-4, 1e-5};
  machine::GearBacklash g;
  g.name = "coupling.backlash";
  g.play_rad = 0.01;
  machine::LoadBearing brg;
  brg.name = "shaft.load_bearing";
  brg.friction.name = brg.name;
  brg.friction.friction_coefficient = 0.003;
  brg.friction.bore_diameter_m = 0.03;
  p.parts = {seal, drag, g, brg};
  machine::ShaftTrain a(p), b(p);
  const machine::ShaftLoad load{-0.05, 10, 40};
  for (int k = 0; k < 3000; ++k) a.step(2e-5, 0.3, load);
  const std::vector<double> v = a.save();
  EXPECT_EQ(v.size(), 15u + 2 + 2 + 4 + 3);
  b.load(v);
  EXPECT_EQ(b.save(), v);
  for (int k = 0; k < 500; ++k) a.step(2e-5, 0.3, load), b.step(2e-5, 0.3, load);
  EXPECT_EQ(b.save(), a.save());
  EXPECT_THROW(b.load(std::vector<double>(v.begin(), v.end() - 1)), std::invalid_argument);
  EXPECT_THROW(machine::ShaftTrain(ideal_train(0.002, 0.05, 4.0, 300, 0.5)).load(v), std::invalid_argument);
  // channels: each part's own, then its loss
  std::vector<std::string> names;
  for (const machine::Channel& c : a.channels()) names.push_back(c.name);
  EXPECT_EQ(names, (std::vector<std::string>{"shaft.seal.torque_Nm", "shaft.seal.loss_J", "drive.drag.torque_Nm",
                                             "drive.drag.loss_J", "coupling.backlash.gap_rad", "coupling.backlash.contact",
                                             "coupling.backlash.loss_J", "shaft.load_bearing.load_N",
                                             "shaft.load_bearing.torque_Nm", "shaft.load_bearing.loss_J"}));
  EXPECT_EQ(a.energy_terms().size(), 4u);
  // two of a name, two backlashes, a bad part: refused
  machine::ShaftTrainParams q = p;
  q.parts.push_back(seal);
  EXPECT_THROW(machine::ShaftTrain{q}, std::invalid_argument);
  q.parts = {g, g};
  std::get<machine::GearBacklash>(q.parts[1]).name = "other";
  EXPECT_THROW(machine::ShaftTrain{q}, std::invalid_argument);
  q.parts = {seal};
  std::get<machine::ShaftSeal>(q.parts[0]).friction.breakaway_torque_Nm = 0.01;  // below the Coulomb torque
  EXPECT_THROW(machine::ShaftTrain{q}, std::invalid_argument);
}

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("test setup: '" + from + "' not in the scenario");
  return text.replace(at, from.size(), to);
}

std::string error_of(const std::string& text) {
  try {
    app::parse_scenario(text, "case.yaml");
  } catch (const app::ScenarioError& e) {
    return e.what();
  }
  return "(no error)";
}

const std::string kBearingLine = "    bearing: {coulomb_Nm: 0.002, viscous_Nm_s: 1.0e-4}\n";
const std::string kCouplingLine = "  coupling: {stiffness_Nm_rad: 20, damping_Nm_s_rad: 0.1, interval_steps: 10}\n";
const std::string kDriveLine = "  drive: {type: speed, rpm: 30, ramp_s: 0.3, start_s: 0.3, rotor_inertia_kg_m2: 2.0e-6}\n";

// the demo drum with every part on
std::string drum_with_parts(const std::string& seal = "{coulomb_Nm: 0.002, breakaway_Nm: 0.004, stribeck_speed_rad_s: 0.3}",
                            const std::string& backlash = "{play_rad: 0.02}") {
  std::string d = slurp(std::string(AUGUR_SOURCE_DIR) + "/scenarios/drum.yaml");
  d = replace(d, kBearingLine,
              kBearingLine + "    seal: " + seal + "\n    load_bearing: {friction_coefficient: 0.005, bore_diameter_m: 0.02}\n" +
                  "    drag: {linear_Nm_s: 1.0e-4, quadratic_Nm_s2: 1.0e-4}\n");
  d = replace(d, kCouplingLine,
              "  coupling:\n    stiffness_Nm_rad: 20\n    damping_Nm_s_rad: 0.1\n    interval_steps: 10\n    backlash: " + backlash + "\n");
  d = replace(d, kDriveLine,
              "  drive:\n    type: speed\n    rpm: 30\n    ramp_s: 0.3\n    start_s: 0.3\n    rotor_inertia_kg_m2: 2.0e-6\n"
              "    seal: {coulomb_Nm: 1.0e-5}\n    drag: {linear_Nm_s: 1.0e-8}\n");
  return d;
}

}  // namespace

// The machine section's keys: each part read with its values; absent (every shipped scenario)
// or enabled: false, no part; bad values refused with file:line: key: value; expected ...
TEST(MachineParts, ScenarioKeysAndBounds) {
  for (const char* f : {"drum", "screw_conveyor", "screw_startup_dol", "screw_startup_vfd", "screw_blocked_outlet", "perlite_screw",
                        "fish_feeder"}) {
    const app::Scenario sc = app::load_scenario(std::string(AUGUR_SOURCE_DIR) + "/scenarios/" + f + ".yaml");
    EXPECT_TRUE(sc.machine->train.parts.empty()) << f;
  }
  const app::Scenario sc = app::parse_scenario(drum_with_parts(), "case.yaml");
  const auto& parts = sc.machine->train.parts;
  ASSERT_EQ(parts.size(), 6u);
  std::vector<std::string> names;
  for (const machine::Part& p : parts) names.push_back(machine::part_name(p));
  EXPECT_EQ(names, (std::vector<std::string>{"shaft.seal", "shaft.load_bearing", "shaft.drag", "coupling.backlash", "drive.seal",
                                             "drive.drag"}));
  const auto& seal = std::get<machine::ShaftSeal>(parts[0]);
  EXPECT_EQ(seal.shaft, Shaft::screw);
  EXPECT_EQ(seal.friction.breakaway_torque_Nm, 0.004);
  EXPECT_EQ(seal.friction.stribeck_speed_rad_s, 0.3);
  EXPECT_EQ(std::get<machine::LoadBearing>(parts[1]).friction.bore_diameter_m, 0.02);
  EXPECT_EQ(std::get<machine::FluidDrag>(parts[2]).law.quadratic_Nm_s2_rad2, 1.0e-4);
  EXPECT_EQ(std::get<machine::GearBacklash>(parts[3]).play_rad, 0.02);
  EXPECT_EQ(std::get<machine::ShaftSeal>(parts[4]).shaft, Shaft::rotor);
  EXPECT_EQ(std::get<machine::ShaftSeal>(parts[4]).friction.breakaway_torque_Nm, 1.0e-5) << "default: the Coulomb torque";
  EXPECT_TRUE(app::parse_scenario(drum_with_parts("{coulomb_Nm: 0.002, enabled: false}"), "case.yaml").machine->train.parts.size() == 5);
  bool listed = false;
  for (const app::ScenarioParam& p : sc.params) listed = listed || p.path == "machine.shaft.seal.stribeck_speed_rad_s";
  EXPECT_TRUE(listed) << "augur params lists the parts' keys";
  struct Bad {
    std::string seal, backlash, expect;
  };
  const std::vector<Bad> bad = {
      {"{coulomb_Nm: 0.004, breakaway_Nm: 0.002}", "{play_rad: 0.02}",
       R"(^case\.yaml:\d+: machine\.shaft\.seal\.breakaway_Nm: '0\.002'; expected a breakaway torque >= coulomb_Nm = 0\.004 N m)"},
      {"{coulomb_Nm: -1}", "{play_rad: 0.02}", R"(^case\.yaml:\d+: machine\.shaft\.seal\.coulomb_Nm: '-1'; expected a sliding)"},
      {"{coulomb_Nm: 0.002, stribeck_speed_rad_s: 0.005}", "{play_rad: 0.02}",
       R"(machine\.shaft\.seal\.stribeck_speed_rad_s: '0\.005'; expected a Stribeck speed >= 10 x smooth_rad_s = 0\.01 rad/s)"},
      {"{coulomb_Nm: 0}", "{play_rad: 0.02}", R"(machine\.shaft\.seal\.breakaway_Nm: .*expected a seal with some friction)"},
      {"{coulomb_Nm: 0.002, breakway_Nm: 0.004}", "{play_rad: 0.02}",
       R"(machine\.shaft\.seal\.breakway_Nm: unknown key; .*did you mean 'breakaway_Nm')"},
      {"{coulomb_Nm: 0.002}", "{play_rad: 2}", R"(^case\.yaml:\d+: machine\.coupling\.backlash\.play_rad: '2'; expected the dead band 2 beta in \(0, 1\] rad)"},
      {"{coulomb_Nm: 0.002}", "{}", R"(machine\.coupling\.backlash\.play_rad: \(nothing\); expected a number \(required\))"},
  };
  for (const Bad& b : bad) {
    const std::string msg = error_of(drum_with_parts(b.seal, b.backlash));
    EXPECT_TRUE(std::regex_search(msg, std::regex(b.expect))) << "got      " << msg << "\nexpected " << b.expect;
  }
  // the bearing and the drag
  std::string d = drum_with_parts();
  EXPECT_TRUE(std::regex_search(error_of(replace(d, "friction_coefficient: 0.005", "friction_coefficient: 0")),
                                std::regex(R"(machine\.shaft\.load_bearing\.friction_coefficient: '0'; expected a friction coefficient in \(0, 1\])")));
  EXPECT_TRUE(std::regex_search(error_of(replace(d, ", bore_diameter_m: 0.02", "")),
                                std::regex(R"(machine\.shaft\.load_bearing\.bore_diameter_m: \(nothing\); expected a number \(required\))")));
  EXPECT_TRUE(std::regex_search(error_of(replace(d, "{linear_Nm_s: 1.0e-4, quadratic_Nm_s2: 1.0e-4}", "{linear_Nm_s: 0}")),
                                std::regex(R"(machine\.shaft\.drag\.linear_Nm_s: '0'; expected a drag: linear_Nm_s or quadratic_Nm_s2 > 0)")));
  EXPECT_TRUE(std::regex_search(error_of(replace(d, "    seal: {coulomb_Nm: 1.0e-5}\n", "    load_bearing: {friction_coefficient: 0.01, bore_diameter_m: 0.01}\n")),
                                std::regex(R"(machine\.drive\.load_bearing: unknown key)")))
      << "the load-dependent bearing sits on the shaft, whose load the DEM gives";
}

// A run with every part on resumes bitwise (their states, and the exchange's wall-force sums,
// are in the checkpoint and the state hash), and its series carry the parts' channels.
TEST(MachineParts, RunWithEveryPartResumesBitwise) {
  const std::vector<std::string> sets = {"time.end_s=0.03", "fill[0].count=300", "machine.drive.start_s=0",
                                         "machine.drive.ramp_s=0.01", "output.series_interval_s=0.001"};
  const app::Scenario sc = app::parse_scenario(drum_with_parts(), std::string(AUGUR_SOURCE_DIR) + "/scenarios/drum.yaml", sets);
  const auto root = std::filesystem::temp_directory_path() / ("augur_test_parts_" + std::to_string(::getpid()));
  const auto a = root / "whole", b = root / "resumed";
  std::filesystem::remove_all(root);
  app::RunOptions opt;
  opt.progress = false;
  opt.threads = 1;
  opt.out_dir = a.string();
  ASSERT_EQ(app::run_scenario(sc, opt), 0);
  opt.out_dir = b.string();
  opt.interrupt_after_steps = 777;  // inside a coupling interval
  ASSERT_EQ(app::run_scenario(sc, opt), app::kExitInterrupted);
  opt.interrupt_after_steps = -1;
  ASSERT_EQ(app::resume_run(b.string(), opt), 0);
  const std::string sa = slurp((a / "summary.json").string()), sb = slurp((b / "summary.json").string());
  const std::regex hash(R"("state_hash": "?([0-9a-fx]+))");
  std::smatch ma, mb;
  ASSERT_TRUE(std::regex_search(sa, ma, hash) && std::regex_search(sb, mb, hash)) << sa;
  EXPECT_EQ(ma[1], mb[1]);
  const std::string series = slurp((a / "series.csv").string());
  EXPECT_EQ(series, slurp((b / "series.csv").string()));
  for (const char* col : {"shaft.seal.torque_Nm", "shaft.load_bearing.load_N", "shaft.drag.loss_J", "coupling.backlash.gap_rad",
                          "drive.seal.loss_J", "drive.drag.torque_Nm"})
    EXPECT_NE(series.substr(0, series.find('\n')).find(col), std::string::npos) << col;
  std::filesystem::remove_all(root);
}
