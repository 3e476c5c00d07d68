// gltf_test.cpp — the .glb writer and the loader agree: a rig written and read back has
// the same vertices, colours, target names (mesh.extras.targetNames) and deltas.
#include <gtest/gtest.h>

#include "mien/rig/gltf.hpp"
#include "mien/rig/head.hpp"
#include "rig_test_util.hpp"

namespace mien::rig {
namespace {

TEST(Gltf, DefaultHeadRoundTrips) {
  const Rig& h = default_rig();
  const test::TempDir dir("roundtrip");
  write_glb(h, dir / "head.glb");
  const Rig r = load_gltf(dir / "head.glb");
  ASSERT_EQ(r.vertex_count(), h.vertex_count());
  EXPECT_EQ(r.triangles, h.triangles);
  EXPECT_EQ(r.target_names(), h.target_names());
  for (std::size_t i = 0; i < h.vertex_count(); ++i) {
    ASSERT_NEAR(glm::length(r.positions[i] - h.positions[i]), 0.0f, 1e-7f);
    ASSERT_NEAR(glm::length(r.colors[i] - h.colors[i]), 0.0f, 1e-6f);
    ASSERT_NEAR(glm::length(r.normals[i] - h.normals[i]), 0.0f, 1e-5f);
  }
  for (std::size_t k = 0; k < h.targets.size(); ++k) {
    const auto a = test::dense_deltas(h, h.targets[k]), b = test::dense_deltas(r, r.targets[k]);
    for (std::size_t i = 0; i < a.size(); ++i) ASSERT_NEAR(glm::length(a[i] - b[i]), 0.0f, 1e-7f) << h.targets[k].name;
    EXPECT_FALSE(r.targets[k].normal_deltas.empty());
  }
}

TEST(Gltf, WrittenTargetsAreSparseAccessorsWithNames) {
  const auto g = test::split_glb(glb_bytes(default_rig()));
  const auto& mesh = g.json["meshes"][0];
  ASSERT_EQ(mesh["extras"]["targetNames"].size(), 43u);
  EXPECT_EQ(mesh["extras"]["targetNames"][9], "AU12");
  const auto& t0 = mesh["primitives"][0]["targets"][0];
  const auto& acc = g.json["accessors"][t0["POSITION"].get<int>()];
  EXPECT_FALSE(acc.contains("bufferView"));
  EXPECT_GT(acc["sparse"]["count"].get<int>(), 0);
  EXPECT_LT(acc["sparse"]["count"].get<int>(), acc["count"].get<int>());
}

TEST(Gltf, AsciiGltfWithExternalBufferLoads) {
  // The same head as .gltf + .bin (the layout most exporters use).
  auto g = test::split_glb(glb_bytes(default_rig()));
  const test::TempDir dir("ascii");
  g.json["buffers"][0]["uri"] = "head.bin";
  test::write_bytes(dir / "head.bin", g.bin);
  const std::string js = g.json.dump();
  test::write_bytes(dir / "head.gltf", std::vector<std::uint8_t>(js.begin(), js.end()));
  const Rig r = load_gltf(dir / "head.gltf");
  EXPECT_EQ(r.vertex_count(), default_rig().vertex_count());
  EXPECT_EQ(r.target_names(), default_rig().target_names());
}

}  // namespace
}  // namespace mien::rig
