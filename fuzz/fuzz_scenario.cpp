// libFuzzer target for the scenario loader: any bytes must give either a
// Scenario or a ScenarioError, never a crash, hang or sanitizer report.
// Build and run: docs/fuzzing.md.
#include <cstddef>
#include <cstdint>
#include <string>

#include "app/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)augur::app::parse_scenario(text, "/nonexistent/fuzz.yaml");
  } catch (const augur::app::ScenarioError&) {
  }
  return 0;
}
