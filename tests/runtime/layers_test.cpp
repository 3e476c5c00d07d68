// tests/runtime/layers_test.cpp — what users rely on from the layers above one
// expressed emotion: mixed emotions (blend) stay in [0,1], never jump and give each
// region to the emotion that leads it; driven controls; region gains and ownership
// (a region given away receives no writes); determinism; a faded-out layer leaves the
// single-emotion weights exactly.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <type_traits>
#include <vector>

#include "mien/expresser.hpp"
#include "mien/regions.hpp"
#include "test_banks.hpp"

namespace mien {
namespace {

struct Fixture {
  test::Blob blob = test::prototype_blob(11, 4);
  Bank bank = blob.open().value();
  int c(const char* name) const { return bank.find_control(name); }
};

LayeredExpresser make(const Bank& bank, ExpresserOptions o = {}) {
  auto r = LayeredExpresser::create(bank, o);
  EXPECT_TRUE(r.ok());
  return r.value();
}

// The weight a variant holds on its last key at `intensity` when shown alone.
float held(const Bank& bank, Emotion e, int variant, int control, float intensity, float max_gain = 1.5f) {
  const VariantView v = bank.variant(e, static_cast<std::size_t>(variant));
  const float gain = std::min(max_gain, intensity / v.natural_intensity);
  return std::min(1.0f, gain * v.weight(v.key_count - 1, static_cast<std::size_t>(control), bank.control_count()));
}

TEST(Regions, EveryDefaultControlAndArkitSpellingHasItsRegion) {
  EXPECT_EQ(classify_control("AU1").region, Region::Brows);
  EXPECT_EQ(classify_control("AU4").region, Region::Brows);
  EXPECT_EQ(classify_control("AU12").region, Region::Mouth);
  EXPECT_EQ(classify_control("AU26").region, Region::Mouth);
  EXPECT_EQ(classify_control("AU9").region, Region::MidFace);
  EXPECT_EQ(classify_control("AU38").role, Role::Breath);
  EXPECT_EQ(classify_control("AU43").region, Region::Lids);
  EXPECT_EQ(classify_control("AU43").role, Role::Blink);
  EXPECT_EQ(classify_control("AU5").role, Role::LidRaise);
  EXPECT_EQ(classify_control("AU61").role, Role::EyesLeft);
  EXPECT_EQ(classify_control("AU52").role, Role::HeadRight);
  EXPECT_EQ(classify_control("au63").role, Role::EyesUp);
  EXPECT_EQ(classify_control("Anger").region, Region::Mouth) << "composites move the mouth";
  for (const char* n : {"browDown_L", "browDownLeft", "blendShape1.browInnerUp"})
    EXPECT_EQ(classify_control(n).region, Region::Brows) << n;
  EXPECT_EQ(classify_control("eyeBlink_R").role, Role::Blink);
  EXPECT_EQ(classify_control("eyeLookOutLeft").role, Role::EyesLeft);
  EXPECT_EQ(classify_control("eyeLookIn_R").role, Role::EyesLeft) << "the right eye turning in looks left";
  EXPECT_EQ(classify_control("eyeLookOutRight").role, Role::EyesRight);
  EXPECT_EQ(classify_control("jawOpen").region, Region::Mouth);
  EXPECT_EQ(classify_control("cheekPuff").region, Region::Mouth);
  EXPECT_EQ(classify_control("cheekSquint_L").region, Region::MidFace);
  EXPECT_FALSE(classify_control("tail_wag").known);
  for (std::size_t i = 0; i < kRegionCount; ++i) {
    const Region r = static_cast<Region>(i);
    EXPECT_EQ(parse_region(name_of(r)), r);
  }
  EXPECT_EQ(parse_region("Jaw"), Region::Mouth);
  EXPECT_FALSE(parse_region("elbow").has_value());
  // Every control of the default head is in the table.
  Fixture f;
  for (std::size_t i = 0; i < f.bank.control_count(); ++i)
    EXPECT_TRUE(classify_control(f.bank.control(i)).known) << f.bank.control(i);
}

TEST(Blend, SadSmileKeepsSadBrowsUnderASmile) {
  Fixture f;
  LayeredExpresser x = make(f.bank, {.seed = 2});
  const ExpressResult sad = x.express(Emotion::Sadness, 0.8f);
  const ExpressResult hap = x.blend(Emotion::Happiness, 0.8f);
  ASSERT_EQ(hap.status, ExpressStatus::Ok);
  ASSERT_GE(hap.variant, 0);
  for (int i = 0; i < 240; ++i) x.update(1.0f / 60.0f);
  const auto w = x.weights();
  // Brows: sadness leads (happiness has no brow claim to speak of).
  EXPECT_NEAR(w[f.c("AU1")], held(f.bank, Emotion::Sadness, sad.variant, f.c("AU1"), 0.8f), 1e-4f);
  EXPECT_NEAR(w[f.c("AU4")], held(f.bank, Emotion::Sadness, sad.variant, f.c("AU4"), 0.8f), 1e-4f);
  // Mouth: the smile leads; sadness's lip-corner depressor is held to its small share.
  const float smile = held(f.bank, Emotion::Happiness, hap.variant, f.c("AU12"), 0.8f, 1.5f);
  EXPECT_GT(w[f.c("AU12")], 0.5f * smile);
  const float frown_alone = held(f.bank, Emotion::Sadness, sad.variant, f.c("AU15"), 0.8f);
  ASSERT_GT(frown_alone, 0.2f);
  EXPECT_LT(w[f.c("AU15")], 0.35f * frown_alone) << "a smile and a full frown contradict each other";
  EXPECT_GT(w[f.c("AU6")], 0.2f) << "the smile's cheeks";
}

TEST(Blend, HappilySurprisedAndAngrilyDisgusted) {
  Fixture f;
  {
    LayeredExpresser x = make(f.bank, {.seed = 5});
    const ExpressResult sur = x.express(Emotion::Surprise, 0.8f);
    x.blend(Emotion::Happiness, 0.8f);
    for (int i = 0; i < 240; ++i) x.update(1.0f / 60.0f);
    const auto w = x.weights();
    EXPECT_NEAR(w[f.c("AU2")], held(f.bank, Emotion::Surprise, sur.variant, f.c("AU2"), 0.8f), 1e-4f);
    EXPECT_GT(w[f.c("AU12")], 0.3f) << "the smile";
    const float jaw_alone = held(f.bank, Emotion::Surprise, sur.variant, f.c("AU26"), 0.8f);
    EXPECT_GT(w[f.c("AU26")], 0.1f * jaw_alone) << "lips apart (Du et al. 2014: 1+2+12+25)";
    EXPECT_LT(w[f.c("AU26")], 0.7f * jaw_alone) << "but not surprise's full jaw drop under a smile";
  }
  {
    LayeredExpresser x = make(f.bank, {.seed = 6});
    const ExpressResult ang = x.express(Emotion::Anger, 0.8f);
    const ExpressResult dis = x.blend(Emotion::Disgust, 0.8f);
    for (int i = 0; i < 240; ++i) x.update(1.0f / 60.0f);
    const auto w = x.weights();
    EXPECT_NEAR(w[f.c("AU4")], std::max(held(f.bank, Emotion::Anger, ang.variant, f.c("AU4"), 0.8f), 0.0f), 1e-4f);
    EXPECT_GT(w[f.c("AU9")], 0.5f * held(f.bank, Emotion::Disgust, dis.variant, f.c("AU9"), 0.8f))
        << "disgust's nose";
  }
}

TEST(Blend, SlotsFadeOutAndFree) {
  Fixture f;
  LayeredExpresser x = make(f.bank, {.seed = 1});
  x.express(Emotion::Anger, 0.7f);
  EXPECT_EQ(x.blend(Emotion::Neutral, 0.5f).status, ExpressStatus::NoVariant);
  EXPECT_EQ(x.blend(Emotion::Disgust, 0.6f).status, ExpressStatus::Ok);
  EXPECT_EQ(x.blend(Emotion::Sadness, 0.4f).status, ExpressStatus::Ok);
  EXPECT_EQ(x.blend(Emotion::Fear, 0.4f).status, ExpressStatus::NoFreeSlot);
  EXPECT_EQ(x.blend(Emotion::Sadness, 1.7f).status, ExpressStatus::IntensityClamped);
  for (int i = 0; i < 60; ++i) x.update(1.0f / 60.0f);
  EXPECT_NEAR(x.blend_amount(Emotion::Sadness), 1.0f, 1e-6f);
  x.blend(Emotion::Sadness, 0.0f, 0.3f);
  for (int i = 0; i < 12; ++i) x.update(1.0f / 60.0f);
  EXPECT_GT(x.blend_amount(Emotion::Sadness), 0.0f) << "still fading";
  for (int i = 0; i < 12; ++i) x.update(1.0f / 60.0f);
  EXPECT_EQ(x.blend_amount(Emotion::Sadness), 0.0f);
  EXPECT_EQ(x.blend(Emotion::Fear, 0.4f).status, ExpressStatus::Ok) << "the faded slot is free again";
}

TEST(Blend, AFadedOutMixLeavesExactlyTheSingleEmotionWeights) {
  Fixture f;
  LayeredExpresser alone = make(f.bank, {.seed = 9});
  LayeredExpresser mixed = make(f.bank, {.seed = 9});
  alone.express(Emotion::Sadness, 0.9f);
  mixed.express(Emotion::Sadness, 0.9f);  // same pick: blend picks after it
  mixed.blend(Emotion::Happiness, 0.9f, 0.3f);
  for (int i = 0; i < 90; ++i) alone.update(1.0f / 60.0f), mixed.update(1.0f / 60.0f);
  mixed.blend(Emotion::Happiness, 0.0f, 0.3f);
  for (int i = 0; i < 120; ++i) alone.update(1.0f / 60.0f), mixed.update(1.0f / 60.0f);
  ASSERT_EQ(alone.weights().size(), mixed.weights().size());
  for (std::size_t c = 0; c < alone.weights().size(); ++c)
    EXPECT_EQ(alone.weights()[c], mixed.weights()[c]) << f.bank.control(c);
}

// Largest per-frame change of any weight under the layers: the key playback's bound,
// plus shares moving at kShareRate, plus amount, drive and gain eases (>= kMinEase).
float layered_bound(const Bank& bank, const ExpresserOptions& o, float dt) {
  const float pi2 = std::numbers::pi_v<float> / 2.0f;
  const float shortest = std::min({bank.timing().key_seconds(), o.transition_seconds, o.relax_seconds});
  return pi2 * o.max_gain * dt / shortest + Expresser::kShareRate * dt + 2.0f * pi2 * dt / Expresser::kMinEaseSeconds +
         1e-4f;
}

TEST(Blend, RandomMixesStayInRangeAndNeverJump) {
  Fixture f;
  ExpresserOptions o{.seed = 4, .after_play = AfterPlay::Loop};
  LayeredExpresser x = make(f.bank, o);
  const float dt = 1.0f / 60.0f;
  const float bound = layered_bound(f.bank, o, dt);
  std::uint64_t rng = 77;
  std::vector<float> prev(x.weights().begin(), x.weights().end());
  float worst = 0.0f;
  int calls = 0;
  for (int frame = 0; frame < 12000; ++frame) {
    rng = rng * 6364136223846793005ull + 1442695040888963407ull;
    const unsigned pick = static_cast<unsigned>(rng >> 33);
    const Emotion e = kAllEmotions[(rng >> 45) % kEmotionCount];
    const float amount = static_cast<float>((rng >> 20) % 1000) / 999.0f;
    switch (pick % 41) {
      case 0: x.express(e, amount), ++calls; break;
      case 1: case 2: x.blend(e, amount, 0.05f * static_cast<float>(pick % 9)), ++calls; break;
      case 3: static_cast<void>(x.drive((rng >> 12) % f.bank.control_count(), amount, 0.0f)), ++calls; break;  // may be full: allowed
      case 4: x.set_region_gain(static_cast<Region>((rng >> 50) % kRegionCount), amount, 0.0f), ++calls; break;
      default: break;
    }
    x.update(dt);
    const auto w = x.weights();
    for (std::size_t c = 0; c < prev.size(); ++c) {
      ASSERT_GE(w[c], 0.0f);
      ASSERT_LE(w[c], 1.0f);
      worst = std::max(worst, std::fabs(w[c] - prev[c]));
      prev[c] = w[c];
    }
  }
  EXPECT_GT(calls, 1000);
  EXPECT_LE(worst, bound);
  EXPECT_GT(worst, 0.02f) << "the face must actually move";
}

TEST(Drive, EasesToTheAmountAndReleases) {
  Fixture f;
  LayeredExpresser x = make(f.bank, {.seed = 1});
  const auto au12 = static_cast<std::size_t>(f.c("AU12"));
  ASSERT_TRUE(x.drive(au12, 0.7f, 0.2f).ok());
  x.update(0.1f);
  EXPECT_GT(x.weights()[au12], 0.1f);
  EXPECT_LT(x.weights()[au12], 0.7f);
  x.update(0.15f);
  EXPECT_FLOAT_EQ(x.weights()[au12], 0.7f);
  ASSERT_TRUE(x.drive(au12, 0.0f, 0.2f).ok());
  x.update(0.3f);
  EXPECT_EQ(x.weights()[au12], 0.0f);
  EXPECT_EQ(x.drive(999, 0.5f, 0.1f).error().code, Errc::InvalidArgument);
  EXPECT_EQ(x.drive(au12, 1.5f, 0.1f).error().code, Errc::InvalidArgument);
  for (std::size_t c = 0; c < kMaxDriven; ++c) EXPECT_TRUE(x.drive(c, 0.5f, 0.1f).ok());
  EXPECT_EQ(x.drive(kMaxDriven, 0.5f, 0.1f).error().code, Errc::CapacityExceeded);
}

TEST(Regions, GainScalesOnlyItsRegion) {
  Fixture f;
  LayeredExpresser a = make(f.bank, {.seed = 3});
  LayeredExpresser b = make(f.bank, {.seed = 3});
  a.express(Emotion::Happiness, 0.9f);
  b.express(Emotion::Happiness, 0.9f);
  b.set_region_gain(Region::Mouth, 0.3f, 0.2f);
  for (int i = 0; i < 120; ++i) a.update(1.0f / 60.0f), b.update(1.0f / 60.0f);
  EXPECT_NEAR(b.region_gain(Region::Mouth), 0.3f, 1e-6f);
  EXPECT_NEAR(b.weights()[f.c("AU12")], 0.3f * a.weights()[f.c("AU12")], 1e-5f);
  EXPECT_EQ(b.weights()[f.c("AU6")], a.weights()[f.c("AU6")]) << "the cheeks are the mid-face";
}

TEST(Regions, ARegionGivenAwayReceivesNoWrites) {
  Fixture f;
  LayeredExpresser x = make(f.bank, {.seed = 3, .liveliness = {.enabled = true}});
  x.express(Emotion::Happiness, 0.9f);
  x.blend(Emotion::Surprise, 0.5f);
  EXPECT_TRUE(x.drive(static_cast<std::size_t>(f.c("AU26")), 0.6f, 0.1f).ok());
  x.give_region(Region::Mouth);
  EXPECT_FALSE(x.owns(Region::Mouth));
  EXPECT_TRUE(x.owns(Region::Brows));
  std::vector<float> dst(f.bank.control_count(), -7.0f);
  for (int i = 0; i < 300; ++i) {
    x.update(1.0f / 60.0f);
    x.write_to(dst);
    for (std::size_t c = 0; c < dst.size(); ++c) {
      if (classify_control(f.bank.control(c)).region == Region::Mouth)
        ASSERT_EQ(dst[c], -7.0f) << f.bank.control(c) << " was written";
      else
        ASSERT_EQ(dst[c], x.weights()[c]);
    }
  }
  EXPECT_GT(x.weights()[f.c("AU12")], 0.3f) << "weights() still shows the mouth mien would make";
  x.claim_region(Region::Mouth);
  x.write_to(dst);
  EXPECT_EQ(dst[f.c("AU12")], x.weights()[f.c("AU12")]);
  std::vector<float> shorter(3, -7.0f);
  x.write_to(shorter);
  EXPECT_EQ(shorter[0], -7.0f) << "a short span is not written";
}

TEST(Layers, BadLivelinessOptionsAreRefusedWithAMessage) {
  Fixture f;
  ExpresserOptions o;
  o.liveliness.blink = 1.5f;
  auto bad = Expresser::create(f.bank, o);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().code, Errc::InvalidArgument);
  EXPECT_NE(bad.error().what().find("dials"), std::string_view::npos);
  LayeredExpresser x = make(f.bank, {.seed = 1});
  LivelinessOptions l;
  l.enabled = true;
  l.blinks.rest_per_minute = -3.0f;
  EXPECT_FALSE(x.set_liveliness(l).ok());
  l.blinks.rest_per_minute = 17.0f;
  l.gaze_options.eye_seconds = 0.0f;
  EXPECT_FALSE(x.set_liveliness(l).ok());
  l.gaze_options.eye_seconds = 0.03f;
  EXPECT_TRUE(x.set_liveliness(l).ok());
  Expresser unbound;
  EXPECT_FALSE(unbound.set_liveliness(l).ok());
  EXPECT_EQ(unbound.drive(0, 0.5f, 0.1f).error().code, Errc::InvalidArgument);
  EXPECT_EQ(unbound.blend(Emotion::Anger, 0.5f).status, ExpressStatus::NoVariant);
}

TEST(Layers, SameSeedSameWeightsWithEveryLayer) {
  Fixture f;
  auto run = [&](std::uint64_t seed) {
    LayeredExpresser x = make(f.bank, {.seed = seed, .liveliness = {.enabled = true}});
    std::vector<float> trace;
    x.express(Emotion::Sadness, 0.7f);
    x.blend(Emotion::Happiness, 0.6f);
    x.look_at(20.0f, 5.0f);
    for (int i = 0; i < 1200; ++i) {
      if (i == 300) x.set_speaking(true);
      if (i == 500) {
        EXPECT_TRUE(x.drive(static_cast<std::size_t>(f.c("AU26")), 0.5f, 0.2f).ok());
      }
      if (i == 700) x.look_ahead();
      x.update(1.0f / 60.0f);
      trace.insert(trace.end(), x.weights().begin(), x.weights().end());
    }
    return trace;
  };
  EXPECT_EQ(run(5), run(5));
  EXPECT_NE(run(5), run(6));
}

// Issue 26: an agent pays for the layers it uses. Without layer storage it plays one
// emotion at a time and every layered call says so and changes nothing.
TEST(Layers, AnAgentWithoutStorageRefusesLayeredCallsAndChangesNothing) {
  Fixture f;
  static_assert(sizeof(Expresser) <= 1024, "a single-emotion agent is at most 1 KB");
  Expresser plain = Expresser::create(f.bank, {.seed = 4}).value();
  Expresser twin = Expresser::create(f.bank, {.seed = 4}).value();
  EXPECT_FALSE(plain.has_layers());
  plain.express(Emotion::Anger, 0.8f);
  twin.express(Emotion::Anger, 0.8f);
  EXPECT_EQ(plain.blend(Emotion::Happiness, 0.5f).status, ExpressStatus::NoLayers);
  const Status driven = plain.drive(static_cast<std::size_t>(f.c("AU26")), 0.5f, 0.2f);
  ASSERT_FALSE(driven.ok());
  EXPECT_EQ(driven.error().code, Errc::InvalidArgument);
  EXPECT_NE(driven.error().what().find("layer storage"), std::string_view::npos);
  EXPECT_FALSE(plain.set_region_gain(Region::Mouth, 0.3f));
  EXPECT_FALSE(plain.look_at(20.0f, 5.0f));
  LivelinessOptions alive;
  alive.enabled = true;
  EXPECT_FALSE(plain.set_liveliness(alive).ok());
  alive.enabled = false;
  EXPECT_TRUE(plain.set_liveliness(alive).ok()) << "dials for later are kept";
  EXPECT_EQ(plain.region_gain(Region::Mouth), 1.0f);
  EXPECT_EQ(plain.blend_amount(Emotion::Happiness), 0.0f);
  ExpresserOptions living;
  living.liveliness.enabled = true;
  const auto refused = Expresser::create(f.bank, living);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().what().find("layer storage"), std::string_view::npos);
  for (int i = 0; i < 90; ++i) {
    plain.update(1.0f / 60.0f);
    twin.update(1.0f / 60.0f);
  }
  EXPECT_TRUE(std::equal(plain.weights().begin(), plain.weights().end(), twin.weights().begin()));
  EXPECT_GT(*std::max_element(plain.weights().begin(), plain.weights().end()), 0.1f) << "the emotion shows";
}

// Storage attached later starts fresh and works; moved to other storage the face goes
// on exactly as it would have; given back, the face shows the expression alone.
TEST(Layers, StorageAttachesMovesAndDetachesWithoutAJump) {
  Fixture f;
  Layers first, second;
  Expresser a = Expresser::create(f.bank, {.seed = 8}).value();
  Expresser b = Expresser::create(f.bank, {.seed = 8}, first).value();
  ASSERT_TRUE(a.attach_layers(second).ok());  // attached after create: the same fresh state
  for (Expresser* x : {&a, &b}) {
    x->express(Emotion::Sadness, 0.7f);
    x->blend(Emotion::Surprise, 0.5f);
    ASSERT_TRUE(x->drive(static_cast<std::size_t>(f.c("AU26")), 0.6f, 0.2f).ok());
    EXPECT_TRUE(x->look_at(25.0f, 0.0f));
    for (int i = 0; i < 30; ++i) x->update(1.0f / 60.0f);
  }
  EXPECT_TRUE(std::equal(a.weights().begin(), a.weights().end(), b.weights().begin()));
  // A copy shares b's storage until it gets its own: attach_layers copies the state over.
  Expresser fork = b;
  Layers own;
  ASSERT_TRUE(fork.attach_layers(own).ok());
  for (int i = 0; i < 60; ++i) {
    b.update(1.0f / 60.0f);
    fork.update(1.0f / 60.0f);
  }
  EXPECT_TRUE(std::equal(b.weights().begin(), b.weights().end(), fork.weights().begin()));
  EXPECT_GT(b.weights()[static_cast<std::size_t>(f.c("AU26"))], 0.5f) << "the driven control shows";
  // Given back: the next update shows what an agent without layers shows.
  Expresser plain = Expresser::create(f.bank, {.seed = 8}).value();
  plain.express(Emotion::Sadness, 0.7f);
  for (int i = 0; i < 90; ++i) plain.update(1.0f / 60.0f);  // the same steps as b
  b.detach_layers();
  EXPECT_FALSE(b.has_layers());
  EXPECT_EQ(b.blend(Emotion::Anger, 0.5f).status, ExpressStatus::NoLayers);
  b.update(1.0f / 60.0f);
  plain.update(1.0f / 60.0f);
  EXPECT_TRUE(std::equal(b.weights().begin(), b.weights().end(), plain.weights().begin()));
  EXPECT_FALSE(Expresser{}.attach_layers(own).ok()) << "an unbound agent takes no storage";
}

// LayeredExpresser carries its own storage: copies are independent agents, and it does
// not slice into an Expresser (that copy would point at the original's layers).
static_assert(!std::is_constructible_v<Expresser, const LayeredExpresser&>);
static_assert(!std::is_assignable_v<Expresser&, const LayeredExpresser&>);
static_assert(std::is_convertible_v<LayeredExpresser&, Expresser&>, "binds as an Expresser&");
TEST(Layers, LayeredExpresserCopiesHaveTheirOwnLayers) {
  Fixture f;
  LayeredExpresser x = LayeredExpresser::create(f.bank, {.seed = 2, .liveliness = {.enabled = true}}).value();
  x.express(Emotion::Happiness, 0.8f);
  x.blend(Emotion::Anger, 0.4f);
  for (int i = 0; i < 20; ++i) x.update(1.0f / 60.0f);
  LayeredExpresser y = x;
  y.look_at(-30.0f, 0.0f);  // only y looks aside
  for (int i = 0; i < 60; ++i) {
    x.update(1.0f / 60.0f);
    y.update(1.0f / 60.0f);
  }
  EXPECT_NE(x.liveliness().head_yaw, y.liveliness().head_yaw);
  LayeredExpresser z;
  z = x;  // assigned: a copy of x's state in z's own storage
  for (int i = 0; i < 30; ++i) {
    x.update(1.0f / 60.0f);
    z.update(1.0f / 60.0f);
  }
  EXPECT_TRUE(std::equal(x.weights().begin(), x.weights().end(), z.weights().begin()));
  EXPECT_EQ(x.liveliness().blinks, z.liveliness().blinks);
}

}  // namespace
}  // namespace mien
