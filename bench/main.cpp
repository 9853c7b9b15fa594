// Stand-alone driver of the benchmarks: `augur-bench settle|screw|pour|perlite|threads [options]`
// (the same as `augur bench settle|screw|pour|perlite|threads [options]`).
#include <cstdio>
#include <string>
#include <vector>

#include "bench/bench.hpp"

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || (args[0] != "settle" && args[0] != "screw" && args[0] != "threads" && args[0] != "pour" && args[0] != "perlite")) {
    std::fprintf(stderr, "usage: augur-bench settle|screw|pour|perlite|threads [options]   (settle --help, ... for the options)\n");
    return 2;
  }
  const std::string which = args[0];
  args.erase(args.begin());
  if (which == "threads") return augur::bench::threads_command(args);
  if (which == "pour") return augur::bench::pour_command(args);
  if (which == "perlite") return augur::bench::perlite_command(args);
  return which == "settle" ? augur::bench::settle_command(args) : augur::bench::screw_command(args);
}
