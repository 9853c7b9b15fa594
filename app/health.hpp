// Health of a run: the checks that end a run that went wrong (a blow-up, lost
// mass, non-finite values) with status "failed", exit 1 and the reason, step
// and time -- never "completed".  The runner checks every series row.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace augur::app {

// The scenario's `health:` section (docs/scenario_format.md).  A limit of
// 1e300 switches its check off.
struct HealthLimits {
  double max_overlap_ratio = 0.5;     // largest contact overlap / radius: a blow-up, not a quality target (DEM aims at ~1 %)
  double max_lost_fraction = 0.05;    // mass that left the domain outside an outlet / mass inserted
  double max_energy_residual = 0.1;   // |energy in - out| / sum of |terms| (the integrators' error is ~1 %)
  // fastest wall surface or particle / the speed at which the Hertz contact
  // time t_H(v) = 10 dt (the loader's step bound, StepBound::speed_limit_m_s)
  double max_speed_ratio = 1.0;
};

// What one row shows the checks.
struct HealthRow {
  std::int64_t step = 0;
  double time_s = 0;
  std::span<const std::string> names;  // the series columns and their values, for non-finite values
  std::span<const double> values;
  double max_overlap_ratio = 0;
  double lost_kg = 0, inserted_kg = 0;
  double energy_residual_J = 0, energy_gross_J = 0;  // in - out, and the sum of the terms' magnitudes
  double max_speed_m_s = 0;                          // fastest wall surface point or particle
  std::string fastest;                               // which ("wall 'screw'", "particle 17")
};

struct HealthFailure {
  std::string check;   // non_finite | overlap | lost_mass | energy_residual | speed
  std::string reason;  // one sentence with the figures and the limit
  std::int64_t step = 0;
  double time_s = 0;
  std::vector<std::string> also;  // the other checks this row broke
};

// Peaks seen so far (summary.json "health").
struct HealthPeaks {
  double max_overlap_ratio = 0, lost_fraction = 0, energy_residual = 0, speed_ratio = 0;
};

class HealthMonitor {
 public:
  // speed_limit_m_s: StepBound::speed_limit_m_s (infinite for a Hooke normal law)
  HealthMonitor(const HealthLimits& limits, double speed_limit_m_s) : lim_(limits), v_limit_(speed_limit_m_s) {}

  // the failed checks of this row: the first in the order of HealthLimits' fields (non-finite values before
  // all) is the failure, the others are `also`
  std::optional<HealthFailure> check(const HealthRow& row);
  const HealthPeaks& peaks() const { return peaks_; }
  const HealthLimits& limits() const { return lim_; }
  double speed_limit_m_s() const { return v_limit_; }

 private:
  HealthLimits lim_;
  double v_limit_;
  HealthPeaks peaks_;
};

}  // namespace augur::app
