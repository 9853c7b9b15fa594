#include "app/sensors.hpp"

#include <cmath>
#include <numbers>

namespace augur::app {

void LoadCell::advance(double m, double h) {
  // exact solution of the two lags over h with m held: e1 = y1 - m, e2 = y2 - m
  const double a = std::exp(-h / tau_s_), e1 = y1_ - m, e2 = y2_ - m;
  y1_ = m + a * e1;
  y2_ = m + a * (e2 + h / tau_s_ * e1);
}

double SweptCylinder::annulus_volume_m3() const {
  return std::numbers::pi * (radius_m * radius_m - shaft_radius_m * shaft_radius_m) * length_m;
}

Holdup holdup(const dem::Particles& p, const SweptCylinder& c, const std::vector<double>& bulk) {
  Holdup h;
  const double r2 = c.radius_m * c.radius_m;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 rel = p.x[i] - c.base_m;
    const double s = dot(rel, c.axis);
    if (s < 0 || s > c.length_m || norm2(rel - s * c.axis) > r2) continue;
    h.mass_kg += p.mass[i];
    h.bulk_volume_m3 += p.mass[i] / bulk[static_cast<std::size_t>(p.material[i])];
  }
  return h;
}

}  // namespace augur::app
