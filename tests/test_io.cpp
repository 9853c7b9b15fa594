// Run output: HDF5 layout and values, XDMF sidecar, CSV, resume truncation,
// kill points (SIGKILL at any write), HDF5 failures as one message, JSON.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <thread>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "dem/model.hpp"
#include "io/run_output.hpp"

using namespace augur;
using namespace augur::io;
namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(AUGUR_BINARY_DIR) / "test_io" / name;
  fs::remove_all(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::vector<Column> columns() {
  return {{"time_s", "s"}, {"step", "1"}, {"kinetic_energy_J", "J"}, {"pair_contacts", "1"},
          {"wall0.force_x_N", "N"}};
}

// row k of the test series (values chosen to need all 17 digits)
std::vector<double> row(int k) { return {1e-4 * k, 10.0 * k, 0.1 / (k + 3), double(k * k), -1.0 / 3 * k}; }

// particles of snapshot j: n = 3 + 2 j
struct Snap {
  std::vector<std::int64_t> id;
  std::vector<std::int32_t> mat;
  std::vector<double> r;
  std::vector<Vec3> x, v, w;
  ParticleView view(double t, std::int64_t step) const { return {t, step, id, mat, r, x, v, w}; }
};
Snap snap(int j) {
  Snap s;
  for (int i = 0; i < 3 + 2 * j; ++i) {
    s.id.push_back(100 * j + i);
    s.mat.push_back(i % 2);
    s.r.push_back(0.001 * (1 + i));
    s.x.push_back({0.1 * i, 0.2 * j, 1.0 / 7 * i});
    s.v.push_back({-1.0 * i, 0, 0.5});
    s.w.push_back({0, 3.0 * j, -2.0 * i});
  }
  return s;
}

// --- HDF5 reading helpers ---

std::vector<hsize_t> dims(hid_t d) {
  hid_t s = H5Dget_space(d);
  std::vector<hsize_t> out(static_cast<std::size_t>(H5Sget_simple_extent_ndims(s)));
  H5Sget_simple_extent_dims(s, out.data(), nullptr);
  H5Sclose(s);
  return out;
}
template <class T>
std::vector<T> read(hid_t f, const std::string& path, hid_t type) {
  hid_t d = H5Dopen2(f, path.c_str(), H5P_DEFAULT);
  EXPECT_GE(d, 0) << path;
  std::size_t n = 1;
  for (auto k : dims(d)) n *= k;
  std::vector<T> v(n);
  if (n) H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Dclose(d);
  return v;
}
// (the object is opened first: HDF5 1.10's H5Aopen_by_name misreads a string
// attribute behind an external link, as readers that open the object, h5py, do not)
std::string str_attr(hid_t loc, const char* obj, const char* name) {
  hid_t o = H5Oopen(loc, obj, H5P_DEFAULT);
  hid_t a = H5Aopen(o, name, H5P_DEFAULT);
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  char* c = nullptr;
  H5Aread(a, t, &c);
  std::string s = c ? c : "";
  H5free_memory(c);
  H5Tclose(t);
  H5Aclose(a);
  H5Oclose(o);
  return s;
}
template <class T>
T num_attr(hid_t loc, const char* obj, const char* name, hid_t type) {
  hid_t a = H5Aopen_by_name(loc, obj, name, H5P_DEFAULT, H5P_DEFAULT);
  T v{};
  H5Aread(a, type, &v);
  H5Aclose(a);
  return v;
}

// Text dump of every object, attribute and value in a file (content comparison).
std::string dump_value(hid_t obj, hid_t type, hid_t space, bool attr) {
  std::ostringstream o;
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  const int nd = H5Sget_simple_extent_ndims(space);
  std::vector<hsize_t> dm(static_cast<std::size_t>(nd));
  H5Sget_simple_extent_dims(space, dm.data(), nullptr);
  o << "shape(";
  for (auto d : dm) o << d << ' ';
  o << ") class " << H5Tget_class(type) << " size " << H5Tget_size(type) << ": ";
  if (H5Tget_class(type) == H5T_STRING) {
    std::vector<char*> c(static_cast<std::size_t>(n));
    attr ? H5Aread(obj, type, c.data()) : H5Dread(obj, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, c.data());
    for (char* s : c) o << '"' << s << "\" ", H5free_memory(s);
  } else {
    std::vector<unsigned char> b(static_cast<std::size_t>(n) * H5Tget_size(type));
    if (n) attr ? H5Aread(obj, type, b.data()) : H5Dread(obj, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, b.data());
    for (auto c : b) o << int(c) << ',';
  }
  return o.str();
}
herr_t dump_attr(hid_t loc, const char* name, const H5A_info_t*, void* out) {
  hid_t a = H5Aopen(loc, name, H5P_DEFAULT), t = H5Aget_type(a), s = H5Aget_space(a);
  *static_cast<std::string*>(out) += std::string("  @") + name + " " + dump_value(a, t, s, true) + "\n";
  H5Sclose(s), H5Tclose(t), H5Aclose(a);
  return 0;
}
void dump_object(hid_t o, const std::string& name, std::string& out) {
  out += name + (H5Iget_type(o) == H5I_DATASET ? " dataset\n" : " group\n");
  hsize_t idx = 0;
  H5Aiterate2(o, H5_INDEX_NAME, H5_ITER_INC, &idx, dump_attr, &out);
  if (H5Iget_type(o) == H5I_DATASET) {
    hid_t t = H5Dget_type(o), s = H5Dget_space(o);
    out += "  = " + dump_value(o, t, s, false) + "\n";
    H5Sclose(s), H5Tclose(t);
  }
}
herr_t dump_link(hid_t g, const char* name, const H5L_info_t* info, void* out) {
  if (info->type == H5L_TYPE_EXTERNAL) {  // a snapshot file: its name here, its content from dump_run
    std::vector<char> buf(info->u.val_size);
    const char *file = nullptr, *obj = nullptr;
    unsigned flags = 0;
    H5Lget_val(g, name, buf.data(), buf.size(), H5P_DEFAULT);
    H5Lunpack_elink_val(buf.data(), buf.size(), &flags, &file, &obj);
    *static_cast<std::string*>(out) += std::string(name) + " -> " + file + ":" + obj + "\n";
    return 0;
  }
  hid_t o = H5Oopen(g, name, H5P_DEFAULT);
  dump_object(o, name, *static_cast<std::string*>(out));
  H5Oclose(o);
  return 0;
}
std::string dump(const fs::path& file) {
  hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GE(f, 0) << file;
  std::string out;
  hid_t root = H5Gopen2(f, "/", H5P_DEFAULT);
  dump_object(root, "/", out);
  H5Lvisit(f, H5_INDEX_NAME, H5_ITER_INC, dump_link, &out);
  H5Gclose(root);
  H5Fclose(f);
  return out;
}
// run.h5 and every snapshot file, in name order
std::string dump_run(const fs::path& dir) {
  std::string out = dump(dir / "run.h5");
  std::vector<fs::path> snaps;
  for (const auto& e : fs::directory_iterator(dir / "particles")) snaps.push_back(e.path());
  std::sort(snaps.begin(), snaps.end());
  for (const auto& p : snaps) out += "== " + p.filename().string() + "\n" + dump(p);
  return out;
}

// --- a minimal XML scanner: checks nesting, collects elements ---
struct XmlElement {
  std::string name;
  std::map<std::string, std::string> attrs;
  std::string text;  // text up to the first child or the end tag
};
bool parse_xml(const std::string& s, std::vector<XmlElement>& out) {
  std::vector<std::string> stack;
  std::size_t p = 0;
  while ((p = s.find('<', p)) != std::string::npos) {
    const std::size_t e = s.find('>', p);
    if (e == std::string::npos) return false;
    std::string tag = s.substr(p + 1, e - p - 1);
    p = e + 1;
    if (tag.starts_with('?') || tag.starts_with('!')) continue;
    if (tag.starts_with('/')) {
      if (stack.empty() || stack.back() != tag.substr(1)) return false;
      stack.pop_back();
      continue;
    }
    const bool empty = tag.ends_with('/');
    if (empty) tag.pop_back();
    XmlElement el;
    std::istringstream is(tag);
    is >> el.name;
    std::string rest((std::istreambuf_iterator<char>(is)), {});
    for (std::size_t q = 0; (q = rest.find('=', q)) != std::string::npos;) {
      std::size_t k0 = rest.find_last_of(" \n", q) + 1;
      const std::size_t v0 = rest.find('"', q), v1 = rest.find('"', v0 + 1);
      if (v0 != q + 1 || v1 == std::string::npos) return false;
      el.attrs[rest.substr(k0, q - k0)] = rest.substr(v0 + 1, v1 - v0 - 1);
      q = v1;
    }
    el.text = s.substr(p, s.find('<', p) - p);
    out.push_back(el);
    if (!empty) stack.push_back(el.name);
  }
  return stack.empty();
}

}  // namespace

TEST(RunOutput, WritesSnapshotsAndSeries) {
  const fs::path dir = fresh_dir("basic");
  {
    auto out = RunOutput::create(dir, {"scenario: test\n", 42, 3}, columns(), {.rewrite_share = INFINITY});
    for (int k = 0; k < 10; ++k) {
      out.append_row(row(k));
      if (k == 2) out.write_snapshot(snap(0).view(2e-4, 20));
      if (k == 7) out.write_snapshot(snap(1).view(7e-4, 70));
    }
    EXPECT_EQ(out.rows(), 10);
    EXPECT_EQ(out.snapshots(), 2);
    // the file is valid and complete while the run is still open
    hid_t f = H5Fopen((dir / "run.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    EXPECT_EQ(read<double>(f, "/series/step", H5T_NATIVE_DOUBLE).size(), 10u);
    H5Fclose(f);
    out.close();
    out.close();  // idempotent
  }
  hid_t f = H5Fopen((dir / "run.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  EXPECT_FALSE(str_attr(f, ".", "augur_version").empty());
  EXPECT_EQ(str_attr(f, ".", "scenario"), "scenario: test\n");
  EXPECT_EQ(num_attr<std::uint64_t>(f, ".", "seed", H5T_NATIVE_UINT64), 42u);
  EXPECT_EQ(num_attr<std::int32_t>(f, ".", "threads", H5T_NATIVE_INT32), 3);
  // series
  const auto cols = columns();
  for (std::size_t c = 0; c < cols.size(); ++c) {
    const auto& col = cols[c];
    const auto v = read<double>(f, "/series/" + col.name, H5T_NATIVE_DOUBLE);
    ASSERT_EQ(v.size(), 10u);
    for (int k = 0; k < 10; ++k) EXPECT_EQ(v[k], row(k)[c]) << col.name;
    EXPECT_EQ(str_attr(f, ("/series/" + col.name).c_str(), "unit"), col.unit);
  }
  // snapshots
  for (int j = 0; j < 2; ++j) {
    const std::string g = "/particles/00000" + std::to_string(j);
    const Snap s = snap(j);
    const std::size_t n = s.id.size();
    EXPECT_EQ(num_attr<std::int64_t>(f, g.c_str(), "step", H5T_NATIVE_INT64), j ? 70 : 20);
    EXPECT_EQ(num_attr<double>(f, g.c_str(), "time_s", H5T_NATIVE_DOUBLE), j ? 7e-4 : 2e-4);
    hid_t d = H5Dopen2(f, (g + "/position_m").c_str(), H5P_DEFAULT);
    EXPECT_EQ(dims(d), (std::vector<hsize_t>{n, 3}));
    H5Dclose(d);
    const auto x = read<double>(f, g + "/position_m", H5T_NATIVE_DOUBLE);
    const auto v = read<double>(f, g + "/velocity_m_s", H5T_NATIVE_DOUBLE);
    const auto w = read<double>(f, g + "/angular_velocity_rad_s", H5T_NATIVE_DOUBLE);
    EXPECT_EQ(read<double>(f, g + "/radius_m", H5T_NATIVE_DOUBLE), s.r);
    EXPECT_EQ(read<std::int64_t>(f, g + "/id", H5T_NATIVE_INT64), s.id);
    EXPECT_EQ(read<std::int32_t>(f, g + "/material", H5T_NATIVE_INT32), s.mat);
    std::vector<std::int32_t> vertex(n);
    for (std::size_t i = 0; i < n; ++i) vertex[i] = static_cast<std::int32_t>(i);
    EXPECT_EQ(read<std::int32_t>(f, g + "/vertex_index", H5T_NATIVE_INT32), vertex);
    for (std::size_t i = 0; i < n; ++i)
      for (int a = 0; a < 3; ++a) {
        EXPECT_EQ(x[3 * i + a], s.x[i][a]);
        EXPECT_EQ(v[3 * i + a], s.v[i][a]);
        EXPECT_EQ(w[3 * i + a], s.w[i][a]);
      }
    hid_t id = H5Dopen2(f, (g + "/id").c_str(), H5P_DEFAULT), t = H5Dget_type(id);
    EXPECT_TRUE(H5Tequal(t, H5T_STD_I64LE) > 0);
    H5Tclose(t), H5Dclose(id);
    EXPECT_EQ(str_attr(f, (g + "/velocity_m_s").c_str(), "unit"), "m/s");
  }
  H5Fclose(f);

  // CSV: header of column names, then the rows, exactly
  std::ifstream csv(dir / "series.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "time_s,step,kinetic_energy_J,pair_contacts,wall0.force_x_N");
  for (int k = 0; k < 10; ++k) {
    ASSERT_TRUE(std::getline(csv, line));
    std::istringstream ls(line);
    std::string cell;
    for (std::size_t c = 0; std::getline(ls, cell, ','); ++c) EXPECT_EQ(std::stod(cell), row(k)[c]) << line;
  }
  EXPECT_FALSE(std::getline(csv, line));
}

// With the default rewrite share run.h5 may lag series.csv during the run (it is
// rewritten whole, at most ~2 % of the wall time), but it is always valid and a
// prefix of the series; close() brings it up to date.
TEST(RunOutput, Hdf5LagsTheCsvOnlyWhileOpen) {
  const fs::path dir = fresh_dir("lag");
  auto out = RunOutput::create(dir, {}, columns());
  for (int k = 0; k < 2000; ++k) out.append_row(row(k));
  hid_t f = H5Fopen((dir / "run.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const auto mid = read<double>(f, "/series/step", H5T_NATIVE_DOUBLE);
  H5Fclose(f);
  EXPECT_LE(mid.size(), 2000u);
  for (std::size_t k = 0; k < mid.size(); ++k) ASSERT_EQ(mid[k], row(static_cast<int>(k))[1]);
  EXPECT_EQ(read_series_csv(dir / "series.csv").rows.size(), 2000u);  // every row, at once
  out.close();
  f = H5Fopen((dir / "run.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_EQ(read<double>(f, "/series/step", H5T_NATIVE_DOUBLE).size(), 2000u);
  H5Fclose(f);
}

TEST(RunOutput, XdmfIsWellFormedAndReferencesDatasets) {
  const fs::path dir = fresh_dir("xdmf");
  {
    auto out = RunOutput::create(dir, {}, columns());
    out.write_snapshot(snap(0).view(0.5, 5));
    out.write_snapshot(snap(2).view(1.5, 15));
  }
  std::vector<XmlElement> el;
  ASSERT_TRUE(parse_xml(slurp(dir / "run.xmf"), el));
  int grids = 0, items = 0;
  std::vector<std::string> times;
  for (const auto& e : el) {
    if (e.name == "Xdmf") {
      EXPECT_EQ(e.attrs.at("Version"), "3.0");
    }
    if (e.name == "Grid" && e.attrs.at("GridType") == "Collection") {
      EXPECT_EQ(e.attrs.at("CollectionType"), "Temporal");
    }
    if (e.name == "Grid" && e.attrs.at("GridType") == "Uniform") ++grids;
    if (e.name == "Time") times.push_back(e.attrs.at("Value"));
    if (e.name == "Topology") {
      EXPECT_EQ(e.attrs.at("TopologyType"), "Polyvertex");
    }
    if (e.name != "DataItem") continue;
    ++items;
    ASSERT_EQ(e.attrs.at("Format"), "HDF");
    // FILE:/DATASET, FILE relative to the folder of run.xmf: one file per snapshot
    const std::size_t colon = e.text.find(':');
    ASSERT_NE(colon, std::string::npos) << e.text;
    ASSERT_TRUE(e.text.starts_with("particles/")) << e.text;
    const std::string path = e.text.substr(colon + 1);
    hid_t f = H5Fopen((dir / e.text.substr(0, colon)).c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    ASSERT_GE(f, 0) << e.text;
    ASSERT_GT(H5Lexists(f, path.c_str(), H5P_DEFAULT), 0) << path;
    hid_t d = H5Dopen2(f, path.c_str(), H5P_DEFAULT);
    std::string shape;
    for (auto k : dims(d)) shape.append(shape.empty() ? "" : " ").append(std::to_string(k));
    EXPECT_EQ(e.attrs.at("Dimensions"), shape) << path;
    hid_t t = H5Dget_type(d);
    EXPECT_EQ(e.attrs.at("Precision"), std::to_string(H5Tget_size(t))) << path;
    EXPECT_EQ(e.attrs.at("NumberType"), H5Tget_class(t) == H5T_FLOAT ? "Float" : "Int") << path;
    H5Tclose(t), H5Dclose(d), H5Fclose(f);
  }
  EXPECT_EQ(grids, 2);
  EXPECT_EQ(items, 2 * 7);
  EXPECT_EQ(times, (std::vector<std::string>{"0.5", "1.5"}));
}

// An interrupted run resumed from the checkpoint at step 40 equals the uninterrupted run.
TEST(RunOutput, ResumeTruncatesToCheckpoint) {
  const RunInfo info{"resume", 7, 2};
  const fs::path a = fresh_dir("whole"), b = fresh_dir("resumed");
  auto emit = [](RunOutput& out, int k) {
    out.append_row(row(k));
    if (k == 2) out.write_snapshot(snap(0).view(2e-4, 20));
    if (k == 7) out.write_snapshot(snap(1).view(7e-4, 70));
  };
  {
    auto out = RunOutput::create(a, info, columns());
    for (int k = 0; k < 10; ++k) emit(out, k);
  }
  // runs on past the checkpoint, then dies without closing (rows 8, 9 still buffered)
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    auto out = RunOutput::create(b, info, columns(), {.flush_rows = 3, .rewrite_share = INFINITY});
    for (int k = 0; k < 10; ++k) emit(out, k);
    _exit(out.rows() == 10 ? 0 : 1);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  {  // what the crash left: rows 0-7 (flushed with the snapshot at row 7), both snapshots
    hid_t f = H5Fopen((b / "run.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    EXPECT_EQ(read<double>(f, "/series/step", H5T_NATIVE_DOUBLE).size(), 8u);
    EXPECT_GT(H5Lexists(f, "/particles/000001", H5P_DEFAULT), 0);
    H5Fclose(f);
  }
  {
    auto out = RunOutput::reopen(b, 40);
    EXPECT_EQ(out.rows(), 5);
    EXPECT_EQ(out.snapshots(), 1);
    EXPECT_EQ(out.columns().size(), columns().size());
    for (int k = 5; k < 10; ++k) emit(out, k);
  }
  EXPECT_EQ(slurp(a / "series.csv"), slurp(b / "series.csv"));
  EXPECT_EQ(slurp(a / "run.xmf"), slurp(b / "run.xmf"));
  const std::string da = dump_run(a), db = dump_run(b);
  EXPECT_NE(da.find("particles/000001 -> particles/000001.h5:/"), std::string::npos) << da;
  EXPECT_NE(da.find("== 000001.h5\n/ group\n  @step"), std::string::npos) << da;
  EXPECT_NE(da.find("radius_m dataset"), std::string::npos);
  EXPECT_EQ(da, db);

  // the same from series.csv and particles/ alone, with run.h5 destroyed
  std::ofstream(b / "run.h5", std::ios::trunc) << "not HDF5";
  {
    auto out = RunOutput::reopen(b, 40, info, columns());
    for (int k = 5; k < 10; ++k) emit(out, k);
  }
  EXPECT_EQ(slurp(a / "series.csv"), slurp(b / "series.csv"));
  EXPECT_EQ(dump_run(a), dump_run(b));
}

// HDF5 failures are one message naming the file, never HDF5's printed error stack.
TEST(RunOutput, Hdf5FailureIsOneMessage) {
  const fs::path dir = fresh_dir("garbage");
  fs::create_directories(dir);
  std::ofstream(dir / "run.h5") << "this is not an HDF5 file\n";
  testing::internal::CaptureStderr();
  std::string what;
  try {
    RunOutput::reopen(dir, 10);
  } catch (const std::runtime_error& e) {
    what = e.what();
  }
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(err, "") << "HDF5 printed its error stack";
  EXPECT_NE(what.find((dir / "run.h5").string()), std::string::npos) << what;
  EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  EXPECT_NE(what.find("signature"), std::string::npos) << what;  // HDF5's own reason, in one line
}

// --- kill points ---

// particles of snapshot j of the kill test: 100 + 7 j of them
Snap kill_snap(int j) {
  Snap s;
  for (int i = 0; i < 100 + 7 * j; ++i) {
    s.id.push_back(1000 * j + i);
    s.mat.push_back(i % 3);
    s.r.push_back(1e-3 * (1 + i % 5));
    s.x.push_back({0.01 * i, 1.0 / (j + 1), -1.0 / 3 * i});
    s.v.push_back({1.0 * j, -0.5 * i, 0});
    s.w.push_back({0, 0, 2.0 * i + j});
  }
  return s;
}
constexpr int kRowsPerSnap = 2;
constexpr int kSnapsBeforeKills = 24;  // a steady run: the file already holds many snapshots

// what the writer had finished, in memory shared with the parent
struct KillProgress {
  std::atomic<int> started{0}, rows{0}, snaps{0}, busy{0};
};

// writes rows (each one flushed) and a snapshot every kRowsPerSnap rows until killed
[[noreturn]] void kill_writer(const fs::path& dir, KillProgress* pr) {
  auto out = RunOutput::create(dir, {"kill points", 5, 1}, columns(), {.flush_rows = 1, .rewrite_share = INFINITY});
  for (int k = 0;; ++k) {
    if (k == kRowsPerSnap * kSnapsBeforeKills) pr->started = 1;
    pr->busy = 1;
    out.append_row(row(k));
    pr->busy = 0;
    pr->rows = k + 1;
    if (k % kRowsPerSnap == 0) {
      const int j = k / kRowsPerSnap;
      pr->busy = 1;
      out.write_snapshot(kill_snap(j).view(1e-4 * k, 10 * k));
      pr->busy = 0;
      pr->snaps = j + 1;
    }
  }
}

// "" if every row and snapshot the writer finished reads back exactly, else the first problem
std::string check_killed(const fs::path& dir, int rows_done, int snaps_done) {
  std::ostringstream why;
  const hid_t f = H5Fopen((dir / "run.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return "run.h5 does not open";
  H5G_info_t gi{};
  if (H5Gget_info_by_name(f, "/particles", &gi, H5P_DEFAULT) < 0) {
    H5Fclose(f);
    return "/particles cannot be listed";
  }
  if (static_cast<int>(gi.nlinks) < snaps_done) why << "run.h5 lists " << gi.nlinks << " of " << snaps_done << " snapshots; ";
  for (int j = 0; j < static_cast<int>(gi.nlinks) && why.str().empty(); ++j) {
    char g[64];
    std::snprintf(g, sizeof g, "/particles/%06d/", j);
    const Snap s = kill_snap(j);
    std::vector<double> x;
    for (const Vec3& p : s.x) x.insert(x.end(), {p.x, p.y, p.z});
    if (read<double>(f, g + std::string("position_m"), H5T_NATIVE_DOUBLE) != x ||
        read<std::int64_t>(f, g + std::string("id"), H5T_NATIVE_INT64) != s.id ||
        num_attr<std::int64_t>(f, g, "step", H5T_NATIVE_INT64) != 10 * kRowsPerSnap * j)
      why << "snapshot " << j << " differs; ";
  }
  const auto cols = columns();
  std::size_t h5_rows = 0;
  for (std::size_t c = 0; c < cols.size(); ++c) {
    const auto v = read<double>(f, "/series/" + cols[c].name, H5T_NATIVE_DOUBLE);
    h5_rows = v.size();
    for (std::size_t k = 0; k < v.size(); ++k)
      if (v[k] != row(static_cast<int>(k))[c]) why << "run.h5 row " << k << " differs; ";
  }
  H5Fclose(f);
  if (static_cast<int>(h5_rows) < rows_done) why << "run.h5 holds " << h5_rows << " of " << rows_done << " rows; ";
  const SeriesTable t = read_series_csv(dir / "series.csv");
  if (static_cast<int>(t.rows.size()) < rows_done) why << "series.csv holds " << t.rows.size() << " of " << rows_done << " rows; ";
  for (std::size_t k = 0; k < t.rows.size(); ++k)
    if (t.rows[k] != row(static_cast<int>(k))) why << "series.csv row " << k << " differs; ";
  // the sidecar: well formed, every data item in a snapshot file that exists
  std::vector<XmlElement> el;
  if (!parse_xml(slurp(dir / "run.xmf"), el)) why << "run.xmf is not well formed; ";
  int grids = 0;
  for (const auto& e : el) {
    grids += e.name == "Grid" && e.attrs.count("GridType") && e.attrs.at("GridType") == "Uniform";
    if (e.name == "DataItem" && !fs::exists(dir / e.text.substr(0, e.text.find(':')))) why << e.text << " is missing; ";
  }
  if (grids < snaps_done) why << "run.xmf lists " << grids << " of " << snaps_done << " snapshots; ";
  return why.str();
}

// SIGKILL at 201 points of a writer that does nothing but write: every row and
// snapshot it finished survives in run.h5, series.csv and run.xmf, and reopen()
// continues from them (the single-file run.h5 lost its /particles group at 77 of
// 201 kill points of a steady run, and then could not be resumed at all).
TEST(RunOutput, SigkillAtAnyWritePointKeepsEverythingWrittenBefore) {
  constexpr int kPoints = 201;
  auto* pr = static_cast<KillProgress*>(
      mmap(nullptr, sizeof(KillProgress), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0));
  ASSERT_NE(pr, MAP_FAILED);
  int survived = 0, inside_a_write = 0, max_rows = 0, min_rows = 1 << 30;
  for (int i = 0; i < kPoints; ++i) {
    const fs::path dir = fresh_dir("kill");
    new (pr) KillProgress();
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) kill_writer(dir, pr);
    while (!pr->started.load()) std::this_thread::sleep_for(std::chrono::microseconds(50));
    // kill times spread over the next ~40 ms of writing (golden-ratio sequence)
    std::this_thread::sleep_for(std::chrono::microseconds(static_cast<int>(40000 * std::fmod(0.618034 * i, 1.0))));
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "the writer stopped by itself";
    const int rows = pr->rows.load(), snaps = pr->snaps.load();
    inside_a_write += pr->busy.load();
    max_rows = std::max(max_rows, rows);
    min_rows = std::min(min_rows, rows);
    std::string why;
    try {
      why = check_killed(dir, rows, snaps);
      if (why.empty()) {  // and the run continues from what the kill left
        auto out = RunOutput::reopen(dir, std::numeric_limits<std::int64_t>::max());
        if (out.rows() < rows || out.snapshots() < snaps) why = "reopen lost rows or snapshots";
        const int k = static_cast<int>(out.rows());
        out.append_row(row(k));
        if (k % kRowsPerSnap == 0) out.write_snapshot(kill_snap(k / kRowsPerSnap).view(1e-4 * k, 10 * k));
        out.close();
        if (why.empty()) why = check_killed(dir, k + 1, static_cast<int>(out.snapshots()));
      }
    } catch (const std::exception& e) {
      why = std::string("exception: ") + e.what();
    }
    EXPECT_EQ(why, "") << "kill point " << i << " (" << rows << " rows, " << snaps << " snapshots done)";
    survived += why.empty();
  }
  munmap(pr, sizeof(KillProgress));
  std::printf("kill points: %d, survived %d, inside a write call %d; %d to %d rows written\n", kPoints, survived,
              inside_a_write, min_rows, max_rows);
  RecordProperty("kill_points_survived", survived);
  EXPECT_EQ(survived, kPoints);
  EXPECT_GT(inside_a_write, kPoints / 2) << "most kills must land inside a write for the test to mean something";
}

// A killed writer may leave part of its last line: it is not a row.
TEST(RunOutput, PartialLastLineOfSeriesIsNotARow) {
  const fs::path dir = fresh_dir("partial");
  fs::create_directories(dir);
  std::ofstream(dir / "series.csv") << "step,x_m\n1,2\n3,4\n5,";
  const SeriesTable t = read_series_csv(dir / "series.csv");
  EXPECT_EQ(t.names, (std::vector<std::string>{"step", "x_m"}));
  EXPECT_EQ(t.rows, (std::vector<std::vector<double>>{{1, 2}, {3, 4}}));
}

TEST(RunOutput, EmptyAndCompressedSnapshots) {
  const fs::path dir = fresh_dir("deflate");
  {
    auto out = RunOutput::create(dir, {}, columns(), {.deflate = 4});
    out.write_snapshot(Snap{}.view(0, 0));  // no particles yet
    out.write_snapshot(snap(3).view(1, 10));
  }
  hid_t f = H5Fopen((dir / "run.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_TRUE(read<double>(f, "/particles/000000/radius_m", H5T_NATIVE_DOUBLE).empty());
  EXPECT_EQ(read<double>(f, "/particles/000001/radius_m", H5T_NATIVE_DOUBLE), snap(3).r);
  H5Fclose(f);
  std::vector<XmlElement> el;
  ASSERT_TRUE(parse_xml(slurp(dir / "run.xmf"), el));
  int grids = 0;
  for (const auto& e : el) grids += e.name == "Grid" && e.attrs.at("GridType") == "Uniform";
  EXPECT_EQ(grids, 1);  // the empty snapshot is left out of the sidecar
}

TEST(RunOutput, SnapshotFromState) {
  const fs::path dir = fresh_dir("state");
  dem::State s;
  s.time_s = 0.25;
  s.step = 250;
  s.particles.add(11, 0, 0.002, 2500, {1, 2, 3}, {4, 5, 6}, {7, 8, 9});
  s.particles.add(12, 1, 0.003, 2500, {-1, -2, -3});
  {
    auto out = RunOutput::create(dir, {}, {{"step", "1"}});
    out.write_snapshot(s);
  }
  hid_t f = H5Fopen((dir / "run.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_EQ(read<double>(f, "/particles/000000/position_m", H5T_NATIVE_DOUBLE),
            (std::vector<double>{1, 2, 3, -1, -2, -3}));
  EXPECT_EQ(read<double>(f, "/particles/000000/angular_velocity_rad_s", H5T_NATIVE_DOUBLE),
            (std::vector<double>{7, 8, 9, 0, 0, 0}));
  EXPECT_EQ(read<std::int64_t>(f, "/particles/000000/id", H5T_NATIVE_INT64), (std::vector<std::int64_t>{11, 12}));
  EXPECT_EQ(num_attr<std::int64_t>(f, "/particles/000000", "step", H5T_NATIVE_INT64), 250);
  H5Fclose(f);
}

TEST(RunOutput, RejectsBadInput) {
  const fs::path dir = fresh_dir("bad");
  EXPECT_THROW(RunOutput::create(dir, {}, {{"time_s", "s"}}), std::invalid_argument);  // no step column
  EXPECT_THROW(RunOutput::create(dir, {}, {{"step", "1"}, {"a,b", "1"}}), std::invalid_argument);
  EXPECT_THROW(RunOutput::create(dir, {}, {{"step", "1"}, {"step", "1"}}), std::invalid_argument);
  auto out = RunOutput::create(dir, {}, {{"step", "1"}, {"x_m", "m"}});
  EXPECT_THROW(out.append_row({1.0}), std::invalid_argument);
  out.append_row({5, 0});
  EXPECT_THROW(out.append_row({4, 0}), std::invalid_argument);  // step went back
  EXPECT_EQ(out.rows(), 1);
  EXPECT_EQ(out.column("x_m"), 1u);
  EXPECT_THROW(out.column("y"), std::out_of_range);
}

TEST(Json, WritesNestedValuesAtomically) {
  const fs::path dir = fresh_dir("json");
  fs::create_directories(dir);
  write_summary_json(dir / "summary.json",
                     {{"name", "hopper \"A\"\n"},
                      {"steps", 1000},
                      {"dt_s", 1e-6},
                      {"ok", true},
                      {"bad", std::nan("")},
                      {"walls", JsonValue::Array{1.5, "x", nullptr}},
                      {"ledger", JsonValue::Object{{"inserted_kg", 2.0}, {"empty", JsonValue::Object{}}}}});
  EXPECT_FALSE(fs::exists(dir / "summary.json.tmp"));
  EXPECT_EQ(slurp(dir / "summary.json"),
            "{\n  \"name\": \"hopper \\\"A\\\"\\n\",\n  \"steps\": 1000,\n  \"dt_s\": 1e-06,\n  \"ok\": true,\n"
            "  \"bad\": null,\n  \"walls\": [\n    1.5,\n    \"x\",\n    null\n  ],\n"
            "  \"ledger\": {\n    \"inserted_kg\": 2,\n    \"empty\": {}\n  }\n}\n");
  EXPECT_EQ(to_json(JsonValue::Array{1, JsonValue::Object{{"a", false}}}, 0), "[1,{\"a\":false}]");
}

// Strings stay valid UTF-8 whatever bytes they hold (issue 8 part 3, item 6: a Latin-1 byte made
// summary.json invalid): well-formed sequences pass, anything else becomes U+FFFD.
TEST(Json, StringsAreAlwaysValidUtf8) {
  EXPECT_EQ(to_json(JsonValue(std::string("caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80")), 0), "\"caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80\"");
  EXPECT_EQ(to_json(JsonValue(std::string("caf\xe9")), 0), "\"caf\\ufffd\"");                 // Latin-1
  EXPECT_EQ(to_json(JsonValue(std::string("\xc0\xaf")), 0), "\"\\ufffd\\ufffd\"");           // overlong '/'
  EXPECT_EQ(to_json(JsonValue(std::string("\xed\xa0\x80")), 0), "\"\\ufffd\\ufffd\\ufffd\""); // a surrogate
  EXPECT_EQ(to_json(JsonValue(std::string("\xe2\x82")), 0), "\"\\ufffd\\ufffd\"");           // cut short
}
