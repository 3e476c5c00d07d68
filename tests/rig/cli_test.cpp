// cli_test.cpp — `mien-evolver render` as a user runs it: PNG of a pose, contact sheet,
// GIF with the bank timing, and one-line errors with the documented exit codes.
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include <gif_lib.h>
#include <gtest/gtest.h>

#include "rig_test_util.hpp"

namespace {

namespace fs = std::filesystem;
const fs::path kExe = fs::path(MIEN_BINARY_DIR) / "tools/evolver/mien-evolver";
const fs::path kAssets = fs::path(MIEN_SHARED_DIR) / "assets";

int run(const std::string& args, const fs::path& log) {
  const std::string cmd = "\"" + kExe.string() + "\" render " + args + " > \"" + log.string() + "\" 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string text(const fs::path& p) {
  const auto b = mien::rig::test::read_bytes(p);
  return {b.begin(), b.end()};
}

std::uint32_t png_width(const fs::path& p) {
  const auto b = mien::rig::test::read_bytes(p);
  if (b.size() < 24 || std::memcmp(b.data(), "\x89PNG", 4) != 0) return 0;
  return std::uint32_t(b[16]) << 24 | std::uint32_t(b[17]) << 16 | std::uint32_t(b[18]) << 8 | b[19];
}

class RenderCli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(kExe)) GTEST_SKIP() << kExe << " not built";
    dir_ = mien::rig::test::temp_dir("cli");
  }
  void TearDown() override {
    std::error_code ec;
    if (!dir_.empty()) fs::remove_all(dir_, ec);
  }
  fs::path dir_;
};

TEST_F(RenderCli, PoseAndPrototypeWritePngs) {
  EXPECT_EQ(run("--pose AU12=1,AU6=0.8 -o " + (dir_ / "a.png").string() + " --size 64", dir_ / "log"), 0)
      << text(dir_ / "log");
  EXPECT_EQ(png_width(dir_ / "a.png"), 64u);
  EXPECT_EQ(run("--prototype happiness --size 48 -o " + (dir_ / "b.png").string(), dir_ / "log"), 0)
      << text(dir_ / "log");
  EXPECT_EQ(png_width(dir_ / "b.png"), 48u);
}

TEST_F(RenderCli, SheetOfThePrototypes) {
  ASSERT_EQ(run("--sheet --size 64 -o " + (dir_ / "s.png").string(), dir_ / "log"), 0) << text(dir_ / "log");
  EXPECT_EQ(png_width(dir_ / "s.png"), 4u * (64 + 6) + 6) << "neutral + six prototypes, four columns";
}

TEST_F(RenderCli, GifFollowsTheBankTiming) {
  ASSERT_EQ(run("--gif --keys 'AU26;AU12=1,AU6=0.5' --size 40 -o " + (dir_ / "a.gif").string(), dir_ / "log"), 0)
      << text(dir_ / "log");
  int err = 0;
  GifFileType* g = DGifOpenFileName((dir_ / "a.gif").string().c_str(), &err);
  ASSERT_NE(g, nullptr);
  ASSERT_EQ(DGifSlurp(g), GIF_OK);
  // One cycle of the runtime's preview timeline: from neutral, 2 keys x 4 frames, the
  // last held 8 frames, then 4 frames easing back to neutral before the loop.
  EXPECT_EQ(g->ImageCount, 2 * 4 + 8 + 4);
  EXPECT_EQ(g->SWidth, 40);
  DGifCloseFile(g, &err);
}

TEST_F(RenderCli, BadInputGivesOneLineAndExitCode) {
  EXPECT_EQ(run("--pose AU99=1 -o " + (dir_ / "x.png").string(), dir_ / "log"), 2);
  EXPECT_NE(text(dir_ / "log").find("'AU99' is neither a control"), std::string::npos) << text(dir_ / "log");
  EXPECT_EQ(run("--sheet", dir_ / "log"), 2) << "no output file";
  EXPECT_EQ(run("--rig " + (dir_ / "none.glb").string() + " --sheet -o " + (dir_ / "x.png").string(), dir_ / "log"), 1);
  EXPECT_NE(text(dir_ / "log").find("none.glb: cannot open"), std::string::npos) << text(dir_ / "log");
  if (fs::exists(kAssets / "facecap/facecap.glb")) {
    EXPECT_EQ(run("--rig " + (kAssets / "facecap/facecap.glb").string() + " --sheet -o " + (dir_ / "x.png").string(),
                  dir_ / "log"),
              1);
    EXPECT_NE(text(dir_ / "log").find("unsupported required extension \"EXT_meshopt_compression\""), std::string::npos)
        << text(dir_ / "log");
  }
  EXPECT_FALSE(fs::exists(dir_ / "x.png"));
}

}  // namespace
