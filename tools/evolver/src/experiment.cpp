// experiment.cpp — the Table 29 parameter study with simulated users (see experiment.hpp).
#include "mien/evolver/experiment.hpp"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <functional>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "mien/evolver/apex.hpp"
#include "mien/evolver/controls.hpp"
#include "mien/evolver/session.hpp"

namespace mien::evolver {

std::vector<StudyRow> table29_rows() {
  using E = Emotion;
  std::vector<StudyRow> r = {
      {"T29.1", E::Happiness, 20, 5, 4, true, 0.30, 2.6},
      {"T29.2", E::Happiness, 20, 3, 4, true, 0.30, 2.8},
      {"T29.3", E::Happiness, 100, 7, 4, true, 0.00, 1.0},
      {"T29.4", E::Happiness, 100, 5, 4, true, 0.50, 3.8},
      {"T29.5", E::Happiness, 100, 3, 4, true, 0.30, 2.9},
      {"T29.6", E::Sadness, 20, 5, 4, true, 0.70, 5.7},
      {"T29.7", E::Sadness, 100, 5, 4, true, 0.50, 4.9},
      {"T29.8", E::Sadness, 100, 5, 8, true, 0.80, 6.6},
      {"T29.9", E::Anger, 100, 5, 4, true, 0.70, 5.3},
      {"T29.10", E::Anger, 100, 5, 6, true, 0.60, 5.0},
      {"T29.11", E::Anger, 100, 5, 8, true, 1.00, 7.0},
      {"T29.12", E::Disgust, 20, 5, 8, true, 0.40, 7.25},
      {"T29.13", E::Disgust, 100, 5, 8, true, 0.80, 6.7},
      {"T29.14", E::Happiness, 100, 5, 8, true, 0.70, 5.6},
      {"T29.15", E::Sadness, 100, 5, 8, true, 0.70, 6.0},
      {"T29.16", E::Anger, 100, 5, 8, true, 1.00, 7.0},
      {"T29.17", E::Disgust, 100, 5, 8, true, 0.80, 6.7},
      {"T29.18", E::Fear, 100, 5, 8, true, 1.00, 8.5},
      {"T29.19", E::Surprise, 100, 5, 8, true, 0.90, 6.1},
  };
  for (Emotion e : kBasicEmotions)
    r.push_back({"off." + std::string(name_of(e)), e, 100, 5, 8, false, -1, -1});
  return r;
}

StudyResult run_study(const StudyOptions& options, std::vector<StudyRow> rows) {
  if (rows.empty()) rows = table29_rows();
  const auto& controls = default_controls();
  StudyResult result;

  // One classifier per emotion that any row needs, trained once on the starter data.
  std::map<Emotion, Surrogate> nets;
  for (const auto& row : rows) {
    if (nets.count(row.emotion)) continue;
    SurrogateReport rep;
    nets.emplace(row.emotion, Surrogate::train(row.emotion, starter_samples(row.emotion, controls),
                                               static_cast<int>(controls.size()), options.train, &rep));
    result.surrogates.push_back(rep);
  }

  struct Job { std::size_t row; int user; };
  std::vector<Job> jobs;
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (int u = 0; u < options.runs; ++u) jobs.push_back({r, u});
  std::vector<RunOutcome> outcomes(jobs.size());
  std::atomic<std::size_t> next{0};
  std::mutex clone_mutex;  // fann_copy reads the source net; keep copies serialised

  auto worker = [&] {
    for (;;) {
      const std::size_t j = next.fetch_add(1);
      if (j >= jobs.size()) return;
      const auto& row = rows[jobs[j].row];
      const std::uint64_t user_seed = options.seed + static_cast<std::uint64_t>(jobs[j].user);
      RunSettings s;
      s.ga.emotion = row.emotion;
      s.ga.population = row.population;
      s.ga.random_controls = row.random_controls;
      s.ga.tournament = row.tournament;
      s.ga.use_surrogate = row.use_surrogate;
      s.ga.max_generations = options.max_generations;
      s.ga.scale = options.scale;
      s.ga.seed = user_seed * 7919 + 17;  // the GA's own stream, independent of the user's
      s.controls = controls;
      SimUserOptions u = options.user;
      u.seed = user_seed;
      SimRater rater(row.emotion, controls, u);
      Surrogate net;
      if (row.use_surrogate) {
        std::lock_guard<std::mutex> lock(clone_mutex);
        net = nets.at(row.emotion).clone();
      }
      Session session(s, rater, nullptr, std::move(net), 0);
      outcomes[j] = session.run();
    }
  };
  std::vector<std::thread> threads;
  for (int t = 0; t < std::max(1, options.jobs); ++t) threads.emplace_back(worker);
  for (auto& t : threads) t.join();

  for (std::size_t r = 0; r < rows.size(); ++r) {
    RowResult rr;
    rr.row = rows[r];
    double sat = 0, gens = 0, ratings_conv = 0, best_sur = 0, sat_conv = 0;
    for (std::size_t j = 0; j < jobs.size(); ++j) {
      if (jobs[j].row != r) continue;
      const auto& o = outcomes[j];
      ++rr.runs;
      sat += o.satisfaction;
      gens += o.generations;
      if (!o.history.empty()) best_sur += o.history.back().best_surrogate;
      if (o.status == RunStatus::Converged) {
        ++rr.converged;
        ratings_conv += o.ratings;
        sat_conv += o.satisfaction;
      }
    }
    if (rr.runs) {
      rr.convergence_rate = static_cast<double>(rr.converged) / rr.runs;
      rr.mean_satisfaction = sat / rr.runs;
      rr.mean_generations = gens / rr.runs;
      rr.mean_best_surrogate = best_sur / rr.runs;
    }
    if (rr.converged) {
      rr.mean_ratings_to_convergence = ratings_conv / rr.converged;
      rr.mean_satisfaction_converged = sat_conv / rr.converged;
    }
    result.rows.push_back(rr);
  }
  return result;
}

nlohmann::json StudyResult::to_json() const {
  nlohmann::json rs = nlohmann::json::array();
  for (const auto& r : rows)
    rs.push_back({{"row", r.row.label}, {"emotion", std::string(name_of(r.row.emotion))},
                  {"population", r.row.population}, {"random_controls", r.row.random_controls},
                  {"tournament", r.row.tournament}, {"surrogate", r.row.use_surrogate},
                  {"runs", r.runs}, {"converged", r.converged},
                  {"convergence_rate", r.convergence_rate}, {"mean_satisfaction", r.mean_satisfaction},
                  {"mean_satisfaction_converged", r.mean_satisfaction_converged},
                  {"mean_generations", r.mean_generations},
                  {"mean_ratings_to_convergence", r.mean_ratings_to_convergence},
                  {"mean_best_surrogate", r.mean_best_surrogate},
                  {"paper_convergence_rate", r.row.paper_convergence < 0 ? nlohmann::json() : nlohmann::json(r.row.paper_convergence)},
                  {"paper_satisfaction", r.row.paper_satisfaction < 0 ? nlohmann::json() : nlohmann::json(r.row.paper_satisfaction)}});
  nlohmann::json ss = nlohmann::json::array();
  for (const auto& s : surrogates) ss.push_back(s.to_json());
  return {{"rows", rs}, {"surrogates", ss}};
}

std::string StudyResult::to_csv() const {
  std::ostringstream o;
  o << "row,emotion,population,random_controls,tournament,surrogate,runs,converged,convergence_rate,"
       "mean_satisfaction,mean_satisfaction_converged,mean_generations,mean_ratings_to_convergence,"
       "mean_best_surrogate,"
       "paper_convergence_rate,paper_satisfaction\n";
  for (const auto& r : rows) {
    char buf[512];
    std::snprintf(buf, sizeof buf, "%s,%s,%d,%d,%d,%s,%d,%d,%.3f,%.3f,%.3f,%.3f,%.2f,%.3f,", r.row.label.c_str(),
                  std::string(name_of(r.row.emotion)).c_str(), r.row.population, r.row.random_controls,
                  r.row.tournament, r.row.use_surrogate ? "on" : "off", r.runs, r.converged,
                  r.convergence_rate, r.mean_satisfaction, r.mean_satisfaction_converged, r.mean_generations,
                  r.mean_ratings_to_convergence, r.mean_best_surrogate);
    o << buf;
    if (r.row.paper_convergence >= 0) o << r.row.paper_convergence;
    o << ',';
    if (r.row.paper_satisfaction >= 0) o << r.row.paper_satisfaction;
    o << '\n';
  }
  return o.str();
}

std::string StudyResult::to_table() const {
  std::ostringstream o;
  o << "row            emotion    pop  n_r  tourn  surr |  conv  (paper) |  satis (paper) |  gens  ratings-to-conv\n";
  o << "-------------  ---------  ---  ---  -----  ---- | -------------- | -------------- | -----  ---------------\n";
  for (const auto& r : rows) {
    char paper_c[16] = "    -", paper_s[16] = "    -";
    if (r.row.paper_convergence >= 0) std::snprintf(paper_c, sizeof paper_c, "%4.0f%%", r.row.paper_convergence * 100);
    if (r.row.paper_satisfaction >= 0) std::snprintf(paper_s, sizeof paper_s, "%5.2f", r.row.paper_satisfaction);
    char buf[256];
    std::snprintf(buf, sizeof buf, "%-13s  %-9s  %3d  %3d  %5d  %-4s |  %3.0f%%  (%s) |  %5.2f (%s) | %5.2f  %15.1f\n",
                  r.row.label.c_str(), std::string(name_of(r.row.emotion)).c_str(), r.row.population,
                  r.row.random_controls, r.row.tournament, r.row.use_surrogate ? "on" : "off",
                  r.convergence_rate * 100, paper_c, r.mean_satisfaction, paper_s, r.mean_generations,
                  r.mean_ratings_to_convergence);
    o << buf;
  }
  return o.str();
}

namespace {

// Runs `count` jobs on `jobs` threads.
void parallel_for(std::size_t count, int jobs, const std::function<void(std::size_t)>& body) {
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t j; (j = next.fetch_add(1)) < count;) body(j);
  };
  std::vector<std::thread> threads;
  for (int t = 0; t < std::max(1, jobs); ++t) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  // Linear interpolation between closest ranks (type 7, as R's and numpy's default).
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(pos);
  const auto hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

}  // namespace

ComparisonResult run_comparison(const ComparisonOptions& options) {
  const auto& controls = default_controls();
  ComparisonResult result;
  result.options = options;
  std::vector<Emotion> emotions = options.emotions;
  if (emotions.empty()) emotions.assign(kBasicEmotions.begin(), kBasicEmotions.end());

  std::map<Emotion, Surrogate> nets;
  for (Emotion e : emotions) {
    SurrogateReport rep;
    nets.emplace(e, Surrogate::train(e, starter_samples(e, controls), static_cast<int>(controls.size()), options.train, &rep));
    result.surrogates.push_back(rep);
  }

  struct Job { std::size_t strategy, emotion; int user; };
  struct Outcome { RunOutcome run; int complaints = 0; };
  std::vector<Job> jobs;
  for (std::size_t s = 0; s < options.strategies.size(); ++s)
    for (std::size_t e = 0; e < emotions.size(); ++e)
      for (int u = 0; u < options.runs; ++u) jobs.push_back({s, e, u});
  std::vector<Outcome> outcomes(jobs.size());
  std::mutex clone_mutex;
  parallel_for(jobs.size(), options.jobs, [&](std::size_t j) {
    const Emotion e = emotions[jobs[j].emotion];
    const Strategy strategy = options.strategies[jobs[j].strategy];
    const std::uint64_t user_seed = options.seed + static_cast<std::uint64_t>(jobs[j].user);
    RunSettings s;
    s.ga.strategy = strategy;
    s.ga.emotion = e;
    s.ga.population = strategy == Strategy::Mien ? options.mien_population : options.seed_population;
    s.ga.max_generations = options.max_generations;
    s.ga.seed = user_seed * 7919 + 17;  // the GA's own stream, independent of the user's
    s.controls = controls;
    std::unique_ptr<Rater> rater;
    DiscerningRater* discerning = nullptr;
    if (options.user == UserModel::Discerning) {
      DiscerningOptions u = options.discerning;
      u.seed = user_seed;
      u.patience = std::max(u.patience, 1);
      auto d = std::make_unique<DiscerningRater>(e, controls, u);
      discerning = d.get();
      rater = std::move(d);
    } else {
      SimUserOptions u = options.classic;
      u.seed = user_seed;
      rater = std::make_unique<SimRater>(e, controls, u);
    }
    Surrogate net;
    {
      std::lock_guard<std::mutex> lock(clone_mutex);
      net = nets.at(e).clone();
    }
    Session session(s, *rater, nullptr, std::move(net), 0);
    outcomes[j].run = session.run();
    outcomes[j].complaints = discerning ? discerning->complaints() : 0;
  });

  for (std::size_t si = 0; si < options.strategies.size(); ++si) {
    for (std::size_t ei = 0; ei < emotions.size(); ++ei) {
      ComparisonRow row;
      row.strategy = options.strategies[si];
      row.emotion = emotions[ei];
      std::vector<double> to_conv, min_d, min_v;
      double sat = 0, complaints = 0;
      int distinct = 0, distinct_apex = 0;
      for (std::size_t j = 0; j < jobs.size(); ++j) {
        if (jobs[j].strategy != si || jobs[j].emotion != ei) continue;
        const auto& o = outcomes[j].run;
        ++row.runs;
        sat += o.satisfaction;
        complaints += outcomes[j].complaints;
        row.generations += o.generations;
        for (const auto& g : o.history) {
          min_d.push_back(g.min_distance);
          min_v.push_back(g.min_visible);
          if (g.min_distance >= kDistinctApexDistance) ++distinct_apex;
          if (g.min_visible >= kDistinctVisible) ++distinct;
        }
        if (o.status == RunStatus::Converged) {
          ++row.converged;
          to_conv.push_back(o.ratings);
        }
      }
      if (row.runs) {
        row.convergence_rate = static_cast<double>(row.converged) / row.runs;
        row.mean_satisfaction = sat / row.runs;
        row.complaints_per_run = complaints / row.runs;
      }
      row.median_ratings = quantile(to_conv, 0.5);
      row.p90_ratings = quantile(to_conv, 0.9);
      row.median_min_distance = quantile(min_d, 0.5);
      row.median_min_visible = quantile(min_v, 0.5);
      row.distinct_share = min_v.empty() ? 0 : static_cast<double>(distinct) / static_cast<double>(min_v.size());
      row.distinct_share_apex =
          min_d.empty() ? 0 : static_cast<double>(distinct_apex) / static_cast<double>(min_d.size());
      result.rows.push_back(row);
    }
  }
  return result;
}

nlohmann::json ComparisonResult::to_json() const {
  nlohmann::json rs = nlohmann::json::array();
  for (const auto& r : rows)
    rs.push_back({{"strategy", to_string(r.strategy)}, {"emotion", std::string(name_of(r.emotion))},
                  {"runs", r.runs}, {"converged", r.converged}, {"convergence_rate", r.convergence_rate},
                  {"median_ratings_to_convergence", r.median_ratings}, {"p90_ratings_to_convergence", r.p90_ratings},
                  {"mean_satisfaction", r.mean_satisfaction}, {"generations", r.generations},
                  {"distinct_share", r.distinct_share}, {"median_min_visible", r.median_min_visible},
                  {"distinct_share_apex", r.distinct_share_apex}, {"median_min_distance", r.median_min_distance},
                  {"complaints_per_run", r.complaints_per_run}});
  nlohmann::json ss = nlohmann::json::array();
  for (const auto& s : surrogates) ss.push_back(s.to_json());
  return {{"user", options.user == UserModel::Discerning ? "discerning" : "classic"},
          {"runs", options.runs}, {"seed", options.seed}, {"max_generations", options.max_generations},
          {"distinct_visible", kDistinctVisible}, {"distinct_distance", kDistinctApexDistance},
          {"rows", rs}, {"surrogates", ss}};
}

std::string ComparisonResult::to_csv() const {
  std::ostringstream o;
  o << "strategy,emotion,runs,converged,convergence_rate,median_ratings,p90_ratings,mean_satisfaction,"
       "generations,distinct_share,median_min_visible,distinct_share_apex,median_min_distance,complaints_per_run\n";
  for (const auto& r : rows) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "%s,%s,%d,%d,%.3f,%.1f,%.1f,%.3f,%d,%.3f,%.4f,%.3f,%.3f,%.3f\n",
                  to_string(r.strategy), std::string(name_of(r.emotion)).c_str(), r.runs, r.converged,
                  r.convergence_rate, r.median_ratings, r.p90_ratings, r.mean_satisfaction, r.generations,
                  r.distinct_share, r.median_min_visible, r.distinct_share_apex, r.median_min_distance,
                  r.complaints_per_run);
    o << buf;
  }
  return o.str();
}

std::string ComparisonResult::to_table() const {
  std::ostringstream o;
  o << "strategy  emotion     runs   conv  ratings-to-conv (median / p90)  satis  distinct (visible / AU)  "
       "min visible  min AU-dist  complaints/run\n";
  for (const auto& r : rows) {
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "%-8s  %-9s  %5d  %4.0f%%  %14.1f / %-14.1f  %5.2f  %9.1f%% / %6.1f%%  %11.4f  %11.3f  %14.2f\n",
                  to_string(r.strategy), std::string(name_of(r.emotion)).c_str(), r.runs, r.convergence_rate * 100,
                  r.median_ratings, r.p90_ratings, r.mean_satisfaction, r.distinct_share * 100,
                  r.distinct_share_apex * 100, r.median_min_visible, r.median_min_distance, r.complaints_per_run);
    o << buf;
  }
  return o.str();
}

std::string ComparisonResult::to_markdown() const {
  std::ostringstream o;
  o << "| strategy | emotion | runs | converged | median ratings to converge | 90th pct | satisfaction | "
       "distinct eights (visible) | median min visible distance | distinct eights (AU space) | "
       "median min AU distance | complaints / run |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : rows) {
    char buf[256];
    char med[16] = "—", p90[16] = "—";  // no converged run: no ratings to convergence
    if (r.converged > 0) {
      std::snprintf(med, sizeof med, "%.0f", r.median_ratings);
      std::snprintf(p90, sizeof p90, "%.0f", r.p90_ratings);
    }
    std::snprintf(buf, sizeof buf, "| %s | %s | %d | %.0f%% | %s | %s | %.2f | %.1f%% | %.4f | %.1f%% | %.3f | %.2f |\n",
                  to_string(r.strategy), std::string(name_of(r.emotion)).c_str(), r.runs, r.convergence_rate * 100,
                  med, p90, r.mean_satisfaction, r.distinct_share * 100, r.median_min_visible,
                  r.distinct_share_apex * 100, r.median_min_distance, r.complaints_per_run);
    o << buf;
  }
  return o.str();
}

}  // namespace mien::evolver
