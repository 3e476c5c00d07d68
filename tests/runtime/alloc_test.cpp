// tests/runtime/alloc_test.cpp — the runtime's promise to games: after set-up, no
// heap allocation. This executable links the counting operator new/delete
// (tests/support/counting_new.cpp) and asserts zero allocations over thousands of express/update
// calls, RigMap::apply, crowd updates and even failed Bank::open calls.
#include <gtest/gtest.h>

#include <cstdint>
#include <new>

#include "mien/mien.hpp"
#include "counting_new.hpp"
#include "test_banks.hpp"

namespace mien {
namespace {

TEST(Allocation, CounterSeesAllocations) {
  // A direct call (a new-expression's allocation may be elided by the optimiser).
  const long before = mien::test::allocations();
  void* p = ::operator new(64);
  ::operator delete(p);
  EXPECT_EQ(mien::test::allocations() - before, 1) << "the counting operator new must be in use";
  // The over-aligned form too: agents and their Layers are alignas(64), so their arrays
  // are allocated through it.
  static_assert(alignof(Expresser) > __STDCPP_DEFAULT_NEW_ALIGNMENT__ && alignof(Layers) > __STDCPP_DEFAULT_NEW_ALIGNMENT__);
  void* q = ::operator new(sizeof(Layers), std::align_val_t{alignof(Layers)});
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(q) % alignof(Layers), 0u);
  ::operator delete(q, std::align_val_t{alignof(Layers)});
  EXPECT_EQ(mien::test::allocations() - before, 2) << "the counting aligned operator new must be in use";
}

TEST(Allocation, NoneAfterSetUp) {
  // --- set-up: may allocate ---------------------------------------------------------
  const test::Blob blob = test::prototype_blob(5, 6);
  const Bank bank = blob.open().value();
  const std::vector<std::string_view> rig = {"browDown_L", "browDown_R", "browInnerUp", "mouthSmile_L",
                                             "mouthSmile_R", "jawOpen", "eyeBlink_L", "eyeBlink_R"};
  std::vector<Expresser> crowd;
  std::vector<Layers> layers(48);  // layer storage for the first 48 agents, sized here
  for (std::uint64_t i = 0; i < 64; ++i) {
    ExpresserOptions o{.seed = i, .after_play = AfterPlay::Loop};
    o.liveliness.enabled = i % 2 == 0 && i < 48;  // half the layered agents with the living face
    crowd.push_back(i < 48 ? Expresser::create(bank, o, layers[i]).value() : Expresser::create(bank, o).value());
  }
  Layers face_layers;  // one agent's opt-in
  std::vector<float> targets(rig.size());
  std::vector<float> game_weights(bank.control_count());  // the game's own control buffer
  const test::Blob broken = [&] {
    test::Blob b = blob;
    b.data()[b.size() / 2] ^= std::byte{0x10};
    return b;
  }();

  // --- the game loop: must not allocate ---------------------------------------------
  const long before = mien::test::allocations();
  auto map = RigMap::build(bank, rig);  // RigMap building is allocation-free too
  ASSERT_TRUE(map.ok());
  Expresser face = Expresser::create(bank, {.seed = 9}, face_layers).value();
  LivelinessOptions alive;
  alive.enabled = true;
  const bool alive_ok = face.set_liveliness(alive).ok();
  long calls = 0;
  for (int frame = 0; frame < 5000; ++frame) {
    if (frame % 7 == 0) {
      face.express(kAllEmotions[frame % kEmotionCount], static_cast<float>(frame % 10) / 10.0f);
      ++calls;
    }
    // Every layer: mixed emotions, driven controls, region gains and ownership, look-at.
    if (frame % 11 == 0) face.blend(kBasicEmotions[frame % 6], static_cast<float>(frame % 5) / 4.0f), ++calls;
    if (frame % 13 == 0) (void)face.drive(static_cast<std::size_t>(frame) % bank.control_count(), 0.5f, 0.2f), ++calls;
    if (frame % 17 == 0) face.set_region_gain(Region::Mouth, static_cast<float>(frame % 3) / 2.0f), ++calls;
    if (frame % 19 == 0) face.look_at(static_cast<float>(frame % 60) - 30.0f, 5.0f), ++calls;
    if (frame % 23 == 0) face.set_speaking(frame % 2 == 0), ++calls;
    if (frame % 29 == 0) frame % 2 ? face.give_region(Region::Mouth) : face.claim_region(Region::Mouth);
    face.write_to(game_weights);
    face.update(1.0f / 60.0f);
    map->apply(face.weights(), targets);
    if (frame % 50 == 0)
      for (std::size_t i = 0; i < crowd.size(); ++i) crowd[i].express(kBasicEmotions[(i + frame) % 6], 0.8f);
    if (frame % 100 == 0) {  // storage moves between agents (level of detail): no allocation either
      crowd[1].detach_layers();
      (void)crowd[1].attach_layers(layers[1]);
      crowd[3].blend(Emotion::Happiness, 0.5f), ++calls;
    }
    update_all(crowd, 1.0f / 60.0f);
    calls += 2;
  }
  EXPECT_FALSE(broken.open().ok());  // failing verification allocates nothing either
  EXPECT_FALSE(Bank::open(nullptr, 0).ok());
  const long during = mien::test::allocations() - before;
  EXPECT_TRUE(alive_ok);
  EXPECT_EQ(during, 0) << "allocations over " << calls << " express/update/apply calls";
  EXPECT_GT(calls, 10000);
}

}  // namespace
}  // namespace mien
