// session.cpp — the IGA run loop with durable recording and resume (see session.hpp).
#include "mien/evolver/session.hpp"

#include <algorithm>
#include <limits>
#include <map>

#include "mien/evolver/apex.hpp"
#include "mien/evolver/controls.hpp"
#include "mien/evolver/mien_population.hpp"

namespace mien::evolver {

nlohmann::json RunSettings::to_json() const {
  auto j = ga.to_json();
  j["controls"] = controls.empty() ? default_controls() : controls;
  j["train"] = train.to_json();
  j["fps"] = fps;
  j["frames_per_key"] = frames_per_key;
  j["hold_frames"] = hold_frames;
  if (!start.empty()) {
    auto& arr = j["start"] = nlohmann::json::array();
    for (const auto& f : start) arr.push_back({{"source", f.source}, {"w", f.w}});
  }
  return j;
}

RunSettings RunSettings::from_json(const nlohmann::json& j) {
  RunSettings s;
  s.ga = GaParams::from_json(j);
  s.controls = j.value("controls", default_controls());
  if (j.contains("train")) {
    const auto& t = j.at("train");
    s.train.hidden = t.value("hidden", s.train.hidden);
    s.train.desired_mse = t.value("desired_mse", s.train.desired_mse);
    s.train.max_epochs = t.value("max_epochs", s.train.max_epochs);
    s.train.test_fraction = t.value("test_fraction", s.train.test_fraction);
    s.train.seed = t.value("seed", s.train.seed);
  }
  s.fps = j.value("fps", s.fps);
  s.frames_per_key = j.value("frames_per_key", s.frames_per_key);
  s.hold_frames = j.value("hold_frames", s.hold_frames);
  if (j.contains("start"))
    for (const auto& f : j.at("start")) s.start.push_back({f.at("source").get<std::string>(), f.at("w").get<std::vector<float>>()});
  return s;
}

RunResult RunOutcome::result() const {
  RunResult r;
  r.generations = generations;
  r.ratings = ratings;
  r.satisfaction = satisfaction;
  r.best = best;
  r.history = history;
  return r;
}

nlohmann::json RunOutcome::to_json() const {
  nlohmann::json j = result().to_json();
  j["run_id"] = run_id;
  j["status"] = to_string(status);
  return j;
}

RunOutcome RunOutcome::from_stored(const RunRecord& run, std::vector<RatedCandidate> rated) {
  RunOutcome o;
  o.run_id = run.id;
  o.status = run.status;
  o.rated = std::move(rated);
  if (!run.result) return o;
  o.generations = run.result->generations;
  o.ratings = run.result->ratings;
  o.satisfaction = run.result->satisfaction;
  o.best = run.result->best;
  o.history = run.result->history;
  return o;
}

Session::Session(RunSettings settings, Rater& rater, Store* store)
    : settings_(std::move(settings)), rater_(&rater), store_(store) {
  if (settings_.controls.empty()) settings_.controls = default_controls();
}

Session::Session(RunSettings settings, Rater& rater, Store* store, Surrogate surrogate,
                 std::int64_t surrogate_id, std::vector<FaceSample> samples)
    : Session(std::move(settings), rater, store) {
  surrogate_ = std::move(surrogate);
  surrogate_id_ = surrogate_id;
  samples_ = std::move(samples);
  if (settings_.ga.use_surrogate && !surrogate_.valid())
    throw std::invalid_argument("the run uses a surrogate but none was given");
  pop_ = make_strategy(settings_.ga, settings_.controls, settings_.start);
  if (store_) run_id_ = store_->create_run(settings_.ga.emotion, settings_.to_json(), rater.name(), surrogate_id_);
}

Session Session::resume(Store& store, const std::string& run_id, Rater& rater, const RunStop& stop) {
  auto rec = store.run(run_id);
  if (!rec) throw StoreError(store.path().string() + ": no run '" + run_id + "'");
  if (rec->status != RunStatus::Running)
    throw StoreError(store.path().string() + ": run " + run_id + " is already " + to_string(rec->status));
  Session s(RunSettings::from_json(rec->params), rater, &store);
  s.run_id_ = run_id;
  s.surrogate_id_ = rec->surrogate_id;
  if (s.settings_.ga.use_surrogate) {
    auto net = rec->surrogate_id > 0 ? store.surrogate(rec->surrogate_id) : std::nullopt;
    if (!net) throw StoreError(store.path().string() + ": run " + run_id + " has lost its surrogate");
    s.surrogate_ = std::move(net->net);
  }
  stop.check("restoring");
  auto snap = store.last_generation(run_id, stop);
  if (!snap) {
    s.pop_ = make_strategy(s.settings_.ga, s.settings_.controls, s.settings_.start);
  } else {
    s.pop_ = restore_strategy(s.settings_.ga, s.settings_.controls, s.settings_.start, snap->generation,
                              std::move(snap->members), std::move(snap->archive), snap->next_id, stop);
    s.resumed_ = true;
  }
  // The generations rated before the restart stay in the run's history, with the figures
  // the stored ratings give (their surrogate figures were not stored with the run).
  s.outcome_ = stored_outcome(store, run_id, snap ? snap->generation : 0);
  return s;
}

// The outcome of run `run_id` as its stored ratings give it: every rated candidate, the
// generations shown, and a ratings-only report of each generation rated before `before`.
RunOutcome Session::stored_outcome(Store& store, const std::string& run_id, int before) {
  RunOutcome o;
  o.run_id = run_id;
  o.rated = store.rated(run_id);
  for (const auto& r : o.rated) o.generations = std::max(o.generations, r.generation);
  std::map<int, std::vector<int>> earlier;
  for (const auto& r : o.rated)
    if (r.generation < before) earlier[r.generation].push_back(r.rating);
  for (const auto& [gen, ratings] : earlier) {
    GenerationReport rep;
    rep.generation = gen;
    rep.ratings_only = true;
    rep.set_subjective(ratings);
    o.history.push_back(rep);
  }
  return o;
}

RunOutcome Session::end_aborted(Store& store, const std::string& run_id) {
  auto rec = store.run(run_id);
  if (!rec) throw StoreError(store.path().string() + ": no run '" + run_id + "'");
  if (rec->status != RunStatus::Running)
    throw StoreError(store.path().string() + ": run " + run_id + " is already " + to_string(rec->status));
  RunOutcome o = stored_outcome(store, run_id, std::numeric_limits<int>::max());
  // The best of the last rated generation, first rated on ties (as run() picks it).
  for (const auto& r : o.rated)
    if (r.generation == o.generations && (!o.best || r.rating > o.best->rating)) o.best = r;
  if (o.best) o.satisfaction = o.best->rating;
  o.status = RunStatus::Aborted;
  o.ratings = store.rating_count(run_id);
  store.finish_run(run_id, o.status, o.result());
  return o;
}

RunOutcome Session::end_aborted() {
  outcome_.run_id = run_id_;
  outcome_.status = RunStatus::Aborted;
  if (store_) {
    outcome_.ratings = store_->rating_count(run_id_);
    store_->finish_run(run_id_, outcome_.status, outcome_.result());
  }
  rater_->done(outcome_.to_json());
  return outcome_;
}

// `mien`: every rating is training data. A rated candidate's apex key (its strongest
// key) becomes a positive sample at kPositiveRating or more and a negative one at
// kNegativeRating or less, unless the rater already added a key of it; the samples
// are stored with the reply and so feed the emotion's next surrogate.
void Session::add_rated_samples(const RateRequest& req, RateReply& reply) {
  rated_samples_ = 0;
  if (reply.ratings.empty()) return;
  auto named = [](const std::vector<SampleRef>& refs, const std::string& id) {
    return std::any_of(refs.begin(), refs.end(), [&](const SampleRef& r) { return r.id == id; });
  };
  for (std::size_t k = 0; k < req.candidates.size(); ++k) {
    const auto& c = req.candidates[k];
    const int r = reply.ratings[k];
    if ((r > kNegativeRating && r < kPositiveRating) || c.keyframes.empty()) continue;
    if (named(reply.add_positive, c.id) || named(reply.add_negative, c.id)) continue;
    const int apex = static_cast<int>(strongest_key(c.keyframes));
    (r >= kPositiveRating ? reply.add_positive : reply.add_negative).push_back({c.id, apex});
    ++rated_samples_;
  }
}

RunOutcome Session::run(const ProgressFn& progress, const RunStop& stop) {
  RunPopulation& pop = *pop_;
  const auto& ga = settings_.ga;
  outcome_.run_id = run_id_;
  if (store_ && samples_.empty()) samples_ = store_->samples(ga.emotion);

  for (;;) {
    const int gen = pop.generation();
    stop.check("scoring");
    pop.score(surrogate_.valid() ? &surrogate_ : nullptr, stop);
    if (store_ && !resumed_) store_->save_generation(run_id_, {gen, pop.next_id(), pop.members(), pop.archive()}, stop);
    resumed_ = false;

    const auto shown = pop.shown(stop);
    stop.check("choosing the shown");
    RateRequest req;
    req.emotion = ga.emotion;
    req.generation = gen;
    req.controls = settings_.controls;
    req.fps = settings_.fps;
    req.frames_per_key = settings_.frames_per_key;
    req.hold_frames = settings_.hold_frames;
    std::vector<float> scores;
    for (auto i : shown) {
      const auto& c = pop.members()[i];
      req.candidates.push_back({c.name(), c.keyframes(), c.surrogate});
      scores.push_back(c.surrogate);
    }

    RateReply reply;
    std::optional<StoredReply> stored = store_ ? store_->reply(run_id_, gen) : std::nullopt;
    if (stored) {
      reply = stored->reply;  // acknowledged before an interruption: not asked again
    } else {
      reply = rater_->rate(req);
      check_reply(req, reply);
      if (ga.strategy == Strategy::Mien) add_rated_samples(req, reply);
      if (store_) store_->save_reply(run_id_, ga.emotion, gen, req.candidates, scores, reply);
      for (std::size_t k = 0; k < reply.ratings.size(); ++k)
        outcome_.rated.push_back({gen, req.candidates[k].id, reply.ratings[k], scores[k], req.candidates[k].keyframes});
    }
    outcome_.generations = gen;
    outcome_.ratings += stored ? 0 : static_cast<int>(reply.ratings.size());
    for (std::size_t k = 0; k < reply.ratings.size(); ++k) pop.rate(shown[k], reply.ratings[k]);

    GenerationReport rep;
    rep.generation = gen;
    rep.decision = reply.decision;
    {
      std::vector<std::vector<float>> poses;
      for (const auto& c : req.candidates) poses.push_back(apex_pose(settings_.controls, c.keyframes));
      rep.min_distance = poses.size() < 2 ? 0.0 : min_pairwise_distance(poses);
      rep.min_visible = poses.size() < 2 ? 0.0 : visible_measure(settings_.controls).min_pairwise(poses);
    }
    rep.rated_samples = rated_samples_;
    rated_samples_ = 0;
    rep.set_subjective(reply.ratings);
    const auto st = pop.stats();
    rep.best_surrogate = st.best_surrogate;
    rep.mean_surrogate = st.mean_surrogate;

    // Face samples the rater added (already stored with the reply) and retraining.
    for (const auto* list : {&reply.add_positive, &reply.add_negative}) {
      for (const auto& ref : *list) {
        for (const auto& c : req.candidates)
          if (c.id == ref.id)
            samples_.push_back({c.keyframes[static_cast<std::size_t>(ref.key)], list == &reply.add_positive,
                                run_sample_source(run_id_, gen, c.id, ref.key)});
      }
    }
    if (reply.surrogate_id > 0 && ga.use_surrogate) {
      // The rater trained it while the generation was on show (the studio).
      auto net = store_ ? store_->surrogate(reply.surrogate_id) : std::nullopt;
      if (!net || net->net.inputs() != static_cast<int>(settings_.controls.size()))
        throw RaterError("the reply names surrogate " + std::to_string(reply.surrogate_id) +
                         ", which the project does not have for these controls");
      surrogate_ = std::move(net->net);
      surrogate_id_ = reply.surrogate_id;
      store_->set_run_surrogate(run_id_, surrogate_id_);
      for (auto& m : pop.members()) m.surrogate = -1.0f;
      rep.retrained = true;
    } else if (reply.retrain && ga.use_surrogate) {
      SurrogateReport sr;
      TrainOptions t = settings_.train;
      surrogate_ = Surrogate::train(ga.emotion, samples_, static_cast<int>(settings_.controls.size()), t, &sr);
      if (store_) {
        surrogate_id_ = store_->save_surrogate(ga.emotion, surrogate_, sr.to_json());
        store_->set_run_surrogate(run_id_, surrogate_id_);
      }
      for (auto& m : pop.members()) m.surrogate = -1.0f;  // rescored by the new net
      rep.retrained = true;
    }
    outcome_.history.push_back(rep);
    if (progress) progress(rep);

    // The best of this generation: highest rating, first shown on ties (an abort
    // before rating leaves the previous generation's best).
    if (!reply.ratings.empty()) {
      std::size_t best_k = 0;
      for (std::size_t k = 1; k < shown.size(); ++k)
        if (reply.ratings[k] > reply.ratings[best_k]) best_k = k;
      outcome_.satisfaction = reply.ratings[best_k];
      outcome_.best = RatedCandidate{gen, req.candidates[best_k].id, reply.ratings[best_k], scores[best_k],
                                     req.candidates[best_k].keyframes};
    }

    if (reply.decision == Decision::Satisfied) outcome_.status = RunStatus::Converged;
    else if (reply.decision == Decision::Abort) outcome_.status = RunStatus::Aborted;
    else if (gen >= ga.max_generations) outcome_.status = RunStatus::Limit;
    if (outcome_.status != RunStatus::Running) break;
    stop.check("breeding");
    pop.next_generation(stop);
  }

  if (store_) {
    outcome_.ratings = store_->rating_count(run_id_);
    store_->finish_run(run_id_, outcome_.status, outcome_.result());
  }
  rater_->done(outcome_.to_json());
  return outcome_;
}

}  // namespace mien::evolver
