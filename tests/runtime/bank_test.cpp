// tests/runtime/bank_test.cpp — Bank::open: round trip through the writer, the
// quantisation bound, and every way a blob can be bad (empty, truncated at every
// length, any single bit flipped, foreign, unknown version, broken rules).
#include <gtest/gtest.h>

#include <cstring>

#include <cmath>

#include "mien/bank.hpp"
#include "mien/facs.hpp"
#include "mien/schema/bank_generated.h"
#include "test_banks.hpp"

namespace mien {
namespace {

using test::Blob;

bank::BankSpec small_spec() {
  auto spec = test::make_spec({Emotion::Anger, Emotion::Happiness}, 3, 5, facs::kDefaultControlCount,
                              [](int v, int k, std::size_t c) { return std::fmod(0.137f * (v + 1) * (k + 1) + 0.031f * c, 1.0f); });
  spec.emotions[Emotion::Anger][1].rating = 7;
  spec.emotions[Emotion::Anger][1].natural_intensity = 0.6f;
  spec.emotions[Emotion::Anger][1].surrogate_score = 4.5f;
  spec.emotions[Emotion::Anger][1].provenance = {"seed", false, "{\"population\":100}", 42, 3, "run-9", "sim:seed=2", 1765000000};
  return spec;
}

// Makes a blob consistent again after a test edits a field on purpose.
void reseal(Blob& b) { bank::seal({reinterpret_cast<std::uint8_t*>(b.data()), b.size()}); }

TEST(Bank, RoundTripKeepsEveryField) {
  const auto spec = small_spec();
  const Blob blob(bank::write_bank(spec));
  const auto r = blob.open();
  ASSERT_TRUE(r.ok()) << r.error().what();
  const Bank& b = r.value();
  EXPECT_EQ(b.format_version(), kBankFormatVersion);
  EXPECT_EQ(b.name(), "test");
  ASSERT_EQ(b.control_count(), facs::kDefaultControlCount);
  EXPECT_EQ(b.control(9), "AU12");
  EXPECT_EQ(b.control(42), "Disgust");
  EXPECT_EQ(b.find_control("AU26"), 21);
  EXPECT_EQ(b.find_control("nope"), -1);
  EXPECT_FLOAT_EQ(b.timing().fps, 24.0f);
  EXPECT_EQ(b.timing().frames_per_key, 4);
  EXPECT_EQ(b.timing().hold_frames, 8);
  EXPECT_EQ(b.variant_count(Emotion::Anger), 3u);
  EXPECT_EQ(b.variant_count(Emotion::Happiness), 3u);
  EXPECT_EQ(b.variant_count(Emotion::Fear), 0u);
  EXPECT_EQ(b.variant_count(Emotion::Neutral), 0u);
  EXPECT_EQ(b.total_variants(), 6u);
  const VariantView v = b.variant(Emotion::Anger, 1);
  EXPECT_EQ(v.id, "anger-1");
  EXPECT_EQ(v.key_count, 5);
  EXPECT_FLOAT_EQ(v.rating, 7.0f);
  EXPECT_FLOAT_EQ(v.natural_intensity, 0.6f);
  EXPECT_FLOAT_EQ(v.surrogate_score, 4.5f);
  EXPECT_EQ(v.provenance.strategy, "seed");
  EXPECT_FALSE(v.provenance.manual);
  EXPECT_EQ(v.provenance.parameters, "{\"population\":100}");
  EXPECT_EQ(v.provenance.seed, 42u);
  EXPECT_EQ(v.provenance.generation, 3u);
  EXPECT_EQ(v.provenance.run_id, "run-9");
  EXPECT_EQ(v.provenance.rater, "sim:seed=2");
  EXPECT_EQ(v.provenance.created_unix, 1765000000);
  EXPECT_EQ(b.variant(Emotion::Anger, 3).keys, nullptr) << "out of range gives an empty view";
  // The bank reads the blob in place: keyframes point into it.
  EXPECT_GE(reinterpret_cast<const std::byte*>(v.keys), blob.data());
  EXPECT_LT(reinterpret_cast<const std::byte*>(v.keys), blob.data() + blob.size());
}

TEST(Bank, QuantisationErrorIsBelowHalfAStep) {
  // 16-bit quantisation: |w - w'| <= 0.5/65535 for any weight in [0,1].
  const float bound = 0.5f / 65535.0f + 1e-7f;
  auto spec = test::make_spec({Emotion::Fear}, 7, 9, 39, [](int v, int k, std::size_t c) {
    return static_cast<float>(std::fmod(0.618034 * (v * 1000 + k * 39 + c) + 0.001 * v, 1.0));
  });
  const Blob blob(bank::write_bank(spec));
  const auto r = blob.open();
  ASSERT_TRUE(r.ok()) << r.error().what();
  float worst = 0;
  for (int v = 0; v < 7; ++v)
    for (int k = 0; k < 9; ++k)
      for (std::size_t c = 0; c < 39; ++c) {
        const float want = spec.emotions[Emotion::Fear][v].keyframes[k][c];
        worst = std::max(worst, std::fabs(r.value().variant(Emotion::Fear, v).weight(k, c, 39) - want));
      }
  EXPECT_LE(worst, bound);
  EXPECT_GT(worst, 0.0f) << "the data must actually exercise quantisation";
  EXPECT_EQ(bank::quantize(0.0f), 0);
  EXPECT_EQ(bank::quantize(1.0f), 65535);
  EXPECT_EQ(bank::quantize(-0.2f), 0);
  EXPECT_EQ(bank::quantize(1.7f), 65535);
}

TEST(Bank, EmptyBlobIsReported) {
  const auto r = Bank::open(nullptr, 0);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, Errc::Empty);
  EXPECT_NE(r.error().what().find("empty"), std::string_view::npos);
}

TEST(Bank, EveryTruncationIsRefused) {
  const Blob full(bank::write_bank(small_spec()));
  for (std::size_t n = 1; n < full.size(); ++n) {
    Blob cut = full;
    cut.resize(n);
    const auto r = cut.open();
    ASSERT_FALSE(r.ok()) << "accepted a blob cut to " << n << " of " << full.size() << " bytes";
    EXPECT_TRUE(r.error().code == Errc::Truncated || r.error().code == Errc::Corrupt) << r.error().what();
    if (n >= 64) {
      EXPECT_EQ(r.error().code, Errc::Truncated) << n << ": " << r.error().what();
    }
  }
  Blob cut = full;
  cut.resize(full.size() / 2);
  EXPECT_NE(cut.open().error().what().find("truncated"), std::string_view::npos);
}

TEST(Bank, EverySingleBitFlipIsRefused) {
  const Blob good(bank::write_bank(small_spec()));
  ASSERT_TRUE(good.open().ok());
  std::size_t by_checksum = 0;
  for (std::size_t i = 0; i < good.size(); ++i)
    for (int bit = 0; bit < 8; ++bit) {
      Blob bad = good;
      bad.data()[i] ^= static_cast<std::byte>(1u << bit);
      const auto r = bad.open();
      ASSERT_FALSE(r.ok()) << "accepted a flip of bit " << bit << " of byte " << i;
      EXPECT_FALSE(r.error().what().empty());
      by_checksum += r.error().code == Errc::ChecksumMismatch;
    }
  EXPECT_GT(by_checksum, good.size() * 4) << "most flips land in data only the checksum can see";
}

TEST(Bank, ForeignBlobIsNamedAsSuch) {
  std::vector<std::uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 0, 0, 0, 13, 'I', 'H', 'D', 'R'};
  const auto r = Blob(png).open();
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, Errc::Foreign);
  EXPECT_NE(r.error().what().find("not a mien bank"), std::string_view::npos) << r.error().what();

  // Another FlatBuffer with a different identifier is foreign too.
  Blob other(bank::write_bank(small_spec()));
  std::memcpy(other.data() + 4, "GLTF", 4);
  EXPECT_EQ(other.open().error().code, Errc::Foreign);
  EXPECT_NE(other.open().error().what().find("'GLTF'"), std::string_view::npos);

  const std::vector<std::uint8_t> tiny = {1, 2, 3};
  EXPECT_EQ(Blob(tiny).open().error().code, Errc::Truncated);
}

TEST(Bank, UnknownFormatVersionIsRefused) {
  Blob b(bank::write_bank(small_spec()));
  ASSERT_TRUE(fb::GetMutableBank(b.data())->mutate_format_version(2));
  reseal(b);
  const auto r = b.open();
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, Errc::UnsupportedVersion);
  EXPECT_NE(r.error().what().find("version 2"), std::string_view::npos) << r.error().what();
}

TEST(Bank, BrokenRulesAreRefusedEvenWithAGoodChecksum) {
  {  // a natural intensity of 0 would divide by zero in the runtime
    Blob b(bank::write_bank(small_spec()));
    // emotions are stored in enum order: [0] happiness, [1] anger; anger-1 has non-default fields
    auto* v = fb::GetMutableBank(b.data())->mutable_emotions()->GetMutableObject(1)->mutable_variants()->GetMutableObject(1);
    ASSERT_TRUE(v->mutate_natural_intensity(0.0f));
    reseal(b);
    EXPECT_EQ(b.open().error().code, Errc::Invalid);
    EXPECT_NE(b.open().error().what().find("natural intensity"), std::string_view::npos);
  }
  {  // key_count disagreeing with the keyframe array
    Blob b(bank::write_bank(small_spec()));
    auto* v = fb::GetMutableBank(b.data())->mutable_emotions()->GetMutableObject(0)->mutable_variants()->GetMutableObject(1);
    ASSERT_TRUE(v->mutate_key_count(6));
    reseal(b);
    EXPECT_EQ(b.open().error().code, Errc::Invalid);
    EXPECT_NE(b.open().error().what().find("keyframe weights"), std::string_view::npos) << b.open().error().what();
  }
  {  // a rating outside 1..10
    Blob b(bank::write_bank(small_spec()));
    auto* v = fb::GetMutableBank(b.data())->mutable_emotions()->GetMutableObject(1)->mutable_variants()->GetMutableObject(1);
    ASSERT_TRUE(v->mutate_rating(11.0f));
    reseal(b);
    EXPECT_EQ(b.open().error().code, Errc::Invalid);
  }
  {  // a frame rate that would make key intervals infinite
    Blob b(bank::write_bank(small_spec()));
    fb::GetMutableBank(b.data())->mutable_timing()->mutate_fps(1e-45f);
    reseal(b);
    EXPECT_EQ(b.open().error().code, Errc::Invalid);
    EXPECT_NE(b.open().error().what().find("fps"), std::string_view::npos) << b.open().error().what();
  }
  // Timing a consumer could not play in bounded frames (hostile-2's 7.8 KB bank: fps 1,
  // 65,535 frames a key, hold 65,535, made the studio allocate > 3 GB): refused.
  struct BadTiming {
    float fps;
    std::uint16_t per_key, hold;
    const char* says;
  };
  for (const BadTiming t : {BadTiming{1.0f, 65535, 65535, "frames_per_key 65535 is not in [1, 240]"},
                            BadTiming{24.0f, 241, 8, "frames_per_key 241"},
                            BadTiming{24.0f, 4, 481, "hold_frames 481 is more than 480"},
                            BadTiming{24.0f, 97, 8, "more than 4 s from key to key"},
                            BadTiming{24.0f, 4, 241, "more than 10 s"}}) {
    Blob b(bank::write_bank(small_spec()));
    auto* timing = fb::GetMutableBank(b.data())->mutable_timing();
    timing->mutate_fps(t.fps);
    timing->mutate_frames_per_key(t.per_key);
    timing->mutate_hold_frames(t.hold);
    reseal(b);
    EXPECT_EQ(b.open().error().code, Errc::Invalid) << t.says;
    EXPECT_NE(b.open().error().what().find(t.says), std::string_view::npos) << b.open().error().what();
  }
  {  // the bounds themselves are allowed: 96 frames at 24 fps is 4 s a key, 240 at 24 is 10 s held
    Blob b(bank::write_bank(small_spec()));
    auto* timing = fb::GetMutableBank(b.data())->mutable_timing();
    timing->mutate_frames_per_key(96);
    timing->mutate_hold_frames(240);
    reseal(b);
    EXPECT_TRUE(b.open().ok());
  }
  {  // a control name with a line break in it (found by fuzz.bank): refused, and no
     // message quotes it, so every message stays one line
    Blob b(bank::write_bank(small_spec()));
    auto* controls = fb::GetMutableBank(b.data())->mutable_controls();
    ASSERT_GE(controls->size(), 2u);
    auto* first = const_cast<char*>(controls->GetAsString(0)->c_str());
    auto* second = const_cast<char*>(controls->GetAsString(1)->c_str());
    ASSERT_EQ(controls->GetAsString(0)->size(), controls->GetAsString(1)->size());
    first[0] = '\n';
    std::memcpy(second, first, controls->GetAsString(0)->size());  // and a duplicate of it
    reseal(b);
    const auto opened = b.open();  // the message lives in the Result: keep it
    ASSERT_FALSE(opened);
    EXPECT_EQ(opened.error().code, Errc::Invalid);
    const std::string what(opened.error().what());
    EXPECT_EQ(what.find_first_of("\r\n"), std::string::npos) << what;
    EXPECT_NE(what.find("control character"), std::string::npos) << what;
  }
  {  // Neutral is not an emotion a bank holds variants for
    Blob b(bank::write_bank(small_spec()));
    ASSERT_TRUE(fb::GetMutableBank(b.data())->mutable_emotions()->GetMutableObject(0)->mutate_emotion(fb::Emotion::Neutral));
    reseal(b);
    EXPECT_EQ(b.open().error().code, Errc::Invalid);
  }
}

TEST(Bank, MisalignedBlobIsRefusedNotMisread) {
  const auto bytes = bank::write_bank(small_spec());
  std::vector<std::uint64_t> words(bytes.size() / 8 + 2);
  auto* p = reinterpret_cast<std::uint8_t*>(words.data()) + 1;
  std::memcpy(p, bytes.data(), bytes.size());
  const auto r = Bank::open(p, bytes.size());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, Errc::InvalidArgument);
}

TEST(Bank, TrailingBytesAfterTheBankAreIgnored) {
  auto bytes = bank::write_bank(small_spec());
  bytes.resize(bytes.size() + 13, 0xAB);  // e.g. a file padded by an archive format
  const auto r = Blob(bytes).open();
  ASSERT_TRUE(r.ok()) << r.error().what();
  EXPECT_EQ(r.value().blob().size(), bytes.size() - 13);
}

TEST(BankWriter, RefusesBadSpecsWithAReason) {
  auto bad = small_spec();
  bad.emotions[Emotion::Anger][0].keyframes[2].pop_back();
  try {
    bank::write_bank(bad);
    FAIL() << "accepted a short keyframe";
  } catch (const bank::BankError& e) {
    EXPECT_NE(std::string(e.what()).find("keyframe 2 has 42 weights, expected 43"), std::string::npos) << e.what();
  }
  auto dup = small_spec();
  dup.emotions[Emotion::Happiness][0].id = "anger-0";
  EXPECT_THROW(bank::write_bank(dup), bank::BankError);
  auto range = small_spec();
  range.emotions[Emotion::Anger][0].keyframes[0][0] = 1.5f;
  EXPECT_THROW(bank::write_bank(range), bank::BankError);
  auto neutral = small_spec();
  neutral.emotions[Emotion::Neutral] = neutral.emotions[Emotion::Anger];
  EXPECT_THROW(bank::write_bank(neutral), bank::BankError);
  auto broken_name = small_spec();
  broken_name.controls[3] = "AU\n4";  // a name Bank::open would refuse
  EXPECT_THROW(bank::write_bank(broken_name), bank::BankError);
}

}  // namespace
}  // namespace mien
