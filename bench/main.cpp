// Stand-alone driver of the benchmarks: `augur-bench settle [options]`
// (the same as `augur bench settle [options]`).
#include <cstdio>
#include <string>
#include <vector>

#include "bench/bench.hpp"

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] != "settle") {
    std::fprintf(stderr, "usage: augur-bench settle [options]   (settle --help for the options)\n");
    return 2;
  }
  args.erase(args.begin());
  return augur::bench::settle_command(args);
}
