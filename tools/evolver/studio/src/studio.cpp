// studio.cpp — the Studio facade (see studio.hpp, docs/studio.md): opens the context and
// the run controller, composes the state, and hands each operation to its part with
// the locks it needs.
#include "mien/studio/studio.hpp"

#include <algorithm>
#include <cmath>

#include "context.hpp"
#include "fields.hpp"
#include "mien/evolver/controls.hpp"
#include "mien/facs.hpp"
#include "rig_choice.hpp"
#include "run_controller.hpp"
#include "views.hpp"

namespace mien::studio {

using evolver::Decision;
using nlohmann::json;

namespace {

// FACS's name of each control ("AU12" -> "lip corner puller"); a control the FACS
// table does not know is left out.
json facs_names(const std::vector<std::string>& controls) {
  json out = json::object();
  for (const auto& c : controls) {
    const int i = facs::default_control_index(c);
    if (i >= 0) out[c] = std::string(facs::kDefaultControls[static_cast<std::size_t>(i)].facs_name);
  }
  return out;
}

// The dissertation's recommendation (chapter 5): let the user choose which AUs evolve,
// the same set every run; here the emotion's Table-5 target AUs, with head and eye
// turns locked (they read as glances, not as the emotion).
json recommended() {
  const auto& controls = evolver::default_controls();
  json out = json::object();
  for (Emotion e : kBasicEmotions) {
    json evolve = json::array();
    for (int i : evolver::target_indices(controls, e)) evolve.push_back(controls[static_cast<std::size_t>(i)]);
    out[std::string(name_of(e))] = {{"evolve", evolve},
                                    {"lock", json::array({"AU51", "AU52", "AU61", "AU62", "AU63", "AU64"})}};
  }
  return out;
}

// The parts of the state that never change: computed once, not on every poll.
const json& fixed_state() {
  static const json fixed = [] {
    std::vector<std::string> names;
    for (Emotion e : kBasicEmotions) names.emplace_back(name_of(e));
    std::sort(names.begin(), names.end());
    json strategies = json::object();
    for (auto st : {evolver::Strategy::Mien, evolver::Strategy::Seed})
      strategies[evolver::to_string(st)] = {{"population", default_population(st)}};
    return json{{"controls", evolver::default_controls()},
                {"facs_names", facs_names(evolver::default_controls())},
                {"emotions", names},
                {"defaults", studio_defaults().to_json()},
                {"strategies", strategies},
                {"recommended", recommended()}};
  }();
  return fixed;
}

}  // namespace

// ---------------------------------------------------------------- set-up and shutdown

Studio::Studio(StudioOptions options) : ctx_(std::make_unique<Context>(std::move(options))) {
  load_rigs(*ctx_);
  run_ = std::make_unique<RunController>(*ctx_);
  run_->open();
}

Studio::~Studio() { shutdown(); }

void Studio::shutdown() {
  {
    std::lock_guard lk(ctx_->mu);
    ctx_->stopping = true;
    run_->request_stop_locked();
    ctx_->cv.notify_all();
  }
  run_->join_threads();
}

// ---------------------------------------------------------------- the state

json Studio::state_locked() {
  const auto& c = *ctx_;
  json rigs = json::array();
  for (const auto& r : c.rigs) rigs.push_back(r.choice.name);
  json s{{"version", c.version},
         {"project", std::filesystem::absolute(c.options.project).string()},
         {"bank", std::filesystem::absolute(c.options.bank).string()},
         {"rig", c.rig_locked().choice.name},
         {"rigs", rigs},
         {"targets", c.rig_locked().targets},
         {"eyes", c.rig_locked().eyes}};
  for (const char* k : {"controls", "facs_names", "emotions", "defaults", "strategies", "recommended"})
    s[k] = fixed_state()[k];
  run_->state_locked(s);
  return s;
}

json Studio::state() {
  std::lock_guard lk(ctx_->mu);
  return state_locked();
}

json Studio::wait_state(std::uint64_t since, std::chrono::milliseconds max) {
  std::unique_lock lk(ctx_->mu);
  ctx_->cv.wait_for(lk, max, [&] { return ctx_->version > since || ctx_->stopping; });
  return state_locked();
}

// ---------------------------------------------------------------- the run (run_controller.cpp)

json Studio::start_run(const json& body) {
  require_object(body);
  check_run_keys(body);
  std::unique_lock lk(ctx_->mu);
  run_->start_locked(body, lk);
  return state_locked();
}

json Studio::rate(const json& body) {
  require_object(body);
  std::lock_guard lk(ctx_->mu);
  run_->rate_locked(body);
  return state_locked();
}

json Studio::add_sample(const json& body) {
  std::lock_guard lk(ctx_->mu);
  run_->add_sample_locked(body);
  return state_locked();
}

json Studio::remove_sample(const json& body) {
  std::lock_guard lk(ctx_->mu);
  run_->remove_sample_locked(body);
  return state_locked();
}

json Studio::retrain() {
  std::lock_guard lk(ctx_->mu);
  run_->retrain_locked();
  return state_locked();
}

namespace {
json with_next_ms(json state, double ms) {
  state["next_ms"] = std::round(ms * 10) / 10;
  return state;
}
}  // namespace

json Studio::next() {
  std::unique_lock lk(ctx_->mu);
  const double ms = run_->submit_locked(Decision::Continue, lk);
  return with_next_ms(state_locked(), ms);
}

json Studio::satisfied(const json& body) {
  require_object(body);
  std::unique_lock lk(ctx_->mu);
  const double ms = run_->satisfied_locked(body, lk);
  return with_next_ms(state_locked(), ms);
}

json Studio::abort() {
  std::unique_lock lk(ctx_->mu);
  const double ms = run_->abort_locked(lk);
  return with_next_ms(state_locked(), ms);
}

// ---------------------------------------------------------------- rigs (rig_choice.cpp)

json Studio::choose_rig(const json& body) {
  require_object(body);
  std::lock_guard lk(ctx_->mu);
  select_rig_locked(*ctx_, string_field(body, "name"));
  run_->rig_changed_locked();
  ctx_->changed_locked();
  return state_locked();
}

std::vector<std::uint8_t> Studio::rig_glb() {
  std::lock_guard lk(ctx_->mu);
  return rig_glb_locked(*ctx_);
}

// ---------------------------------------------------------------- views (views.hpp)

json Studio::bank() { return bank_view(*ctx_); }
json Studio::bank_delete(const json& body) { return studio::bank_delete(*ctx_, body); }
std::vector<std::uint8_t> Studio::bank_file() { return studio::bank_file(*ctx_); }

json Studio::stats() {
  std::lock_guard lk(ctx_->mu);
  return stats_view_locked(*ctx_);
}

json Studio::manual() { return manual_list(*ctx_); }
json Studio::manual_save(const json& body) { return studio::manual_save(*ctx_, body); }
json Studio::manual_delete(const json& body) { return studio::manual_delete(*ctx_, body); }
json Studio::manual_export(const json& body) { return studio::manual_export(*ctx_, body); }
json Studio::preview(const json& body) { return studio::preview(*ctx_, body); }

json Studio::studies() { return studies_view(*ctx_); }
json Studio::study_create(const json& body) { return studio::study_create(*ctx_, body); }
json Studio::study_participant(const json& body) { return studio::study_participant(*ctx_, body); }
json Studio::study_report(std::int64_t study) { return studio::study_report(*ctx_, study); }
Studio::AnswersFile Studio::study_answers_csv(std::int64_t study) { return studio::study_answers_csv(*ctx_, study); }
json Studio::take_study(const std::string& key) { return studio::take_study(*ctx_, key); }
json Studio::take_answer(const std::string& key, const json& body) { return studio::take_answer(*ctx_, key, body); }
std::vector<std::uint8_t> Studio::take_face(const std::string& key) { return studio::take_face(*ctx_, key); }
std::optional<std::string> Studio::take_file(const std::string& key, const std::string& path) {
  return studio::take_file(*ctx_, key, path);
}

}  // namespace mien::studio
