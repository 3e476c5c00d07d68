// mien/evolver/params.hpp — every parameter of a run: the strategy (`seed`, the
// dissertation's IGA, or `mien`, docs/evolver.md), the GA's parameters, with their
// defaults, validation and JSON form (stored with each run and in the provenance of
// every exported variant).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mien/emotion.hpp"

namespace mien::evolver {

// How a subjective rating (1..10) and a surrogate score (0..n genes) are put on one
// axis for tournaments, elitism and choosing the n_s shown. The dissertation compares
// the two "fitness values" directly and lets the subjective one win a tie; it never
// says they are rescaled.
enum class FitnessScale {
  Raw,         // rating as is (1..10) vs surrogate as is (0..n)   [default, literal reading]
  Normalized,  // rating/10 vs surrogate/n, both in [0,1]
  RatedFirst,  // any rated individual outranks any unrated one
};

// How a chromosome's surrogate fitness is made from its genes' classifier outputs.
enum class SurrogateScore {
  Sum,    // sum of the genes' outputs in [0,1] (docs/design.md, "The two evolver strategies") [default]
  Count,  // number of genes classified positive (output >= 0.5), as the dissertation words it
};

// Which evolver runs. `Seed` is the dissertation's IGA exactly; `Mien` starts around
// the emotion's credible faces, evolves a motion (onset, apex, settle, per-region
// timing), repairs every face against the plausibility table and picks the eight shown
// with a per-run model of the designer's ratings (docs/evolver.md, "The mien strategy").
// GaParams defaults to Seed (a stored run without a strategy is a seed run); every
// command (run, experiment, demo, the studio, the sample's bank) defaults to Mien.
enum class Strategy { Seed, Mien };

// The population a `mien` run uses when none is given: large, since only the surrogate
// and the per-run model see it (one generation at 10,000 is benchmarked).
inline constexpr int kMienDefaultPopulation = 2000;

// Upper limits of a run's parameters, set by what one generation costs at them (the
// figures and the command that measured them: docs/evolver.md, "Limits"). validate()
// refuses anything beyond; the CLI and the studio both call it.
inline constexpr int kMaxPopulation = 100'000;
inline constexpr int kMaxGenes = 64;             // = the bank's kMaxKeys
inline constexpr long long kMaxPopulationGenes = 2'000'000;  // population x genes: each
                                                              // generation is stored whole
inline constexpr int kMaxTournament = 100;        // draws per generation: population x tournament
inline constexpr int kMaxGenerations = 1'000;

struct GaParams {
  Strategy strategy = Strategy::Seed;
  Emotion emotion = Emotion::Anger;
  int population = 100;        // n_p
  int genes = 5;               // n: keyframes per chromosome
  int random_controls = 5;     // n_r: random non-target controls that also evolve
  std::vector<std::string> evolve;  // explicit evolving set (replaces Table 5 + n_r) if non-empty
  std::vector<std::string> lock;    // controls that never evolve (removed from the set)
  bool random_composites = false;   // may the n_r random controls be emotion composites?
                                    // (no by default: a composite drives another
                                    // emotion's whole prototype, not one "random AU")
  int shown = 8;               // n_s: candidates shown to the rater per generation
  int tournament = 8;          // tournament size
  double p_crossover = 0.8;    // p_c
  double p_mutation = 0.001;   // p_m, per gene (see operators.hpp)
  int elites = 2;              // chromosomes copied unchanged into the next generation
  int max_generations = 20;    // generation limit
  bool use_surrogate = true;   // false: every unrated chromosome has surrogate fitness 0
  bool clones_keep_rating = true;   // a child made without crossover or mutation is the
                                    // parent carried over and keeps its rating
  bool mutation_same_value = false; // mutation writes one value into all genes (true) or
                                    // a fresh draw per gene (false)
  FitnessScale scale = FitnessScale::Raw;
  SurrogateScore surrogate_score = SurrogateScore::Sum;
  std::uint64_t seed = 1;      // the run's seed: the run is reproducible from it

  // Throws std::invalid_argument naming the first bad parameter, its value and the
  // allowed range (the limits above).
  void validate() const;
  nlohmann::json to_json() const;
  // Missing keys keep their defaults; throws std::invalid_argument on bad values.
  static GaParams from_json(const nlohmann::json& j);
};

const char* to_string(Strategy s);
bool parse_strategy(const std::string& s, Strategy& out);
const char* to_string(FitnessScale s);
const char* to_string(SurrogateScore s);
bool parse_fitness_scale(const std::string& s, FitnessScale& out);
bool parse_surrogate_score(const std::string& s, SurrogateScore& out);

}  // namespace mien::evolver
