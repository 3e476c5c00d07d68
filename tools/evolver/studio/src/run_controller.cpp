// run_controller.cpp — the studio's active run (see run_controller.hpp).
//
// Threads: HTTP handlers call the *_locked actions with ctx.mu held; the run's Session
// runs on worker_ and blocks in wait_reply() until a handler gives it a reply;
// retraining runs on trainer_. The worker's Session has its own store connection
// (run_store_). A rating, sample or retrained surrogate is written to the store (the
// generation's Draft) before the answer that shows it; a reply is written by the
// Session before the next generation.
#include "run_controller.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>

#include "fields.hpp"
#include "mien/evolver/bank_export.hpp"
#include "mien/evolver/mien_population.hpp"
#include "mien/evolver/strategy.hpp"
#include "mien/evolver/surrogate_for_run.hpp"
#include "rig_choice.hpp"
#include "studio_rater.hpp"

namespace mien::studio {

using evolver::Decision;
using evolver::RunStatus;
using nlohmann::json;

namespace {
Timing run_timing(const evolver::RunSettings& s) {
  return Timing{s.fps, static_cast<std::uint16_t>(s.frames_per_key), static_cast<std::uint16_t>(s.hold_frames)};
}
}  // namespace

RunController::RunController(Context& ctx) : ctx_(ctx) {}

RunController::~RunController() {
  {
    std::lock_guard lk(ctx_.mu);
    ctx_.stopping = true;
    stop_.request_stop();
    ctx_.cv.notify_all();
  }
  join_threads();
}

// ---------------------------------------------------------------- set-up and shutdown

void RunController::open() {
  auto& store = ctx_.store;
  // Finish exports a crash interrupted (the run is converged, its bank write pending).
  for (const auto& r : store.runs()) {
    if (r.status != RunStatus::Converged || r.rater != "studio" || !r.result) continue;
    const int gen = r.result->generations;
    const auto stored = store.draft(r.id, gen);
    if (!stored) continue;
    Draft d = *stored;
    if (!d.exported || !d.exported->pending) continue;
    const auto out = evolver::RunOutcome::from_stored(r, store.rated(r.id));
    d.exported = export_run(evolver::RunSettings::from_json(r.params), out, d.also, true);
    store.save_draft(r.id, gen, d);
  }

  // Resume the project's most recent active studio run, if any; one that cannot go on
  // is marked failed (its generations and ratings stay for the stats).
  std::string resume;
  for (const auto& r : store.runs())
    if (r.status == RunStatus::Running && r.rater == "studio") resume = r.id;
  if (resume.empty()) return;
  // The resume itself (reading and restoring a population of up to 2,000,000 genes,
  // scoring it, choosing the shown) runs on the worker, so the server answers meanwhile
  // and a shutdown or an abort stops it.
  std::lock_guard lk(ctx_.mu);
  try {
    settings_ = evolver::RunSettings::from_json(store.run(resume)->params);
  } catch (const std::exception& e) {
    store.finish_run(resume, RunStatus::Failed, evolver::RunResult::failed(e.what()));
    error_ = "run " + resume + " could not be resumed and is marked failed: " + e.what();
    return;
  }
  run_id_ = resume;
  start_worker_locked(nullptr, nullptr, nullptr, resume);
}

void RunController::join_threads() {
  std::thread w, t;
  {
    std::lock_guard lk(ctx_.mu);
    w = std::move(worker_);
    t = std::move(trainer_);
  }
  if (w.joinable()) w.join();
  if (t.joinable()) t.join();
}

DraftExport RunController::export_run(const evolver::RunSettings& settings, const evolver::RunOutcome& out,
                                      const std::vector<std::string>& also, bool retry) {
  DraftExport ex;
  try {
    std::lock_guard bl(ctx_.bank_mu);
    evolver::ExportOptions eo;
    eo.also = also;
    eo.skip_existing = retry;
    ex.added = evolver::export_to_bank(ctx_.options.bank, settings, out, "studio", eo);
  } catch (const std::exception& e) {
    ex.added.clear();
    ex.error = std::string("the bank was not written: ") + e.what();
  }
  return ex;
}

// ---------------------------------------------------------------- the run's phases

const char* to_string(RunPhase p) {
  switch (p) {
    case RunPhase::Idle: return "idle";
    case RunPhase::Resuming: return "resuming";
    case RunPhase::Breeding: return "breeding";
    case RunPhase::Showing: return "showing";
    case RunPhase::Aborting: return "aborting";
  }
  return "?";
}

// Every move the run makes:
//   Idle     -> Resuming (open: the project has an active run) | Breeding (start)
//   Resuming -> Breeding (restored) | Aborting (abort) | Idle (stopped, failed)
//   Breeding -> Showing (wait_reply) | Aborting (abort) | Idle (ended, failed, stopped)
//   Showing  -> Breeding (a reply: go on, satisfied, abort) | Idle (the studio stops)
//   Aborting -> Idle (ended aborted, or stopped)
namespace {
bool allowed(RunPhase from, RunPhase to) {
  switch (to) {
    case RunPhase::Idle: return from != RunPhase::Idle;
    case RunPhase::Resuming: return from == RunPhase::Idle;
    case RunPhase::Breeding: return from == RunPhase::Idle || from == RunPhase::Resuming || from == RunPhase::Showing;
    case RunPhase::Showing: return from == RunPhase::Breeding;
    case RunPhase::Aborting: return from == RunPhase::Resuming || from == RunPhase::Breeding;
  }
  return false;
}
}  // namespace

void RunController::enter_locked(RunPhase to) {
  if (!allowed(phase_, to))
    throw std::logic_error(std::string("studio run: no move from ") + to_string(phase_) + " to " + to_string(to));
  phase_ = to;
}

RunResult RunResult::of(const evolver::RunOutcome& out) {
  return {out.run_id, out.status, out.generations, out.satisfaction, {}, {}};
}

json RunResult::to_json() const {
  json j{{"run_id", run_id}, {"status", evolver::to_string(status)}, {"generations", generations},
         {"satisfaction", satisfaction}, {"added", added}};
  if (!error.empty()) j["error"] = error;
  return j;
}

// ---------------------------------------------------------------- the run's worker

void RunController::start_worker_locked(std::unique_ptr<evolver::Session> s, std::unique_ptr<evolver::Store> st,
                                        std::unique_ptr<StudioRater> r, const std::string& resume) {
  if (worker_.joinable()) worker_.join();  // the last run's worker has finished (the phase was Idle)
  session_ = std::move(s);
  run_store_ = std::move(st);
  rater_ = std::move(r);
  enter_locked(resume.empty() ? RunPhase::Breeding : RunPhase::Resuming);  // Breeding until the first generation shows
  stop_ = std::stop_source();
  shown_.reset();
  draft_ = Draft{};
  error_.clear();
  last_result_.reset();
  refresh_surrogate_info_locked();
  worker_ = std::thread([this, p = session_.get(), resume] { worker(p, resume); });
  ctx_.changed_locked();
}

void RunController::refresh_surrogate_info_locked() {
  if (auto rec = ctx_.store.run(run_id_); rec && rec->surrogate_id > 0)
    if (auto net = ctx_.store.surrogate(rec->surrogate_id)) surrogate_info_ = SurrogateSummary::of(*net);
}

void RunController::worker(evolver::Session* s, const std::string& resume) {
  evolver::RunStop stop;
  {
    std::lock_guard lk(ctx_.mu);
    stop = evolver::RunStop(stop_.get_token(), ctx_.options.stop_hook);
  }
  if (!s) s = restore_on_worker(resume, stop);
  if (s) run_on_worker(*s, stop);
}

void RunController::failed_locked(const std::string& run_id, const std::string& why, const std::string& what) {
  if (ctx_.stopping) return;  // a Ctrl-C: the run stays stored and resumes next time
  // The run cannot go on: mark it so the project is never stuck on it.
  try {
    ctx_.store.finish_run(run_id, RunStatus::Failed, evolver::RunResult::failed(what));
  } catch (const std::exception&) {
  }
  error_ = "run " + run_id + " " + why + ": " + what;
}

evolver::Session* RunController::restore_on_worker(const std::string& resume, const evolver::RunStop& stop) {
  // The run is restored on this thread, with its own connection and rater.
  std::string err;
  try {
    auto st = std::make_unique<evolver::Store>(ctx_.options.project);
    auto rater = std::make_unique<StudioRater>(*this);
    auto session = std::make_unique<evolver::Session>(evolver::Session::resume(*st, resume, *rater, stop));
    std::lock_guard lk(ctx_.mu);
    session_ = std::move(session);
    run_store_ = std::move(st);
    rater_ = std::move(rater);
    settings_ = session_->settings();
    // Breeding until its generation is on show; an abort asked meanwhile stays asked
    // (stop_ is requested: the run stops at its first check and ends aborted).
    if (phase_ == RunPhase::Resuming) enter_locked(RunPhase::Breeding);
    ctx_.changed_locked();
    return session_.get();
  } catch (const evolver::Stopped&) {
    std::lock_guard lk(ctx_.mu);
    std::optional<RunResult> result;  // a shutdown: the run stays stored and resumes next time
    if (phase_ == RunPhase::Aborting) {
      try {
        result = RunResult::of(evolver::Session::end_aborted(ctx_.store, resume));
      } catch (const std::exception& e) {
        error_ = "run " + resume + " could not be aborted: " + e.what();
      }
    }
    ended_locked(std::move(result));
    return nullptr;
  } catch (const std::exception& e) {
    err = e.what();
  }
  std::lock_guard lk(ctx_.mu);
  failed_locked(resume, "could not be resumed and is marked failed", err);
  ended_locked(std::nullopt);
  return nullptr;
}

void RunController::run_on_worker(evolver::Session& s, const evolver::RunStop& stop) {
  // Each generation's figures go into its draft, so the stats of a run still going
  // (or resumed) have the surrogate's per-generation figures too.
  auto progress = [this](const evolver::GenerationReport& r) {
    std::lock_guard lk(ctx_.mu);
    auto d = ctx_.store.draft(run_id_, r.generation).value_or(Draft{});
    d.report = r;
    ctx_.store.save_draft(run_id_, r.generation, d);
  };
  evolver::RunOutcome out;
  std::string err;
  try {
    try {
      out = s.run(progress, stop);
    } catch (const evolver::Stopped&) {
      bool abort = false;
      {
        std::lock_guard lk(ctx_.mu);
        abort = phase_ == RunPhase::Aborting;
      }
      if (!abort) throw;  // a shutdown: the run stays stored and resumes next time
      out = s.end_aborted();  // an abort while the generation was being made
    }
  } catch (const std::exception& e) {
    err = e.what();
  }
  std::lock_guard lk(ctx_.mu);
  if (!err.empty()) {
    failed_locked(run_id_, "failed and is closed", err);
    ended_locked(std::nullopt);
    return;
  }
  RunResult result = RunResult::of(out);
  if (out.status == RunStatus::Converged) {
    // The satisfied generation's draft holds the extra picks and the pending-export
    // mark (stored before the reply); a crash before this point is finished on open.
    auto d = ctx_.store.draft(out.run_id, out.generations).value_or(Draft{});
    const auto ex = export_run(s.settings(), out, d.also, false);
    result.added = ex.added;
    result.error = ex.error;
    d.exported = ex;
    ctx_.store.save_draft(out.run_id, out.generations, d);
  }
  ended_locked(std::move(result));
}

void RunController::ended_locked(std::optional<RunResult> result) {
  enter_locked(RunPhase::Idle);
  shown_.reset();
  if (result) last_result_ = std::move(result);
  ++generation_serial_;
  ctx_.changed_locked();
}

evolver::RateReply RunController::wait_reply(const evolver::RateRequest& req) {
  std::unique_lock lk(ctx_.mu);
  // Aborted after the generation's last stop check: it is never shown.
  if (phase_ == RunPhase::Aborting) throw evolver::Stopped("showing");
  Shown sh;
  sh.request = req;
  refresh_surrogate_info_locked();
  shown_ = std::move(sh);
  draft_ = ctx_.store.draft(run_id_, req.generation).value_or(Draft{});
  compute_figures_locked();
  build_candidates_locked();
  enter_locked(RunPhase::Showing);
  ++generation_serial_;
  ctx_.changed_locked();
  ctx_.cv.wait(lk, [&] { return reply_.has_value() || ctx_.stopping; });
  if (!reply_)
    throw evolver::RaterError("the studio stopped; the run is stored and resumes when the studio starts again");
  auto r = std::move(*reply_);
  reply_.reset();
  return r;
}

// ---------------------------------------------------------------- views

// The surrogate's rank of each shown candidate in the whole population (1 = the
// population's highest score; ties share the better rank) and, for `mien`, the designer
// model's prediction of its rating: MienPopulation::predict over the archive (every
// rating of earlier generations), i.e. what the model expected before this eight was
// rated. Both from the generation's stored snapshot (the Session keeps its population to
// itself); a candidate the snapshot lacks gets no figures.
void RunController::compute_figures_locked() {
  if (!shown_) return;
  const auto& cands = shown_->request.candidates;
  shown_->figures.assign(cands.size(), json::object());
  std::optional<evolver::Snapshot> snap;
  try {
    snap = ctx_.store.last_generation(run_id_);
  } catch (const std::exception&) {
    return;
  }
  if (!snap || snap->generation != shown_->request.generation) return;
  const auto& members = snap->members;
  std::vector<float> scores;
  scores.reserve(members.size());
  for (const auto& m : members)
    if (m.surrogate >= 0) scores.push_back(m.surrogate);
  std::sort(scores.begin(), scores.end(), std::greater<>());
  std::vector<evolver::Chromosome> shown;
  std::vector<std::size_t> slot;
  for (std::size_t i = 0; i < cands.size(); ++i) {
    const auto it = std::find_if(members.begin(), members.end(), [&](const auto& m) { return m.name() == cands[i].id; });
    if (it == members.end()) continue;
    if (it->surrogate >= 0 && !scores.empty()) {
      // scores sorted best first: lower_bound finds the first score <= this one
      const auto above = std::lower_bound(scores.begin(), scores.end(), it->surrogate, std::greater<>()) - scores.begin();
      shown_->figures[i]["surrogate_rank"] = above + 1;
      shown_->figures[i]["population"] = scores.size();
    }
    shown.push_back(*it);
    shown.back().rating = 0;
    slot.push_back(i);
  }
  if (settings_.ga.strategy != evolver::Strategy::Mien || shown.empty()) return;
  try {
    const auto pop = evolver::restore_strategy(settings_.ga, settings_.controls, settings_.start, snap->generation,
                                               shown, snap->archive, snap->next_id);
    const auto* mien = dynamic_cast<const evolver::MienPopulation*>(pop.get());
    if (!mien) return;
    for (std::size_t k = 0; k < shown.size(); ++k) {
      const auto p = mien->predict(shown[k]);
      shown_->figures[slot[k]]["predicted"] = std::round(p.mean * 100) / 100;
      shown_->figures[slot[k]]["predicted_sd"] = std::round(p.sd * 100) / 100;
    }
  } catch (const std::exception&) {
    // no prediction: the page shows the surrogate's rank alone
  }
}

void RunController::build_candidates_locked() {
  if (!shown_) return;
  const auto rf = ctx_.rig_frames_locked(settings_.controls);
  const auto timing = run_timing(settings_);
  json a = json::array();
  for (std::size_t i = 0; i < shown_->request.candidates.size(); ++i) {
    const auto& c = shown_->request.candidates[i];
    a.push_back({{"id", c.id},
                 {"surrogate", c.surrogate < 0 ? json() : json(std::round(c.surrogate * 1e3) / 1e3)},
                 {"keyframes", keys_json(c.keyframes)},
                 {"frames", rf.frames(c.keyframes, timing)},
                 {"keys", rf.key_poses(c.keyframes)}});
    if (i < shown_->figures.size())
      for (const auto& [k, v] : shown_->figures[i].items()) a.back()[k] = v;
  }
  shown_->candidates_json = std::move(a);
}

void RunController::rig_changed_locked() { build_candidates_locked(); }

json RunController::run_json_locked() const {
  const auto& g = settings_.ga;
  json r{{"id", run_id_},
         {"emotion", std::string(name_of(g.emotion))},
         {"strategy", evolver::to_string(g.strategy)},
         {"population", g.population},
         {"max_generations", g.max_generations},
         {"status", evolver::to_string(RunStatus::Running)},
         {"params", settings_.to_json()},
         {"fps", settings_.fps},
         {"frames_per_key", settings_.frames_per_key},
         {"hold_frames", settings_.hold_frames},
         {"generation", nullptr},
         {"candidates", json::array()},
         {"samples", json::array()}};
  json sur = surrogate_info_ ? surrogate_info_->to_json() : json::object();
  sur["retrained"] = false;
  if (shown_) {
    r["generation"] = shown_->request.generation;
    json cands = shown_->candidates_json;
    for (auto& c : cands) {
      const auto it = draft_.ratings.find(c["id"].get<std::string>());
      c["rating"] = it != draft_.ratings.end() ? json(it->second) : json();
    }
    r["candidates"] = std::move(cands);
    r["samples"] = draft_.to_json()["samples"];
    if (draft_.surrogate) {
      sur = draft_.surrogate->to_json();
      sur["retrained"] = true;
    }
  }
  r["surrogate"] = settings_.ga.use_surrogate ? sur : json();
  return r;
}

void RunController::state_locked(json& out) const {
  // busy: what the run is doing that the page must wait for
  const bool making = phase_ == RunPhase::Aborting || phase_ == RunPhase::Resuming || phase_ == RunPhase::Breeding;
  out["busy"] = making ? json(to_string(phase_)) : training_ ? json("training") : json();
  out["training"] = training_ ? json{{"epoch", train_epoch_}, {"max_epochs", train_max_}} : json();
  out["error"] = error_.empty() ? json() : json(error_);
  out["last_result"] = last_result_ ? last_result_->to_json() : json();
  out["run"] = phase_ != RunPhase::Idle ? run_json_locked() : json();
}

// ---------------------------------------------------------------- the run's actions

void RunController::start_locked(const json& body, std::unique_lock<std::mutex>& lk) {
  if (ctx_.stopping) throw ApiError(409, "the studio is stopping");
  if (phase_ != RunPhase::Idle) throw ApiError(409, "run " + run_id_ + " is still active: finish or abort it first");
  auto settings = run_settings_field(body);
  if (body.contains("rig")) select_rig_locked(ctx_, string_field(body, "rig"));

  const auto& g = settings.ga;
  evolver::Surrogate net;
  std::int64_t net_id = 0;
  if (g.use_surrogate) {
    auto s = evolver::surrogate_for_run(ctx_.store, g.emotion, settings.controls, settings.train);
    net = std::move(s.net);
    net_id = s.id;
  }
  auto st = std::make_unique<evolver::Store>(ctx_.options.project);
  auto rater = std::make_unique<StudioRater>(*this);
  auto session = std::make_unique<evolver::Session>(settings, *rater, st.get(), std::move(net), net_id);
  settings_ = settings;
  run_id_ = session->run_id();
  start_worker_locked(std::move(session), std::move(st), std::move(rater));
  ctx_.cv.wait(lk, [&] { return shown_.has_value() || phase_ == RunPhase::Idle || ctx_.stopping; });
  if (phase_ == RunPhase::Idle && !error_.empty()) throw ApiError(500, error_);
}

const RunController::Shown& RunController::require_shown_locked(const char* action) const {
  if (phase_ == RunPhase::Idle) throw ApiError(409, std::string("no run is active: start one before you ") + action);
  if (phase_ != RunPhase::Showing)
    throw ApiError(409, std::string("the next generation is being bred; ") + action + " it when it shows");
  return *shown_;
}

const evolver::Candidate& RunController::candidate_locked(const json& body) const {
  const auto id = string_field(body, "id");
  for (const auto& c : shown_->request.candidates)
    if (c.id == id) return c;
  throw ApiError(404, "no candidate '" + id + "' in generation " + std::to_string(shown_->request.generation));
}

void RunController::save_draft_locked(Draft d) {
  ctx_.store.save_draft(run_id_, shown_->request.generation, d);  // stored before it is shown
  draft_ = std::move(d);
  ctx_.changed_locked();
}

void RunController::rate_locked(const json& body) {
  require_shown_locked("rate");
  const auto& c = candidate_locked(body);
  if (!body.contains("rating")) bad("rating (an integer from 1 to 10) is required");
  const auto r = int_field(body, "rating", 1, 10);
  if (!r) bad("rating (an integer from 1 to 10) is required");
  Draft d = draft_;
  d.ratings[c.id] = static_cast<int>(*r);
  save_draft_locked(std::move(d));
}

std::pair<const evolver::Candidate*, int> RunController::sample_ref_locked(const json& body, const char* action) const {
  require_object(body);
  require_shown_locked(action);
  const auto& c = candidate_locked(body);
  const auto key = int_field(body, "key", 0, static_cast<long long>(c.keyframes.size()) - 1);
  if (!key) bad("key (the keyframe, from 0) is required");
  return {&c, static_cast<int>(*key)};
}

void RunController::add_sample_locked(const json& body) {
  const auto [c, key] = sample_ref_locked(body, "add a sample");
  if (!body.contains("positive") || !body["positive"].is_boolean()) bad("positive (true or false) is required");
  Draft d = draft_;
  d.remove_sample(c->id, key);  // a keyframe is one sample: given again, it is replaced
  d.samples.push_back({c->id, key, body["positive"].get<bool>()});
  save_draft_locked(std::move(d));
}

void RunController::remove_sample_locked(const json& body) {
  const auto [c, key] = sample_ref_locked(body, "remove a sample");
  Draft d = draft_;
  if (!d.remove_sample(c->id, key))
    throw ApiError(404, "key " + std::to_string(key) + " of " + c->id + " is not among this generation's samples");
  save_draft_locked(std::move(d));
}

void RunController::retrain_locked() {
  const auto& sh = require_shown_locked("retrain");
  if (ctx_.stopping) throw ApiError(409, "the studio is stopping");
  if (!settings_.ga.use_surrogate) throw ApiError(409, "this run does not use a surrogate");
  if (training_) throw ApiError(409, "the surrogate is already retraining");
  const Emotion e = settings_.ga.emotion;
  auto samples = ctx_.store.samples(e);
  for (const auto& s : draft_.samples) {
    for (const auto& c : sh.request.candidates)
      if (c.id == s.id) samples.push_back({c.keyframes.at(static_cast<std::size_t>(s.key)), s.positive, "draft"});
  }
  if (trainer_.joinable()) trainer_.join();  // finished: training_ is false
  training_ = true;
  train_epoch_ = 0;
  train_max_ = settings_.train.max_epochs;
  ctx_.changed_locked();
  const int generation = sh.request.generation;
  const std::string run = run_id_;
  evolver::TrainOptions opts = settings_.train;
  const int inputs = static_cast<int>(settings_.controls.size());
  trainer_ = std::thread([this, e, samples = std::move(samples), generation, run, opts, inputs]() mutable {
    opts.progress = [this](int epoch, int max) {
      std::lock_guard plk(ctx_.mu);
      train_epoch_ = epoch;
      train_max_ = max;
      if (epoch % 50 == 0) ctx_.changed_locked();
    };
    try {
      evolver::SurrogateReport rep;
      auto net = evolver::Surrogate::train(e, samples, inputs, opts, &rep);
      std::lock_guard tlk(ctx_.mu);
      evolver::StoredSurrogate stored{ctx_.store.save_surrogate(e, net, rep.to_json()), {}, rep.to_json()};
      // Into the generation's stored draft even if the studio is stopping meanwhile
      // (the run resumes with it); into the page's state if it is still on show.
      auto d = ctx_.store.draft(run, generation).value_or(Draft{});
      d.surrogate = SurrogateSummary::of(stored);
      ctx_.store.save_draft(run, generation, d);
      if (phase_ != RunPhase::Idle && run_id_ == run && shown_ && shown_->request.generation == generation)
        draft_.surrogate = d.surrogate;
      training_ = false;
      ctx_.changed_locked();
    } catch (const std::exception& ex) {
      std::lock_guard tlk(ctx_.mu);
      error_ = std::string("retraining failed: ") + ex.what();
      training_ = false;
      ctx_.changed_locked();
    }
  });
}

evolver::RateReply RunController::reply_locked(Decision d, bool require_all) const {
  evolver::RateReply r;
  r.decision = d;
  std::string unrated;
  for (std::size_t i = 0; i < shown_->request.candidates.size(); ++i) {
    const auto it = draft_.ratings.find(shown_->request.candidates[i].id);
    if (it != draft_.ratings.end())
      r.ratings.push_back(it->second);
    else
      unrated += (unrated.empty() ? "" : ", ") + std::to_string(i + 1);
  }
  if (!unrated.empty()) {
    if (require_all) bad("rate every candidate first (unrated: " + unrated + ")");
    r.ratings.clear();
  }
  for (const auto& s : draft_.samples) (s.positive ? r.add_positive : r.add_negative).push_back({s.id, s.key});
  if (draft_.surrogate) r.surrogate_id = draft_.surrogate->id;
  return r;
}

double RunController::submit_locked(Decision d, std::unique_lock<std::mutex>& lk) {
  require_shown_locked(d == Decision::Continue ? "go on" : d == Decision::Satisfied ? "finish" : "abort");
  if (training_) throw ApiError(409, "the surrogate is retraining; wait until it is done");
  auto reply = reply_locked(d, d != Decision::Abort);
  const auto t0 = std::chrono::steady_clock::now();
  const auto serial = generation_serial_;
  reply_ = std::move(reply);
  enter_locked(RunPhase::Breeding);
  ctx_.changed_locked();
  ctx_.cv.wait(lk, [&] { return generation_serial_ != serial || ctx_.stopping; });
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

double RunController::abort_locked(std::unique_lock<std::mutex>& lk) {
  if (phase_ == RunPhase::Idle) throw ApiError(409, "no run is active: start one before you abort");
  if (phase_ == RunPhase::Showing) return submit_locked(Decision::Abort, lk);
  // A generation is being bred, stored or resumed: it stops where it is and the run
  // ends aborted (worker() and Session::end_aborted).
  if (ctx_.stopping) throw ApiError(409, "the studio is stopping");
  const auto t0 = std::chrono::steady_clock::now();
  const auto serial = generation_serial_;
  if (phase_ != RunPhase::Aborting) enter_locked(RunPhase::Aborting);
  stop_.request_stop();
  ctx_.changed_locked();
  ctx_.cv.wait(lk, [&] { return generation_serial_ != serial || ctx_.stopping; });
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

double RunController::satisfied_locked(const json& body, std::unique_lock<std::mutex>& lk) {
  require_shown_locked("finish");
  std::vector<std::string> also;
  for (const auto& id : string_list(body, "also")) {
    if (std::none_of(shown_->request.candidates.begin(), shown_->request.candidates.end(),
                     [&](const evolver::Candidate& c) { return c.id == id; }))
      throw ApiError(404, "no candidate '" + id + "' in generation " + std::to_string(shown_->request.generation));
    also.push_back(id);
  }
  if (training_) throw ApiError(409, "the surrogate is retraining; wait until it is done");
  (void)reply_locked(Decision::Satisfied, true);  // every candidate rated, before anything is stored
  Draft d = draft_;
  d.also = std::move(also);
  d.exported = DraftExport{true, {}, {}};
  save_draft_locked(std::move(d));
  return submit_locked(Decision::Satisfied, lk);
}

}  // namespace mien::studio
