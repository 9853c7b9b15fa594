#include "app/estimates.hpp"

#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>

namespace augur::app {
namespace {

// unit conversions (exact by definition)
constexpr double kFoot_m = 0.3048, kInch_m = 0.0254, kPound_kg = 0.45359237;
constexpr double kCubicFoot_m3 = kFoot_m * kFoot_m * kFoot_m;
constexpr double kHorsepower_W = 745.69987158227022;  // mechanical hp = 550 ft lbf/s

// CEMA 350 diameter factor F_d by nominal screw diameter (in): cema350_horsepower_factors.csv
constexpr std::array<std::pair<double, double>, 15> kDiameterFactor = {{{6, 18}, {9, 31}, {10, 37}, {12, 55}, {14, 78},
                                                                       {16, 106}, {18, 135}, {20, 165}, {24, 235},
                                                                       {30, 360}, {36, 512}, {42, 720}, {48, 940},
                                                                       {54, 1200}, {60, 1500}}};

}  // namespace

double cema_loading_fraction(const std::string& c) {
  if (c == "15") return 0.15;
  if (c == "30A" || c == "30B") return 0.30;
  if (c == "45") return 0.45;
  if (c == "95") return 0.95;
  throw std::invalid_argument("a CEMA trough loading class: 15, 30A, 30B, 45 or 95");
}

double cema_diameter_factor(double outer_diameter_m) {
  const double in = outer_diameter_m / kInch_m;
  double best = kDiameterFactor[0].second, dist = 1e300;
  for (const auto& [d, f] : kDiameterFactor)
    if (std::fabs(d - in) < dist) {
      dist = std::fabs(d - in);
      best = f;
    }
  return best;
}

ScrewEstimates screw_estimates(const ScrewGeometry& g, const BulkMaterial& m, double speed_rpm, double fill) {
  ScrewEstimates e;
  e.speed_rpm = std::fabs(speed_rpm);
  e.fill = fill;
  const double D = g.outer_diameter_m, d = g.shaft_diameter_m, L = g.length_m, n = e.speed_rpm;
  // capacity: the annulus advanced one pitch per turn, filled to phi
  e.volume_flow_m3_s = std::numbers::pi / 4 * (D * D - d * d) * g.pitch_m * (n / 60) * fill;
  e.mass_flow_kg_s = m.bulk_density_kg_m3 * e.volume_flow_m3_s;

  // CEMA in its own units
  const double C_ft3_h = e.volume_flow_m3_s * 3600 / kCubicFoot_m3, L_ft = L / kFoot_m;
  const double W_lb_ft3 = m.bulk_density_kg_m3 * kCubicFoot_m3 / kPound_kg;
  e.cema.diameter_factor = m.diameter_factor > 0 ? m.diameter_factor : cema_diameter_factor(D);
  const double hp_f = L_ft * n * e.cema.diameter_factor * m.hanger_bearing_factor / 1e6;
  const double hp_m = C_ft3_h * L_ft * W_lb_ft3 * m.flight_factor * m.material_factor * m.paddle_factor / 1e6;
  e.cema.friction_W = hp_f * kHorsepower_W;
  e.cema.material_W = hp_m * kHorsepower_W;
  e.cema.shaft_W = e.cema.friction_W + e.cema.material_W;
  e.cema.motor_W = e.cema.shaft_W * m.overload_factor / m.drive_efficiency;

  // ISO 7119 in t/h, m and kW
  const double I_t_h = e.mass_flow_kg_s * 3.6, H = L * std::sin(g.incline_rad);
  e.iso.progress_W = I_t_h * L * m.progress_resistance / 367 * 1e3;
  e.iso.no_load_W = D * L / 20 * 1e3;
  e.iso.lift_W = I_t_h * H / 367 * 1e3;
  e.iso.total_W = e.iso.progress_W + e.iso.no_load_W + e.iso.lift_W;
  return e;
}

io::JsonValue geometry_json(const ScrewGeometry& g) {
  return io::JsonValue::Object{{"outer_diameter_m", g.outer_diameter_m},
                               {"shaft_diameter_m", g.shaft_diameter_m},
                               {"pitch_m", g.pitch_m},
                               {"length_m", g.length_m},
                               {"incline_deg", g.incline_rad * 180 / std::numbers::pi}};
}

io::JsonValue estimates_json(const ScrewEstimates& e) {
  return io::JsonValue::Object{
      {"speed_rpm", e.speed_rpm},
      {"fill_level", e.fill},
      {"volume_flow_m3_s", e.volume_flow_m3_s},
      {"mass_flow_kg_s", e.mass_flow_kg_s},
      {"cema", io::JsonValue::Object{{"diameter_factor", e.cema.diameter_factor},
                                     {"friction_power_W", e.cema.friction_W},
                                     {"material_power_W", e.cema.material_W},
                                     {"shaft_power_W", e.cema.shaft_W},
                                     {"motor_power_W", e.cema.motor_W}}},
      {"iso7119", io::JsonValue::Object{{"progress_power_W", e.iso.progress_W},
                                        {"no_load_power_W", e.iso.no_load_W},
                                        {"lift_power_W", e.iso.lift_W},
                                        {"shaft_power_W", e.iso.total_W}}}};
}

}  // namespace augur::app
