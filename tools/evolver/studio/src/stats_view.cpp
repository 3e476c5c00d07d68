// stats_view.cpp — every run's figures per generation and each emotion's latest
// surrogate with its ROC, for the stats page (see views.hpp).
#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "mien/evolver/session.hpp"
#include "views.hpp"

namespace mien::studio {

using nlohmann::json;

json stats_view_locked(Context& ctx) {
  auto& store = ctx.store;
  json runs = json::array();
  for (const auto& r : store.runs()) {
    // Each generation's report: from the run's result once it ended, else (still running,
    // failed, or rated before a restart and so missing from the resumed session's result)
    // from the generation's draft (the studio's runs), else the subjective figures from
    // the stored ratings.
    std::map<int, json> by_generation;
    int satisfaction = 0, generations = 0;
    const bool ended = r.result && r.result->error.empty();
    if (ended) {
      // (A generation known to the result only from its ratings — rated before a restart —
      // is taken from its draft below when the studio kept one.)
      for (const auto& h : r.result->history)
        if (!h.ratings_only) by_generation[h.generation] = h.to_json();
      satisfaction = r.result->satisfaction;
      generations = r.result->generations;
    }
    std::map<int, std::vector<int>> by_gen;
    for (const auto& c : store.rated(r.id)) by_gen[c.generation].push_back(c.rating);
    for (const auto& [gen, ratings] : by_gen) {
      if (!ended) {
        satisfaction = *std::max_element(ratings.begin(), ratings.end());
        generations = gen;
      }
      if (by_generation.count(gen)) continue;
      const auto d = store.draft(r.id, gen);
      if (d && d->report) {
        by_generation[gen] = d->report->to_json();
      } else {
        evolver::GenerationReport rep;
        rep.generation = gen;
        rep.ratings_only = true;
        rep.set_subjective(ratings);
        by_generation[gen] = rep.to_json();
      }
    }
    json history = json::array();
    for (auto& [gen, h] : by_generation) history.push_back(std::move(h));
    // A run stored without a strategy is a seed run (GaParams' default).
    const json& p = r.params;
    const std::string strategy = p.is_object() && p.contains("strategy") && p["strategy"].is_string()
                                     ? p["strategy"].get<std::string>()
                                     : "seed";
    const json population = p.is_object() && p.contains("population") ? p["population"] : json();
    // genes per chromosome: the surrogate's scale (0..genes), for the stats' own axis
    const json genes = p.is_object() && p.contains("genes") ? p["genes"] : json();
    runs.push_back({{"id", r.id},
                    {"emotion", std::string(name_of(r.emotion))},
                    {"strategy", strategy},
                    {"population", population},
                    {"genes", genes},
                    {"status", evolver::to_string(r.status)},
                    {"converged", r.status == evolver::RunStatus::Converged},
                    {"satisfaction", satisfaction},
                    {"generations", generations},
                    {"ratings", store.rating_count(r.id)},
                    {"rater", r.rater},
                    {"history", history}});
  }
  json surrogates = json::object();
  for (Emotion e : kBasicEmotions) {
    if (auto s = store.latest_surrogate(e)) {
      auto j = evolver::SurrogateSummary::of(*s).to_json();
      j["roc"] = s->report.value("roc", json::array());
      surrogates[std::string(name_of(e))] = j;
    }
  }
  return {{"runs", runs}, {"surrogates", surrogates}};
}

}  // namespace mien::studio
