// validator_test.cpp — the default head passes the Khronos glTF validator (npm
// gltf-validator, installed by `npm ci` at the repo root) with 0 errors, and the same
// check reports errors for a deliberately damaged file (so a pass means something).
#include <cstdlib>
#include <filesystem>

#include <gtest/gtest.h>

#include "mien/rig/gltf.hpp"
#include "mien/rig/head.hpp"
#include "rig_test_util.hpp"

namespace mien::rig {
namespace {

const std::filesystem::path kSource(MIEN_SOURCE_DIR);

// Exit status of `node validate_gltf.mjs file` (output into `log`).
int validate(const std::filesystem::path& file, const std::filesystem::path& log) {
  const std::string cmd = "node \"" + (kSource / "tools/rig/validate_gltf.mjs").string() + "\" \"" + file.string() +
                          "\" > \"" + log.string() + "\" 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string text(const std::filesystem::path& p) {
  const auto b = test::read_bytes(p);
  return {b.begin(), b.end()};
}

class Validator : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(kSource / "node_modules/gltf-validator"))
      FAIL() << "gltf-validator is not installed: run `npm ci` in " << kSource;
    if (std::system("node --version > /dev/null 2>&1") != 0) FAIL() << "node is not on PATH";
    dir_ = test::temp_dir("validator");
  }
  void TearDown() override {
    std::error_code ec;
    if (!dir_.empty()) std::filesystem::remove_all(dir_, ec);
  }
  std::filesystem::path dir_;
};

TEST_F(Validator, DefaultHeadHasNoErrors) {
  write_glb(default_rig(), dir_ / "head.glb");
  const int rc = validate(dir_ / "head.glb", dir_ / "log.txt");
  EXPECT_EQ(rc, 0) << text(dir_ / "log.txt");
  EXPECT_NE(text(dir_ / "log.txt").find(": 0 errors"), std::string::npos) << text(dir_ / "log.txt");
}

TEST_F(Validator, DamagedFileIsReported) {
  auto g = test::split_glb(glb_bytes(default_rig()));
  const int pos = g.json["meshes"][0]["primitives"][0]["attributes"]["POSITION"];
  g.json["accessors"][pos]["max"] = {0.0, 0.0, 0.0};  // wrong bounds
  test::write_bytes(dir_ / "bad.glb", test::join_glb(g));
  EXPECT_EQ(validate(dir_ / "bad.glb", dir_ / "bad.txt"), 1) << text(dir_ / "bad.txt");
}

}  // namespace
}  // namespace mien::rig
