#include "app/summary.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

namespace augur::app {

const char* name(RunStatus s) {
  switch (s) {
    case RunStatus::completed: return "completed";
    case RunStatus::interrupted: return "interrupted";
    case RunStatus::failed: return "failed";
  }
  return "?";
}

const Channel* Series::find(std::string_view n) const {
  for (const Channel& c : channels)
    if (c.name == n) return &c;
  return nullptr;
}

const std::vector<double>& Series::operator[](std::string_view n) const {
  if (const Channel* c = find(n)) return c->values;
  std::string names;
  for (const Channel& c : channels) names += (names.empty() ? "" : ", ") + c.name;
  throw std::out_of_range("no channel '" + std::string(n) + "' in the series; the channels are " + names);
}

io::SeriesTable Series::table() const {
  io::SeriesTable t;
  for (const Channel& c : channels) t.names.push_back(c.name);
  t.rows.assign(rows(), std::vector<double>(channels.size()));
  for (std::size_t k = 0; k < channels.size(); ++k)
    for (std::size_t r = 0; r < channels[k].values.size() && r < t.rows.size(); ++r) t.rows[r][k] = channels[k].values[r];
  return t;
}

Series Series::from_table(const io::SeriesTable& t, const std::vector<std::string>& units) {
  Series s;
  for (std::size_t k = 0; k < t.names.size(); ++k) {
    Channel c{t.names[k], k < units.size() ? units[k] : "", {}};
    c.values.reserve(t.rows.size());
    for (const auto& r : t.rows) c.values.push_back(k < r.size() ? r[k] : std::nan(""));
    s.channels.push_back(std::move(c));
  }
  return s;
}

double MachineSummary::shaft_power_W() const { return shaft_torque_Nm * shaft_speed_rpm * 2 * std::numbers::pi / 60; }
double MachineSummary::material_power_W() const { return -shaft_torque_dem_Nm * shaft_speed_rpm * 2 * std::numbers::pi / 60; }

std::string Summary::state_hash_hex() const {
  char hash[32];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(state_hash));
  return hash;
}

namespace {

using io::JsonValue;

JsonValue vec(const Vec3& v) { return JsonValue::Array{v.x, v.y, v.z}; }

JsonValue machine_json(const MachineSummary& m) {
  JsonValue::Object o{{"window_s", JsonValue::Array{m.window_start_s, m.window_end_s}},
                      {"rows", m.rows},
                      {"shaft_speed_rpm", m.shaft_speed_rpm},
                      {"shaft_torque_Nm", m.shaft_torque_Nm},
                      {"shaft_torque_dem_Nm", m.shaft_torque_dem_Nm},
                      {"motor_torque_Nm", m.motor_torque_Nm},
                      {"motor_current_A", m.motor_current_A},
                      {"mechanical_power_W", m.mechanical_power_W},
                      {"electrical_power_W", m.electrical_power_W}};
  if (m.screw) {
    o.emplace_back("holdup_kg", m.holdup_kg);
    o.emplace_back("fill_level", m.fill_level);
  }
  o.emplace_back("mass_flow_kg_s", m.mass_flow_kg_s);
  o.emplace_back("drive_tripped", m.drive_tripped);
  o.emplace_back("limiter_broken", m.limiter_broken);
  o.emplace_back("transient", transient_json(m.transient));
  return o;
}

JsonValue energy_json(const EnergyBalanceSummary& b) {
  if (!b.tallied)
    return JsonValue::Object{{"tallied", false},
                             {"note", "the contact dissipation is not tallied; set output.energy_balance: true "
                                      "(or --set output.energy_balance=true) for the energy balance"}};
  auto terms = [](const std::vector<EnergyTerm>& v) {
    JsonValue::Object o;
    for (const EnergyTerm& t : v) o.emplace_back(t.name, t.J);
    return o;
  };
  return JsonValue::Object{{"tallied", true},
                           {"window_s", JsonValue::Array{b.window_start_s, b.window_end_s}},
                           {"in_J", terms(b.in)},
                           {"out_J", terms(b.out)},
                           {"total_in_J", b.total_in_J},
                           {"total_out_J", b.total_out_J},
                           {"residual_J", b.residual_J},
                           {"relative_residual", b.relative_residual},
                           {"exchanged_J", b.exchanged_J},
                           {"residual_of_exchanged", b.residual_of_exchanged}};
}

JsonValue health_json(const HealthSummary& h) {
  const HealthLimits& l = h.limits;
  const HealthPeaks& p = h.peaks;
  return JsonValue::Object{
      {"max_overlap_ratio", JsonValue::Object{{"peak", p.max_overlap_ratio}, {"limit", l.max_overlap_ratio}}},
      {"lost_fraction", JsonValue::Object{{"peak", p.lost_fraction}, {"limit", l.max_lost_fraction}}},
      {"energy_residual", JsonValue::Object{{"peak", p.energy_residual}, {"limit", l.max_energy_residual}}},
      {"speed_ratio", JsonValue::Object{{"peak", p.speed_ratio}, {"limit", l.max_speed_ratio}}},
      {"speed_limit_m_s", std::isfinite(h.speed_limit_m_s) ? JsonValue(h.speed_limit_m_s) : JsonValue(nullptr)}};
}

JsonValue estimates_block(const EstimatesSummary& e) {
  const BulkMaterial& b = e.inputs;
  return JsonValue::Object{
      {"geometry", geometry_json(e.geometry)},
      {"geometry_source", e.geometry_source},
      {"inputs", JsonValue::Object{{"bulk_density_kg_m3", b.bulk_density_kg_m3},
                                   {"loading_class", b.loading_class},
                                   {"material_factor", b.material_factor},
                                   {"progress_resistance", b.progress_resistance},
                                   {"hanger_bearing_factor", b.hanger_bearing_factor},
                                   {"flight_factor", b.flight_factor},
                                   {"paddle_factor", b.paddle_factor},
                                   {"overload_factor", b.overload_factor},
                                   {"drive_efficiency", b.drive_efficiency}}},
      {"simulated", JsonValue::Object{{"speed_rpm", e.speed_rpm},
                                      {"fill_level", e.fill_level},
                                      {"holdup_kg", e.holdup_kg},
                                      {"mass_flow_kg_s", e.mass_flow_kg_s},
                                      {"material_power_W", e.material_power_W},
                                      {"shaft_power_W", e.shaft_power_W},
                                      {"mechanical_power_W", e.mechanical_power_W}}},
      {"at_measured_fill", estimates_json(e.at_measured_fill)},
      {"at_loading_class", estimates_json(e.at_loading_class)}};
}

}  // namespace

JsonValue to_json(const Summary& s) {
  JsonValue failure = nullptr;
  if (s.failure) {
    JsonValue::Array also;
    for (const std::string& c : s.failure->also) also.emplace_back(c);
    failure = JsonValue::Object{{"check", s.failure->check},
                                {"reason", s.failure->reason},
                                {"step", s.failure->step},
                                {"time_s", s.failure->time_s},
                                {"also", also}};
  }
  JsonValue::Object outlets, walls;
  for (const OutletSummary& o : s.outlets)
    outlets.emplace_back(o.name, JsonValue::Object{{"discharged_kg", o.discharged_kg}, {"mean_mass_flow_kg_s", o.mean_mass_flow_kg_s}});
  for (const WallLoadSummary& w : s.walls_final)
    walls.emplace_back(w.name, JsonValue::Object{{"force_N", vec(w.force_N)}, {"torque_Nm", vec(w.torque_Nm)}});
  const MassSummary& m = s.mass;
  JsonValue::Object through_walls;
  for (const auto& [wall, kg] : m.lost_through_walls_kg) through_walls.emplace_back(wall, kg);
  return JsonValue::Object{
      {"scenario", s.scenario},
      {"status", std::string(name(s.status))},
      {"failure", failure},
      {"seed", static_cast<std::int64_t>(s.seed)},
      {"threads", s.threads},
      {"kernel_path", s.kernel_path},
      {"contact_model", s.contact_model},
      {"step", s.step},
      {"simulated_time_s", s.simulated_time_s},
      {"came_to_rest_s", s.came_to_rest_s ? JsonValue(*s.came_to_rest_s) : JsonValue(nullptr)},
      {"time_step_s", s.time_step_s},
      {"rayleigh_time_s", s.rayleigh_time_s},
      {"hertz_contact_time_s", s.hertz_contact_time_s},
      {"time_step_bound_s", s.time_step_bound_s},
      {"wall_time_s", s.wall_time_s},
      {"steps_per_s", s.steps_per_s},
      {"particle_steps_per_s", s.particle_steps_per_s},
      {"particles", s.particles},
      {"pair_contacts", s.pair_contacts},
      {"wall_contacts", s.wall_contacts},
      {"neighbour_list_builds", s.neighbour_list_builds},
      {"kinetic_energy_J", s.kinetic_energy_J},
      {"mass", JsonValue::Object{{"inserted_kg", m.inserted_kg},
                                 {"present_kg", m.present_kg},
                                 {"discharged_kg", m.discharged_kg},
                                 {"lost_kg", m.lost_kg},
                                 {"lost_particles", m.lost_particles},
                                 {"crossed_particles", m.crossed_particles},
                                 {"lost_through_walls_kg", through_walls},
                                 {"closure_error_kg", m.closure_error_kg},
                                 {"inlet_backlog_kg", m.inlet_backlog_kg}}},
      {"outlets", outlets},
      {"walls_final", walls},
      {"machine", s.machine ? machine_json(*s.machine) : JsonValue(nullptr)},
      {"energy_balance", s.energy_balance ? energy_json(*s.energy_balance) : JsonValue(nullptr)},
      {"health", health_json(s.health)},
      {"estimates", s.estimates ? estimates_block(*s.estimates) : JsonValue(nullptr)},
      {"state_hash", s.state_hash_hex()}};
}

}  // namespace augur::app
