// `augur mesh ...`: generate screws and housings, inspect mesh and CAD files.
// Exit codes: 0 ok, 1 failed (cannot write), 2 bad input (message names the file and the fix).
#pragma once

#include <string>
#include <vector>

namespace augur::geometry {

int mesh_command(const std::vector<std::string>& args);

}  // namespace augur::geometry
