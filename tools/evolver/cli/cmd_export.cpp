// cli/cmd_export.cpp — `mien-evolver export <format>`: a bank's variants in the files
// engines already import. Each format is its own file (cmd_export_<format>.cpp).
#include <cstdio>
#include <string>
#include <vector>

#include "args.hpp"
#include "commands.hpp"

namespace mien::cli {

namespace {

constexpr const char* kExportUsage =
    "usage: mien-evolver export <format> [options]   (mien-evolver export <format> --help)\n"
    "\n"
    "formats:\n"
    "  gltf       the rig with every variant as a named glTF animation (morph-target weights)\n"
    "  livelink   one variant as a Live Link Face CSV (the 52 ARKit curves, head and eyes)\n";

}  // namespace

int cmd_export(std::vector<std::string> args) {
  if (args.empty()) {
    std::fputs(kExportUsage, stderr);
    return 2;
  }
  const std::string format = args.front();
  args.erase(args.begin());
  if (format == "--help" || format == "-h" || format == "help") {
    std::fputs(kExportUsage, stdout);
    return 0;
  }
  if (format == "gltf") return export_gltf(std::move(args));
  if (format == "livelink") return export_livelink(std::move(args));
  throw UsageError("unknown format '" + format + "' (gltf, livelink)");
}

}  // namespace mien::cli
