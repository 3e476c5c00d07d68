// tests/runtime/expresser_test.cpp — what users rely on from an Expresser: picking
// (no repeat, spread, ratings, determinism), intensity, smooth transitions even when
// interrupted, the after-play modes, Neutral, missing emotions, bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <iterator>
#include <limits>
#include <map>
#include <numbers>
#include <vector>

#include "mien/expresser.hpp"
#include "lanes.hpp"
#include "playback_kernels.hpp"
#include "test_banks.hpp"

namespace mien {
namespace {

using test::Blob;

struct Fixture {
  Blob blob;
  Bank bank;
  explicit Fixture(Blob b) : blob(std::move(b)) {
    auto r = blob.open();
    if (!r.ok()) ADD_FAILURE() << r.error().what();
    else bank = r.value();
  }
};

Expresser make(const Bank& bank, ExpresserOptions o = {}) {
  auto r = Expresser::create(bank, o);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().what().data());
  return r.value();
}

// A single-variant bank: key k of control c = ramp so every control moves.
Fixture single_variant(float natural = 1.0f) {
  auto spec = test::make_spec({Emotion::Anger}, 1, 5, 39, [](int, int k, std::size_t c) {
    return std::min(1.0f, 0.15f * (k + 1) + 0.01f * static_cast<float>(c % 7));
  });
  spec.emotions[Emotion::Anger][0].natural_intensity = natural;
  return Fixture(Blob(bank::write_bank(spec)));
}

TEST(Expresser, NeverRepeatsAVariantBackToBack) {
  Fixture f(test::prototype_blob(3, 5));
  Expresser x = make(f.bank, {.seed = 11});
  for (Emotion e : kBasicEmotions) {
    int last = -1;
    for (int i = 0; i < 300; ++i) {
      const auto r = x.express(e, 0.8f);
      ASSERT_EQ(r.status, ExpressStatus::Ok);
      ASSERT_NE(r.variant, last) << name_of(e) << " pick " << i;
      last = r.variant;
      x.update(0.05f);
    }
  }
}

TEST(Expresser, SpreadsOverTheBankAndPrefersBetterRatings) {
  auto spec = test::make_spec({Emotion::Sadness}, 6, 3, 39, [](int v, int k, std::size_t c) {
    return c == static_cast<std::size_t>(v) ? 0.3f * (k + 1) : 0.0f;
  });
  const float ratings[] = {2, 2, 5, 5, 9, 9};
  for (int v = 0; v < 6; ++v) spec.emotions[Emotion::Sadness][v].rating = ratings[v];
  Fixture f(Blob(bank::write_bank(spec)));
  Expresser x = make(f.bank, {.seed = 5});
  std::map<int, int> count;
  const int n = 6000;
  for (int i = 0; i < n; ++i) ++count[x.express(Emotion::Sadness, 1.0f).variant];
  for (int v = 0; v < 6; ++v) EXPECT_GT(count[v], n / 30) << "variant " << v << " is almost never shown";
  EXPECT_GT(count[4] + count[5], count[0] + count[1]) << "9-rated variants should be picked more than 2-rated";
  EXPECT_LT(count[4] + count[5], n * 0.6) << "... but only somewhat more often";
}

TEST(Expresser, PrefersVariantsWhoseNaturalIntensityFits) {
  auto spec = test::make_spec({Emotion::Fear}, 4, 3, 39, [](int, int k, std::size_t) { return 0.2f * (k + 1); });
  spec.emotions[Emotion::Fear][0].natural_intensity = 0.2f;
  spec.emotions[Emotion::Fear][1].natural_intensity = 0.25f;
  spec.emotions[Emotion::Fear][2].natural_intensity = 0.95f;
  spec.emotions[Emotion::Fear][3].natural_intensity = 1.0f;
  Fixture f(Blob(bank::write_bank(spec)));
  Expresser x = make(f.bank, {.seed = 1});
  int subtle = 0;
  for (int i = 0; i < 2000; ++i) subtle += x.express(Emotion::Fear, 0.2f).variant <= 1;
  EXPECT_GT(subtle, 1500) << "asked for a subtle fear, got the strong variants too often";
  int strong = 0;
  for (int i = 0; i < 2000; ++i) strong += x.express(Emotion::Fear, 1.0f).variant >= 2;
  EXPECT_GT(strong, 1500);
}

std::vector<float> run_script(const Bank& bank, std::uint64_t seed, std::vector<int>* picks) {
  Expresser x = make(bank, {.seed = seed});
  std::vector<float> trace;
  const Emotion script[] = {Emotion::Anger, Emotion::Happiness, Emotion::Anger, Emotion::Fear,
                            Emotion::Anger, Emotion::Disgust,   Emotion::Anger, Emotion::Surprise};
  for (Emotion e : script) {
    picks->push_back(x.express(e, 0.7f).variant);
    for (int i = 0; i < 20; ++i) {
      x.update(1.0f / 60.0f);
      trace.insert(trace.end(), x.weights().begin(), x.weights().end());
    }
  }
  return trace;
}

TEST(Expresser, IsDeterministicForASeed) {
  Fixture f(test::prototype_blob(9, 6));
  std::vector<int> a, b, c;
  const auto ta = run_script(f.bank, 77, &a);
  const auto tb = run_script(f.bank, 77, &b);
  EXPECT_EQ(a, b);
  EXPECT_EQ(ta, tb) << "same seed, same calls: same weights, bit for bit";
  bool differs = false;
  for (std::uint64_t s = 78; s < 88 && !differs; ++s) {
    c.clear();
    run_script(f.bank, s, &c);
    differs = c != a;
  }
  EXPECT_TRUE(differs) << "other seeds should pick other variants";
}

TEST(Expresser, IntensityZeroIsNeutralOneIsFullAndMonotonicBetween) {
  Fixture f = single_variant();
  const VariantView v = f.bank.variant(Emotion::Anger, 0);
  for (float t : {0.05f, 0.2f, 0.4f, 0.8f, 2.0f}) {  // during the attack, between keys, in the hold
    std::vector<float> prev(39, -1.0f);
    for (int step = 0; step <= 10; ++step) {
      const float intensity = step / 10.0f;
      Expresser x = make(f.bank);
      x.express(Emotion::Anger, intensity);
      x.update(t);
      const auto w = x.weights();
      for (std::size_t c = 0; c < 39; ++c) {
        EXPECT_GE(w[c], prev[c]) << "t=" << t << " intensity " << intensity << " control " << c;
        if (step == 0) {
          EXPECT_EQ(w[c], 0.0f);
        }
        prev[c] = w[c];
      }
      if (step == 10 && t == 2.0f) {  // full intensity in the hold: exactly the last keyframe
        for (std::size_t c = 0; c < 39; ++c) EXPECT_NEAR(w[c], v.weight(4, c, 39), 1e-6f);
      }
    }
  }
}

TEST(Expresser, NaturalIntensityScalesTheStoredFace) {
  Fixture f = single_variant(0.5f);  // stored at half intensity
  const VariantView v = f.bank.variant(Emotion::Anger, 0);
  Expresser x = make(f.bank);
  x.express(Emotion::Anger, 0.5f);
  x.update(5.0f);
  EXPECT_NEAR(x.weights()[3], v.weight(4, 3, 39), 1e-6f) << "asked == natural: as stored";
  Expresser y = make(f.bank, {.max_gain = 1.5f});
  y.express(Emotion::Anger, 1.0f);
  y.update(5.0f);
  EXPECT_NEAR(y.weights()[3], std::min(1.0f, 1.5f * v.weight(4, 3, 39)), 1e-6f) << "gain capped at max_gain";
}

// Largest per-frame change the easing allows: (pi/2) * gain * dt / shortest segment.
float step_bound(const Bank& bank, const ExpresserOptions& o, float dt, float gain) {
  const float shortest = std::min({bank.timing().key_seconds(), o.transition_seconds > 0 ? o.transition_seconds : 1e9f,
                                   o.relax_seconds});
  return std::numbers::pi_v<float> / 2.0f * gain * dt / shortest + 1e-4f;
}

TEST(Expresser, NoWeightJumpsEvenWhenInterrupted) {
  Fixture f(test::prototype_blob(4, 5));
  for (AfterPlay mode : {AfterPlay::Hold, AfterPlay::Loop, AfterPlay::Relax}) {
    ExpresserOptions o{.seed = 3, .after_play = mode};
    Expresser x = make(f.bank, o);
    const float dt = 1.0f / 60.0f;
    // Intensities never exceed natural/… gain <= max_gain; prototype naturals >= 0.55.
    const float bound = step_bound(f.bank, o, dt, o.max_gain);
    std::uint64_t rng = 12345;
    std::vector<float> prev(x.weights().begin(), x.weights().end());
    float worst = 0.0f;
    int interrupts = 0;
    for (int frame = 0; frame < 6000; ++frame) {
      rng = rng * 6364136223846793005ull + 1442695040888963407ull;
      if ((rng >> 33) % 23 == 0) {  // every ~0.4 s, at any phase: mid-attack, mid-key, mid-relax
        const Emotion e = kAllEmotions[(rng >> 40) % kEmotionCount];
        x.express(e, static_cast<float>((rng >> 20) % 1000) / 999.0f);
        ++interrupts;
      }
      x.update(dt);
      for (std::size_t c = 0; c < prev.size(); ++c) {
        worst = std::max(worst, std::fabs(x.weights()[c] - prev[c]));
        prev[c] = x.weights()[c];
      }
    }
    EXPECT_GT(interrupts, 100);
    EXPECT_LE(worst, bound) << "after-play mode " << int(mode);
    EXPECT_GT(worst, 0.01f) << "the face must actually move";
  }
}

TEST(Expresser, DefaultTimingBoundAt60Fps) {
  // The documented figure: with the default options, a bank at natural intensity 1 and
  // the dissertation's timing (24 fps, 4 frames per key), no weight moves more than
  // 0.16 per 60 fps frame.
  // Keys alternate between 0 and 1: every key interval is a full swing.
  Fixture f(Blob(bank::write_bank(test::make_spec({Emotion::Anger}, 1, 6, 39,
                                                  [](int, int k, std::size_t) { return k % 2 ? 0.0f : 1.0f; }))));
  Expresser x = make(f.bank);
  float worst = 0;
  std::vector<float> prev(39, 0.0f);
  for (int frame = 0; frame < 600; ++frame) {
    if (frame % 37 == 0) x.express(frame % 74 ? Emotion::Anger : Emotion::Neutral, 1.0f);
    x.update(1.0f / 60.0f);
    for (std::size_t c = 0; c < 39; ++c) {
      worst = std::max(worst, std::fabs(x.weights()[c] - prev[c]));
      prev[c] = x.weights()[c];
    }
  }
  EXPECT_LE(worst, 0.16f);
  EXPECT_GT(worst, 0.12f) << "the swing should come close to the bound";
}

TEST(Expresser, AfterPlayHoldLoopRelax) {
  Fixture f = single_variant();
  const VariantView v = f.bank.variant(Emotion::Anger, 0);
  const float dt = 1.0f / 60.0f;
  {
    Expresser x = make(f.bank, {.after_play = AfterPlay::Hold});
    x.express(Emotion::Anger, 1.0f);
    for (int i = 0; i < 600; ++i) x.update(dt);
    EXPECT_EQ(x.phase(), Phase::Hold);
    EXPECT_EQ(x.emotion(), Emotion::Anger);
    EXPECT_NEAR(x.weights()[0], v.weight(4, 0, 39), 1e-6f);
  }
  {
    Expresser x = make(f.bank, {.after_play = AfterPlay::Relax, .relax_seconds = 0.5f});
    x.express(Emotion::Anger, 1.0f);
    for (int i = 0; i < 600; ++i) x.update(dt);
    EXPECT_EQ(x.phase(), Phase::Rest);
    EXPECT_EQ(x.emotion(), Emotion::Neutral);
    for (float w : x.weights()) EXPECT_EQ(w, 0.0f);
  }
  {
    Expresser x = make(f.bank, {.after_play = AfterPlay::Loop});
    x.express(Emotion::Anger, 1.0f);
    // One cycle: attack 0.25 + 4 keys * 1/6 + hold 1/3 + return 1/6 ~ 1.42 s. Over 10 s
    // the face must reach the apex and come back near neutral several times.
    int apexes = 0, lows = 0;
    bool high = false;
    for (int i = 0; i < 600; ++i) {
      x.update(dt);
      const float w = x.weights()[0];
      if (!high && w > 0.7f) { high = true; ++apexes; }
      if (high && w < 0.1f) { high = false; ++lows; }
    }
    EXPECT_GE(apexes, 5);
    EXPECT_GE(lows, 5);
    EXPECT_EQ(x.emotion(), Emotion::Anger);
  }
}

TEST(Expresser, NeutralRelaxesFromWhateverPose) {
  Fixture f = single_variant();
  Expresser x = make(f.bank, {.relax_seconds = 0.4f});
  x.express(Emotion::Anger, 1.0f);
  for (int i = 0; i < 30; ++i) x.update(1.0f / 60.0f);
  const float mid = x.weights()[5];
  ASSERT_GT(mid, 0.1f);
  const auto r = x.express(Emotion::Neutral, 1.0f);
  EXPECT_EQ(r.status, ExpressStatus::Ok);
  EXPECT_EQ(r.variant, -1);
  x.update(1.0f / 60.0f);
  EXPECT_NEAR(x.weights()[5], mid, 0.05f) << "no jump when relaxing";
  for (int i = 0; i < 30; ++i) x.update(1.0f / 60.0f);
  for (float w : x.weights()) EXPECT_EQ(w, 0.0f);
  EXPECT_EQ(x.phase(), Phase::Rest);
}

TEST(Expresser, MissingEmotionIsReportedAndTheFaceStaysSane) {
  Fixture f = single_variant();  // anger only
  Expresser x = make(f.bank);
  x.express(Emotion::Anger, 1.0f);
  for (int i = 0; i < 20; ++i) x.update(1.0f / 60.0f);
  const auto r = x.express(Emotion::Surprise, 0.9f);
  EXPECT_EQ(r.status, ExpressStatus::NoVariant);
  EXPECT_EQ(r.emotion, Emotion::Neutral);
  EXPECT_EQ(r.variant, -1);
  for (int i = 0; i < 120; ++i) {
    x.update(1.0f / 60.0f);
    for (float w : x.weights()) ASSERT_TRUE(w >= 0.0f && w <= 1.0f);
  }
  for (float w : x.weights()) EXPECT_EQ(w, 0.0f);
}

TEST(Expresser, BadInputIsClampedOrIgnored) {
  Fixture f = single_variant();
  Expresser x = make(f.bank);
  EXPECT_EQ(x.express(Emotion::Anger, std::nanf("")).status, ExpressStatus::IntensityClamped);
  EXPECT_EQ(x.intensity(), 0.0f);
  EXPECT_EQ(x.express(Emotion::Anger, 7.0f).status, ExpressStatus::IntensityClamped);
  EXPECT_EQ(x.intensity(), 1.0f);
  x.update(0.3f);
  const std::vector<float> before(x.weights().begin(), x.weights().end());
  x.update(std::nanf(""));
  x.update(-1.0f);
  EXPECT_EQ(std::vector<float>(x.weights().begin(), x.weights().end()), before);
  x.update(1e9f);  // a huge step (a paused game resuming) must not hang or break the face
  for (float w : x.weights()) EXPECT_TRUE(w >= 0.0f && w <= 1.0f);
  Expresser unbound;
  EXPECT_EQ(unbound.express(Emotion::Anger, 1.0f).status, ExpressStatus::NoVariant);
  unbound.update(0.1f);
  EXPECT_TRUE(unbound.weights().empty());
  EXPECT_FALSE(Expresser::create(Bank{}).ok());
  EXPECT_FALSE(Expresser::create(f.bank, {.max_gain = 0.5f}).ok());
  EXPECT_FALSE(Expresser::create(f.bank, {.intensity_width = 0.0f}).ok());
}

TEST(Expresser, LoopSurvivesHugeSteps) {
  Fixture f = single_variant();
  Expresser x = make(f.bank, {.after_play = AfterPlay::Loop});
  x.express(Emotion::Anger, 1.0f);
  x.update(1e7f);
  for (float w : x.weights()) EXPECT_TRUE(w >= 0.0f && w <= 1.0f);
  EXPECT_EQ(x.emotion(), Emotion::Anger);
}

// Banks at the edges of the kernels: one keyframe, fewer controls than a block (8),
// exactly one block, and the full capacity.
TEST(Expresser, EdgeSizesPlayWithinTheKeyframes) {
  for (std::size_t controls : {std::size_t{1}, std::size_t{5}, std::size_t{8}, std::size_t{9}, std::size_t{39}}) {
    for (int keys : {1, 2, 5}) {
      auto spec = test::make_spec({Emotion::Anger}, 2, keys, controls, [](int v, int k, std::size_t c) {
        return std::fmod(0.3f * (v + 1) + 0.2f * static_cast<float>(k) + 0.1f * static_cast<float>(c), 1.0f);
      });
      // Exact-size copy, so ASan sees any read past the blob.
      const auto bytes = bank::write_bank(spec);
      std::vector<std::uint64_t> words(bytes.size() / 8 + (bytes.size() % 8 != 0));
      std::memcpy(words.data(), bytes.data(), bytes.size());
      const auto opened = Bank::open(words.data(), bytes.size());
      ASSERT_TRUE(opened.ok()) << opened.error().what();
      for (AfterPlay mode : {AfterPlay::Hold, AfterPlay::Loop, AfterPlay::Relax}) {
        Expresser x = make(opened.value(), {.after_play = mode});
        x.express(Emotion::Anger, 1.0f);
        for (int f = 0; f < 200; ++f) {
          x.update(1.0f / 60.0f);
          ASSERT_EQ(x.weights().size(), controls);
          for (float w : x.weights()) ASSERT_TRUE(w >= 0.0f && w <= 1.0f) << controls << "x" << keys;
        }
        if (mode == AfterPlay::Hold) {
          const VariantView v = opened.value().variant(Emotion::Anger, static_cast<std::size_t>(x.variant()));
          for (std::size_t c = 0; c < controls; ++c)
            EXPECT_NEAR(x.weights()[c], v.weight(static_cast<std::size_t>(keys - 1), c, controls), 1e-6f);
        }
      }
    }
  }
}

TEST(Expresser, InfiniteStepIsIgnored) {
  Fixture f = single_variant();
  for (AfterPlay mode : {AfterPlay::Hold, AfterPlay::Loop, AfterPlay::Relax}) {
    Expresser x = make(f.bank, {.after_play = mode});
    x.express(Emotion::Anger, 1.0f);
    x.update(0.1f);
    const std::vector<float> before(x.weights().begin(), x.weights().end());
    x.update(std::numeric_limits<float>::infinity());
    EXPECT_EQ(std::vector<float>(x.weights().begin(), x.weights().end()), before);
    x.update(1.0f / 60.0f);
    for (std::size_t c = 0; c < before.size(); ++c) EXPECT_NEAR(x.weights()[c], before[c], 0.1f);
  }
}

TEST(Expresser, TwoVariantsAlternate) {
  Fixture f(Blob(bank::write_bank(test::make_spec({Emotion::Happiness}, 2, 3, 39,
                                                  [](int v, int k, std::size_t) { return 0.2f * (k + 1) + 0.1f * v; }))));
  Expresser x = make(f.bank, {.seed = 4});
  int last = x.express(Emotion::Happiness, 1.0f).variant;
  for (int i = 0; i < 50; ++i) {
    const int v = x.express(Emotion::Happiness, 1.0f).variant;
    ASSERT_EQ(v, 1 - last);
    last = v;
  }
}

TEST(CosineEase, MatchesTheFormula) {
  for (int i = 0; i <= 1000; ++i) {
    const float f = i / 1000.0f;
    EXPECT_NEAR(cosine_ease(f), 0.5f - 0.5f * std::cos(std::numbers::pi_v<float> * f), 2e-7f);
  }
  EXPECT_EQ(cosine_ease(-1.0f), cosine_ease(0.0f));
  EXPECT_EQ(cosine_ease(2.0f), cosine_ease(1.0f));
}

// update_all eases the expressed emotions of lanes::kWidth agents at once (lanes::ease);
// update() eases one (kernels::ease, with branches at the ends). Both must give the same
// bits for every argument: inside (0, 1), at and beyond both ends, signed zeros,
// denormals, infinities and NaN.
TEST(CosineEase, InLanesEqualsOneAgentsEaseToTheLastBit) {
  std::vector<float> fs = {0.0f, -0.0f, 1.0f, -1.0f, 2.0f, 1e-45f, -1e-45f, 1e-38f, 0.5f,
                           std::nextafter(1.0f, 0.0f), std::nextafter(1.0f, 2.0f),
                           std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity(),
                           std::numeric_limits<float>::quiet_NaN()};
  for (int i = -100; i <= 100100; ++i) fs.push_back(static_cast<float>(i) / 100000.0f);
  while (fs.size() % 8) fs.push_back(0.25f);
  std::size_t differing = 0;
  for (std::size_t i = 0; i < fs.size(); i += lanes::kWidth) {
    alignas(32) float e[8];
#if MIEN_LANES_SSE2
    lanes::store(e, lanes::ease(lanes::load(fs.data() + i, lanes::Wide{})));
#else
    for (std::size_t j = 0; j < lanes::kWidth; ++j) e[j] = lanes::ease(fs[i + j]);
#endif
    for (std::size_t j = 0; j < lanes::kWidth; ++j) {
      const float one = kernels::ease(fs[i + j]);
      if (std::memcmp(&one, &e[j], sizeof one) != 0 && ++differing < 5)
        ADD_FAILURE() << "f = " << fs[i + j] << ": one agent " << one << ", lanes " << e[j];
    }
  }
  EXPECT_EQ(differing, 0u);
}


// The layers' final pass (kernels::max_scaled, max_of, scaled: SSE2 blocks of 8, the last
// block overlapping) gives what the per-control formula gives, bit for bit, at every
// control count, for equal values, signed zeros, NaN and weights above 1.
TEST(Kernels, LayersFinalPassEqualsThePerControlFormula) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float values[] = {0.0f, -0.0f, 0.25f, 0.5f, 1.0f, 1.5f, nan, 0.75f, 1e-30f};
  constexpr std::size_t kN = std::size(values);
  std::array<float, kMaxControls> pose{}, mult{}, over{}, out{}, want{};
  auto same_bits = [](float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; };
  for (std::size_t n = 1; n <= kMaxControls; ++n) {
    for (std::size_t c = 0; c < n; ++c) {
      pose[c] = values[c % kN];
      mult[c] = values[(c / kN + 2 * c) % kN];
      over[c] = values[(c * 5 + n) % kN];
    }
    kernels::max_scaled(out.data(), pose.data(), mult.data(), over.data(), n);
    for (std::size_t c = 0; c < n; ++c) want[c] = std::max(pose[c] * mult[c], over[c]);
    for (std::size_t c = 0; c < n; ++c) ASSERT_TRUE(same_bits(out[c], want[c])) << "max_scaled n " << n << " c " << c;
    kernels::max_of(out.data(), pose.data(), over.data(), n);
    for (std::size_t c = 0; c < n; ++c) ASSERT_TRUE(same_bits(out[c], std::max(pose[c], over[c]))) << "max_of n " << n << " c " << c;
    kernels::scaled(out.data(), pose.data(), mult.data(), n);
    for (std::size_t c = 0; c < n; ++c) ASSERT_TRUE(same_bits(out[c], pose[c] * mult[c])) << "scaled n " << n << " c " << c;
  }
}

}  // namespace
}  // namespace mien
