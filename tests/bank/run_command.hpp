// tests/bank/run_command.hpp — runs a command line, capturing exit code, stdout and
// stderr (for testing the CLI as a user meets it).
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <filesystem>

namespace mien::test {

struct CommandResult {
  int exit_code = -1;
  std::string out, err;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline CommandResult run_command(const std::string& cmd) {
  static int counter = 0;
  const auto dir = std::filesystem::temp_directory_path();
  const auto out = dir / ("mien_cmd_" + std::to_string(::getpid()) + "_" + std::to_string(++counter) + ".out");
  const auto err = dir / ("mien_cmd_" + std::to_string(::getpid()) + "_" + std::to_string(counter) + ".err");
  const int status = std::system((cmd + " >" + out.string() + " 2>" + err.string() + " </dev/null").c_str());
  CommandResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

}  // namespace mien::test
