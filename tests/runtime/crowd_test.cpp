// tests/runtime/crowd_test.cpp — the batch path: update_all over a span of agents
// equals updating each one (to the last bit, the living face's SIMD lanes included), and
// several threads sharing one Bank give the same result as one thread.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <thread>

#include "mien/expresser.hpp"
#include "test_banks.hpp"

namespace mien {
namespace {

// A crowd as a game holds it: the agents in one array and, when layered, their layer
// storage in another, sized at set-up.
struct Agents {
  std::vector<Expresser> agents;
  std::vector<Layers> layers;
  Expresser& operator[](std::size_t i) { return agents[i]; }
  std::size_t size() const { return agents.size(); }
  operator std::span<Expresser>() { return agents; }  // NOLINT: update_all(crowd, dt)
  auto begin() { return agents.begin(); }
  auto end() { return agents.end(); }
};

// `layered`: every agent also mixes a second emotion in, drives a control, scales its
// mouth, looks somewhere and runs the living face (blinks, gaze, breathing).
Agents crowd(const Bank& bank, std::size_t n, bool layered = false) {
  Agents c;
  c.agents.reserve(n);
  if (layered) c.layers.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    ExpresserOptions o{.seed = i, .after_play = AfterPlay::Loop};
    o.liveliness.enabled = layered;
    auto r = layered ? Expresser::create(bank, o, c.layers[i]) : Expresser::create(bank, o);
    c.agents.push_back(r.value());
    Expresser& x = c.agents.back();
    x.express(kBasicEmotions[i % 6], 0.3f + 0.7f * static_cast<float>(i % 10) / 9.0f);
    if (!layered) continue;
    x.blend(kBasicEmotions[(i + 2) % 6], 0.5f);
    EXPECT_TRUE(x.drive(i % bank.control_count(), 0.4f, 0.2f).ok());
    x.set_region_gain(Region::Mouth, 0.5f);
    if (i % 2) x.look_at(static_cast<float>(i % 40) - 20.0f, 5.0f);
    x.set_speaking(i % 3 == 0);
  }
  return c;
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

// The living face in update_all runs its filters in SIMD lanes (4 agents with SSE2, 8
// with AVX2); update() runs them one agent at a time. Every layer changes during the run
// (emotions, mixes, driven controls, gains, look-at on and off, speaking, the dials and
// the layer itself switched off and on, a dt that changes and a long pause), agents
// with and without the living face are interleaved so the lanes take non-adjacent agents,
// and the count is not a multiple of 8 (the last agents go one at a time). Sized for the
// sanitizer builds: 1,003 agents x 600 frames (0.6 M agent-frames per path; ~0.3 s in
// Release, ~3 s under ASan+UBSan) rather than the 10,000 x 600 (~30 s under
// ASan). One thread: its suite is CrowdBatch, not Crowd, so the TSan workflow (which
// runs ^Crowd\. for the threaded tests) leaves it out.
void every_layer_call(Expresser& x, std::size_t i, int f, std::size_t controls) {
  const std::size_t k = static_cast<std::size_t>(f) + i;
  if (k % 97 == 0) x.express(kBasicEmotions[(k / 97) % 6], 0.3f + 0.07f * static_cast<float>(k % 10));
  if ((k + 2 * i) % 151 == 0) {
    const ExpressStatus s = x.blend(kBasicEmotions[(k / 151 + 2) % 6], (k / 151) % 3 == 2 ? 0.0f : 0.6f).status;
    EXPECT_EQ(s == ExpressStatus::NoLayers, !x.has_layers());
  }
  if ((k + i) % 173 == 0) (void)x.drive(k % controls, (k / 173) % 2 ? 0.0f : 0.5f, 0.2f);
  if ((k + 3 * i) % 131 == 0) x.set_region_gain(Region::Mouth, (k / 131) % 2 ? 1.0f : 0.4f);
  if (k % 59 == 0) x.look_at(static_cast<float>(k % 90) - 45.0f, static_cast<float>(k % 30) - 15.0f);
  if (k % 211 == 0) x.look_ahead();
  if (k % 89 == 0) x.set_speaking((k / 89) % 2 == 0);
  if (k % 257 == 0) {
    LivelinessOptions o;
    o.enabled = (k / 257) % 4 != 3;  // now and then off: the layer winds down, then on again
    o.blink = static_cast<float>(k % 5) / 4.0f;
    o.gaze = static_cast<float>((k / 5) % 5) / 4.0f;
    o.breathing = static_cast<float>((k / 25) % 3) / 2.0f;
    o.head_motion = static_cast<float>(k % 3) / 2.0f;
    o.stillness = static_cast<float>(k % 4) / 8.0f;
    o.breaths_per_minute = 10.0f + static_cast<float>(k % 9);
    o.gaze_options.head_seconds = 0.08f + 0.02f * static_cast<float>(k % 5);
    EXPECT_EQ(x.set_liveliness(o).ok(), x.has_layers() || !o.enabled);
  }
}

TEST(CrowdBatch, LivingFaceEqualsEachAgentToTheLastBit) {
  const auto blob = test::prototype_blob(2, 5);
  const Bank bank = blob.open().value();
  constexpr std::size_t kAgents = 1003;
  // Layer storage for the agents with i % 11 != 0; every eleventh agent plays one emotion
  // only (its layered calls are refused), so small and layered agents are interleaved.
  // Agents 100..119 give their storage back at frame 200 and take it again at 400.
  auto layered = [](std::size_t i) { return i % 11 != 0; };
  auto make = [&] {
    Agents c;
    c.agents.reserve(kAgents);
    c.layers.resize(kAgents);
    for (std::size_t i = 0; i < kAgents; ++i) {
      ExpresserOptions o{.seed = i * 7919, .after_play = i % 2 ? AfterPlay::Loop : AfterPlay::Relax};
      o.liveliness.enabled = layered(i) && i % 5 != 0;  // every fifth agent: no living face (until a call turns it on)
      o.liveliness.blinks.double_share = 0.3f;
      c.agents.push_back(layered(i) ? Expresser::create(bank, o, c.layers[i]).value()
                                    : Expresser::create(bank, o).value());
    }
    return c;
  };
  auto batched = make();
  auto each = make();
  std::uint64_t blinks = 0;
  std::size_t turned = 0, breathing = 0;
  const int breath_index = bank.find_control("AU38");  // nostril dilator: the Breath role
  const std::size_t breath = breath_index < 0 ? bank.control_count() : static_cast<std::size_t>(breath_index);
  for (int f = 0; f < 600; ++f) {
    for (std::size_t i = 0; i < kAgents; ++i) {
      every_layer_call(batched[i], i, f, bank.control_count());
      every_layer_call(each[i], i, f, bank.control_count());
    }
    for (std::size_t i = 100; i < 120 && (f == 200 || f == 400); ++i) {
      if (!layered(i)) continue;
      for (Agents* c : {&batched, &each}) {
        Expresser& x = (*c)[i];
        if (f == 200) {
          x.detach_layers();
        } else {
          ASSERT_TRUE(x.attach_layers(c->layers[i]).ok());
        }
        ASSERT_EQ(x.has_layers(), f == 400);
      }
    }
    const float dt = f == 300 ? 2.5f : f % 150 == 149 ? 0.0f : (f / 150) % 2 ? 1.0f / 30.0f : 1.0f / 60.0f;
    update_all(batched, dt);
    for (auto& x : each) x.update(dt);
    for (std::size_t i = 0; i < kAgents; ++i) {
      const auto a = batched[i].weights(), b = each[i].weights();
      ASSERT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(float)), 0) << "agent " << i << ", frame " << f;
      const LivelinessStatus sa = batched[i].liveliness(), sb = each[i].liveliness();
      ASSERT_EQ(std::memcmp(&sa.eye_yaw, &sb.eye_yaw, 4 * sizeof(float)), 0) << "agent " << i << ", frame " << f;
      ASSERT_EQ(sa.blinks, sb.blinks);
      if (f == 599) blinks += sa.blinks;
      turned += std::fabs(sa.head_yaw) > 1.0f;
      if (breath < bank.control_count()) breathing += a[breath] > 0.01f;
    }
  }
  // The layers did move: blinks, head turns, breathing.
  EXPECT_GT(blinks, kAgents * 2);
  EXPECT_GT(turned, kAgents * 60);
  if (breath < bank.control_count()) {
    EXPECT_GT(breathing, kAgents * 60);
  }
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
