// Checkpoints: the whole dem::State in one binary file, written atomically
// (temporary file, then rename), so a resumed run continues bitwise where
// the interrupted one stopped.  Neighbour lists, contact history and the
// forces of the last step are part of the state and are saved with it.
#pragma once

#include <string>
#include <vector>

#include "dem/model.hpp"

namespace augur::app {

// `extra`: the evolving numbers of coupled models (drive train, coupling), saved after the DEM state.
void write_checkpoint(const std::string& path, const dem::State& s, const std::vector<double>& extra = {});
// Throws std::runtime_error naming the file if it is missing, truncated or not a checkpoint.
dem::State read_checkpoint(const std::string& path, std::vector<double>* extra = nullptr);

}  // namespace augur::app
