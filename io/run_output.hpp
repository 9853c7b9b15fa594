// Run output: one HDF5 file (particle snapshots + time series), a CSV copy of
// the series, an XDMF sidecar for ParaView, and a small JSON writer.
//
//   DIR/run.h5      /particles/NNNNNN/{position_m, velocity_m_s, ...}, /series/<name>
//   DIR/series.csv  the same series rows, one header line of column names
//   DIR/run.xmf     XDMF 3 temporal collection of the snapshots (rewritten atomically)
//
// run.h5 is opened only while a snapshot or a batch of rows is written, so
// between writes it is closed and valid (an interrupted run leaves a usable
// file, and other programs may read it during the run).  Layout: docs/output_schema.md.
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
  std::size_t flush_rows = 1;  // rows buffered before they go to run.h5 and series.csv
  int deflate = 0;             // gzip level 0-9 of the snapshot datasets (0: contiguous, uncompressed)
};

class RunOutput {
 public:
  // Starts a new run in dir (created if needed); replaces run.h5, series.csv and run.xmf.
  static RunOutput create(const std::filesystem::path& dir, const RunInfo& info, std::vector<Column> columns,
                          OutputOptions opt = {});
  // Continues the run in dir from a checkpoint taken at resume_step: rows and
  // snapshots with step > resume_step are dropped (series.csv and run.xmf are
  // rewritten from run.h5), so continuing gives the files of an uninterrupted run.
  static RunOutput reopen(const std::filesystem::path& dir, std::int64_t resume_step, OutputOptions opt = {});

  RunOutput(RunOutput&&) noexcept;
  RunOutput& operator=(RunOutput&&) noexcept;
  RunOutput(const RunOutput&) = delete;
  RunOutput& operator=(const RunOutput&) = delete;
  ~RunOutput();  // close()s; errors are swallowed there, so call close() to see them

  void write_snapshot(const ParticleView& p);   // /particles/NNNNNN, then run.xmf
  void write_snapshot(const dem::State& s) { write_snapshot(particle_view(s)); }
  void append_row(const std::vector<double>& row);  // one value per column, in column order; step never decreases
  void flush();   // writes buffered rows (call before taking a checkpoint)
  void close();   // flush; idempotent

  const std::filesystem::path& dir() const { return dir_; }
  const std::vector<Column>& columns() const { return columns_; }
  std::size_t column(std::string_view name) const;  // index of a column; throws if absent
  std::int64_t rows() const { return rows_ + static_cast<std::int64_t>(pending_.size()); }
  std::int64_t snapshots() const { return static_cast<std::int64_t>(snaps_.size()); }

 private:
  struct SnapshotInfo {
    double time_s;
    std::int64_t step;
    std::int64_t n;
  };
  RunOutput() = default;
  void write_xmf() const;

  std::filesystem::path dir_;
  std::vector<Column> columns_;
  OutputOptions opt_;
  std::vector<SnapshotInfo> snaps_;
  std::vector<std::vector<double>> pending_;  // rows not yet in run.h5
  std::int64_t rows_ = 0;                     // rows in run.h5
  std::size_t step_col_ = 0;
  double last_step_ = -std::numeric_limits<double>::infinity();  // step of the last row
  std::ofstream csv_;
  bool open_ = false;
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
SeriesTable read_series_csv(const std::filesystem::path& path);  // throws std::runtime_error naming the file

}  // namespace augur::io
