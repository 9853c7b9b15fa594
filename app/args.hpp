// The option reader of the sub-commands: `--name value` options, flags and
// positional arguments, each error one message (exit 2 by the caller).
//
//   Args a(args, "augur run");
//   if (a.help()) { puts(kHelp); return 0; }
//   const auto out = a.value("--out");          // std::optional<std::string>
//   const auto sets = a.values("--set");        // repeatable
//   const int threads = a.integer("--threads", 0, 1, 1024);
//   const bool quiet = a.flag("--quiet");
//   const std::vector<std::string> files = a.positional(1);   // at most one; then every argument is used
#pragma once

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace augur::app {

// Bad command-line arguments: the message names the option and what is expected.
class ArgsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Args {
 public:
  Args(std::vector<std::string> args, std::string command) : a_(std::move(args)), used_(a_.size(), false), cmd_(std::move(command)) {}

  bool help() const {
    for (const std::string& s : a_)
      if (s == "--help" || s == "-h") return true;
    return false;
  }
  bool flag(const std::string& name) {
    bool seen = false;
    for (std::size_t i = 0; i < a_.size(); ++i)
      if (!used_[i] && a_[i] == name) used_[i] = seen = true;
    return seen;
  }
  // the last value given (an option given twice: the later wins)
  std::optional<std::string> value(const std::string& name) {
    std::optional<std::string> v;
    for (std::string& x : values(name)) v = std::move(x);
    return v;
  }
  std::vector<std::string> values(const std::string& name) {
    std::vector<std::string> out;
    for (std::size_t i = 0; i < a_.size(); ++i) {
      if (used_[i] || a_[i] != name) continue;
      if (i + 1 >= a_.size()) throw ArgsError(name + " needs a value (see " + cmd_ + " --help)");
      used_[i] = used_[i + 1] = true;
      out.push_back(a_[++i]);
    }
    return out;
  }
  int integer(const std::string& name, int dflt, int lo, int hi) {
    const auto v = value(name);
    if (!v) return dflt;
    try {
      std::size_t n = 0;
      const int x = std::stoi(*v, &n);
      if (n == v->size() && x >= lo && x <= hi) return x;
    } catch (const std::exception&) {
    }
    throw ArgsError(name + " " + *v + ": expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  // The arguments left (after every option was asked for): at most `most`; an unknown
  // option is an error.
  std::vector<std::string> positional(std::size_t most) {
    std::vector<std::string> out;
    for (std::size_t i = 0; i < a_.size(); ++i) {
      if (used_[i]) continue;
      if (a_[i].rfind("--", 0) == 0) throw ArgsError("unknown option " + a_[i] + " (see " + cmd_ + " --help)");
      out.push_back(a_[i]);
    }
    if (out.size() > most)
      throw ArgsError(most == 1 ? "one scenario file only (got " + out[0] + " and " + out[1] + ")"
                                : "too many arguments (see " + cmd_ + " --help)");
    return out;
  }

 private:
  std::vector<std::string> a_;
  std::vector<bool> used_;
  std::string cmd_;
};

}  // namespace augur::app
