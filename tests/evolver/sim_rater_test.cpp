// sim_rater_test.cpp — the simulated users: each wants its own variant (not the bare
// prototype), likes it best, dislikes implausible and exaggerated faces, answers the
// same question the same way, is satisfied at its threshold, gives up after its
// patience, and its spec string is parsed strictly.
#include <gtest/gtest.h>

#include "mien/evolver/controls.hpp"
#include "mien/evolver/sim_rater.hpp"

using namespace mien;
using namespace mien::evolver;

namespace {
std::vector<std::vector<float>> hold(const std::vector<float>& face, int keys = 5) {
  return std::vector<std::vector<float>>(static_cast<std::size_t>(keys), face);
}
RateRequest request(int generation, std::vector<std::vector<std::vector<float>>> cands) {
  RateRequest r;
  r.emotion = Emotion::Anger;
  r.generation = generation;
  r.controls = default_controls();
  int i = 0;
  for (auto& k : cands) r.candidates.push_back({"c" + std::to_string(++i), std::move(k)});
  return r;
}
}  // namespace

TEST(SimRater, UsersWantTheirOwnVariantAndLikeItBest) {
  const auto& ctl = default_controls();
  SimUserOptions a, b;
  a.seed = 1;
  b.seed = 2;
  SimRater ua(Emotion::Anger, ctl, a), ub(Emotion::Anger, ctl, b);
  EXPECT_NE(ua.wanted(), ub.wanted()) << "different users want different variants";
  // The bare prototype (the composite alone) is not what either wants exactly.
  std::vector<float> proto(ctl.size(), 0.0f);
  proto[static_cast<std::size_t>(composite_index(ctl, Emotion::Anger))] = 0.7f;
  const double own = ua.quality(hold(ua.wanted()));
  EXPECT_GT(own, ua.quality(hold(proto)));
  EXPECT_GT(own, ua.quality(hold(ub.wanted())));
  EXPECT_GT(own, 0.85);
  EXPECT_LT(ua.quality(hold(std::vector<float>(ctl.size(), 0.0f))), 0.5) << "a neutral face is no anger";
}

TEST(SimRater, ImplausibleAndExaggeratedFacesAreWorse) {
  const auto& ctl = default_controls();
  SimUserOptions o;
  o.seed = 3;
  SimRater u(Emotion::Anger, ctl, o);
  auto face = u.wanted();
  const double base = u.quality(hold(face));
  auto eyes = face;
  eyes[static_cast<std::size_t>(control_index(ctl, "AU61"))] = 0.9f;  // eyes left and right at once
  eyes[static_cast<std::size_t>(control_index(ctl, "AU62"))] = 0.9f;
  EXPECT_LT(u.quality(hold(eyes)), base * 0.7);
  auto smile = face;
  smile[static_cast<std::size_t>(control_index(ctl, "AU12"))] = 1.0f;  // contradicts anger
  EXPECT_LT(u.quality(hold(smile)), base);
  std::vector<float> everything(ctl.size(), 0.9f);
  EXPECT_LT(u.quality(hold(everything)), 0.2);
}

TEST(SimRater, SameQuestionSameAnswerThresholdAndPatience) {
  const auto& ctl = default_controls();
  SimUserOptions o;
  o.seed = 4;
  o.patience = 3;
  SimRater u(Emotion::Anger, ctl, o);
  EXPECT_GE(u.threshold(), 6);
  EXPECT_LE(u.threshold(), 8);
  const auto neutral = hold(std::vector<float>(ctl.size(), 0.0f));
  const auto req = request(1, {hold(u.wanted()), neutral});
  const auto r1 = u.rate(req);
  const auto r2 = SimRater(Emotion::Anger, ctl, o).rate(req);
  EXPECT_EQ(r1.ratings, r2.ratings) << "deterministic per seed, generation and candidate";
  ASSERT_EQ(r1.ratings.size(), 2u);
  EXPECT_GT(r1.ratings[0], r1.ratings[1]);
  EXPECT_EQ(r1.decision, r1.ratings[0] >= u.threshold() ? Decision::Satisfied : Decision::Continue);

  o.threshold = 10;  // hard to please: never satisfied with neutral faces
  SimRater picky(Emotion::Anger, ctl, o);
  EXPECT_EQ(picky.rate(request(2, {neutral})).decision, Decision::Continue);
  EXPECT_EQ(picky.rate(request(3, {neutral})).decision, Decision::Abort) << "patience 3";
  for (int r : picky.rate(request(3, {neutral, neutral})).ratings) {
    EXPECT_GE(r, 1);
    EXPECT_LE(r, 10);
  }
}

TEST(SimRater, SpecParsing) {
  const auto o = parse_sim_spec("sim:seed=7,threshold=9,patience=4,noise=0.5,tolerance=2,samples=1,retrain=1");
  EXPECT_EQ(o.seed, 7u);
  EXPECT_EQ(o.threshold, 9);
  EXPECT_EQ(o.patience, 4);
  EXPECT_EQ(o.noise, 0.5);
  EXPECT_EQ(o.tolerance, 2.0);
  EXPECT_TRUE(o.add_samples);
  EXPECT_TRUE(o.retrain);
  EXPECT_EQ(parse_sim_spec("sim").seed, 1u);
  EXPECT_THROW(parse_sim_spec("sim:seed=x"), std::invalid_argument);
  EXPECT_THROW(parse_sim_spec("sim:colour=blue"), std::invalid_argument);
  EXPECT_THROW(parse_sim_spec("sim:threshold=11"), std::invalid_argument);
  EXPECT_THROW(parse_sim_spec("sim:seed"), std::invalid_argument);
  EXPECT_THROW(parse_sim_spec("simulated"), std::invalid_argument);
}
