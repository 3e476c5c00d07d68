// mien/bank/prototypes.hpp — a bank made without the evolver: each emotion's EMFACS
// prototype AUs with small, seeded variations in peak intensity, onset timing and a
// few plausible extra AUs of the emotion (Table 5). Used by the quick start, tests,
// benchmarks and, until an evolved bank replaces it, the ECA sample.
#pragma once

#include <cstdint>
#include <vector>

#include "mien/bank/writer.hpp"

namespace mien::bank {

struct PrototypeOptions {
  std::uint64_t seed = 1;
  int variants_per_emotion = 4;
  int keys = 5;                                  // keyframes per variant
  std::vector<Emotion> emotions;                 // empty: all six
  std::vector<std::string> controls;             // empty: the 43 default controls
};

// Deterministic for a given options value. Throws BankError if the controls lack the
// AUs an emotion's prototype needs.
BankSpec prototype_bank(const PrototypeOptions& options);

}  // namespace mien::bank
