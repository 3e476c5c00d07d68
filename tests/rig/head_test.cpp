// head_test.cpp — the default FACS head (tools/rig/src/head.cpp): the 43 controls in
// order, enough geometry, deterministic output, composites equal to the sum of their
// AUs, and each AU moving the right region the way FACS describes it.
#include <cmath>

#include <gtest/gtest.h>

#include "mien/facs.hpp"
#include "mien/rig/gltf.hpp"
#include "mien/rig/head.hpp"
#include "rig_test_util.hpp"

namespace mien::rig {
namespace {

using test::mean_motion;
using test::select;

const Rig& head() { return default_rig(); }

bool is_lip(glm::vec3 c) { return c.r > 0.55f && c.g < 0.40f && c.b < 0.40f; }

std::vector<std::uint32_t> lip_corner(int side) {
  float extreme = 0;
  for (auto i : test::select_skin(head(), [](glm::vec3, glm::vec3 c) { return is_lip(c); }))
    extreme = std::max(extreme, head().positions[i].x * float(side));
  return test::select_skin(head(), [&](glm::vec3 p, glm::vec3 c) { return is_lip(c) && p.x * float(side) > extreme - 0.002f; });
}

std::vector<std::uint32_t> brows(float min_ax, float max_ax) {
  return select(head(), [=](glm::vec3 p, glm::vec3 c) {
    return c.r < 0.25f && p.y > 0.008f && p.y < 0.04f && p.z > 0.05f && std::abs(p.x) >= min_ax &&
           std::abs(p.x) <= max_ax;
  });
}

std::vector<std::uint32_t> pupils() {
  return select(head(), [](glm::vec3, glm::vec3 c) { return c.r < 0.05f && c.g < 0.05f && c.b < 0.05f; });
}

std::vector<std::uint32_t> upper_lash_line() {
  return select(head(), [](glm::vec3 p, glm::vec3 c) {
    return c.r < 0.2f && c.g > 0.04f && p.y > 0.001f && p.y < 0.008f && std::abs(p.x) > 0.022f &&
           std::abs(p.x) < 0.040f && p.z > 0.05f;
  });
}

TEST(DefaultHead, HasThe43DefaultControlsInOrder) {
  const auto names = head().target_names();
  ASSERT_EQ(names.size(), facs::kDefaultControlCount);
  for (std::size_t i = 0; i < names.size(); ++i) EXPECT_EQ(names[i], facs::kDefaultControls[i].code);
}

TEST(DefaultHead, HasEnoughConsistentGeometry) {
  EXPECT_GE(head().vertex_count(), 5000u);
  EXPECT_GE(head().triangles.size() / 3, 10000u);
  EXPECT_NO_THROW(check_rig(head(), "default head"));
  for (const auto& t : head().targets) EXPECT_FALSE(t.indices.empty()) << t.name << " moves nothing";
  // the parts a face needs: pupils, lips, brows
  EXPECT_GT(pupils().size(), 10u);
  EXPECT_GT(lip_corner(+1).size(), 0u);
  EXPECT_GT(brows(0.0f, 0.06f).size(), 50u);
}

TEST(DefaultHead, IsDeterministic) {
  EXPECT_EQ(glb_bytes(make_default_head()), glb_bytes(head()));
}

TEST(DefaultHead, CompositesEqualTheSumOfTheirAUs) {
  for (const auto& info : facs::kDefaultControls) {
    if (info.au != 0) continue;
    std::vector<glm::vec3> sum(head().vertex_count(), glm::vec3(0));
    for (int au : facs::composite_aus(info.composite)) {
      const auto d = test::dense_deltas(head(), test::target(head(), "AU" + std::to_string(au)));
      for (std::size_t i = 0; i < sum.size(); ++i) sum[i] += d[i];
    }
    const auto comp = test::dense_deltas(head(), test::target(head(), std::string(info.code)));
    float worst = 0;
    for (std::size_t i = 0; i < sum.size(); ++i) worst = std::max(worst, glm::length(sum[i] - comp[i]));
    EXPECT_LT(worst, 1e-6f) << info.code;
  }
}

TEST(DefaultHead, AU12PullsLipCornersUpAndBack) {
  for (int side : {+1, -1}) {
    const glm::vec3 m = mean_motion(head(), "AU12", lip_corner(side));
    EXPECT_GT(m.y, 0.004f) << "up";
    EXPECT_GT(m.x * float(side), 0.002f) << "outwards";
    EXPECT_LT(m.z, 0.0f) << "back";
  }
  const auto centre = test::select_skin(head(), [](glm::vec3 p, glm::vec3 c) { return is_lip(c) && std::abs(p.x) < 0.003f; });
  EXPECT_LT(std::abs(mean_motion(head(), "AU12", centre).y), 0.3f * mean_motion(head(), "AU12", lip_corner(1)).y);
}

TEST(DefaultHead, AU15PullsLipCornersDown) {
  for (int side : {+1, -1}) EXPECT_LT(mean_motion(head(), "AU15", lip_corner(side)).y, -0.004f);
}

TEST(DefaultHead, AU4LowersTheBrowsAndDrawsThemTogether) {
  for (int side : {+1, -1}) {
    const auto b = select(head(), [&](glm::vec3 p, glm::vec3 c) {
      return c.r < 0.25f && p.y > 0.008f && p.y < 0.04f && p.z > 0.05f && p.x * float(side) > 0.008f &&
             p.x * float(side) < 0.035f;
    });
    const glm::vec3 m = mean_motion(head(), "AU4", b);
    EXPECT_LT(m.y, -0.003f) << "down";
    EXPECT_LT(m.x * float(side), -0.001f) << "towards the midline";
  }
}

TEST(DefaultHead, AU1RaisesInnerBrowsAU2RaisesOuterBrows) {
  const auto inner = brows(0.0f, 0.02f), outer = brows(0.045f, 0.07f);
  ASSERT_FALSE(inner.empty());
  ASSERT_FALSE(outer.empty());
  const float a1_in = mean_motion(head(), "AU1", inner).y, a1_out = mean_motion(head(), "AU1", outer).y;
  const float a2_in = mean_motion(head(), "AU2", inner).y, a2_out = mean_motion(head(), "AU2", outer).y;
  EXPECT_GT(a1_in, 0.004f);
  EXPECT_GT(a1_in, 2 * a1_out);
  EXPECT_GT(a2_out, 0.004f);
  EXPECT_GT(a2_out, 2 * a2_in);
}

TEST(DefaultHead, AU26DropsTheJawAndLeavesTheCraniumAlone) {
  const auto chin = select(head(), [](glm::vec3 p, glm::vec3) {
    return std::abs(p.x) < 0.005f && p.y < -0.105f && p.y > -0.118f && p.z > 0.05f;
  });
  ASSERT_FALSE(chin.empty());
  EXPECT_LT(mean_motion(head(), "AU26", chin).y, -0.01f);
  const auto d = test::dense_deltas(head(), test::target(head(), "AU26"));
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (head().positions[i].y > 0.0f) {
      ASSERT_EQ(d[i], glm::vec3(0)) << "vertex " << i << " above the eyes moved";
    }
  }
}

TEST(DefaultHead, EyesTurnLeftRightUpDown) {
  const auto p = pupils();
  EXPECT_GT(mean_motion(head(), "AU61", p).x, 0.002f) << "AU61: towards the subject's left (+x)";
  EXPECT_LT(mean_motion(head(), "AU62", p).x, -0.002f);
  EXPECT_GT(mean_motion(head(), "AU63", p).y, 0.002f);
  EXPECT_LT(mean_motion(head(), "AU64", p).y, -0.002f);
}

TEST(DefaultHead, LidsCloseAndOpen) {
  const auto lash = upper_lash_line();
  ASSERT_GT(lash.size(), 10u);
  EXPECT_LT(mean_motion(head(), "AU43", lash).y, -0.004f) << "AU43 closes the eyes";
  EXPECT_GT(mean_motion(head(), "AU5", lash).y, 0.001f) << "AU5 raises the upper lid";
  EXPECT_LT(mean_motion(head(), "AU41", lash).y, -0.001f) << "AU41 droops it";
}

TEST(DefaultHead, AU6RaisesTheCheeks) {
  const auto cheeks = select(head(), [](glm::vec3 p, glm::vec3) {
    return std::abs(std::abs(p.x) - 0.034f) < 0.005f && std::abs(p.y + 0.022f) < 0.005f && p.z > 0.05f;
  });
  ASSERT_FALSE(cheeks.empty());
  EXPECT_GT(mean_motion(head(), "AU6", cheeks).y, 0.002f);
}

TEST(DefaultHead, UpperAndLowerFaceAUsStayInTheirRegion) {
  auto moved_outside = [&](const std::string& au, auto outside) {
    const auto d = test::dense_deltas(head(), test::target(head(), au));
    int n = 0;
    for (std::size_t i = 0; i < d.size(); ++i)
      if (outside(head().positions[i]) && d[i] != glm::vec3(0)) ++n;
    return n;
  };
  for (const char* au : {"AU1", "AU2", "AU4", "AU5", "AU41", "AU43"})
    EXPECT_EQ(moved_outside(au, [](glm::vec3 p) { return p.y < -0.03f; }), 0) << au << " moved the lower face";
  for (const char* au : {"AU12", "AU15", "AU16", "AU20", "AU23", "AU24", "AU25", "AU26"})
    EXPECT_EQ(moved_outside(au, [](glm::vec3 p) { return p.y > 0.012f; }), 0) << au << " moved the brows";
}

TEST(DefaultHead, AU51TurnsTheHeadLeft) {
  std::uint32_t tip = 0;
  for (std::uint32_t i = 0; i < head().vertex_count(); ++i)
    if (head().positions[i].z > head().positions[tip].z) tip = i;
  EXPECT_GT(mean_motion(head(), "AU51", {tip}).x, 0.01f);
  EXPECT_LT(mean_motion(head(), "AU52", {tip}).x, -0.01f);
}

// AU53/AU54 raise and lower the face (BML's NOD drives AU54), AU55/AU56 tilt the head
// towards the subject's left (+x) and right shoulder (BML's TILT): the crown moves
// sideways and the neck's base stays put.
TEST(DefaultHead, AU53ToAU56NodAndTiltTheHead) {
  const Rig& h = head();
  std::uint32_t tip = 0, crown = 0, base = 0;
  for (std::uint32_t i = 0; i < h.vertex_count(); ++i) {
    if (h.positions[i].z > h.positions[tip].z) tip = i;
    if (h.positions[i].y > h.positions[crown].y) crown = i;
    if (h.positions[i].y < h.positions[base].y) base = i;
  }
  EXPECT_GT(mean_motion(h, "AU53", {tip}).y, 0.01f) << "head up: the nose tip rises";
  EXPECT_LT(mean_motion(h, "AU54", {tip}).y, -0.01f) << "head down: the nose tip drops";
  EXPECT_GT(mean_motion(h, "AU55", {crown}).x, 0.02f) << "tilt left: the crown moves to the subject's left";
  EXPECT_LT(mean_motion(h, "AU56", {crown}).x, -0.02f) << "tilt right: the crown moves to the subject's right";
  for (const char* au : {"AU53", "AU54", "AU55", "AU56"})
    EXPECT_LT(glm::length(mean_motion(h, au, {base})), 1e-6f) << au << " moved the base of the neck";
}

}  // namespace
}  // namespace mien::rig
