// hostile_gltf_test.cpp — files made to hurt the loader (built here, a few KB each) are
// refused with one line, quickly and without taking the memory they ask for: JSON nested
// too deep, node graphs that are not trees, accessors far larger than their data, long
// names, URIs that leave the rig's folder; a fan across the head is refused by the renderer.
#include <cmath>
#include <cstring>
#include <string>

#include <gtest/gtest.h>

#include "mien/rig/gltf.hpp"
#include "mien/rig/head.hpp"
#include "mien/rig/render.hpp"
#include "rig_test_util.hpp"

namespace mien::rig {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Loads `path` expecting a one-line RigError naming the file and containing `needle`.
void expect_refused(const fs::path& path, const std::string& needle) {
  try {
    (void)load_gltf(path);
    ADD_FAILURE() << path << " loaded, expected a refusal containing '" << needle << "'";
  } catch (const RigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path.string()), std::string::npos) << "message does not name the file: " << m;
    EXPECT_NE(m.find(needle), std::string::npos) << "'" << needle << "' not in: " << m.substr(0, 500);
    EXPECT_EQ(m.find_first_of("\r\n"), std::string::npos) << "one line: " << m.substr(0, 500);
    EXPECT_LT(m.size(), 600u) << "a short line: " << m.substr(0, 500);
  }
}

std::vector<std::uint8_t> floats_bytes(const std::vector<float>& f) {
  std::vector<std::uint8_t> b(f.size() * 4);
  std::memcpy(b.data(), f.data(), b.size());
  return b;
}

// One triangle: POSITION in the binary chunk, one mesh, one node, one scene.
test::Glb triangle() {
  test::Glb g;
  g.bin = floats_bytes({0, 0, 0, 1, 0, 0, 0, 1, 0});
  g.json = json::parse(R"({
    "asset": {"version": "2.0"},
    "buffers": [{"byteLength": 36}],
    "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                   "min": [0, 0, 0], "max": [1, 1, 0]}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
    "nodes": [{"mesh": 0}],
    "scenes": [{"nodes": [0]}],
    "scene": 0})");
  return g;
}

// A .glb around JSON text as given (so nesting json's dump would recurse over is possible).
std::vector<std::uint8_t> glb_text(const std::string& js, const std::vector<std::uint8_t>& bin) {
  return test::join_glb_text(js, bin);
}

class HostileGltf : public ::testing::Test {
 protected:
  std::filesystem::path put(const std::string& name, const std::vector<std::uint8_t>& bytes) {
    test::write_bytes(dir_ / name, bytes);
    return dir_ / name;
  }
  std::filesystem::path put(const std::string& name, const test::Glb& g) { return put(name, test::join_glb(g)); }
  test::TempDir dir_{"hostile"};
};

TEST_F(HostileGltf, TheTriangleLoads) {
  const Rig r = load_gltf(put("tri.glb", triangle()));
  EXPECT_EQ(r.vertex_count(), 3u);
  EXPECT_EQ(r.triangles.size(), 3u);
}

// D1: tinygltf's JSON parser recurses per level; 100,000 levels overflowed the stack.
TEST_F(HostileGltf, JsonNestedDeeperThanTheLimitIsRefused) {
  const std::string js = triangle().json.dump();
  auto nested = [&](int levels) {  // the triangle with root extras nested `levels` deep
    return js.substr(0, js.size() - 1) + ",\"extras\":" + std::string(std::size_t(levels), '[') +
           std::string(std::size_t(levels), ']') + "}";
  };
  const auto bin = triangle().bin;
  expect_refused(put("deep.glb", glb_text(nested(100000), bin)), "nests deeper than 64 levels");
  // .gltf text too (the buffer as a data: URI is irrelevant: the scan comes first)
  const std::string text = nested(100000);
  expect_refused(put("deep.gltf", std::vector<std::uint8_t>(text.begin(), text.end())), "nests deeper than 64");
  // the limit is exact: the root object is level 1, so 63 levels of extras reach 64
  EXPECT_NO_THROW((void)load_gltf(put("d64.glb", glb_text(nested(gltf_limits::kJsonDepth - 1), bin))));
  expect_refused(put("d65.glb", glb_text(nested(gltf_limits::kJsonDepth), bin)), "nests deeper than 64");
  // brackets inside strings are text, not nesting
  auto g = triangle();
  g.json["meshes"][0]["name"] = std::string(1000, '[') + "\"{";
  EXPECT_NO_THROW((void)load_gltf(put("strings.glb", g)));
}

// D2: node i listing node i+1 twice, 40 deep: 2^40 paths for a walk without a visited set.
TEST_F(HostileGltf, ChildListedTwiceIsRefused) {
  auto g = triangle();
  g.json["nodes"] = json::array();
  for (int i = 0; i < 40; ++i) g.json["nodes"].push_back({{"children", {i + 1, i + 1}}});
  g.json["nodes"].push_back({{"mesh", 0}});
  expect_refused(put("dag.glb", g), "node 1 is listed twice among the children of node 0");
}

TEST_F(HostileGltf, NodeWithTwoParentsIsRefusedByName) {
  auto g = triangle();
  g.json["nodes"] = json::parse(R"([{"children": [1, 2]}, {"children": [3]}, {"children": [3]},
                                   {"name": "Head", "mesh": 0}])");
  expect_refused(put("two.glb", g), "node 3 \"Head\" has two parents (1 and 2); glTF nodes form disjoint trees");
  // a name is quoted by the one rule (issue 27 item 13): control bytes escaped, one line
  g.json["nodes"][3]["name"] = "He\nad\x1b[2J";
  expect_refused(put("two.glb", g), R"(node 3 "He\nad\x1b[2J" has two parents)");
}

TEST_F(HostileGltf, CyclesAreRefused) {
  auto g = triangle();
  g.json["nodes"][0]["children"] = {0};  // its own child: the mesh was loaded 257 times
  expect_refused(put("self.glb", g), "node 0 is its own child");
  // (issue 27 item 15) an index past int is refused as written, not wrapped to node 0
  auto w = triangle();
  w.json["nodes"] = json::parse(R"([{"mesh": 0, "children": [4294967296]}])");
  expect_refused(put("wrap.glb", w), "node 0: child node index 4294967296 out of range (1 nodes)");
  w.json["nodes"] = json::parse(R"([{"mesh": 0, "children": [-1]}])");
  expect_refused(put("neg.glb", w), "node 0: child node index -1 out of range (1 nodes)");
  auto h = triangle();
  h.json["nodes"] = json::parse(R"([{"mesh": 0}, {"children": [2]}, {"children": [3]}, {"children": [1]}])");
  expect_refused(put("ring.glb", h), "is its own ancestor");
  auto k = triangle();
  k.json["scenes"][0]["nodes"] = {0, 0};
  expect_refused(put("twice.glb", k), "node 0 is reached twice from the scene");
}

TEST_F(HostileGltf, DeepTreesLoadUpToTheDepthLimit) {
  auto chain = [&](int levels) {
    auto g = triangle();
    g.json["nodes"] = json::array();
    for (int i = 0; i < levels; ++i) g.json["nodes"].push_back({{"children", {i + 1}}});
    g.json["nodes"].push_back({{"mesh", 0}, {"translation", {0.0, 0.0, 1.0}}});
    return g;
  };
  const Rig r = load_gltf(put("chain.glb", chain(gltf_limits::kNodeDepth)));
  EXPECT_FLOAT_EQ(r.positions[0].z, 1.0f);
  expect_refused(put("deeper.glb", chain(gltf_limits::kNodeDepth + 1)), "deeper than 256 levels");
}

// D3: an accessor without a bufferView is zeros of any count: 2^27-1 cost ~8 GB.
TEST_F(HostileGltf, HugeZeroFilledAccessorIsRefusedBeforeAllocating) {
  auto g = triangle();
  g.json["accessors"][0].erase("bufferView");
  g.json["accessors"][0]["count"] = (1 << 27) - 1;
  expect_refused(put("zeros.glb", g), "would exceed 4194304 vertices");
  // buffer-backed: the count is checked against the view first
  auto h = triangle();
  h.json["accessors"][0]["count"] = 4000000;
  expect_refused(put("past.glb", h), "runs past the end of bufferView 0");
}

TEST_F(HostileGltf, ZeroFilledElementsHaveAPerFileBudget) {
  // POSITION and four targets, each 2^22 zeros: 5 * 2^22 > 2^24, refused before any is read
  auto g = triangle();
  const int n = 1 << 22;
  g.json["accessors"].push_back({{"componentType", 5126}, {"count", n}, {"type", "VEC3"}});
  g.json["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 1;
  for (int k = 0; k < 4; ++k) g.json["meshes"][0]["primitives"][0]["targets"].push_back({{"POSITION", 1}});
  expect_refused(put("budget.glb", g), "exceeds the budget of 16777216 zero-filled accessor elements");
}

TEST_F(HostileGltf, AccessorSharedByManyTargetsIsChargedPerUse) {
  // 2^16 real vertices, 2049 targets all naming the same accessor: 2050 x 2^16 x 12 bytes
  // decoded (1.5 GiB) > 512 MiB
  auto g = triangle();
  const std::size_t n = 1 << 16;
  g.bin = floats_bytes(std::vector<float>(3 * n, 0.0f));
  g.json["buffers"][0]["byteLength"] = g.bin.size();
  g.json["bufferViews"][0]["byteLength"] = g.bin.size();
  g.json["accessors"][0]["count"] = n;
  g.json["accessors"][0]["max"] = {0, 0, 0};
  for (int k = 0; k < 2049; ++k) g.json["meshes"][0]["primitives"][0]["targets"].push_back({{"POSITION", 0}});
  expect_refused(put("shared.glb", g), "past its budget of 512 MiB");
}

// hostile-2 item 6: a small file that decodes big. 31 targets share one normalised BYTE
// accessor of 2^22 vertices (12 MB of file, 1.5 GB as floats; it took 4.15 GB to load),
// over a zero-filled POSITION: refused on the decoded size before anything is read.
TEST_F(HostileGltf, ASmallFileThatDecodesBigIsRefusedOnTheDecodedSize) {
  auto g = triangle();
  const std::size_t n = std::size_t(1) << 22;
  g.bin.assign(3 * n, std::uint8_t{1});
  g.json["buffers"][0]["byteLength"] = g.bin.size();
  g.json["bufferViews"][0]["byteLength"] = g.bin.size();
  g.json["accessors"][0] = {{"bufferView", 0}, {"componentType", 5120}, {"normalized", true}, {"count", n}, {"type", "VEC3"}};
  g.json["accessors"].push_back({{"componentType", 5126}, {"count", n}, {"type", "VEC3"}, {"min", {0, 0, 0}}, {"max", {0, 0, 0}}});
  g.json["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 1;
  for (int k = 0; k < 31; ++k) g.json["meshes"][0]["primitives"][0]["targets"].push_back({{"POSITION", 0}});
  ASSERT_LT(g.bin.size(), std::size_t(13) << 20);
  expect_refused(put("decodes_big.glb", g), "past its budget of 512 MiB");
}

// fuzz_gltf's find (3.19 M executions on 1875fb2): tinygltf's error quotes the file's own
// text, here a data URI with a carriage return in it and 4 KB after, which reached the
// message whole. Now one printable line, cut short.
TEST_F(HostileGltf, ATinygltfErrorQuotingTheFilesTextIsOneShortLine) {
  const std::string js = R"({"asset": {"version": "2.0"}, "buffers": [{"byteLength": 36, "uri": )"
                         R"("data:text/plain;base64,data:application/octet-stream;base32,AA\rAA)" +
                         std::string(4096, 'A') + R"("}]})";
  expect_refused(put("cr_uri.gltf", std::vector<std::uint8_t>(js.begin(), js.end())), "tinygltf says");
}

// D5: the message of a sparse index used to be rebuilt per index, names and all.
TEST_F(HostileGltf, LongNamesCostNothingAndStayOutOfMessages) {
  const std::size_t nv = 20000;
  std::vector<float> pos(3 * nv);
  for (std::size_t i = 0; i < nv; ++i) pos[3 * i] = float(i % 3), pos[3 * i + 1] = float(i % 5);
  std::vector<std::uint8_t> bin = floats_bytes(pos);
  const std::size_t idx_off = bin.size();
  for (std::uint32_t i = 0; i < nv; ++i) test::put32(bin, i);  // every vertex moves
  const std::size_t val_off = bin.size();
  const auto vals = floats_bytes(std::vector<float>(3 * nv, 0.25f));
  bin.insert(bin.end(), vals.begin(), vals.end());
  test::Glb g = triangle();
  g.bin = bin;
  const std::string long_name(1 << 20, 'n');
  g.json["buffers"][0]["byteLength"] = bin.size();
  g.json["bufferViews"] = {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", idx_off}},
                           {{"buffer", 0}, {"byteOffset", idx_off}, {"byteLength", val_off - idx_off}},
                           {{"buffer", 0}, {"byteOffset", val_off}, {"byteLength", bin.size() - val_off}}};
  g.json["accessors"][0]["count"] = nv;
  g.json["accessors"][0]["max"] = {2, 4, 0};
  g.json["accessors"].push_back({{"componentType", 5126}, {"count", nv}, {"type", "VEC3"},
                                 {"sparse", {{"count", nv},
                                             {"indices", {{"bufferView", 1}, {"componentType", 5125}}},
                                             {"values", {{"bufferView", 2}}}}}});
  auto& mesh = g.json["meshes"][0];
  mesh["name"] = long_name;
  mesh["primitives"][0]["targets"] = {{{"POSITION", 1}}};
  mesh["extras"]["targetNames"] = {long_name + "AU12"};
  const Rig r = load_gltf(put("long.glb", g));
  ASSERT_EQ(r.targets.size(), 1u);
  EXPECT_EQ(r.targets[0].name, long_name + "AU12") << "the name itself is kept whole";
  EXPECT_EQ(r.targets[0].indices.size(), nv);
  // one vertex fewer, and the sparse indices read from 1: the last, 19999, is out of range
  g.json["accessors"][0]["count"] = nv - 1;
  g.json["accessors"][1]["count"] = nv - 1;
  g.json["accessors"][1]["sparse"]["count"] = nv - 1;
  g.json["accessors"][1]["sparse"]["indices"]["byteOffset"] = 4;
  expect_refused(put("long_bad.glb", g), "sparse index 19999 out of range");
}

// D6: buffer and image URIs are confined to the rig's folder.
class RigFolder : public HostileGltf {
 protected:
  void SetUp() override {
    fs::create_directories(dir_ / "rig/sub");
    test::write_bytes(dir_ / "outside.bin", triangle().bin);  // a file next to the folder
  }
  // The triangle as .gltf in rig/, its buffer at `uri`.
  fs::path gltf(const std::string& uri, const std::string& name = "tri.gltf") {
    auto g = triangle();
    g.json["buffers"][0]["uri"] = uri;
    const std::string js = g.json.dump();
    return put("rig/" + name, std::vector<std::uint8_t>(js.begin(), js.end()));
  }
};

TEST_F(RigFolder, FilesInsideLoad) {
  test::write_bytes(dir_ / "rig/sub/tri.bin", triangle().bin);
  EXPECT_NO_THROW((void)load_gltf(gltf("sub/tri.bin")));
  EXPECT_NO_THROW((void)load_gltf(gltf("sub%2Ftri.bin")));  // tinygltf decodes %-escapes
  fs::create_symlink("sub/tri.bin", dir_ / "rig/link.bin");  // a link that stays inside
  EXPECT_NO_THROW((void)load_gltf(gltf("link.bin")));
  EXPECT_NO_THROW((void)load_gltf(gltf("data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAA"
                                       "AgD8AAAAA")));
}

TEST_F(RigFolder, DotDotIsRefused) {
  expect_refused(gltf("../outside.bin"), "refused buffer/image URI \"../outside.bin\": \"..\" leaves the rig's folder");
  expect_refused(gltf("%2e%2e/outside.bin"), "\"..\" leaves the rig's folder");
  expect_refused(gltf("sub/../../outside.bin"), "\"..\" leaves");
}

TEST_F(RigFolder, AbsolutePathIsRefused) {
  expect_refused(gltf(""), "refused buffer/image URI \"\": an empty URI");
  expect_refused(gltf((dir_ / "outside.bin").string()), "an absolute path");
  expect_refused(gltf("/etc/passwd"), "an absolute path");
}

TEST_F(RigFolder, SymbolicLinkOutIsRefused) {
  fs::create_symlink(dir_ / "outside.bin", dir_ / "rig/escape.bin");
  expect_refused(gltf("escape.bin"), "outside the rig's folder");
  fs::create_directory_symlink(dir_.path, dir_ / "rig/up");
  expect_refused(gltf("up/outside.bin"), "outside the rig's folder");
}

TEST_F(RigFolder, NotARegularFileIsRefused) { expect_refused(gltf("sub"), "not a regular file"); }

TEST_F(RigFolder, ImageUriOutsideIsRefused) {
  test::write_bytes(dir_ / "rig/tri.bin", triangle().bin);
  auto g = triangle();
  g.json["buffers"][0]["uri"] = "tri.bin";
  g.json["images"] = {{{"uri", "../outside.bin"}}};
  const std::string js = g.json.dump();
  expect_refused(put("rig/img.gltf", std::vector<std::uint8_t>(js.begin(), js.end())), "\"..\" leaves");
}

// D4: the head's skin triangles (primitive 0) as one TRIANGLE_FAN loads (fans are
// converted), but its ~145k triangles across the face would take the rasteriser many
// seconds: refused.
TEST_F(HostileGltf, FanAcrossTheHeadIsRefusedByTheRenderer) {
  auto g = test::split_glb(glb_bytes(default_rig()));
  g.json["meshes"][0]["primitives"][0]["mode"] = 6;
  const Rig fan = load_gltf(put("fan.glb", g));
  ASSERT_FALSE(default_rig().parts.empty());
  const std::size_t skin = default_rig().parts[0].index_count, all = default_rig().triangles.size();
  EXPECT_EQ(fan.triangles.size(), 3 * (skin - 2) + (all - skin));
  RenderOptions o;
  o.width = o.height = 96;
  try {
    (void)render(fan, {}, o);
    ADD_FAILURE() << "the fan rendered";
  } catch (const RigError& e) {
    EXPECT_NE(std::string(e.what()).find("render refused"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW((void)render(default_rig(), {}, o)) << "the head as triangles renders";
}

}  // namespace
}  // namespace mien::rig
