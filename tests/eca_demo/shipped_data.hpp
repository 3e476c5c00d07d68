// tests/eca_demo/shipped_data.hpp — reads a data file shipped with the sample
// (samples/eca_demo/data/NAME), so the tests check what users get.
#pragma once

#include <fstream>
#include <sstream>
#include <string>

namespace mien::eca::testdata {

inline std::string shipped(const char* name) {
  std::ifstream in(std::string(MIEN_SOURCE_DIR) + "/samples/eca_demo/data/" + name);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace mien::eca::testdata
