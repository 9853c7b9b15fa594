// Run output: HDF5 (particle snapshots + time series), a CSV copy of the
// series, an XDMF sidecar for ParaView, and a small JSON writer.
//
//   DIR/run.h5                 run attributes, /series/<name>, /particles/NNNNNN (external links)
//   DIR/particles/NNNNNN.h5    one snapshot: position_m, velocity_m_s, ...
//   DIR/series.csv             the same series rows, one header line of column names
//   DIR/run.xmf                XDMF 3 temporal collection of the snapshot files
//
// Kill-safe: no file is ever modified in place except series.csv, which is only
// appended to.  A snapshot file and run.h5 are written whole under a temporary
// name and renamed, so a process killed at any point (SIGKILL, OOM killer)
// leaves every earlier snapshot and row readable; reopen() rebuilds run.h5,
// series.csv and run.xmf from what survived.  HDF5 never prints: its failures
// are one exception message each.  Layout: docs/output_schema.md.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "dem/vec3.hpp"

namespace augur::dem {
struct State;
}

namespace augur::io {

// A series column: name (carry the SI unit as suffix, e.g. "kinetic_energy_J") and unit ("J", "1", ...).
struct Column {
  std::string name;
  std::string unit;
};

// Written once as attributes of the root group.
struct RunInfo {
  std::string scenario;   // scenario text (e.g. the YAML input)
  std::uint64_t seed = 0;
  int threads = 1;
};

// Plain view of one particle snapshot; all spans have the same length n.
struct ParticleView {
  double time_s = 0;
  std::int64_t step = 0;
  std::span<const std::int64_t> id;
  std::span<const std::int32_t> material;
  std::span<const double> radius_m;
  std::span<const Vec3> position_m;
  std::span<const Vec3> velocity_m_s;
  std::span<const Vec3> angular_velocity_rad_s;
};
ParticleView particle_view(const dem::State& s);  // the particles of a solver state

struct OutputOptions {
  std::size_t flush_rows = 1;  // rows buffered before they go to series.csv (and run.h5)
  int deflate = 0;             // gzip level 0-9 of the snapshot datasets (0: contiguous, uncompressed)
  // run.h5 holds the whole series and is rewritten, not appended to (so that a
  // kill never damages it): at most this share of the wall time goes to
  // rewriting it on a flush or snapshot (it may then lag series.csv and
  // particles/ for a while; close() always brings it up to date).
  // Infinity: rewrite at every flush and snapshot.
  double rewrite_share = 0.02;
};

class RunOutput {
 public:
  // Starts a new run in dir (created if needed); replaces run.h5, series.csv and run.xmf.
  static RunOutput create(const std::filesystem::path& dir, const RunInfo& info, std::vector<Column> columns,
                          OutputOptions opt = {});
  // Continues the run in dir from a checkpoint taken at resume_step: rows and
  // snapshots with step > resume_step are dropped, so continuing gives the files
  // of an uninterrupted run.  The rows come from series.csv (its complete lines)
  // or run.h5, whichever holds more, the snapshots from particles/; run.h5,
  // series.csv and run.xmf are then rewritten.  This form needs run.h5 only for
  // its attributes and columns; the next one does not need it at all.
  static RunOutput reopen(const std::filesystem::path& dir, std::int64_t resume_step, OutputOptions opt = {});
  static RunOutput reopen(const std::filesystem::path& dir, std::int64_t resume_step, const RunInfo& info,
                          std::vector<Column> columns, OutputOptions opt = {});

  RunOutput(RunOutput&&) noexcept;
  RunOutput& operator=(RunOutput&&) noexcept;
  RunOutput(const RunOutput&) = delete;
  RunOutput& operator=(const RunOutput&) = delete;
  ~RunOutput();  // close()s; errors are swallowed there, so call close() to see them

  void write_snapshot(const ParticleView& p);   // particles/NNNNNN.h5, then run.xmf (and run.h5)
  void write_snapshot(const dem::State& s) { write_snapshot(particle_view(s)); }
  void append_row(const std::vector<double>& row);  // one value per column, in column order; step never decreases
  void flush();   // writes buffered rows to series.csv, then run.h5 (call before taking a checkpoint)
  void close();   // flush and bring run.h5 up to date; idempotent

  const std::filesystem::path& dir() const { return dir_; }
  const std::vector<Column>& columns() const { return columns_; }
  std::size_t column(std::string_view name) const;  // index of a column; throws if absent
  std::int64_t rows() const { return rows_ + static_cast<std::int64_t>(pending_.size()); }
  std::int64_t snapshots() const { return static_cast<std::int64_t>(snaps_.size()); }
  // every row so far (series.csv and the buffer), row by row: after reopen(), the rows kept
  std::vector<std::vector<double>> written_rows() const;

 private:
  struct SnapshotInfo {
    double time_s;
    std::int64_t step;
    std::int64_t n;
  };
  RunOutput() = default;
  void take(RunOutput& o) noexcept;  // the moves: every member, o left closed
  void write_xmf() const;
  void write_index();             // run.h5 from series_ and snaps_ (temporary file, then rename)
  void update_index(bool force);  // write_index unless the rewrite share says wait
  void append_csv(const std::vector<std::vector<double>>& rows);

  std::filesystem::path dir_;
  RunInfo info_;
  std::vector<Column> columns_;
  OutputOptions opt_;
  std::vector<SnapshotInfo> snaps_;
  std::vector<std::vector<double>> series_;   // every row in series.csv, by column (run.h5 is rewritten from it)
  std::vector<std::vector<double>> pending_;  // rows not yet in series.csv
  std::int64_t rows_ = 0;                     // rows in series.csv
  std::size_t step_col_ = 0;
  double last_step_ = -std::numeric_limits<double>::infinity();  // step of the last row
  std::ofstream csv_;
  bool open_ = false;
  bool index_stale_ = false;                  // run.h5 lags series_ or snaps_
  double index_cost_s_ = 0;                   // wall time of the last rewrite of run.h5
  double index_written_at_s_ = 0;             // when it was written (steady clock)
};

// --- JSON -------------------------------------------------------------------

// Null, bool, integer, number (non-finite written as null), string, array, or object (ordered).
struct JsonValue {
  using Array = std::vector<JsonValue>;
  using Object = std::vector<std::pair<std::string, JsonValue>>;
  std::variant<std::nullptr_t, bool, std::int64_t, double, std::string, Array, Object> v;

  JsonValue() : v(nullptr) {}
  JsonValue(std::nullptr_t) : v(nullptr) {}
  JsonValue(bool b) : v(b) {}
  template <class T>
    requires(std::is_integral_v<T> && !std::is_same_v<T, bool>)
  JsonValue(T i) : v(static_cast<std::int64_t>(i)) {}
  JsonValue(double d) : v(d) {}
  JsonValue(const char* s) : v(std::string(s)) {}
  JsonValue(std::string s) : v(std::move(s)) {}
  JsonValue(Array a) : v(std::move(a)) {}
  JsonValue(Object o) : v(std::move(o)) {}
};

std::string to_json(const JsonValue& value, int indent = 2);   // indent 0: one line
// Writes path atomically (temporary file in the same folder, then rename).
void write_json(const std::filesystem::path& path, const JsonValue& value);
inline void write_summary_json(const std::filesystem::path& path, const JsonValue::Object& fields) {
  write_json(path, JsonValue(fields));
}
// Atomic text-file write used for run.xmf and the JSON files.
void write_file_atomic(const std::filesystem::path& path, std::string_view text);

// series.csv read back (summaries, tests): column names and numeric rows.
struct SeriesTable {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  // index of the column with this name; names.size() if there is none
  std::size_t column(std::string_view name) const;
};
// A last line without its newline (a killed writer) is not a row.  Throws std::runtime_error naming the file.
SeriesTable read_series_csv(const std::filesystem::path& path);

}  // namespace augur::io
