// mien/evolver/store_studies.hpp — the project store's participant evaluations
// (evaluation.hpp; store_studies.cpp; tables `studies`, `study_ratings`,
// `study_preferences`, `study_participants`). A study keeps a copy of the bank it was
// drawn from, so later edits of the bank change nothing in it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mien/evolver/evaluation.hpp"
#include "mien/evolver/records.hpp"
#include "mien/evolver/store_base.hpp"

namespace mien::evolver {

// An answer that differs from the one already stored for the same study, participant and
// animation (or pair): the stored answer stays. what() is one line naming both;
// `preference` and `index` say which of the answers given was refused.
struct AnswerConflict : StoreError {
  AnswerConflict(const std::string& message, bool preference, std::size_t index)
      : StoreError(message), preference(preference), index(index) {}
  bool preference;
  std::size_t index;
};

// What storing an answer did: added it, or found the very same answer there already.
enum class AnswerSaved { Added, AlreadyThere };

// What StudyStore::add_answers stored and skipped (identical answers already there).
struct AnswersAdded {
  std::size_t ratings_added = 0, ratings_skipped = 0;
  std::size_t preferences_added = 0, preferences_skipped = 0;
};

class StudyStore : public virtual StoreBase {
 public:
  std::int64_t create_study(const StudyRecord& s);
  std::vector<StudyRecord> studies();
  std::optional<StudyRecord> study(std::int64_t id);
  // An answer as it is given, durably. An answer is never replaced: the same answer again
  // (a retried request, a file imported twice) is AlreadyThere and changes nothing; a
  // different answer to the same animation or pair by the same participant throws
  // AnswerConflict and the first one stays. Throws StoreError for an unknown study and
  // std::invalid_argument (evaluation::check) for an answer outside its design.
  AnswerSaved save_rating(std::int64_t study, const evaluation::Rating& r);
  AnswerSaved save_preference(std::int64_t study, const evaluation::Preference& p);
  // Many answers (`study import`) in one transaction, in order (ratings, then
  // preferences), each as save_rating/save_preference would: identical ones are counted as
  // skipped, and the first conflicting one (with the store or with an earlier answer given
  // here) throws AnswerConflict with nothing of the call stored.
  AnswersAdded add_answers(std::int64_t study, const std::vector<evaluation::Rating>& ratings,
                           const std::vector<evaluation::Preference>& preferences);
  std::vector<evaluation::Rating> study_ratings(std::int64_t study);
  std::vector<evaluation::Preference> study_preferences(std::int64_t study);
  // The studio's participants of a study (numbered 0, 1, ... in the order added). Throws
  // StoreError for an unknown study, an empty key or a label or key already taken.
  StudyParticipant add_participant(std::int64_t study, const std::string& label, const std::string& key);
  std::vector<StudyParticipant> participants(std::int64_t study);
  std::optional<StudyParticipant> participant_by_key(const std::string& key);

 protected:
  StudyStore() = default;

 private:
  evaluation::Design study_design(std::int64_t study);  // the design alone (no bank blob)
  // One answer of either kind in its own transaction (save_rating, save_preference).
  template <class Answer>
  AnswerSaved save_answer(std::int64_t study, const Answer& a);
  // Insert unless there; compare when there (the caller holds a transaction).
  AnswerSaved put_answer(std::int64_t study, const evaluation::Rating& r, std::size_t index);
  AnswerSaved put_answer(std::int64_t study, const evaluation::Preference& p, std::size_t index);
};

}  // namespace mien::evolver
