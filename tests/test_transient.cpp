// Start-up and overload metrics (app/transient.hpp): the definitions on synthetic series with
// known answers, and a no-load direct-on-line start against J dω/dt = T_motor(ω).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "app/runner.hpp"
#include "app/scenario.hpp"
#include "app/transient.hpp"
#include "machine/drive.hpp"

namespace {

namespace fs = std::filesystem;
using augur::app::TransientInputs;
using augur::app::TransientMetrics;
using augur::app::transient_metrics;

// Rows every 1 ms on [0, 1] s: the screw is still until t0 = 0.1 s, then ramps linearly to
// 100 rpm at 0.2 s; the coupling torque is 5 N m while breaking away (t < 0.11 s), 1 N m
// running, with a 3 N m spike at 0.5 s; the motor current is 6 A at standstill, 1 A running.
augur::io::SeriesTable ramp_series() {
  augur::io::SeriesTable t;
  t.names = {"time_s", "shaft_speed_rpm", "motor_torque_Nm", "coupling_torque_Nm", "shaft_torque_dem_Nm", "motor_current_A"};
  for (int k = 0; k <= 1000; ++k) {
    const double s = k * 1e-3;
    const double w = std::clamp(k - 100, 0, 100);  // rpm, exact at every row
    const double Tc = k < 100 ? 0 : k < 110 ? 5 : (k == 500 ? 3 : 1);
    const double I = k < 100 ? 0 : w < 50 ? 6 : 1;
    t.rows.push_back({s, w, 0.1 * Tc, Tc, -0.8 * Tc, I});
  }
  return t;
}

TEST(Transient, DefinitionsOnARampWithKnownAnswers) {
  TransientInputs in;
  in.t_start_s = 0.1;
  in.window_start_s = 0.5;
  const TransientMetrics m = transient_metrics(ramp_series(), in);
  EXPECT_DOUBLE_EQ(m.reference_speed_rpm, 100);
  EXPECT_DOUBLE_EQ(m.breakaway_torque_Nm, 5);          // over [0.1, 0.11]: 10 rpm at 0.11 s
  EXPECT_DOUBLE_EQ(m.breakaway_load_torque_Nm, 4);
  EXPECT_NEAR(m.breakaway_time_s, 0.01, 1e-12);
  EXPECT_NEAR(m.time_to_95pct_speed_s, 0.095, 1e-12);  // 95 rpm at 0.195 s
  EXPECT_DOUBLE_EQ(m.peak_shaft_torque_Nm, 5);
  EXPECT_NEAR(m.peak_shaft_torque_time_s, 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(m.peak_motor_torque_Nm, 0.5);
  EXPECT_DOUBLE_EQ(m.peak_current_A, 6);
  EXPECT_FALSE(m.tripped);
  EXPECT_TRUE(std::isnan(m.trip_time_s));
  EXPECT_TRUE(std::isnan(m.limiter_time_s));
}

// After a trip the speed decays; the reference is the largest speed before the trip, not the
// steady-window mean (which would be near 0).
TEST(Transient, TripTimeAndReferenceBeforeTheTrip) {
  augur::io::SeriesTable t = ramp_series();
  for (auto& r : t.rows)
    if (r[0] > 0.6) r[1] = std::max(0.0, 100 - 500 * (r[0] - 0.6)), r[5] = 0, r[3] = 0;
  TransientInputs in;
  in.t_start_s = 0.1;
  in.window_start_s = 0.5;
  in.tripped = true;
  in.t_trip_s = 0.6;
  in.trip_reason = "overcurrent";
  const TransientMetrics m = transient_metrics(t, in);
  EXPECT_DOUBLE_EQ(m.reference_speed_rpm, 100);
  EXPECT_NEAR(m.time_to_95pct_speed_s, 0.095, 1e-12);
  EXPECT_DOUBLE_EQ(m.time_to_trip_s, 0.5);
  EXPECT_EQ(m.trip_reason, "overcurrent");
}

TEST(Transient, ShearPinBreakAndClutchSlipAtRowResolution) {
  augur::io::SeriesTable t = ramp_series();
  for (auto& r : t.rows)
    if (r[0] >= 0.7) r[3] = 0;  // pin gone: nothing transmitted from 0.7 s
  TransientInputs in;
  in.t_start_s = 0.1;
  in.window_start_s = 0.5;
  in.limiter_limit_Nm = 4.5;
  in.limiter_is_shear_pin = true;
  in.limiter_broken = true;
  TransientMetrics m = transient_metrics(t, in);
  EXPECT_NEAR(m.limiter_time_s, 0.7, 1e-12);
  EXPECT_NEAR(m.time_to_limiter_s, 0.6, 1e-12);
  // the clutch: first row at 0.99 of its limit (the 5 N m breakaway at 0.1 s)
  in.limiter_is_shear_pin = false;
  in.limiter_broken = false;
  m = transient_metrics(ramp_series(), in);
  EXPECT_NEAR(m.limiter_time_s, 0.1, 1e-12);
}

TEST(Transient, SeriesWithoutMachineColumnsIsRefused) {
  augur::io::SeriesTable t;
  t.names = {"time_s", "particles"};
  EXPECT_THROW(transient_metrics(t, TransientInputs{}), std::runtime_error);
}

// A no-load DOL start of the 15 W motor of scenarios/screw_startup_dol.yaml (one grain in the
// trough, bearings and gear losses off, a rigid coupling).  The train is then one inertia,
// J = J_rotor + J_screw/N², and the time to 95 % speed is t = ∫ J dω/T(ω) from 0 to 0.95 ω_ref
// with T(ω) the fitted circuit's torque (quasi-static, as the drive model).  The peak current
// is the circuit's locked-rotor current (the first row after switch-on).
// Tolerances: 2 % on the time (series rows every 0.22 ms of a 38 ms start: 0.6 %; the staggered
// exchange every interval_steps: < 0.5 %); 1 % on the current (the first row is ≤ 0.2 ms in).
TEST(Transient, NoLoadDirectOnLineStartMatchesTheTorqueIntegral) {
  const std::string file = std::string(AUGUR_SOURCE_DIR) + "/scenarios/screw_startup_dol.yaml";
  const augur::app::Scenario sc = augur::app::load_scenario(
      file, {"time.end_s=0.1", "fill[0].mass_kg=0.0015", "inlets[0].start_s=10", "machine.drive.start_s=0.01",
             "machine.shaft.bearing.enabled=false", "machine.gearbox.efficiency=1",
             "machine.coupling={type: rigid, interval_steps: 2}",
             "output.series_interval_s=0.0002", "output.snapshot_interval_s=0"});
  const fs::path dir = fs::temp_directory_path() / ("augur_test_transient_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  augur::app::RunOptions opt;
  opt.progress = false;
  opt.out_dir = dir.string();
  ASSERT_EQ(augur::app::run_scenario(sc, opt), 0);
  const augur::io::SeriesTable series = augur::io::read_series_csv(dir / "series.csv");
  TransientInputs in;
  in.t_start_s = 0.01;
  in.window_start_s = 0.05;
  const TransientMetrics m = transient_metrics(series, in);

  const auto& ms = *sc.machine;
  const auto& motor = std::get<augur::machine::InductionDrive>(ms.motor.motor).motor;
  const double N = ms.train.gear.ratio, J = ms.train.rotor_inertia_kg_m2 + ms.train.screw_inertia_kg_m2 / (N * N);
  const auto supply = augur::machine::rated_supply(motor);
  const double w_end = 0.95 * m.reference_speed_rpm * N * std::numbers::pi / 30;
  double t = 0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {  // midpoint rule
    const double w = (k + 0.5) * w_end / n;
    t += J * (w_end / n) / augur::machine::induction_operating_point(motor, supply, w).torque_Nm;
  }
  const double I_lr = augur::machine::induction_at_slip(motor, supply, 1.0).current_A;
  std::printf("no-load DOL: time to 95 %% speed %.5g s (analytic %.5g s), current peak %.5g A (locked rotor %.5g A)\n",
              m.time_to_95pct_speed_s, t, m.peak_current_A, I_lr);
  EXPECT_NEAR(m.time_to_95pct_speed_s, t, 0.02 * t);
  EXPECT_NEAR(m.peak_current_A, I_lr, 0.01 * I_lr);
  EXPECT_LE(m.peak_current_A, I_lr * (1 + 1e-9));
  // the reference is the no-load speed: synchronous less the slip of the one grain's drag
  EXPECT_NEAR(m.reference_speed_rpm * N, 1500, 0.01 * 1500);
  fs::remove_all(dir);
}

}  // namespace
