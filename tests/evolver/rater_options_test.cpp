// The raters' one key=value option parser (mien/evolver/rater_options.hpp): its rules,
// the same for the sim and the discerning rater, and its one-line errors.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "mien/evolver/discerning_rater.hpp"
#include "mien/evolver/rater_options.hpp"
#include "mien/evolver/sim_rater.hpp"

namespace {

using namespace mien::evolver;

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}
std::string sim_error(const std::string& spec) { return error_of([&] { parse_sim_spec(spec); }); }
std::string discerning_error(const std::string& spec) { return error_of([&] { parse_discerning_spec(spec); }); }

struct Toy {
  std::uint64_t seed = 1;
  int level = 3;
  double width = 0.5;
  bool on = false;
};

Toy parse_toy(const std::string& spec) {
  Toy t;
  const RaterOption options[] = {
      {.name = "seed", .field = &t.seed},
      {.name = "level", .field = &t.level, .min = 1, .max = 10},
      {.name = "width", .field = &t.width, .min = 0, .max = 2, .min_exclusive = true, .note = "how wide"},
      {.name = "on", .field = &t.on},
  };
  parse_rater_options(spec, "toy", options);
  return t;
}

TEST(RaterOptions, DefaultsAreTheFieldsAsDeclared) {
  const Toy t = parse_toy("toy");
  EXPECT_EQ(t.seed, 1u);
  EXPECT_EQ(t.level, 3);
  EXPECT_EQ(t.width, 0.5);
  EXPECT_FALSE(t.on);
  const Toy u = parse_toy("toy:seed=18446744073709551615,level=10,width=2,on=1");
  EXPECT_EQ(u.seed, 18446744073709551615u);
  EXPECT_EQ(u.level, 10);
  EXPECT_EQ(u.width, 2.0);
  EXPECT_TRUE(u.on);
  EXPECT_NE(error_of([] { parse_toy("toyish"); }).find("'toy:key=value,...'"), std::string::npos);
}

TEST(RaterOptions, SpacesAroundItemsKeysAndValuesAreIgnoredByBothRaters) {
  const Toy t = parse_toy("  toy: seed = 7 ,  level=4 ,on= 1 ");
  EXPECT_EQ(t.seed, 7u);
  EXPECT_EQ(t.level, 4);
  EXPECT_TRUE(t.on);
  EXPECT_EQ(parse_sim_spec("sim: seed = 7 , threshold = 9").threshold, 9);
  EXPECT_EQ(parse_sim_spec("sim: seed = 7 , threshold = 9").seed, 7u);
  EXPECT_EQ(parse_discerning_spec("discerning: seed = 7 , threshold = 9").threshold, 9);
  EXPECT_EQ(parse_discerning_spec("discerning: seed = 7 , threshold = 9").seed, 7u);
}

TEST(RaterOptions, AnUnknownKeyIsNamedWithTheKnownOnes) {
  EXPECT_EQ(error_of([] { parse_toy("toy:colour=blue"); }), "unknown toy option 'colour' (seed, level, width, on)");
  EXPECT_EQ(sim_error("sim:colour=blue"),
            "unknown sim option 'colour' (seed, threshold, patience, noise, tolerance, samples, retrain)");
  EXPECT_EQ(discerning_error("discerning:tolerance=1"),
            "unknown discerning option 'tolerance' (seed, threshold, patience, noise, duplicates, look)")
      << "a sim option is not a discerning one";
}

TEST(RaterOptions, ANegativeSeedIsAnErrorForBothRaters) {
  EXPECT_EQ(sim_error("sim:seed=-1"), "sim option seed=-1 is negative: a whole number >= 0");
  EXPECT_EQ(discerning_error("discerning:seed=-1"), "discerning option seed=-1 is negative: a whole number >= 0");
  EXPECT_EQ(sim_error("sim:seed=x"), "sim option seed=x is not a whole number: a whole number >= 0");
  EXPECT_EQ(sim_error("sim:seed=99999999999999999999"), "sim option seed=99999999999999999999 is out of range: a whole number >= 0");
}

TEST(RaterOptions, AnOutOfRangeThresholdSaysTheRangeItChecks) {
  EXPECT_EQ(discerning_error("discerning:threshold=0"),
            "discerning option threshold=0 is out of range: a whole number in 1..10");
  EXPECT_EQ(discerning_error("discerning:threshold=11"),
            "discerning option threshold=11 is out of range: a whole number in 1..10");
  // The sim user's 0 is a value it documents (its own threshold), so its range says 0..10.
  EXPECT_EQ(parse_sim_spec("sim:threshold=0").threshold, 0);
  EXPECT_EQ(sim_error("sim:threshold=11"),
            "sim option threshold=11 is out of range: a whole number in 0..10 (0: the user's own, drawn in 6..8)");
  EXPECT_EQ(sim_error("sim:threshold=-1"),
            "sim option threshold=-1 is out of range: a whole number in 0..10 (0: the user's own, drawn in 6..8)");
  EXPECT_EQ(sim_error("sim:threshold=99999999999"),
            "sim option threshold=99999999999 is out of range: a whole number in 0..10 (0: the user's own, drawn in 6..8)");
  EXPECT_EQ(sim_error("sim:threshold=7.5"),
            "sim option threshold=7.5 is not a whole number: a whole number in 0..10 (0: the user's own, drawn in 6..8)");
  EXPECT_EQ(sim_error("sim:patience=0"), "sim option patience=0 is out of range: a whole number >= 1");
  EXPECT_EQ(sim_error("sim:tolerance=0"), "sim option tolerance=0 is out of range: a number > 0");
  EXPECT_EQ(discerning_error("discerning:duplicates=-0.1"),
            "discerning option duplicates=-0.1 is out of range: a number >= 0 (0: no complaints)");
  EXPECT_EQ(discerning_error("discerning:noise=inf"),
            "discerning option noise=inf is out of range: any number (< 0: the user's own)");
  EXPECT_EQ(error_of([] { parse_toy("toy:width=0"); }), "toy option width=0 is out of range: a number in (0, 2] (how wide)");
  EXPECT_EQ(error_of([] { parse_toy("toy:width=2.5"); }), "toy option width=2.5 is out of range: a number in (0, 2] (how wide)");
  EXPECT_EQ(sim_error("sim:samples=2"), "sim option samples=2 is not a switch: 0 or 1");
}

TEST(RaterOptions, AKeyGivenTwiceIsAnError) {
  EXPECT_EQ(sim_error("sim:seed=1,seed=2"), "sim option seed is given twice");
  EXPECT_EQ(discerning_error("discerning:noise=0.5, noise = 0.5"), "discerning option noise is given twice");
}

TEST(RaterOptions, EveryItemIsKeyEqualsValue) {
  EXPECT_EQ(sim_error("sim:seed"), "sim option 'seed' wants key=value");
  EXPECT_EQ(sim_error("sim:seed=1,"), "sim options 'sim:seed=1,' hold an empty one (each is key=value)");
  EXPECT_EQ(discerning_error("discerning:"), "discerning options 'discerning:' hold an empty one (each is key=value)");
  EXPECT_EQ(sim_error("sim:seed="), "sim option seed= is not a whole number: a whole number >= 0");
}

}  // namespace
