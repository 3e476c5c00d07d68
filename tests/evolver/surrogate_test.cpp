// surrogate_test.cpp — the synthetic starter data and the FANN surrogate: the data is
// deterministic and mostly negative, a trained classifier separates held-out faces
// (TPR/FPR floors like the dissertation's Tables 15-21), training is reproducible
// from its seed despite FANN reseeding rand(), and stored weights restore the net.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "mien/evolver/controls.hpp"
#include "mien/evolver/samples.hpp"
#include "mien/evolver/surrogate.hpp"
#include "mien/evolver/surrogate_for_run.hpp"
#include "test_util.hpp"

using namespace mien;
using namespace mien::evolver;

TEST(StarterData, DeterministicMinorityOfPositivesAllInRange) {
  const auto& ctl = default_controls();
  for (Emotion e : kBasicEmotions) {
    const auto a = starter_samples(e, ctl);
    const auto b = starter_samples(e, ctl);
    ASSERT_EQ(a.size(), 1000u);
    int pos = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_EQ(a[i].w, b[i].w);
      ASSERT_EQ(a[i].w.size(), ctl.size());
      for (float v : a[i].w) ASSERT_TRUE(v >= 0.0f && v <= 1.0f);
      pos += a[i].positive;
      EXPECT_EQ(a[i].source.rfind("starter:", 0), 0u);
    }
    EXPECT_GT(pos, 50);
    EXPECT_LT(pos, 400);
  }
  StarterOptions other;
  other.seed = 7;
  EXPECT_NE(starter_samples(Emotion::Anger, ctl, other)[0].w, starter_samples(Emotion::Anger, ctl)[0].w);
}

TEST(StarterData, PositivesCarryThePrototype) {
  const auto& ctl = default_controls();
  const int au12 = control_index(ctl, "AU12"), comp = composite_index(ctl, Emotion::Happiness);
  for (const auto& s : starter_samples(Emotion::Happiness, ctl)) {
    if (!s.positive) continue;
    const auto eff = effective_face(ctl, s.w.data());
    EXPECT_GT(eff[static_cast<std::size_t>(au12)], 0.2f) << "every happy positive smiles";
    (void)comp;
  }
}

// A surrogate trained on the starter set separates held-out starter faces, whatever the
// training seed a run happens to use: the threshold-0.5 TPR of one net swings with its
// random initial weights (0.57-0.95 over seeds 1-10 for one emotion), so the floors hold
// for the median of five seeds, the FPR for every one.
TEST(Surrogate, SeparatesHeldOutStarterFacesForEveryEmotion) {
  const auto& ctl = default_controls();
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  for (Emotion e : kBasicEmotions) {
    const auto data = starter_samples(e, ctl);
    std::vector<double> tpr, auc;
    for (unsigned seed = 1; seed <= 5; ++seed) {
      SurrogateReport r;
      TrainOptions opt;
      opt.seed = seed;
      Surrogate s = Surrogate::train(e, data, static_cast<int>(ctl.size()), opt, &r);
      ASSERT_TRUE(s.valid());
      EXPECT_EQ(r.train_samples + r.test_samples, 1000);
      EXPECT_EQ(r.test_samples, 200);
      const auto& c = r.test.confusion;
      EXPECT_EQ(c.tp + c.fp + c.tn + c.fn, r.test_samples);
      EXPECT_EQ(c.tp + c.fn, r.test_positives);
      EXPECT_LE(c.fpr(), 0.10) << name_of(e) << " seed " << seed;
      tpr.push_back(c.tpr());
      auc.push_back(r.test.auc);
      // ROC runs from (0,0)-ish at threshold 1 to (1,1) at threshold 0, monotone.
      ASSERT_EQ(r.test.roc.size(), 21u);
      EXPECT_EQ(r.test.roc.back().tpr, 1.0);
      EXPECT_EQ(r.test.roc.back().fpr, 1.0);
      for (std::size_t k = 1; k < r.test.roc.size(); ++k) {
        EXPECT_GE(r.test.roc[k].tpr, r.test.roc[k - 1].tpr);
        EXPECT_GE(r.test.roc[k].fpr, r.test.roc[k - 1].fpr);
      }
    }
    // Floors near the dissertation's weakest classifiers (TPR 0.778; FPR 0.164).
    EXPECT_GE(median(tpr), 0.70) << name_of(e);
    EXPECT_GE(median(auc), 0.90) << name_of(e);
  }
}

TEST(Surrogate, TrainingIsReproducibleFromItsSeed) {
  const auto& ctl = default_controls();
  const auto data = starter_samples(Emotion::Sadness, ctl);
  TrainOptions opt;
  opt.max_epochs = 50;
  opt.seed = 9;
  Surrogate a = Surrogate::train(Emotion::Sadness, data, static_cast<int>(ctl.size()), opt, nullptr);
  Surrogate b = Surrogate::train(Emotion::Sadness, data, static_cast<int>(ctl.size()), opt, nullptr);
  EXPECT_EQ(a.weights(), b.weights());
  opt.seed = 10;
  Surrogate c = Surrogate::train(Emotion::Sadness, data, static_cast<int>(ctl.size()), opt, nullptr);
  EXPECT_NE(a.weights(), c.weights());
}

TEST(Surrogate, StoredWeightsAndClonesScoreTheSame) {
  const auto& ctl = default_controls();
  const auto data = starter_samples(Emotion::Fear, ctl);
  TrainOptions opt;
  opt.max_epochs = 40;
  Surrogate a = Surrogate::train(Emotion::Fear, data, static_cast<int>(ctl.size()), opt, nullptr);
  Surrogate b = Surrogate::from_weights(static_cast<int>(ctl.size()), 30, a.weights());
  Surrogate c = a.clone();
  for (std::size_t i = 0; i < 50; ++i) {
    EXPECT_EQ(a.score(data[i].w), b.score(data[i].w));
    EXPECT_EQ(a.score(data[i].w), c.score(data[i].w));
  }
  EXPECT_THROW(Surrogate::from_weights(static_cast<int>(ctl.size()), 20, a.weights()), std::invalid_argument);
}

TEST(Surrogate, RejectsUnusableTrainingSets) {
  const auto& ctl = default_controls();
  auto data = starter_samples(Emotion::Anger, ctl);
  std::vector<FaceSample> negatives;
  for (const auto& s : data)
    if (!s.positive) negatives.push_back(s);
  EXPECT_THROW(Surrogate::train(Emotion::Anger, negatives, static_cast<int>(ctl.size()), {}, nullptr), std::invalid_argument);
  data[3].w.pop_back();
  EXPECT_THROW(Surrogate::train(Emotion::Anger, data, static_cast<int>(ctl.size()), {}, nullptr), std::invalid_argument);
}

// A new run's surrogate: trained on the starter set (added first) when the project has
// none, the stored one reused while it was trained on every sample, retrained once
// samples are added.
TEST(SurrogateForRun, TrainsOnceThenReusesUntilSamplesAreAdded) {
  test::TempDir dir;
  Store store(dir / "p.db");
  const auto& ctl = default_controls();
  TrainOptions t;
  t.max_epochs = 10;
  SurrogateReport rep;
  const auto first = surrogate_for_run(store, Emotion::Fear, ctl, t, &rep);
  EXPECT_GT(first.id, 0);
  EXPECT_EQ(store.samples(Emotion::Fear).size(), 1000u) << "the starter set is added first";
  EXPECT_EQ(rep.train_samples + rep.test_samples, 1000);
  EXPECT_EQ(store.latest_surrogate(Emotion::Fear)->id, first.id) << "the trained net is stored";

  SurrogateReport untouched;
  const auto again = surrogate_for_run(store, Emotion::Fear, ctl, t, &untouched);
  EXPECT_EQ(again.id, first.id) << "a current surrogate is reused";
  EXPECT_EQ(again.net.weights(), first.net.weights());
  EXPECT_EQ(untouched.train_samples + untouched.test_samples, 0) << "`trained` is filled only when it trains";

  store.add_sample(Emotion::Fear, {std::vector<float>(ctl.size(), 0.5f), true, "manual"});
  const auto retrained = surrogate_for_run(store, Emotion::Fear, ctl, t);
  EXPECT_GT(retrained.id, first.id) << "a sample added since retrains it";
  EXPECT_EQ(retrained.report.value("train_samples", 0) + retrained.report.value("test_samples", 0), 1001);
}
