// tests/capi/c_api_alloc_test.cpp — the C API keeps the runtime's promise: set-up
// (bank, expresser, crowd, rig map) may allocate, nothing after it does. Its own
// executable: it links the counting operator new (tests/support/counting_new.cpp),
// which the shared libmien sees too, as every ELF library does.
#include <gtest/gtest.h>

#include <vector>

#include "mien/mien.h"
#include "counting_new.hpp"
#include "test_banks.hpp"

namespace {

TEST(CApiAllocation, SetUpAllocatesTheGameLoopDoesNot) {
  const mien::test::Blob blob = mien::test::prototype_blob(5, 6);
  // --- set-up ---------------------------------------------------------------------
  const long before_setup = mien::test::allocations();
  mien_bank* bank = nullptr;
  ASSERT_EQ(mien_bank_open(blob.data(), blob.size(), &bank, nullptr), MIEN_OK);
  mien_expresser_options o;
  mien_expresser_options_init(&o);
  o.liveliness.enabled = 1;
  mien_expresser* face = nullptr;
  ASSERT_EQ(mien_expresser_create(bank, &o, &face, nullptr), MIEN_OK);
  mien_crowd* crowd = nullptr;
  ASSERT_EQ(mien_crowd_create(bank, 32, &o, &crowd, nullptr), MIEN_OK);
  mien_expresser_options plain;  // a crowd with layers for 8 of its 32 agents (issue 26)
  mien_expresser_options_init(&plain);
  mien_crowd* partly = nullptr;
  ASSERT_EQ(mien_crowd_create_layered(bank, 32, 8, &plain, &partly, nullptr), MIEN_OK);
  const char* rig[] = {"browDown_L", "browDown_R", "mouthSmile_L", "mouthSmile_R", "jawOpen", "eyeBlink_L"};
  mien_rig_map* map = nullptr;
  ASSERT_EQ(mien_rig_map_build(bank, rig, 6, nullptr, &map, nullptr), MIEN_OK);
  EXPECT_GE(mien::test::allocations() - before_setup, 4) << "the counter must see the handles' allocations";
  std::vector<float> weights(64), targets(6);

  // --- the game loop ----------------------------------------------------------------
  const long before = mien::test::allocations();
  long calls = 0;
  for (int frame = 0; frame < 3000; ++frame) {
    if (frame % 7 == 0) mien_express(face, frame % 7, 0.6f), ++calls;
    if (frame % 11 == 0) mien_blend(face, 1 + frame % 6, 0.4f, 0.2f), ++calls;
    if (frame % 13 == 0) mien_drive(face, static_cast<size_t>(frame) % 20, 0.5f, 0.2f, nullptr), ++calls;
    if (frame % 17 == 0) mien_set_region_gain(face, MIEN_REGION_MOUTH, frame % 2 ? 0.3f : 1.0f, 0.2f), ++calls;
    if (frame % 19 == 0) mien_look_at(face, static_cast<float>(frame % 40) - 20.0f, 3.0f), ++calls;
    if (frame % 23 == 0) mien_set_speaking(face, frame % 2), ++calls;
    if (frame % 29 == 0) frame % 2 ? mien_give_region(face, MIEN_REGION_MOUTH) : mien_claim_region(face, MIEN_REGION_MOUTH);
    if (frame % 31 == 0) mien_set_liveliness(face, &o.liveliness, nullptr), ++calls;
    if (frame % 50 == 0)
      for (size_t i = 0; i < 32; ++i) mien_express(mien_crowd_agent(crowd, i), MIEN_ANGER, 0.8f);
    if (frame % 50 == 25)
      for (size_t i = 0; i < 32; ++i) {  // agents 8..31 answer MIEN_EXPRESS_NO_LAYERS
        mien_express(mien_crowd_agent(partly, i), MIEN_SADNESS, 0.7f);
        mien_blend(mien_crowd_agent(partly, i), MIEN_SURPRISE, 0.4f, 0.2f);
        calls += 2;
      }
    mien_update(face, 1.0f / 60.0f);
    mien_weights(face, weights.data(), weights.size());
    mien_update_weights(face, 0.0f, weights.data(), weights.size());
    mien_write_to(face, weights.data(), weights.size());
    mien_rig_map_apply(map, weights.data(), mien_bank_control_count(bank), targets.data(), targets.size());
    mien_crowd_update(crowd, 0, 32, 1.0f / 60.0f);
    mien_crowd_update(partly, 0, 32, 1.0f / 60.0f);
    (void)mien_liveliness(face);
    calls += 5;
  }
  mien_error err;
  mien_bank* none = nullptr;
  EXPECT_NE(mien_bank_open(blob.data(), 3, &none, &err), MIEN_OK);  // a failed open allocates nothing
  EXPECT_EQ(mien::test::allocations() - before, 0) << "allocations over " << calls << " calls";
  EXPECT_GT(calls, 15000);
  mien_rig_map_destroy(map);
  mien_crowd_destroy(crowd);
  mien_crowd_destroy(partly);
  mien_expresser_destroy(face);
  mien_bank_close(bank);
}

}  // namespace
