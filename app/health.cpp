#include "app/health.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace augur::app {

namespace {

std::string num(double x) {
  std::ostringstream s;
  s.precision(3);
  s << x;
  return s.str();
}

}  // namespace

std::optional<HealthFailure> HealthMonitor::check(const HealthRow& r) {
  // every check that broke, the first in the order below named as the failure
  std::optional<HealthFailure> f;
  auto failed = [&](const char* check, const std::string& reason) {
    if (f)
      f->also.push_back(check);
    else
      f = HealthFailure{check, reason, r.step, r.time_s, {}};
  };
  // non-finite values first: every figure below may be made of them
  for (std::size_t k = 0; k < r.values.size(); ++k)
    if (!std::isfinite(r.values[k]))
      return HealthFailure{"non_finite", "the series column " + (k < r.names.size() ? r.names[k] : std::to_string(k)) + " is " +
                                             num(r.values[k]) + ": the run blew up",
                           r.step, r.time_s, {}};
  const double lost = r.inserted_kg > 0 ? r.lost_kg / r.inserted_kg : 0.0;
  const double residual = r.energy_gross_J > 0 ? std::fabs(r.energy_residual_J) / r.energy_gross_J : 0.0;
  const double speed = std::isfinite(v_limit_) && v_limit_ > 0 ? r.max_speed_m_s / v_limit_ : 0.0;
  peaks_.max_overlap_ratio = std::max(peaks_.max_overlap_ratio, r.max_overlap_ratio);
  peaks_.lost_fraction = std::max(peaks_.lost_fraction, lost);
  peaks_.energy_residual = std::max(peaks_.energy_residual, residual);
  peaks_.speed_ratio = std::max(peaks_.speed_ratio, speed);
  if (r.max_overlap_ratio > lim_.max_overlap_ratio)
    failed("overlap", "a contact overlaps by " + num(r.max_overlap_ratio) + " of the particle radius (health.max_overlap_ratio: " +
                                 num(lim_.max_overlap_ratio) + "): the contacts are too soft for the load or the step too large");
  if (lost > lim_.max_lost_fraction)
    failed("lost_mass", num(r.lost_kg) + " kg, " + num(100 * lost) + " % of the " + num(r.inserted_kg) +
                                   " kg inserted, left the domain outside an outlet or were forced through a wall (health.max_lost_fraction: " +
                                   num(lim_.max_lost_fraction) + "; summary.json mass.lost_through_walls_kg names the walls)");
  if (residual > lim_.max_energy_residual)
    failed("energy_residual", "the energy balance misses " + num(r.energy_residual_J) + " J, " + num(100 * residual) +
                                         " % of the energy exchanged (" + num(r.energy_gross_J) +
                                         " J; health.max_energy_residual: " + num(lim_.max_energy_residual) +
                                         "): the integration is unstable");
  if (speed > lim_.max_speed_ratio)
    failed("speed", "the " + r.fastest + " moves at " + num(r.max_speed_m_s) + " m/s, over the " + num(v_limit_) +
                               " m/s at which the Hertz contact time is 10 steps (health.max_speed_ratio: " +
                               num(lim_.max_speed_ratio) + "): contacts at this speed are not resolved; lower time.step_s " +
                               "or raise time.impact_speed_m_s to the real speed");
  return f;
}

}  // namespace augur::app
