// Start-up and overload metrics (app/transient.hpp): the definitions on synthetic series with
// known answers, and a no-load direct-on-line start against J dω/dt = T_motor(ω).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <vector>

#include "app/runner.hpp"
#include "app/scenario.hpp"
#include "app/transient.hpp"
#include "machine/drive.hpp"
#include "verification_helpers.hpp"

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

// A no-load DOL start against the reference torque curve: scenarios/screw_startup_dol.yaml
// (one grain in the trough, bearings and gear losses off, a rigid coupling) with its motor
// replaced by the 5 hp 400 V 50 Hz preset's equivalent circuit, given as `circuit:` from
// induction_motor_preset_parameters_modelica_buildings.csv (Ls and Lr there are the full
// inductances: the leakages are Ls - Lm and Lr - Lm).  The train is one inertia,
// J = J_rotor + J_screw/N^2, and the time to 95 % speed is t = int J dw / T(w) from 0 to
// 0.95 w_ref with T(w) the reference curve of induction_motor_preset_torque_speed_curves.csv
// (28 points, linear between them: the integral differs from a cubic one's by 0.06 %).  The
// peak current is the curve's locked-rotor current (50.885 A; the first row after switch-on).
// Tolerances: 2 % on the time (series rows every 0.1 ms of a 25 ms start: 0.4 %; the curve's
// interpolation 0.06 %; the staggered exchange every interval_steps: < 0.5 %); 1 % on the current.
TEST(Transient, NoLoadDirectOnLineStartMatchesTheReferenceTorqueCurve) {
  const augur::dem::testing::Csv par = augur::dem::testing::read_reference_csv("induction_motor_preset_parameters_modelica_buildings.csv");
  const augur::dem::testing::Csv curve = augur::dem::testing::read_reference_csv("induction_motor_preset_torque_speed_curves.csv");
  const std::string record = "IM_5HP_400V_50Hz";
  std::size_t r = 0;
  while (r < par.rows.size() && par.str(r, "record") != record) ++r;
  ASSERT_LT(r, par.rows.size());
  char circuit[512];
  std::snprintf(circuit, sizeof circuit,
                "machine.drive={type: induction, circuit: {poles: %g, frequency_Hz: %g, voltage_V: %g, Rs_ohm: %g, Rr_ohm: %g, "
                "Lls_H: %.9g, Llr_H: %.9g, Lm_H: %g, rotor_inertia_kg_m2: %g}, starter: {type: direct, start_s: 0.01}}",
                par.num(r, "poles"), par.num(r, "f_Hz"), par.num(r, "V_line_V"), par.num(r, "Rs_ohm"), par.num(r, "Rr_ohm"),
                par.num(r, "Ls_H") - par.num(r, "Lm_H"), par.num(r, "Lr_H") - par.num(r, "Lm_H"), par.num(r, "Lm_H"),
                par.num(r, "J_kg_m2"));
  std::vector<double> w_ref, T_ref;  // rad/s at the motor, N m; ascending speed
  double I_lr = 0;
  for (std::size_t k = 0; k < curve.rows.size(); ++k) {
    if (curve.str(k, "record") != record) continue;
    w_ref.push_back(curve.num(k, "speed_rpm") * std::numbers::pi / 30);
    T_ref.push_back(curve.num(k, "torque_equiv_circuit_Nm"));
    if (curve.num(k, "slip") == 1.0) I_lr = curve.num(k, "stator_current_A");
  }
  std::vector<std::size_t> order(w_ref.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return w_ref[a] < w_ref[b]; });
  auto torque = [&](double w) {  // linear between the curve's points
    for (std::size_t k = 1; k < order.size(); ++k) {
      const double w0 = w_ref[order[k - 1]], w1 = w_ref[order[k]];
      if (w <= w1) return T_ref[order[k - 1]] + (T_ref[order[k]] - T_ref[order[k - 1]]) * (w - w0) / (w1 - w0);
    }
    return 0.0;
  };
  ASSERT_EQ(order.size(), 28u);

  const std::string file = std::string(AUGUR_SOURCE_DIR) + "/scenarios/screw_startup_dol.yaml";
  const augur::app::Scenario sc = augur::app::load_scenario(
      file, {"time.end_s=0.08", "fill[0].mass_kg=0.0015", "inlets[0].start_s=10", circuit,
             "machine.shaft.bearing.enabled=false", "machine.gearbox.efficiency=1",
             "machine.coupling={type: rigid, interval_steps: 2}",
             "output.series_interval_s=0.0001", "output.snapshot_interval_s=0"});
  const fs::path dir = fs::temp_directory_path() / ("augur_test_transient_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  augur::app::RunOptions opt;
  opt.progress = false;
  opt.out_dir = dir.string();
  ASSERT_EQ(augur::app::run_scenario(sc, opt), 0);
  const augur::io::SeriesTable series = augur::io::read_series_csv(dir / "series.csv");
  TransientInputs in;
  in.t_start_s = 0.01;
  in.window_start_s = 0.06;
  const TransientMetrics m = transient_metrics(series, in);

  const auto& ms = *sc.machine;
  const double N = ms.train.gear.ratio, J = ms.train.rotor_inertia_kg_m2 + ms.train.screw_inertia_kg_m2 / (N * N);
  EXPECT_NEAR(ms.train.rotor_inertia_kg_m2, par.num(r, "J_kg_m2"), 1e-12) << "the circuit's inertia is the rotor's";
  const double w_end = 0.95 * m.reference_speed_rpm * N * std::numbers::pi / 30;
  double t = 0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) t += J * (w_end / n) / torque((k + 0.5) * w_end / n);  // midpoint rule
  std::printf("no-load DOL, %s: time to 95 %% speed %.5g s (the reference curve's %.5g s, %+.2f %%), current peak %.5g A "
              "(locked rotor %.5g A)\n",
              record.c_str(), m.time_to_95pct_speed_s, t, 100 * (m.time_to_95pct_speed_s / t - 1), m.peak_current_A, I_lr);
  EXPECT_NEAR(m.time_to_95pct_speed_s, t, 0.02 * t);
  EXPECT_NEAR(m.peak_current_A, I_lr, 0.01 * I_lr);
  // the reference is the no-load speed: synchronous less the slip of the one grain's drag
  EXPECT_NEAR(m.reference_speed_rpm * N, 1500, 0.01 * 1500);
  fs::remove_all(dir);
}

}  // namespace
