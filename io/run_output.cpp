#include "io/run_output.hpp"

#include <fstream>

#include <hdf5.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <climits>
#include <cstdio>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "dem/model.hpp"

#ifndef AUGUR_VERSION
#define AUGUR_VERSION "unknown"
#endif

namespace augur::io {

namespace fs = std::filesystem;
static_assert(sizeof(Vec3) == 3 * sizeof(double) && std::is_standard_layout_v<Vec3>, "Vec3 is written as 3 doubles");

namespace {

constexpr hsize_t kSeriesChunk = 1024;
constexpr std::int32_t kFormatVersion = 1;

// --- HDF5 helpers (C API, RAII handles, errors as exceptions) -----------------

template <herr_t (*Close)(hid_t)>
class Handle {
 public:
  explicit Handle(hid_t id, const std::string& what) : id_(id) {
    if (id_ < 0) throw std::runtime_error("HDF5: cannot " + what);
  }
  Handle(Handle&& o) noexcept : id_(o.id_) { o.id_ = -1; }
  Handle& operator=(Handle&&) = delete;
  ~Handle() {
    if (id_ >= 0) Close(id_);
  }
  operator hid_t() const { return id_; }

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
  if (r < 0) throw std::runtime_error("HDF5: cannot " + what);
}

bool exists(hid_t loc, const std::string& name) { return H5Lexists(loc, name.c_str(), H5P_DEFAULT) > 0; }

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

// Opens run.h5 for writing without HDF5's file lock, so that a reader holding the
// file open (h5py, ParaView) during the run does not make the run fail.
Plist no_lock() {
  Plist fapl(H5Pcreate(H5P_FILE_ACCESS), "create fapl");
#if H5_VERSION_GE(1, 10, 7)
  check(H5Pset_file_locking(fapl, false, true), "disable file locking");
#endif
  return fapl;
}
File open_rw(const fs::path& dir) {
  return File(H5Fopen(h5_path(dir).c_str(), H5F_ACC_RDWR, no_lock()), "open " + h5_path(dir).string());
}
fs::path csv_path(const fs::path& dir) { return dir / "series.csv"; }

}  // namespace

ParticleView particle_view(const dem::State& s) {
  const auto& p = s.particles;
  return {s.time_s, s.step, p.id, p.material, p.radius, p.x, p.v, p.omega};
}

// --- RunOutput ------------------------------------------------------------------

RunOutput RunOutput::create(const fs::path& dir, const RunInfo& info, std::vector<Column> columns, OutputOptions opt) {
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

  fs::create_directories(dir);
  RunOutput out;
  out.dir_ = dir;
  out.columns_ = std::move(columns);
  out.opt_ = opt;
  {
    File f(H5Fcreate(h5_path(dir).c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, no_lock()), "create " + h5_path(dir).string());
    put_string(f, "augur_version", AUGUR_VERSION);
    put_string(f, "format", "augur-run");
    put_attr(f, "format_version", kFormatVersion);
    put_string(f, "scenario", info.scenario);
    put_attr(f, "seed", info.seed);
    put_attr(f, "threads", static_cast<std::int32_t>(info.threads));
    Group(H5Gcreate2(f, "particles", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "create /particles");
    Group series(H5Gcreate2(f, "series", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "create /series");
    std::vector<std::string> names;
    for (const auto& c : out.columns_) names.push_back(c.name);
    put_strings(series, "columns", names, false);
    const hsize_t zero = 0, unlimited = H5S_UNLIMITED, chunk = kSeriesChunk;
    for (const auto& c : out.columns_) {
      Space s(H5Screate_simple(1, &zero, &unlimited), "create series space");
      Plist dcpl(H5Pcreate(H5P_DATASET_CREATE), "create dcpl");
      check(H5Pset_chunk(dcpl, 1, &chunk), "set chunk");
      Dataset d(H5Dcreate2(series, c.name.c_str(), H5T_NATIVE_DOUBLE, s, H5P_DEFAULT, dcpl, H5P_DEFAULT),
                "create /series/" + c.name);
      put_string(d, "unit", c.unit);
    }
    check(H5Fflush(f, H5F_SCOPE_GLOBAL), "flush");
  }
  out.step_col_ = out.column("step");
  out.csv_.open(csv_path(dir), std::ios::binary | std::ios::trunc);
  if (!out.csv_) throw std::runtime_error("RunOutput: cannot write " + csv_path(dir).string());
  out.csv_ << csv_header(out.columns_) << std::flush;
  out.write_xmf();
  out.open_ = true;
  return out;
}

RunOutput RunOutput::reopen(const fs::path& dir, std::int64_t resume_step, OutputOptions opt) {
  RunOutput out;
  out.dir_ = dir;
  out.opt_ = opt;
  std::vector<std::vector<double>> data;  // kept rows, by column
  {
    File f = open_rw(dir);
    Group series(H5Gopen2(f, "series", H5P_DEFAULT), "open /series");
    for (const auto& n : get_strings(series, "columns")) {
      Dataset d(H5Dopen2(series, n.c_str(), H5P_DEFAULT), "open /series/" + n);
      out.columns_.push_back({n, get_strings(d, "unit").at(0)});
      data.push_back(read_doubles(d));
    }
    // rows: the leading ones with step <= resume_step (steps never decrease)
    out.step_col_ = out.column("step");
    const std::vector<double> step = data[out.step_col_];
    const auto keep = static_cast<std::size_t>(
        std::find_if(step.begin(), step.end(), [&](double s) { return s > static_cast<double>(resume_step); }) -
        step.begin());
    const hsize_t k = keep;
    for (std::size_t c = 0; c < data.size(); ++c) {
      if (data[c].size() != step.size()) throw std::runtime_error("RunOutput: series columns differ in length");
      data[c].resize(keep);
      Dataset d(H5Dopen2(series, out.columns_[c].name.c_str(), H5P_DEFAULT), "open series");
      check(H5Dset_extent(d, &k), "truncate /series/" + out.columns_[c].name);
    }
    out.rows_ = static_cast<std::int64_t>(keep);
    if (keep) out.last_step_ = step[keep - 1];
    // snapshots: drop from the first one past resume_step
    Group parts(H5Gopen2(f, "particles", H5P_DEFAULT), "open /particles");
    for (std::size_t k2 = 0; exists(parts, snap_name(k2)); ++k2) {
      const std::string name = snap_name(k2);
      Group g(H5Gopen2(parts, name.c_str(), H5P_DEFAULT), "open snapshot " + name);
      const auto s = get_attr<std::int64_t>(g, "step");
      if (s > resume_step) {
        for (std::size_t k3 = k2; exists(parts, snap_name(k3)); ++k3)
          check(H5Ldelete(parts, snap_name(k3).c_str(), H5P_DEFAULT), "delete snapshot " + snap_name(k3));
        break;
      }
      Dataset r(H5Dopen2(g, "radius_m", H5P_DEFAULT), "open radius_m");
      Space sp(H5Dget_space(r), "get dataspace");
      out.snaps_.push_back({get_attr<double>(g, "time_s"), s, H5Sget_simple_extent_npoints(sp)});
    }
    check(H5Fflush(f, H5F_SCOPE_GLOBAL), "flush");
  }
  // series.csv is rewritten from run.h5 (same text as when first written)
  std::string text = csv_header(out.columns_);
  std::vector<double> row(out.columns_.size());
  for (std::int64_t r = 0; r < out.rows_; ++r) {
    for (std::size_t c = 0; c < row.size(); ++c) row[c] = data[c][static_cast<std::size_t>(r)];
    text += csv_line(row);
  }
  write_file_atomic(csv_path(dir), text);
  out.csv_.open(csv_path(dir), std::ios::binary | std::ios::app);
  if (!out.csv_) throw std::runtime_error("RunOutput: cannot append to " + csv_path(dir).string());
  out.write_xmf();
  out.open_ = true;
  return out;
}

RunOutput::RunOutput(RunOutput&& o) noexcept
    : dir_(std::move(o.dir_)),
      columns_(std::move(o.columns_)),
      opt_(o.opt_),
      snaps_(std::move(o.snaps_)),
      pending_(std::move(o.pending_)),
      rows_(o.rows_),
      step_col_(o.step_col_),
      last_step_(o.last_step_),
      csv_(std::move(o.csv_)),
      open_(o.open_) {
  o.open_ = false;
}

RunOutput& RunOutput::operator=(RunOutput&& o) noexcept {
  if (this != &o) {
    try {
      close();
    } catch (...) {
    }
    dir_ = std::move(o.dir_);
    columns_ = std::move(o.columns_);
    opt_ = o.opt_;
    snaps_ = std::move(o.snaps_);
    pending_ = std::move(o.pending_);
    rows_ = o.rows_;
    step_col_ = o.step_col_;
    last_step_ = o.last_step_;
    csv_ = std::move(o.csv_);
    open_ = o.open_;
    o.open_ = false;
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

void RunOutput::flush() {
  if (!open_ || pending_.empty()) return;
  {
    File f = open_rw(dir_);
    const hsize_t start = static_cast<hsize_t>(rows_), count = pending_.size(), total = start + count;
    std::vector<double> col(pending_.size());
    for (std::size_t c = 0; c < columns_.size(); ++c) {
      const std::string path = "series/" + columns_[c].name;
      Dataset d(H5Dopen2(f, path.c_str(), H5P_DEFAULT), "open " + path);
      check(H5Dset_extent(d, &total), "extend " + path);
      Space fs_(H5Dget_space(d), "get dataspace");
      check(H5Sselect_hyperslab(fs_, H5S_SELECT_SET, &start, nullptr, &count, nullptr), "select rows");
      Space ms(H5Screate_simple(1, &count, nullptr), "create memory space");
      for (std::size_t r = 0; r < pending_.size(); ++r) col[r] = pending_[r][c];
      check(H5Dwrite(d, H5T_NATIVE_DOUBLE, ms, fs_, H5P_DEFAULT, col.data()), "write " + path);
    }
    check(H5Fflush(f, H5F_SCOPE_GLOBAL), "flush");
  }
  for (const auto& r : pending_) csv_ << csv_line(r);
  csv_.flush();
  if (!csv_) throw std::runtime_error("RunOutput: cannot write " + csv_path(dir_).string());
  rows_ += static_cast<std::int64_t>(pending_.size());
  pending_.clear();
}

void RunOutput::write_snapshot(const ParticleView& p) {
  if (!open_) throw std::logic_error("RunOutput: write_snapshot after close");
  const std::size_t n = p.radius_m.size();
  if (p.id.size() != n || p.material.size() != n || p.position_m.size() != n || p.velocity_m_s.size() != n ||
      p.angular_velocity_rad_s.size() != n)
    throw std::invalid_argument("RunOutput: snapshot arrays differ in length");
  if (!snaps_.empty() && p.step < snaps_.back().step)
    throw std::invalid_argument("RunOutput: snapshot steps must not decrease");
  flush();  // rows first, so the file never holds a snapshot newer than its series
  const std::string name = "particles/" + snap_name(snaps_.size());
  {
    File f = open_rw(dir_);
    Group g(H5Gcreate2(f, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "create " + name);
    put_attr(g, "time_s", p.time_s);
    put_attr(g, "step", p.step);
    const hsize_t N = n;
    const int z = opt_.deflate;
    put_dataset(g, "position_m", reinterpret_cast<const double*>(p.position_m.data()), {N, 3}, "m", z);
    put_dataset(g, "velocity_m_s", reinterpret_cast<const double*>(p.velocity_m_s.data()), {N, 3}, "m/s", z);
    put_dataset(g, "angular_velocity_rad_s", reinterpret_cast<const double*>(p.angular_velocity_rad_s.data()), {N, 3}, "rad/s", z);
    put_dataset(g, "radius_m", p.radius_m.data(), {N}, "m", z);
    put_dataset(g, "id", p.id.data(), {N}, "1", z);
    put_dataset(g, "material", p.material.data(), {N}, "1", z);
    // 0..n-1: Polyvertex connectivity for XDMF readers (they make no cells without it)
    if (n > static_cast<std::size_t>(INT32_MAX)) throw std::length_error("RunOutput: too many particles");
    std::vector<std::int32_t> vertex(n);
    std::iota(vertex.begin(), vertex.end(), 0);
    put_dataset(g, "vertex_index", vertex.data(), {N}, "1", z);
    check(H5Fflush(f, H5F_SCOPE_GLOBAL), "flush");
  }
  snaps_.push_back({p.time_s, p.step, static_cast<std::int64_t>(n)});
  write_xmf();
}

void RunOutput::close() {
  if (!open_) return;
  flush();
  csv_.close();
  open_ = false;
}

void RunOutput::write_xmf() const {
  std::ostringstream x;
  x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n  <Domain>\n"
       "    <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::size_t k = 0; k < snaps_.size(); ++k) {
    const auto& s = snaps_[k];
    if (s.n == 0) continue;  // an empty grid upsets readers; the snapshot stays in run.h5
    const std::string base = "run.h5:/particles/" + snap_name(k) + "/";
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
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read '" + path.string() + "'");
  SeriesTable t;
  std::string line;
  std::getline(in, line);
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) t.names.push_back(c);
  while (std::getline(in, line)) {
    std::vector<double>& v = t.rows.emplace_back();
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) v.push_back(std::strtod(c.c_str(), nullptr));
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

void json_string(std::string& o, const std::string& s) {
  o += '"';
  for (unsigned char c : s) {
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
