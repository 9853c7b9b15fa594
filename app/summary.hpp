// What a run returns: the typed summary and the in-memory time series.
//
// summary.json is to_json(Summary), written once at the end of a run; nothing
// reads it back to rebuild a run's figures (sweep and size take them from the
// Summary that run() returns).  Layout: docs/output_schema.md.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "app/estimates.hpp"
#include "app/health.hpp"
#include "app/transient.hpp"
#include "dem/vec3.hpp"
#include "io/run_output.hpp"

namespace augur::app {

enum class RunStatus { completed, interrupted, failed };
const char* name(RunStatus s);  // "completed", "interrupted", "failed"

// One time-series column: name (SI unit as suffix), unit, one value per row.
struct Channel {
  std::string name, unit;
  std::vector<double> values;
};

// The run's time series in memory, the same rows as series.csv.
struct Series {
  std::vector<Channel> channels;
  std::size_t rows() const { return channels.empty() ? 0 : channels.front().values.size(); }
  const Channel* find(std::string_view name) const;  // nullptr if absent
  // the channel's values; throws std::out_of_range naming the channels there are
  const std::vector<double>& operator[](std::string_view name) const;
  // row-major copy (transient metrics, the steady means)
  io::SeriesTable table() const;
  static Series from_table(const io::SeriesTable& t, const std::vector<std::string>& units);
};

struct MassSummary {
  double inserted_kg = 0, present_kg = 0, discharged_kg = 0, lost_kg = 0;
  std::int64_t lost_particles = 0;
  std::int64_t crossed_particles = 0;  // of the lost: found on a wall's solid side (dem::Crossing)
  std::vector<std::pair<std::string, double>> lost_through_walls_kg;  // per wall that lost any (name, kg)
  double closure_error_kg = 0;   // inserted - present - discharged - lost
  double inlet_backlog_kg = 0;   // mass the inlets owed but could not place (blocked inlet region)
};

struct OutletSummary {
  std::string name;
  double discharged_kg = 0, mean_mass_flow_kg_s = 0;
};

struct WallLoadSummary {
  std::string name;
  Vec3 force_N, torque_Nm;
};

// Means of the drive's series over the steady window [window_start_s, window_end_s].
struct MachineSummary {
  double window_start_s = 0, window_end_s = 0;
  std::int64_t rows = 0;
  double shaft_speed_rpm = 0, shaft_torque_Nm = 0, shaft_torque_dem_Nm = 0, motor_torque_Nm = 0;
  double motor_current_A = 0, mechanical_power_W = 0, electrical_power_W = 0;
  bool screw = false;               // holdup_kg and fill_level are only measured with a screw
  double holdup_kg = 0, fill_level = 0;
  double mass_flow_kg_s = 0;        // first outlet, over the window
  bool drive_tripped = false, limiter_broken = false;
  TransientMetrics transient;
  // into the screw shaft (coupling torque) and into the material (the particles' torque, reversed): mean torque x mean speed
  double shaft_power_W() const;
  double material_power_W() const;
};

struct EnergyTerm {
  std::string name;
  double J = 0;
};

// From the first series row to the end.  tallied = false: the contact dissipation was not
// tallied (output.energy_balance: false), no balance is claimed and the terms are empty.
struct EnergyBalanceSummary {
  bool tallied = false;
  double window_start_s = 0, window_end_s = 0;
  std::vector<EnergyTerm> in, out;
  double total_in_J = 0, total_out_J = 0, residual_J = 0;
  double relative_residual = 0;      // residual / max(|in|, dissipated): a scale also without input
  double exchanged_J = 0;            // the sum of the terms' magnitudes
  double residual_of_exchanged = 0;  // residual / exchanged
};

struct HealthSummary {
  HealthLimits limits;
  HealthPeaks peaks;
  double speed_limit_m_s = 0;  // infinite for a Hooke normal law (null in JSON)
};

// The CEMA 350 / ISO 7119 hand calculations beside the simulated figures (a screw only).
struct EstimatesSummary {
  ScrewGeometry geometry;
  std::string geometry_source;  // "params" or "inspection"
  BulkMaterial inputs;
  double speed_rpm = 0, fill_level = 0, holdup_kg = 0, mass_flow_kg_s = 0;
  double material_power_W = 0, shaft_power_W = 0, mechanical_power_W = 0;
  ScrewEstimates at_measured_fill, at_loading_class;
};

struct Summary {
  std::string scenario;
  RunStatus status = RunStatus::completed;
  std::optional<HealthFailure> failure;
  std::uint64_t seed = 0;
  int threads = 1;
  std::string kernel_path;
  std::string contact_model;  // dem::describe(ContactModelSpec): the pieces and the Coulomb limit
  std::int64_t step = 0;
  double simulated_time_s = 0, time_step_s = 0;
  std::optional<double> came_to_rest_s;  // time.stop_at_rest ended the run at this time (nullopt: it ran to end_s)
  double rayleigh_time_s = 0, hertz_contact_time_s = 0, time_step_bound_s = 0;
  double wall_time_s = 0, steps_per_s = 0, particle_steps_per_s = 0;
  std::int64_t particles = 0, pair_contacts = 0, wall_contacts = 0, neighbour_list_builds = 0;
  double kinetic_energy_J = 0;
  MassSummary mass;
  std::vector<OutletSummary> outlets;
  std::vector<WallLoadSummary> walls_final;
  std::optional<MachineSummary> machine;             // with a driven shaft
  std::optional<EnergyBalanceSummary> energy_balance;  // nullopt: no series row
  HealthSummary health;
  std::optional<EstimatesSummary> estimates;         // with a screw
  std::uint64_t state_hash = 0;                      // equal hashes: bitwise-equal runs
  std::string state_hash_hex() const;                // 16 hex digits, as in summary.json
};

io::JsonValue to_json(const Summary& s);

}  // namespace augur::app
