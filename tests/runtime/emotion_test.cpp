// tests/runtime/emotion_test.cpp — emotion names and parsing, FACS control facts.
#include <gtest/gtest.h>

#include <set>

#include "mien/bank/facs_targets.hpp"
#include "mien/emotion.hpp"
#include "mien/facs.hpp"
#include "mien/text.hpp"
#include "mien/tools/quoted.hpp"

namespace mien {
namespace {

TEST(Emotion, NamesRoundTripAndAliasesParse) {
  for (Emotion e : kAllEmotions) EXPECT_EQ(parse_emotion(name_of(e)), e);
  EXPECT_EQ(parse_emotion("ANGRY"), Emotion::Anger);
  EXPECT_EQ(parse_emotion("Happiness"), Emotion::Happiness);
  EXPECT_EQ(parse_emotion("scared"), Emotion::Fear);
  EXPECT_EQ(parse_emotion("disgusted"), Emotion::Disgust);
  EXPECT_FALSE(parse_emotion("contempt").has_value());
  EXPECT_FALSE(parse_emotion("").has_value());
  EXPECT_FALSE(parse_emotion("angryy").has_value());
}

// The one trim and iequals every part of mien uses (mien/text.hpp): constexpr, no allocation.
static_assert(mien::trim(" \t x y \r\n") == "x y");
static_assert(mien::iequals("Content-Length", "content-LENGTH") && !mien::iequals("AU1", "AU12"));

// The one quoting rule of every message (mien/text.hpp, mien/tools/quoted.hpp).
constexpr bool quotes_as(std::string_view in, std::string_view want, std::size_t max = 64) {
  char buf[128] = {};
  const std::size_t n = mien::quote_into(buf, sizeof buf, in, max);
  return std::string_view(buf, n) == want;
}
static_assert(quotes_as("AU12", "\"AU12\""));
static_assert(quotes_as("a\nb", "\"a\\nb\""));

TEST(Text, TrimDropsAsciiSpaceAtBothEndsOnly) {
  EXPECT_EQ(mien::trim("  key = value\t\r\n"), "key = value");
  EXPECT_EQ(mien::trim("\v\f"), "");
  EXPECT_EQ(mien::trim(""), "");
  EXPECT_EQ(mien::trim("\xc2\xa0x"), "\xc2\xa0x") << "ASCII only: a UTF-8 no-break space stays";
  EXPECT_TRUE(mien::iequals("HAPPY", "happy"));
  EXPECT_FALSE(mien::iequals("\xc3\x89", "\xc3\xa9")) << "ASCII only";
}

TEST(Text, QuotedTextIsOnePrintableLine) {
  EXPECT_EQ(mien::quoted("jaw\"Open\\"), "\"jaw\\\"Open\\\\\"");
  EXPECT_EQ(mien::quoted("x\n\r\ty"), "\"x\\n\\r\\ty\"");
  EXPECT_EQ(mien::quoted(std::string_view("\x1b[31m\0z\x7f", 8)), "\"\\x1b[31m\\x00z\\x7f\"")
      << "ESC, NUL and DEL reach no terminal raw";
  EXPECT_EQ(mien::quoted("caf\xc3\xa9 \xe2\x86\x92"), "\"caf\xc3\xa9 \xe2\x86\x92\"") << "UTF-8 stays";
  EXPECT_EQ(mien::quoted("\xc2\x9b" "2J"), "\"\\u009b2J\"") << "a C1 control (CSI) is escaped";
  EXPECT_EQ(mien::quoted("\xff\xc3(\xed\xa0\x80"), "\"\\xff\\xc3(\\xed\\xa0\\x80\"")
      << "broken UTF-8 (a stray byte, a cut sequence, a surrogate) byte by byte";
  EXPECT_EQ(mien::quoted("abcdef", 3), "\"abc\"...");
  EXPECT_EQ(mien::quoted("\xe2\x86\x92\xe2\x86\x92", 1), "\"\xe2\x86\x92\"...") << "cut by characters";
  const std::string huge(16u << 20, '\n');
  EXPECT_EQ(mien::quoted(huge).size(), 2u + 64 * 2 + 3) << "a 16 MB name costs its first 64 characters";
}

TEST(Text, QuoteIntoAFixedBufferCutsWholeUnits) {
  char buf[6];
  EXPECT_EQ(mien::quote_into(buf, sizeof buf, "ab\x01" "cd"), 3u);
  EXPECT_STREQ(buf, "\"ab") << "\\x01 did not fit whole, so nothing after it";
  char tiny[1];
  EXPECT_EQ(mien::quote_into(tiny, 1, "x"), 0u);
  EXPECT_STREQ(tiny, "");
  char utf[5];
  mien::quote_into(utf, sizeof utf, "a\xe2\x86\x92");
  EXPECT_STREQ(utf, "\"a") << "a UTF-8 sequence is never cut";
}

TEST(Facs, DefaultControlsAreTheFortyThreeOfTheDesign) {
  std::set<std::string_view> codes;
  int aus = 0, composites = 0;
  for (const auto& c : facs::kDefaultControls) {
    codes.insert(c.code);
    if (c.au) {
      ++aus;
      EXPECT_EQ(facs::parse_au(c.code), c.au);
    } else {
      ++composites;
      EXPECT_EQ(facs::parse_composite(c.code), c.composite);
    }
  }
  EXPECT_EQ(codes.size(), 43u);
  EXPECT_EQ(aus, 37);
  EXPECT_EQ(composites, 6);
  EXPECT_EQ(facs::default_control_index("au12"), 9);
  EXPECT_EQ(facs::default_control_index("AU3"), -1);
}

TEST(Facs, CompositeAndTargetAusAreDefaultControls) {
  for (Emotion e : kBasicEmotions) {
    EXPECT_FALSE(facs::composite_aus(e).empty());
    for (int au : facs::composite_aus(e))
      EXPECT_GE(facs::default_control_index("AU" + std::to_string(au)), 0) << au;
    for (int au : facs::target_aus(e))
      EXPECT_GE(facs::default_control_index("AU" + std::to_string(au)), 0) << au;
  }
  EXPECT_TRUE(facs::composite_aus(Emotion::Neutral).empty());
  const auto h = facs::composite_aus(Emotion::Happiness);
  EXPECT_EQ(std::vector<int>(h.begin(), h.end()), (std::vector<int>{6, 12}));
}

TEST(Facs, ParseAuRejectsNonCodes) {
  EXPECT_EQ(facs::parse_au("AU1"), 1);
  EXPECT_EQ(facs::parse_au("au64"), 64);
  EXPECT_FALSE(facs::parse_au("AU"));
  EXPECT_FALSE(facs::parse_au("AU012"));
  EXPECT_FALSE(facs::parse_au("AU12L"));
  EXPECT_FALSE(facs::parse_au("jawOpen"));
}

}  // namespace
}  // namespace mien
