// mien/evolver/bank_export.hpp — putting a converged run's result into a variant
// bank: its best variant and optionally the top-k mutually distinct rated ones, each
// with provenance (strategy, parameters, seed, generation, run id, rater). Goes
// through the bank writer's atomic save, so a crash never leaves a half-written bank.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "mien/evolver/session.hpp"

namespace mien::evolver {

struct ExportOptions {
  int top_k = 1;               // variants to add: the best, then the next distinct ones
  double min_distance = 0.05;  // "distinct": mean absolute weight difference at least this
  int min_rating = 1;          // never export a candidate rated below this
  std::string bank_name;       // name for a new bank ("" = the file's stem)
  std::vector<std::string> also;  // non-empty: add exactly the best plus these rated
                                  // candidates (by id, in this order) instead of top_k
  bool skip_existing = false;     // a variant whose id the bank already has is not added
                                  // again (finishing an interrupted export)
};

// Adds the outcome's variants for settings.ga.emotion to the bank at `bank` (created
// if missing; an existing bank's control list is kept and the variant is mapped onto
// it by name; a bank with another timing is refused). Returns the ids added. Throws
// mien::bank::BankError / std::runtime_error naming the file and the fault; the
// existing file is untouched on failure. Temporary files an interrupted save of this
// bank left next to it (`.<file name>.XXXXXX`) are removed before it is written.
std::vector<std::string> export_to_bank(const std::filesystem::path& bank, const RunSettings& settings,
                                        const RunOutcome& outcome, const std::string& rater,
                                        const ExportOptions& options = {});

// Adds a hand-made animation (keyframes over `controls`, played with `settings`'
// timing) to the bank as variant `<Emotion>-manual-<id>`, provenance strategy "manual",
// manual true. Same rules and atomic write as export_to_bank; returns the id added.
std::string export_manual(const std::filesystem::path& bank, const RunSettings& settings,
                          const ManualAnimation& animation, const ExportOptions& options = {});

// The candidates export_to_bank would add, best first (rating, then later generation).
std::vector<RatedCandidate> pick_distinct(const RunOutcome& outcome, const ExportOptions& options);

}  // namespace mien::evolver
