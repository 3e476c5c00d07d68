// cli/commands.hpp — the table of mien-evolver subcommands. Each subcommand lives in
// its own cmd_<name>.cpp and is listed once in main.cpp.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace mien::cli {

// A subcommand gets the words after its name; returns the process exit code and
// reports problems by throwing UsageError (exit 2) or Failure / std::exception (exit 1).
using CommandFn = int (*)(std::vector<std::string> args);

struct Command {
  std::string_view name;
  std::string_view summary;
  CommandFn run;
};

int cmd_bank(std::vector<std::string> args);
int cmd_play(std::vector<std::string> args);
int cmd_demo(std::vector<std::string> args);
int cmd_render(std::vector<std::string> args);
int cmd_run(std::vector<std::string> args);
int cmd_train(std::vector<std::string> args);
int cmd_experiment(std::vector<std::string> args);
int cmd_studio(std::vector<std::string> args);
int cmd_export(std::vector<std::string> args);
int cmd_study(std::vector<std::string> args);

// The `export` formats, one file each (cmd_export_<format>.cpp); cmd_export dispatches.
int export_gltf(std::vector<std::string> args);
int export_livelink(std::vector<std::string> args);

}  // namespace mien::cli
