// mien_strategy_test.cpp — the `mien` strategy as a designer relies on it: the same
// seed gives the same run bit for bit; no generated candidate shows a plausibility
// violation and every one carries its emotion's signature; the eight shown are pairwise
// visibly distinct; the per-run designer model learns
// a synthetic designer's taste from three eights; its state survives a resume; rated
// candidates become surrogate samples; the motion genome renders smooth keyframes.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "mien/evolver/apex.hpp"
#include "mien/evolver/controls.hpp"
#include "mien/evolver/credible_faces.hpp"
#include "mien/evolver/discerning_rater.hpp"
#include "mien/evolver/mien_population.hpp"
#include "mien/evolver/motion.hpp"
#include "mien/evolver/plausibility.hpp"
#include "mien/evolver/session.hpp"
#include "mien/evolver/signature.hpp"
#include "mien/evolver/store.hpp"
#include "test_util.hpp"

using namespace mien;
using namespace mien::evolver;
using mien::evolver::test::TempDir;

namespace {

GaParams mien_params(Emotion e, std::uint64_t seed, int population = 400) {
  GaParams p;
  p.strategy = Strategy::Mien;
  p.emotion = e;
  p.population = population;
  p.seed = seed;
  return p;
}

RunSettings mien_settings(Emotion e, std::uint64_t seed, int population = 400) {
  RunSettings s;
  s.ga = mien_params(e, seed, population);
  s.controls = default_controls();
  return s;
}

// A synthetic designer: a hidden apex over the evolving set; rating = 1 + 9 ×
// exp(-|apex - wanted|² / 0.3), no noise.
struct Synthetic {
  std::vector<float> wanted;
  double truth(const std::vector<std::vector<float>>& keys) const {
    const auto a = apex_pose(default_controls(), keys);
    return 1.0 + 9.0 * std::exp(-std::pow(pose_distance(a, wanted), 2) / 0.3);
  }
};

double pearson(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  const double mx = std::accumulate(x.begin(), x.end(), 0.0) / n, my = std::accumulate(y.begin(), y.end(), 0.0) / n;
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
    syy += (y[i] - my) * (y[i] - my);
  }
  return sxy / std::sqrt(sxx * syy);
}

}  // namespace

TEST(MienStrategy, TheMotionRisesSmoothlyFromNeutralAndHoldsItsApex) {
  const auto& controls = default_controls();
  std::vector<Region> regions;
  for (const auto& c : controls) regions.push_back(region_of(c));
  Motion m;
  m.apex.assign(controls.size(), 0.0f);
  m.apex[static_cast<std::size_t>(au_index(controls, 12))] = 1.0f;
  m.apex[static_cast<std::size_t>(au_index(controls, 1))] = 1.0f;
  m.onset = kOnsetMin;
  m.settle = 1.0f;
  m.lead[static_cast<std::size_t>(Region::Mouth)] = kLeadMax;  // the mouth follows the brows
  std::vector<float> w(5 * controls.size());
  render(m, 5, regions, w);
  float prev_brow = 0, prev_mouth = 0;
  for (int k = 0; k < 5; ++k) {
    const float brow = w[static_cast<std::size_t>(k) * controls.size() + static_cast<std::size_t>(au_index(controls, 1))];
    const float mouth = w[static_cast<std::size_t>(k) * controls.size() + static_cast<std::size_t>(au_index(controls, 12))];
    EXPECT_LE(std::fabs(brow - prev_brow), 0.55f) << "key " << k;  // no snap even at the fastest onset
    EXPECT_LE(std::fabs(mouth - prev_mouth), 0.55f) << "key " << k;
    EXPECT_GE(brow, mouth) << "the brows lead the mouth at key " << k;
    prev_brow = brow;
    prev_mouth = mouth;
  }
  EXPECT_FLOAT_EQ(prev_brow, 1.0f);
  EXPECT_FLOAT_EQ(prev_mouth, 1.0f);
  EXPECT_THROW(Motion::unflatten(std::vector<float>(3), controls.size()), std::invalid_argument);
}

TEST(MienStrategy, NoGeneratedCandidateViolatesThePlausibilityTable) {
  for (Emotion e : kBasicEmotions) {
    MienPopulation pop(mien_params(e, 7, 300), default_controls());
    for (int g = 0; g < 3; ++g) {
      for (const auto& c : pop.members()) {
        for (const auto& key : c.keyframes()) {
          const auto v = violations(default_controls(), key, e);
          ASSERT_TRUE(v.empty()) << name_of(e) << " generation " << g + 1 << " " << c.name() << ": " << v.front().describe();
        }
        ASSERT_EQ(c.motion.size(), default_controls().size() + 2 + kRegionCount);
      }
      const auto shown = pop.shown();
      for (std::size_t k = 0; k < shown.size(); ++k) pop.rate(shown[k], 1 + static_cast<int>(k));
      pop.next_generation();
    }
  }
}

TEST(MienStrategy, TheFirstGenerationStartsAroundCredibleFacesNotUniformNoise) {
  MienPopulation pop(mien_params(Emotion::Happiness, 3, 500), default_controls());
  const auto& controls = default_controls();
  const int au12 = au_index(controls, 12), au6 = au_index(controls, 6);
  int smiles = 0;
  for (const auto& c : pop.members()) {
    const auto apex = apex_pose(controls, c.keyframes());
    if (apex[static_cast<std::size_t>(au12)] > 0.3f && apex[static_cast<std::size_t>(au6)] > 0.2f) ++smiles;
    // Every control outside the evolving set is neutral.
    for (std::size_t i = 0; i < controls.size(); ++i) {
      if (std::find(pop.evolving().begin(), pop.evolving().end(), static_cast<int>(i)) == pop.evolving().end()) {
        ASSERT_EQ(apex[i], 0.0f) << controls[i];
      }
    }
  }
  EXPECT_GE(smiles, 450) << "a happiness run starts from smiles (6+12), not random faces";
}

TEST(MienStrategy, TheEightShownArePairwiseVisiblyDistinctAndEveryCandidateCarriesItsSignature) {
  for (Emotion e : kBasicEmotions) {
    MienPopulation pop(mien_params(e, 11, 1000), default_controls());
    Rng rng(5);
    for (int g = 0; g < 4; ++g) {
      const auto shown = pop.shown();
      ASSERT_EQ(shown.size(), 8u);
      EXPECT_EQ(pop.shown(), shown) << "same call, same answer";
      std::vector<std::vector<float>> poses;
      for (auto i : shown) poses.push_back(apex_pose(default_controls(), pop.members()[i].keyframes()));
      // As a viewer sees them: some landmark of the default head's mesh moves visibly.
      EXPECT_GE(visible_measure(default_controls()).min_pairwise(poses), kDistinctVisible)
          << name_of(e) << " generation " << g + 1;
      // Every candidate, shown or not, carries its emotion's signature.
      const SignatureChecker signature(default_controls(), e);
      for (const auto& c : pop.members()) {
        const auto apex = apex_pose(default_controls(), c.keyframes());
        const auto missed = signature.missing(apex);
        std::string what;
        for (const auto* m : missed) what += " " + m->describe();
        for (std::size_t i = 0; i < apex.size(); ++i)
          if (apex[i] > 0) what += " " + default_controls()[i] + "=" + std::to_string(apex[i]);
        ASSERT_TRUE(missed.empty()) << name_of(e) << " generation " << g + 1 << " candidate " << c.id << ":" << what;
      }
      for (auto i : shown) pop.rate(i, uniform_int(rng, 2, 7));
      pop.next_generation();
    }
  }
}

TEST(MienStrategy, ThePerRunModelLearnsASyntheticDesignerInThreeEights) {
  // The designer wants an anger of its own: brows down, lids tight, lips pressed.
  const auto& controls = default_controls();
  Synthetic designer;
  designer.wanted.assign(controls.size(), 0.0f);
  for (auto [au, v] : std::vector<std::pair<int, float>>{{4, 0.8f}, {7, 0.6f}, {24, 0.7f}, {17, 0.3f}})
    designer.wanted[static_cast<std::size_t>(au_index(controls, au))] = v;
  MienPopulation pop(mien_params(Emotion::Anger, 21, 1000), controls);
  for (int g = 0; g < 3; ++g) {
    for (auto i : pop.shown())
      pop.rate(i, std::clamp(static_cast<int>(std::lround(designer.truth(pop.members()[i].keyframes()))), 1, 10));
    pop.next_generation();
  }
  // Held out: the next generation's candidates, none of them rated.
  std::vector<double> predicted, truth;
  for (std::size_t i = 0; i < pop.members().size(); i += 4) {
    predicted.push_back(pop.predict(pop.members()[i]).mean);
    truth.push_back(designer.truth(pop.members()[i].keyframes()));
  }
  EXPECT_EQ(pop.model().size(), 24u);
  EXPECT_GE(pearson(predicted, truth), 0.7);
}

TEST(MienStrategy, SameSeedSameRunBitForBit) {
  auto run = [] {
    DiscerningOptions o;
    o.seed = 4;
    DiscerningRater rater(Emotion::Fear, default_controls(), o);
    RunSettings settings = mien_settings(Emotion::Fear, 9);
    settings.ga.use_surrogate = false;
    Session session(settings, rater, nullptr, Surrogate(), 0);
    return session.run();
  };
  const auto a = run(), b = run();
  ASSERT_EQ(a.rated.size(), b.rated.size());
  for (std::size_t i = 0; i < a.rated.size(); ++i) {
    EXPECT_EQ(a.rated[i].id, b.rated[i].id);
    EXPECT_EQ(a.rated[i].rating, b.rated[i].rating);
    EXPECT_EQ(a.rated[i].keyframes, b.rated[i].keyframes);
  }
  EXPECT_EQ(a.status, b.status);
}

// Passes a discerning user's ratings through but never lets the run end early, and
// fails (like a killed rater) once `fail_after` generations were rated (0: never).
class KeepRating : public Rater {
 public:
  KeepRating(Rater& inner, int fail_after) : in_(inner), fail_after_(fail_after) {}
  RateReply rate(const RateRequest& r) override {
    if (fail_after_ > 0 && r.generation > fail_after_) throw RaterError("interrupted");
    auto reply = in_.rate(r);
    reply.decision = Decision::Continue;
    return reply;
  }
  std::string name() const override { return in_.name(); }

 private:
  Rater& in_;
  int fail_after_;
};

TEST(MienStrategy, ResumeKeepsTheDesignerModelAndEndsAsTheUninterruptedRun) {
  TempDir dir;
  const Emotion e = Emotion::Sadness;
  auto settings = mien_settings(e, 13);
  settings.ga.use_surrogate = false;
  settings.ga.max_generations = 5;
  DiscerningOptions o;
  o.seed = 8;
  RunOutcome whole;
  {
    Store store(dir / "whole.db");
    DiscerningRater user(e, settings.controls, o);
    KeepRating rater(user, 0);
    whole = Session(settings, rater, &store, Surrogate(), 0).run();
  }
  ASSERT_EQ(whole.status, RunStatus::Limit);
  // The same run, killed after generation 3 and resumed from the store.
  Store store(dir / "split.db");
  std::string run_id;
  {
    DiscerningRater user(e, settings.controls, o);
    KeepRating stop(user, 3);
    Session s(settings, stop, &store, Surrogate(), 0);
    run_id = s.run_id();
    EXPECT_THROW(s.run(), RaterError);
  }
  const auto snap = store.last_generation(run_id);
  ASSERT_TRUE(snap);
  EXPECT_EQ(snap->archive.size(), 24u) << "the model's memory (three rated eights) is in the snapshot";
  DiscerningRater user(e, settings.controls, o);
  KeepRating rater(user, 0);
  auto resumed = Session::resume(store, run_id, rater).run();
  ASSERT_EQ(resumed.rated.size(), whole.rated.size());
  for (std::size_t i = 0; i < whole.rated.size(); ++i) {
    EXPECT_EQ(resumed.rated[i].id, whole.rated[i].id) << i;
    EXPECT_EQ(resumed.rated[i].keyframes, whole.rated[i].keyframes) << i;
    EXPECT_EQ(resumed.rated[i].rating, whole.rated[i].rating) << i;
  }
}

TEST(MienStrategy, EveryRatingIsTrainingData) {
  TempDir dir;
  Store store(dir / "p.db");
  const Emotion e = Emotion::Surprise;
  auto settings = mien_settings(e, 2);
  settings.ga.use_surrogate = false;
  settings.ga.max_generations = 2;
  test::ScriptedRater low(1, 99);  // rates everything 1: every candidate a negative
  const auto before = store.samples(e).size();
  const auto out = Session(settings, low, &store, Surrogate(), 0).run();
  const auto after = store.samples(e);
  // The scripted rater adds two samples per generation itself; every other rated
  // candidate becomes a negative sample of its own.
  EXPECT_EQ(after.size() - before, static_cast<std::size_t>(out.ratings));
  EXPECT_EQ(out.history.front().rated_samples, 8 - 2);
}

TEST(MienStrategy, StartFacesFromTheBankAndSamplesSeedThePopulation) {
  const auto& controls = default_controls();
  std::vector<float> own(controls.size(), 0.0f);
  own[static_cast<std::size_t>(au_index(controls, 12))] = 0.35f;  // a faint, closed smile
  own[static_cast<std::size_t>(au_index(controls, 14))] = 0.6f;   // with a dimple
  MienPopulation pop(mien_params(Emotion::Happiness, 5, 600), controls, {{"sample:test", own}});
  int dimpled = 0;
  for (const auto& c : pop.members())
    if (apex_pose(controls, c.keyframes())[static_cast<std::size_t>(au_index(controls, 14))] > 0.3f) ++dimpled;
  EXPECT_GT(dimpled, 100) << "about a third of the start comes from the designer's own faces";
}

TEST(MienStrategy, TheFirstEightShowEveryCredibleFaceTypeAndLaterEightsLookBeyondTheBest) {
  const auto& controls = default_controls();
  const auto& vm = visible_measure(controls);
  for (Emotion e : kBasicEmotions) {
    MienPopulation pop(mien_params(e, 11, 1000), controls);
    const auto shown = pop.shown();
    std::vector<std::vector<float>> poses;
    for (auto i : shown) poses.push_back(apex_pose(controls, pop.members()[i].keyframes()));
    // Generation 1 tells which face the designer means: every credible face is shown,
    // or one a viewer cannot tell from it (anger's two glares are 0.0195 apart).
    for (const auto* f : credible_faces(e)) {
      double nearest = 1e9;
      for (const auto& p : poses) nearest = std::min(nearest, vm.distance(p, to_weights(*f, controls)));
      EXPECT_LT(nearest, kDistinctVisible) << name_of(e) << ": '" << f->name << "' is not among the first eight";
    }
    // One face rated 9, the rest 2: the next eight draws from the trust region around
    // it (docs/evolver.md: (0.6 + 0.8 (10 - best)/9) x kDistinctVisible as a viewer sees
    // it) but shows at least one face from beyond it.
    for (std::size_t k = 0; k < shown.size(); ++k) pop.rate(shown[k], k == 1 ? 9 : 2);
    const auto best = poses[1];
    const double radius = (0.6 + 0.8 / 9.0) * kDistinctVisible;
    pop.next_generation();
    int near = 0, beyond = 0;
    for (auto i : pop.shown()) {
      const double d = vm.distance(apex_pose(controls, pop.members()[i].keyframes()), best);
      near += d <= radius + 1e-6;
      beyond += d > radius + 1e-6;
    }
    EXPECT_GE(near, 1) << name_of(e) << ": the eight follows the best-rated face";
    EXPECT_GE(beyond, 1) << name_of(e) << ": and still looks beyond it";
  }
}
