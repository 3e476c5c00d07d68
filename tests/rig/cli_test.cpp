// cli_test.cpp — `mien-evolver render` as a user runs it: PNG of a pose, contact sheet,
// GIF with the bank timing, and one-line errors with the documented exit codes.
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include <gif_lib.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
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

// Issue 27 item 12: render -o writes safely (mien/tools/write_file.hpp): a symlink or FIFO at
// the output path is refused, and a write that fails part-way (a file-size limit, as a
// full disk would) exits 1 without "wrote" and leaves the good file as it was.
TEST_F(RenderCli, UnsafeTargetsAreRefusedAndAFailedWriteKeepsTheGoodFile) {
  const fs::path victim = dir_ / "victim.png", link = dir_ / "link.png", fifo = dir_ / "f.png", good = dir_ / "g.png";
  ASSERT_EQ(run("--pose AU12=1 --size 48 -o " + victim.string(), dir_ / "log"), 0) << text(dir_ / "log");
  const std::string victim_bytes = text(victim);
  fs::create_symlink(victim, link);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  for (const char* what : {"--pose AU12=1", "--sheet", "--gif --keys AU26"}) {
    EXPECT_EQ(run(std::string(what) + " --size 40 -o " + link.string(), dir_ / "log"), 1) << what;
    EXPECT_NE(text(dir_ / "log").find("it is a symbolic link, not a regular file"), std::string::npos)
        << text(dir_ / "log");
    EXPECT_EQ(run(std::string(what) + " --size 40 -o " + fifo.string(), dir_ / "log"), 1) << what;
    EXPECT_NE(text(dir_ / "log").find("it is a FIFO, not a regular file"), std::string::npos) << text(dir_ / "log");
  }
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(link)));
  EXPECT_TRUE(fs::is_fifo(fs::symlink_status(fifo)));
  EXPECT_EQ(text(victim), victim_bytes);

  ASSERT_EQ(run("--prototype anger --size 32 -o " + good.string(), dir_ / "log"), 0) << text(dir_ / "log");
  const std::string good_bytes = text(good);
  struct rlimit old {};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old), 0);
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  struct rlimit small = old;
  small.rlim_cur = 1024;  // the log (a line) fits; a 128 px PNG does not
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  const int png = run("--prototype happiness --size 128 -o " + good.string(), dir_ / "log");
  const std::string png_log = text(dir_ / "log");
  const int gif = run("--gif --keys AU26 --size 128 -o " + good.string(), dir_ / "log");
  const std::string gif_log = text(dir_ / "log");
  ::setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_EQ(png, 1) << png_log;
  EXPECT_NE(png_log.find("g.png\": write failed: "), std::string::npos) << png_log;
  EXPECT_EQ(png_log.find("wrote"), std::string::npos) << png_log;
  EXPECT_EQ(gif, 1) << gif_log;
  EXPECT_NE(gif_log.find("g.png\": write failed: "), std::string::npos) << gif_log;
  EXPECT_EQ(text(good), good_bytes);
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir_)) ++files;
  EXPECT_EQ(files, 5u) << "a temporary file was left behind";  // victim, link, fifo, good, log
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

// Issue 27 item 8: what one render may cost is bounded: a single image at most 2048 px, a
// sheet's cells and a GIF's frames at most 1024 px, a GIF at most 1800 frames' worth of
// 320 px pixels (refused before anything is rendered or written).
TEST_F(RenderCli, SizesAndGifLengthAreBoundedBeforeRendering) {
  EXPECT_EQ(run("--pose AU12=1 --size 4096 -o " + (dir_ / "x.png").string(), dir_ / "log"), 2);
  EXPECT_NE(text(dir_ / "log").find("--size must be 16..2048"), std::string::npos) << text(dir_ / "log");
  EXPECT_EQ(run("--sheet --size 2048 -o " + (dir_ / "x.png").string(), dir_ / "log"), 2);
  EXPECT_NE(text(dir_ / "log").find("--size must be 16..1024 with --sheet or --gif"), std::string::npos)
      << text(dir_ / "log");
  std::string keys;
  for (int k = 0; k < 50; ++k) keys += k ? ";AU12" : "AU12";
  // 50 keys x 4 frames + the hold (8) + the return (4) = 212 frames > 175 at 1024 px
  EXPECT_EQ(run("--gif --keys '" + keys + "' --size 1024 -o " + (dir_ / "x.gif").string(), dir_ / "log"), 1);
  EXPECT_NE(text(dir_ / "log").find("one cycle is 212 frames, more than the 175 a GIF of 1024 px may have"),
            std::string::npos)
      << text(dir_ / "log");
  EXPECT_FALSE(fs::exists(dir_ / "x.png"));
  EXPECT_FALSE(fs::exists(dir_ / "x.gif"));
}

}  // namespace
