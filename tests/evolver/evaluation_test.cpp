// tests/evolver/evaluation_test.cpp — the participant evaluation's design (balanced,
// seeded, blind order) and its statistics against figures computed by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "mien/evolver/evaluation.hpp"
#include "mien/evolver/evaluation_stats.hpp"

namespace mien::evolver::evaluation {
namespace {

Candidates candidates(int per) {
  Candidates c;
  for (Emotion e : kChoiceEmotions)
    for (int i = 0; i < per; ++i) {
      c.evolved[e].push_back(std::string(mien::name_of(e)) + "-iga-" + std::to_string(i));
      c.manual[e].push_back(std::string(mien::name_of(e)) + "-manual-" + std::to_string(i));
    }
  return c;
}

TEST(EvaluationDesign, TheDefaultIsTheDissertations24And12BalancedOverEmotionsAndSources) {
  const Design d = compose(candidates(5));
  ASSERT_EQ(d.rated.size(), 24u);
  ASSERT_EQ(d.pairs.size(), 12u);
  std::map<std::pair<Emotion, Source>, std::set<std::string>> cells;
  for (const Stimulus& s : d.rated) cells[{s.emotion, s.source}].insert(s.variant_id);
  ASSERT_EQ(cells.size(), 12u);
  for (const auto& [k, ids] : cells) EXPECT_EQ(ids.size(), 2u) << "two distinct variants per emotion and source";
  std::map<Emotion, int> pairs;
  for (const Pair& p : d.pairs) {
    ++pairs[p.emotion];
    EXPECT_NE(p.evolved_id.find("-iga-"), std::string::npos);
    EXPECT_NE(p.manual_id.find("-manual-"), std::string::npos);
  }
  for (Emotion e : kChoiceEmotions) EXPECT_EQ(pairs[e], 2);
}

TEST(EvaluationDesign, SeededDrawsAndOrdersRepeatAndDifferBySeedAndParticipant) {
  const Design a = compose(candidates(6), {.seed = 4}), b = compose(candidates(6), {.seed = 4});
  const Design c = compose(candidates(6), {.seed = 5});
  auto ids = [](const Design& d) {
    std::vector<std::string> v;
    for (const auto& s : d.rated) v.push_back(s.variant_id);
    return v;
  };
  EXPECT_EQ(ids(a), ids(b));
  EXPECT_NE(ids(a), ids(c));
  const Presentation p1 = present(a, 9, 1), p1again = present(a, 9, 1), p2 = present(a, 9, 2);
  EXPECT_EQ(p1.rated_order, p1again.rated_order);
  EXPECT_EQ(p1.evolved_left, p1again.evolved_left);
  EXPECT_NE(p1.rated_order, p2.rated_order);
  // Every stimulus and pair exactly once; half the pairs show the evolved one on the left.
  std::vector<int> sorted = p1.rated_order;
  std::sort(sorted.begin(), sorted.end());
  for (int i = 0; i < 24; ++i) EXPECT_EQ(sorted[static_cast<std::size_t>(i)], i);
  EXPECT_EQ(std::count(p1.evolved_left.begin(), p1.evolved_left.end(), true), 6);
  EXPECT_EQ(p1.pair_order.size(), 12u);
}

TEST(EvaluationDesign, SourcesAreNotGroupedInTheOrder) {
  // Over 50 participants the first animation is evolved about half the time: the order
  // does not give the source away.
  const Design d = compose(candidates(3));
  int evolved_first = 0;
  for (int p = 0; p < 50; ++p)
    evolved_first += d.rated[static_cast<std::size_t>(present(d, 3, p).rated_order[0])].source == Source::Evolved;
  EXPECT_GT(evolved_first, 12);
  EXPECT_LT(evolved_first, 38);
}

TEST(EvaluationDesign, TooFewCandidatesNameTheEmotionAndSource) {
  Candidates c = candidates(2);
  c.manual[Emotion::Fear].pop_back();
  try {
    compose(c);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "the study needs 2 manual fear variants; there are 1");
  }
  c = candidates(2);
  c.evolved[Emotion::Anger][1] = c.evolved[Emotion::Anger][0];
  EXPECT_THROW(compose(c), std::invalid_argument);
}

TEST(EvaluationStats, MeanAndConfidenceIntervalByHand) {
  // {1,2,3,4,5}: mean 3, sd sqrt(2.5), se 0.70711, t(4, 0.975) = 2.776445.
  const std::vector<double> v = {1, 2, 3, 4, 5};
  const MeanCi m = mean_ci(v, kScaleBounds);
  EXPECT_EQ(m.n, 5);
  EXPECT_DOUBLE_EQ(m.mean, 3.0);
  EXPECT_DOUBLE_EQ(m.sum, 15.0);
  EXPECT_TRUE(m.interval);
  EXPECT_FALSE(m.clipped);  // [1.04, 4.96] lies within 1..7
  EXPECT_NEAR(m.low, 3.0 - 2.776445 * 0.7071068, 1e-5);
  EXPECT_NEAR(m.high, 3.0 + 2.776445 * 0.7071068, 1e-5);
  const std::vector<double> one = {4};
  EXPECT_EQ(mean_ci(one, kScaleBounds).low, 4.0);
  EXPECT_FALSE(mean_ci(one, kScaleBounds).interval);
  EXPECT_EQ(mean_ci(std::vector<double>{}, kScaleBounds).n, 0);
}

TEST(EvaluationStats, TwoAnswersAreTooFewForAnInterval) {
  // {1, 7}: t(1) would give [-34.12, 42.12]; the report says "n too small" instead.
  const std::vector<double> v = {1, 7};
  const MeanCi m = mean_ci(v, kScaleBounds);
  EXPECT_EQ(m.n, 2);
  EXPECT_DOUBLE_EQ(m.mean, 4.0);
  EXPECT_FALSE(m.interval);
  EXPECT_FALSE(m.clipped);
  EXPECT_DOUBLE_EQ(m.low, 4.0);
  EXPECT_DOUBLE_EQ(m.high, 4.0);
  EXPECT_TRUE(mean_ci(std::vector<double>{1, 4, 7}, kScaleBounds).interval) << "from n = " << kMinIntervalN;
}

TEST(EvaluationStats, AScaleIntervalIsClippedToOneToSeven) {
  // {1, 1, 7}: mean 3, sd sqrt(12), se 2, t(2, 0.975) = 4.302653: [-5.61, 11.61] -> [1, 7].
  const MeanCi m = mean_ci(std::vector<double>{1, 1, 7}, kScaleBounds);
  EXPECT_TRUE(m.interval);
  EXPECT_TRUE(m.clipped);
  EXPECT_DOUBLE_EQ(m.mean, 3.0);
  EXPECT_DOUBLE_EQ(m.low, 1.0);
  EXPECT_DOUBLE_EQ(m.high, 7.0);
  // Only the side that reaches past a bound is cut: {6, 7, 7} is [5.23, 8.10] -> [5.23, 7].
  const MeanCi top = mean_ci(std::vector<double>{6, 7, 7}, kScaleBounds);
  EXPECT_TRUE(top.clipped);
  EXPECT_NEAR(top.low, 20.0 / 3 - 4.302653 * std::sqrt(1.0 / 3) / std::sqrt(3.0), 1e-5);
  EXPECT_DOUBLE_EQ(top.high, 7.0);
}

TEST(EvaluationStats, AReactionTimeIntervalNeverGoesBelowZero) {
  // {0.2, 0.3, 5.0}: mean 1.833, se 1.583, t(2): [-4.98, 8.65] -> [0, 8.65].
  const std::vector<double> v = {0.2, 0.3, 5.0};
  const MeanCi m = mean_ci(v, kReactionBounds);
  EXPECT_TRUE(m.interval);
  EXPECT_TRUE(m.clipped);
  EXPECT_DOUBLE_EQ(m.low, 0.0);
  const double mean = 5.5 / 3, sd = std::sqrt(((0.2 - mean) * (0.2 - mean) + (0.3 - mean) * (0.3 - mean) + (5.0 - mean) * (5.0 - mean)) / 2);
  EXPECT_NEAR(m.high, mean + 4.302653 * sd / std::sqrt(3.0), 1e-5) << "no upper bound on a reaction time";
}

TEST(EvaluationStats, ExactBinomialTestByHand) {
  EXPECT_NEAR(binomial_two_sided(9, 10), 22.0 / 1024.0, 1e-12);  // 2 x (10 + 1) / 2^10
  EXPECT_NEAR(binomial_two_sided(0, 4), 2.0 / 16.0, 1e-12);
  EXPECT_DOUBLE_EQ(binomial_two_sided(5, 10), 1.0);
  EXPECT_NEAR(binomial_two_sided(12, 16), 2 * (1820 + 560 + 120 + 16 + 1) / 65536.0, 1e-12);  // P(X>=12), doubled
  EXPECT_DOUBLE_EQ(binomial_two_sided(0, 0), 1.0);
  EXPECT_THROW(binomial_two_sided(5, 4), std::invalid_argument);
}

TEST(EvaluationStats, ASmallStudyAnalysedAsComputedByHand) {
  Design d;
  d.rated = {{Emotion::Anger, Source::Evolved, "a1"}, {Emotion::Anger, Source::Manual, "a2"},
             {Emotion::Fear, Source::Evolved, "f1"}};
  d.pairs = {{Emotion::Anger, "a1", "a2"}, {Emotion::Fear, "f1", "f2"}};
  const std::vector<Rating> ratings = {
      {"p1", 0, Emotion::Anger, {5, 4, 4, 6}, 2.0},
      {"p2", 0, Emotion::Disgust, {3, 4, 2, 4}, 4.0},
      {"p1", 1, Emotion::Anger, {6, 5, 5, 5}, 3.0},
      {"p2", 2, std::nullopt, {2, 2, 2, 2}, 5.0},
  };
  const std::vector<Preference> prefs = {
      {"p1", 0, Source::Evolved}, {"p2", 0, Source::Manual}, {"p1", 1, Source::Evolved}, {"p2", 1, Source::Evolved}};
  const Report r = analyse(d, ratings, prefs);
  EXPECT_EQ(r.participants, 2);
  const Cell& anger_iga = r.cells.at(Emotion::Anger)[0];
  EXPECT_EQ(anger_iga.presented, 2);
  EXPECT_EQ(anger_iga.identified, 1);
  EXPECT_EQ(anger_iga.confusion[0], 1);  // anger
  EXPECT_EQ(anger_iga.confusion[1], 1);  // disgust
  EXPECT_DOUBLE_EQ(anger_iga.scale[3].mean, 5.0);  // credibility (6 + 4) / 2
  // n = 2: mean 5, no interval (t(1) would give [-7.71, 17.71]).
  EXPECT_FALSE(anger_iga.scale[3].interval);
  EXPECT_DOUBLE_EQ(anger_iga.scale[3].high, 5.0);
  EXPECT_FALSE(anger_iga.reaction.interval);
  EXPECT_DOUBLE_EQ(anger_iga.reaction.mean, 3.0);
  EXPECT_EQ(r.cells.at(Emotion::Fear)[0].confusion[kNoneOfTheAbove], 1);
  EXPECT_EQ(r.overall[0].presented, 3);
  EXPECT_EQ(r.overall[0].identified, 1);
  EXPECT_EQ(r.overall[1].identified, 1);
  EXPECT_DOUBLE_EQ(r.overall[0].scale[0].mean, 10.0 / 3.0);
  EXPECT_EQ(r.preference.at(Emotion::Fear).evolved_chosen, 2);
  EXPECT_DOUBLE_EQ(r.preference.at(Emotion::Fear).p_value, 0.5);  // 2 of 2: 2 x 1/4
  EXPECT_EQ(r.preference_overall.shown, 4);
  EXPECT_EQ(r.preference_overall.evolved_chosen, 3);
  EXPECT_DOUBLE_EQ(r.preference_overall.p_value, 0.625);  // 3 of 4: 2 x 5/16

  const std::string text = format_report(r);
  EXPECT_NE(text.find("2 participants, 4 ratings, 4 preference choices"), std::string::npos) << text;
  // Beside mien's cell, the dissertation's: IGA anger identified 6 of 16, preferred 6 of 16.
  EXPECT_NE(text.find("       1/2   ( 50%)      6/16  ( 38%)"), std::string::npos) << text;
  EXPECT_NE(text.find("dissertation IGA  6/16 ( 38%)"), std::string::npos) << text;
  EXPECT_NE(text.find("dissertation 4.88"), std::string::npos) << text;  // IGA anger credibility 78/16
  EXPECT_NE(text.find("n=2     5.00 [n too small  ]  dissertation 4.88"), std::string::npos) << text;
  // The overall evolved credibility {6, 4, 2}: mean 4, se 1.155, t(2): [-0.97, 8.97] -> [1, 7].
  EXPECT_NE(text.find("n=3     4.00 [ 1.00,  7.00]*  dissertation"), std::string::npos) << text;
}

TEST(EvaluationTraining, RightAndCredibleIsPositiveWrongIsNegativeRightButNotCredibleTeachesNothing) {
  Design d;
  d.rated = {{Emotion::Anger, Source::Evolved, "a1"}, {Emotion::Fear, Source::Manual, "f1"}};
  const std::vector<Rating> ratings = {
      {"p1", 0, Emotion::Anger, {4, 4, 4, 5}, 1.0},    // right, credibility 5: positive
      {"p2", 0, Emotion::Anger, {4, 4, 4, 4}, 1.0},    // right, credibility 4: nothing
      {"p3", 0, Emotion::Disgust, {4, 4, 4, 7}, 1.0},  // wrong: negative for anger
      {"p1", 1, std::nullopt, {4, 4, 4, 6}, 1.0},      // None of the above: negative for fear
  };
  const auto labels = training_labels(d, ratings);
  ASSERT_EQ(labels.size(), 3u);
  EXPECT_EQ(labels[0].participant, "p1");
  EXPECT_TRUE(labels[0].positive);
  EXPECT_EQ(labels[0].emotion, Emotion::Anger);
  EXPECT_EQ(labels[1].participant, "p3");
  EXPECT_FALSE(labels[1].positive);
  EXPECT_EQ(labels[1].emotion, Emotion::Anger);
  EXPECT_EQ(labels[2].emotion, Emotion::Fear);
  EXPECT_FALSE(labels[2].positive);
}

TEST(EvaluationStats, AnswersOutsideTheDesignAreRefused) {
  Design d;
  d.rated = {{Emotion::Anger, Source::Evolved, "a1"}};
  const std::vector<Rating> bad_scale = {{"p", 0, Emotion::Anger, {5, 8, 4, 6}, 1.0}};
  EXPECT_THROW(analyse(d, bad_scale, {}), std::invalid_argument);
  const std::vector<Rating> bad_index = {{"p", 3, Emotion::Anger, {5, 5, 4, 6}, 1.0}};
  EXPECT_THROW(analyse(d, bad_index, {}), std::invalid_argument);
  const std::vector<Rating> bad_time = {{"p", 0, Emotion::Anger, {5, 5, 4, 6}, -1.0}};
  EXPECT_THROW(analyse(d, bad_time, {}), std::invalid_argument);
  const std::vector<Preference> bad_pair = {{"p", 0, Source::Evolved}};
  EXPECT_THROW(analyse(d, {}, bad_pair), std::invalid_argument);
}

}  // namespace
}  // namespace mien::evolver::evaluation
