// mien/evolver/evaluation_stats.hpp — the participant evaluation's analysis: per
// emotion and source the identification rate and confusion matrix, the mean and 95%
// confidence interval of each 1-7 scale and of the reaction time, and per emotion the
// share of pairs in which the evolved variant was preferred with a two-sided exact
// binomial test against 50%. The same tables as the dissertation's 23-28, printed next
// to its figures (tools/evolver/data/evaluation_dissertation.json).
#pragma once

#include <array>
#include <limits>
#include <map>
#include <span>
#include <string>
#include <string_view>

#include "mien/evolver/evaluation.hpp"

namespace mien::evolver::evaluation {

// What a measure can be: a 1-7 scale, a reaction time of 0 s or more.
struct Bounds {
  double low = -std::numeric_limits<double>::infinity();
  double high = std::numeric_limits<double>::infinity();
};
inline constexpr Bounds kScaleBounds{1.0, 7.0};
inline constexpr Bounds kReactionBounds{0.0, std::numeric_limits<double>::infinity()};

// Fewer values than this give no interval: with n = 2, Student's t(1) puts the 97.5%
// quantile at 12.71, an interval some 18 standard errors wide ([-27.27, 36.27] for two
// answers 1 and 7 apart); from n = 3 on (t(2) = 4.30) the interval is reported.
inline constexpr int kMinIntervalN = 3;

// Mean with its two-sided confidence interval from Student's t (n - 1 degrees of
// freedom; for reaction times, whose distribution is skewed, a normal approximation).
// The interval is clipped to the measure's bounds: a t-interval is symmetric around the
// mean and on a bounded measure with few answers reaches past what can be answered (a
// scale below 1, a negative reaction time); `clipped` says it was cut. n < kMinIntervalN:
// no interval (low = high = mean, `interval` false); n = 0: everything 0.
struct MeanCi {
  int n = 0;
  double mean = 0, low = 0, high = 0;  // low, high: the interval, within the bounds
  double sum = 0;                      // the dissertation's tables 23 and 25 print sums
  bool interval = false;               // n >= kMinIntervalN: low, high are the interval
  bool clipped = false;                // the t-interval reached past a bound and was cut to it
};
MeanCi mean_ci(std::span<const double> values, Bounds bounds, double level = 0.95);

// Two-sided exact binomial test of `successes` in `n` against probability `p`: the
// probability of an outcome at most as likely as the one observed (the method of R's
// binom.test). 1 when n = 0.
double binomial_two_sided(int successes, int n, double p = 0.5);

// One emotion x source: what the participants said about its rated animations.
struct Cell {
  int presented = 0;
  int identified = 0;                        // identified as the intended emotion
  std::array<int, kChoiceCount> confusion{};  // answers per choice (kChoiceEmotions, then None)
  std::array<MeanCi, kScaleCount> scale{};
  MeanCi reaction;                            // seconds
  double identification_rate() const { return presented ? double(identified) / presented : 0.0; }
};

// One emotion's pairs.
struct PreferenceCell {
  int shown = 0;
  int evolved_chosen = 0;
  double evolved_share() const { return shown ? double(evolved_chosen) / shown : 0.0; }
  double p_value = 1;  // binomial_two_sided(evolved_chosen, shown)
};

struct Report {
  int participants = 0;
  std::map<Emotion, std::array<Cell, kSourceCount>> cells;  // by emotion, then Source
  std::array<Cell, kSourceCount> overall{};
  std::map<Emotion, PreferenceCell> preference;
  PreferenceCell preference_overall;
};

// Throws std::invalid_argument (check()) for an answer that does not fit the design.
Report analyse(const Design& design, std::span<const Rating> ratings, std::span<const Preference> preferences);

// The report as text tables: identification with its confusion rows, each scale's mean
// and 95% CI, reaction times and preferences, each with the dissertation's figure for
// the same cell (IGA = evolved).
std::string format_report(const Report& report);

// The dissertation's figures the report is compared with, as the JSON text of
// tools/evolver/data/evaluation_dissertation.json (its "source" says which tables).
std::string_view dissertation_figures_json();

}  // namespace mien::evolver::evaluation
