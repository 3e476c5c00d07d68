// run_controller.hpp — the studio's one active IGA run: a Session on a worker thread
// whose rater (StudioRater) waits in wait_reply() for the person at the page, the
// generation on show with its Draft (stored before any answer shows it), retraining on
// a trainer thread, and a satisfied run's bank export. Methods named *_locked expect
// ctx.mu held; each action refuses with ApiError (400/404/409) before it changes anything.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <stop_token>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "context.hpp"
#include "mien/evolver/draft.hpp"
#include "mien/evolver/rater.hpp"
#include "mien/evolver/session.hpp"

namespace mien::studio {

using evolver::Draft;
using evolver::DraftExport;
using evolver::DraftSample;
using evolver::SurrogateSummary;

class StudioRater;

// The phase of the studio's run (one at a time). Each move between phases is made by
// RunController::enter_locked, which refuses any move not listed there. Retraining is
// not a phase: the surrogate may retrain while a generation is on show.
enum class RunPhase {
  Idle,      // no run is active
  Resuming,  // the worker is restoring the project's active run from the store
  Breeding,  // a run is active and its next generation is being made
  Showing,   // a generation is on show, waiting for the person's reply
  Aborting,  // abort asked while a generation was being made or restored: stop_ requested
};
const char* to_string(RunPhase p);

// What the page's "last_result" shows of the run that ended last (one writer: of(); one
// reader: the page, through to_json()).
struct RunResult {
  std::string run_id;
  evolver::RunStatus status = evolver::RunStatus::Failed;
  int generations = 0;
  int satisfaction = 0;
  std::vector<std::string> added;  // bank ids a converged run added
  std::string error;               // why the bank was not written, or empty
  static RunResult of(const evolver::RunOutcome& out);
  nlohmann::json to_json() const;  // {"run_id", "status", "generations", "satisfaction", "added"[, "error"]}
};

class RunController {
 public:
  explicit RunController(Context& ctx);
  ~RunController();
  RunController(const RunController&) = delete;
  RunController& operator=(const RunController&) = delete;

  // At set-up, before any handler runs: finishes bank exports a crash interrupted, then
  // starts resuming the project's most recent active studio run on the worker thread
  // (busy "resuming" until its generation is on show; one that cannot go on is marked
  // failed) and returns at once.
  void open();
  // With ctx.mu held, on shutdown: asks the run's generation to stop where it is.
  void request_stop_locked() { stop_.request_stop(); }
  // After ctx.stopping is set and waiters are woken: joins the worker and the trainer.
  void join_threads();

  // The run's part of the state: "busy", "training", "error", "last_result", "run".
  void state_locked(nlohmann::json& out) const;

  // POST /api/run (keys checked by check_run_keys): starts a run and waits until its
  // first generation is on show.
  void start_locked(const nlohmann::json& body, std::unique_lock<std::mutex>& lk);
  void rate_locked(const nlohmann::json& body);
  void add_sample_locked(const nlohmann::json& body);
  void remove_sample_locked(const nlohmann::json& body);
  void retrain_locked();
  // Hands the run the reply (continue, or abort without requiring every rating) and
  // waits until the next generation is on show or the run has ended; the wait in ms.
  double submit_locked(evolver::Decision d, std::unique_lock<std::mutex>& lk);
  // POST /api/abort. A generation on show: an abort reply, as submit_locked. One being
  // bred, stored or resumed: its stop is requested and the run ends "aborted" where it
  // is (within a fraction of a second); waits until it has ended.
  double abort_locked(std::unique_lock<std::mutex>& lk);
  // Satisfied, with the extra picks of body["also"]: stored (pending export), then submitted.
  double satisfied_locked(const nlohmann::json& body, std::unique_lock<std::mutex>& lk);
  // The rig on show changed: the candidates' frames are remade for it.
  void rig_changed_locked();

  // On the worker thread (StudioRater::rate): shows `req` and waits for the reply.
  evolver::RateReply wait_reply(const evolver::RateRequest& req);

 private:
  struct Shown {  // the generation on show
    evolver::RateRequest request;
    nlohmann::json candidates_json;  // keyframes + frames + keys on the current rig
    // Per shown candidate, what predicts the designer's rating (shown next to the face):
    // {"surrogate_rank", "population"} and, for `mien`, {"predicted", "predicted_sd"}.
    std::vector<nlohmann::json> figures;
  };

  nlohmann::json run_json_locked() const;
  const Shown& require_shown_locked(const char* action) const;
  // The shown candidate `body` names by "id" (404 otherwise).
  const evolver::Candidate& candidate_locked(const nlohmann::json& body) const;
  // The shown candidate and keyframe a sample request names (400/404/409 otherwise).
  std::pair<const evolver::Candidate*, int> sample_ref_locked(const nlohmann::json& body, const char* action) const;
  void save_draft_locked(Draft d);
  void build_candidates_locked();
  // The figures of shown_'s candidates from the generation's stored population (once per
  // generation shown; see Shown::figures).
  void compute_figures_locked();
  evolver::RateReply reply_locked(evolver::Decision d, bool require_all) const;
  void start_worker_locked(std::unique_ptr<evolver::Session> s, std::unique_ptr<evolver::Store> st,
                           std::unique_ptr<StudioRater> r, const std::string& resume = {});
  // The run's thread: resumes run `resume` first when `s` is null, then runs it.
  void worker(evolver::Session* s, const std::string& resume);
  // The worker's two parts: restores run `resume` (null: the run has ended, or the studio
  // stops), then runs the session to its end and exports a converged run.
  evolver::Session* restore_on_worker(const std::string& resume, const evolver::RunStop& stop);
  void run_on_worker(evolver::Session& s, const evolver::RunStop& stop);
  // Closes a run that cannot go on as failed (unless the studio is stopping) and says why.
  void failed_locked(const std::string& run_id, const std::string& why, const std::string& what);
  // Moves to phase `to`; a move not allowed from the current phase is a bug (logic_error).
  void enter_locked(RunPhase to);
  // The run has ended (result: last_result; none after a failure or a stop).
  void ended_locked(std::optional<RunResult> result);
  void refresh_surrogate_info_locked();  // surrogate_info_ from the run's stored surrogate
  // Adds a converged run's best (and `also`) to the bank; takes ctx.bank_mu.
  DraftExport export_run(const evolver::RunSettings& settings, const evolver::RunOutcome& out,
                         const std::vector<std::string>& also, bool retry);

  Context& ctx_;
  // --- guarded by ctx_.mu
  RunPhase phase_ = RunPhase::Idle;
  std::string run_id_;
  evolver::RunSettings settings_;
  std::optional<Shown> shown_;
  Draft draft_;  // of shown_'s generation
  std::optional<evolver::RateReply> reply_;
  std::stop_source stop_;  // the run's stop (abort while breeding/resuming, shutdown)
  bool training_ = false;  // the surrogate is retraining
  int train_epoch_ = 0, train_max_ = 0;
  std::string error_;
  std::optional<RunResult> last_result_;
  std::optional<SurrogateSummary> surrogate_info_;  // the run's current surrogate
  std::uint64_t generation_serial_ = 0;             // grows with every generation shown or run end
  std::unique_ptr<evolver::Store> run_store_;       // the worker's connection
  std::unique_ptr<StudioRater> rater_;
  std::unique_ptr<evolver::Session> session_;
  std::thread worker_;
  std::thread trainer_;
};

}  // namespace mien::studio
