// tests/runtime/preview_test.cpp — the tools' preview timeline is the runtime's: an
// Expresser started from neutral in Loop mode with transition_seconds <= 0 gives
// the same weights as sample_preview at every frame (up to 16-bit quantisation).
#include <gtest/gtest.h>

#include <cmath>

#include "mien/expresser.hpp"
#include "mien/tools/preview.hpp"
#include "test_banks.hpp"

namespace mien {
namespace {

TEST(Preview, MatchesTheExpresserFrameByFrame) {
  auto spec = test::make_spec({Emotion::Surprise}, 1, 5, 39, [](int, int k, std::size_t c) {
    return std::fmod(0.21f * static_cast<float>(k + 1) + 0.05f * static_cast<float>(c), 1.0f);
  });
  const test::Blob blob(bank::write_bank(spec));
  const Bank bank = blob.open().value();
  std::vector<float> keys;
  for (const auto& k : spec.emotions[Emotion::Surprise][0].keyframes) keys.insert(keys.end(), k.begin(), k.end());

  auto x = Expresser::create(bank, {.transition_seconds = 0.0f, .after_play = AfterPlay::Loop}).value();
  x.express(Emotion::Surprise, 1.0f);
  const float dt = 1.0f / bank.timing().fps;
  const int frames = static_cast<int>(3 * preview_cycle_seconds(5, bank.timing()) / dt);
  std::vector<float> w(39);
  float worst = 0, moved = 0;
  for (int f = 1; f <= frames; ++f) {
    x.update(dt);
    sample_preview(keys, 5, 39, bank.timing(), f * dt, true, w);
    for (std::size_t c = 0; c < 39; ++c) {
      worst = std::max(worst, std::fabs(w[c] - x.weights()[c]));
      moved = std::max(moved, w[c]);
    }
  }
  EXPECT_LE(worst, 2e-4f) << "preview and runtime disagree";
  EXPECT_GT(moved, 0.5f);
}

TEST(Preview, FollowsTheDissertationTimeline) {
  const Timing t{24.0f, 4, 8};
  EXPECT_FLOAT_EQ(preview_play_seconds(5, t), (5 * 4 + 8) / 24.0f);
  EXPECT_FLOAT_EQ(preview_cycle_seconds(5, t), (5 * 4 + 8 + 4) / 24.0f);
  const std::vector<float> keys = {0.2f, 0.4f, 0.6f};  // one control, three keys
  float w = -1;
  sample_preview(keys, 3, 1, t, 0.0f, false, {&w, 1});
  EXPECT_FLOAT_EQ(w, 0.0f) << "frame 0 is neutral";
  sample_preview(keys, 3, 1, t, 4 / 24.0f, false, {&w, 1});
  EXPECT_NEAR(w, 0.2f, 1e-6f) << "key 0 at frame 4";
  sample_preview(keys, 3, 1, t, 12 / 24.0f, false, {&w, 1});
  EXPECT_NEAR(w, 0.6f, 1e-6f) << "key 2 at frame 12";
  sample_preview(keys, 3, 1, t, 19 / 24.0f, false, {&w, 1});
  EXPECT_FLOAT_EQ(w, 0.6f) << "held";
  sample_preview(keys, 3, 1, t, 100.0f, false, {&w, 1});
  EXPECT_FLOAT_EQ(w, 0.6f) << "no loop: stays on the last key";
  sample_preview(keys, 3, 1, t, 24 / 24.0f, true, {&w, 1});
  EXPECT_NEAR(w, 0.0f, 1e-6f) << "loop: back at neutral at the end of the cycle";
}

}  // namespace
}  // namespace mien
