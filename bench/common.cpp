#include "bench/common.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "dem/isa.hpp"

namespace augur::bench {

bool ArgReader::bad(const std::string& wants, const std::string& got) const {
  std::fprintf(stderr, "%s: %s wants %s, not '%s'\n", command_.c_str(), option().c_str(), wants.c_str(), got.c_str());
  return false;
}

bool ArgReader::next() {
  if (k_ >= args_.size()) return false;
  option_ = args_[k_++];
  return true;
}

bool ArgReader::text(std::string& out) {
  if (k_ >= args_.size()) {
    std::fprintf(stderr, "%s: %s needs a value\n", command_.c_str(), option().c_str());
    return false;
  }
  out = args_[k_++];
  return true;
}

bool ArgReader::integer(std::int64_t& out, std::int64_t lo, std::int64_t hi) {
  std::string s;
  if (!text(s)) return false;
  std::int64_t v = 0;
  if (!parse_int(s, v) || v < lo || v > hi)
    return bad(hi == std::numeric_limits<std::int64_t>::max()
                   ? "an integer >= " + std::to_string(lo)
                   : "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]",
               s);
  out = v;
  return true;
}

bool ArgReader::integer(int& out, std::int64_t lo, std::int64_t hi) {
  std::int64_t v = 0;
  if (!integer(v, lo, hi)) return false;
  out = static_cast<int>(v);
  return true;
}

bool ArgReader::seed(std::uint64_t& out) {
  std::int64_t v = 0;
  if (!integer(v, 0)) return false;
  out = static_cast<std::uint64_t>(v);
  return true;
}

bool ArgReader::number(double& out, double lo, double hi) {
  std::string s;
  if (!text(s)) return false;
  double v = 0;
  if (!parse_number(s, v) || !(v >= lo && v <= hi)) return bad("a number in [" + fmt("%g", lo) + ", " + fmt("%g", hi) + "]", s);
  out = v;
  return true;
}

bool ArgReader::positive(double& out) {
  std::string s;
  if (!text(s)) return false;
  double v = 0;
  if (!parse_number(s, v) || !(v > 0 && std::isfinite(v))) return bad("a positive number", s);
  out = v;
  return true;
}

bool ArgReader::integers(std::vector<std::int64_t>& out, std::int64_t lo, const char* none) {
  std::string s;
  if (!text(s)) return false;
  if (none && s == none) {
    out.clear();
    return true;
  }
  std::vector<std::int64_t> r;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    std::int64_t v = 0;
    if (!parse_int(item, v) || v < lo) break;
    r.push_back(v);
  }
  if (r.empty() || r.size() != static_cast<std::size_t>(std::count(s.begin(), s.end(), ',') + 1))
    return bad("integers >= " + std::to_string(lo) + " separated by commas" + (none ? std::string(", or ") + none : ""), s);
  out = r;
  return true;
}

bool ArgReader::choice(int& out, std::initializer_list<const char*> names) {
  std::string s;
  if (!text(s)) return false;
  std::string list;
  int i = 0;
  for (const char* n : names) {
    if (s == n) {
      out = i;
      return true;
    }
    list += (i++ ? (i == static_cast<int>(names.size()) ? " or " : ", ") : "") + std::string(n);
  }
  return bad(list, s);
}

int ArgReader::unknown() const {
  std::fprintf(stderr, "%s: unknown option '%s' (--help lists them)\n", command_.c_str(), option().c_str());
  return 2;
}

double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double children_cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_CHILDREN, &u);
  auto sec = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return sec(u.ru_utime) + sec(u.ru_stime);
}

bool parse_int(const std::string& s, std::int64_t& v) {
  try {
    std::size_t k = 0;
    v = std::stoll(s, &k);
    return k == s.size();
  } catch (...) {
    return false;
  }
}

bool parse_number(const std::string& s, double& v) {
  try {
    std::size_t k = 0;
    v = std::stod(s, &k);
    return k == s.size();
  } catch (...) {
    return false;
  }
}

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

std::string mps(double rate) { return fmt("%.2f M", rate * 1e-6); }

std::string hex_hash(std::uint64_t h) {
  char b[32];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
  return b;
}

std::string load_average() {
  char line[128] = "";
  std::ifstream("/proc/loadavg").getline(line, sizeof line);
  return line;
}

std::string machine_line() {
  std::string model = "unknown CPU";
  std::ifstream cpu("/proc/cpuinfo");
  for (std::string line; std::getline(cpu, line);)
    if (line.rfind("model name", 0) == 0) {
      model = line.substr(line.find(':') + 2);
      break;
    }
  return "CPU: " + model + ", " + std::to_string(std::thread::hardware_concurrency()) + " logical cores; kernel path: " +
         isa::describe();
}

bool program_available(const std::string& program) {
  if (program.find('/') != std::string::npos) return access(program.c_str(), X_OK) == 0;
  const char* path = std::getenv("PATH");
  std::stringstream ss(path ? path : "");
  std::string dir;
  while (std::getline(ss, dir, ':'))
    if (!dir.empty() && access((dir + "/" + program).c_str(), X_OK) == 0) return true;
  return false;
}

WorkDir::WorkDir(const std::string& keep, const std::string& tag) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!keep.empty()) {
    fs::create_directories(keep, ec);
    if (!ec) path_ = keep;
    return;
  }
  std::string tmpl = (fs::temp_directory_path() / ("augur-" + tag + "-XXXXXX")).string();
  if (mkdtemp(tmpl.data())) {
    path_ = tmpl;
    temp_ = true;
  }
}

WorkDir::~WorkDir() {
  if (!temp_) return;
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

LammpsGranular lammps_granular(double E, double nu, double e, double mu, const std::string& extra) {
  LammpsGranular g;
  constexpr double kTsujiInput = 0.3666516;
  if (std::fabs(e - 0.5) > 1e-12) {
    g.error = "the LAMMPS tsuji input is calibrated for e = 0.5 only";
    return g;
  }
  const double e_star = E / (2 * (1 - nu * nu)), g_star = E / (4 * (2 - nu) * (1 + nu));
  const double x_gamma_t = std::sqrt(4 * g_star / e_star);
  auto law = [&](double modulus, const char* tangential) {
    std::ostringstream s;
    s.precision(10);
    s << "hertz/material " << modulus << " " << kTsujiInput << " " << nu << " tangential mindlin " << tangential << " "
      << x_gamma_t << " " << mu << extra << " damping tsuji";
    return s.str();
  };
  std::ostringstream wall_mindlin;
  wall_mindlin.precision(10);
  wall_mindlin << 8 * g_star;
  g.pair = law(E, "NULL");
  g.wall = law(E / (1 + nu), wall_mindlin.str().c_str());
  return g;
}

}  // namespace augur::bench
