// draft.cpp — the reply in the making and its one JSON form (see draft.hpp).
#include "mien/evolver/draft.hpp"

#include <algorithm>

namespace mien::evolver {

using nlohmann::json;

SurrogateSummary SurrogateSummary::of(const StoredSurrogate& s) {
  const auto& r = s.report;
  return {s.id, r.value("tpr", 0.0), r.value("fpr", 0.0), r.value("auc", 0.0),
          r.value("train_samples", 0) + r.value("test_samples", 0)};
}

json SurrogateSummary::to_json() const {
  return {{"id", id}, {"tpr", tpr}, {"fpr", fpr}, {"auc", auc}, {"samples", samples}};
}

SurrogateSummary SurrogateSummary::from_json(const json& j) {
  return {j.value("id", std::int64_t{0}), j.value("tpr", 0.0), j.value("fpr", 0.0), j.value("auc", 0.0),
          j.value("samples", 0)};
}

json DraftExport::to_json() const {
  if (pending) return {{"pending", true}};
  json j{{"added", added}};
  if (!error.empty()) j["error"] = error;
  return j;
}

DraftExport DraftExport::from_json(const json& j) {
  DraftExport e;
  if (!j.is_object()) return e;
  e.pending = j.value("pending", false);
  e.added = j.value("added", std::vector<std::string>{});
  e.error = j.value("error", std::string());
  return e;
}

bool Draft::remove_sample(const std::string& id, int key) {
  const auto it =
      std::remove_if(samples.begin(), samples.end(), [&](const DraftSample& s) { return s.id == id && s.key == key; });
  const bool found = it != samples.end();
  samples.erase(it, samples.end());
  return found;
}

json Draft::to_json() const {
  json list = json::array();
  for (const auto& s : samples) list.push_back({{"id", s.id}, {"key", s.key}, {"positive", s.positive}});
  json j{{"ratings", json(ratings)}, {"samples", list}};
  if (surrogate) j["surrogate"] = surrogate->to_json();
  if (report) j["report"] = report->to_json();
  if (!also.empty()) j["also"] = also;
  if (exported) j["export"] = exported->to_json();
  return j;
}

Draft Draft::from_json(const json& j) {
  Draft d;
  if (!j.is_object()) return d;
  if (j.contains("ratings") && j["ratings"].is_object())
    for (const auto& [id, r] : j["ratings"].items()) d.ratings[id] = r.get<int>();
  if (j.contains("samples") && j["samples"].is_array())
    for (const auto& s : j["samples"])
      d.samples.push_back({s.at("id").get<std::string>(), s.at("key").get<int>(), s.at("positive").get<bool>()});
  if (j.contains("surrogate") && j["surrogate"].is_object()) d.surrogate = SurrogateSummary::from_json(j["surrogate"]);
  if (j.contains("report") && j["report"].is_object()) d.report = GenerationReport::from_json(j["report"]);
  d.also = j.value("also", std::vector<std::string>{});
  if (j.contains("export") && j["export"].is_object()) d.exported = DraftExport::from_json(j["export"]);
  return d;
}

}  // namespace mien::evolver
