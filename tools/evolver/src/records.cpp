// records.cpp — RunStatus's words, the run-sample source id, and the one JSON form of
// each record kept as JSON: GenerationReport, RunResult, PendingExport (see records.hpp).
#include "mien/evolver/records.hpp"

#include <algorithm>
#include <array>
#include <ostream>
#include <utility>

namespace mien::evolver {

namespace {
constexpr std::array<std::pair<RunStatus, const char*>, 5> kStatusWords{{
    {RunStatus::Running, "running"},
    {RunStatus::Converged, "converged"},
    {RunStatus::Aborted, "aborted"},
    {RunStatus::Limit, "limit"},
    {RunStatus::Failed, "failed"},
}};
}  // namespace

const char* to_string(RunStatus s) {
  for (const auto& [status, word] : kStatusWords)
    if (status == s) return word;
  return "running";
}

bool parse_run_status(std::string_view text, RunStatus& out) {
  for (const auto& [status, word] : kStatusWords) {
    if (text == word) {
      out = status;
      return true;
    }
  }
  return false;
}

std::ostream& operator<<(std::ostream& os, RunStatus s) { return os << to_string(s); }

std::string run_sample_source(const std::string& run_id, int generation, const std::string& candidate, int key) {
  return "run:" + run_id + "/g" + std::to_string(generation) + "/" + candidate + "/k" + std::to_string(key);
}

void GenerationReport::set_subjective(const std::vector<int>& ratings) {
  best_subjective = 0;
  double sum = 0;
  for (int r : ratings) {
    best_subjective = std::max(best_subjective, r);
    sum += r;
  }
  mean_subjective = ratings.empty() ? 0 : sum / static_cast<double>(ratings.size());
}

nlohmann::json GenerationReport::to_json() const {
  const auto known = [this](const auto& v) { return ratings_only ? nlohmann::json() : nlohmann::json(v); };
  return {{"generation", generation}, {"best_subjective", best_subjective},
          {"mean_subjective", mean_subjective}, {"best_surrogate", known(best_surrogate)},
          {"mean_surrogate", known(mean_surrogate)}, {"decision", known(to_string(decision))},
          {"retrained", retrained}, {"min_distance", known(min_distance)}, {"min_visible", known(min_visible)},
          {"rated_samples", known(rated_samples)}};
}

GenerationReport GenerationReport::from_json(const nlohmann::json& j) {
  GenerationReport r;
  if (!j.is_object()) return r;
  const auto get = [&j](const char* key, auto fallback) {
    const auto it = j.find(key);
    return it == j.end() || it->is_null() ? fallback : it->template get<decltype(fallback)>();
  };
  r.generation = get("generation", 0);
  r.best_subjective = get("best_subjective", 0);
  r.mean_subjective = get("mean_subjective", 0.0);
  r.ratings_only = j.contains("best_surrogate") && j["best_surrogate"].is_null();
  r.best_surrogate = get("best_surrogate", 0.0);
  r.mean_surrogate = get("mean_surrogate", 0.0);
  const std::string d = get("decision", std::string());
  for (Decision k : {Decision::Continue, Decision::Satisfied, Decision::Abort})
    if (d == to_string(k)) r.decision = k;
  r.retrained = get("retrained", false);
  r.min_distance = get("min_distance", 0.0);
  r.min_visible = get("min_visible", 0.0);
  r.rated_samples = get("rated_samples", 0);
  return r;
}

RunResult RunResult::failed(std::string error) {
  RunResult r;
  r.error = std::move(error);
  return r;
}

nlohmann::json RunResult::to_json() const {
  if (!error.empty()) return {{"error", error}};
  nlohmann::json h = nlohmann::json::array();
  for (const auto& g : history) h.push_back(g.to_json());
  nlohmann::json j{{"generations", generations}, {"ratings", ratings}, {"satisfaction", satisfaction}, {"history", h}};
  if (best)
    j["best"] = {{"id", best->id}, {"generation", best->generation}, {"rating", best->rating},
                 {"surrogate", best->surrogate}, {"keyframes", best->keyframes}};
  return j;
}

RunResult RunResult::from_json(const nlohmann::json& j) {
  RunResult r;
  if (!j.is_object()) return r;
  r.error = j.value("error", std::string());
  r.generations = j.value("generations", 0);
  r.ratings = j.value("ratings", 0);
  r.satisfaction = j.value("satisfaction", 0);
  if (j.contains("history") && j["history"].is_array())
    for (const auto& h : j["history"]) r.history.push_back(GenerationReport::from_json(h));
  if (j.contains("best") && j["best"].is_object()) {
    const auto& b = j["best"];
    r.best = RatedCandidate{b.value("generation", r.generations), b.value("id", std::string()), b.value("rating", 0),
                            b.value("surrogate", -1.0f), b.value("keyframes", std::vector<std::vector<float>>{})};
  }
  return r;
}

nlohmann::json PendingExport::to_json() const {
  return {{"bank", bank}, {"top_k", top_k}, {"min_rating", min_rating}, {"min_distance", min_distance},
          {"bank_name", bank_name}};
}

PendingExport PendingExport::from_json(const nlohmann::json& j) {
  PendingExport p;
  if (!j.is_object()) return p;
  p.bank = j.value("bank", p.bank);
  p.top_k = j.value("top_k", p.top_k);
  p.min_rating = j.value("min_rating", p.min_rating);
  p.min_distance = j.value("min_distance", p.min_distance);
  p.bank_name = j.value("bank_name", p.bank_name);
  return p;
}

}  // namespace mien::evolver
