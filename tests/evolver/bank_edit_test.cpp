// bank_edit_test.cpp — merging banks unites controls by name, drops duplicates and
// renames clashing ids, refuses mismatched timing; removing variants by id, with an
// error for an id the bank lacks. Results go through the real writer and verifier.
#include <gtest/gtest.h>

#include "mien/evolver/bank_edit.hpp"
#include "test_util.hpp"

using namespace mien;
using namespace mien::evolver;
using mien::evolver::test::TempDir;

namespace {
bank::BankSpec one(std::vector<std::string> controls, std::string id, float w) {
  bank::BankSpec b;
  b.name = "b";
  b.controls = std::move(controls);
  bank::VariantSpec v;
  v.id = std::move(id);
  v.keyframes = {std::vector<float>(b.controls.size(), w)};
  v.rating = 7;
  b.emotions[Emotion::Anger].push_back(v);
  return b;
}
}  // namespace

TEST(BankEdit, MergeUnitesControlsDropsDuplicatesRenamesClashes) {
  TempDir dir;
  const auto a = one({"AU1", "AU4"}, "x", 0.5f);
  const auto b = one({"AU4", "AU12"}, "x", 0.25f);  // same id, different face
  MergeReport rep;
  const auto m = merge_banks({a, b, a}, {"a", "b", "a again"}, &rep);
  EXPECT_EQ(m.controls, (std::vector<std::string>{"AU1", "AU4", "AU12"}));
  ASSERT_EQ(m.emotions.at(Emotion::Anger).size(), 2u);
  EXPECT_EQ(rep.duplicates, 1);
  EXPECT_EQ(rep.renamed, 1);
  const auto& v2 = m.emotions.at(Emotion::Anger)[1];
  EXPECT_EQ(v2.id, "x-2");
  EXPECT_EQ(v2.keyframes[0], (std::vector<float>{0.0f, 0.25f, 0.25f})) << "mapped by control name";
  bank::save_bank(dir / "m.mienbank", m);
  EXPECT_EQ(bank::load_bank(dir / "m.mienbank").emotions.at(Emotion::Anger).size(), 2u);

  auto c = one({"AU1"}, "y", 0.1f);
  c.timing.fps = 30;
  try {
    merge_banks({a, c}, {"a.mienbank", "c.mienbank"});
    FAIL() << "merged banks with different timing";
  } catch (const bank::BankError& e) {
    EXPECT_NE(std::string(e.what()).find("c.mienbank"), std::string::npos);
  }
}

TEST(BankEdit, RemoveByIdAndNameTheMissingOne) {
  auto b = merge_banks({one({"AU1"}, "x", 0.5f), one({"AU1"}, "y", 0.2f)}, {});
  EXPECT_EQ(remove_variants(b, {"x"}, "b.mienbank"), 1);
  ASSERT_EQ(b.emotions.at(Emotion::Anger).size(), 1u);
  EXPECT_EQ(b.emotions.at(Emotion::Anger)[0].id, "y");
  try {
    remove_variants(b, {"nope"}, "b.mienbank");
    FAIL();
  } catch (const bank::BankError& e) {
    EXPECT_NE(std::string(e.what()).find("b.mienbank: no variant 'nope'"), std::string::npos);
  }
  EXPECT_EQ(remove_variants(b, {"y"}, "b.mienbank"), 1);
  EXPECT_TRUE(b.emotions.empty());
}
