// The fuzzers' findings stay fixed: every input kept under
// fuzz/regressions/<target>/ (a crash, hang, leak or sanitizer report found by
// fuzz_<target>, then fixed) is run here exactly as its fuzz target runs it
// (fuzz/fuzz_input.hpp) and must end in a result or the reader's one error.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz/fuzz_input.hpp"

namespace fs = std::filesystem;

TEST(FuzzRegressions, EveryKeptInputEndsInAResultOrOneError) {
  const fs::path root = fs::path(AUGUR_SOURCE_DIR) / "fuzz" / "regressions";
  int inputs = 0;
  for (const auto& target : fs::directory_iterator(root)) {
    const std::string name = target.path().filename().string();
    std::vector<fs::path> files;
    for (const auto& f : fs::directory_iterator(target.path())) files.push_back(f.path());
    std::sort(files.begin(), files.end());
    for (const fs::path& f : files) {
      std::ifstream in(f, std::ios::binary);
      const std::string bytes((std::istreambuf_iterator<char>(in)), {});
      const auto* data = reinterpret_cast<const std::uint8_t*>(bytes.data());
      try {
        if (name == "scenario")
          augur::fuzz::scenario_input(data, bytes.size());
        else
          augur::fuzz::mesh_input(data, bytes.size(), name);
      } catch (const std::exception& e) {
        ADD_FAILURE() << name << "/" << f.filename().string() << ": " << e.what();
      }
      ++inputs;
    }
  }
  EXPECT_GE(inputs, 3) << "the reproducers of the loader's earlier fuzz runs are kept in fuzz/regressions/scenario";
}
