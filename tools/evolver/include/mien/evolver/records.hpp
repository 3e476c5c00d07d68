// mien/evolver/records.hpp — the records a project store keeps and hands back: a run
// (with its RunStatus, the same strings on disk and on the wire), a generation's
// population snapshot, a stored reply, a rated candidate, a stored surrogate, a manual
// animation, a participant study, and the source id of a face sample taken from a run.
#pragma once

#include <cstdint>
#include <iosfwd>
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

struct RunRecord {
  std::string id;
  Emotion emotion = Emotion::Neutral;
  nlohmann::json params;  // GaParams::to_json() plus "controls", "train"
  std::string rater;
  RunStatus status = RunStatus::Running;
  std::int64_t surrogate_id = 0;
  nlohmann::json result;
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

struct RatedCandidate {
  int generation = 0;
  std::string id;
  int rating = 0;
  float surrogate = 0;
  std::vector<std::vector<float>> keyframes;
};

}  // namespace mien::evolver
