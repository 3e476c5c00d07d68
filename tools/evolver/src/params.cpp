// params.cpp — validation and JSON form of GaParams (see params.hpp).
#include "mien/evolver/params.hpp"

#include <limits>
#include <stdexcept>
#include <type_traits>

#include "mien/evolver/controls.hpp"

namespace mien::evolver {

const char* to_string(Strategy s) { return s == Strategy::Mien ? "mien" : "seed"; }

bool parse_strategy(const std::string& s, Strategy& out) {
  if (s == "seed") out = Strategy::Seed;
  else if (s == "mien") out = Strategy::Mien;
  else return false;
  return true;
}

const char* to_string(FitnessScale s) {
  switch (s) {
    case FitnessScale::Raw: return "raw";
    case FitnessScale::Normalized: return "normalized";
    case FitnessScale::RatedFirst: return "rated-first";
  }
  return "raw";
}
const char* to_string(SurrogateScore s) { return s == SurrogateScore::Count ? "count" : "sum"; }

bool parse_fitness_scale(const std::string& s, FitnessScale& out) {
  if (s == "raw") out = FitnessScale::Raw;
  else if (s == "normalized") out = FitnessScale::Normalized;
  else if (s == "rated-first") out = FitnessScale::RatedFirst;
  else return false;
  return true;
}
bool parse_surrogate_score(const std::string& s, SurrogateScore& out) {
  if (s == "sum") out = SurrogateScore::Sum;
  else if (s == "count") out = SurrogateScore::Count;
  else return false;
  return true;
}

void GaParams::validate() const {
  auto bad = [](const std::string& what) { throw std::invalid_argument(what); };
  auto range = [&](const char* what, long long v, long long lo, long long hi, const char* why = "") {
    if (v < lo || v > hi)
      bad(std::string(what) + " " + std::to_string(v) + " is not in " + std::to_string(lo) + ".." +
          std::to_string(hi) + why);
  };
  if (emotion == Emotion::Neutral) bad("emotion must be one of the six basic emotions");
  range("population", population, 2, kMaxPopulation, " (docs/evolver.md, \"Limits\")");
  range("genes", genes, 1, kMaxGenes, " (a bank variant has at most 64 keys)");
  if (static_cast<long long>(population) * genes > kMaxPopulationGenes)
    bad("population x genes " + std::to_string(static_cast<long long>(population) * genes) + " is over " +
        std::to_string(kMaxPopulationGenes) + " (each generation is stored whole)");
  if (random_controls < 0) bad("random controls (n_r) must be >= 0");
  range("shown (n_s)", shown, 1, population);
  range("tournament size", tournament, 1, kMaxTournament, " (docs/evolver.md, \"Limits\")");
  if (!(p_crossover >= 0.0 && p_crossover <= 1.0)) bad("p_crossover must be in [0,1]");
  if (!(p_mutation >= 0.0 && p_mutation <= 1.0)) bad("p_mutation must be in [0,1]");
  range("elites", elites, 0, population - 1);
  range("max generations", max_generations, 1, kMaxGenerations, " (docs/evolver.md, \"Limits\")");
}

nlohmann::json GaParams::to_json() const {
  return nlohmann::json{
      {"strategy", to_string(strategy)},
      {"emotion", std::string(name_of(emotion))},
      {"population", population},
      {"genes", genes},
      {"random_controls", random_controls},
      {"evolve", evolve},
      {"lock", lock},
      {"random_composites", random_composites},
      {"shown", shown},
      {"tournament", tournament},
      {"p_crossover", p_crossover},
      {"p_mutation", p_mutation},
      {"elites", elites},
      {"max_generations", max_generations},
      {"use_surrogate", use_surrogate},
      {"clones_keep_rating", clones_keep_rating},
      {"mutation_same_value", mutation_same_value},
      {"fitness_scale", to_string(scale)},
      {"surrogate_score", to_string(surrogate_score)},
      {"seed", seed},
  };
}

GaParams GaParams::from_json(const nlohmann::json& j) {
  GaParams p;
  try {
    if (j.contains("emotion")) {
      if (!parse_emotion_name(j.at("emotion").get<std::string>(), p.emotion))
        throw std::invalid_argument("unknown emotion '" + j.at("emotion").get<std::string>() + "'");
    }
    if (j.contains("strategy") && !parse_strategy(j.at("strategy").get<std::string>(), p.strategy))
      throw std::invalid_argument("unknown strategy '" + j.at("strategy").get<std::string>() + "'");
    auto get = [&](const char* k, auto& field) {
      if (!j.contains(k)) return;
      using T = std::decay_t<decltype(field)>;
      if constexpr (std::is_same_v<T, int>) {  // get<int>() would wrap 4294967296 to 0
        const auto v = j.at(k).get<long long>();
        if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
          throw std::invalid_argument(std::string(k) + " " + std::to_string(v) + " is out of range");
        field = static_cast<int>(v);
      } else {
        field = j.at(k).get<T>();
      }
    };
    get("population", p.population);
    get("genes", p.genes);
    get("random_controls", p.random_controls);
    get("evolve", p.evolve);
    get("lock", p.lock);
    get("random_composites", p.random_composites);
    get("shown", p.shown);
    get("tournament", p.tournament);
    get("p_crossover", p.p_crossover);
    get("p_mutation", p.p_mutation);
    get("elites", p.elites);
    get("max_generations", p.max_generations);
    get("use_surrogate", p.use_surrogate);
    get("clones_keep_rating", p.clones_keep_rating);
    get("mutation_same_value", p.mutation_same_value);
    get("seed", p.seed);
    if (j.contains("fitness_scale") &&
        !parse_fitness_scale(j.at("fitness_scale").get<std::string>(), p.scale))
      throw std::invalid_argument("unknown fitness_scale");
    if (j.contains("surrogate_score") &&
        !parse_surrogate_score(j.at("surrogate_score").get<std::string>(), p.surrogate_score))
      throw std::invalid_argument("unknown surrogate_score");
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("bad parameter JSON: ") + e.what());
  }
  p.validate();
  return p;
}

}  // namespace mien::evolver
