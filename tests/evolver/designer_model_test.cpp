// The designer model (designer_model.hpp): GP regression of one designer's ratings with
// the surrogate's score as an explicit basis function whose offset and gain are fitted
// to this designer (Rasmussen & Williams 2006, section 2.7).
#include <gtest/gtest.h>

#include <vector>

#include "mien/evolver/designer_model.hpp"

namespace mien::evolver {
namespace {

// n rated faces spread along one feature, each with a surrogate score and a rating.
std::vector<Observation> ratings_of(int n, float (*prior)(int), float (*rating)(int)) {
  std::vector<Observation> obs;
  for (int i = 0; i < n; ++i) obs.push_back({{0.1f * static_cast<float>(i % 8), 0.05f * static_cast<float>(i / 8)},
                                            prior(i), rating(i), 1 + i / 8});
  return obs;
}

TEST(DesignerModel, BeforeAnyRatingItPredictsThePriorWithItsUncertainty) {
  DesignerModelParams p;
  DesignerModel m(p);
  const std::vector<float> x = {0.3f, 0.1f};
  const auto at0 = m.predict(x, 0.0f), at1 = m.predict(x, 1.0f);
  EXPECT_DOUBLE_EQ(at0.mean, p.prior_offset);
  EXPECT_DOUBLE_EQ(at1.mean, p.prior_offset + p.prior_gain);
  // The signal's variance plus the coefficients' own: offset_sd² (+ gain_sd² at score 1).
  EXPECT_NEAR(at0.sd * at0.sd, p.signal_sd * p.signal_sd + p.offset_sd * p.offset_sd, 1e-6);
  EXPECT_NEAR(at1.sd * at1.sd, p.signal_sd * p.signal_sd + p.offset_sd * p.offset_sd + p.gain_sd * p.gain_sd, 1e-6);
}

TEST(DesignerModel, ADesignerWhoAgreesWithTheSurrogateKeepsItsGain) {
  // Ratings 3 + 4 × score: the surrogate predicts this designer well.
  DesignerModel m;
  m.fit(ratings_of(
      32, [](int i) { return i % 2 ? 1.0f : 0.0f; }, [](int i) { return i % 2 ? 7.0f : 3.0f; }));
  EXPECT_GT(m.gain(), 2.5) << "ratings that follow the surrogate raise its gain from the prior 2";
  EXPECT_GT(m.predict(std::vector<float>{3.0f, 3.0f}, 1.0f).mean, m.predict(std::vector<float>{3.0f, 3.0f}, 0.0f).mean + 2.5)
      << "far from every rated face, the surrogate still ranks";
}

TEST(DesignerModel, ADesignerWhoDisagreesWithTheSurrogateWeakensItsPull) {
  // Faces the surrogate calls the emotion (score 1) rated 3, those it calls unlike it
  // (score 0) rated 7: a designer whose variant the classifier does not know.
  DesignerModel m;
  m.fit(ratings_of(
      32, [](int i) { return i % 2 ? 1.0f : 0.0f; }, [](int i) { return i % 2 ? 3.0f : 7.0f; }));
  EXPECT_LT(m.gain(), 0.0) << "the fitted gain follows the designer, against the prior 2";
  const std::vector<float> far = {3.0f, 3.0f};
  EXPECT_GT(m.predict(far, 0.0f).mean, m.predict(far, 1.0f).mean)
      << "a new face the surrogate scores low is no longer predicted below one it scores high";
}

TEST(DesignerModel, ItIsSurerNearARatedFaceThanFarFromEveryOne) {
  DesignerModel m;
  m.fit(ratings_of(
      16, [](int) { return 0.5f; }, [](int i) { return static_cast<float>(2 + i % 5); }));
  EXPECT_LT(m.predict(std::vector<float>{0.2f, 0.05f}, 0.5f).sd, m.predict(std::vector<float>{5.0f, 5.0f}, 0.5f).sd);
}

}  // namespace
}  // namespace mien::evolver
