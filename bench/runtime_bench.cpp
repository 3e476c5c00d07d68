// bench/runtime_bench.cpp — the runtime's per-frame cost: one agent's update (39
// controls, mid-transition), a 10,000-agent crowd frame, and in the same program the
// memory floor for that frame: a loop that reads and writes the bytes the crowd
// update touches (each agent's hot state and its 39 output weights), so the crowd
// figure can be stated as a ratio to it.
#include <benchmark/benchmark.h>

#include <cstring>

#include "mien/mien.hpp"
#include "mien/bank/prototypes.hpp"
#include "mien/bank/writer.hpp"

namespace {

struct Setup {
  std::vector<std::uint64_t> words;
  mien::Bank bank;
  Setup() {
    mien::bank::PrototypeOptions o;
    o.seed = 3;
    o.variants_per_emotion = 8;
    const auto bytes = mien::bank::write_bank(mien::bank::prototype_bank(o));
    words.resize(bytes.size() / 8 + 1);
    std::memcpy(words.data(), bytes.data(), bytes.size());
    bank = mien::Bank::open(words.data(), bytes.size()).value();
  }
};

const Setup& setup() {
  static const Setup s;
  return s;
}

std::vector<mien::Expresser> make_crowd(std::size_t n) {
  std::vector<mien::Expresser> agents;
  agents.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    agents.push_back(
        mien::Expresser::create(setup().bank, {.seed = i, .after_play = mien::AfterPlay::Loop}).value());
    agents.back().express(mien::kBasicEmotions[i % 6], 0.5f + 0.05f * static_cast<float>(i % 10));
    // Spread the agents over the whole animation so phases and keys differ.
    agents.back().update(0.013f * static_cast<float>(i % 97));
  }
  return agents;
}

// One agent's update at a fixed point of its animation, so every iteration does the
// same work: dt = 0 keeps the time still (update() still recomputes every weight in
// these phases; only the time accumulation is skipped).
void agent_at(benchmark::State& state, float transition, float at) {
  auto x = mien::Expresser::create(setup().bank, {.seed = 1, .transition_seconds = transition}).value();
  x.express(mien::Emotion::Happiness, 1.0f);
  x.update(1.0f);
  x.express(mien::Emotion::Anger, 0.8f);  // from a happy face into anger
  x.update(at);
  for (auto _ : state) {
    x.update(0.0f);
    benchmark::DoNotOptimize(x.weights().data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
}

// Mid-transition: 0.1 s into the 0.25 s blend from the previous pose to key 0.
void BM_AgentUpdate(benchmark::State& state) { agent_at(state, 0.25f, 0.1f); }
BENCHMARK(BM_AgentUpdate);

// Key to key: 0.5 s in, between keys 1 and 2.
void BM_AgentUpdateBetweenKeys(benchmark::State& state) { agent_at(state, 0.25f, 0.5f); }
BENCHMARK(BM_AgentUpdateBetweenKeys);

constexpr std::size_t kCrowd = 10000;

void BM_CrowdFrame(benchmark::State& state) {
  auto agents = make_crowd(kCrowd);
  for (auto _ : state) {
    mien::update_all(agents, 1.0f / 60.0f);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(kCrowd));
  state.SetBytesProcessed(state.iterations() * static_cast<long>(kCrowd * sizeof(mien::Expresser)));
}
BENCHMARK(BM_CrowdFrame)->Unit(benchmark::kMicrosecond);

// The floor: same agents, same memory, almost no arithmetic. Per agent it reads and
// writes the time accumulator in the agent's hot state, reads the two keyframe rows
// an update between keys reads from the shared bank (the agent's `keys_` pointer is
// the first member), and reads and writes its 39 output weights.
void BM_CrowdMemoryFloor(benchmark::State& state) {
  auto agents = make_crowd(kCrowd);
  const std::size_t controls = setup().bank.control_count();
  for (auto _ : state) {
    for (auto& a : agents) {
      auto* bytes = reinterpret_cast<unsigned char*>(&a);
      const std::uint16_t* keys;
      std::memcpy(&keys, bytes, sizeof keys);
      float t;
      std::memcpy(&t, bytes + sizeof keys, sizeof t);
      t += 1.0f / 60.0f;
      std::memcpy(bytes + sizeof keys, &t, sizeof t);
      std::uint64_t acc = 0;  // read the rows 8 bytes at a time
      const auto* rows = reinterpret_cast<const unsigned char*>(keys);
      for (std::size_t b = 0; b + 8 <= 2 * controls * sizeof(std::uint16_t); b += 8) {
        std::uint64_t word;
        std::memcpy(&word, rows + b, sizeof word);
        acc ^= word;
      }
      auto* w = const_cast<float*>(a.weights().data());
      const float bias = static_cast<float>(acc & 1u) * 1e-7f;
      for (std::size_t c = 0; c < controls; ++c) w[c] = w[c] * 0.999f + bias;
    }
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(kCrowd));
  state.SetBytesProcessed(state.iterations() * static_cast<long>(kCrowd * sizeof(mien::Expresser)));
}
BENCHMARK(BM_CrowdMemoryFloor)->Unit(benchmark::kMicrosecond);

// A stricter floor that ignores the (cache-resident, shared) keyframe rows: per
// agent only the time accumulator and the 39 output weights are read and written.
void BM_CrowdAgentBytesFloor(benchmark::State& state) {
  auto agents = make_crowd(kCrowd);
  const std::size_t controls = setup().bank.control_count();
  for (auto _ : state) {
    for (auto& a : agents) {
      auto* bytes = reinterpret_cast<unsigned char*>(&a);
      float t;
      std::memcpy(&t, bytes + sizeof(void*), sizeof t);
      t += 1.0f / 60.0f;
      std::memcpy(bytes + sizeof(void*), &t, sizeof t);
      auto* w = const_cast<float*>(a.weights().data());
      for (std::size_t c = 0; c < controls; ++c) w[c] = w[c] * 0.999f + 0.0001f;
    }
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(kCrowd));
}
BENCHMARK(BM_CrowdAgentBytesFloor)->Unit(benchmark::kMicrosecond);

void BM_RigMapApply(benchmark::State& state) {
  const std::vector<std::string_view> rig = {
      "browInnerUp", "browDown_L", "browDown_R", "browOuterUp_L", "browOuterUp_R", "eyeBlink_L", "eyeBlink_R",
      "eyeSquint_L", "eyeSquint_R", "eyeWide_L", "eyeWide_R", "cheekSquint_L", "cheekSquint_R", "noseSneer_L",
      "noseSneer_R", "jawOpen", "mouthFunnel", "mouthPucker", "mouthSmile_L", "mouthSmile_R", "mouthFrown_L",
      "mouthFrown_R", "mouthPress_L", "mouthPress_R", "mouthStretch_L", "mouthStretch_R"};
  const auto map = mien::RigMap::build(setup().bank, rig).value();
  auto agents = make_crowd(1);
  std::vector<float> out(rig.size());
  for (auto _ : state) {
    map.apply(agents[0].weights(), out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_RigMapApply);

}  // namespace

BENCHMARK_MAIN();
