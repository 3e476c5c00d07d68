// tests/capi/c_api_test.cpp — the C API (mien/mien.h) is the C++ runtime, one to one:
// the same calls give bit-equal weights (every layer, crowds, rig maps), the same
// errors with the same messages, and NULL or out-of-range arguments are refused, never
// a crash.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "mien/mien.h"
#include "mien/mien.hpp"
#include "test_banks.hpp"

namespace mien {
namespace {

// A bank opened through both APIs over one blob.
struct Both {
  test::Blob blob = test::prototype_blob(7, 5);
  Bank cpp = blob.open().value();
  mien_bank* c = nullptr;
  Both() {
    mien_error err{};
    EXPECT_EQ(mien_bank_open(blob.data(), blob.size(), &c, &err), MIEN_OK) << err.message;
  }
  ~Both() { mien_bank_close(c); }
};

std::vector<float> c_weights(const mien_expresser* e) {
  std::vector<float> w(mien_weights(e, nullptr, 0));
  EXPECT_EQ(mien_weights(e, w.data(), w.size()), w.size());
  return w;
}

std::vector<float> cpp_weights(const Expresser& e) { return {e.weights().begin(), e.weights().end()}; }

TEST(CApi, VersionsAndNames) {
  EXPECT_EQ(mien_abi_version(), static_cast<uint32_t>(MIEN_ABI_VERSION));
  EXPECT_STREQ(mien_version(), "0.1.0");
  EXPECT_EQ(mien_bank_format_version(), kBankFormatVersion);
  EXPECT_STREQ(mien_status_name(MIEN_OK), "ok");
  EXPECT_STREQ(mien_status_name(MIEN_ERR_CHECKSUM_MISMATCH), "checksum mismatch");
  EXPECT_STREQ(mien_status_name(MIEN_ERR_OUT_OF_MEMORY), "out of memory");
  EXPECT_STREQ(mien_status_name(42), "unknown");
}

TEST(CApi, BankQueriesMatchTheCppBank) {
  Both b;
  ASSERT_NE(b.c, nullptr);
  ASSERT_EQ(mien_bank_control_count(b.c), b.cpp.control_count());
  char name[64];
  for (std::size_t i = 0; i < b.cpp.control_count(); ++i) {
    EXPECT_EQ(mien_bank_control_name(b.c, i, name, sizeof name), b.cpp.control(i).size());
    EXPECT_EQ(std::string(name), std::string(b.cpp.control(i)));
    EXPECT_EQ(mien_bank_find_control(b.c, name), static_cast<int32_t>(i));
  }
  // Truncated to the buffer, NUL-terminated, full length returned.
  char small[3];
  EXPECT_EQ(mien_bank_control_name(b.c, 0, small, sizeof small), b.cpp.control(0).size());
  EXPECT_EQ(std::strlen(small), 2u);
  EXPECT_EQ(mien_bank_control_name(b.c, 999, name, sizeof name), 0u);
  EXPECT_STREQ(name, "");
  EXPECT_EQ(mien_bank_find_control(b.c, "no such control"), -1);
  for (Emotion e : kAllEmotions) {
    std::size_t n = 99;
    EXPECT_EQ(mien_bank_variant_count(b.c, static_cast<mien_emotion>(e), &n), MIEN_OK);
    EXPECT_EQ(n, b.cpp.variant_count(e));
  }
  std::size_t n = 99;
  EXPECT_EQ(mien_bank_variant_count(b.c, 7, &n), MIEN_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(n, 0u);
  EXPECT_EQ(mien_bank_variant_count(b.c, -1, &n), MIEN_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(mien_bank_variant_count(b.c, MIEN_ANGER, nullptr), MIEN_ERR_INVALID_ARGUMENT);
  const mien_timing t = mien_bank_timing(b.c);
  EXPECT_EQ(t.fps, b.cpp.timing().fps);
  EXPECT_EQ(t.frames_per_key, b.cpp.timing().frames_per_key);
  EXPECT_EQ(t.hold_frames, b.cpp.timing().hold_frames);
}

TEST(CApi, BadBlobsGiveTheCppErrorAndMessage) {
  test::Blob blob = test::prototype_blob();
  blob.data()[blob.size() / 2] ^= std::byte{0x10};
  const auto want = blob.open();
  ASSERT_FALSE(want.ok());
  mien_bank* bank = reinterpret_cast<mien_bank*>(&blob);  // must be overwritten with NULL
  mien_error err{};
  EXPECT_EQ(mien_bank_open(blob.data(), blob.size(), &bank, &err), static_cast<mien_status>(want.error().code));
  EXPECT_EQ(bank, nullptr);
  EXPECT_EQ(err.code, static_cast<mien_status>(want.error().code));
  EXPECT_STREQ(err.message, want.error().message);
  EXPECT_EQ(mien_bank_open(blob.data(), 0, &bank, nullptr), MIEN_ERR_EMPTY);  // error may be NULL
  EXPECT_EQ(mien_bank_open(nullptr, 10, &bank, &err), MIEN_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(mien_bank_open(blob.data(), blob.size(), nullptr, &err), MIEN_ERR_INVALID_ARGUMENT);
  EXPECT_STREQ(err.message, "out is NULL");
}

TEST(CApi, DefaultOptionsAreTheCppDefaults) {
  mien_expresser_options o;
  std::memset(&o, 0xAB, sizeof o);
  mien_expresser_options_init(&o);
  const ExpresserOptions d;
  EXPECT_EQ(o.seed, d.seed);
  EXPECT_EQ(o.transition_seconds, d.transition_seconds);
  EXPECT_EQ(o.after_play, static_cast<int32_t>(d.after_play));
  EXPECT_EQ(o.relax_seconds, d.relax_seconds);
  EXPECT_EQ(o.max_gain, d.max_gain);
  EXPECT_EQ(o.rating_preference, d.rating_preference);
  EXPECT_EQ(o.intensity_width, d.intensity_width);
  EXPECT_EQ(o.liveliness.enabled, 0);
  EXPECT_EQ(o.liveliness.blink, d.liveliness.blink);
  EXPECT_EQ(o.liveliness.breaths_per_minute, d.liveliness.breaths_per_minute);
  EXPECT_EQ(o.liveliness.head_yaw_degrees, d.liveliness.gaze_options.head_yaw_degrees);
}

TEST(CApi, BadOptionsAreRefusedWithTheCppMessage) {
  Both b;
  mien_expresser_options o;
  mien_expresser_options_init(&o);
  o.max_gain = 0.5f;
  mien_expresser* e = nullptr;
  mien_error err{};
  EXPECT_EQ(mien_expresser_create(b.c, &o, &e, &err), MIEN_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(e, nullptr);
  EXPECT_STREQ(err.message, "max_gain must be >= 1");
  mien_expresser_options_init(&o);
  o.after_play = 9;
  EXPECT_EQ(mien_expresser_create(b.c, &o, &e, &err), MIEN_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(mien_expresser_create(nullptr, nullptr, &e, &err), MIEN_ERR_INVALID_ARGUMENT);
  EXPECT_STREQ(err.message, "bank is NULL");
}

// Every call of the agent API, in the same order on both sides, over 20 s at 60 fps.
TEST(CApi, EveryLayerGivesBitEqualWeights) {
  Both b;
  mien_expresser_options co;
  mien_expresser_options_init(&co);
  co.seed = 11;
  co.after_play = MIEN_AFTER_PLAY_LOOP;
  co.liveliness.enabled = 1;
  co.liveliness.stillness = 0.2f;
  mien_expresser* c = nullptr;
  ASSERT_EQ(mien_expresser_create(b.c, &co, &c, nullptr), MIEN_OK);
  ExpresserOptions o{.seed = 11, .after_play = AfterPlay::Loop};
  o.liveliness.enabled = true;
  o.liveliness.stillness = 0.2f;
  LayeredExpresser cpp = LayeredExpresser::create(b.cpp, o).value();

  std::vector<float> cw(b.cpp.control_count(), 0.25f), pw = cw;
  for (int frame = 0; frame < 1200; ++frame) {
    if (frame % 97 == 0) {
      const Emotion e = kBasicEmotions[frame / 97 % 6];
      const mien_express_result r = mien_express(c, static_cast<mien_emotion>(e), 0.7f);
      const ExpressResult want = cpp.express(e, 0.7f);
      ASSERT_EQ(r.variant, want.variant);
      ASSERT_EQ(r.status, static_cast<mien_express_status>(want.status));
    }
    if (frame % 131 == 0) {
      const Emotion e = kBasicEmotions[(frame / 131 + 2) % 6];
      const mien_express_result r = mien_blend(c, static_cast<mien_emotion>(e), 0.5f, 0.3f);
      ASSERT_EQ(r.variant, cpp.blend(e, 0.5f, 0.3f).variant);
      float amount = -1.0f;
      ASSERT_EQ(mien_blend_amount(c, static_cast<mien_emotion>(e), &amount), MIEN_OK);
      ASSERT_EQ(amount, cpp.blend_amount(e));
    }
    if (frame % 53 == 0) {
      const std::size_t ctl = static_cast<std::size_t>(frame) % b.cpp.control_count();
      ASSERT_EQ(mien_drive(c, ctl, 0.6f, 0.25f, nullptr) == MIEN_OK, cpp.drive(ctl, 0.6f, 0.25f).ok());
    }
    if (frame % 71 == 0) {
      ASSERT_EQ(mien_set_region_gain(c, MIEN_REGION_MOUTH, frame % 2 ? 0.3f : 1.0f, 0.2f), MIEN_OK);
      cpp.set_region_gain(Region::Mouth, frame % 2 ? 0.3f : 1.0f, 0.2f);
    }
    if (frame % 89 == 0) {
      mien_look_at(c, 20.0f - static_cast<float>(frame % 40), 4.0f);
      cpp.look_at(20.0f - static_cast<float>(frame % 40), 4.0f);
    }
    if (frame % 300 == 150) {
      mien_look_ahead(c);
      cpp.look_ahead();
    }
    if (frame % 113 == 0) {
      mien_set_speaking(c, frame % 2);
      cpp.set_speaking(frame % 2 != 0);
    }
    if (frame % 149 == 0) {
      if (frame % 2) {
        ASSERT_EQ(mien_give_region(c, MIEN_REGION_MOUTH), MIEN_OK);
        cpp.give_region(Region::Mouth);
      } else {
        ASSERT_EQ(mien_claim_region(c, MIEN_REGION_MOUTH), MIEN_OK);
        cpp.claim_region(Region::Mouth);
      }
      int32_t owned = -1;
      ASSERT_EQ(mien_owns_region(c, MIEN_REGION_MOUTH, &owned), MIEN_OK);
      ASSERT_EQ(owned != 0, cpp.owns(Region::Mouth));
    }
    mien_update(c, 1.0f / 60.0f);
    cpp.update(1.0f / 60.0f);
    ASSERT_EQ(c_weights(c), cpp_weights(cpp)) << "frame " << frame;
    EXPECT_EQ(mien_write_to(c, cw.data(), cw.size()), cw.size());
    cpp.write_to(pw);
    ASSERT_EQ(cw, pw) << "frame " << frame;
  }
  EXPECT_EQ(mien_expresser_emotion(c), static_cast<mien_emotion>(cpp.emotion()));
  EXPECT_EQ(mien_expresser_variant(c), cpp.variant());
  EXPECT_EQ(mien_expresser_phase(c), static_cast<mien_phase>(cpp.phase()));
  float gain = -1.0f;
  EXPECT_EQ(mien_region_gain(c, MIEN_REGION_MOUTH, &gain), MIEN_OK);
  EXPECT_EQ(gain, cpp.region_gain(Region::Mouth));
  const mien_liveliness_status ls = mien_liveliness(c);
  EXPECT_EQ(ls.blinks, cpp.liveliness().blinks);
  EXPECT_GT(ls.blinks, 0u);
  EXPECT_EQ(ls.eye_yaw, cpp.liveliness().eye_yaw);
  mien_expresser_destroy(c);
}

TEST(CApi, LivelinessCanBeSetAndBadDialsAreRefused) {
  Both b;
  mien_expresser* c = nullptr;
  ASSERT_EQ(mien_expresser_create(b.c, nullptr, &c, nullptr), MIEN_OK);
  LayeredExpresser cpp = LayeredExpresser::create(b.cpp).value();
  mien_expresser_options d;
  mien_expresser_options_init(&d);
  mien_liveliness_options live = d.liveliness;
  live.enabled = 1;
  live.blink = 0.5f;
  EXPECT_EQ(mien_set_liveliness(c, &live, nullptr), MIEN_OK);
  LivelinessOptions want;
  want.enabled = true;
  want.blink = 0.5f;
  ASSERT_TRUE(cpp.set_liveliness(want).ok());
  for (int i = 0; i < 600; ++i) {
    mien_update(c, 1.0f / 60.0f);
    cpp.update(1.0f / 60.0f);
  }
  EXPECT_EQ(c_weights(c), cpp_weights(cpp));
  live.blink = 2.0f;
  LivelinessOptions bad = want;
  bad.blink = 2.0f;
  mien_error err{};
  const Status s = cpp.set_liveliness(bad);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(mien_set_liveliness(c, &live, &err), static_cast<mien_status>(s.error().code));
  EXPECT_STREQ(err.message, s.error().message);
  EXPECT_EQ(mien_set_liveliness(c, nullptr, &err), MIEN_ERR_INVALID_ARGUMENT);
  mien_expresser_destroy(c);
}

TEST(CApi, DriveRefusesABadControlWithAMessage) {
  Both b;
  mien_expresser* c = nullptr;
  ASSERT_EQ(mien_expresser_create(b.c, nullptr, &c, nullptr), MIEN_OK);
  mien_error err{};
  LayeredExpresser cpp = LayeredExpresser::create(b.cpp).value();
  const Status want = cpp.drive(999, 0.5f, 0.2f);
  ASSERT_FALSE(want.ok());
  EXPECT_EQ(mien_drive(c, 999, 0.5f, 0.2f, &err), MIEN_ERR_INVALID_ARGUMENT);
  EXPECT_STREQ(err.message, want.error().message);
  for (std::size_t i = 0; i < kMaxDriven; ++i) EXPECT_EQ(mien_drive(c, i, 0.5f, 0.2f, &err), MIEN_OK);
  EXPECT_EQ(mien_drive(c, kMaxDriven, 0.5f, 0.2f, &err), MIEN_ERR_CAPACITY_EXCEEDED);
  EXPECT_EQ(mien_drive(nullptr, 0, 0.5f, 0.2f, &err), MIEN_ERR_INVALID_ARGUMENT);
  mien_expresser_destroy(c);
}

// Every call that takes an emotion or a region answers a value outside its enum the
// same way: refused with a status, nothing changed (never a fallback to another one).
TEST(CApi, OutOfRangeEnumsAreRefusedTheSameWayByEveryCall) {
  Both b;
  mien_expresser* c = nullptr;
  ASSERT_EQ(mien_expresser_create(b.c, nullptr, &c, nullptr), MIEN_OK);
  LayeredExpresser cpp = LayeredExpresser::create(b.cpp).value();
  const mien_express_result shown = mien_express(c, MIEN_ANGER, 0.7f);
  cpp.express(Emotion::Anger, 0.7f);
  ASSERT_EQ(shown.status, MIEN_EXPRESS_OK);
  for (int32_t bad : {7, 200, -1, INT32_MIN}) {
    for (const mien_express_result r : {mien_express(c, bad, 0.5f), mien_blend(c, bad, 0.5f, 0.2f)}) {
      EXPECT_EQ(r.status, MIEN_EXPRESS_INVALID_ARGUMENT) << bad;
      EXPECT_EQ(r.emotion, MIEN_ANGER) << "the face goes on showing anger";
      EXPECT_EQ(r.variant, shown.variant);
    }
    float f = -1.0f;
    EXPECT_EQ(mien_blend_amount(c, bad, &f), MIEN_ERR_INVALID_ARGUMENT);
    EXPECT_EQ(f, 0.0f);
  }
  for (int32_t bad : {5, 9, -3}) {
    EXPECT_EQ(mien_set_region_gain(c, bad, 0.0f, 0.1f), MIEN_ERR_INVALID_ARGUMENT) << bad;
    EXPECT_EQ(mien_give_region(c, bad), MIEN_ERR_INVALID_ARGUMENT);
    EXPECT_EQ(mien_claim_region(c, bad), MIEN_ERR_INVALID_ARGUMENT);
    int32_t owned = -1;
    EXPECT_EQ(mien_owns_region(c, bad, &owned), MIEN_ERR_INVALID_ARGUMENT);
    EXPECT_EQ(owned, 0);
    float gain = -1.0f;
    EXPECT_EQ(mien_region_gain(c, bad, &gain), MIEN_ERR_INVALID_ARGUMENT);
    EXPECT_EQ(gain, 0.0f);
  }
  // nothing changed: the C face still equals the C++ one after the same good calls
  for (int frame = 0; frame < 90; ++frame) {
    mien_update(c, 1.0f / 30.0f);
    cpp.update(1.0f / 30.0f);
  }
  EXPECT_EQ(c_weights(c), cpp_weights(cpp));
  for (int r2 = 0; r2 < 5; ++r2) {
    int32_t owned = 0;
    EXPECT_EQ(mien_owns_region(c, r2, &owned), MIEN_OK);
    EXPECT_EQ(owned, 1);
  }
  mien_expresser_destroy(c);
}

// mien_update_weights is mien_update + mien_weights: the same bits frame by frame,
// time advancing even into a buffer too small to write, and a NULL handle harmless.
TEST(CApi, UpdateWeightsIsUpdateThenWeights) {
  Both b;
  mien_expresser_options o;
  mien_expresser_options_init(&o);
  o.seed = 5;
  o.liveliness.enabled = 1;
  mien_expresser* one = nullptr;
  mien_expresser* two = nullptr;
  ASSERT_EQ(mien_expresser_create(b.c, &o, &one, nullptr), MIEN_OK);
  ASSERT_EQ(mien_expresser_create(b.c, &o, &two, nullptr), MIEN_OK);
  const size_t n = b.cpp.control_count();
  std::vector<float> fused(n + 1, -1.0f), small(n - 1, -1.0f);
  for (int frame = 0; frame < 400; ++frame) {
    if (frame % 60 == 0) {
      const auto e = static_cast<mien_emotion>(kBasicEmotions[frame / 60 % 6]);
      mien_express(one, e, 0.8f);
      mien_express(two, e, 0.8f);
    }
    mien_update(one, 1.0f / 60.0f);
    if (frame % 10 == 9) {  // too small: nothing written, yet the time goes on
      ASSERT_EQ(mien_update_weights(two, 1.0f / 60.0f, small.data(), small.size()), n);
      ASSERT_EQ(small, std::vector<float>(n - 1, -1.0f));
      continue;
    }
    ASSERT_EQ(mien_update_weights(two, 1.0f / 60.0f, fused.data(), fused.size()), n);
    const std::vector<float> want = c_weights(one);
    ASSERT_EQ(std::memcmp(fused.data(), want.data(), n * sizeof(float)), 0) << "frame " << frame;
    ASSERT_EQ(fused[n], -1.0f) << "wrote past the control count";
  }
  EXPECT_EQ(c_weights(one), c_weights(two));
  EXPECT_NE(c_weights(one), std::vector<float>(n, 0.0f));
  EXPECT_EQ(mien_update_weights(nullptr, 0.1f, fused.data(), fused.size()), 0u);
  mien_expresser_destroy(one);
  mien_expresser_destroy(two);
}

TEST(CApi, NullHandlesAreHarmless) {
  Both b;
  mien_expresser* c = nullptr;
  ASSERT_EQ(mien_expresser_create(b.c, nullptr, &c, nullptr), MIEN_OK);
  EXPECT_EQ(mien_express(nullptr, MIEN_ANGER, 0.5f).status, MIEN_EXPRESS_INVALID_ARGUMENT);
  EXPECT_EQ(mien_blend(nullptr, MIEN_ANGER, 0.5f, 0.2f).status, MIEN_EXPRESS_INVALID_ARGUMENT);
  EXPECT_EQ(mien_give_region(nullptr, MIEN_REGION_MOUTH), MIEN_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(mien_region_gain(c, MIEN_REGION_MOUTH, nullptr), MIEN_ERR_INVALID_ARGUMENT);
  float w[64];
  EXPECT_EQ(mien_weights(c, w, 1), b.cpp.control_count());  // too small: count, nothing written
  mien_update(nullptr, 0.1f);
  mien_express(nullptr, MIEN_ANGER, 0.5f);
  EXPECT_EQ(mien_weights(nullptr, w, 64), 0u);
  EXPECT_EQ(mien_bank_control_count(nullptr), 0u);
  mien_expresser_destroy(nullptr);
  mien_bank_close(nullptr);
  mien_crowd_destroy(nullptr);
  mien_rig_map_destroy(nullptr);
  mien_expresser_destroy(c);
}

TEST(CApi, ACrowdUpdatesLikeUpdateAllAndRangesSplit) {
  Both b;
  mien_expresser_options co;
  mien_expresser_options_init(&co);
  co.seed = 100;
  co.liveliness.enabled = 1;
  mien_crowd* crowd = nullptr;
  mien_error err{};
  ASSERT_EQ(mien_crowd_create(b.c, 9, &co, &crowd, &err), MIEN_OK) << err.message;
  ASSERT_EQ(mien_crowd_size(crowd), 9u);
  EXPECT_EQ(mien_crowd_agent(crowd, 9), nullptr);
  std::vector<Expresser> want;
  std::vector<Layers> layers(9);
  for (std::uint64_t i = 0; i < 9; ++i) {
    ExpresserOptions o{.seed = 100 + i};
    o.liveliness.enabled = true;
    want.push_back(Expresser::create(b.cpp, o, layers[i]).value());
  }
  for (std::size_t i = 0; i < 9; ++i) {
    mien_express(mien_crowd_agent(crowd, i), MIEN_HAPPINESS, 0.6f);
    want[i].express(Emotion::Happiness, 0.6f);
  }
  for (int frame = 0; frame < 240; ++frame) {
    mien_crowd_update(crowd, 0, 4, 1.0f / 60.0f);   // two disjoint ranges, as two threads would
    mien_crowd_update(crowd, 4, 100, 1.0f / 60.0f); // clamped to the crowd
    update_all(want, 1.0f / 60.0f);
  }
  for (std::size_t i = 0; i < 9; ++i) EXPECT_EQ(c_weights(mien_crowd_agent(crowd, i)), cpp_weights(want[i])) << i;
  EXPECT_NE(c_weights(mien_crowd_agent(crowd, 0)), c_weights(mien_crowd_agent(crowd, 1)));  // own seeds
  // mien_crowd_weights: a range in one call, one row of `stride` floats per agent, the
  // same weights as each agent's own; clamped to the crowd; nothing for a short stride
  const std::size_t n = b.cpp.control_count(), stride = n + 3;
  std::vector<float> rows(9 * stride, -1.0f);
  EXPECT_EQ(mien_crowd_weights(crowd, 2, 100, rows.data(), stride), 7u);
  for (std::size_t i = 0; i < 7; ++i) {
    const std::vector<float> row(rows.begin() + static_cast<std::ptrdiff_t>(i * stride),
                                 rows.begin() + static_cast<std::ptrdiff_t>(i * stride + n));
    EXPECT_EQ(row, c_weights(mien_crowd_agent(crowd, 2 + i))) << i;
    EXPECT_EQ(rows[i * stride + n], -1.0f) << "the padding of a row stays untouched";
  }
  EXPECT_EQ(rows[7 * stride], -1.0f) << "nothing past the agents copied";
  EXPECT_EQ(mien_crowd_weights(crowd, 0, 9, rows.data(), n - 1), 0u);
  EXPECT_EQ(mien_crowd_weights(crowd, 9, 1, rows.data(), stride), 0u);
  EXPECT_EQ(mien_crowd_weights(nullptr, 0, 1, rows.data(), stride), 0u);
  mien_crowd_destroy(crowd);
  co.max_gain = 0.0f;
  EXPECT_EQ(mien_crowd_create(b.c, 3, &co, &crowd, &err), MIEN_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(crowd, nullptr);
}

// Issue 26: a crowd whose agents pay for the layers they use. The first agents have
// layer storage, the rest play one emotion each (mien_expresser_size() bytes) and refuse
// the layered calls; the crowd still updates like update_all over the same C++ agents.
TEST(CApi, ACrowdWithLayersForSomeAgentsOnly) {
  Both b;
  EXPECT_EQ(mien_expresser_size(), sizeof(Expresser));
  EXPECT_LE(mien_expresser_size(), 1024u);
  EXPECT_EQ(mien_layers_size(), sizeof(Layers));
  mien_expresser_options co;
  mien_expresser_options_init(&co);
  co.seed = 50;
  mien_crowd* crowd = nullptr;
  mien_error err{};
  ASSERT_EQ(mien_crowd_create_layered(b.c, 10, 3, &co, &crowd, &err), MIEN_OK) << err.message;
  std::vector<Expresser> want;
  std::vector<Layers> layers(3);
  for (std::uint64_t i = 0; i < 10; ++i)
    want.push_back(i < 3 ? Expresser::create(b.cpp, {.seed = 50 + i}, layers[i]).value()
                         : Expresser::create(b.cpp, {.seed = 50 + i}).value());
  for (std::size_t i = 0; i < 10; ++i) {
    mien_expresser* a = mien_crowd_agent(crowd, i);
    EXPECT_EQ(mien_expresser_has_layers(a), i < 3 ? 1 : 0) << i;
    mien_express(a, MIEN_SADNESS, 0.7f);
    want[i].express(Emotion::Sadness, 0.7f);
    const mien_express_result r = mien_blend(a, MIEN_HAPPINESS, 0.5f, 0.2f);
    EXPECT_EQ(r.status, i < 3 ? MIEN_EXPRESS_OK : MIEN_EXPRESS_NO_LAYERS) << i;
    EXPECT_EQ(r.status, static_cast<mien_express_status>(want[i].blend(Emotion::Happiness, 0.5f, 0.2f).status));
    EXPECT_EQ(mien_set_region_gain(a, MIEN_REGION_MOUTH, 0.5f, 0.2f), i < 3 ? MIEN_OK : MIEN_ERR_INVALID_ARGUMENT);
    EXPECT_EQ(want[i].set_region_gain(Region::Mouth, 0.5f, 0.2f), i < 3);
    EXPECT_EQ(mien_drive(a, 0, 0.5f, 0.2f, nullptr), i < 3 ? MIEN_OK : MIEN_ERR_INVALID_ARGUMENT);
    EXPECT_EQ(want[i].drive(0, 0.5f, 0.2f).ok(), i < 3);
    mien_liveliness_options live = co.liveliness;
    live.enabled = 1;
    EXPECT_EQ(mien_set_liveliness(a, &live, nullptr), i < 3 ? MIEN_OK : MIEN_ERR_INVALID_ARGUMENT);
    LivelinessOptions cpp_live;
    cpp_live.enabled = true;
    EXPECT_EQ(want[i].set_liveliness(cpp_live).ok(), i < 3);
  }
  for (int frame = 0; frame < 120; ++frame) {
    mien_crowd_update(crowd, 0, 10, 1.0f / 60.0f);
    update_all(want, 1.0f / 60.0f);
  }
  for (std::size_t i = 0; i < 10; ++i) EXPECT_EQ(c_weights(mien_crowd_agent(crowd, i)), cpp_weights(want[i])) << i;
  mien_crowd_destroy(crowd);
  EXPECT_EQ(mien_crowd_create_layered(b.c, 3, 4, &co, &crowd, &err), MIEN_ERR_INVALID_ARGUMENT);
  co.liveliness.enabled = 1;  // the living face needs every agent layered
  EXPECT_EQ(mien_crowd_create_layered(b.c, 3, 2, &co, &crowd, &err), MIEN_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(crowd, nullptr);
  mien_expresser* one = nullptr;
  ASSERT_EQ(mien_expresser_create(b.c, nullptr, &one, nullptr), MIEN_OK);
  EXPECT_EQ(mien_expresser_has_layers(one), 1) << "a created expresser owns its layers";
  EXPECT_EQ(mien_expresser_has_layers(nullptr), 0);
  mien_expresser_destroy(one);
}

TEST(CApi, RigMapAppliesLikeTheCppRigMap) {
  Both b;
  const std::vector<std::string_view> names = {"browDown_L", "browDown_R", "browInnerUp", "mouthSmile_L",
                                               "mouthSmile_R", "jawOpen", "eyeBlink_L", "eyeBlink_R", "custom", "tongueOut"};
  std::vector<const char*> cnames;
  for (auto n : names) cnames.push_back(n.data());  // literals: NUL-terminated
  const MappingRow user_cpp[] = {{"AU12", "custom", 0.5f}};
  const mien_mapping_row user_c[] = {{"AU12", "custom", 0.5f}};
  RigMapOptions ro;
  ro.user = user_cpp;
  auto want = RigMap::build(b.cpp, names, ro);
  ASSERT_TRUE(want.ok()) << want.error().message;
  mien_rig_map_options co;
  mien_rig_map_options_init(&co);
  EXPECT_EQ(co.arkit, 1);
  EXPECT_EQ(co.expand_composites, 1);
  co.user_rows = user_c;
  co.user_row_count = 1;
  mien_rig_map* map = nullptr;
  mien_error err{};
  ASSERT_EQ(mien_rig_map_build(b.c, cnames.data(), cnames.size(), &co, &map, &err), MIEN_OK) << err.message;
  EXPECT_EQ(mien_rig_map_target_count(map), names.size());
  std::vector<std::uint16_t> unmapped(mien_rig_map_unmapped_controls(map, nullptr, 0));
  mien_rig_map_unmapped_controls(map, unmapped.data(), unmapped.size());
  EXPECT_EQ(unmapped, std::vector<std::uint16_t>(want->unmapped_controls().begin(), want->unmapped_controls().end()));
  std::vector<std::uint16_t> undriven(mien_rig_map_undriven_targets(map, nullptr, 0));
  EXPECT_EQ(mien_rig_map_undriven_targets(map, undriven.data(), undriven.size()), undriven.size());
  ASSERT_EQ(undriven, std::vector<std::uint16_t>{9}) << "no control drives tongueOut";
  EXPECT_EQ(undriven, std::vector<std::uint16_t>(want->undriven_targets().begin(), want->undriven_targets().end()));
  EXPECT_EQ(mien_rig_map_undriven_targets(nullptr, undriven.data(), undriven.size()), 0u);

  Expresser face = Expresser::create(b.cpp, {.seed = 3}).value();
  face.express(Emotion::Happiness, 0.9f);
  std::vector<float> got(names.size()), expect(names.size());
  for (int f = 0; f < 90; ++f) {
    face.update(1.0f / 30.0f);
    ASSERT_EQ(mien_rig_map_apply(map, face.weights().data(), face.weights().size(), got.data(), got.size()), MIEN_OK);
    want->apply(face.weights(), expect);
    ASSERT_EQ(got, expect) << f;
  }
  EXPECT_GT(got[8], 0.0f) << "the user row drives 'custom'";
  EXPECT_EQ(mien_rig_map_apply(map, face.weights().data(), 2, got.data(), got.size()), MIEN_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(mien_rig_map_apply(map, face.weights().data(), face.weights().size(), got.data(), 3),
            MIEN_ERR_INVALID_ARGUMENT);
  mien_rig_map_destroy(map);

  // A user row naming a target the rig lacks: the C++ error and message.
  const mien_mapping_row bad_c[] = {{"AU12", "nowhere", 1.0f}};
  const MappingRow bad_cpp[] = {{"AU12", "nowhere", 1.0f}};
  ro.user = bad_cpp;
  const auto bad_want = RigMap::build(b.cpp, names, ro);
  ASSERT_FALSE(bad_want.ok());
  co.user_rows = bad_c;
  EXPECT_EQ(mien_rig_map_build(b.c, cnames.data(), cnames.size(), &co, &map, &err),
            static_cast<mien_status>(bad_want.error().code));
  EXPECT_STREQ(err.message, bad_want.error().message);
  EXPECT_EQ(map, nullptr);

  // A user row naming a control the bank lacks: refused with its name, in C as in C++.
  const mien_mapping_row typo_c[] = {{"AU12", "custom", 0.5f}, {"AU99", "jawOpen", 1.0f}};
  const MappingRow typo_cpp[] = {{"AU12", "custom", 0.5f}, {"AU99", "jawOpen", 1.0f}};
  ro.user = typo_cpp;
  const auto typo_want = RigMap::build(b.cpp, names, ro);
  ASSERT_FALSE(typo_want.ok());
  EXPECT_STREQ(typo_want.error().message, R"(mapping row "AU99" -> "jawOpen": the bank has no control "AU99")");
  co.user_rows = typo_c;
  co.user_row_count = 2;
  EXPECT_EQ(mien_rig_map_build(b.c, cnames.data(), cnames.size(), &co, &map, &err), MIEN_ERR_INVALID);
  EXPECT_STREQ(err.message, typo_want.error().message);
  EXPECT_EQ(map, nullptr);
  // A row name holding a line break or an escape still gives one printable line (issue 27
  // item 13: it used to return a two-line mien_error).
  const mien_mapping_row nl_c[] = {{"AU12\nforged \x1b[2J", "jawOpen", 1.0f}};
  co.user_rows = nl_c;
  co.user_row_count = 1;
  EXPECT_EQ(mien_rig_map_build(b.c, cnames.data(), cnames.size(), &co, &map, &err), MIEN_ERR_INVALID);
  EXPECT_STREQ(err.message,
               R"(mapping row "AU12\nforged \x1b[2J" -> "jawOpen": the bank has no control "AU12\nforged \x1b[2J")");
  EXPECT_EQ(map, nullptr);
  cnames[2] = nullptr;
  EXPECT_EQ(mien_rig_map_build(b.c, cnames.data(), cnames.size(), nullptr, &map, &err), MIEN_ERR_INVALID_ARGUMENT);
  EXPECT_STREQ(err.message, "target name 2 is NULL");
}

}  // namespace
}  // namespace mien
