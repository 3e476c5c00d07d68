// tests/consumer/make_bank.cpp — writes the FACS-prototype bank the consumer test
// plays (the consumer itself links only the runtime).
#include <filesystem>

#include "mien/bank/prototypes.hpp"
#include "mien/bank/writer.hpp"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const std::filesystem::path out = argv[1];
  if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path());
  mien::bank::save_bank(out, mien::bank::prototype_bank({}));
  return 0;
}
