// mien/studio/studio.hpp — the studio's state behind the HTTP API of docs/studio.md:
// the project store, the one active IGA run (a Session on a worker thread whose rater
// waits for the person at the page), the generation's ratings and samples as they are
// given (stored as a draft before they are acknowledged), retraining, the bank file,
// stats and the manual animations. Every method is thread-safe, takes a parsed JSON
// body, and returns the JSON to answer with or throws ApiError (status + message).
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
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
  // Where `npm ci` installed jsPsych and three.js for Study mode's participant page;
  // empty: the source tree's node_modules.
  std::filesystem::path node_modules;
  // Test seam: given to every run's stop checks (evolver::RunStop), so a test can hold a
  // generation or a resume where it is until it has sent an abort or a request.
  evolver::RunStop::Hook stop_hook;
};

struct Context;
class RunController;

// A thin facade: each operation is answered by one part in src/ (fields.cpp parses the
// bodies, run_controller.cpp the run, bank_view.cpp, stats_view.cpp and editor.cpp the
// rest, rig_choice.cpp the rigs); docs/studio.md, "Code layout".
class Studio {
 public:
  // Takes the project's writer lock (evolver::ProjectLock: a second Studio or `run` on the
  // project throws evolver::ProjectBusy naming the holder; it is released when the Studio
  // goes away or its process dies), opens the project and the rigs (throws
  // evolver::StoreError / rig::RigError / std::runtime_error naming the file) and starts resuming the project's active studio
  // run on the run's worker thread: the state says busy "resuming" until its generation
  // is on show, and every request is answered meanwhile.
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

  // Study mode (study_view.cpp; docs/studio.md): the designer's side ...
  nlohmann::json studies();
  nlohmann::json study_create(const nlohmann::json& body);
  nlohmann::json study_participant(const nlohmann::json& body);
  nlohmann::json study_report(std::int64_t study);
  struct AnswersFile {
    std::string filename;  // evolver::answers_csv_filename: "mien-study-<name>-answers.csv"
    std::string csv;
  };
  AnswersFile study_answers_csv(std::int64_t study);
  // ... and a participant's, by their link's key (ApiError 404 for an unknown key).
  nlohmann::json take_study(const std::string& key);
  nlohmann::json take_answer(const std::string& key, const nlohmann::json& body);
  std::vector<std::uint8_t> take_face(const std::string& key);
  std::optional<std::string> take_file(const std::string& key, const std::string& path);

 private:
  nlohmann::json state_locked();   // Context::mu held

  std::unique_ptr<Context> ctx_;          // the options, mu, store and rigs
  std::unique_ptr<RunController> run_;    // the active run (destroyed first)
};

}  // namespace mien::studio
