// libFuzzer target for one mesh reader, chosen by AUGUR_FUZZ_EXT (stl, obj,
// ply, step): see fuzz_input.hpp for the contract and docs/fuzzing.md.
#include "fuzz/fuzz_input.hpp"

#ifndef AUGUR_FUZZ_EXT
#error "define AUGUR_FUZZ_EXT (stl, obj, ply or step)"
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  augur::fuzz::mesh_input(data, size, AUGUR_FUZZ_EXT);
  return 0;
}
