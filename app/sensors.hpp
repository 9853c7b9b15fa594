// Sensors of a conveyor run, evaluated by the runner (docs/output_schema.md).
//
// Load cell: the mass an outlet has discharged, m(t), is weighed through a
// critically damped second-order low-pass, two equal first-order lags of time
// constant tau (H(s) = 1 / (1 + tau s)^2), and the reading is differentiated:
//   y1' = (m - y1) / tau,  y2' = (y1 - y2) / tau,  reading y2,  flow y2' = (y1 - y2) / tau.
// The flow is the filter's exact derivative (no finite difference).  The input
// is held over each DEM step and the lags advance by their exact solution, so
// the step response is exact for any step size: y2 = m0 (1 - (1 + t/tau) e^(-t/tau)).
//
// Hold-up: the mass of the particles whose centre lies inside the screw's
// swept cylinder (flight diameter, between the screw's ends); its bulk volume
// is sum(m_i / rho_bulk(material_i)) and the fill level that volume over the
// free annulus pi/4 (D^2 - d^2) L.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dem/particles.hpp"
#include "dem/vec3.hpp"

namespace augur::app {

constexpr double kDefaultLoadCellTau_s = 0.1;  // outlet load-cell time constant when the scenario gives none

class LoadCell {
 public:
  explicit LoadCell(double tau_s) : tau_s_(tau_s) {}
  // advance by h seconds with the weighed mass m_kg held over the interval
  void advance(double m_kg, double h_s);
  double mass_kg() const { return y2_; }                       // filtered reading
  double flow_kg_s() const { return (y1_ - y2_) / tau_s_; }    // its derivative
  // state for checkpoints (2 numbers)
  std::vector<double> save() const { return {y1_, y2_}; }
  void load(double y1, double y2) { y1_ = y1, y2_ = y2; }

 private:
  double tau_s_;
  double y1_ = 0, y2_ = 0;
};

// The volume the screw sweeps: a cylinder from `base_m` along unit `axis` for `length_m`.
struct SweptCylinder {
  Vec3 base_m;
  Vec3 axis{1, 0, 0};
  double radius_m = 0;
  double length_m = 0;
  double shaft_radius_m = 0;   // for the free annulus
  double annulus_volume_m3() const;
};

struct Holdup {
  double mass_kg = 0;
  double bulk_volume_m3 = 0;
};

// Particles whose centre is inside c; bulk density per material index.
Holdup holdup(const dem::Particles& p, const SweptCylinder& c, const std::vector<double>& bulk_density_kg_m3);

}  // namespace augur::app

namespace augur::app {

// A sensor on any channel of the series (the scenario's `sensors:` list): at every series row
//   reading = gain * lowpass(value(t - delay)) + offset + noise, then rounded to the resolution.
// lowpass: first order, time constant tau, advanced by its exact solution with the input held
// over the row interval (the reading starts at the first value: no start-up transient);
// delay: whole rows (delay_s / series interval, rounded), the first value held before it;
// noise: Gaussian, standard deviation noise_std in the channel's unit, from the sensor's own
// random stream (seeded, checkpointed: a run with sensors is bitwise reproducible and resumable).
struct SensorSpec {
  std::string name;         // its column: sensor.NAME
  std::string channel;      // the series column it reads
  double tau_s = 0;         // 0: no filter
  double delay_s = 0;
  double gain = 1, offset = 0;
  double noise_std = 0;     // 0: no noise
  double resolution = 0;    // quantisation step of the reading (0: none)
  std::uint64_t seed = 1;   // of its noise
};

class Sensor {
 public:
  Sensor(const SensorSpec& spec, double row_interval_s);
  // the reading at a row of the series, the channel's value v and the time since the last row dt_s
  double read(double v, double dt_s);
  const SensorSpec& spec() const { return spec_; }
  // state for checkpoints: state_size() numbers
  std::size_t state_size() const { return 4 + delay_.size(); }
  std::vector<double> save() const;
  void load(const double* x);

 private:
  double gaussian();
  SensorSpec spec_;
  double y_ = 0;                 // filter output
  bool started_ = false;
  std::vector<double> delay_;    // the last delay-rows inputs, a ring
  std::size_t head_ = 0;
  std::uint64_t rng_ = 0;        // splitmix64 state
};

}  // namespace augur::app
