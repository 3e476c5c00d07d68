// mien/evolver/experiment.hpp — the dissertation's parameter study (its Table 29,
// chapter 4) replayed with simulated users: each row fixes emotion, population, n_r
// and tournament size, runs N seeded simulated users through the `seed` strategy, and
// reports convergence rate, mean satisfaction, mean generations and mean ratings to
// convergence next to the dissertation's own figures. Rows with the surrogate
// switched off are added. The same N users (seeds) are used in every row.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mien/emotion.hpp"
#include "mien/evolver/discerning_rater.hpp"
#include "mien/evolver/params.hpp"
#include "mien/evolver/sim_rater.hpp"
#include "mien/evolver/surrogate.hpp"

namespace mien::evolver {

struct StudyRow {
  std::string label;          // "T29.1", ..., "off.anger"
  Emotion emotion = Emotion::Happiness;
  int population = 100;
  int random_controls = 5;
  int tournament = 8;
  bool use_surrogate = true;
  double paper_convergence = -1;   // the dissertation's figure (fraction), < 0 = none
  double paper_satisfaction = -1;
};

// The 19 rows of Table 29 in its order, then one surrogate-off row per emotion at the
// final parameters (100, 5, 8).
std::vector<StudyRow> table29_rows();

struct StudyOptions {
  int runs = 10;                 // seeded simulated users per row
  std::uint64_t seed = 1;        // user i of every row has seed + i
  int jobs = 2;                  // worker threads (one surrogate copy each)
  SimUserOptions user;           // threshold, patience, ... (seed is set per run)
  TrainOptions train;            // the per-emotion surrogates, trained on starter data
  int max_generations = 20;
  FitnessScale scale = FitnessScale::Raw;  // how ratings and surrogate scores compare
};

struct RowResult {
  StudyRow row;
  int runs = 0;
  int converged = 0;
  double convergence_rate = 0;
  double mean_satisfaction = 0;       // over all runs (failed runs count their last best)
  double mean_satisfaction_converged = 0;  // over converged runs (0 if none)
  double mean_generations = 0;        // over all runs
  double mean_ratings_to_convergence = 0;  // over converged runs (0 if none)
  double mean_best_surrogate = 0;     // final generation, over all runs
};

struct StudyResult {
  std::vector<RowResult> rows;
  std::vector<SurrogateReport> surrogates;  // the classifiers used, per emotion
  nlohmann::json to_json() const;
  std::string to_csv() const;
  std::string to_table() const;             // fixed-width text, paper figures alongside
};

// Runs `rows` (default: table29_rows()). Deterministic for given options.
StudyResult run_study(const StudyOptions& options, std::vector<StudyRow> rows = {});

// ---- Strategy comparison: `seed` against `mien` with discerning designers ----------

enum class UserModel { Discerning, Classic };  // DiscerningRater, SimRater

struct ComparisonOptions {
  int runs = 100;                        // users per emotion and strategy
  std::uint64_t seed = 1;                // user i has seed + i, in every row
  int jobs = 2;
  std::vector<Strategy> strategies = {Strategy::Seed, Strategy::Mien};
  std::vector<Emotion> emotions;         // empty: all six
  UserModel user = UserModel::Discerning;
  DiscerningOptions discerning;          // seed set per run
  SimUserOptions classic;                // seed set per run
  TrainOptions train;
  int max_generations = 20;
  int seed_population = 100;             // the dissertation's final set: 100 / n_r 5 / tournament 8
  int mien_population = kMienDefaultPopulation;
};

struct ComparisonRow {
  Strategy strategy = Strategy::Mien;
  Emotion emotion = Emotion::Happiness;
  int runs = 0, converged = 0;
  double convergence_rate = 0;
  double median_ratings = 0;     // ratings to convergence, over converged runs (0 if none)
  double p90_ratings = 0;
  double mean_satisfaction = 0;  // best rating of the last generation shown, all runs
  int generations = 0;           // generations shown, all runs
  // Share of shown eights pairwise visibly different (min VisibleMeasure distance >=
  // kDistinctVisible, apex.hpp) and its median; the same in AU space (min L2 apex
  // distance >= kDistinctApexDistance), the former figure, beside it.
  double distinct_share = 0;
  double median_min_visible = 0;
  double distinct_share_apex = 0;
  double median_min_distance = 0;
  double complaints_per_run = 0; // discerning users' near-duplicate complaints
};

struct ComparisonResult {
  ComparisonOptions options;
  std::vector<ComparisonRow> rows;   // strategy-major, emotions in kBasicEmotions order
  std::vector<SurrogateReport> surrogates;
  nlohmann::json to_json() const;
  std::string to_csv() const;
  std::string to_table() const;      // fixed-width text
  std::string to_markdown() const;   // the docs/EXPERIMENTS.md table
};

// Runs every (strategy, emotion) with the same N users. Deterministic for given options.
ComparisonResult run_comparison(const ComparisonOptions& options);

}  // namespace mien::evolver
