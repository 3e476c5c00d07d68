// broken_files_test.cpp — damaged rig files (made here from a good one) give one clear
// RigError naming the file and the fault, never a crash: empty, not glTF, truncated,
// missing buffer, accessor out of range, bad accessor index, target count mismatch.
#include <gtest/gtest.h>

#include "mien/rig/gltf.hpp"
#include "mien/rig/head.hpp"
#include "rig_test_util.hpp"

namespace mien::rig {
namespace {

// Loads `path` expecting a RigError whose message contains every one of `needles`.
void expect_error(const std::filesystem::path& path, std::initializer_list<std::string> needles) {
  try {
    (void)load_gltf(path);
    ADD_FAILURE() << path << " loaded, expected an error";
  } catch (const RigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path.string()), std::string::npos) << "message does not name the file: " << m;
    for (const auto& n : needles) EXPECT_NE(m.find(n), std::string::npos) << "'" << n << "' not in: " << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << "one line: " << m;
  }
}

class BrokenFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::temp_dir("broken");
    good_ = glb_bytes(default_rig());
  }
  std::filesystem::path put(const std::string& name, const std::vector<std::uint8_t>& bytes) {
    test::write_bytes(dir_ / name, bytes);
    return dir_ / name;
  }
  void TearDown() override {
    std::error_code ec;
    if (!dir_.empty()) std::filesystem::remove_all(dir_, ec);
  }
  std::filesystem::path dir_;
  std::vector<std::uint8_t> good_;
};

TEST_F(BrokenFiles, GoodFileLoads) { EXPECT_NO_THROW((void)load_gltf(put("good.glb", good_))); }

TEST_F(BrokenFiles, MissingFile) { expect_error(dir_ / "nowhere.glb", {"cannot open"}); }

TEST_F(BrokenFiles, EmptyFile) { expect_error(put("empty.glb", {}), {"empty"}); }

TEST_F(BrokenFiles, NotGltf) {
  const std::string junk = "this is not a glTF file at all";
  expect_error(put("junk.glb", {junk.begin(), junk.end()}), {"bad magic"});
  expect_error(put("junk.gltf", {junk.begin(), junk.end()}), {"malformed"});
}

TEST_F(BrokenFiles, TruncatedAnywhere) {
  for (std::size_t cut : {std::size_t(7), std::size_t(19), std::size_t(100), good_.size() / 2, good_.size() - 1}) {
    std::vector<std::uint8_t> t(good_.begin(), good_.begin() + static_cast<std::ptrdiff_t>(cut));
    expect_error(put("cut" + std::to_string(cut) + ".glb", t), {"truncated"});
  }
}

TEST_F(BrokenFiles, MissingBuffer) {
  auto g = test::split_glb(good_);
  g.json["buffers"][0]["uri"] = "gone.bin";
  const std::string js = g.json.dump();
  expect_error(put("nobuf.gltf", {js.begin(), js.end()}), {"gone.bin"});
}

TEST_F(BrokenFiles, ShortBuffer) {
  auto g = test::split_glb(good_);
  g.bin.resize(g.bin.size() / 3);
  g.json["buffers"][0]["byteLength"] = g.bin.size();
  expect_error(put("short.glb", test::join_glb(g)), {"buffer"});
}

TEST_F(BrokenFiles, AccessorOutOfRange) {
  auto g = test::split_glb(good_);
  const int pos = g.json["meshes"][0]["primitives"][0]["attributes"]["POSITION"];
  g.json["accessors"][pos]["count"] = g.json["accessors"][pos]["count"].get<int>() * 4;
  expect_error(put("range.glb", test::join_glb(g)), {"POSITION", "runs past the end"});
}

TEST_F(BrokenFiles, SparseIndexOutOfRange) {
  auto g = test::split_glb(good_);
  const int t = g.json["meshes"][0]["primitives"][0]["targets"][0]["POSITION"];
  g.json["accessors"][t]["count"] = 10;  // sparse indices now point past the accessor
  expect_error(put("sparse.glb", test::join_glb(g)), {"target 0", "AU1"});
}

TEST_F(BrokenFiles, BadAccessorIndex) {
  auto g = test::split_glb(good_);
  g.json["meshes"][0]["primitives"][0]["targets"][3]["POSITION"] = 99999;
  expect_error(put("index.glb", test::join_glb(g)), {"99999"});
}

TEST_F(BrokenFiles, TargetCountMismatch) {
  auto g = test::split_glb(good_);
  g.json["meshes"][0]["extras"]["targetNames"].erase(0);
  expect_error(put("names.glb", test::join_glb(g)), {"target count mismatch"});
  auto h = test::split_glb(good_);
  h.json["meshes"][0]["weights"].erase(0);
  expect_error(put("weights.glb", test::join_glb(h)), {"target count mismatch"});
  auto k = test::split_glb(good_);
  auto prim = k.json["meshes"][0]["primitives"][0];
  prim["targets"].erase(0);
  k.json["meshes"][0]["primitives"].push_back(prim);
  expect_error(put("prims.glb", test::join_glb(k)), {"target count mismatch"});
}

TEST_F(BrokenFiles, RequiredExtensionRefused) {
  auto g = test::split_glb(good_);
  g.json["extensionsRequired"] = {"EXT_meshopt_compression"};
  g.json["extensionsUsed"] = {"EXT_meshopt_compression"};
  expect_error(put("ext.glb", test::join_glb(g)), {"unsupported required extension", "EXT_meshopt_compression"});
}

}  // namespace
}  // namespace mien::rig
