// The screw conveyor's throughput against the capacity formula (issue 10 item 6).
//
// The capacity formula Q = rho_b (pi/4)(D^2 - d^2) p n phi (CEMA 350, ISO 7119;
// app/estimates.hpp) says the material between two flights advances one pitch p a
// turn: a pocket between two flight faces is closed by the trough, and both faces
// move along the axis, as a pattern, at p n (a helicoid turning at omega moves its
// surface along its normal as a translation at p n).  Its mass therefore moves at
// p n, less what leaks back through the clearance.  With the fill phi measured as the
// hold-up per metre h = rho_b (pi/4)(D^2 - d^2) phi, the formula reads Q = h p n: the
// mean axial speed of the conveyed material is the pitch speed p n.
//
// The test runs scenarios/screw_conveyor.yaml (D 60 mm, d 24 mm, p 60 mm, 60 rpm,
// fed 20 g/s; 6 s, steady from about 3 s) in process and measures, in every snapshot
// (0.005 s, one per series row) of the last 2.5 s, over one pitch of the conveying section (x = 70..130 mm,
// between the hopper and the discharge; a whole pitch, so the flight's own position
// does not bias the hold-up), every particle of the trough's cross-section:
//   h     their mass per metre
//   Q_x   sum(m v_x) / length: the mass flow through the section
// and checks:
//   1. steady state: Q_x equals the feed, 20 g/s;
//   2. the capacity formula: Q_x / (h p n) = 1;
//   3. the hold-up channel (holdup_kg: the particles whose centre is in the flights'
//      swept cylinder) at every row, the whole run long, equals
//      that mass counted again from the particles (to rounding).
// Both within 0.06: the section's flow pulses with the flights (+-10 % over 0.1 s);
// over 2.5 s the standard error of the ratio from 10 blocks is about 0.02, and the test
// requires it below 0.03 so that the bound means what it says.  Measured: 1.018 (se 0.020).
// Every particle of the section counts, at any distance from the axis: the bottom
// layer, whose centres lie in the 4 mm clearance outside the flights' radius, carries
// a third of the flow (counting the swept cylinder only, as app/sensors.hpp's hold-up
// does, the section carries 13 g/s of the 20).
// A screw that conveyed at another speed than it turns (a wrong pitch or hand of the
// mesh, a turning mesh whose surface velocity is not its rotation's, grains passing
// through the flights) fails 2.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "app/case.hpp"
#include "dem/model.hpp"

using namespace augur;
using namespace augur::app;

namespace {

struct Sample {
  double holdup_kg_m = 0, flow_kg_s = 0;
};

}  // namespace

TEST(ScrewTransport, ThroughputFollowsTheCapacityFormula) {
  const double x_lo = 0.07, x_hi = 0.13, pitch = 0.06;  // the scenario's screw
  const double feed_kg_s = 0.02, t_steady = 3.5;
  Case c = Case::load(std::string(AUGUR_SOURCE_DIR) + "/scenarios/screw_conveyor.yaml",
                      {"time.end_s=6.0", "output.snapshot_interval_s=0.005"});  // a snapshot at every row
  RunControl rc;
  rc.log = nullptr;
  std::vector<Sample> samples;
  // the hold-up sensor's swept cylinder (the screw's flights: radius 30 mm, x = 3..237 mm),
  // counted again from the particles at every snapshot, for the rows of the same step
  std::int64_t snap_step = -1;
  double swept_kg = 0;
  int holdup_checked = 0;
  rc.on_snapshot = [&](const dem::State& s) {
    const dem::Particles& P = s.particles;
    snap_step = s.step, swept_kg = 0;
    for (std::size_t i = 0; i < P.size(); ++i)
      if (P.x[i].x >= 0.003 && P.x[i].x <= 0.237 && std::hypot(P.x[i].y, P.x[i].z) < 0.03) swept_kg += P.mass[i];
    if (s.time_s < t_steady - 1e-9) return;
    double m = 0, mv = 0;
    for (std::size_t i = 0; i < P.size(); ++i)
      if (P.x[i].x >= x_lo && P.x[i].x < x_hi) m += P.mass[i], mv += P.mass[i] * P.v[i].x;
    samples.push_back({m / (x_hi - x_lo), mv / (x_hi - x_lo)});
  };
  double speed_sum = 0;
  int speed_rows = 0;
  rc.on_row = [&](std::span<const std::string> names, std::span<const double> v) {
    std::size_t t = names.size(), w = names.size(), st = names.size(), hu = names.size();
    for (std::size_t k = 0; k < names.size(); ++k) {
      if (names[k] == "time_s") t = k;
      if (names[k] == "shaft_speed_rpm") w = k;
      if (names[k] == "step") st = k;
      if (names[k] == "holdup_kg") hu = k;
    }
    ASSERT_LT(t, names.size());
    ASSERT_LT(w, names.size());
    ASSERT_LT(st, names.size());
    ASSERT_LT(hu, names.size());
    if (v[t] >= t_steady - 1e-9) speed_sum += v[w], ++speed_rows;
    if (static_cast<std::int64_t>(v[st]) == snap_step) {
      EXPECT_NEAR(v[hu], swept_kg, 1e-12 * std::max(swept_kg, 1e-3)) << "holdup_kg at t = " << v[t];
      ++holdup_checked;
    }
  };
  const Result r = run(c, rc);
  ASSERT_EQ(r.status(), RunStatus::completed);
  ASSERT_GE(samples.size(), 480u);
  EXPECT_GE(holdup_checked, 1150) << "the hold-up checked at every row";
  ASSERT_GT(speed_rows, 0);
  const double n_rev_s = speed_sum / speed_rows / 60;
  // means, and the capacity ratio's standard error from 10 blocks of the samples
  const auto ratio_of = [&](std::size_t from, std::size_t to, double& q_out) {
    double h = 0, q = 0;
    for (std::size_t k = from; k < to; ++k) h += samples[k].holdup_kg_m, q += samples[k].flow_kg_s;
    q_out = q / static_cast<double>(to - from);
    return q / (h * pitch * n_rev_s);
  };
  double q = 0;
  const double ratio = ratio_of(0, samples.size(), q);
  const std::size_t nb = 10, per = samples.size() / nb;
  double v = 0, q_block = 0;
  for (std::size_t b = 0; b < nb; ++b) v += std::pow(ratio_of(b * per, (b + 1) * per, q_block) - ratio, 2);
  const double se = std::sqrt(v / (nb - 1) / nb);
  double h = 0;
  for (const Sample& a : samples) h += a.holdup_kg_m;
  h /= static_cast<double>(samples.size());
  const double annulus = std::numbers::pi / 4 * (0.06 * 0.06 - 0.024 * 0.024);
  std::printf("screw %.3f rpm, t >= %.1f s (%zu snapshots): hold-up %.4f kg/m (fill %.3f at the scenario's 600 kg/m3), "
              "flow through the section %.5f kg/s (feed %.5f)\n",
              60 * n_rev_s, t_steady, samples.size(), h, h / (600 * annulus), q, feed_kg_s);
  std::printf("capacity formula h p n = %.5f kg/s: Q / (h p n) = %.4f, standard error %.4f (10 blocks)\n",
              h * pitch * n_rev_s, ratio, se);
  EXPECT_LT(se, 0.03) << "the run is too short to measure the ratio to 0.06";
  EXPECT_NEAR(q / feed_kg_s, 1.0, 0.06) << "steady: the section carries the feed";
  EXPECT_NEAR(ratio, 1.0, 0.06) << "the capacity formula with the measured fill";
}
