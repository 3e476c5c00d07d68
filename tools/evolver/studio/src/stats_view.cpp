// stats_view.cpp — every run's figures per generation and each emotion's latest
// surrogate with its ROC, for the stats page (see views.hpp).
#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "draft.hpp"
#include "mien/evolver/session.hpp"
#include "views.hpp"

namespace mien::studio {

using nlohmann::json;

json stats_view_locked(Context& ctx) {
  auto& store = ctx.store;
  json runs = json::array();
  for (const auto& r : store.runs()) {
    json history = json::array();
    int satisfaction = 0, generations = 0;
    if (r.result.is_object() && r.result.contains("history")) {
      history = r.result["history"];
      satisfaction = r.result.value("satisfaction", 0);
      generations = r.result.value("generations", 0);
    } else {
      // Still running (or failed): each rated generation's report from its draft (the
      // studio's runs), else the subjective figures from the stored ratings.
      std::map<int, std::vector<int>> by_gen;
      for (const auto& c : store.rated(r.id)) by_gen[c.generation].push_back(c.rating);
      for (const auto& [gen, ratings] : by_gen) {
        const auto stored = store.draft(r.id, gen);
        const auto d = stored ? Draft::from_json(*stored) : Draft{};
        if (!d.report.is_null()) {
          history.push_back(d.report);
        } else {
          evolver::GenerationReport rep;
          rep.generation = gen;
          rep.ratings_only = true;
          rep.set_subjective(ratings);
          history.push_back(rep.to_json());
        }
        satisfaction = *std::max_element(ratings.begin(), ratings.end());
        generations = gen;
      }
    }
    // A run stored without a strategy is a seed run (GaParams' default).
    const json& p = r.params;
    const std::string strategy = p.is_object() && p.contains("strategy") && p["strategy"].is_string()
                                     ? p["strategy"].get<std::string>()
                                     : "seed";
    const json population = p.is_object() && p.contains("population") ? p["population"] : json();
    runs.push_back({{"id", r.id},
                    {"emotion", std::string(name_of(r.emotion))},
                    {"strategy", strategy},
                    {"population", population},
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
      auto j = SurrogateSummary::of(*s).to_json();
      j["roc"] = s->report.value("roc", json::array());
      surrogates[std::string(name_of(e))] = j;
    }
  }
  return {{"runs", runs}, {"surrogates", surrogates}};
}

}  // namespace mien::studio
