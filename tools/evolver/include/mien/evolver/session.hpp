// mien/evolver/session.hpp — one IGA run end to end (the dissertation's Table 3):
// score the population with the surrogate, show the n_s best to the rater, record the
// reply, add face samples and retrain when asked, stop on satisfied / abort / the
// generation limit, otherwise breed the next generation. With a project store every
// generation and every reply is committed as it happens, and an interrupted run is
// resumed from the store (continuing exactly as it would have).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mien/evolver/params.hpp"
#include "mien/evolver/population.hpp"
#include "mien/evolver/strategy.hpp"
#include "mien/evolver/rater.hpp"
#include "mien/evolver/samples.hpp"
#include "mien/evolver/stop.hpp"
#include "mien/evolver/store.hpp"
#include "mien/evolver/surrogate.hpp"

namespace mien::evolver {

struct RunSettings {
  GaParams ga;
  std::vector<std::string> controls;   // empty: the default 39
  TrainOptions train;                  // for retraining mid-run
  float fps = 24.0f;
  int frames_per_key = 4;
  int hold_frames = 8;
  std::vector<StartFace> start;        // `mien`: bank variants and samples to start around
  nlohmann::json to_json() const;      // ga params + controls + train + timing + start
  static RunSettings from_json(const nlohmann::json& j);
};

struct RunOutcome {
  std::string run_id;                  // "" without a store
  RunStatus status = RunStatus::Running;  // at the end: Converged, Aborted or Limit
  int generations = 0;                 // generations shown
  int ratings = 0;                     // ratings given
  int satisfaction = 0;                // best rating of the last generation shown
  std::optional<RatedCandidate> best;  // best rated of the last generation
  std::vector<RatedCandidate> rated;   // every rated candidate of the run, in order
  std::vector<GenerationReport> history;
  RunResult result() const;            // as stored (RunStore::finish_run)
  nlohmann::json to_json() const;      // the summary: run_id, status and result().to_json()
  // A finished run as stored: its result and every rated candidate.
  static RunOutcome from_stored(const RunRecord& run, std::vector<RatedCandidate> rated);
};

using ProgressFn = std::function<void(const GenerationReport&)>;

class Session {
 public:
  // A new run. `surrogate` may be invalid when settings.ga.use_surrogate is false.
  // `samples` are the emotion's face samples (for retraining); with a store they are
  // read from it instead when empty.
  Session(RunSettings settings, Rater& rater, Store* store, Surrogate surrogate,
          std::int64_t surrogate_id, std::vector<FaceSample> samples = {});
  // Continues run `run_id` from the store (its last saved generation and reply).
  // Throws StoreError when the run is unknown or already finished, Stopped when `stop`
  // was requested while the stored population was read and restored.
  static Session resume(Store& store, const std::string& run_id, Rater& rater, const RunStop& stop = {});

  // Runs to the end. A RaterError (or any other failure) propagates after the run so
  // far is saved (the run stays "running" and can be resumed). So does Stopped when
  // `stop` is requested (from any thread): checked between the steps of a generation
  // and every kStopStride members inside scoring, storing, choosing the shown and
  // breeding, so even a generation of 100,000 members stops within a fraction of a
  // second; the generation being made is not stored and resume makes it again.
  RunOutcome run(const ProgressFn& progress = {}, const RunStop& stop = {});

  // After run() stopped (Stopped, or a failure): ends the stored run "aborted", as an
  // abort reply would have, keeping every rating given; returns its outcome (the best
  // is the last rated generation's). The studio's abort while a generation is made.
  RunOutcome end_aborted();
  // The same for a stored run that is still "running", without restoring it (an abort
  // while the run was being resumed).
  static RunOutcome end_aborted(Store& store, const std::string& run_id);

  const std::string& run_id() const { return run_id_; }
  const RunSettings& settings() const { return settings_; }

 private:
  Session(RunSettings settings, Rater& rater, Store* store);
  void add_rated_samples(const RateRequest& req, RateReply& reply);
  static RunOutcome stored_outcome(Store& store, const std::string& run_id, int before);
  RunSettings settings_;
  Rater* rater_;
  Store* store_;
  Surrogate surrogate_;
  std::int64_t surrogate_id_ = 0;
  std::vector<FaceSample> samples_;
  std::unique_ptr<RunPopulation> pop_;
  std::string run_id_;
  int rated_samples_ = 0;        // samples add_rated_samples made of the last reply
  bool resumed_ = false;        // the current generation's snapshot is already stored
  RunOutcome outcome_;
};

}  // namespace mien::evolver
