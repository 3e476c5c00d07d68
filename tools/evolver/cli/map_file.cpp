// cli/map_file.cpp — the mapping file reader (map_file.hpp), shared by render and export gltf.
#include "map_file.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "args.hpp"

namespace mien::cli {

std::vector<std::tuple<std::string, std::string, float>> read_map(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Failure(path + ": cannot open mapping file");
  std::vector<std::tuple<std::string, std::string, float>> rows;
  std::string line;
  for (int no = 1; std::getline(in, line); ++no) {
    if (auto h = line.find('#'); h != std::string::npos) line.erase(h);
    std::istringstream ls(line);
    std::string from, to, extra;
    float w = 1.0f;
    if (!(ls >> from)) continue;
    if (!(ls >> to)) throw Failure(path + ":" + std::to_string(no) + ": expected 'CONTROL TARGET [WEIGHT]'");
    if (ls >> extra) {
      char* e = nullptr;
      w = std::strtof(extra.c_str(), &e);
      if (*e != '\0' || !std::isfinite(w) || (ls >> extra))
        throw Failure(path + ":" + std::to_string(no) + ": expected 'CONTROL TARGET [WEIGHT]'");
    }
    rows.emplace_back(from, to, w);
  }
  return rows;
}

}  // namespace mien::cli
