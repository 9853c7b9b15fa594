// Strict YAML: what yaml-cpp accepts silently but a scenario must not hold.
//
// yaml-cpp keeps the first of two equal keys of a mapping and drops the second
// without a word, and reads only the first document of a stream: both hide a
// mistake (a value edited in two places, two files run together).  Its node
// tree also takes ~180 bytes of memory per byte of text (a 51 MB file took
// 9 GB), so a text far larger than any scenario is refused before it is parsed.
// The check walks yaml-cpp's parse events, so aliases are never expanded.
#pragma once

#include <cstddef>
#include <optional>
#include <string>

namespace augur::app {

constexpr std::size_t kMaxScenarioBytes = std::size_t{1} << 20;  // shipped scenarios are under 10 kB

// The first problem as one message "FILE:LINE: KEY: what; the fix", or nothing.
// Text that is not valid YAML gives nothing (the loader reports the parse
// error).  Run it after the nesting check: yaml-cpp recurses once per level.
std::optional<std::string> strict_yaml_error(const std::string& text, const std::string& file);

// A file too large to be a scenario (by its size, before it is read), or nothing.
std::optional<std::string> scenario_file_error(const std::string& path);

}  // namespace augur::app
