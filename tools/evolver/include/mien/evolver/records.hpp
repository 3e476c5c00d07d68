// mien/evolver/records.hpp — the records a project store keeps and hands back: a run
// (with its RunStatus, the same strings on disk and on the wire, and its RunResult), a
// generation's report and population snapshot, a stored reply, a rated candidate, a
// stored surrogate, a pending bank export, a manual animation, a participant study, and
// the source id of a face sample taken from a run. A record kept as JSON text has its
// one writer and one reader beside it (to_json/from_json); the reply in the making is
// draft.hpp's Draft.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "mien/emotion.hpp"
#include "mien/evolver/evaluation.hpp"
#include "mien/evolver/genome.hpp"
#include "mien/evolver/rater.hpp"
#include "mien/evolver/surrogate.hpp"

namespace mien::evolver {

// Where a run is: going on, or how it ended. Stored and sent as to_string()'s words.
enum class RunStatus { Running, Converged, Aborted, Limit, Failed };

// "running", "converged", "aborted", "limit", "failed".
const char* to_string(RunStatus s);
// The inverse of to_string; false (and `out` untouched) for any other word.
bool parse_run_status(std::string_view text, RunStatus& out);
std::ostream& operator<<(std::ostream& os, RunStatus s);  // to_string(s), for test output

// The source id of a face sample taken from a run: "run:<run>/g<generation>/<candidate>/k<key>".
std::string run_sample_source(const std::string& run_id, int generation, const std::string& candidate, int key);

struct StoredSurrogate {
  std::int64_t id = 0;
  Surrogate net;
  nlohmann::json report;
};

struct RatedCandidate {
  int generation = 0;
  std::string id;
  int rating = 0;
  float surrogate = 0;
  std::vector<std::vector<float>> keyframes;
};

struct GenerationReport {
  int generation = 0;
  int best_subjective = 0;      // over this generation's ratings
  double mean_subjective = 0;
  double best_surrogate = 0;    // over the whole population
  double mean_surrogate = 0;
  Decision decision = Decision::Continue;
  bool retrained = false;
  // Diversity of the eight shown: the smallest apex distance between two of them in AU
  // space (apex.hpp, L2 over AU weights) and as a viewer sees it (VisibleMeasure: the
  // largest landmark displacement in face heights; >= kDistinctVisible means no
  // near-duplicates), and how many rated candidates became surrogate samples (`mien`:
  // every rating is training data).
  double min_distance = 0;
  double min_visible = 0;
  int rated_samples = 0;
  // Made from a generation's stored ratings alone (a run still going, or failed): the
  // surrogate's figures, the decision and the diversity are unknown and written null.
  bool ratings_only = false;
  // best_subjective and mean_subjective over `ratings` (0 and 0 when there are none).
  void set_subjective(const std::vector<int>& ratings);
  // The one JSON form of a report: a run's history, the studio's drafts and stats.
  nlohmann::json to_json() const;
  // Its reader (any object; a missing or null figure reads as its default, and a null
  // best_surrogate as ratings_only).
  static GenerationReport from_json(const nlohmann::json& j);
};

// How a run ended, as stored with it (RunStore::finish_run): the figures of its outcome
// (session.hpp's RunOutcome::result()), or, for a run that failed, the error alone.
struct RunResult {
  int generations = 0;                 // generations shown
  int ratings = 0;                     // ratings given
  int satisfaction = 0;                // best rating of the last generation shown
  std::optional<RatedCandidate> best;  // best rated of the last generation
  std::vector<GenerationReport> history;
  std::string error;                   // a failed run: what went wrong ("" otherwise)

  static RunResult failed(std::string error);
  // {"generations", "ratings", "satisfaction", "history", "best"?} or {"error"}.
  nlohmann::json to_json() const;
  // Any stored result (also the older rows that carry "run_id" and "status" too).
  static RunResult from_json(const nlohmann::json& j);
};

struct RunRecord {
  std::string id;
  Emotion emotion = Emotion::Neutral;
  nlohmann::json params;  // RunSettings::to_json() (session.hpp)
  std::string rater;
  RunStatus status = RunStatus::Running;
  std::int64_t surrogate_id = 0;
  std::optional<RunResult> result;  // once the run ended
};

// A bank export promised for a run (the CLI's `run --bank`, ExportStore): the bank's
// absolute path and the export's options (bank_export.hpp's ExportOptions).
struct PendingExport {
  std::string bank;
  int top_k = 1;
  int min_rating = 1;
  double min_distance = 0.05;
  std::string bank_name;

  nlohmann::json to_json() const;
  static PendingExport from_json(const nlohmann::json& j);
};

struct Snapshot {
  int generation = 0;
  std::uint64_t next_id = 1;
  std::vector<Chromosome> members;
  std::vector<Chromosome> archive;  // `mien`: rated members of earlier generations
};

struct StoredReply {
  int generation = 0;
  std::vector<std::string> ids;  // candidate ids in shown order
  RateReply reply;
};

// A hand-made animation (the dissertation's manual baseline), kept in the project.
struct ManualAnimation {
  std::int64_t id = 0;  // 0: not stored yet
  Emotion emotion = Emotion::Neutral;
  std::string name;
  std::vector<std::vector<float>> keyframes;  // [key][control], the project's controls
  std::int64_t created_unix = 0, updated_unix = 0;
  std::string exported;  // bank variant id once exported, else ""
};

// A participant evaluation (evaluation.hpp): its design, drawn from `bank` (a copy of
// the bank's bytes when the study was made, so the study's animations never change).
struct StudyRecord {
  std::int64_t id = 0;  // 0: not stored yet
  std::string name;
  std::uint64_t seed = 1;     // present(design, seed, participant) gives each one's order
  int participants = 8;       // planned
  bool training = false;      // answers may become surrogate training samples (opt-in)
  evaluation::Design design;
  std::vector<std::uint8_t> bank;
  std::int64_t created_unix = 0;
};

// A participant of a study run in the studio: their order is present(design, seed,
// number); `key` is their link's secret (the studio's /take/<key>/ page); `label` is
// the participant id their answers carry, unique in the study.
struct StudyParticipant {
  std::int64_t study = 0;
  int number = 0;
  std::string label;
  std::string key;
  std::int64_t created_unix = 0;
};

}  // namespace mien::evolver
