// mien/studio/studio.hpp — the studio's state behind the HTTP API of docs/studio.md:
// the project store, the one active IGA run (a Session on a worker thread whose rater
// waits for the person at the page), the generation's ratings and samples as they are
// given (stored as a draft before they are acknowledged), retraining, the bank file,
// stats and the manual animations. Every method is thread-safe, takes a parsed JSON
// body, and returns the JSON to answer with or throws ApiError (status + message).
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "mien/evolver/rater.hpp"
#include "mien/evolver/session.hpp"
#include "mien/evolver/store.hpp"
#include "mien/studio/frames.hpp"

namespace mien::studio {

// An answer other than 200: `status` is the HTTP status, what() the message shown.
struct ApiError : std::runtime_error {
  ApiError(int status, const std::string& message) : std::runtime_error(message), status(status) {}
  int status;
};

struct RigChoice {
  std::string name;              // shown in the page ("default head", a file name)
  std::filesystem::path path;    // empty: the bundled default head (made in memory)
};

struct StudioOptions {
  std::filesystem::path project;   // the project database (created if missing)
  std::filesystem::path bank;      // the bank file satisfied runs and exports go to
  std::vector<RigChoice> rigs;     // empty: the default head only; first = initial
};

class StudioRater;

class Studio {
 public:
  // Opens the project and the rigs (throws evolver::StoreError / rig::RigError /
  // std::runtime_error naming the file) and resumes the project's active studio run.
  explicit Studio(StudioOptions options);
  ~Studio();
  Studio(const Studio&) = delete;
  Studio& operator=(const Studio&) = delete;

  // Wakes every waiter; the active run stops where it is (stored) and resumes when
  // a Studio opens the project again. Called by the server on Ctrl-C.
  void shutdown();

  nlohmann::json state();
  // Waits up to `max` for a state newer than `since` (long poll), then answers state().
  nlohmann::json wait_state(std::uint64_t since, std::chrono::milliseconds max);

  nlohmann::json start_run(const nlohmann::json& body);
  nlohmann::json rate(const nlohmann::json& body);
  nlohmann::json add_sample(const nlohmann::json& body);
  nlohmann::json remove_sample(const nlohmann::json& body);
  nlohmann::json retrain();
  nlohmann::json next();
  nlohmann::json satisfied(const nlohmann::json& body);
  nlohmann::json abort();
  nlohmann::json choose_rig(const nlohmann::json& body);
  std::vector<std::uint8_t> rig_glb();

  nlohmann::json bank();
  nlohmann::json bank_delete(const nlohmann::json& body);
  std::vector<std::uint8_t> bank_file();
  nlohmann::json stats();

  nlohmann::json manual();
  nlohmann::json manual_save(const nlohmann::json& body);
  nlohmann::json manual_delete(const nlohmann::json& body);
  nlohmann::json manual_export(const nlohmann::json& body);
  nlohmann::json preview(const nlohmann::json& body);

 private:
  friend class StudioRater;
  struct Rig {
    RigChoice choice;
    std::vector<std::string> targets;
    nlohmann::json eyes;   // eyeballs the page adds (mien::rig::find_eyes, once at set-up)
  };
  struct Shown {                       // the generation on show
    evolver::RateRequest request;
    nlohmann::json candidates_json;    // keyframes + frames + keys on the current rig
  };

  // --- everything below is guarded by mu_
  nlohmann::json state_locked();
  nlohmann::json run_json_locked();
  nlohmann::json draft_locked() const;          // ratings/samples/surrogate of the generation
  void save_draft_locked(const nlohmann::json& d);
  void changed_locked();                        // version++ and wake waiters
  const Shown& require_shown_locked(const char* action) const;
  int candidate_index_locked(const nlohmann::json& body) const;
  // The shown candidate and keyframe a sample request names (400/404/409 otherwise).
  std::pair<const evolver::Candidate*, long long> sample_ref_locked(const nlohmann::json& body, const char* action) const;
  void build_candidates_locked();
  evolver::RateReply reply_locked(evolver::Decision d, bool require_all);
  nlohmann::json submit(evolver::Decision d, bool require_all, std::unique_lock<std::mutex>& lk);
  void start_worker_locked(std::unique_ptr<evolver::Session> s, std::unique_ptr<evolver::Store> st,
                           std::unique_ptr<StudioRater> r);
  void worker(evolver::Session* s);
  void refresh_surrogate_info_locked();        // surrogate_info_ from the run's stored surrogate
  // Adds a converged run's best (and `also`) to the bank; {"added": ids} or with "error".
  nlohmann::json export_locked(const evolver::RunSettings& settings, const evolver::RunOutcome& out,
                               const std::vector<std::string>& also, bool retry);
  evolver::RateReply wait_reply(const evolver::RateRequest& req);  // on the worker thread
  RigFrames rig_frames_locked(const std::vector<std::string>& controls) const;
  Timing run_timing_locked() const;
  void join_threads();

  StudioOptions options_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::mutex bank_mu_;                // one read-modify-write of the bank file at a time
  std::uint64_t version_ = 1;
  bool stopping_ = false;
  evolver::Store store_;              // the server side's connection
  std::vector<Rig> rigs_;
  std::size_t rig_ = 0;
  std::vector<std::uint8_t> default_glb_;

  // the active run
  bool active_ = false;
  std::string run_id_;
  evolver::RunSettings settings_;
  std::optional<Shown> shown_;
  nlohmann::json draft_;              // of shown_'s generation
  std::optional<evolver::RateReply> reply_;
  bool breeding_ = false;             // a reply is given; the next generation is coming
  bool training_ = false;             // the surrogate is retraining
  int train_epoch_ = 0, train_max_ = 0;
  std::string error_;
  nlohmann::json last_result_;
  nlohmann::json surrogate_info_;     // the run's current surrogate (id, tpr, fpr, auc)
  std::uint64_t generation_serial_ = 0;  // grows with every generation shown or run end
  std::unique_ptr<evolver::Store> run_store_;   // the worker's connection
  std::unique_ptr<StudioRater> rater_;
  std::unique_ptr<evolver::Session> session_;
  std::thread worker_;
  std::thread trainer_;
};

}  // namespace mien::studio
