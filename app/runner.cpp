#include "app/runner.hpp"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <atomic>
#include <cstdarg>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <numeric>
#include <functional>
#include <map>
#include <fstream>
#include <numbers>
#include <optional>
#include <sstream>
#include <variant>

#include "app/case.hpp"
#include "app/checkpoint.hpp"
#include "app/run_folder.hpp"
#include "app/signals.hpp"
#include "app/transient.hpp"
#include "app/estimates.hpp"
#include "app/sensors.hpp"
#include "app/sweep.hpp"
#include "dem/contact/registry.hpp"
#include "dem/isa.hpp"
#include "dem/simulation.hpp"
#include "io/run_output.hpp"

namespace augur::app {
namespace {

namespace fs = std::filesystem;

// --- the run ------------------------------------------------------------------

// Series rows are buffered (each flush reopens run.h5 and extends every column) and
// written at least every kFlushWall_s of wall time, at checkpoints and at the end.
constexpr io::OutputOptions kOutput{.flush_rows = 256};
constexpr double kFlushWall_s = 1.0;

// printf to the run's log (RunControl::log; nullptr: silent)
[[gnu::format(printf, 2, 3)]] void say(std::FILE* log, const char* fmt, ...) {
  if (!log) return;
  va_list ap;
  va_start(ap, fmt);
  std::vfprintf(log, fmt, ap);
  va_end(ap);
  std::fflush(log);
}

class Runner {
 public:
  Runner(const Scenario& sc, const RunControl& ctl)
      : sc_(sc), ctl_(ctl), dir_(ctl.out_dir), health_(sc.health, sc.step_bound.speed_limit_m_s) {
    for (std::size_t k = 0; k < sc_.model.outlets.size(); ++k)
      load_cells_.emplace_back(k < sc_.load_cell_tau_s.size() ? sc_.load_cell_tau_s[k] : kDefaultLoadCellTau_s);
    for (const dem::Wall& w : sc_.model.walls) reach_.push_back(w.reach(sc_.model.domain.lo, sc_.model.domain.hi));
    for (const SensorSpec& s : sc_.sensors) sensors_.emplace_back(s, sc_.series_interval_s);
  }

  // A new run from the fills.
  Result start() {
    claim(RunFolder::Use::fresh);
    try {
      sim_ = std::make_unique<dem::Simulation>(sc_.model, sc_.seed);
      make_machine();
    } catch (const std::invalid_argument& e) {
      throw ScenarioError(sc_.path + ": " + e.what());
    }
    sim_->set_threads(ctl_.threads);
    for (std::size_t k = 0; k < sc_.fills.size(); ++k) {
      try {
        sim_->fill(sc_.fills[k]);
      } catch (const dem::InsertionError& e) {
        throw ScenarioError(fill_location(sc_, k) + ": " + e.what());
      }
    }
    sim_->refresh_forces();
    if (coupling_) coupling_->begin();
    last_outlet_kg_.assign(sc_.model.outlets.size(), 0.0);
    last_row_time_s_ = 0;
    create_output();
    record(true);
    return loop();
  }

  // A new run from the state in another run folder's checkpoint (Case::from_checkpoint):
  // the series and the summary's windows start there.
  Result start_from(const fs::path& from) {
    claim(RunFolder::Use::fresh);
    const dem::State& s = restore((from / "checkpoint.bin").string(), 0);
    for (const std::int32_t m : s.particles.material)
      if (m >= sc_.model.materials.size())
        throw ScenarioError(sc_.path + ": the checkpoint in " + from.string() + " has particles of material " + std::to_string(m) +
                            ", which this scenario does not define; keep the materials of the saved run");
    // a changed scenario: the contact lists and forces are made again with its parameters (the
    // particles keep their saved size and mass); an unchanged one continues bitwise
    std::ifstream saved(from / "scenario.yaml", std::ios::binary);
    std::stringstream text;
    text << saved.rdbuf();
    if (text.str() != sc_.text) sim_->refresh_forces();
    create_output();
    record(true);
    return loop();
  }

  // The run in dir_ continued from its checkpoint (augur run --resume).
  Result resume() {
    claim(RunFolder::Use::resume);
    const dem::State& s = restore((dir_ / "checkpoint.bin").string(), scenario_fingerprint(sc_.text));
    make_columns();
    out_.emplace(io::RunOutput::reopen(dir_, s.step, {sc_.text, sc_.seed, ctl_.threads}, column_names(), kOutput));
    // the rows before the checkpoint: the summary's means and the energy balance start at the first
    table_.rows = out_->written_rows();
    if (!table_.rows.empty()) first_row_ = table_.rows.front();
    if (sc_.stop_at_rest && !table_.rows.empty()) rest_s_ = came_to_rest();  // it had come to rest: nothing to continue
    say(ctl_.log, "augur: resuming %s at step %lld (t = %.6g s)\n", dir_.c_str(), static_cast<long long>(s.step), s.time_s);
    return loop();
  }

 private:
  bool writes() const { return !dir_.empty(); }

  // the output folder, locked for this run (app/run_folder.hpp)
  void claim(RunFolder::Use use) {
    if (!writes()) return;
    if (use == RunFolder::Use::fresh && ctl_.overwrite) use = RunFolder::Use::overwrite;
    folder_.emplace(dir_, use);
  }

  // the output folder of a new run (nothing when in memory only)
  void create_output() {
    make_columns();
    if (!writes()) return;  // the folder is claimed, empty of any earlier run
    io::write_file_atomic(dir_ / "scenario.yaml", sc_.text);
    io::write_file_atomic(dir_ / "source_path.txt", fs::absolute(sc_.path).string());
    out_.emplace(io::RunOutput::create(dir_, {sc_.text, sc_.seed, ctl_.threads}, column_names(), kOutput));
  }

  // The solver, the machine and the runner's own memory from a checkpoint file.
  // fingerprint: the scenario the checkpoint must be of (0: any, a changed scenario from a saved state)
  const dem::State& restore(const std::string& file, std::uint64_t fingerprint) {
    std::vector<double> extra;
    const dem::State s = read_checkpoint(file, &extra, fingerprint);
    sim_ = std::make_unique<dem::Simulation>(sc_.model, sc_.seed);
    make_machine();
    sim_->set_threads(ctl_.threads);
    sim_->restore(s);
    // extra: the runner's row memory (1 + outlets), then the machine (train 15 + its parts', coupling 8 (+ 6 with
    // the wall's forces), drive 13), then the load cells (2 per outlet), then the sensors
    const std::size_t nout = sc_.model.outlets.size(), nrun = 1 + nout;
    const std::size_t ntrain = coupling_ ? train_->save().size() : 0, ncoup = coupling_ ? coupling_->save().size() : 0;
    const std::size_t nmach = coupling_ ? ntrain + ncoup + 13 : 0;
    std::size_t nsens = 0;
    for (const Sensor& sn : sensors_) nsens += sn.state_size();
    if (extra.size() != nrun + nmach + 2 * nout + nsens)
      throw ScenarioError(file + ": this checkpoint is of a scenario with other outlets or another machine; start from a "
                          "checkpoint of this scenario, or run it from its fills");
    last_row_time_s_ = extra[0];
    last_outlet_kg_.assign(extra.begin() + 1, extra.begin() + static_cast<long>(nrun));
    if (coupling_) {
      const auto m = extra.begin() + static_cast<long>(nrun);
      const long nt = static_cast<long>(ntrain), nc = static_cast<long>(ncoup);
      train_->load(std::vector<double>(m, m + nt));
      coupling_->load(std::vector<double>(m + nt, m + nt + nc));
      load_drive(std::vector<double>(m + nt + nc, m + nt + nc + 13));
    }
    const std::size_t c0 = nrun + nmach;
    for (std::size_t k = 0; k < nout; ++k) load_cells_[k].load(extra[c0 + 2 * k], extra[c0 + 2 * k + 1]);
    std::size_t at = c0 + 2 * nout;
    for (Sensor& sn : sensors_) {
      sn.load(extra.data() + at);
      at += sn.state_size();
    }
    return sim_->state();
  }

  Result loop() {
    const double dt = sc_.model.dt_s;
    const std::int64_t total = std::max<std::int64_t>(1, std::llround(std::ceil(sc_.end_s / dt - 1e-9)));
    const std::int64_t every_row = std::max<std::int64_t>(1, std::llround(sc_.series_interval_s / dt));
    const std::int64_t every_snap = sc_.snapshot_interval_s > 0 ? std::max<std::int64_t>(1, std::llround(sc_.snapshot_interval_s / dt)) : 0;
    using clock = std::chrono::steady_clock;
    const auto t0 = clock::now();
    auto last_progress = t0, last_checkpoint = t0, last_flush = t0;
    const std::int64_t step0 = sim_->state().step;
    double particle_steps = 0;
    RunStatus status = RunStatus::completed;
    auto progress = [&](std::int64_t k, double wall, bool last) {
      const double rate = static_cast<double>(k - step0) / std::max(wall, 1e-9);
      ctl_.on_progress(Progress{sim_->state().time_s, sc_.end_s, k, total, rate, particle_steps / std::max(wall, 1e-9),
                                sim_->state().particles.size(), static_cast<double>(total - k) / rate, last});
    };
    while (sim_->state().step < total && !rest_s_) {
      if (coupling_)
        coupling_->step();
      else
        sim_->step();
      particle_steps += static_cast<double>(sim_->state().particles.size());
      sense_step(dt);
      const std::int64_t k = sim_->state().step;
      const bool last = k == total;
      const bool snap = (every_snap && k % every_snap == 0) || last;
      record(false, k % every_row == 0 || last, snap);
      if (failure_) {
        status = RunStatus::failed;
        if (!snap) record(false, false, true);  // the state that failed, for a look in ParaView
        break;
      }
      if (rest_s_) {  // time.stop_at_rest: the bed has come to rest, the run is done
        if (!snap) record(false, false, true);
        break;
      }
      const auto now = clock::now();
      const double wall = std::chrono::duration<double>(now - t0).count();
      if (ctl_.on_progress && (std::chrono::duration<double>(now - last_progress).count() > ctl_.progress_interval_s || last)) {
        last_progress = now;
        progress(k, wall, last);
      }
      const bool asked = ctl_.interrupt_after_steps >= 0 && k - step0 >= ctl_.interrupt_after_steps;
      if ((ctl_.stop && ctl_.stop()) || asked) {
        if (!last) status = RunStatus::interrupted;
        break;
      }
      if (out_ && std::chrono::duration<double>(now - last_flush).count() > kFlushWall_s) {
        last_flush = now;
        out_->flush();
      }
      if (ctl_.checkpoint_interval_s > 0 && std::chrono::duration<double>(now - last_checkpoint).count() > ctl_.checkpoint_interval_s) {
        last_checkpoint = now;
        checkpoint();
      }
    }
    const double wall = std::chrono::duration<double>(clock::now() - t0).count();
    if (ctl_.on_progress && (status != RunStatus::completed || rest_s_)) progress(sim_->state().step, wall, true);
    if (!failure_) checkpoint();  // a failed state is not worth resuming: the last checkpoint stays
    Result res;
    res.summary = make_summary(status, wall, particle_steps, sim_->state().step - step0);
    if (out_) {
      out_->flush();
      io::write_json(dir_ / "summary.json", to_json(res.summary));
      out_->close();
    }
    report(res.summary);
    std::vector<std::string> units;
    for (const SeriesColumn& c : cols_) units.push_back(c.unit);
    res.series = Series::from_table(table_, units);
    return res;
  }

  // the warnings and the failure or interruption line
  void report(const Summary& s) const {
    const dem::MassLedger& L = sim_->state().ledger;
    if (s.mass.inlet_backlog_kg > 0.05 * std::max(L.inserted_kg, 1e-30))
      say(ctl_.log, "augur: warning: the inlets are %.6g kg behind their mass rate: the inlet region is blocked\n",
          s.mass.inlet_backlog_kg);
    if (L.lost > L.crossed)
      say(ctl_.log, "augur: warning: %lld particles (%.6g kg) left the domain and were counted as lost\n",
          static_cast<long long>(L.lost - L.crossed), L.lost_kg - std::accumulate(L.crossed_kg.begin(), L.crossed_kg.end(), 0.0));
    for (std::size_t w = 0; w < sc_.model.walls.size(); ++w)
      if (L.crossed_kg[w] > 0)
        say(ctl_.log,
            "augur: warning: %.6g kg of particles were found on the solid side of wall '%s' (forced through it) and "
            "were counted as lost\n",
            L.crossed_kg[w], sc_.model.walls[w].name.c_str());
    if (sc_.model.energy_tally && sc_.model.contact.coulomb_limit == dem::CoulombLimit::total)
      say(ctl_.log, "augur: warning: contact.coulomb_limit total: the energy balance is not exact (the tangential "
                    "spring's energy near separation has no bound; docs/validation/contact_models.md)\n");
    const std::string where = writes() ? dir_.string() : std::string("the result (no output folder)");
    if (failure_) {
      std::string also;
      for (const std::string& c : failure_->also) also += (also.empty() ? "; also broken: " : ", ") + c;
      say(ctl_.log, "augur: the run FAILED at step %lld (t = %.6g s): %s: %s%s; the output up to then is in %s\n",
          static_cast<long long>(failure_->step), failure_->time_s, failure_->check.c_str(), failure_->reason.c_str(),
          also.c_str(), where.c_str());
    }
    if (s.came_to_rest_s)
      say(ctl_.log, "augur: came to rest at t = %.6g s (rms speed below %.3g m/s for %.3g s); the run is done\n",
          *s.came_to_rest_s, sc_.stop_at_rest->rms_speed_m_s, sc_.stop_at_rest->hold_s);
    if (s.status == RunStatus::interrupted) {
      if (writes())
        say(ctl_.log, "augur: interrupted at step %lld; checkpoint written. Continue with: augur run --resume %s\n",
            static_cast<long long>(sim_->state().step), dir_.c_str());
      else
        say(ctl_.log, "augur: interrupted at step %lld\n", static_cast<long long>(sim_->state().step));
    }
  }

  // The time-series columns, one table: name, unit and how the value is read.
  // A value may use row_ (energies, step report, hold-up of this row) and the
  // row memory (last_row_time_s_, last_outlet_kg_, updated after the row).
  struct SeriesColumn {
    std::string name, unit;
    std::function<double()> value;  // empty for a sensor column: record() reads it from its channel
  };
  struct RowContext {
    dem::Energies e;
    dem::StepReport r;
    Holdup holdup;
  };

  void make_columns() {
    cols_.clear();
    auto col = [this](std::string name, std::string unit, std::function<double()> f) {
      cols_.push_back({std::move(name), std::move(unit), std::move(f)});
    };
    const dem::State& s = sim_->state();
    const dem::MassLedger& L = s.ledger;
    col("time_s", "s", [&s] { return s.time_s; });
    col("step", "1", [&s] { return static_cast<double>(s.step); });
    col("particles", "1", [&s] { return static_cast<double>(s.particles.size()); });
    col("kinetic_energy_J", "J", [this] { return row_.e.kinetic_translational_J; });
    if (sc_.stop_at_rest)  // the rest criterion's channel
      col("rms_speed_m_s", "m/s", [&s] {
        double sum = 0;
        for (const Vec3& v : s.particles.v) sum += norm2(v);
        return s.particles.size() ? std::sqrt(sum / static_cast<double>(s.particles.size())) : 0.0;
      });
    col("rotational_energy_J", "J", [this] { return row_.e.kinetic_rotational_J; });
    col("potential_energy_J", "J", [this] { return row_.e.gravitational_J; });
    col("elastic_energy_J", "J", [this] { return row_.e.elastic_J; });
    col("pair_contacts", "1", [this] { return static_cast<double>(row_.r.pair_contacts); });
    col("wall_contacts", "1", [this] { return static_cast<double>(row_.r.wall_contacts); });
    col("max_overlap_ratio", "1", [this] { return row_.r.max_overlap_ratio; });
    col("mass_present_kg", "kg", [this] { return sim_->particle_mass_kg(); });
    col("mass_inserted_kg", "kg", [&L] { return L.inserted_kg; });
    col("mass_discharged_kg", "kg", [&L] { return L.discharged_kg; });
    col("mass_lost_kg", "kg", [&L] { return L.lost_kg; });
    for (std::size_t k = 0; k < sc_.model.outlets.size(); ++k) {
      const std::string o = "outlet." + sc_.model.outlets[k].name;
      col(o + ".discharged_kg", "kg", [&L, k] { return L.outlet_kg[k]; });
      col(o + ".mass_flow_kg_s", "kg/s", [this, &L, &s, k] {
        const double dt_row = s.time_s - last_row_time_s_;
        return dt_row > 0 ? (L.outlet_kg[k] - last_outlet_kg_[k]) / dt_row : 0.0;
      });
      col(o + ".load_cell_kg_s", "kg/s", [this, k] { return load_cells_[k].flow_kg_s(); });
    }
    // the particles' energy ledger (dem/model.hpp EnergyLedger), integrals since the start
    const dem::EnergyLedger& E = s.energy;
    if (sc_.model.energy_tally) {  // output.energy_balance: the contact dissipation is tallied
      col("dissipated_J", "J", [&E] { return E.dissipated_J(); });
      col("dissipated_pair_normal_J", "J", [&E] { return E.pair_normal_J; });
      col("dissipated_pair_tangential_J", "J", [&E] { return E.pair_tangential_J; });
      col("dissipated_pair_rolling_J", "J", [&E] { return E.pair_rolling_J; });
      col("dissipated_wall_normal_J", "J", [&E] { return E.wall_normal_J; });
      col("dissipated_wall_tangential_J", "J", [&E] { return E.wall_tangential_J; });
      col("dissipated_wall_rolling_J", "J", [&E] { return E.wall_rolling_J; });
    }
    col("particle_energy_inserted_J", "J", [&E] { return E.inserted_J; });
    col("particle_energy_discharged_J", "J", [&E] { return E.discharged_J; });
    col("particle_energy_lost_J", "J", [&E] { return E.lost_J; });
    if (coupling_) {
      constexpr double rpm = 60 / (2 * std::numbers::pi);
      col("shaft_speed_rpm", "rev/min", [this] { return train_->screw_speed_rad_s() * rpm; });
      col("motor_speed_rpm", "rev/min", [this] { return train_->rotor_speed_rad_s() * rpm; });
      col("motor_torque_Nm", "N m", [this] { return coupling_->motor_torque_Nm(); });
      col("coupling_torque_Nm", "N m", [this] { return train_->coupling_torque_Nm(); });
      col("shaft_torque_dem_Nm", "N m", [this] { return coupling_->load_torque_Nm(); });
      col("mechanical_power_W", "W", [this] { return coupling_->motor_torque_Nm() * train_->rotor_speed_rad_s(); });
      col("motor_work_J", "J", [this] { return train_->energy().motor_work_J; });
      col("dem_work_on_shaft_J", "J", [this] { return coupling_->dem_work_on_screw_J(); });
      col("gear_loss_J", "J", [this] { return train_->energy().gear_loss_J; });
      col("bearing_loss_J", "J", [this] { return train_->energy().bearing_loss_J; });
      col("motor_current_A", "A", [this] { return drive_out_.current_A; });
      col("electrical_power_W", "W", [this] { return drive_out_.P_electrical_W; });
      col("electrical_energy_J", "J", [this] { return electrical_J_; });
      col("motor_loss_J", "J", [this] { return motor_loss_J_; });
      col("drive_tripped", "1", [this] { return drive_out_.tripped ? 1.0 : 0.0; });
      col("train_kinetic_J", "J", [this] { return train_->energy().kinetic_J; });
      col("coupling_elastic_J", "J", [this] { return train_->energy().coupling_elastic_J; });
      col("coupling_loss_J", "J", [this] {
        const machine::ShaftTrainEnergy en = train_->energy();
        return en.coupling_damping_loss_J + en.clutch_slip_loss_J;
      });
      col("coupling_lag_J", "J", [this] { return coupling_->coupling_lag_J(); });
      // the drive train's parts (machine/parts.hpp): each one's columns, its loss and stored energy among them
      const std::vector<machine::Channel> parts = train_->channels();
      for (std::size_t i = 0; i < parts.size(); ++i)
        col(parts[i].name, parts[i].unit, [this, i] { return train_->channels()[i].value; });
    }
    if (sc_.screw) {
      const double annulus = sc_.screw->swept.annulus_volume_m3();
      col("holdup_kg", "kg", [this] { return row_.holdup.mass_kg; });
      col("fill_level", "1", [this, annulus] { return row_.holdup.bulk_volume_m3 / annulus; });
    }
    const char* xyz[3] = {"x", "y", "z"};
    for (std::size_t w = 0; w < sc_.model.walls.size(); ++w) {
      auto load = [this, w] { return w < row_.r.wall_loads.size() ? row_.r.wall_loads[w] : dem::WallLoad{}; };
      const std::string n = "wall." + sc_.model.walls[w].name;
      for (int d = 0; d < 3; ++d) col(n + ".force_" + xyz[d] + "_N", "N", [load, d] { return load().force_N[d]; });
      for (int d = 0; d < 3; ++d) col(n + ".torque_" + xyz[d] + "_Nm", "N m", [load, d] { return load().torque_Nm[d]; });
      col(n + ".work_J", "J", [&E, w] { return E.wall_work_J[w]; });
    }
    col_names_.clear();
    col_index_.clear();
    for (const SeriesColumn& c : cols_) {
      col_index_.emplace(c.name, col_names_.size());
      col_names_.push_back(c.name);
    }
    // the sensors read columns of the same row, after them (record)
    sensor_channel_.clear();
    for (std::size_t k = 0; k < sensors_.size(); ++k) {
      const auto it = col_index_.find(sensors_[k].spec().channel);
      if (it == col_index_.end()) {
        std::string names;
        for (const std::string& n : col_names_) names += (names.empty() ? "" : ", ") + n;
        throw ScenarioError(sc_.path + ":" + std::to_string(sc_.sensor_lines[k]) + ": sensors[" + std::to_string(k) +
                            "].channel: '" + sensors_[k].spec().channel + "'; expected a column of the series: " + names);
      }
      sensor_channel_.push_back(it->second);
      cols_.push_back({"sensor." + sensors_[k].spec().name, cols_[it->second].unit, nullptr});
      col_index_.emplace(cols_.back().name, col_names_.size());
      col_names_.push_back(cols_.back().name);
    }
    table_.names = col_names_;
  }

  std::vector<io::Column> column_names() const {
    std::vector<io::Column> c;
    for (const SeriesColumn& x : cols_) c.push_back({x.name, x.unit});
    return c;
  }

  // Sensors that see every step: the outlets' load cells.
  void sense_step(double dt) {
    const dem::MassLedger& L = sim_->state().ledger;
    for (std::size_t k = 0; k < load_cells_.size(); ++k) load_cells_[k].advance(L.outlet_kg[k], dt);
  }

  // One series row (and a snapshot) of the current state.
  void record(bool first, bool row = true, bool snap = true) {
    const dem::State& s = sim_->state();
    if (first) snap = row = true;
    if (snap && out_) out_->write_snapshot(s);
    if (snap && ctl_.on_snapshot) ctl_.on_snapshot(s);
    if (!row) return;
    row_.e = sim_->energies();
    row_.r = sim_->report();
    if (sc_.screw) row_.holdup = holdup(s.particles, sc_.screw->swept, sc_.bulk_density_kg_m3);
    std::vector<double> v;
    v.reserve(cols_.size());
    for (const SeriesColumn& c : cols_)
      if (c.value) v.push_back(c.value());
    for (std::size_t k = 0; k < sensors_.size(); ++k) v.push_back(sensors_[k].read(v[sensor_channel_[k]], s.time_s - last_row_time_s_));
    // row memory
    last_outlet_kg_ = s.ledger.outlet_kg;
    last_row_time_s_ = s.time_s;
    if (out_) out_->append_row(v);
    if (ctl_.on_row) ctl_.on_row(col_names_, v);
    if (first) first_row_ = v;
    if (!failure_) failure_ = check_health(v);
    table_.rows.push_back(std::move(v));
    if (sc_.stop_at_rest && !rest_s_) rest_s_ = came_to_rest();
  }

  // time.stop_at_rest: the time of the last row if the rms speed was below the threshold at
  // every row of the last hold_s, all after after_s; read from the table alone (a resumed run
  // decides as the uninterrupted one)
  std::optional<double> came_to_rest() const {
    const RestCriterion& c = *sc_.stop_at_rest;
    const std::size_t t = col_index_.at("time_s"), v = col_index_.at("rms_speed_m_s");
    const double now = table_.rows.back()[t];
    // the rows must span the hold (a run started from another folder's checkpoint has only its own)
    if (now - c.hold_s < c.after_s || table_.rows.front()[t] > now - c.hold_s || sim_->state().particles.size() == 0)
      return std::nullopt;
    for (auto row = table_.rows.rbegin(); row != table_.rows.rend() && (*row)[t] >= now - c.hold_s; ++row)
      if (!((*row)[v] < c.rms_speed_m_s)) return std::nullopt;
    return now;
  }

  // The health checks of this row (app/health.hpp).
  std::optional<HealthFailure> check_health(const std::vector<double>& v) {
    const dem::State& s = sim_->state();
    HealthRow h;
    h.step = s.step;
    h.time_s = s.time_s;
    h.names = col_names_;
    h.values = v;
    h.max_overlap_ratio = row_.r.max_overlap_ratio;
    h.lost_kg = s.ledger.lost_kg;
    h.inserted_kg = s.ledger.inserted_kg;
    if (sc_.model.energy_tally) {  // without the tally the dissipation, and so the balance, is unknown
      const Balance b = energy_balance([this](const std::string& name) { return row_value(first_row_, name); });
      h.energy_residual_J = b.residual_J;
      h.energy_gross_J = b.gross_J;
    }
    // fastest wall surface: v at the axis point plus the turning part, bounded by the reach (dem::Wall::Reach)
    for (std::size_t w = 0; w < reach_.size() && w < s.walls.size(); ++w) {
      const dem::WallState& ws = s.walls[w];
      const dem::Wall::Reach& r = reach_[w];
      const Vec3 u = rotate(ws.X_WB.q, r.axis), a = ws.X_WB.to_world(r.axis_point);
      const double w_along = dot(ws.w_WB, u), w_across = norm(ws.w_WB - w_along * u);
      const double about_axis = norm(ws.velocity_at(a)) + std::fabs(w_along) * r.radial_m +
                                w_across * std::hypot(r.radial_m, r.axial_m);
      const double about_origin = norm(ws.v_WBo) + norm(ws.w_WB) * r.origin_m;
      const double speed = std::min(about_axis, about_origin);
      if (speed > h.max_speed_m_s) {
        h.max_speed_m_s = speed;
        h.fastest = "surface of wall '" + sc_.model.walls[w].name + "'";
      }
    }
    const dem::Particles& P = s.particles;
    for (std::size_t i = 0; i < P.size(); ++i)
      if (const double speed = norm(P.v[i]); speed > h.max_speed_m_s) {
        h.max_speed_m_s = speed;
        h.fastest = "particle " + std::to_string(P.id[i]);
      }
    return health_.check(h);
  }

  double row_value(const std::vector<double>& row, const std::string& name) const {
    const auto it = col_index_.find(name);
    return it != col_index_.end() && it->second < row.size() ? row[it->second] : 0.0;
  }

  void checkpoint() {
    if (!out_) return;
    out_->flush();
    write_checkpoint((dir_ / "checkpoint.bin").string(), sim_->state(), extra_state(), scenario_fingerprint(sc_.text));
    io::write_json(dir_ / "checkpoint.json",
                   io::JsonValue::Object{{"step", sim_->state().step},
                                         {"time_s", sim_->state().time_s},
                                         {"threads", ctl_.threads}});
  }

  // Everything beyond the DEM state that the future depends on (checkpoint and state hash).
  std::vector<double> extra_state() const {
    std::vector<double> extra{last_row_time_s_};
    extra.insert(extra.end(), last_outlet_kg_.begin(), last_outlet_kg_.end());
    if (coupling_) {
      const std::vector<double> t = train_->save();
      extra.insert(extra.end(), t.begin(), t.end());
      const std::vector<double> c = coupling_->save(), d = save_drive();
      extra.insert(extra.end(), c.begin(), c.end());
      extra.insert(extra.end(), d.begin(), d.end());
    }
    for (const LoadCell& lc : load_cells_) {
      const std::vector<double> y = lc.save();
      extra.insert(extra.end(), y.begin(), y.end());
    }
    for (const Sensor& sn : sensors_) {
      const std::vector<double> y = sn.save();
      extra.insert(extra.end(), y.begin(), y.end());
    }
    return extra;
  }

  // FNV-1a over the DEM state hash and the extra state: equal hashes, bitwise-equal runs.
  std::uint64_t full_hash() const {
    std::uint64_t h = sim_->state_hash();
    const std::vector<double> x = extra_state();
    const auto* c = reinterpret_cast<const unsigned char*>(x.data());
    for (std::size_t k = 0; k < x.size() * sizeof(double); ++k) {
      h ^= c[k];
      h *= 1099511628211ULL;
    }
    return h;
  }

  Summary make_summary(RunStatus status, double wall_s, double particle_steps, std::int64_t steps) {
    const dem::State& s = sim_->state();
    const dem::MassLedger& L = s.ledger;
    const dem::StepReport& r = sim_->report();
    const StepBound& b = sc_.step_bound;
    Summary u;
    u.scenario = sc_.name;
    u.status = failure_ ? RunStatus::failed : status;
    u.failure = failure_;
    u.seed = sc_.seed;
    u.threads = ctl_.threads;
    u.kernel_path = isa::native_build() ? "native" : isa::name(sim_->isa_path());
    u.contact_model = dem::describe(sc_.model.contact);
    u.step = s.step;
    u.simulated_time_s = s.time_s;
    u.came_to_rest_s = rest_s_;
    u.time_step_s = sc_.model.dt_s;
    u.rayleigh_time_s = b.rayleigh_time_s;
    u.hertz_contact_time_s = b.contact_time_s;
    u.time_step_bound_s = b.bound_s;
    u.wall_time_s = wall_s;
    u.steps_per_s = static_cast<double>(steps) / std::max(wall_s, 1e-9);
    u.particle_steps_per_s = particle_steps / std::max(wall_s, 1e-9);
    u.particles = static_cast<std::int64_t>(s.particles.size());
    u.pair_contacts = r.pair_contacts;
    u.wall_contacts = r.wall_contacts;
    u.neighbour_list_builds = s.list_builds;
    const dem::Energies e = sim_->energies();
    u.kinetic_energy_J = e.kinetic_translational_J + e.kinetic_rotational_J;
    MassSummary& m = u.mass;
    m.inserted_kg = L.inserted_kg;
    m.present_kg = sim_->particle_mass_kg();
    m.discharged_kg = L.discharged_kg;
    m.lost_kg = L.lost_kg;
    m.lost_particles = L.lost;
    m.crossed_particles = L.crossed;
    for (std::size_t w = 0; w < sc_.model.walls.size(); ++w)
      if (L.crossed_kg[w] > 0) m.lost_through_walls_kg.emplace_back(sc_.model.walls[w].name, L.crossed_kg[w]);
    m.closure_error_kg = L.inserted_kg - m.present_kg - L.discharged_kg - L.lost_kg;
    for (double d : L.inlet_debt_kg) m.inlet_backlog_kg += d;
    for (std::size_t k = 0; k < sc_.model.outlets.size(); ++k)
      u.outlets.push_back({sc_.model.outlets[k].name, L.outlet_kg[k], s.time_s > 0 ? L.outlet_kg[k] / s.time_s : 0.0});
    for (std::size_t w = 0; w < sc_.model.walls.size() && w < r.wall_loads.size(); ++w)
      u.walls_final.push_back({sc_.model.walls[w].name, r.wall_loads[w].force_N, r.wall_loads[w].torque_Nm});
    // every window below is over the series rows in memory (after --resume: those kept and the new ones)
    u.machine = machine_summary(table_);
    u.energy_balance = energy_balance_summary(table_);
    u.health = {health_.limits(), health_.peaks(), health_.speed_limit_m_s()};
    if (u.machine) u.estimates = estimates_summary(*u.machine);
    u.state_hash = full_hash();
    return u;
  }

  // Steady-state means of the drive's series over the steady window [time.steady_from_s, end].
  std::optional<MachineSummary> machine_summary(const io::SeriesTable& t) const {
    if (!coupling_) return std::nullopt;
    MachineSummary m;
    m.screw = sc_.screw.has_value();
    std::vector<std::pair<double*, std::string>> keys = {
        {&m.shaft_speed_rpm, "shaft_speed_rpm"},         {&m.shaft_torque_Nm, "coupling_torque_Nm"},
        {&m.shaft_torque_dem_Nm, "shaft_torque_dem_Nm"}, {&m.motor_torque_Nm, "motor_torque_Nm"},
        {&m.motor_current_A, "motor_current_A"},         {&m.mechanical_power_W, "mechanical_power_W"},
        {&m.electrical_power_W, "electrical_power_W"}};
    if (m.screw) {
      keys.emplace_back(&m.holdup_kg, "holdup_kg");
      keys.emplace_back(&m.fill_level, "fill_level");
    }
    const double t0 = sc_.steady_from_s;
    std::vector<double> sum(keys.size(), 0.0);
    long n = 0;
    const std::size_t none = t.names.size(), it = t.column("time_s");
    const std::size_t iout = sc_.model.outlets.empty() ? none : t.column("outlet." + sc_.model.outlets[0].name + ".discharged_kg");
    double first_t = 0, first_kg = 0, last_t = 0, last_kg = 0;
    for (const std::vector<double>& v : t.rows) {
      if (it >= v.size() || v[it] < t0) continue;
      for (std::size_t k = 0; k < keys.size(); ++k) {
        const std::size_t i = t.column(keys[k].second);
        if (i < v.size()) sum[k] += v[i];
      }
      const double kg = iout < v.size() ? v[iout] : 0.0;
      if (n == 0) {
        first_t = v[it];
        first_kg = kg;
      }
      last_t = v[it];
      last_kg = kg;
      ++n;
    }
    m.window_start_s = t0;
    m.window_end_s = sc_.end_s;
    m.rows = n;
    for (std::size_t k = 0; k < keys.size(); ++k) *keys[k].first = n ? sum[k] / static_cast<double>(n) : 0.0;
    m.mass_flow_kg_s = last_t > first_t ? (last_kg - first_kg) / (last_t - first_t) : 0.0;
    m.drive_tripped = drive_out_.tripped;
    m.limiter_broken = train_->limiter_broken();
    m.transient = transient_metrics(t, transient_inputs(t0));
    return m;
  }

  // Energy balance from the first series row (the start) to now, each term the
  // change of its series column (so a resumed run gives the same figures):
  // in = electrical energy (or the speed source's work) + work of prescribed
  // moving walls + energy of inserted particles; out = every sink.
  // `start` gives a column's value in the first row.
  struct Balance {
    std::vector<EnergyTerm> in, out;
    double in_J = 0, out_J = 0;
    double residual_J = 0;  // in - out
    double gross_J = 0;     // the sum of the terms' magnitudes: the energy exchanged
    double dissipated_J = 0;  // the sum of the loss terms (motor, gears, bearings, parts, contacts)
  };
  Balance energy_balance(const std::function<double(const std::string&)>& start) const {
    const dem::Energies e = sim_->energies();
    const dem::EnergyLedger& E = sim_->state().energy;
    Balance b;
    enum class Kind { in, loss, change };  // a loss is dissipated; a change is stored or carried out
    auto term = [&b](Kind kind, const std::string& key, double v) {
      const bool in = kind == Kind::in;
      (in ? b.in : b.out).push_back({key, v});
      (in ? b.in_J : b.out_J) += v;
      b.gross_J += std::fabs(v);
      if (kind == Kind::loss) b.dissipated_J += v;
    };
    if (coupling_) {
      const machine::ShaftTrainEnergy en = train_->energy();
      if (sc_.machine->drive == DriveKind::speed) {
        term(Kind::in, "drive_work_J", en.motor_work_J - start("motor_work_J"));
      } else {
        term(Kind::in, "electrical_J", electrical_J_ - start("electrical_energy_J"));
        term(Kind::loss, "motor_loss_J", motor_loss_J_ - start("motor_loss_J"));
        if (const auto* dc = std::get_if<machine::DcMotor>(&sc_.machine->motor.motor))  // armature inductance, 0 at the start
          term(Kind::change, "motor_magnetic_J", 0.5 * dc->L_armature_H * drive_state_.dc.current_A * drive_state_.dc.current_A);
      }
      term(Kind::loss, "gear_loss_J", en.gear_loss_J - start("gear_loss_J"));
      term(Kind::loss, "bearing_loss_J", en.bearing_loss_J - start("bearing_loss_J"));
      term(Kind::loss, "coupling_loss_J", en.coupling_damping_loss_J + en.clutch_slip_loss_J - start("coupling_loss_J"));
      term(Kind::change, "coupling_lag_J", coupling_->coupling_lag_J() - start("coupling_lag_J"));
      term(Kind::change, "drive_train_kinetic_change_J", en.kinetic_J - start("train_kinetic_J"));
      term(Kind::change, "coupling_spring_change_J", en.coupling_elastic_J - start("coupling_elastic_J"));
      for (const machine::Channel& c : train_->energy_terms()) term(Kind::loss, c.name, c.value - start(c.name));  // the parts' losses
    }
    double walls = 0;  // prescribed moving walls; the coupled wall's work is the drive train's
    for (std::size_t w = 0; w < sc_.model.walls.size(); ++w)
      if (!coupling_ || w != coupling_->params().wall)
        walls += E.wall_work_J[w] - start("wall." + sc_.model.walls[w].name + ".work_J");
    term(Kind::in, "moving_walls_J", walls);
    term(Kind::in, "inserted_particles_J", E.inserted_J - start("particle_energy_inserted_J"));
    // each term a sum of changes, so that a balance over no time is exactly zero
    term(Kind::loss, "contact_normal_damping_J",
         (E.pair_normal_J - start("dissipated_pair_normal_J")) + (E.wall_normal_J - start("dissipated_wall_normal_J")));
    term(Kind::loss, "contact_tangential_J", (E.pair_tangential_J - start("dissipated_pair_tangential_J")) +
                                            (E.wall_tangential_J - start("dissipated_wall_tangential_J")));
    term(Kind::loss, "contact_rolling_J",
         (E.pair_rolling_J - start("dissipated_pair_rolling_J")) + (E.wall_rolling_J - start("dissipated_wall_rolling_J")));
    term(Kind::change, "particle_kinetic_change_J",
         (e.kinetic_translational_J - start("kinetic_energy_J")) + (e.kinetic_rotational_J - start("rotational_energy_J")));
    term(Kind::change, "particle_potential_change_J", e.gravitational_J - start("potential_energy_J"));
    term(Kind::change, "particle_elastic_change_J", e.elastic_J - start("elastic_energy_J"));
    term(Kind::change, "discharged_particles_J", E.discharged_J - start("particle_energy_discharged_J"));
    term(Kind::change, "lost_particles_J", E.lost_J - start("particle_energy_lost_J"));
    b.residual_J = b.in_J - b.out_J;
    return b;
  }
  std::optional<EnergyBalanceSummary> energy_balance_summary(const io::SeriesTable& t) const {
    if (t.rows.empty()) return std::nullopt;
    EnergyBalanceSummary u;
    // without the tally (output.energy_balance: false, the default) the contact
    // dissipation is not known, so no balance is claimed
    if (!sc_.model.energy_tally) return u;
    auto start = [&](const std::string& name) {
      const std::size_t i = t.column(name);
      return i < t.rows.front().size() ? t.rows.front()[i] : 0.0;
    };
    Balance b = energy_balance(start);
    // a scale that exists also for a closed system (no input): the larger of the input and the dissipation
    const double scale = std::max(std::fabs(b.in_J), std::fabs(b.dissipated_J));
    u.tallied = true;
    u.window_start_s = start("time_s");
    u.window_end_s = sim_->state().time_s;
    u.in = std::move(b.in);
    u.out = std::move(b.out);
    u.total_in_J = b.in_J;
    u.total_out_J = b.out_J;
    u.residual_J = b.residual_J;
    u.relative_residual = scale > 0 ? b.residual_J / scale : 0.0;
    u.exchanged_J = b.gross_J;
    u.residual_of_exchanged = b.gross_J > 0 ? b.residual_J / b.gross_J : 0.0;
    return u;
  }

  // What the transient metrics need beyond the series: drive start, trip and limiter latches.
  TransientInputs transient_inputs(double window_start_s) const {
    const MachineSpec& ms = *sc_.machine;
    TransientInputs in;
    in.t_start_s = ms.start_s;
    if (const auto* ind = std::get_if<machine::InductionDrive>(&ms.motor.motor); ind && ms.drive == DriveKind::induction)
      in.t_start_s = std::visit([](const auto& s) { return s.t_on_s; }, ind->starter);
    in.window_start_s = window_start_s;
    const machine::TorqueLimiter& lim = ms.train.limiter;
    in.limiter_limit_Nm = lim.kind == machine::TorqueLimiterKind::none ? 0.0 : lim.limit_Nm;
    in.limiter_is_shear_pin = lim.kind == machine::TorqueLimiterKind::shear_pin;
    in.limiter_broken = train_->limiter_broken();
    in.limiter_slip_rad = train_->limiter_slip_rad();
    in.tripped = drive_state_.protection.tripped;
    in.t_trip_s = drive_state_.protection.t_trip_s;
    in.trip_reason = drive_state_.protection.reason;
    return in;
  }

  // The CEMA 350 and ISO 7119 hand calculations for this screw and material,
  // at the measured steady fill level and speed and at the CEMA loading class,
  // beside the simulated figures.
  std::optional<EstimatesSummary> estimates_summary(const MachineSummary& m) const {
    if (!sc_.screw) return std::nullopt;
    EstimatesSummary e;
    e.geometry = sc_.screw->geometry;
    e.geometry_source = sc_.screw->source;
    e.inputs = sc_.estimates;
    e.speed_rpm = m.shaft_speed_rpm;
    e.fill_level = m.fill_level;
    e.holdup_kg = m.holdup_kg;
    e.mass_flow_kg_s = m.mass_flow_kg_s;
    e.material_power_W = m.material_power_W();
    e.shaft_power_W = m.shaft_power_W();
    e.mechanical_power_W = m.mechanical_power_W;
    e.at_measured_fill = screw_estimates(e.geometry, e.inputs, e.speed_rpm, e.fill_level);
    e.at_loading_class = screw_estimates(e.geometry, e.inputs, e.speed_rpm, cema_loading_fraction(e.inputs.loading_class));
    return e;
  }

  void make_machine() {
    if (!sc_.machine) return;
    const MachineSpec& ms = *sc_.machine;
    train_.emplace(ms.train);
    coupling::Drive drive;
    const double N = ms.train.gear.ratio, w_full = ms.speed_rpm * 2 * std::numbers::pi / 60;
    const double t0 = ms.start_s, ramp = ms.ramp_s;
    if (ms.drive == DriveKind::speed) {
      drive.speed = [=](double t) {
        if (t <= t0) return 0.0;
        const double f = ramp > 0 ? std::min(1.0, (t - t0) / ramp) : 1.0;
        return N * w_full * f;
      };
    } else {
      drive.torque = [this](double t, double h, double w) {
        drive_out_ = machine::drive_step(sc_.machine->motor, drive_state_, t, h, w);
        electrical_J_ += drive_out_.P_electrical_W * h;
        motor_loss_J_ += drive_out_.P_loss_W * h;
        return drive_out_.torque_Nm;
      };
    }
    coupling_.emplace(*sim_, *train_, ms.coupling, drive);
  }

  const Scenario& sc_;
  RunControl ctl_;
  fs::path dir_;  // the output folder; empty: in memory only
  std::optional<RunFolder> folder_;  // its lock, held while the run writes
  std::unique_ptr<dem::Simulation> sim_;
  std::optional<io::RunOutput> out_;
  std::optional<machine::ShaftTrain> train_;
  std::optional<coupling::ShaftCoupling> coupling_;
  machine::DriveState drive_state_;
  machine::DriveOutput drive_out_;
  double electrical_J_ = 0, motor_loss_J_ = 0;

  // drive state and the runner's energy integrals as numbers (checkpoints)
  std::vector<double> save_drive() const {
    const machine::DriveState& d = drive_state_;
    const double reason = d.protection.reason.empty() ? 0 : d.protection.reason == "overcurrent" ? 1 : 2;
    return {d.starter.switched ? 1.0 : 0.0, d.starter.t_switch_s, d.dc.current_A, d.protection.time_over_s, d.protection.i2t_A2s,
            d.protection.tripped ? 1.0 : 0.0, reason, d.protection.t_trip_s, electrical_J_, motor_loss_J_,
            drive_out_.current_A, drive_out_.P_electrical_W, drive_out_.tripped ? 1.0 : 0.0};
  }
  void load_drive(const std::vector<double>& v) {
    machine::DriveState& d = drive_state_;
    d.starter.switched = v[0] != 0;
    d.starter.t_switch_s = v[1];
    d.dc.current_A = v[2];
    d.protection.time_over_s = v[3];
    d.protection.i2t_A2s = v[4];
    d.protection.tripped = v[5] != 0;
    d.protection.reason = v[6] == 0 ? "" : v[6] == 1 ? "overcurrent" : "thermal overload";
    d.protection.t_trip_s = v[7];
    electrical_J_ = v[8];
    motor_loss_J_ = v[9];
    drive_out_.current_A = v[10];
    drive_out_.P_electrical_W = v[11];
    drive_out_.tripped = v[12] != 0;
  }
  std::vector<double> last_outlet_kg_;
  double last_row_time_s_ = 0;
  std::vector<LoadCell> load_cells_;   // per outlet
  std::vector<Sensor> sensors_;        // the scenario's sensors, and the column each reads
  std::vector<std::size_t> sensor_channel_;
  std::vector<SeriesColumn> cols_;
  RowContext row_;
  io::SeriesTable table_;                  // every row of the run (after --resume: the kept ones too)
  std::optional<double> rest_s_;           // time.stop_at_rest met at this time
  std::vector<std::string> col_names_;     // the names of cols_, and each one's index
  std::map<std::string, std::size_t> col_index_;
  std::vector<double> first_row_;          // the run's first row: the start of the health check's energy balance
  std::vector<dem::Wall::Reach> reach_;    // per wall: how far its surface lies from its axis
  HealthMonitor health_;
  std::optional<HealthFailure> failure_;
};

}  // namespace

std::string clock_text(double s) {
  if (!std::isfinite(s) || s < 0) return "--:--";
  const long t = std::lround(s);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
  return buf;
}

std::string shipped_file(const std::string& rel) {
#ifdef AUGUR_SOURCE_DIR
  if (!fs::exists(rel)) return (fs::path(AUGUR_SOURCE_DIR) / rel).string();
#endif
  return rel;
}

void plot_folder(const std::string& script_rel, const std::string& dir, const char* who) {
  const std::string script = shipped_file(script_rel);
  const std::string cmd = "/usr/bin/python3 '" + script + "' '" + dir + "'";
  if (!fs::exists(script) || !fs::exists("/usr/bin/python3")) {
    std::fprintf(stderr, "%s: plots: run %s\n", who, cmd.c_str());
    return;
  }
  if (std::system(cmd.c_str()) != 0) std::fprintf(stderr, "%s: the plotting script failed: %s\n", who, cmd.c_str());
}

namespace {

// The saved run folder of a checkpoint: its scenario and thread count.
void need_run_folder(const fs::path& d) {
  for (const char* f : {"scenario.yaml", "source_path.txt", "checkpoint.bin", "checkpoint.json"})
    if (!fs::exists(d / f))
      throw ScenarioError(d.string() + ": cannot resume: " + f +
                          " is missing; expected the output folder of an earlier augur run");
}
int saved_threads(const fs::path& d) {
  try {
    return std::max(1, YAML::LoadFile((d / "checkpoint.json").string())["threads"].as<int>());
  } catch (const YAML::Exception& e) {
    throw ScenarioError((d / "checkpoint.json").string() + ": unreadable (" + e.what() + "); start the run again");
  }
}
bool same_folder(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  return fs::equivalent(a, b, ec);
}

Result run_in_process(const Scenario& sc, RunControl ctl, const std::string& from) {
  if (from.empty()) {
    if (ctl.threads <= 0) ctl.threads = 1;
    return Runner(sc, ctl).start();
  }
  const int saved = saved_threads(from);
  if (ctl.threads <= 0) ctl.threads = saved;
  if (!ctl.out_dir.empty() && same_folder(ctl.out_dir, from)) {
    if (ctl.threads != saved)
      say(ctl.log, "augur: note: resuming with %d threads, the run used %d; results stay valid but are not bitwise "
                   "identical to an uninterrupted run\n", ctl.threads, saved);
    return Runner(sc, ctl).resume();
  }
  return Runner(sc, ctl).start_from(from);
}

}  // namespace

// --- the case ---------------------------------------------------------------------

FillCheck place_fills(const Scenario& sc) {
  dem::Simulation sim(sc.model, sc.seed);
  for (std::size_t k = 0; k < sc.fills.size(); ++k) {
    try {
      sim.fill(sc.fills[k]);
    } catch (const dem::InsertionError& e) {
      throw ScenarioError(fill_location(sc, k) + ": " + e.what());
    }
  }
  return {sim.state().particles.size(), sim.particle_mass_kg()};
}

Case Case::load(const std::string& path, std::vector<std::string> overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(path + ": cannot read the scenario file");
  std::stringstream text;
  text << in.rdbuf();
  return parse(text.str(), path, std::move(overrides));
}

Case Case::parse(std::string text, std::string path, std::vector<std::string> overrides) {
  Case c;
  c.sc_ = std::make_shared<const Scenario>(parse_scenario(text, path, overrides));
  c.text_ = std::move(text);
  c.path_ = std::move(path);
  c.overrides_ = std::move(overrides);
  return c;
}

Case Case::from_checkpoint(const std::string& dir) {
  const fs::path d(dir);
  need_run_folder(d);
  std::ifstream t(d / "scenario.yaml"), p(d / "source_path.txt");
  std::stringstream text;
  text << t.rdbuf();
  std::string source;
  std::getline(p, source);
  Case c = parse(text.str(), source);
  c.checkpoint_dir_ = dir;
  return c;
}

std::string Case::resolve(const std::string& key) const { return resolve_sweep_key(sc_->text, key, key); }

namespace {

// The text with the mappings above a key path created where absent ("health.max_speed_ratio" in a
// scenario without health:), so that a default can be set like a given value.
std::string with_parents(const std::string& text, const std::string& key) {
  YAML::Node doc = YAML::Load(text);
  YAML::Node n = doc;
  bool added = false;
  std::string part;
  for (std::size_t i = 0; i <= key.size(); ++i) {
    const char ch = i < key.size() ? key[i] : '.';
    if (ch != '.' && ch != '[') {
      part += ch;
      continue;
    }
    if (i == key.size()) break;  // the leaf itself is set by the override
    if (!part.empty()) {
      if (!n.IsMap()) return text;
      if (!n[part].IsDefined()) {
        n[part] = YAML::Node(YAML::NodeType::Map);
        added = true;
      }
      n.reset(n[part]);
    }
    part.clear();
    if (ch == '[') {
      const std::size_t close = key.find(']', i);
      if (close == std::string::npos || !n.IsSequence()) return text;
      const std::size_t idx = std::stoul(key.substr(i + 1, close - i - 1));
      if (idx >= n.size()) return text;
      n.reset(n[idx]);
      i = close;
      if (i + 1 < key.size() && key[i + 1] == '.') ++i;
    }
  }
  if (!added) return text;
  YAML::Emitter em;
  em << doc;
  return em.c_str();
}

}  // namespace

void Case::set(const std::string& key_or_alias, const std::string& value) {
  const std::string key = resolve(key_or_alias);
  // a default of a section the file leaves out: the section is made (only for parameters the loader reads)
  std::string text = text_;
  for (const ScenarioParam& p : sc_->params)
    if (p.path == key && !p.given) text = with_parents(text_, key);
  std::vector<std::string> o = overrides_;
  // a key set again replaces its earlier value
  std::erase_if(o, [&](const std::string& kv) { return kv.rfind(key + "=", 0) == 0; });
  o.push_back(key + "=" + value);
  sc_ = std::make_shared<const Scenario>(parse_scenario(text, path_, o));
  text_ = std::move(text);
  overrides_ = std::move(o);
}

const ScenarioParam& Case::param(const std::string& key_or_alias) const {
  const std::string key = resolve(key_or_alias);
  for (const ScenarioParam& p : sc_->params)
    if (p.path == key) return p;
  throw ScenarioError(key + ": no such parameter in " + path_ + " (augur params " + path_ + " lists them)");
}

int Result::exit_code() const {
  switch (summary.status) {
    case RunStatus::completed: return kExitOk;
    case RunStatus::failed: return kExitFailed;
    case RunStatus::interrupted: return kExitInterrupted;
  }
  return kExitFailed;
}

Result run(const Case& c, const RunControl& control) { return run_in_process(c.scenario(), control, c.checkpoint_dir()); }

// --- the command-line shell: signals and the progress line --------------------------

namespace {

RunControl cli_control(const RunOptions& opt) {
  RunControl ctl;
  ctl.out_dir = opt.out_dir;
  ctl.threads = opt.threads;
  ctl.interrupt_after_steps = opt.interrupt_after_steps;
  ctl.checkpoint_interval_s = opt.checkpoint_interval_s;
  ctl.overwrite = opt.overwrite;
  ctl.stop = stop_requested;
  if (opt.progress) {
    const bool tty = isatty(STDERR_FILENO);
    ctl.progress_interval_s = tty ? 1.0 : 10.0;
    ctl.on_progress = [tty](const Progress& p) {
      std::fprintf(stderr, "%st = %.4g / %.4g s  step %lld/%lld  %.3g steps/s  %.3g particle-steps/s  N = %zu  ETA %s%s%s",
                   tty ? "\r" : "", p.time_s, p.end_s, static_cast<long long>(p.step), static_cast<long long>(p.total_steps),
                   p.steps_per_s, p.particle_steps_per_s, p.particles, clock_text(p.eta_s).c_str(), tty ? "   " : "\n",
                   tty && p.last ? "\n" : "");
      std::fflush(stderr);
    };
  }
  return ctl;
}

}  // namespace

Result run_cli(const Scenario& sc, const RunOptions& opt, std::function<void(const dem::State&)> on_snapshot) {
  StopSignalScope signals;
  RunControl ctl = cli_control(opt);
  ctl.on_snapshot = std::move(on_snapshot);
  return run_in_process(sc, ctl, "");
}

int run_scenario(const Scenario& sc, const RunOptions& opt) { return run_cli(sc, opt).exit_code(); }

int resume_run(const std::string& dir, RunOptions opt) {
  need_run_folder(dir);
  const Case c = Case::from_checkpoint(dir);
  opt.out_dir = dir;
  StopSignalScope signals;
  return run(c, cli_control(opt)).exit_code();
}

}  // namespace augur::app
