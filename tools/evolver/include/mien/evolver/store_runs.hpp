// mien/evolver/store_runs.hpp — the project store's runs (store_runs.cpp; tables `runs`,
// `generations`, `candidates`, `ratings`, `decisions`, and the `samples` a reply adds):
// each run with its result (RunResult), every generation's population before it is
// shown, and every rater reply.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mien/emotion.hpp"
#include "mien/evolver/records.hpp"
#include "mien/evolver/stop.hpp"
#include "mien/evolver/store_base.hpp"

namespace mien::evolver {

class RunStore : public virtual StoreBase {
 public:
  std::string create_run(Emotion e, const nlohmann::json& params, const std::string& rater,
                         std::int64_t surrogate_id);
  std::optional<RunRecord> run(const std::string& id);
  std::vector<RunRecord> runs();
  void set_run_surrogate(const std::string& run_id, std::int64_t surrogate_id);
  void finish_run(const std::string& run_id, RunStatus status, const RunResult& result);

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

 protected:
  RunStore() = default;
};

}  // namespace mien::evolver
