// cli/map_file.hpp — a control -> target mapping file, as `render --map` and
// `export gltf --map` take it (rows for RigMapOptions::user).
#pragma once

#include <string>
#include <tuple>
#include <vector>

namespace mien::cli {

// One "CONTROL TARGET [WEIGHT]" per line (weight 1 when left out); blank lines and '#'
// comments are skipped (the same format as the ECA sample's --map). Failure naming the
// file (and line) when it cannot be read or a line is malformed.
std::vector<std::tuple<std::string, std::string, float>> read_map(const std::string& path);

}  // namespace mien::cli
