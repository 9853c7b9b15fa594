// libFuzzer target for the scenario loader: any bytes must give either a
// Scenario or a ScenarioError, never a crash, hang or sanitizer report.
// Build and run: docs/fuzzing.md.
#include "fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  augur::fuzz::scenario_input(data, size);
  return 0;
}
