// Sensors on any channel (app/sensors.hpp Sensor, the scenario's sensors: list): the
// first-order filter against its exact step response, the delay in whole rows, gain,
// offset and resolution, the noise's statistics and its reproducibility, and a run
// with noisy sensors that is interrupted and resumed bitwise like an uninterrupted one.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "app/case.hpp"
#include "app/sensors.hpp"

using augur::app::Sensor;
using augur::app::SensorSpec;

namespace fs = std::filesystem;

namespace {

const std::string kSmall = R"(augur: 1
name: sensed
seed: 3
time: {end_s: 0.006, rayleigh_fraction: 0.2}
materials:
  - {name: grains, youngs_modulus_Pa: 5.0e6, poisson_ratio: 0.3, density_kg_m3: 1000}
interactions:
  default: {friction: 0.5, restitution: 0.5}
domain: {lo_m: [0, 0, 0], hi_m: [0.02, 0.02, 0.04]}
walls:
  - {name: box, type: box, material: grains, lo_m: [0, 0, 0], hi_m: [0.02, 0.02, 0.04]}
fill:
  - {name: bed, region: {box: {lo_m: [0, 0, 0], hi_m: [0.02, 0.02, 0.04]}}, count: 300, material: grains,
     size: {diameter_m: 0.002}, velocity_jitter_m_s: 0.1}
output: {snapshot_interval_s: 0, series_interval_s: 0.0005}
sensors:
  - {name: ke, channel: kinetic_energy_J}
  - {name: ke_meter, channel: kinetic_energy_J, tau_s: 0.001, delay_s: 0.001, gain: 2, offset: 1.0e-6, noise_std: 1.0e-7}
)";

}  // namespace

// A unit step through the filter: y(t) = 1 - exp(-t/tau) at every row, exactly (the input is
// held over the row, the filter advanced by its exact solution); delay, gain, offset, resolution.
TEST(SensorModel, FilterDelayGainOffsetResolution) {
  SensorSpec s;
  s.tau_s = 0.01;
  Sensor f(s, 0.001);
  EXPECT_EQ(f.read(0.0, 0.0), 0.0);  // the first value: no start transient
  for (int k = 1; k <= 50; ++k) EXPECT_NEAR(f.read(1.0, 0.001), 1 - std::exp(-k * 0.001 / 0.01), 1e-14) << k;
  SensorSpec d;
  d.delay_s = 0.003;  // 3 rows
  d.gain = 2;
  d.offset = 0.5;
  Sensor g(d, 0.001);
  std::vector<double> out;
  for (int k = 0; k < 8; ++k) out.push_back(g.read(k, 0.001));
  EXPECT_EQ(out, (std::vector<double>{0.5, 0.5, 0.5, 0.5, 2.5, 4.5, 6.5, 8.5}));  // 2 x (k - 3) + 0.5, the first value held
  SensorSpec q;
  q.resolution = 0.25;
  Sensor r(q, 0.001);
  EXPECT_EQ(r.read(1.13, 0), 1.25);
  EXPECT_EQ(r.read(-0.12, 0), 0.0);
}

// Noise: zero mean and the given standard deviation within their sampling errors (4 sigma), the
// same stream for the same seed, another for another seed; save/load continues the stream.
TEST(SensorModel, NoiseStatisticsAndReproducibility) {
  SensorSpec s;
  s.noise_std = 0.3;
  s.seed = 42;
  Sensor a(s, 0.001), b(s, 0.001);
  const int n = 20000;
  double sum = 0, sum2 = 0;
  for (int k = 0; k < n; ++k) {
    const double x = a.read(1.0, 0.001) - 1.0;
    ASSERT_EQ(x + 1.0, b.read(1.0, 0.001)) << k;
    sum += x;
    sum2 += x * x;
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_LT(std::fabs(mean), 4 * 0.3 / std::sqrt(n));
  EXPECT_LT(std::fabs(sd - 0.3), 4 * 0.3 / std::sqrt(2.0 * n));
  s.seed = 43;
  Sensor c(s, 0.001);
  EXPECT_NE(c.read(1.0, 0.001), a.read(1.0, 0.001));
  const std::vector<double> saved = a.save();
  Sensor d(s, 0.001);
  d.load(saved.data());
  EXPECT_EQ(d.read(1.0, 0.001), a.read(1.0, 0.001));
}

// In a run: a plain sensor reads its channel exactly; the noisy filtered one is bitwise the same
// after an interruption and --resume; a sensor on a column that does not exist is bad input.
TEST(SensorModel, SensorsInARunAreColumnsAndResumeBitwise) {
  using augur::app::RunControl;
  const fs::path d = fs::temp_directory_path() / ("augur_test_sensors_" + std::to_string(::getpid()));
  fs::remove_all(d);
  const augur::app::Case c = augur::app::Case::parse(kSmall, (d / "sensed.yaml").string());
  RunControl ctl;
  ctl.log = nullptr;
  const augur::app::Result whole = run(c, ctl);
  EXPECT_EQ(whole.series["sensor.ke"], whole.series["kinetic_energy_J"]);
  const std::vector<double>& m = whole.series["sensor.ke_meter"];
  const std::vector<double>& ke = whole.series["kinetic_energy_J"];
  ASSERT_EQ(m.size(), ke.size());
  EXPECT_NEAR(m[0], 2 * ke[0] + 1e-6, 5e-7);
  EXPECT_EQ(whole.series.find("sensor.ke_meter")->unit, "J");
  ctl.out_dir = (d / "run").string();
  ctl.interrupt_after_steps = whole.summary.step / 2;
  ASSERT_EQ(run(c, ctl).status(), augur::app::RunStatus::interrupted);
  ctl.interrupt_after_steps = -1;
  const augur::app::Result resumed = run(augur::app::Case::from_checkpoint(ctl.out_dir), ctl);
  EXPECT_EQ(resumed.summary.state_hash, whole.summary.state_hash);
  EXPECT_EQ(resumed.series["sensor.ke_meter"], m);
  std::string bad = kSmall;
  bad.replace(bad.find("channel: kinetic_energy_J}"), 26, "channel: kinetic_energy}");
  try {
    run(augur::app::Case::parse(bad, "bad.yaml"), RunControl{});
    ADD_FAILURE() << "a sensor on no column ran";
  } catch (const augur::app::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml:17: sensors[0].channel: 'kinetic_energy'; expected a column of the series: time_s"),
              std::string::npos)
        << e.what();
  }
  fs::remove_all(d);
}
