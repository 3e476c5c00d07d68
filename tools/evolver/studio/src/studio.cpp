// studio.cpp — the studio's state behind the HTTP API (see studio.hpp, docs/studio.md).
//
// Threads: HTTP handlers call the public methods; an active run's Session runs on
// worker_ and blocks in wait_reply() until a handler gives it a reply; retraining runs
// on trainer_. mu_ guards every member and store_ (the handlers' SQLite connection);
// the worker's Session has its own connection (run_store_). A rating, sample or
// retrained surrogate is written to the store (the draft of the generation) before the
// answer that shows it; a reply is written by the Session before the next generation.
#include "mien/studio/studio.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "mien/bank/writer.hpp"
#include "mien/evolver/bank_edit.hpp"
#include "mien/evolver/bank_export.hpp"
#include "mien/evolver/controls.hpp"
#include "mien/evolver/params.hpp"
#include "mien/facs.hpp"
#include "mien/rig/eyes.hpp"
#include "mien/rig/gltf.hpp"
#include "mien/rig/head.hpp"
#include "studio_rater.hpp"

namespace mien::studio {

using nlohmann::json;
using evolver::Decision;

namespace {

constexpr const char* kDefaultRigName = "default head";
constexpr const char* kRigSetting = "studio.rig";
constexpr std::size_t kMaxNameLength = 100;
constexpr long long kMaxGenesPerGeneration = 2'000'000;  // ~312 MB of stored population

[[noreturn]] void bad(const std::string& m) { throw ApiError(400, m); }

void require_object(const json& body) {
  if (!body.is_object()) bad("the body must be a JSON object");
}

std::optional<long long> int_field(const json& body, const char* key, long long lo, long long hi) {
  if (!body.contains(key) || body.at(key).is_null()) return std::nullopt;
  const auto& v = body.at(key);
  if (!v.is_number_integer() && !v.is_number_unsigned())
    bad(std::string(key) + " must be an integer from " + std::to_string(lo) + " to " + std::to_string(hi));
  const long long x = v.is_number_unsigned() ? static_cast<long long>(v.get<unsigned long long>()) : v.get<long long>();
  if (x < lo || x > hi) bad(std::string(key) + " must be from " + std::to_string(lo) + " to " + std::to_string(hi) +
                            ", not " + std::to_string(x));
  return x;
}

std::optional<double> number_field(const json& body, const char* key, double lo, double hi) {
  if (!body.contains(key) || body.at(key).is_null()) return std::nullopt;
  const auto& v = body.at(key);
  if (!v.is_number()) bad(std::string(key) + " must be a number");
  const double x = v.get<double>();
  if (!std::isfinite(x) || x < lo || x > hi)
    bad(std::string(key) + " must be from " + std::to_string(lo) + " to " + std::to_string(hi));
  return x;
}

std::string string_field(const json& body, const char* key) {
  if (!body.contains(key) || !body.at(key).is_string()) bad(std::string(key) + " (a string) is required");
  return body.at(key).get<std::string>();
}

std::vector<std::string> string_list(const json& body, const char* key) {
  std::vector<std::string> out;
  if (!body.contains(key) || body.at(key).is_null()) return out;
  if (!body.at(key).is_array()) bad(std::string(key) + " must be a list of control names");
  for (const auto& v : body.at(key)) {
    if (!v.is_string()) bad(std::string(key) + " must be a list of control names");
    out.push_back(v.get<std::string>());
  }
  return out;
}

// "strategy": "mien" (the studio's default) or "seed"; missing or null: mien.
evolver::Strategy strategy_field(const json& body) {
  if (!body.contains("strategy") || body.at("strategy").is_null()) return evolver::Strategy::Mien;
  const auto& v = body.at("strategy");
  evolver::Strategy s = evolver::Strategy::Mien;
  if (!v.is_string() || !evolver::parse_strategy(v.get<std::string>(), s))
    bad("unknown strategy " + (v.is_string() ? "'" + v.get<std::string>() + "'" : v.dump()) + " (mien or seed)");
  return s;
}

// The population a run of strategy `s` has when the request gives none.
int default_population(evolver::Strategy s) {
  return s == evolver::Strategy::Mien ? evolver::kMienDefaultPopulation : evolver::GaParams{}.population;
}

// The GA's parameters a studio run starts from: the mien strategy, its population.
evolver::GaParams studio_defaults() {
  evolver::GaParams g;
  g.strategy = evolver::Strategy::Mien;
  g.population = default_population(g.strategy);
  return g;
}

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

Emotion emotion_field(const json& body, const char* key) {
  const auto name = string_field(body, key);
  Emotion e = Emotion::Neutral;
  if (!evolver::parse_emotion_name(name, e) || e == Emotion::Neutral)
    bad("unknown emotion '" + name + "' (anger, disgust, fear, happiness, sadness or surprise)");
  return e;
}

// 1..kMaxKeys keyframes of `controls` weights in [0,1].
Keys keys_field(const json& body, std::size_t controls) {
  if (!body.contains("keyframes") || !body.at("keyframes").is_array()) bad("keyframes (a list of keyframes) is required");
  const auto& a = body.at("keyframes");
  if (a.empty() || a.size() > kMaxKeys) bad("an animation has 1 to " + std::to_string(kMaxKeys) + " keyframes");
  Keys keys;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const auto& row = a[k];
    if (!row.is_array() || row.size() != controls)
      bad("keyframe " + std::to_string(k + 1) + " must have " + std::to_string(controls) + " weights");
    std::vector<float> w;
    for (const auto& v : row) {
      if (!v.is_number()) bad("keyframe " + std::to_string(k + 1) + " has a weight that is not a number");
      const double x = v.get<double>();
      if (!std::isfinite(x) || x < 0.0 || x > 1.0) bad("keyframe " + std::to_string(k + 1) + " has a weight outside 0..1");
      w.push_back(static_cast<float>(x));
    }
    keys.push_back(std::move(w));
  }
  return keys;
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
    return json{{"controls", evolver::default_controls()}, {"facs_names", facs_names(evolver::default_controls())},
                {"emotions", names}, {"defaults", studio_defaults().to_json()}, {"strategies", strategies},
                {"recommended", recommended()}};
  }();
  return fixed;
}

json surrogate_summary(const evolver::StoredSurrogate& s) {
  const auto& r = s.report;
  return {{"id", s.id}, {"tpr", r.value("tpr", 0.0)}, {"fpr", r.value("fpr", 0.0)}, {"auc", r.value("auc", 0.0)},
          {"samples", r.value("train_samples", 0) + r.value("test_samples", 0)}};
}

json keys_json(const Keys& keys) {
  json a = json::array();
  for (const auto& k : keys) {
    json row = json::array();
    for (float v : k) row.push_back(std::round(static_cast<double>(v) * 1e5) / 1e5);
    a.push_back(row);
  }
  return a;
}

json manual_json(const evolver::ManualAnimation& a) {
  return {{"id", a.id}, {"emotion", std::string(name_of(a.emotion))}, {"name", a.name},
          {"keyframes", keys_json(a.keyframes)}, {"created_unix", a.created_unix},
          {"updated_unix", a.updated_unix}, {"exported", a.exported.empty() ? json() : json(a.exported)}};
}

Timing default_timing() {
  const evolver::RunSettings s;
  return Timing{s.fps, static_cast<std::uint16_t>(s.frames_per_key), static_cast<std::uint16_t>(s.hold_frames)};
}

}  // namespace

// ---------------------------------------------------------------- set-up and shutdown

Studio::Studio(StudioOptions options) : options_(std::move(options)), store_(options_.project) {
  if (options_.rigs.empty()) options_.rigs.push_back({kDefaultRigName, {}});
  for (const auto& c : options_.rigs) {
    Rig r{c, {}, {}};
    if (c.path.empty()) {
      r.targets = rig::default_rig().target_names();
      if (default_glb_.empty()) default_glb_ = rig::glb_bytes(rig::default_rig());
      r.eyes = json::parse(rig::eyes_json(rig::find_eyes(rig::default_rig())));
    } else {
      const rig::Rig loaded = rig::load_gltf(c.path);
      r.targets = loaded.target_names();
      // Where the rig's eyes show nothing (ARKit rigs), the page draws eyeballs here.
      r.eyes = json::parse(rig::eyes_json(rig::find_eyes(loaded, c.path), loaded.vertex_count()));
    }
    if (r.targets.empty()) throw std::runtime_error(c.path.string() + ": the rig has no morph targets");
    RigFrames check(evolver::default_controls(), r.targets);  // throws when it cannot be mapped
    rigs_.push_back(std::move(r));
  }
  if (auto s = store_.setting(kRigSetting))
    for (std::size_t i = 0; i < rigs_.size(); ++i)
      if (rigs_[i].choice.name == *s) rig_ = i;

  // Finish exports a crash interrupted (the run is converged, its bank write pending).
  for (const auto& r : store_.runs()) {
    if (r.status != "converged" || r.rater != "studio" || !r.result.is_object()) continue;
    const int gen = r.result.value("generations", 0);
    auto d = store_.draft(r.id, gen);
    if (!d || !d->contains("export") || !(*d)["export"].value("pending", false)) continue;
    const auto out = evolver::RunOutcome::from_stored(r, store_.rated(r.id));
    (*d)["export"] = export_locked(evolver::RunSettings::from_json(r.params), out, d->value("also", std::vector<std::string>{}), true);
    store_.save_draft(r.id, gen, *d);
  }

  // Resume the project's most recent active studio run, if any; one that cannot go on
  // is marked failed (its generations and ratings stay for the stats).
  std::string resume;
  for (const auto& r : store_.runs())
    if (r.status == "running" && r.rater == "studio") resume = r.id;
  if (!resume.empty()) {
    try {
      auto st = std::make_unique<evolver::Store>(options_.project);
      auto rater = std::make_unique<StudioRater>(*this);
      auto session = std::make_unique<evolver::Session>(evolver::Session::resume(*st, resume, *rater));
      std::unique_lock lk(mu_);
      settings_ = session->settings();
      run_id_ = resume;
      start_worker_locked(std::move(session), std::move(st), std::move(rater));
      cv_.wait(lk, [&] { return shown_.has_value() || !active_; });
    } catch (const std::exception& e) {
      store_.finish_run(resume, "failed", {{"error", e.what()}});
      error_ = "run " + resume + " could not be resumed and is marked failed: " + e.what();
    }
  }
}

json Studio::export_locked(const evolver::RunSettings& settings, const evolver::RunOutcome& out,
                           const std::vector<std::string>& also, bool retry) {
  try {
    std::lock_guard bl(bank_mu_);
    evolver::ExportOptions eo;
    eo.also = also;
    eo.skip_existing = retry;
    return {{"added", evolver::export_to_bank(options_.bank, settings, out, "studio", eo)}};
  } catch (const std::exception& e) {
    return {{"added", json::array()}, {"error", std::string("the bank was not written: ") + e.what()}};
  }
}

Studio::~Studio() { shutdown(); }

void Studio::shutdown() {
  {
    std::lock_guard lk(mu_);
    stopping_ = true;
    cv_.notify_all();
  }
  join_threads();
}

void Studio::join_threads() {
  std::thread w, t;
  {
    std::lock_guard lk(mu_);
    w = std::move(worker_);
    t = std::move(trainer_);
  }
  if (w.joinable()) w.join();
  if (t.joinable()) t.join();
}

void Studio::changed_locked() {
  ++version_;
  cv_.notify_all();
}

// ---------------------------------------------------------------- the run's worker

void Studio::start_worker_locked(std::unique_ptr<evolver::Session> s, std::unique_ptr<evolver::Store> st,
                                 std::unique_ptr<StudioRater> r) {
  if (worker_.joinable()) worker_.join();  // the last run's worker has finished (active_ was false)
  session_ = std::move(s);
  run_store_ = std::move(st);
  rater_ = std::move(r);
  active_ = true;
  breeding_ = true;  // until the first generation is on show
  shown_.reset();
  draft_ = json::object();
  error_.clear();
  last_result_ = nullptr;
  refresh_surrogate_info_locked();
  worker_ = std::thread([this, p = session_.get()] { worker(p); });
  changed_locked();
}

void Studio::refresh_surrogate_info_locked() {
  if (auto rec = store_.run(run_id_); rec && rec->surrogate_id > 0)
    if (auto net = store_.surrogate(rec->surrogate_id)) surrogate_info_ = surrogate_summary(*net);
}

void Studio::worker(evolver::Session* s) {
  evolver::RunOutcome out;
  std::string err;
  // Each generation's figures go into its draft, so the stats of a run still going
  // (or resumed) have the surrogate's per-generation figures too.
  auto progress = [this](const evolver::GenerationReport& r) {
    std::lock_guard lk(mu_);
    auto d = store_.draft(run_id_, r.generation).value_or(json::object());
    d["report"] = {{"generation", r.generation}, {"best_subjective", r.best_subjective},
                   {"mean_subjective", r.mean_subjective}, {"best_surrogate", r.best_surrogate},
                   {"mean_surrogate", r.mean_surrogate}, {"decision", evolver::to_string(r.decision)},
                   {"retrained", r.retrained}};
    store_.save_draft(run_id_, r.generation, d);
  };
  try {
    out = s->run(progress);
  } catch (const std::exception& e) {
    err = e.what();
  }
  std::lock_guard lk(mu_);
  json result;
  if (err.empty()) {
    result = {{"run_id", out.run_id}, {"status", out.status}, {"generations", out.generations},
              {"satisfaction", out.satisfaction}, {"added", json::array()}};
    if (out.status == "converged") {
      // The satisfied generation's draft holds the extra picks and the pending-export
      // mark (stored before the reply); a crash before this point is finished on open.
      auto d = store_.draft(out.run_id, out.generations).value_or(json::object());
      const auto ex = export_locked(s->settings(), out, d.value("also", std::vector<std::string>{}), false);
      result["added"] = ex["added"];
      if (ex.contains("error")) result["error"] = ex["error"];
      d["export"] = ex;
      store_.save_draft(out.run_id, out.generations, d);
    }
  } else if (!stopping_) {
    // Not a Ctrl-C: the run cannot go on; mark it so the project is never stuck on it.
    try {
      store_.finish_run(run_id_, "failed", {{"error", err}});
    } catch (const std::exception&) {
    }
    error_ = "run " + run_id_ + " failed and is closed: " + err;
  }
  active_ = false;
  breeding_ = false;
  shown_.reset();
  if (err.empty()) last_result_ = result;
  ++generation_serial_;
  changed_locked();
}

evolver::RateReply Studio::wait_reply(const evolver::RateRequest& req) {
  std::unique_lock lk(mu_);
  Shown sh;
  sh.request = req;
  refresh_surrogate_info_locked();
  shown_ = std::move(sh);
  draft_ = store_.draft(run_id_, req.generation).value_or(json::object());
  if (!draft_.is_object()) draft_ = json::object();
  if (!draft_.contains("ratings")) draft_["ratings"] = json::object();
  if (!draft_.contains("samples")) draft_["samples"] = json::array();
  build_candidates_locked();
  breeding_ = false;
  ++generation_serial_;
  changed_locked();
  cv_.wait(lk, [&] { return reply_.has_value() || stopping_; });
  if (!reply_) throw evolver::RaterError("the studio stopped; the run is stored and resumes when the studio starts again");
  auto r = std::move(*reply_);
  reply_.reset();
  return r;
}

// ---------------------------------------------------------------- views

RigFrames Studio::rig_frames_locked(const std::vector<std::string>& controls) const {
  return RigFrames(controls, rigs_[rig_].targets);
}

Timing Studio::run_timing_locked() const {
  return Timing{settings_.fps, static_cast<std::uint16_t>(settings_.frames_per_key),
                static_cast<std::uint16_t>(settings_.hold_frames)};
}

void Studio::build_candidates_locked() {
  if (!shown_) return;
  const auto rf = rig_frames_locked(settings_.controls);
  const auto timing = run_timing_locked();
  json a = json::array();
  for (std::size_t i = 0; i < shown_->request.candidates.size(); ++i) {
    const auto& c = shown_->request.candidates[i];
    a.push_back({{"id", c.id},
                 {"surrogate", c.surrogate < 0 ? json() : json(std::round(c.surrogate * 1e3) / 1e3)},
                 {"keyframes", keys_json(c.keyframes)},
                 {"frames", rf.frames(c.keyframes, timing)},
                 {"keys", rf.key_poses(c.keyframes)}});
  }
  shown_->candidates_json = std::move(a);
}

json Studio::run_json_locked() {
  const auto& g = settings_.ga;
  json r{{"id", run_id_}, {"emotion", std::string(name_of(g.emotion))}, {"strategy", evolver::to_string(g.strategy)},
         {"population", g.population}, {"max_generations", g.max_generations},
         {"status", "running"}, {"params", settings_.to_json()}, {"fps", settings_.fps},
         {"frames_per_key", settings_.frames_per_key}, {"hold_frames", settings_.hold_frames},
         {"generation", nullptr}, {"candidates", json::array()}, {"samples", json::array()}};
  json sur = surrogate_info_.is_object() ? surrogate_info_ : json::object();
  sur["retrained"] = false;
  if (shown_) {
    r["generation"] = shown_->request.generation;
    json cands = shown_->candidates_json;
    for (auto& c : cands) {
      const auto id = c["id"].get<std::string>();
      c["rating"] = draft_["ratings"].contains(id) ? draft_["ratings"][id] : json();
    }
    r["candidates"] = std::move(cands);
    r["samples"] = draft_["samples"];
    if (draft_.contains("surrogate") && draft_["surrogate"].is_object()) {
      sur = draft_["surrogate"];
      sur["retrained"] = true;
    }
  }
  r["surrogate"] = settings_.ga.use_surrogate ? sur : json();
  return r;
}

json Studio::state_locked() {
  json rigs = json::array();
  for (const auto& r : rigs_) rigs.push_back(r.choice.name);
  const char* busy = breeding_ ? "breeding" : training_ ? "training" : nullptr;
  return {{"version", version_},
          {"project", std::filesystem::absolute(options_.project).string()},
          {"bank", std::filesystem::absolute(options_.bank).string()},
          {"rig", rigs_[rig_].choice.name},
          {"rigs", rigs},
          {"targets", rigs_[rig_].targets},
          {"eyes", rigs_[rig_].eyes},
          {"controls", fixed_state()["controls"]},
          {"facs_names", fixed_state()["facs_names"]},
          {"emotions", fixed_state()["emotions"]},
          {"defaults", fixed_state()["defaults"]},
          {"strategies", fixed_state()["strategies"]},
          {"recommended", fixed_state()["recommended"]},
          {"busy", busy ? json(busy) : json()},
          {"training", training_ ? json{{"epoch", train_epoch_}, {"max_epochs", train_max_}} : json()},
          {"error", error_.empty() ? json() : json(error_)},
          {"last_result", last_result_},
          {"run", active_ ? run_json_locked() : json()}};
}

json Studio::state() {
  std::lock_guard lk(mu_);
  return state_locked();
}

json Studio::wait_state(std::uint64_t since, std::chrono::milliseconds max) {
  std::unique_lock lk(mu_);
  cv_.wait_for(lk, max, [&] { return version_ > since || stopping_; });
  return state_locked();
}

// ---------------------------------------------------------------- the run's actions

json Studio::start_run(const json& body) {
  require_object(body);
  static const char* kKeys[] = {"strategy", "emotion", "population", "genes", "random_controls", "tournament", "p_crossover",
                                "p_mutation", "elites", "max_generations", "seed", "evolve", "lock",
                                "use_surrogate", "rig"};
  for (const auto& [k, v] : body.items())
    if (std::none_of(std::begin(kKeys), std::end(kKeys), [&](const char* x) { return k == x; }))
      bad("unknown run parameter '" + k + "'");
  std::unique_lock lk(mu_);
  if (stopping_) throw ApiError(409, "the studio is stopping");
  if (active_) throw ApiError(409, "run " + run_id_ + " is still active: finish or abort it first");

  evolver::RunSettings settings;
  auto& g = settings.ga;
  g.strategy = strategy_field(body);
  g.emotion = emotion_field(body, "emotion");
  g.population = default_population(g.strategy);
  if (auto v = int_field(body, "population", 2, 100000)) g.population = static_cast<int>(*v);
  if (auto v = int_field(body, "genes", 1, static_cast<long long>(kMaxKeys))) g.genes = static_cast<int>(*v);
  if (auto v = int_field(body, "random_controls", 0, 39)) g.random_controls = static_cast<int>(*v);
  if (auto v = int_field(body, "tournament", 1, 100000)) g.tournament = static_cast<int>(*v);
  if (auto v = int_field(body, "elites", 0, 100000)) g.elites = static_cast<int>(*v);
  if (auto v = int_field(body, "max_generations", 1, 10000)) g.max_generations = static_cast<int>(*v);
  if (auto v = int_field(body, "seed", 0, (1LL << 53))) g.seed = static_cast<std::uint64_t>(*v);
  if (auto v = number_field(body, "p_crossover", 0, 1)) g.p_crossover = *v;
  if (auto v = number_field(body, "p_mutation", 0, 1)) g.p_mutation = *v;
  if (body.contains("use_surrogate")) {
    if (!body["use_surrogate"].is_boolean()) bad("use_surrogate must be true or false");
    g.use_surrogate = body["use_surrogate"].get<bool>();
  }
  g.evolve = string_list(body, "evolve");
  g.lock = string_list(body, "lock");
  g.shown = 8;
  if (static_cast<long long>(g.population) * g.genes > kMaxGenesPerGeneration)
    bad("population x genes is at most " + std::to_string(kMaxGenesPerGeneration) +
        " (each generation is stored whole)");
  settings.controls = evolver::default_controls();
  try {
    g.validate();
    (void)evolver::choose_evolving_set(g, settings.controls);
  } catch (const std::invalid_argument& e) {
    bad(e.what());
  }
  if (body.contains("rig")) {
    const auto name = string_field(body, "rig");
    auto it = std::find_if(rigs_.begin(), rigs_.end(), [&](const Rig& r) { return r.choice.name == name; });
    if (it == rigs_.end()) throw ApiError(404, "no rig '" + name + "'");
    rig_ = static_cast<std::size_t>(it - rigs_.begin());
    store_.set_setting(kRigSetting, name);
  }

  evolver::Surrogate net;
  std::int64_t net_id = 0;
  if (g.use_surrogate) {
    auto s = evolver::surrogate_for_run(store_, g.emotion, settings.controls, settings.train);
    net = std::move(s.net);
    net_id = s.id;
  }
  auto st = std::make_unique<evolver::Store>(options_.project);
  auto rater = std::make_unique<StudioRater>(*this);
  auto session = std::make_unique<evolver::Session>(settings, *rater, st.get(), std::move(net), net_id);
  settings_ = settings;
  run_id_ = session->run_id();
  start_worker_locked(std::move(session), std::move(st), std::move(rater));
  cv_.wait(lk, [&] { return shown_.has_value() || !active_ || stopping_; });
  if (!active_ && !error_.empty()) throw ApiError(500, error_);
  return state_locked();
}

const Studio::Shown& Studio::require_shown_locked(const char* action) const {
  if (!active_) throw ApiError(409, std::string("no run is active: start one before you ") + action);
  if (!shown_ || breeding_) throw ApiError(409, std::string("the next generation is being bred; ") + action + " it when it shows");
  return *shown_;
}

int Studio::candidate_index_locked(const json& body) const {
  const auto id = string_field(body, "id");
  const auto& c = shown_->request.candidates;
  for (std::size_t i = 0; i < c.size(); ++i)
    if (c[i].id == id) return static_cast<int>(i);
  throw ApiError(404, "no candidate '" + id + "' in generation " + std::to_string(shown_->request.generation));
}

void Studio::save_draft_locked(const json& d) {
  store_.save_draft(run_id_, shown_->request.generation, d);  // stored before it is shown
  draft_ = d;
  changed_locked();
}

json Studio::rate(const json& body) {
  require_object(body);
  std::lock_guard lk(mu_);
  require_shown_locked("rate");
  const int i = candidate_index_locked(body);
  if (!body.contains("rating")) bad("rating (an integer from 1 to 10) is required");
  const auto r = int_field(body, "rating", 1, 10);
  if (!r) bad("rating (an integer from 1 to 10) is required");
  json d = draft_;
  d["ratings"][shown_->request.candidates[static_cast<std::size_t>(i)].id] = *r;
  save_draft_locked(d);
  return state_locked();
}

// The generation's samples without the one naming keyframe `key` of `id`; `found` says
// whether there was one.
static json samples_without(const json& samples, const std::string& id, long long key, bool& found) {
  json list = json::array();
  found = false;
  for (const auto& s : samples) {
    if (s["id"] == id && s["key"] == key) found = true;
    else list.push_back(s);
  }
  return list;
}

std::pair<const evolver::Candidate*, long long> Studio::sample_ref_locked(const json& body, const char* action) const {
  require_object(body);
  require_shown_locked(action);
  const auto& c = shown_->request.candidates[static_cast<std::size_t>(candidate_index_locked(body))];
  const auto key = int_field(body, "key", 0, static_cast<long long>(c.keyframes.size()) - 1);
  if (!key) bad("key (the keyframe, from 0) is required");
  return {&c, *key};
}

json Studio::add_sample(const json& body) {
  std::lock_guard lk(mu_);
  const auto [c, key] = sample_ref_locked(body, "add a sample");
  if (!body.contains("positive") || !body["positive"].is_boolean()) bad("positive (true or false) is required");
  json d = draft_;
  bool replaced = false;
  d["samples"] = samples_without(d["samples"], c->id, key, replaced);
  d["samples"].push_back({{"id", c->id}, {"key", key}, {"positive", body["positive"].get<bool>()}});
  save_draft_locked(d);
  return state_locked();
}

json Studio::remove_sample(const json& body) {
  std::lock_guard lk(mu_);
  const auto [c, key] = sample_ref_locked(body, "remove a sample");
  json d = draft_;
  bool found = false;
  d["samples"] = samples_without(d["samples"], c->id, key, found);
  if (!found) throw ApiError(404, "key " + std::to_string(key) + " of " + c->id + " is not among this generation's samples");
  save_draft_locked(d);
  return state_locked();
}

json Studio::retrain() {
  std::lock_guard lk(mu_);
  const auto& sh = require_shown_locked("retrain");
  if (stopping_) throw ApiError(409, "the studio is stopping");
  if (!settings_.ga.use_surrogate) throw ApiError(409, "this run does not use a surrogate");
  if (training_) throw ApiError(409, "the surrogate is already retraining");
  const Emotion e = settings_.ga.emotion;
  auto samples = store_.samples(e);
  for (const auto& s : draft_["samples"]) {
    for (const auto& c : sh.request.candidates)
      if (c.id == s["id"].get<std::string>())
        samples.push_back({c.keyframes.at(s["key"].get<std::size_t>()), s["positive"].get<bool>(), "draft"});
  }
  if (trainer_.joinable()) trainer_.join();  // finished: training_ is false
  training_ = true;
  train_epoch_ = 0;
  train_max_ = settings_.train.max_epochs;
  changed_locked();
  const int generation = sh.request.generation;
  const std::string run = run_id_;
  evolver::TrainOptions opts = settings_.train;
  const int inputs = static_cast<int>(settings_.controls.size());
  trainer_ = std::thread([this, e, samples = std::move(samples), generation, run, opts, inputs]() mutable {
    opts.progress = [this](int epoch, int max) {
      std::lock_guard plk(mu_);
      train_epoch_ = epoch;
      train_max_ = max;
      if (epoch % 50 == 0) changed_locked();
    };
    try {
      evolver::SurrogateReport rep;
      auto net = evolver::Surrogate::train(e, samples, inputs, opts, &rep);
      std::lock_guard tlk(mu_);
      evolver::StoredSurrogate stored{store_.save_surrogate(e, net, rep.to_json()), {}, rep.to_json()};
      // Into the generation's stored draft even if the studio is stopping meanwhile
      // (the run resumes with it); into the page's state if it is still on show.
      auto d = store_.draft(run, generation).value_or(json::object());
      d["surrogate"] = surrogate_summary(stored);
      store_.save_draft(run, generation, d);
      if (active_ && run_id_ == run && shown_ && shown_->request.generation == generation) draft_["surrogate"] = d["surrogate"];
      training_ = false;
      changed_locked();
    } catch (const std::exception& ex) {
      std::lock_guard tlk(mu_);
      error_ = std::string("retraining failed: ") + ex.what();
      training_ = false;
      changed_locked();
    }
  });
  return state_locked();
}

evolver::RateReply Studio::reply_locked(Decision d, bool require_all) {
  evolver::RateReply r;
  r.decision = d;
  std::string unrated;
  for (std::size_t i = 0; i < shown_->request.candidates.size(); ++i) {
    const auto& id = shown_->request.candidates[i].id;
    if (draft_["ratings"].contains(id)) r.ratings.push_back(draft_["ratings"][id].get<int>());
    else unrated += (unrated.empty() ? "" : ", ") + std::to_string(i + 1);
  }
  if (!unrated.empty()) {
    if (require_all) bad("rate every candidate first (unrated: " + unrated + ")");
    r.ratings.clear();
  }
  for (const auto& s : draft_["samples"])
    (s["positive"].get<bool>() ? r.add_positive : r.add_negative).push_back({s["id"].get<std::string>(), s["key"].get<int>()});
  if (draft_.contains("surrogate") && draft_["surrogate"].is_object()) r.surrogate_id = draft_["surrogate"]["id"].get<std::int64_t>();
  return r;
}

json Studio::submit(Decision d, bool require_all, std::unique_lock<std::mutex>& lk) {
  require_shown_locked(d == Decision::Continue ? "go on" : d == Decision::Satisfied ? "finish" : "abort");
  if (training_) throw ApiError(409, "the surrogate is retraining; wait until it is done");
  auto reply = reply_locked(d, require_all);
  const auto t0 = std::chrono::steady_clock::now();
  const auto serial = generation_serial_;
  reply_ = std::move(reply);
  breeding_ = true;
  changed_locked();
  cv_.wait(lk, [&] { return generation_serial_ != serial || stopping_; });
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  auto s = state_locked();
  s["next_ms"] = std::round(ms * 10) / 10;
  return s;
}

json Studio::next() {
  std::unique_lock lk(mu_);
  return submit(Decision::Continue, true, lk);
}

json Studio::satisfied(const json& body) {
  require_object(body);
  std::unique_lock lk(mu_);
  require_shown_locked("finish");
  json also = json::array();
  for (const auto& id : string_list(body, "also")) {
    if (std::none_of(shown_->request.candidates.begin(), shown_->request.candidates.end(),
                     [&](const evolver::Candidate& c) { return c.id == id; }))
      throw ApiError(404, "no candidate '" + id + "' in generation " + std::to_string(shown_->request.generation));
    also.push_back(id);
  }
  if (training_) throw ApiError(409, "the surrogate is retraining; wait until it is done");
  (void)reply_locked(Decision::Satisfied, true);  // every candidate rated, before anything is stored
  json d = draft_;
  d["also"] = also;
  d["export"] = {{"pending", true}};
  save_draft_locked(d);
  return submit(Decision::Satisfied, true, lk);
}

json Studio::abort() {
  std::unique_lock lk(mu_);
  return submit(Decision::Abort, false, lk);
}

json Studio::choose_rig(const json& body) {
  require_object(body);
  std::lock_guard lk(mu_);
  const auto name = string_field(body, "name");
  auto it = std::find_if(rigs_.begin(), rigs_.end(), [&](const Rig& r) { return r.choice.name == name; });
  if (it == rigs_.end()) throw ApiError(404, "no rig '" + name + "'");
  rig_ = static_cast<std::size_t>(it - rigs_.begin());
  store_.set_setting(kRigSetting, name);
  build_candidates_locked();
  changed_locked();
  return state_locked();
}

std::vector<std::uint8_t> Studio::rig_glb() {
  std::lock_guard lk(mu_);
  const auto& c = rigs_[rig_].choice;
  if (c.path.empty()) return default_glb_;
  return bank::read_file(c.path);
}

// ---------------------------------------------------------------- bank

// Lock order everywhere: mu_ before bank_mu_ (never the other way round).
json Studio::bank() {
  std::vector<std::string> targets;
  {
    std::lock_guard lk(mu_);
    targets = rigs_[rig_].targets;
  }
  std::lock_guard bl(bank_mu_);
  json out{{"path", std::filesystem::absolute(options_.bank).string()}, {"exists", false}, {"emotions", json::object()}};
  if (!std::filesystem::exists(options_.bank)) return out;
  const auto spec = bank::load_bank(options_.bank);
  std::optional<RigFrames> maybe;
  try {
    maybe.emplace(spec.controls, targets);
  } catch (const std::runtime_error& e) {
    throw ApiError(409, std::string("the bank cannot be shown on this rig: ") + e.what());
  }
  const RigFrames& rf = *maybe;
  const Timing timing{spec.timing.fps, spec.timing.frames_per_key, spec.timing.hold_frames};
  out["exists"] = true;
  out["name"] = spec.name;
  out["controls"] = spec.controls;
  out["timing"] = {{"fps", spec.timing.fps}, {"frames_per_key", spec.timing.frames_per_key},
                   {"hold_frames", spec.timing.hold_frames}};
  for (const auto& [e, variants] : spec.emotions) {
    json list = json::array();
    for (const auto& v : variants) {
      const auto& p = v.provenance;
      json params = json::parse(p.parameters_json, nullptr, false);
      list.push_back({{"id", v.id}, {"rating", v.rating}, {"surrogate_score", v.surrogate_score},
                      {"natural_intensity", v.natural_intensity},
                      {"provenance", {{"strategy", p.strategy}, {"manual", p.manual},
                                      {"parameters", params.is_discarded() ? json(p.parameters_json) : params},
                                      {"seed", p.seed}, {"generation", p.generation}, {"run_id", p.run_id},
                                      {"rater", p.rater}, {"created_unix", p.created_unix}}},
                      {"keyframes", keys_json(v.keyframes)},
                      {"frames", rf.frames(v.keyframes, timing)}});
    }
    out["emotions"][std::string(name_of(e))] = list;
  }
  return out;
}

json Studio::bank_delete(const json& body) {
  require_object(body);
  const auto id = string_field(body, "id");
  {
    std::lock_guard bl(bank_mu_);
    if (!std::filesystem::exists(options_.bank)) throw ApiError(404, "the bank has no variants yet");
    auto spec = bank::load_bank(options_.bank);
    bool found = false;
    for (const auto& [e, variants] : spec.emotions)
      for (const auto& v : variants) found = found || v.id == id;
    if (!found) throw ApiError(404, "the bank has no variant '" + id + "'");
    evolver::remove_variants(spec, {id}, options_.bank.string());
    bank::save_bank(options_.bank, spec);
  }
  {
    std::lock_guard lk(mu_);
    changed_locked();
  }
  return bank();
}

std::vector<std::uint8_t> Studio::bank_file() {
  std::lock_guard bl(bank_mu_);
  if (!std::filesystem::exists(options_.bank)) throw ApiError(404, "the bank has no variants yet");
  return bank::read_file(options_.bank);
}

// ---------------------------------------------------------------- stats

json Studio::stats() {
  std::lock_guard lk(mu_);
  json runs = json::array();
  for (const auto& r : store_.runs()) {
    json history = json::array();
    int satisfaction = 0, generations = 0;
    if (r.result.is_object() && r.result.contains("history")) {
      history = r.result["history"];
      satisfaction = r.result.value("satisfaction", 0);
      generations = r.result.value("generations", 0);
    } else {
      // Still running (or failed): each rated generation's figures from its draft (the
      // studio's runs), else the subjective ones from the stored ratings.
      std::map<int, std::vector<int>> by_gen;
      for (const auto& c : store_.rated(r.id)) by_gen[c.generation].push_back(c.rating);
      for (const auto& [gen, ratings] : by_gen) {
        const int best = *std::max_element(ratings.begin(), ratings.end());
        double sum = 0;
        for (int x : ratings) sum += x;
        const auto d = store_.draft(r.id, gen);
        if (d && d->contains("report")) history.push_back((*d)["report"]);
        else history.push_back({{"generation", gen}, {"best_subjective", best},
                                {"mean_subjective", sum / static_cast<double>(ratings.size())},
                                {"best_surrogate", nullptr}, {"mean_surrogate", nullptr}, {"retrained", false}});
        satisfaction = best;
        generations = gen;
      }
    }
    // A run stored without a strategy is a seed run (GaParams' default).
    const json& p = r.params;
    const std::string strategy = p.is_object() && p.contains("strategy") && p["strategy"].is_string()
                                     ? p["strategy"].get<std::string>() : "seed";
    const json population = p.is_object() && p.contains("population") ? p["population"] : json();
    runs.push_back({{"id", r.id}, {"emotion", std::string(name_of(r.emotion))}, {"strategy", strategy},
                    {"population", population}, {"status", r.status},
                    {"converged", r.status == "converged"}, {"satisfaction", satisfaction},
                    {"generations", generations}, {"ratings", store_.rating_count(r.id)}, {"rater", r.rater},
                    {"history", history}});
  }
  json surrogates = json::object();
  for (Emotion e : kBasicEmotions) {
    if (auto s = store_.latest_surrogate(e)) {
      auto j = surrogate_summary(*s);
      j["roc"] = s->report.value("roc", json::array());
      surrogates[std::string(name_of(e))] = j;
    }
  }
  return {{"runs", runs}, {"surrogates", surrogates}};
}

// ---------------------------------------------------------------- manual animations

json Studio::manual() {
  std::lock_guard lk(mu_);
  json list = json::array();
  for (const auto& a : store_.manual_animations()) list.push_back(manual_json(a));
  return {{"animations", list}};
}

json Studio::manual_save(const json& body) {
  require_object(body);
  evolver::ManualAnimation a;
  if (auto id = int_field(body, "id", 0, (1LL << 53))) a.id = *id;
  a.emotion = emotion_field(body, "emotion");
  a.name = string_field(body, "name");
  if (a.name.empty() || a.name.size() > kMaxNameLength)
    bad("name must have 1 to " + std::to_string(kMaxNameLength) + " characters");
  a.keyframes = keys_field(body, evolver::default_controls().size());
  std::lock_guard lk(mu_);
  if (a.id != 0 && !store_.manual_animation(a.id)) throw ApiError(404, "no manual animation " + std::to_string(a.id));
  const auto id = store_.save_manual(a);
  changed_locked();
  return {{"animation", manual_json(*store_.manual_animation(id))}};
}

json Studio::manual_delete(const json& body) {
  require_object(body);
  const auto id = int_field(body, "id", 1, (1LL << 53));
  if (!id) bad("id is required");
  std::lock_guard lk(mu_);
  if (!store_.delete_manual(*id)) throw ApiError(404, "no manual animation " + std::to_string(*id));
  changed_locked();
  json list = json::array();
  for (const auto& a : store_.manual_animations()) list.push_back(manual_json(a));
  return {{"animations", list}};
}

json Studio::manual_export(const json& body) {
  require_object(body);
  const auto id = int_field(body, "id", 1, (1LL << 53));
  if (!id) bad("id is required");
  std::optional<evolver::ManualAnimation> a;
  {
    std::lock_guard lk(mu_);
    a = store_.manual_animation(*id);
  }
  if (!a) throw ApiError(404, "no manual animation " + std::to_string(*id));
  std::string bank_id;
  {
    std::lock_guard bl(bank_mu_);
    try {
      bank_id = evolver::export_manual(options_.bank, evolver::RunSettings{}, *a);
    } catch (const bank::BankError& e) {
      throw ApiError(409, e.what());
    }
  }
  std::lock_guard lk(mu_);
  store_.set_manual_exported(*id, bank_id);
  changed_locked();
  const auto now = store_.manual_animation(*id);
  if (!now) throw ApiError(404, "manual animation " + std::to_string(*id) + " was deleted meanwhile (the bank has it as " + bank_id + ")");
  return {{"bank_id", bank_id}, {"animation", manual_json(*now)}};
}

json Studio::preview(const json& body) {
  require_object(body);
  const auto keys = keys_field(body, evolver::default_controls().size());
  std::lock_guard lk(mu_);
  const auto rf = rig_frames_locked(evolver::default_controls());
  const auto t = default_timing();
  return {{"frames", rf.frames(keys, t)}, {"keys", rf.key_poses(keys)},
          {"timing", {{"fps", t.fps}, {"frames_per_key", t.frames_per_key}, {"hold_frames", t.hold_frames}}}};
}

}  // namespace mien::studio
