// tests/bank/cli_test.cpp — `mien-evolver bank ...` as a user meets it: good files
// are described, bad ones give one line naming the file and the fault, exit 1.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "mien/bank/prototypes.hpp"
#include "mien/bank/writer.hpp"
#include "run_command.hpp"

namespace fs = std::filesystem;

namespace mien {
namespace {

const std::string kTool = MIEN_EVOLVER;

struct Files {
  fs::path dir, good, cut, flipped, foreign, empty;
  Files() {
    dir = fs::temp_directory_path() / ("mien_cli_test_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    good = dir / "good.mienbank";
    bank::PrototypeOptions o;
    bank::save_bank(good, bank::prototype_bank(o));
    auto bytes = bank::read_file(good);
    auto write = [&](const fs::path& p, const std::vector<std::uint8_t>& b) {
      std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(b.data()), static_cast<long>(b.size()));
    };
    cut = dir / "cut.mienbank";
    write(cut, std::vector<std::uint8_t>(bytes.begin(), bytes.begin() + static_cast<long>(bytes.size() / 2)));
    flipped = dir / "flipped.mienbank";
    auto f = bytes;
    f[f.size() - 100] ^= 0x01;
    write(flipped, f);
    foreign = dir / "foreign.mienbank";
    write(foreign, {'G', 'I', 'F', '8', '9', 'a', 0, 0, 0, 0, 0, 0});
    empty = dir / "empty.mienbank";
    write(empty, {});
  }
  ~Files() { fs::remove_all(dir); }
};

TEST(BankCli, InspectDescribesTheBank) {
  Files f;
  const auto r = test::run_command(kTool + " bank inspect " + f.good.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("controls (43)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("anger"), std::string::npos);
  EXPECT_NE(r.out.find("24 fps"), std::string::npos);
}

TEST(BankCli, VerifyNamesEachBadFileAndItsFault) {
  Files f;
  struct Case {
    fs::path file;
    const char* fault;
  };
  for (const Case& c : {Case{f.cut, "truncated"}, Case{f.flipped, "checksum mismatch"},
                        Case{f.foreign, "not a mien bank"}, Case{f.empty, "empty"},
                        Case{f.dir / "missing.mienbank", "cannot open"}}) {
    const auto r = test::run_command(kTool + " bank verify " + c.file.string());
    EXPECT_EQ(r.exit_code, 1) << c.file;
    EXPECT_NE(r.err.find(c.file.string() + ": "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.fault), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
  }
  const auto ok = test::run_command(kTool + " bank verify " + f.good.string());
  EXPECT_EQ(ok.exit_code, 0);
  EXPECT_NE(ok.out.find(": ok"), std::string::npos);
}

TEST(BankCli, ToJsonAndUsageErrors) {
  Files f;
  const auto j = test::run_command(kTool + " bank to-json " + f.good.string());
  ASSERT_EQ(j.exit_code, 0) << j.err;
  EXPECT_EQ(j.out.rfind("{", 0), 0u);
  EXPECT_NE(j.out.find("\"controls\""), std::string::npos);
  const auto bad = test::run_command(kTool + " bank to-json " + f.cut.string());
  EXPECT_EQ(bad.exit_code, 1);
  const auto usage = test::run_command(kTool + " bank frobnicate");
  EXPECT_EQ(usage.exit_code, 2);
  EXPECT_NE(usage.err.find("unknown bank command"), std::string::npos);
}

TEST(BankCli, PlayShowsDifferentVariantsForARepeatedEmotion) {
  Files f;
  const auto r = test::run_command(kTool + " play " + f.good.string() + " --emotions anger,anger,anger --seconds 0.5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<std::string> picks;
  for (std::size_t at = r.out.find("variant "); at != std::string::npos; at = r.out.find("variant ", at + 1))
    picks.push_back(r.out.substr(at, 10));
  ASSERT_EQ(picks.size(), 3u) << r.out;
  EXPECT_NE(picks[0], picks[1]);
  EXPECT_NE(picks[1], picks[2]);
  EXPECT_NE(r.out.find("AU4="), std::string::npos) << "anger should move the brow lowerer";
}

}  // namespace
}  // namespace mien
