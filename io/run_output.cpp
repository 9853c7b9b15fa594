#include "io/run_output.hpp"

#include <hdf5.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <numeric>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <type_traits>
#include <utility>

#include "dem/model.hpp"

#ifndef AUGUR_VERSION
#define AUGUR_VERSION "unknown"
#endif

namespace augur::io {

namespace fs = std::filesystem;
static_assert(sizeof(Vec3) == 3 * sizeof(double) && std::is_standard_layout_v<Vec3>, "Vec3 is written as 3 doubles");

namespace {

constexpr hsize_t kSeriesChunk = 1024;
constexpr std::int32_t kFormatVersion = 2;  // 2: one file per snapshot under particles/, linked from run.h5

// --- HDF5: silent, and each failure one message ---------------------------------

// HDF5 prints its whole error stack (20-40 lines) on every failure unless told not to
void quiet_hdf5() {
  static const bool quiet = [] {
    H5open();
    return H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr) >= 0;
  }();
  (void)quiet;
}

// the most specific description on HDF5's error stack, which is then cleared
std::string hdf5_reason() {
  std::string why;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_DOWNWARD,
      [](unsigned, const H5E_error2_t* e, void* out) -> herr_t {
        if (e->desc && *e->desc) *static_cast<std::string*>(out) = e->desc;
        return 0;
      },
      &why);
  H5Eclear2(H5E_DEFAULT);
  return why;
}

[[noreturn]] void fail(const std::string& what) {
  const std::string why = hdf5_reason();
  throw std::runtime_error("HDF5: cannot " + what + (why.empty() ? "" : " (" + why + ")"));
}

// --- HDF5 helpers (C API, RAII handles, errors as exceptions) -----------------

template <herr_t (*Close)(hid_t)>
class Handle {
 public:
  explicit Handle(hid_t id, const std::string& what) : id_(id) {
    if (id_ < 0) fail(what);
  }
  Handle(Handle&& o) noexcept : id_(std::exchange(o.id_, -1)) {}
  Handle& operator=(Handle&&) = delete;
  ~Handle() {
    if (id_ >= 0) Close(id_);
  }
  operator hid_t() const { return id_; }
  // closes now and reports a failure (a file's last metadata is written here)
  void close(const std::string& what) {
    if (Close(std::exchange(id_, -1)) < 0) fail(what);
  }

 private:
  hid_t id_;
};
using File = Handle<H5Fclose>;
using Group = Handle<H5Gclose>;
using Dataset = Handle<H5Dclose>;
using Space = Handle<H5Sclose>;
using Attr = Handle<H5Aclose>;
using Type = Handle<H5Tclose>;
using Plist = Handle<H5Pclose>;

void check(herr_t r, const std::string& what) {
  if (r < 0) fail(what);
}

Type string_type() {
  Type t(H5Tcopy(H5T_C_S1), "copy string type");
  check(H5Tset_size(t, H5T_VARIABLE), "size string type");
  check(H5Tset_cset(t, H5T_CSET_UTF8), "set UTF-8");
  return t;
}

// HDF5 memory type of T, and scalar attributes of it
template <class T>
hid_t native();
template <> hid_t native<double>() { return H5T_NATIVE_DOUBLE; }
template <> hid_t native<std::int64_t>() { return H5T_NATIVE_INT64; }
template <> hid_t native<std::int32_t>() { return H5T_NATIVE_INT32; }
template <> hid_t native<std::uint64_t>() { return H5T_NATIVE_UINT64; }

template <class T>
void put_attr(hid_t loc, const char* name, T value) {
  Space s(H5Screate(H5S_SCALAR), "create scalar space");
  Attr a(H5Acreate2(loc, name, native<T>(), s, H5P_DEFAULT, H5P_DEFAULT), std::string("create attribute ") + name);
  check(H5Awrite(a, native<T>(), &value), std::string("write attribute ") + name);
}

template <class T>
T get_attr(hid_t loc, const char* name) {
  Attr a(H5Aopen(loc, name, H5P_DEFAULT), std::string("open attribute ") + name);
  T value{};
  check(H5Aread(a, native<T>(), &value), std::string("read attribute ") + name);
  return value;
}

void put_strings(hid_t loc, const char* name, const std::vector<std::string>& values, bool scalar) {
  std::vector<const char*> p;
  for (const auto& v : values) p.push_back(v.c_str());
  const hsize_t n = p.size();
  Space s(scalar ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, nullptr), "create string space");
  Type t = string_type();
  Attr a(H5Acreate2(loc, name, t, s, H5P_DEFAULT, H5P_DEFAULT), std::string("create attribute ") + name);
  check(H5Awrite(a, t, p.data()), std::string("write attribute ") + name);
}
void put_string(hid_t loc, const char* name, const std::string& value) { put_strings(loc, name, {value}, true); }

std::vector<std::string> get_strings(hid_t loc, const char* name) {
  Attr a(H5Aopen(loc, name, H5P_DEFAULT), std::string("open attribute ") + name);
  Space s(H5Aget_space(a), "get attribute space");
  const hssize_t n = H5Sget_simple_extent_npoints(s);
  std::vector<char*> p(static_cast<std::size_t>(std::max<hssize_t>(n, 0)), nullptr);
  Type t = string_type();
  check(H5Aread(a, t, p.data()), std::string("read attribute ") + name);
  std::vector<std::string> out;
  for (char* c : p) {
    out.emplace_back(c ? c : "");
    H5free_memory(c);
  }
  return out;
}

// dataset of native T with dims; optional chunking (+ shuffle/deflate)
template <class T>
void put_dataset(hid_t loc, const char* name, const T* data, std::vector<hsize_t> dims, const char* unit, int deflate) {
  Space s(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), "create dataspace");
  Plist dcpl(H5Pcreate(H5P_DATASET_CREATE), "create dcpl");
  if (deflate > 0 && dims[0] > 0) {
    std::vector<hsize_t> chunk = dims;
    chunk[0] = std::min<hsize_t>(dims[0], 65536);
    check(H5Pset_chunk(dcpl, static_cast<int>(chunk.size()), chunk.data()), "set chunk");
    check(H5Pset_shuffle(dcpl), "set shuffle");
    check(H5Pset_deflate(dcpl, static_cast<unsigned>(deflate)), "set deflate");
  }
  Dataset d(H5Dcreate2(loc, name, native<T>(), s, H5P_DEFAULT, dcpl, H5P_DEFAULT), std::string("create dataset ") + name);
  if (dims[0] > 0) check(H5Dwrite(d, native<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data), std::string("write ") + name);
  put_string(d, "unit", unit);
}

std::vector<double> read_doubles(hid_t d) {
  Space s(H5Dget_space(d), "get dataspace");
  std::vector<double> v(static_cast<std::size_t>(H5Sget_simple_extent_npoints(s)));
  if (!v.empty()) check(H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "read dataset");
  return v;
}

std::string snap_name(std::size_t k) {
  char b[32];
  std::snprintf(b, sizeof b, "%06zu", k);
  return b;
}

// shortest text that reads back to the same double
std::string num(double x) {
  std::array<char, 32> b;
  auto r = std::to_chars(b.data(), b.data() + b.size(), x);
  return std::string(b.data(), r.ptr);
}

std::string csv_line(const std::vector<double>& row) {
  std::string s;
  for (std::size_t c = 0; c < row.size(); ++c) {
    if (c) s += ',';
    s += num(row[c]);
  }
  return s + '\n';
}

std::string csv_header(const std::vector<Column>& cols) {
  std::string s;
  for (std::size_t c = 0; c < cols.size(); ++c) s += (c ? "," : "") + cols[c].name;
  return s + '\n';
}

fs::path h5_path(const fs::path& dir) { return dir / "run.h5"; }
fs::path csv_path(const fs::path& dir) { return dir / "series.csv"; }
std::string snap_rel(std::size_t k) { return "particles/" + snap_name(k) + ".h5"; }  // relative to the run folder

double clock_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// HDF5 files are opened without HDF5's file lock, so that a reader holding one
// open (h5py, ParaView) during the run does not make the run fail.
Plist no_lock() {
  Plist fapl(H5Pcreate(H5P_FILE_ACCESS), "create fapl");
#if H5_VERSION_GE(1, 10, 7)
  check(H5Pset_file_locking(fapl, false, true), "disable file locking");
#endif
  return fapl;
}
File open_read(const fs::path& p) { return File(H5Fopen(p.c_str(), H5F_ACC_RDONLY, no_lock()), "open " + p.string()); }

// Writes an HDF5 file whole: under NAME.tmp, closed, then renamed over NAME, so a
// process killed at any point leaves the old file or the new one, never a part.
template <class Body>
void write_whole(const fs::path& path, Body&& body) {
  fs::path tmp = path;
  tmp += ".tmp";
  try {
    File f(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, no_lock()), "create " + tmp.string());
    body(static_cast<hid_t>(f));
    f.close("write " + tmp.string());
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
  fs::rename(tmp, path);
}

void check_columns(const std::vector<Column>& columns) {
  bool has_step = false;
  for (std::size_t c = 0; c < columns.size(); ++c) {
    const auto& n = columns[c].name;
    if (n.empty() || n == "." || n == ".." || n.find_first_of(",/\"\\ \t\r\n") != std::string::npos)
      throw std::invalid_argument("RunOutput: bad column name '" + n + "'");
    for (std::size_t d = 0; d < c; ++d)
      if (columns[d].name == n) throw std::invalid_argument("RunOutput: duplicate column '" + n + "'");
    has_step |= n == "step";
  }
  if (!has_step) throw std::invalid_argument("RunOutput: the series needs a 'step' column (used on resume)");
}

// index of a snapshot file name ("000012.h5" or "000012.h5.tmp"); none for other names
std::optional<std::size_t> snap_index(const std::string& name) {
  const std::size_t dot = name.find('.');
  if (dot == 0 || dot == std::string::npos) return std::nullopt;
  const std::string ext = name.substr(dot);
  if (ext != ".h5" && ext != ".h5.tmp") return std::nullopt;
  std::size_t k = 0;
  const auto r = std::from_chars(name.data(), name.data() + dot, k);
  if (r.ec != std::errc() || r.ptr != name.data() + dot) return std::nullopt;
  return k;
}

// removes the snapshot files (and temporaries) with index >= from
void remove_snapshots(const fs::path& dir, std::size_t from) {
  std::error_code ec;
  std::vector<fs::path> doomed;
  for (const auto& e : fs::directory_iterator(dir / "particles", ec)) {
    const auto k = snap_index(e.path().filename().string());
    if (k && *k >= from) doomed.push_back(e.path());
  }
  for (const auto& p : doomed) fs::remove(p);
}

// --- what a killed run left (reopen) ---

// rows from the complete lines of series.csv, if its header names these columns
std::vector<std::vector<double>> csv_rows(const fs::path& path, const std::vector<Column>& cols) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str(), header = csv_header(cols);
  std::vector<std::vector<double>> rows;
  if (text.compare(0, header.size(), header) != 0) return rows;
  for (std::size_t p = header.size(), e; (e = text.find('\n', p)) != std::string::npos; p = e + 1) {
    std::vector<double> row;
    for (std::size_t q = p; q <= e;) {
      std::size_t f = text.find(',', q);
      if (f == std::string::npos || f > e) f = e;
      double x = 0;
      const auto r = std::from_chars(text.data() + q, text.data() + f, x);
      if (r.ec != std::errc() || r.ptr != text.data() + f) return rows;  // a damaged line ends the rows
      row.push_back(x);
      q = f + 1;
    }
    if (row.size() != cols.size()) return rows;
    rows.push_back(std::move(row));
  }
  return rows;
}

// rows from run.h5's /series, if it holds these columns (none if it cannot be read)
std::vector<std::vector<double>> h5_rows(const fs::path& path, const std::vector<Column>& cols) {
  std::vector<std::vector<double>> rows;
  if (!fs::exists(path)) return rows;
  try {
    File f = open_read(path);
    std::vector<std::vector<double>> by_col;
    for (const Column& c : cols) {
      Dataset d(H5Dopen2(f, ("series/" + c.name).c_str(), H5P_DEFAULT), "open /series/" + c.name);
      by_col.push_back(read_doubles(d));
      if (by_col.back().size() != by_col.front().size()) return rows;
    }
    for (std::size_t r = 0; !by_col.empty() && r < by_col[0].size(); ++r) {
      std::vector<double>& row = rows.emplace_back();
      for (const auto& c : by_col) row.push_back(c[r]);
    }
  } catch (const std::exception&) {
    rows.clear();
  }
  return rows;
}

struct SnapHead {
  double time_s;
  std::int64_t step;
  std::int64_t n;
};
std::optional<SnapHead> read_snap_head(const fs::path& path) {
  try {
    File f = open_read(path);
    Dataset r(H5Dopen2(f, "radius_m", H5P_DEFAULT), "open radius_m");
    Space sp(H5Dget_space(r), "get dataspace");
    return SnapHead{get_attr<double>(f, "time_s"), get_attr<std::int64_t>(f, "step"), H5Sget_simple_extent_npoints(sp)};
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace

ParticleView particle_view(const dem::State& s) {
  const auto& p = s.particles;
  return {s.time_s, s.step, p.id, p.material, p.radius, p.x, p.v, p.omega};
}

// --- RunOutput ------------------------------------------------------------------

RunOutput RunOutput::create(const fs::path& dir, const RunInfo& info, std::vector<Column> columns, OutputOptions opt) {
  quiet_hdf5();
  check_columns(columns);
  fs::create_directories(dir / "particles");
  remove_snapshots(dir, 0);
  RunOutput out;
  out.dir_ = dir;
  out.info_ = info;
  out.columns_ = std::move(columns);
  out.opt_ = opt;
  out.series_.assign(out.columns_.size(), {});
  out.step_col_ = out.column("step");
  write_file_atomic(csv_path(dir), csv_header(out.columns_));
  out.csv_.open(csv_path(dir), std::ios::binary | std::ios::app);
  if (!out.csv_) throw std::runtime_error("RunOutput: cannot write " + csv_path(dir).string());
  out.index_stale_ = true;
  out.write_index();
  out.write_xmf();
  out.open_ = true;
  return out;
}

RunOutput RunOutput::reopen(const fs::path& dir, std::int64_t resume_step, OutputOptions opt) {
  quiet_hdf5();
  RunInfo info;
  std::vector<Column> cols;
  {
    File f = open_read(h5_path(dir));
    info.scenario = get_strings(f, "scenario").at(0);
    info.seed = get_attr<std::uint64_t>(f, "seed");
    info.threads = get_attr<std::int32_t>(f, "threads");
    Group series(H5Gopen2(f, "series", H5P_DEFAULT), "open /series in " + h5_path(dir).string());
    for (const auto& n : get_strings(series, "columns")) {
      Dataset d(H5Dopen2(series, n.c_str(), H5P_DEFAULT), "open /series/" + n + " in " + h5_path(dir).string());
      cols.push_back({n, get_strings(d, "unit").at(0)});
    }
  }
  return reopen(dir, resume_step, info, std::move(cols), opt);
}

RunOutput RunOutput::reopen(const fs::path& dir, std::int64_t resume_step, const RunInfo& info,
                            std::vector<Column> columns, OutputOptions opt) {
  quiet_hdf5();
  check_columns(columns);
  RunOutput out;
  out.dir_ = dir;
  out.info_ = info;
  out.columns_ = std::move(columns);
  out.opt_ = opt;
  out.step_col_ = out.column("step");
  std::error_code ec;
  for (const char* t : {"run.h5.tmp", "series.csv.tmp", "run.xmf.tmp"}) fs::remove(dir / t, ec);
  fs::create_directories(dir / "particles");

  // rows: series.csv's complete lines or run.h5's series, whichever holds more, up to resume_step
  auto upto = [&](std::vector<std::vector<double>> rows) {
    std::size_t keep = 0;
    while (keep < rows.size() && rows[keep][out.step_col_] <= static_cast<double>(resume_step) &&
           (keep == 0 || rows[keep][out.step_col_] >= rows[keep - 1][out.step_col_]))
      ++keep;
    rows.resize(keep);
    return rows;
  };
  std::vector<std::vector<double>> rows = upto(csv_rows(csv_path(dir), out.columns_));
  if (auto h5 = upto(h5_rows(h5_path(dir), out.columns_)); h5.size() > rows.size()) rows = std::move(h5);
  out.series_.assign(out.columns_.size(), {});
  std::string text = csv_header(out.columns_);
  for (const auto& r : rows) {
    for (std::size_t c = 0; c < r.size(); ++c) out.series_[c].push_back(r[c]);
    text += csv_line(r);
  }
  out.rows_ = static_cast<std::int64_t>(rows.size());
  if (!rows.empty()) out.last_step_ = rows.back()[out.step_col_];

  // snapshots: the readable files in order, up to the first one past resume_step
  for (std::size_t k = 0;; ++k) {
    const fs::path p = dir / snap_rel(k);
    if (!fs::exists(p)) break;
    const auto h = read_snap_head(p);
    if (!h || h->step > resume_step || (!out.snaps_.empty() && h->step < out.snaps_.back().step)) break;
    out.snaps_.push_back({h->time_s, h->step, h->n});
  }

  // every file rewritten from what was kept; the dropped snapshot files go last
  write_file_atomic(csv_path(dir), text);
  out.csv_.open(csv_path(dir), std::ios::binary | std::ios::app);
  if (!out.csv_) throw std::runtime_error("RunOutput: cannot append to " + csv_path(dir).string());
  out.index_stale_ = true;
  out.write_index();
  out.write_xmf();
  remove_snapshots(dir, out.snaps_.size());
  out.open_ = true;
  return out;
}

void RunOutput::take(RunOutput& o) noexcept {
  dir_ = std::move(o.dir_);
  info_ = std::move(o.info_);
  columns_ = std::move(o.columns_);
  opt_ = o.opt_;
  snaps_ = std::move(o.snaps_);
  series_ = std::move(o.series_);
  pending_ = std::move(o.pending_);
  rows_ = o.rows_;
  step_col_ = o.step_col_;
  last_step_ = o.last_step_;
  csv_ = std::move(o.csv_);
  open_ = std::exchange(o.open_, false);
  index_stale_ = o.index_stale_;
  index_cost_s_ = o.index_cost_s_;
  index_written_at_s_ = o.index_written_at_s_;
}

RunOutput::RunOutput(RunOutput&& o) noexcept { take(o); }

RunOutput& RunOutput::operator=(RunOutput&& o) noexcept {
  if (this != &o) {
    try {
      close();
    } catch (...) {
    }
    take(o);
  }
  return *this;
}

RunOutput::~RunOutput() {
  try {
    close();
  } catch (...) {
  }
}

std::size_t RunOutput::column(std::string_view name) const {
  for (std::size_t c = 0; c < columns_.size(); ++c)
    if (columns_[c].name == name) return c;
  throw std::out_of_range("RunOutput: no column '" + std::string(name) + "'");
}

void RunOutput::append_row(const std::vector<double>& row) {
  if (!open_) throw std::logic_error("RunOutput: append_row after close");
  if (row.size() != columns_.size())
    throw std::invalid_argument("RunOutput: row has " + std::to_string(row.size()) + " values, expected " +
                                std::to_string(columns_.size()));
  if (!(row[step_col_] >= last_step_)) throw std::invalid_argument("RunOutput: row steps must not decrease");
  last_step_ = row[step_col_];
  pending_.push_back(row);
  if (pending_.size() >= std::max<std::size_t>(opt_.flush_rows, 1)) flush();
}

// the buffered rows to series.csv (one write; safe once it returns), then to series_
void RunOutput::append_csv(const std::vector<std::vector<double>>& rows) {
  if (rows.empty()) return;
  std::string text;
  for (const auto& r : rows) text += csv_line(r);
  csv_.write(text.data(), static_cast<std::streamsize>(text.size()));
  csv_.flush();
  if (!csv_) throw std::runtime_error("RunOutput: cannot write " + csv_path(dir_).string() + " (disk full?)");
  for (const auto& r : rows)
    for (std::size_t c = 0; c < r.size(); ++c) series_[c].push_back(r[c]);
  rows_ += static_cast<std::int64_t>(rows.size());
  index_stale_ = true;
}

std::vector<std::vector<double>> RunOutput::written_rows() const {
  std::vector<std::vector<double>> rows(static_cast<std::size_t>(rows_), std::vector<double>(columns_.size()));
  for (std::size_t c = 0; c < series_.size(); ++c)
    for (std::size_t r = 0; r < rows.size() && r < series_[c].size(); ++r) rows[r][c] = series_[c][r];
  rows.insert(rows.end(), pending_.begin(), pending_.end());
  return rows;
}

void RunOutput::flush() {
  if (!open_) return;
  append_csv(pending_);
  pending_.clear();
  update_index(false);
}

void RunOutput::write_snapshot(const ParticleView& p) {
  if (!open_) throw std::logic_error("RunOutput: write_snapshot after close");
  const std::size_t n = p.radius_m.size();
  if (p.id.size() != n || p.material.size() != n || p.position_m.size() != n || p.velocity_m_s.size() != n ||
      p.angular_velocity_rad_s.size() != n)
    throw std::invalid_argument("RunOutput: snapshot arrays differ in length");
  if (!snaps_.empty() && p.step < snaps_.back().step)
    throw std::invalid_argument("RunOutput: snapshot steps must not decrease");
  if (n > static_cast<std::size_t>(INT32_MAX)) throw std::length_error("RunOutput: too many particles");
  append_csv(pending_);  // rows first, so no file holds a snapshot newer than its series
  pending_.clear();
  write_whole(dir_ / snap_rel(snaps_.size()), [&](hid_t f) {
    put_attr(f, "time_s", p.time_s);
    put_attr(f, "step", p.step);
    const hsize_t N = n;
    const int z = opt_.deflate;
    put_dataset(f, "position_m", reinterpret_cast<const double*>(p.position_m.data()), {N, 3}, "m", z);
    put_dataset(f, "velocity_m_s", reinterpret_cast<const double*>(p.velocity_m_s.data()), {N, 3}, "m/s", z);
    put_dataset(f, "angular_velocity_rad_s", reinterpret_cast<const double*>(p.angular_velocity_rad_s.data()), {N, 3},
                "rad/s", z);
    put_dataset(f, "radius_m", p.radius_m.data(), {N}, "m", z);
    put_dataset(f, "id", p.id.data(), {N}, "1", z);
    put_dataset(f, "material", p.material.data(), {N}, "1", z);
    // 0..n-1: Polyvertex connectivity for XDMF readers (they make no cells without it)
    std::vector<std::int32_t> vertex(n);
    std::iota(vertex.begin(), vertex.end(), 0);
    put_dataset(f, "vertex_index", vertex.data(), {N}, "1", z);
  });
  snaps_.push_back({p.time_s, p.step, static_cast<std::int64_t>(n)});
  index_stale_ = true;
  write_xmf();
  update_index(false);
}

void RunOutput::close() {
  if (!open_) return;
  append_csv(pending_);
  pending_.clear();
  update_index(true);
  csv_.close();
  open_ = false;
}

void RunOutput::update_index(bool force) {
  if (!index_stale_) return;
  if (!force && (clock_s() - index_written_at_s_) * opt_.rewrite_share < index_cost_s_) return;
  write_index();
}

void RunOutput::write_index() {
  const double t0 = clock_s();
  write_whole(h5_path(dir_), [&](hid_t f) {
    put_string(f, "augur_version", AUGUR_VERSION);
    put_string(f, "format", "augur-run");
    put_attr(f, "format_version", kFormatVersion);
    put_string(f, "scenario", info_.scenario);
    put_attr(f, "seed", info_.seed);
    put_attr(f, "threads", static_cast<std::int32_t>(info_.threads));
    // snapshots: external links, so /particles/NNNNNN/position_m reads through run.h5
    Group parts(H5Gcreate2(f, "particles", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "create /particles");
    for (std::size_t k = 0; k < snaps_.size(); ++k)
      check(H5Lcreate_external(snap_rel(k).c_str(), "/", parts, snap_name(k).c_str(), H5P_DEFAULT, H5P_DEFAULT),
            "link snapshot " + snap_rel(k));
    Group series(H5Gcreate2(f, "series", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "create /series");
    std::vector<std::string> names;
    for (const auto& c : columns_) names.push_back(c.name);
    put_strings(series, "columns", names, false);
    const hsize_t rows = static_cast<hsize_t>(rows_), unlimited = H5S_UNLIMITED, chunk = kSeriesChunk;
    for (std::size_t c = 0; c < columns_.size(); ++c) {
      Space s(H5Screate_simple(1, &rows, &unlimited), "create series space");
      Plist dcpl(H5Pcreate(H5P_DATASET_CREATE), "create dcpl");
      check(H5Pset_chunk(dcpl, 1, &chunk), "set chunk");
      Dataset d(H5Dcreate2(series, columns_[c].name.c_str(), H5T_NATIVE_DOUBLE, s, H5P_DEFAULT, dcpl, H5P_DEFAULT),
                "create /series/" + columns_[c].name);
      if (rows)
        check(H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, series_[c].data()),
              "write /series/" + columns_[c].name);
      put_string(d, "unit", columns_[c].unit);
    }
  });
  index_stale_ = false;
  index_written_at_s_ = clock_s();
  index_cost_s_ = index_written_at_s_ - t0;
}

void RunOutput::write_xmf() const {
  std::ostringstream x;
  x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n  <Domain>\n"
       "    <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::size_t k = 0; k < snaps_.size(); ++k) {
    const auto& s = snaps_[k];
    if (s.n == 0) continue;  // an empty grid upsets readers; the snapshot stays in run.h5
    const std::string base = snap_rel(k) + ":/";
    auto item = [&](const char* ds, const char* type, int prec, int comps) {
      x << "          <DataItem Dimensions=\"" << s.n << (comps > 1 ? " 3" : "") << "\" NumberType=\"" << type
        << "\" Precision=\"" << prec << "\" Format=\"HDF\">" << base << ds << "</DataItem>\n";
    };
    auto attr = [&](const char* ds, const char* type, int prec, int comps) {
      x << "        <Attribute Name=\"" << ds << "\" AttributeType=\"" << (comps > 1 ? "Vector" : "Scalar")
        << "\" Center=\"Node\">\n";
      item(ds, type, prec, comps);
      x << "        </Attribute>\n";
    };
    x << "      <Grid Name=\"" << snap_name(k) << "\" GridType=\"Uniform\">\n"
      << "        <Time Value=\"" << num(s.time_s) << "\"/>\n"
      << "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << s.n << "\" NodesPerElement=\"1\">\n";
    item("vertex_index", "Int", 4, 1);
    x << "        </Topology>\n        <Geometry GeometryType=\"XYZ\">\n";
    item("position_m", "Float", 8, 3);
    x << "        </Geometry>\n";
    attr("radius_m", "Float", 8, 1);
    attr("velocity_m_s", "Float", 8, 3);
    attr("angular_velocity_rad_s", "Float", 8, 3);
    attr("id", "Int", 8, 1);
    attr("material", "Int", 4, 1);
    x << "      </Grid>\n";
  }
  x << "    </Grid>\n  </Domain>\n</Xdmf>\n";
  write_file_atomic(dir_ / "run.xmf", x.str());
}

// --- files and JSON -----------------------------------------------------------------

std::size_t SeriesTable::column(std::string_view name) const {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return i;
  return names.size();
}

SeriesTable read_series_csv(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read '" + path.string() + "'");
  std::stringstream all;
  all << in.rdbuf();
  const std::string text = all.str();
  SeriesTable t;
  // complete lines only: a killed writer may leave a part of its last line
  for (std::size_t p = 0, e; (e = text.find('\n', p)) != std::string::npos; p = e + 1) {
    std::stringstream ls(text.substr(p, e - p));
    if (p == 0) {
      for (std::string c; std::getline(ls, c, ',');) t.names.push_back(c);
      continue;
    }
    std::vector<double>& v = t.rows.emplace_back();
    for (std::string c; std::getline(ls, c, ',');) v.push_back(std::strtod(c.c_str(), nullptr));
  }
  return t;
}

void write_file_atomic(const fs::path& path, std::string_view text) {
  fs::path tmp = path;
  tmp += ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    f.write(text.data(), static_cast<std::streamsize>(text.size()));
    f.flush();
    if (!f) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, path);
}

namespace {

// Length of the well-formed UTF-8 sequence at s[i] (RFC 3629: no overlongs, no surrogates, at most U+10FFFF), 0 if none.
std::size_t utf8_length(const std::string& s, std::size_t i) {
  const auto b = [&](std::size_t k) { return i + k < s.size() ? static_cast<unsigned char>(s[i + k]) : 0u; };
  const auto cont = [](unsigned c) { return (c & 0xC0u) == 0x80u; };
  const unsigned c = b(0);
  if (c < 0x80) return 1;
  if (c >= 0xC2 && c <= 0xDF) return cont(b(1)) ? 2 : 0;
  if (c >= 0xE0 && c <= 0xEF) {
    const unsigned lo = c == 0xE0 ? 0xA0 : 0x80, hi = c == 0xED ? 0x9F : 0xBF;
    return b(1) >= lo && b(1) <= hi && cont(b(2)) ? 3 : 0;
  }
  if (c >= 0xF0 && c <= 0xF4) {
    const unsigned lo = c == 0xF0 ? 0x90 : 0x80, hi = c == 0xF4 ? 0x8F : 0xBF;
    return b(1) >= lo && b(1) <= hi && cont(b(2)) && cont(b(3)) ? 4 : 0;
  }
  return 0;
}

// A JSON string of s; bytes that are not well-formed UTF-8 (a Latin-1 name, say) become U+FFFD, so the file stays valid.
void json_string(std::string& o, const std::string& s) {
  o += '"';
  for (std::size_t i = 0; i < s.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c >= 0x80) {
      const std::size_t n = utf8_length(s, i);
      if (n == 0) {
        o += "\\ufffd";
      } else {
        o.append(s, i, n);
        i += n - 1;
      }
      continue;
    }
    switch (c) {
      case '"': o += "\\\""; break;
      case '\\': o += "\\\\"; break;
      case '\n': o += "\\n"; break;
      case '\r': o += "\\r"; break;
      case '\t': o += "\\t"; break;
      default:
        if (c < 0x20) {
          char b[8];
          std::snprintf(b, sizeof b, "\\u%04x", c);
          o += b;
        } else {
          o += static_cast<char>(c);
        }
    }
  }
  o += '"';
}

void json(std::string& o, const JsonValue& j, int indent, int depth) {
  auto newline = [&](int d) {
    if (indent > 0) o += '\n' + std::string(static_cast<std::size_t>(indent * d), ' ');
  };
  auto seq = [&](char open, char close, std::size_t n, auto&& item) {
    o += open;
    for (std::size_t k = 0; k < n; ++k) {
      if (k) o += ',';
      newline(depth + 1);
      item(k);
    }
    if (n) newline(depth);
    o += close;
  };
  std::visit(
      [&](const auto& v) {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, std::nullptr_t>) o += "null";
        else if constexpr (std::is_same_v<T, bool>) o += v ? "true" : "false";
        else if constexpr (std::is_same_v<T, std::int64_t>) o += std::to_string(v);
        else if constexpr (std::is_same_v<T, double>) o += std::isfinite(v) ? num(v) : "null";
        else if constexpr (std::is_same_v<T, std::string>) json_string(o, v);
        else if constexpr (std::is_same_v<T, JsonValue::Array>)
          seq('[', ']', v.size(), [&](std::size_t k) { json(o, v[k], indent, depth + 1); });
        else
          seq('{', '}', v.size(), [&](std::size_t k) {
            json_string(o, v[k].first);
            o += indent > 0 ? ": " : ":";
            json(o, v[k].second, indent, depth + 1);
          });
      },
      j.v);
}

}  // namespace

std::string to_json(const JsonValue& value, int indent) {
  std::string o;
  json(o, value, indent, 0);
  return o + (indent > 0 ? "\n" : "");
}

void write_json(const fs::path& path, const JsonValue& value) { write_file_atomic(path, to_json(value)); }

}  // namespace augur::io
