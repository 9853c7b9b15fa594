// Checkpoints: the whole dem::State and the coupled models' numbers in one
// binary file, written atomically (temporary file, then rename), so a resumed
// run continues bitwise where the interrupted one stopped.  Neighbour lists,
// contact history and the forces of the last step are part of the state and
// are saved with it; dem/state_visit.hpp lists every field, once, for the
// checkpoint and the state hash.
//
// Format 4 (docs/output_schema.md; 4 added the contacts' cohesion history), the writing machine's byte order (little-endian):
//   offset  bytes  field
//   0       7      magic "AUGCKPT"
//   7       1      format version, one ASCII digit: '4' (where format 2 kept its '2')
//   8       8      scenario fingerprint, uint64 (scenario_fingerprint; 0: none given)
//   16      8      payload size in bytes, uint64
//   24      8      checksum, uint64: FNV-1a 64 of bytes 0-23, continued over the payload
//   32      ...    payload: the state's fields in visit() order (a value as its bytes, a
//                  vector as its length, uint64, then its elements), then `extra` (a vector)
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "dem/model.hpp"

namespace augur::app {

constexpr char kCheckpointVersion = '6';  // 4: the contacts' cohesion history; 5: cdt's and edem_rvd's held moment; 6: mass lost through walls
constexpr std::size_t kCheckpointHeaderBytes = 32;

// FNV-1a 64 of the scenario text after overrides (Scenario::text, what the run
// folder's scenario.yaml holds): the seed and every parameter, not the meshes' contents.
std::uint64_t scenario_fingerprint(const std::string& scenario_text);

// `extra`: the evolving numbers of coupled models (drive train, coupling), saved after the DEM state.
// Throws std::runtime_error if the file cannot be written.
void write_checkpoint(const std::string& path, const dem::State& s, const std::vector<double>& extra = {},
                      std::uint64_t fingerprint = 0);
// Refuses with ScenarioError (exit 2), one message that names the file, what is
// wrong and the fix: a missing file, a truncated one, a corrupt one (checksum),
// a file that is not a checkpoint, another format version, and, when
// expected_fingerprint is not 0, a checkpoint of another scenario.
dem::State read_checkpoint(const std::string& path, std::vector<double>* extra = nullptr,
                           std::uint64_t expected_fingerprint = 0);

}  // namespace augur::app
