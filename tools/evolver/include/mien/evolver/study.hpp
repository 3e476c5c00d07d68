// mien/evolver/study.hpp — a participant study kept in a project (Store's studies,
// StudyRecord): what the CLI's `study` commands and the studio's Study mode share. The
// candidates a bank offers a design, the study's copy of its bank opened, every answer as
// CSV, and how far a participant has got. docs/evaluation.md.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "mien/bank.hpp"
#include "mien/evolver/evaluation.hpp"
#include "mien/evolver/records.hpp"

namespace mien::evolver {

// A bank's basic-emotion variants as design candidates: those with provenance.manual
// (hand-made, e.g. the studio's exported manual animations) as manual, the rest evolved.
evaluation::Candidates study_candidates(const Bank& bank);

// The study's copy of its bank, opened in 8-byte aligned memory (as Bank::open wants).
// Move-only: a move keeps the buffer the Bank views.
struct StudyBank {
  std::vector<std::uint64_t> words;
  Bank bank;
  StudyBank() = default;
  StudyBank(const StudyBank&) = delete;
  StudyBank& operator=(const StudyBank&) = delete;
  StudyBank(StudyBank&&) = default;
  StudyBank& operator=(StudyBank&&) = default;
};
// Throws std::runtime_error "study N 'name': its bank copy does not open: ..." when the
// copy is damaged.
StudyBank open_study_bank(const StudyRecord& study);

// "study N 'name'", as messages name a study.
std::string study_label(const StudyRecord& study);

// The file name the study's answers CSV downloads as: "mien-study-<name>-answers.csv",
// the name cut to letters and digits (lower case) with single '-' between runs and at
// most 48 of them; a name that keeps nothing, or the default "study N", gives the id:
// "pilot (March)" -> "mien-study-pilot-march-answers.csv", "study 3" -> "mien-study-3-answers.csv".
std::string answers_csv_filename(const StudyRecord& study);

// Every answer as CSV, one row per rating then per preference choice, with the source
// and variant the participant did not see: kind, participant, index, emotion, source,
// variant, identified, the four scales, reaction_seconds, evolved, manual, chosen.
std::string answers_csv(const evaluation::Design& design, std::span<const evaluation::Rating> ratings,
                        std::span<const evaluation::Preference> preferences);

// What one participant has answered, as positions of their presentation
// (evaluation::present): rated[k] is true when they rated their k-th animation.
struct StudyProgress {
  std::vector<bool> rated;
  std::vector<bool> pairs;
  std::size_t rated_done = 0, pairs_done = 0;
};
StudyProgress study_progress(const evaluation::Design& design, const evaluation::Presentation& shown,
                             const std::string& participant, std::span<const evaluation::Rating> ratings,
                             std::span<const evaluation::Preference> preferences);

}  // namespace mien::evolver
