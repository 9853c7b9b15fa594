#include "app/sensors.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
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

namespace augur::app {

Sensor::Sensor(const SensorSpec& spec, double row_interval_s) : spec_(spec), rng_(spec.seed) {
  const long rows = row_interval_s > 0 ? std::lround(spec.delay_s / row_interval_s) : 0;
  delay_.assign(static_cast<std::size_t>(std::max(0L, rows)), 0.0);
}

// splitmix64 -> two uniforms in (0, 1] -> Box-Muller (one of the pair: the stream is stateless otherwise)
double Sensor::gaussian() {
  auto next = [this] {
    std::uint64_t z = (rng_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return (static_cast<double>((z ^ (z >> 31)) >> 11) + 1.0) * 0x1.0p-53;
  };
  const double u1 = next(), u2 = next();
  return std::sqrt(-2 * std::log(u1)) * std::cos(2 * std::numbers::pi * u2);
}

double Sensor::read(double v, double dt_s) {
  if (!started_) {  // the first row: the filter and the delay line hold the first value
    started_ = true;
    y_ = v;
    std::fill(delay_.begin(), delay_.end(), v);
  }
  double in = v;
  if (!delay_.empty()) {  // the input of delay-rows ago
    in = delay_[head_];
    delay_[head_] = v;
    head_ = (head_ + 1) % delay_.size();
  }
  y_ = spec_.tau_s > 0 ? in + (y_ - in) * std::exp(-dt_s / spec_.tau_s) : in;
  double r = spec_.gain * y_ + spec_.offset;
  if (spec_.noise_std > 0) r += spec_.noise_std * gaussian();
  if (spec_.resolution > 0) r = spec_.resolution * std::round(r / spec_.resolution);
  return r;
}

std::vector<double> Sensor::save() const {
  double rng = 0;
  static_assert(sizeof rng == sizeof rng_);
  std::memcpy(&rng, &rng_, sizeof rng);
  std::vector<double> x{y_, started_ ? 1.0 : 0.0, static_cast<double>(head_), rng};
  x.insert(x.end(), delay_.begin(), delay_.end());
  return x;
}

void Sensor::load(const double* x) {
  y_ = x[0];
  started_ = x[1] != 0;
  head_ = static_cast<std::size_t>(x[2]);
  std::memcpy(&rng_, &x[3], sizeof rng_);
  std::copy(x + 4, x + 4 + delay_.size(), delay_.begin());
}

}  // namespace augur::app
