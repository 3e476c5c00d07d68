// visible_test.cpp — what a viewer sees differ between two faces (apex.hpp,
// VisibleMeasure): landmarks are found from the rig's own targets, motion towards the
// camera does not count, distances are in face heights, and on the default head every
// AU an emotion's signature needs shows at its landmarks and every credible face is
// visibly not neutral; the `mien` strategy's eight shown are
// pairwise visibly different by it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "mien/evolver/apex.hpp"
#include "mien/evolver/controls.hpp"
#include "mien/evolver/credible_faces.hpp"
#include "mien/evolver/signature.hpp"
#include "mien/facs.hpp"
#include "mien/rig/head.hpp"
#include "mien/rig/rig.hpp"

using namespace mien;
using namespace mien::evolver;

namespace {

// A rig of four vertices: AU1 lifts vertex 0 (top) by 1 cm, AU12 pulls vertex 3 (bottom
// right) 5 mm sideways, AU9 pushes vertex 1 towards the camera only.
rig::Rig little_rig() {
  rig::Rig r;
  r.positions = {{0.02f, 0.05f, 0}, {0.0f, 0.0f, 0.02f}, {-0.02f, -0.05f, 0}, {0.02f, -0.05f, 0}};
  r.normals.assign(4, {0, 0, 1});
  r.colors.assign(4, {0.8f, 0.6f, 0.5f});
  r.triangles = {0, 1, 2, 1, 3, 2};
  r.targets.push_back({"AU1", {0}, {{0, 0.01f, 0}}, {}});
  r.targets.push_back({"AU9", {1}, {{0, 0, 0.01f}}, {}});
  r.targets.push_back({"AU12", {3}, {{0.005f, 0, 0}}, {}});
  return r;
}

}  // namespace

TEST(VisibleMeasure, LandmarksComeFromTheRigsTargetsAndDistanceIsInFaceHeights) {
  const std::vector<std::string> controls{"AU1", "AU9", "AU12"};
  const VisibleMeasure m(controls, little_rig());
  ASSERT_EQ(m.landmarks().size(), 2u) << "AU1's and AU12's vertices; AU9 moves nothing in the image plane";
  EXPECT_EQ(m.landmarks()[0].vertex, 0u);
  EXPECT_EQ(m.landmarks()[1].vertex, 3u);
  EXPECT_NEAR(m.face_height(), 0.10, 1e-6) << "the landmarks' vertical extent";
  const std::vector<float> rest{0, 0, 0}, brow{1, 0, 0}, half_smile{0, 0, 0.5f}, nose{0, 1, 0};
  EXPECT_NEAR(m.distance(rest, brow), 0.1, 1e-6) << "1 cm on a 10 cm face";
  EXPECT_NEAR(m.distance(rest, half_smile), 0.025, 1e-6);
  EXPECT_NEAR(m.distance(brow, half_smile), std::hypot(0.1, 0.025), 1e-6) << "every landmark counts";
  EXPECT_EQ(m.distance(rest, nose), 0.0) << "motion towards the camera is not seen from the front";
  EXPECT_NEAR(m.min_pairwise({rest, brow, half_smile}), 0.025, 1e-6);
  // The same over a subset of controls.
  const std::vector<int> cols{2};
  const std::vector<float> only{0.5f};
  EXPECT_EQ(VisibleMeasure::between(m.project(only, cols), m.project(half_smile)), 0.0);
}

TEST(VisibleMeasure, OnTheDefaultHeadEveryAuShowsAtItsLandmarks) {
  const auto& controls = default_controls();
  const VisibleMeasure& m = visible_measure(controls);
  EXPECT_EQ(&m, &visible_measure(controls)) << "built once per control list";
  // Brows to chin of an adult face: about 10-16 cm (the default head is life-sized).
  EXPECT_GT(m.face_height(), 0.08);
  EXPECT_LT(m.face_height(), 0.20);
  std::printf("default head: %zu landmarks, face height %.1f mm\n", m.landmarks().size(), m.face_height() * 1000);
  std::vector<int> signature_aus;
  for (const auto& clause : signature_table())
    signature_aus.insert(signature_aus.end(), clause.any_of.begin(), clause.any_of.end());
  // Calibration figures (docs/evolver.md, "Visibly different faces"): each AU alone at
  // 0.25 (the former AU-space threshold) and at 1, as a share of the face height.
  for (std::size_t c = 0; c < controls.size(); ++c) {
    if (facs::parse_composite(controls[c])) continue;
    std::vector<float> a(controls.size(), 0.0f), quarter = a, full = a;
    quarter[c] = 0.25f;
    full[c] = 1.0f;
    const double q = m.distance(a, quarter), f = m.distance(a, full);
    std::printf("  %-5s at 0.25: %6.2f%%   at 1: %6.2f%% of the face height\n", controls[c].c_str(), q * 100, f * 100);
    const auto au = facs::parse_au(controls[c]);
    if (au && std::find(signature_aus.begin(), signature_aus.end(), *au) != signature_aus.end()) {
      EXPECT_GT(f, kDistinctVisible) << controls[c] << ", an AU some emotion needs, must be visible at full strength";
    }
  }
}

TEST(VisibleMeasure, EachEmotionsCredibleFacesAreVisiblyDifferentFromNeutral) {
  const auto& controls = default_controls();
  const VisibleMeasure& m = visible_measure(controls);
  const std::vector<float> rest(controls.size(), 0.0f);
  for (Emotion e : kBasicEmotions)
    for (const auto* f : credible_faces(e)) {
      const auto w = to_weights(*f, controls);
      EXPECT_GE(m.distance(rest, w), kDistinctVisible) << name_of(e) << " " << f->name;
    }
}
