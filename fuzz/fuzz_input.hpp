// One fuzz input, run the same way by the libFuzzer targets (fuzz_*.cpp) and
// by the default test suite, which replays every kept reproducer under
// fuzz/regressions/<target>/ (tests/test_fuzz_regressions.cpp).
//
// The contract: any bytes give a result or the one error type of the reader
// (ScenarioError, GeometryError); anything else escapes and is a finding.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "app/scenario.hpp"
#include "geometry/inspect.hpp"
#include "geometry/mesh_io.hpp"

namespace augur::fuzz {

// the scenario loader: YAML, every key's checks; mesh paths resolve under /nonexistent/
inline void scenario_input(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)app::parse_scenario(text, "/nonexistent/fuzz.yaml");
  } catch (const app::ScenarioError&) {
  }
}

// a mesh file of format ext (stl, obj, ply, step) read by load_cad, as `augur
// mesh inspect` and the loader do; a clean mesh is then inspected
inline void mesh_input(const std::uint8_t* data, std::size_t size, const std::string& ext) {
  static const std::string dir = std::filesystem::exists("/dev/shm") ? "/dev/shm" : "/tmp";
  const std::string path = dir + "/augur-fuzz-" + std::to_string(::getpid()) + "." + ext;
  {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  geometry::CadOptions opt;
  opt.unit_scale = ext == "step" ? 0 : 1e-3;
  try {
    const dem::TriMesh m = geometry::load_cad(path, opt);
    if (m.issues().empty()) (void)geometry::inspect(m);
  } catch (const geometry::GeometryError&) {
  }
  std::remove(path.c_str());
}

}  // namespace augur::fuzz
