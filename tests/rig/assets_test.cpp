// assets_test.cpp — real rigs nobody here wrote (../shared/assets, see each SOURCE.txt):
// the Khronos morph samples, the ICT-FaceKit head (57 targets as sparse accessors), Face
// Cap decoded (52 ARKit targets, dequantised by node transforms) and the original Face
// Cap, which needs EXT_meshopt_compression and must be refused. Skips when absent.
#include <filesystem>

#include <gtest/gtest.h>

#include "mien/rig/gltf.hpp"
#include "mien/rig/render.hpp"
#include "mien/rig_map.hpp"
#include "rig_test_util.hpp"

namespace mien::rig {
namespace {

const std::filesystem::path kAssets = std::filesystem::path(MIEN_SHARED_DIR) / "assets";

#define REQUIRE_ASSET(rel)                                                             \
  if (!std::filesystem::exists(kAssets / (rel))) GTEST_SKIP() << "no " << (kAssets / (rel)) \
                                                               << " (../shared absent)"

glm::vec3 extent(const Rig& r) {
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (const auto& p : r.positions) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  return hi - lo;
}

float coverage(const Image& img, glm::vec3 bg) {
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const auto* p = img.at(x, y);
      if (std::abs(p[0] - bg.r * 255) > 8 || std::abs(p[1] - bg.g * 255) > 8 || std::abs(p[2] - bg.b * 255) > 8) ++n;
    }
  return float(n) / float(img.width * img.height);
}

struct Sample {
  const char* path;
  std::size_t vertices;
  std::size_t targets;
};

TEST(Assets, KhronosMorphSamplesLoad) {
  REQUIRE_ASSET("SimpleMorph/SimpleMorph.gltf");
  const Sample samples[] = {
      {"AnimatedMorphCube/AnimatedMorphCube.gltf", 24, 2},
      {"AnimatedMorphSphere/AnimatedMorphSphere.gltf", 1876, 2},
      {"MorphPrimitivesTest/MorphPrimitivesTest.gltf", 30, 1},
      {"MorphStressTest/MorphStressTest.gltf", 24 + 1504, 8},
      {"SimpleMorph/SimpleMorph.gltf", 3, 2},
  };
  for (const auto& s : samples) {
    SCOPED_TRACE(s.path);
    const Rig r = load_gltf(kAssets / s.path);
    EXPECT_EQ(r.vertex_count(), s.vertices);
    ASSERT_EQ(r.targets.size(), s.targets);
    for (const auto& t : r.targets) EXPECT_FALSE(t.indices.empty()) << t.name;
    EXPECT_NO_THROW(check_rig(r, s.path));
  }
  const Rig stress = load_gltf(kAssets / "MorphStressTest/MorphStressTest.gltf");
  EXPECT_EQ(stress.targets[0].name, "Key 1");
  EXPECT_EQ(stress.targets[7].name, "Key 8");
  const Rig simple = load_gltf(kAssets / "SimpleMorph/SimpleMorph.gltf");
  EXPECT_EQ(simple.targets[0].name, "target0");
}

TEST(Assets, IctFaceKitSparseTargetsAreExpanded) {
  REQUIRE_ASSET("ict-facekit/ict_facekit_expressions.glb");
  const Rig r = load_gltf(kAssets / "ict-facekit/ict_facekit_expressions.glb");
  EXPECT_EQ(r.vertex_count(), 26719u);
  ASSERT_EQ(r.targets.size(), 57u);
  EXPECT_EQ(r.targets[0].name, "PupilDilate_L");
  EXPECT_GE(r.target_index("browDown_L"), 0);
  EXPECT_GE(r.target_index("jawOpen"), 0);
  // PupilDilate_L is stored as 840 sparse entries; the rig keeps the ones that move.
  EXPECT_GT(r.targets[0].indices.size(), 100u);
  EXPECT_LE(r.targets[0].indices.size(), 840u);
  // the node's 0.01 scale is applied: a head about 25 cm wide in metres, not centimetres
  const glm::vec3 e = extent(r);
  EXPECT_NEAR(e.x, 0.248f, 0.01f);
  const auto& jaw = r.targets[static_cast<std::size_t>(r.target_index("jawOpen"))];
  float drop = 0;
  for (const auto& d : jaw.position_deltas) drop = std::min(drop, d.y);
  EXPECT_LT(drop, -0.005f) << "jawOpen moves the chin down by centimetres";
  // its ARKit-style names are usable through the runtime's RigMap
  const auto names = r.target_names();
  std::vector<std::string_view> targets(names.begin(), names.end());
  const std::string_view controls[] = {"AU26", "AU4"};
  auto map = RigMap::build(controls, targets);
  ASSERT_TRUE(map.ok()) << map.error().what();
  EXPECT_TRUE(map->unmapped_controls().empty());
}

TEST(Assets, FaceCapDecodedAppliesNodeTransforms) {
  REQUIRE_ASSET("facecap/facecap_decoded.glb");
  const Rig r = load_gltf(kAssets / "facecap/facecap_decoded.glb");
  ASSERT_EQ(r.targets.size(), 52u);
  EXPECT_EQ(r.targets[0].name, "browInnerUp");
  EXPECT_EQ(r.vertex_count(), 530u + 530u + 2694u + 614u);
  // raw positions are quantised integers (x from 712 to 10474 in the head mesh); the
  // node chain Empty(10) * grp_scale(0.01) * mesh node(0.00194938) dequantises them
  const glm::vec3 e = extent(r);
  EXPECT_NEAR(e.x, (10474 - 712) * 10 * 0.01 * 0.00194938469, 0.03);
  EXPECT_GT(e.y, 0.5f * e.x);
  EXPECT_LT(e.y, 2.0f * e.x);
  RenderOptions o;
  o.width = o.height = 96;
  EXPECT_GT(coverage(render(r, {}, o), o.background), 0.15f) << "the camera frames the head";
}

TEST(Assets, FaceCapWithMeshoptIsRefusedClearly) {
  REQUIRE_ASSET("facecap/facecap.glb");
  try {
    (void)load_gltf(kAssets / "facecap/facecap.glb");
    FAIL() << "facecap.glb needs EXT_meshopt_compression and must be refused";
  } catch (const RigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("unsupported required extension"), std::string::npos) << m;
    EXPECT_NE(m.find("EXT_meshopt_compression"), std::string::npos) << m;
    EXPECT_NE(m.find("facecap.glb"), std::string::npos) << m;
  }
}

TEST(Assets, IctHeadRendersFramed) {
  REQUIRE_ASSET("ict-facekit/ict_facekit_expressions.glb");
  const Rig r = load_gltf(kAssets / "ict-facekit/ict_facekit_expressions.glb");
  RenderOptions o;
  o.width = o.height = 96;
  std::vector<float> w(r.targets.size(), 0.0f);
  w[static_cast<std::size_t>(r.target_index("jawOpen"))] = 1.0f;
  const float c = coverage(render(r, w, o), o.background);
  EXPECT_GT(c, 0.2f);
  EXPECT_LT(c, 0.95f);
}

}  // namespace
}  // namespace mien::rig
