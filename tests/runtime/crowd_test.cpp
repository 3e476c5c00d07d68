// tests/runtime/crowd_test.cpp — the batch path: update_all over a span of agents
// equals updating each one, and several threads sharing one Bank give the same
// result as one thread.
#include <gtest/gtest.h>

#include <thread>

#include "mien/expresser.hpp"
#include "test_banks.hpp"

namespace mien {
namespace {

// `layered`: every agent also mixes a second emotion in, drives a control, scales its
// mouth, looks somewhere and runs the living face (blinks, gaze, breathing).
std::vector<Expresser> crowd(const Bank& bank, std::size_t n, bool layered = false) {
  std::vector<Expresser> agents;
  agents.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    ExpresserOptions o{.seed = i, .after_play = AfterPlay::Loop};
    o.liveliness.enabled = layered;
    auto r = Expresser::create(bank, o);
    agents.push_back(r.value());
    Expresser& x = agents.back();
    x.express(kBasicEmotions[i % 6], 0.3f + 0.7f * static_cast<float>(i % 10) / 9.0f);
    if (!layered) continue;
    x.blend(kBasicEmotions[(i + 2) % 6], 0.5f);
    EXPECT_TRUE(x.drive(i % bank.control_count(), 0.4f, 0.2f).ok());
    x.set_region_gain(Region::Mouth, 0.5f);
    if (i % 2) x.look_at(static_cast<float>(i % 40) - 20.0f, 5.0f);
    x.set_speaking(i % 3 == 0);
  }
  return agents;
}

void run(std::span<Expresser> agents, int frames, int threads) {
  for (int f = 0; f < frames; ++f) {
    if (f == frames / 2)  // a crowd-wide mood change mid-run
      for (std::size_t i = 0; i < agents.size(); i += 3) agents[i].express(Emotion::Surprise, 0.9f);
    if (threads == 1) {
      update_all(agents, 1.0f / 60.0f);
      continue;
    }
    std::vector<std::thread> pool;
    const std::size_t per = (agents.size() + threads - 1) / threads;
    for (int t = 0; t < threads; ++t) {
      const std::size_t lo = std::min(agents.size(), per * t), hi = std::min(agents.size(), lo + per);
      pool.emplace_back([=] { update_all(agents.subspan(lo, hi - lo), 1.0f / 60.0f); });
    }
    for (auto& th : pool) th.join();
  }
}

TEST(Crowd, UpdateAllEqualsUpdatingEachAgent) {
  const auto blob = test::prototype_blob(2, 5);
  const Bank bank = blob.open().value();
  auto a = crowd(bank, 500);
  auto b = crowd(bank, 500);
  for (int f = 0; f < 90; ++f) {
    update_all(a, 1.0f / 60.0f);
    for (auto& x : b) x.update(1.0f / 60.0f);
  }
  for (std::size_t i = 0; i < a.size(); ++i)
    ASSERT_TRUE(std::equal(a[i].weights().begin(), a[i].weights().end(), b[i].weights().begin())) << i;
}

class CrowdThreads : public ::testing::TestWithParam<bool> {};
INSTANTIATE_TEST_SUITE_P(Crowd, CrowdThreads, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "EveryLayer" : "OneEmotion"; });

TEST_P(CrowdThreads, SharingOneBankAgreeWithOneThread) {
  const auto blob = test::prototype_blob(2, 5);
  const Bank bank = blob.open().value();
  auto one = crowd(bank, 3000, GetParam());
  auto four = crowd(bank, 3000, GetParam());
  run(one, 240, 1);
  run(four, 240, 4);
  std::size_t moving = 0;
  for (std::size_t i = 0; i < one.size(); ++i) {
    ASSERT_TRUE(std::equal(one[i].weights().begin(), one[i].weights().end(), four[i].weights().begin())) << i;
    for (float w : one[i].weights()) moving += w > 0.05f;
  }
  EXPECT_GT(moving, one.size()) << "the crowd should be showing expressions";
}

}  // namespace
}  // namespace mien
