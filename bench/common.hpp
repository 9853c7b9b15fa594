// Helpers shared by the benchmarks (bench/settle.cpp, bench/screw.cpp):
// timers, number parsing and formatting, the peer programs, temporary folders.
#pragma once

#include <chrono>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <string>
#include <vector>

namespace augur::bench {

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// CPU time of the whole process (all threads), s: on a busy machine the
// 1-thread rates by CPU time are what the code costs, by wall time what it got
double cpu_seconds();
// CPU time of the finished child processes (the peer codes run by std::system), s
double children_cpu_seconds();

// the whole string is an integer / a number
bool parse_int(const std::string& s, std::int64_t& v);
bool parse_number(const std::string& s, double& v);

// Reads a bench command's options in order:
//   ArgReader r(args, "augur bench pour");
//   while (r.next()) { if (r.is("--count")) ok = r.integer(c.count, 1); ... else return r.unknown(); }
// Each reader takes the current option's value; a missing or bad value prints one
// message (the command, the option, what it wants, what it got) and returns false.
class ArgReader {
 public:
  ArgReader(const std::vector<std::string>& args, std::string command) : args_(args), command_(std::move(command)) {}
  bool next();  // to the next option; false past the last
  const std::string& option() const { return option_; }
  bool is(const char* name) const { return option() == name; }
  bool help() const { return is("--help") || is("-h"); }
  bool text(std::string& out);
  bool integer(std::int64_t& out, std::int64_t lo, std::int64_t hi = std::numeric_limits<std::int64_t>::max());
  bool integer(int& out, std::int64_t lo, std::int64_t hi = 1024);
  bool seed(std::uint64_t& out);                                 // an integer >= 0
  bool number(double& out, double lo, double hi);                // in [lo, hi]
  bool positive(double& out);                                    // > 0
  // "A,B,..", at least one; or the word `none` (if given): none
  bool integers(std::vector<std::int64_t>& out, std::int64_t lo, const char* none = nullptr);
  // one of `names`: its index
  bool choice(int& out, std::initializer_list<const char*> names);
  int unknown() const;  // prints "unknown option"; returns 2 (bad options)

 private:
  bool bad(const std::string& wants, const std::string& got) const;
  const std::vector<std::string>& args_;
  std::string command_, option_;
  std::size_t k_ = 0;  // the next argument
};

// printf-formatted number
std::string fmt(const char* f, double v);
// particle-steps per second as "12.34 M"
std::string mps(double rate);
// 16 hex digits
std::string hex_hash(std::uint64_t h);

// /proc/loadavg, one line
std::string load_average();
// the CPU model, its logical cores and the instruction-set path the kernels take (dem/isa.hpp)
std::string machine_line();

// an executable: a path, or a name found on PATH
bool program_available(const std::string& program);

// A working folder for a peer code's files: `keep` if given (created, kept),
// else a new temporary folder "augur-<tag>-XXXXXX" removed by the destructor.
// ok() is false if it could not be created.
class WorkDir {
 public:
  WorkDir(const std::string& keep, const std::string& tag);
  ~WorkDir();
  WorkDir(const WorkDir&) = delete;
  WorkDir& operator=(const WorkDir&) = delete;
  bool ok() const { return !path_.empty(); }
  bool temporary() const { return temp_; }
  void keep_files() { temp_ = false; }  // a failed run's files stay for the user to read
  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
  bool temp_ = false;
};

// LAMMPS `granular` coefficients that give Augur's Hertz-Mindlin contact with its
// (EDEM's) damping: the pair's and the walls' (fix wall/gran), each ending "damping
// tsuji", `extra` (" rolling sds ...") before it.  The traps of Debian's LAMMPS
// 20220106 (shared/reference/peers.md, checked by two-particle runs):
//   damping tsuji: the input e' = 0.3666516 gives the effective e = 0.5 (only that e is calibrated)
//   fix wall/gran hertz/material takes E*_wall = E/(2(1-nu)): give it E/(1+nu)
//   fix wall/gran tangential mindlin NULL is wrong: give 8 G* explicitly
//   tangential damping: Augur c_t = c_n sqrt(4 G*/E*); LAMMPS c_t = x_gamma_t c_n
// `error` is set (and the rest empty) for a restitution other than 0.5.
struct LammpsGranular {
  std::string pair, wall, error;
};
LammpsGranular lammps_granular(double youngs_modulus_Pa, double poisson_ratio, double restitution, double friction,
                               const std::string& extra = "");

}  // namespace augur::bench
