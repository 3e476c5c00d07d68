// fields.cpp — request-field parsing for the studio's API (see fields.hpp).
#include "fields.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <stdexcept>

#include "mien/evolver/controls.hpp"
#include "mien/evolver/genome.hpp"

namespace mien::studio {

using nlohmann::json;

namespace {
// A caller's text as it goes into a one-line message: control characters escaped
// (a newline in a key must not break the line), long text cut at 64 characters.
std::string printable(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size() && i < 64; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n') out += "\\n";
    else if (c == '\r') out += "\\r";
    else if (c == '\t') out += "\\t";
    else if (c < 0x20 || c == 0x7f) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += hex;
    } else out += static_cast<char>(c);
  }
  if (text.size() > 64) out += "...";
  return out;
}

constexpr long long kMaxGenesPerGeneration = 2'000'000;  // ~344 MB of stored population (43 controls)

// "strategy": "mien" (the studio's default) or "seed"; missing or null: mien.
evolver::Strategy strategy_field(const json& body) {
  if (!body.contains("strategy") || body.at("strategy").is_null()) return evolver::Strategy::Mien;
  const auto& v = body.at("strategy");
  evolver::Strategy s = evolver::Strategy::Mien;
  if (!v.is_string() || !evolver::parse_strategy(v.get<std::string>(), s))
    bad("unknown strategy " + (v.is_string() ? "'" + printable(v.get<std::string>()) + "'" : printable(v.dump())) +
        " (mien or seed)");
  return s;
}
}  // namespace

void bad(const std::string& m) { throw ApiError(400, m); }

void require_object(const json& body) {
  if (!body.is_object()) bad("the body must be a JSON object");
}

std::optional<long long> int_field(const json& body, const char* key, long long lo, long long hi) {
  if (!body.contains(key) || body.at(key).is_null()) return std::nullopt;
  const auto& v = body.at(key);
  if (!v.is_number_integer() && !v.is_number_unsigned())
    bad(std::string(key) + " must be an integer from " + std::to_string(lo) + " to " + std::to_string(hi));
  if (v.is_number_unsigned() && v.get<unsigned long long>() > static_cast<unsigned long long>(hi))
    bad(std::string(key) + " must be from " + std::to_string(lo) + " to " + std::to_string(hi) + ", not " +
        std::to_string(v.get<unsigned long long>()));
  const long long x = v.is_number_unsigned() ? static_cast<long long>(v.get<unsigned long long>()) : v.get<long long>();
  if (x < lo || x > hi)
    bad(std::string(key) + " must be from " + std::to_string(lo) + " to " + std::to_string(hi) + ", not " +
        std::to_string(x));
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

Emotion emotion_field(const json& body, const char* key) {
  const auto name = string_field(body, key);
  Emotion e = Emotion::Neutral;
  if (!evolver::parse_emotion_name(name, e) || e == Emotion::Neutral)
    bad("unknown emotion '" + printable(name) + "' (anger, disgust, fear, happiness, sadness or surprise)");
  return e;
}

Keys keys_field(const json& body, std::size_t controls) {
  if (!body.contains("keyframes") || !body.at("keyframes").is_array())
    bad("keyframes (a list of keyframes) is required");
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
      if (!std::isfinite(x) || x < 0.0 || x > 1.0)
        bad("keyframe " + std::to_string(k + 1) + " has a weight outside 0..1");
      w.push_back(static_cast<float>(x));
    }
    keys.push_back(std::move(w));
  }
  return keys;
}

int default_population(evolver::Strategy s) {
  return s == evolver::Strategy::Mien ? evolver::kMienDefaultPopulation : evolver::GaParams{}.population;
}

evolver::GaParams studio_defaults() {
  evolver::GaParams g;
  g.strategy = evolver::Strategy::Mien;
  g.population = default_population(g.strategy);
  return g;
}

void check_run_keys(const json& body) {
  static const char* kKeys[] = {"strategy",   "emotion",     "population", "genes",         "random_controls",
                                "tournament", "p_crossover", "p_mutation", "elites",        "max_generations",
                                "seed",       "evolve",      "lock",       "use_surrogate", "rig"};
  for (const auto& [k, v] : body.items())
    if (std::none_of(std::begin(kKeys), std::end(kKeys), [&k = k](const char* x) { return k == x; }))
      bad("unknown run parameter '" + printable(k) + "'");
}

evolver::RunSettings run_settings_field(const json& body) {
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
  return settings;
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

}  // namespace mien::studio
