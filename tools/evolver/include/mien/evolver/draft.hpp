// mien/evolver/draft.hpp — the reply in the making for the generation on show (struct
// Draft; the studio's interactive rater keeps one): the ratings and face samples given
// so far, a surrogate retrained meanwhile, the extra picks of a satisfied reply and its
// bank export, and the generation's report once the reply is in. Stored in the project
// (DraftStore, store_drafts.hpp) before any answer shows it; to_json/from_json are its
// only JSON form (the drafts table's text), so the keys below are read nowhere else.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mien/evolver/records.hpp"

namespace mien::evolver {

// A stored surrogate as the page shows it: "id", "tpr", "fpr", "auc", "samples".
struct SurrogateSummary {
  std::int64_t id = 0;
  double tpr = 0, fpr = 0, auc = 0;
  int samples = 0;  // trained and held-out samples together
  static SurrogateSummary of(const StoredSurrogate& s);
  nlohmann::json to_json() const;
  static SurrogateSummary from_json(const nlohmann::json& j);
};

// A keyframe of a shown candidate given as a face sample: {"id", "key", "positive"}.
struct DraftSample {
  std::string id;
  int key = 0;
  bool positive = true;
};

// A satisfied run's bank write: {"pending": true} until it is done, then {"added": ids}
// and, when the bank was not written, "error".
struct DraftExport {
  bool pending = false;
  std::vector<std::string> added;
  std::string error;  // "" when the bank was written
  nlohmann::json to_json() const;
  static DraftExport from_json(const nlohmann::json& j);
};

struct Draft {
  std::map<std::string, int> ratings;         // "ratings": candidate id -> 1..10
  std::vector<DraftSample> samples;           // "samples", in the order given
  std::optional<SurrogateSummary> surrogate;  // "surrogate": retrained while on show
  std::optional<GenerationReport> report;     // "report": once the reply is in
  std::vector<std::string> also;              // "also": a satisfied reply's extra picks
  std::optional<DraftExport> exported;        // "export"

  // Drops the samples naming keyframe `key` of candidate `id`; false when there was none.
  bool remove_sample(const std::string& id, int key);

  nlohmann::json to_json() const;
  // Any stored draft (a non-object or a missing key reads as empty).
  static Draft from_json(const nlohmann::json& j);
};

}  // namespace mien::evolver
