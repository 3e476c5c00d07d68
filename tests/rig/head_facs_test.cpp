// head_facs_test.cpp — the default head against the appearance changes of the FACS
// manual (Ekman, Friesen & Hager 2002), measured in the mesh: each test poses one
// target at weight 1 (neutral + its deltas) and measures landmarks found by colour,
// by position or by the eyeballs' own target (AU61 moves exactly the eyeball vertices).
// Thresholds are stated next to each check; they sit below the values the head gives
// (printed on failure) with a margin, so that retouching a shape does not trip them
// but losing the appearance change does.
#include <algorithm>
#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "mien/rig/head.hpp"
#include "rig_test_util.hpp"

namespace mien::rig {
namespace {

using test::select;

const Rig& head() { return default_rig(); }

// Positions with one target at weight 1 ("" = neutral).
std::vector<glm::vec3> posed(const std::string& name) {
  std::vector<glm::vec3> p = head().positions;
  if (name.empty()) return p;
  const auto& t = test::target(head(), name);
  for (std::size_t i = 0; i < t.indices.size(); ++i) p[t.indices[i]] += t.position_deltas[i];
  return p;
}

bool is_lip(glm::vec3 c) { return c.r > 0.55f && c.g < 0.40f && c.b < 0.40f; }

// ---- eyes ------------------------------------------------------------------------------

struct Eye {
  glm::vec3 centre;  // eyeball centre (neutral)
  float iris_top;    // highest iris vertex (neutral)
};

const std::set<std::uint32_t>& eyeball_vertices() {
  static const std::set<std::uint32_t> s = [] {
    const auto& t = test::target(head(), "AU61");
    return std::set<std::uint32_t>(t.indices.begin(), t.indices.end());
  }();
  return s;
}

Eye left_eye() {
  glm::vec3 lo(1e9f), hi(-1e9f);
  float iris_top = -1e9f;
  for (auto i : eyeball_vertices()) {
    const glm::vec3 p = head().positions[i];
    if (p.x <= 0) continue;
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
    if (head().colors[i].r < 0.62f) iris_top = std::max(iris_top, p.y);  // iris and pupil
  }
  return {0.5f * (lo + hi), iris_top};
}

// Upper and lower lid margins at the pupil of the left eye: the lowest skin vertex above
// the eyeball centre and the highest below it, in front of the eyeball, within 1.5 mm of
// the pupil's x (nothing but eyeball shows in between).
struct Lids {
  float upper, lower;
  float opening() const { return upper - lower; }
};

Lids lids_at_pupil(const std::vector<glm::vec3>& p) {
  const Eye e = left_eye();
  Lids l{1e9f, -1e9f};
  for (std::uint32_t i = 0; i < p.size(); ++i) {
    if (eyeball_vertices().count(i)) continue;
    if (std::abs(p[i].x - e.centre.x) > 0.0015f || p[i].z < e.centre.z) continue;
    if (std::abs(p[i].y - e.centre.y) > 0.03f) continue;
    if (p[i].y > e.centre.y) l.upper = std::min(l.upper, p[i].y);
    else l.lower = std::max(l.lower, p[i].y);
  }
  return l;
}

TEST(DefaultHeadFacs, NeutralUpperLidCoversTheTopOfTheIris) {
  // FACS: sclera above the iris is the sign of AU5; at rest the upper lid covers the top of
  // the iris. Threshold: the margin at least 0.5 mm below the iris top, and the pupil
  // (2.4 mm radius) left clear.
  const Eye e = left_eye();
  const Lids l = lids_at_pupil(posed(""));
  EXPECT_LT(l.upper, e.iris_top - 0.0005f) << "upper lid " << l.upper << ", iris top " << e.iris_top;
  EXPECT_GT(l.upper, e.centre.y + 0.0026f) << "the pupil is covered";
  EXPECT_LT(l.lower, e.centre.y - 0.0026f) << "the pupil is covered from below";
}

TEST(DefaultHeadFacs, AU5ShowsScleraAboveTheIris) {
  // Threshold: the raised upper lid at least 1.5 mm above the iris top.
  const Eye e = left_eye();
  const Lids l = lids_at_pupil(posed("AU5"));
  EXPECT_GT(l.upper, e.iris_top + 0.0015f) << "upper lid " << l.upper << ", iris top " << e.iris_top;
}

TEST(DefaultHeadFacs, AU6NarrowsTheEyeFromBelow) {
  // FACS: AU6 pushes the skin around the eye towards it, raising and bagging the lower
  // lid and narrowing the eye opening. Thresholds: the opening at the pupil at least 20 %
  // smaller, the lower lid raised at least 1.5 mm.
  const Lids n = lids_at_pupil(posed("")), a = lids_at_pupil(posed("AU6"));
  EXPECT_LT(a.opening(), 0.80f * n.opening()) << "neutral " << n.opening() << ", AU6 " << a.opening();
  EXPECT_GT(a.lower - n.lower, 0.0015f);
}

TEST(DefaultHeadFacs, AU6BulgesTheLowerLidAndRaisesTheCheek) {
  // Thresholds: the skin 5-9 mm under the eyeball centre at the pupil comes forward at
  // least 0.8 mm; the infraorbital cheek (|x| 28-42 mm, 15-30 mm under the eye) rises at least 4 mm.
  const Eye e = left_eye();
  const auto n = posed(""), a = posed("AU6");
  const auto bag = select(head(), [&](glm::vec3 p, glm::vec3) {
    return std::abs(p.x - e.centre.x) < 0.004f && p.y < e.centre.y - 0.005f && p.y > e.centre.y - 0.009f &&
           p.z > e.centre.z;
  });
  ASSERT_FALSE(bag.empty());
  float dz = 0;
  for (auto i : bag) dz += a[i].z - n[i].z;
  EXPECT_GT(dz / float(bag.size()), 0.0008f) << dz / float(bag.size());
  const auto cheek = select(head(), [](glm::vec3 p, glm::vec3) {
    return p.x > 0.028f && p.x < 0.042f && p.y < -0.015f && p.y > -0.030f && p.z > 0.05f;
  });
  ASSERT_FALSE(cheek.empty());
  EXPECT_GT(test::mean_motion(head(), "AU6", cheek).y, 0.004f);
}

TEST(DefaultHeadFacs, AU7RaisesAndTightensTheLowerLid) {
  // FACS: AU7 raises the lower lid and narrows the eye. Thresholds: the lower lid at the
  // pupil raised at least 2 mm, the opening at least 25 % smaller.
  const Lids n = lids_at_pupil(posed("")), a = lids_at_pupil(posed("AU7"));
  EXPECT_GT(a.lower - n.lower, 0.002f) << "neutral " << n.lower << ", AU7 " << a.lower;
  EXPECT_LT(a.opening(), 0.75f * n.opening()) << "neutral " << n.opening() << ", AU7 " << a.opening();
}

// ---- brows -----------------------------------------------------------------------------

TEST(DefaultHeadFacs, AU4LowersAndDrawsTogetherTheInnerBrowsAndBunchesTheGlabella) {
  // FACS: AU4 lowers the brows, draws them together and makes vertical furrows between them.
  // Thresholds: the inner brows (brow colour, |x| 8-20 mm) down at least 4 mm and in at
  // least 1.5 mm; the furrow at |x| 4-6.5 mm sinks at least 1 mm relative to the midline.
  for (int side : {+1, -1}) {
    const auto inner = select(head(), [&](glm::vec3 p, glm::vec3 c) {
      return c.r < 0.25f && p.y > 0.008f && p.y < 0.04f && p.z > 0.05f && p.x * float(side) > 0.008f &&
             p.x * float(side) < 0.020f;
    });
    ASSERT_FALSE(inner.empty());
    const glm::vec3 m = test::mean_motion(head(), "AU4", inner);
    EXPECT_LT(m.y, -0.004f) << "down";
    EXPECT_LT(m.x * float(side), -0.0015f) << "towards the midline";
  }
  const auto n = posed(""), a = posed("AU4");
  auto mean_dz = [&](float ax0, float ax1) {
    float s = 0;
    int k = 0;
    for (std::uint32_t i = 0; i < n.size(); ++i)
      if (std::abs(n[i].x) >= ax0 && std::abs(n[i].x) <= ax1 && n[i].y > 0.014f && n[i].y < 0.024f && n[i].z > 0.08f) {
        s += a[i].z - n[i].z;
        ++k;
      }
    return k ? s / float(k) : 0.0f;
  };
  EXPECT_GT(mean_dz(0.0f, 0.001f) - mean_dz(0.004f, 0.0065f), 0.001f);
}

// ---- nose ------------------------------------------------------------------------------

// Sum of |second differences| of z down the midline of the nose root and bridge: a
// measure of the wrinkles across it.
float midline_roughness(const std::vector<glm::vec3>& p) {
  std::vector<std::pair<float, float>> yz;
  for (std::uint32_t i = 0; i < p.size(); ++i) {
    const glm::vec3 q = head().positions[i];
    if (std::abs(q.x) < 0.0005f && q.y > -0.014f && q.y < 0.010f && q.z > 0.08f) yz.emplace_back(p[i].y, p[i].z);
  }
  std::sort(yz.begin(), yz.end());
  float r = 0;
  for (std::size_t k = 1; k + 1 < yz.size(); ++k) r += std::abs(yz[k + 1].second - 2 * yz[k].second + yz[k - 1].second);
  return r;
}

TEST(DefaultHeadFacs, AU9WrinklesTheNoseAndRaisesItsSidesAndTheUpperLip) {
  // FACS: AU9 pulls the skin along the sides of the nose up, wrinkles the root, raises the
  // upper lip. Thresholds: nose-side vertices (|x| 6-16 mm, 20-35 mm under the eyes) up at
  // least 3 mm; wrinkle measure across the root at least 2 mm more than neutral; upper-lip
  // centre (lip colour, |x| < 3 mm) up at least 4 mm.
  const auto side = select(head(), [](glm::vec3 p, glm::vec3) {
    return std::abs(p.x) > 0.006f && std::abs(p.x) < 0.016f && p.y < -0.020f && p.y > -0.035f && p.z > 0.07f;
  });
  ASSERT_FALSE(side.empty());
  EXPECT_GT(test::mean_motion(head(), "AU9", side).y, 0.003f);
  const float r0 = midline_roughness(posed("")), r9 = midline_roughness(posed("AU9"));
  EXPECT_GT(r9, r0 + 0.002f) << "neutral " << r0 << ", AU9 " << r9;
  const auto upper_lip = test::select_skin(head(), [](glm::vec3 p, glm::vec3 c) {
    return is_lip(c) && std::abs(p.x) < 0.003f && p.y > -0.076f;
  });
  ASSERT_FALSE(upper_lip.empty());
  EXPECT_GT(test::mean_motion(head(), "AU9", upper_lip).y, 0.004f);
}

TEST(DefaultHeadFacs, AU10RaisesTheUpperLipNotTheLower) {
  // Thresholds: upper-lip centre up at least 5 mm, lower-lip centre less than 1 mm.
  const auto upper_lip = test::select_skin(head(), [](glm::vec3 p, glm::vec3 c) {
    return is_lip(c) && std::abs(p.x) < 0.003f && p.y > -0.076f;
  });
  const auto lower_lip = test::select_skin(head(), [](glm::vec3 p, glm::vec3 c) {
    return is_lip(c) && std::abs(p.x) < 0.003f && p.y < -0.0765f;
  });
  ASSERT_FALSE(upper_lip.empty());
  ASSERT_FALSE(lower_lip.empty());
  EXPECT_GT(test::mean_motion(head(), "AU10", upper_lip).y, 0.005f);
  EXPECT_LT(std::abs(test::mean_motion(head(), "AU10", lower_lip).y), 0.001f);
}

// ---- nasolabial fold (the same line as in head.cpp) --------------------------------------

struct Fold {
  float s, u;
};
Fold nasolabial(float ax, float y) {
  const float ax0 = 0.0165f, y0 = -0.037f, ax1 = 0.0330f, y1 = -0.083f;
  const float len = std::hypot(ax1 - ax0, y1 - y0), dx = (ax1 - ax0) / len, dy = (y1 - y0) / len;
  const float rx = ax - ax0, ry = y - y0;
  return {rx * -dy + ry * dx, (rx * dx + ry * dy) / len};
}

// Depth of the nasolabial fold: mean z of the cheek 4-8 mm lateral of the line minus mean
// z on the line (|s| < 1 mm), over the middle of its length, in pose `p`.
float fold_depth(const std::vector<glm::vec3>& p) {
  float line = 0, cheek = 0;
  int nl = 0, nc = 0;
  for (std::uint32_t i = 0; i < p.size(); ++i) {
    const glm::vec3 q = head().positions[i];
    if (q.z < 0.05f || q.x <= 0 || !test::is_skin(head(), i)) continue;
    const Fold f = nasolabial(q.x, q.y);
    if (f.u < 0.3f || f.u > 0.8f) continue;
    if (std::abs(f.s) < 0.001f) line += p[i].z, ++nl;
    if (f.s > 0.004f && f.s < 0.008f) cheek += p[i].z, ++nc;
  }
  return (nl && nc) ? cheek / float(nc) - line / float(nl) : 0.0f;
}

// ---- mouth -----------------------------------------------------------------------------

std::vector<std::uint32_t> lip_corner(int side) {
  float extreme = 0;
  for (auto i : test::select_skin(head(), [](glm::vec3, glm::vec3 c) { return is_lip(c); }))
    extreme = std::max(extreme, head().positions[i].x * float(side));
  return test::select_skin(head(), [&](glm::vec3 p, glm::vec3 c) { return is_lip(c) && p.x * float(side) > extreme - 0.002f; });
}

float mouth_width() {
  float lo = 0, hi = 0;
  for (auto i : test::select_skin(head(), [](glm::vec3, glm::vec3 c) { return is_lip(c); })) {
    lo = std::min(lo, head().positions[i].x);
    hi = std::max(hi, head().positions[i].x);
  }
  return hi - lo;
}

TEST(DefaultHeadFacs, AU12PullsTheCornersUpAndOutAndDeepensTheNasolabialFold) {
  // FACS: AU12 pulls the lip corners up and back obliquely and deepens the nasolabial
  // furrow. Thresholds: each corner up at least 18 % of the mouth width and out at least
  // 10 % (so the corner-to-corner distance grows by at least 20 %); the fold at least
  // 1.5 mm deeper than neutral.
  const float w = mouth_width();
  ASSERT_GT(w, 0.03f);
  for (int side : {+1, -1}) {
    const glm::vec3 m = test::mean_motion(head(), "AU12", lip_corner(side));
    EXPECT_GT(m.y, 0.18f * w) << "up " << m.y / w;
    EXPECT_GT(m.x * float(side), 0.10f * w) << "out " << m.x * float(side) / w;
    EXPECT_LT(m.z, -0.002f) << "back";
  }
  const float d0 = fold_depth(posed("")), d12 = fold_depth(posed("AU12"));
  EXPECT_GT(d12, d0 + 0.0015f) << "neutral " << d0 << ", AU12 " << d12;
}

TEST(DefaultHeadFacs, AU9AndAU10DeepenTheUpperNasolabialFold) {
  // Threshold: the fold at least 0.5 mm deeper than neutral (measured over the middle of
  // its length; AU9 and AU10 crease mostly its upper half).
  const float d0 = fold_depth(posed(""));
  EXPECT_GT(fold_depth(posed("AU9")), d0 + 0.0005f);
  EXPECT_GT(fold_depth(posed("AU10")), d0 + 0.0005f);
}

// Vertical extent of the red of the lips at the centre (|x| < 4 mm) in pose `p`.
float red_height(const std::vector<glm::vec3>& p) {
  float lo = 1e9f, hi = -1e9f;
  for (auto i : test::select_skin(head(), [](glm::vec3 q, glm::vec3 c) { return is_lip(c) && std::abs(q.x) < 0.004f && q.z > 0.05f; })) {
    lo = std::min(lo, p[i].y);
    hi = std::max(hi, p[i].y);
  }
  return hi - lo;
}

TEST(DefaultHeadFacs, AU23AndAU24NarrowTheRedOfTheLips) {
  // FACS: AU23 tightens and narrows the red of the lips; AU24 presses the lips together,
  // narrowing the red. Thresholds: the red's vertical extent at the centre at least 40 %
  // smaller with AU23, at least 28 % smaller with AU24; AU24 presses the lips back at least
  // 1 mm at the mouth line; AU23 narrows the mouth by at least 4 % of its width.
  const float h0 = red_height(posed("")), h23 = red_height(posed("AU23")), h24 = red_height(posed("AU24"));
  ASSERT_GT(h0, 0.008f);
  EXPECT_LT(h23, 0.60f * h0) << "neutral " << h0 << ", AU23 " << h23;
  EXPECT_LT(h24, 0.72f * h0) << "neutral " << h0 << ", AU24 " << h24;
  const auto line = test::select_skin(head(), [](glm::vec3 p, glm::vec3 c) {
    return is_lip(c) && std::abs(p.x) < 0.008f && std::abs(p.y + 0.076f) < 0.0025f;
  });
  ASSERT_FALSE(line.empty());
  EXPECT_LT(test::mean_motion(head(), "AU24", line).z, -0.001f);
  const float w = mouth_width();
  const float in = test::mean_motion(head(), "AU23", lip_corner(+1)).x - test::mean_motion(head(), "AU23", lip_corner(-1)).x;
  EXPECT_LT(in, -0.04f * w) << "corner-to-corner change " << in / w;
}

}  // namespace
}  // namespace mien::rig
