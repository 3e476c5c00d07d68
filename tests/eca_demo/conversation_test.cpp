// tests/eca_demo/conversation_test.cpp — the shipped conversation played headless, as
// the sample's default run plays it: repeated emotions pick different variants, the
// face never jumps, the transcript says what happened, the script parser's errors.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "conversation.hpp"
#include "shipped_data.hpp"
#include "test_banks.hpp"

namespace mien::eca {
namespace {

using testdata::shipped;

TEST(Conversation, RepeatedEmotionsShowDifferentVariantsWithoutJumps) {
  const Rules rules = parse_rules(shipped("rules.txt"), "rules.txt");
  const auto script = parse_script(shipped("conversation.txt"), "conversation.txt");
  const test::Blob blob(bank::read_file(MIEN_ECA_BANK));  // the bank the sample ships
  const auto opened = blob.open();
  ASSERT_TRUE(opened.ok()) << opened.error().what();
  const Bank bank = opened.value();
  for (Emotion e : kBasicEmotions) EXPECT_GE(bank.variant_count(e), 2u) << name_of(e);
  Agent agent(rules, bank, 1, 30.0f);
  // Blinks and saccades are fast by nature (a lid closes in ~0.1 s, an eye turns in
  // ~30 ms); the living-face tests bound them. Everything else — the expression, mixed
  // emotions, the speech layer's mouth, head turns — must stay within the bound.
  auto fast_by_nature = [&](std::size_t c) {
    const Role r = classify_control(bank.control(c)).role;
    return r == Role::Blink || r == Role::LidRaise || r == Role::LidTighten || r == Role::LidDroop ||
           r == Role::EyesLeft || r == Role::EyesRight || r == Role::EyesUp || r == Role::EyesDown;
  };
  std::vector<float> prev;
  float worst = 0;
  long frames = 0, speaking = 0, blinks = 0, mixed = 0;
  bool was_blinking = false;
  const auto turns = run_script(agent, script, [&](const Frame& f) {
    if (!prev.empty())
      for (std::size_t c = 0; c < prev.size(); ++c)
        if (!fast_by_nature(c)) worst = std::max(worst, std::fabs(f.weights[c] - prev[c]));
    prev.assign(f.weights.begin(), f.weights.end());
    ++frames;
    speaking += f.speaking;
    blinks += f.alive.blinking && !was_blinking;
    was_blinking = f.alive.blinking;
    mixed += f.turn && f.turn->also != Emotion::Neutral;
  });
  ASSERT_EQ(turns.size(), 13u);
  // Per emotion, the variants its turns showed, in order.
  std::map<Emotion, std::vector<int>> shown;
  for (const Turn& t : turns)
    if (t.emotion != Emotion::Neutral) {
      EXPECT_GE(t.variant, 0) << t.user;
      EXPECT_FALSE(t.variant_id.empty());
      shown[t.emotion].push_back(t.variant);
    }
  ASSERT_GE(shown[Emotion::Anger].size(), 3u) << "the script asks for anger three times";
  ASSERT_GE(shown[Emotion::Happiness].size(), 2u);
  for (const auto& [e, vs] : shown)
    for (std::size_t i = 1; i < vs.size(); ++i)
      EXPECT_NE(vs[i], vs[i - 1]) << name_of(e) << " showed the same variant twice in a row";
  EXPECT_EQ(turns[3].emotion, Emotion::Anger) << turns[3].user;
  EXPECT_EQ(turns[6].emotion, Emotion::Sadness) << turns[6].user;
  EXPECT_EQ(turns[9].emotion, Emotion::Fear) << turns[9].user;
  // 30 fps, transitions of 0.3 s, keys every 1/6 s, gains <= 1.5: no jumps.
  const float bound = 3.14159265f / 2.0f * 1.5f * (1.0f / 30.0f) / (1.0f / 6.0f);
  EXPECT_LE(worst, bound);
  EXPECT_GT(frames, 30 * 30) << "the conversation should last over half a minute";
  EXPECT_GT(speaking, frames / 4) << "the agent speaks its replies";
  EXPECT_GT(blinks, 8) << "a living face blinks (~17-26 a minute)";
  EXPECT_GT(mixed, 0) << "some turn shows two emotions at once";
  const std::string text = transcript(turns);
  EXPECT_NE(text.find("user:    You are a thief, this is a rip off!"), std::string::npos);
  EXPECT_NE(text.find("agent:   How dare you speak to me like that!"), std::string::npos);
  EXPECT_NE(text.find("face:    anger"), std::string::npos);
  EXPECT_NE(text.find("variant " + std::to_string(shown[Emotion::Anger][0])), std::string::npos);
}

TEST(Conversation, MoodFadesToNeutralInSilence) {
  const Rules rules = parse_rules(shipped("rules.txt"), "rules.txt");
  const test::Blob blob = test::prototype_blob(11, 5);
  const Bank bank = blob.open().value();
  Agent agent(rules, bank, 2);
  agent.say("you idiot");
  agent.play(1.0f, nullptr);
  EXPECT_EQ(agent.mood().dominant(), Emotion::Anger);
  float peak = 0;
  for (float w : agent.weights()) peak = std::max(peak, w);
  EXPECT_GT(peak, 0.3f);
  agent.play(15.0f, nullptr);
  EXPECT_EQ(agent.mood().dominant(), Emotion::Neutral);
  EXPECT_FALSE(agent.speaking());
  // The expression is gone; only the living face (blinks, gaze, breathing) still moves.
  for (std::size_t c = 0; c < bank.control_count(); ++c) {
    if (classify_control(bank.control(c)).role != Role::None) continue;
    EXPECT_LT(agent.weights()[c], 1e-3f) << bank.control(c);
  }
}

TEST(Conversation, ScriptErrorsNameTheLine) {
  EXPECT_EQ(parse_script("hello\nwait 2\n# note\nbye\n", "s").size(), 3u);
  try {
    parse_script("hello\nwait forever\n", "s.txt");
    FAIL();
  } catch (const RulesError& e) {
    EXPECT_NE(std::string(e.what()).find("s.txt:2: wait wants seconds"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_script("# only a comment\n", "s.txt"), RulesError);
}

}  // namespace
}  // namespace mien::eca
