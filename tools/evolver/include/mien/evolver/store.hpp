// mien/evolver/store.hpp — the project store: one SQLite database per project
// holding the positive/negative face samples of each emotion with their source, the
// trained surrogates, and every run with its generations (population snapshots),
// shown candidates, ratings and decisions (the record types: records.hpp). WAL journal, synchronous=FULL, and one
// transaction per rater reply: a reply is durable before the run goes on, so killing
// the process at any moment loses nothing acknowledged and a run can be resumed.
// Schema: docs/evolver.md, "Project store".
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mien/emotion.hpp"
#include "mien/evolver/evaluation.hpp"
#include "mien/evolver/records.hpp"
#include "mien/evolver/samples.hpp"
#include "mien/evolver/stop.hpp"
#include "mien/evolver/surrogate.hpp"

struct sqlite3;

namespace mien::evolver {

// A store operation failed; what() names the database file and the fault.
struct StoreError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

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

// What Store::add_answers stored and skipped (identical answers already there).
struct AnswersAdded {
  std::size_t ratings_added = 0, ratings_skipped = 0;
  std::size_t preferences_added = 0, preferences_skipped = 0;
};

class Store {
 public:
  // Opens (creating if needed) the project database. Throws StoreError.
  explicit Store(const std::filesystem::path& path);
  ~Store();
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;

  const std::filesystem::path& path() const { return path_; }

  // --- face samples
  // Inserts the synthetic starter set for `e` unless the emotion already has one.
  // Returns the number inserted.
  int ensure_starter(Emotion e, const std::vector<std::string>& controls, const StarterOptions& opt = {});
  std::vector<FaceSample> samples(Emotion e);
  void add_sample(Emotion e, const FaceSample& s);

  // --- surrogates
  std::int64_t save_surrogate(Emotion e, const Surrogate& net, const nlohmann::json& report);
  std::optional<StoredSurrogate> latest_surrogate(Emotion e);
  std::optional<StoredSurrogate> surrogate(std::int64_t id);

  // --- runs
  std::string create_run(Emotion e, const nlohmann::json& params, const std::string& rater,
                         std::int64_t surrogate_id);
  std::optional<RunRecord> run(const std::string& id);
  std::vector<RunRecord> runs();
  void set_run_surrogate(const std::string& run_id, std::int64_t surrogate_id);
  void finish_run(const std::string& run_id, RunStatus status, const nlohmann::json& result);

  // The population of generation `s.generation`, before it is shown. Both check `stop`
  // every kStopStride members (Stopped: nothing of the generation is stored or returned).
  void save_generation(const std::string& run_id, const Snapshot& s, const RunStop& stop = {});
  std::optional<Snapshot> last_generation(const std::string& run_id, const RunStop& stop = {});

  // One rater reply, durably, in one transaction: the shown candidates (with their
  // keyframes and surrogate scores), their ratings, the decision and the face samples
  // the rater added (resolved to faces, with their source).
  void save_reply(const std::string& run_id, Emotion e, int generation,
                  const std::vector<Candidate>& shown, const std::vector<float>& surrogate,
                  const RateReply& reply);
  std::optional<StoredReply> reply(const std::string& run_id, int generation);
  std::vector<RatedCandidate> rated(const std::string& run_id);
  int rating_count(const std::string& run_id);

  // --- a reply in the making: an interactive rater's ratings and samples of the
  // generation on show, stored as they are given so a restart loses none of them.
  void save_draft(const std::string& run_id, int generation, const nlohmann::json& state);
  std::optional<nlohmann::json> draft(const std::string& run_id, int generation);

  // --- a bank export promised for a run (the CLI's `run --bank`): recorded before the
  // run can converge and cleared once the bank is written, so `run --resume` can finish
  // an export a kill interrupted. `spec` is the caller's (bank path and options).
  void set_pending_export(const std::string& run_id, const nlohmann::json& spec);
  std::optional<nlohmann::json> pending_export(const std::string& run_id);
  void clear_pending_export(const std::string& run_id);

  // --- project settings (key/value text, e.g. the studio's chosen rig)
  void set_setting(const std::string& key, const std::string& value);
  std::optional<std::string> setting(const std::string& key);

  // --- manual animations
  // Inserts (id 0) or updates the animation; returns its id. Throws StoreError when an
  // update names an id the project does not have.
  std::int64_t save_manual(const ManualAnimation& a);
  std::vector<ManualAnimation> manual_animations();
  std::optional<ManualAnimation> manual_animation(std::int64_t id);
  bool delete_manual(std::int64_t id);
  void set_manual_exported(std::int64_t id, const std::string& bank_id);

  // --- participant evaluations (evaluation.hpp; store_studies.cpp). A study keeps a copy
  // of the bank it was drawn from, so later edits of the bank change nothing in it.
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

 private:
  void exec(const char* sql);
  evaluation::Design study_design(std::int64_t study);  // the design alone (no bank blob)
  // Insert unless there; compare when there (the caller holds a transaction).
  AnswerSaved put_rating(std::int64_t study, const evaluation::Rating& r, std::size_t index);
  AnswerSaved put_preference(std::int64_t study, const evaluation::Preference& p, std::size_t index);
  std::filesystem::path path_;
  sqlite3* db_ = nullptr;
};

}  // namespace mien::evolver
