// cli/main.cpp — mien-evolver: dispatches to the subcommands and turns every error
// into one line on stderr and a non-zero exit code.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "args.hpp"
#include "commands.hpp"

namespace {

using mien::cli::Command;

constexpr Command kCommands[] = {
    {"studio", "the designer's web UI: evolve variants by rating eight animations per generation",
     mien::cli::cmd_studio},
    {"demo", "evolve a small bank with simulated users and play it through the runtime (the quick start)",
     mien::cli::cmd_demo},
    {"bank", "inspect | verify | lint | to-json | merge | remove | prototypes: work with variant bank files",
     mien::cli::cmd_bank},
    {"play", "play a bank's emotions through the runtime and print the weights",
     mien::cli::cmd_play},
    {"export", "gltf | livelink: a bank's variants as glTF animations on a rig, or one as a Live Link Face CSV",
     mien::cli::cmd_export},
    {"render", "draw a rig posed by FACS controls: PNG, contact sheet of prototypes, or animated GIF",
     mien::cli::cmd_render},
    {"run", "evolve variants of one emotion with the IGA and a rater (sim or external command)",
     mien::cli::cmd_run},
    {"train", "train the surrogate classifiers and print their TPR/FPR/ROC/AUC report",
     mien::cli::cmd_train},
    {"study", "create | list | report | answers | export | import | samples: the dissertation's participant evaluation of a bank",
     mien::cli::cmd_study},
    {"experiment", "replay the dissertation's parameter study (Table 29) with simulated users",
     mien::cli::cmd_experiment},
};

void usage(std::FILE* out) {
  std::fprintf(out, "usage: mien-evolver <command> [options]   (mien-evolver <command> --help)\n\ncommands:\n");
  for (const auto& c : kCommands)
    std::fprintf(out, "  %-12.*s %.*s\n", static_cast<int>(c.name.size()), c.name.data(),
                 static_cast<int>(c.summary.size()), c.summary.data());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    usage(stderr);
    return 2;
  }
  const std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    usage(stdout);
    return 0;
  }
  for (const auto& c : kCommands) {
    if (c.name != name) continue;
    try {
      return c.run(std::vector<std::string>(argv + 2, argv + argc));
    } catch (const mien::cli::UsageError& e) {
      std::fprintf(stderr, "mien-evolver %s: %s\n", name.c_str(), e.what());
      return 2;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "mien-evolver %s: %s\n", name.c_str(), e.what());
      return 1;
    }
  }
  std::fprintf(stderr, "mien-evolver: unknown command '%s'\n", name.c_str());
  usage(stderr);
  return 2;
}
