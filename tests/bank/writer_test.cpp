// tests/bank/writer_test.cpp — a bank the writer makes is readable JSON through the
// schema with flatc (and the tools' own to_json gives the same text); saving is
// atomic and reports bad paths; read_bank returns what was written.
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>

#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include "mien/bank/json.hpp"
#include "mien/bank/prototypes.hpp"
#include "mien/bank/writer.hpp"
#include "mien/facs.hpp"
#include "mien/tools/write_file.hpp"
#include "run_command.hpp"

namespace fs = std::filesystem;

namespace mien {
namespace {

fs::path temp_dir(const std::string& name) {
  const auto d = fs::temp_directory_path() / ("mien_bank_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

bank::BankSpec sample() {
  bank::PrototypeOptions o;
  o.seed = 5;
  o.variants_per_emotion = 2;
  auto spec = bank::prototype_bank(o);
  spec.emotions[Emotion::Fear][1].rating = 8;
  spec.emotions[Emotion::Fear][1].provenance.rater = "sim:seed=4";
  return spec;
}

TEST(BankJson, FlatcTurnsAWrittenBankIntoReadableJson) {
  const auto dir = temp_dir("json");
  const auto file = dir / "sample.mienbank";
  bank::save_bank(file, sample());
  const auto r = test::run_command(std::string(MIEN_FLATC) + " --json --strict-json --defaults-json --raw-binary -o " +
                                   dir.string() + " " + MIEN_BANK_FBS + " -- " + file.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string json = test::slurp(dir / "sample.json");
  for (const char* want : {"\"format_version\": 1", "\"controls\"", "\"AU12\"", "\"emotion\": \"Fear\"",
                           "\"natural_intensity\"", "\"rating\": 8.0", "\"rater\": \"sim:seed=4\"",
                           "\"strategy\": \"prototype\"", "\"frames_per_key\": 4", "\"keyframes\""})
    EXPECT_NE(json.find(want), std::string::npos) << want << " missing from\n" << json.substr(0, 2000);
  // The tools' to-json renders through the same schema: identical text.
  const auto bytes = bank::read_file(file);
  EXPECT_EQ(bank::to_json(bytes, file.string()), json);
  fs::remove_all(dir);
}

TEST(BankJson, ToJsonRefusesABadBlob) {
  auto bytes = bank::write_bank(sample());
  bytes[bytes.size() / 3] ^= 0x40;
  try {
    bank::to_json(bytes, "x.mienbank");
    FAIL();
  } catch (const bank::BankError& e) {
    EXPECT_NE(std::string(e.what()).find("x.mienbank: "), std::string::npos) << e.what();
  }
}

TEST(BankFiles, SaveIsAtomicAndLoadGivesBackTheSpec) {
  const auto dir = temp_dir("save");
  const auto file = dir / "bank.mienbank";
  const auto spec = sample();
  bank::save_bank(file, spec);
  bank::save_bank(file, spec);  // replacing an existing bank works too
  std::size_t entries = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    ++entries;
    EXPECT_EQ(e.path().filename(), "bank.mienbank") << "temporary file left behind";
  }
  EXPECT_EQ(entries, 1u);
  const auto back = bank::load_bank(file);
  EXPECT_EQ(back.controls, spec.controls);
  ASSERT_EQ(back.emotions.size(), spec.emotions.size());
  for (const auto& [e, vs] : spec.emotions) {
    ASSERT_EQ(back.emotions.at(e).size(), vs.size());
    for (std::size_t i = 0; i < vs.size(); ++i) {
      const auto& a = vs[i];
      const auto& b = back.emotions.at(e)[i];
      EXPECT_EQ(a.id, b.id);
      EXPECT_EQ(a.rating, b.rating);
      EXPECT_EQ(a.provenance.rater, b.provenance.rater);
      for (std::size_t k = 0; k < a.keyframes.size(); ++k)
        for (std::size_t c = 0; c < a.keyframes[k].size(); ++c)
          EXPECT_NEAR(a.keyframes[k][c], b.keyframes[k][c], 0.5f / 65535.0f + 1e-7f);
    }
  }
  // Writing what was read gives the same bytes: the format is stable.
  EXPECT_EQ(bank::write_bank(back), bank::read_file(file));
  fs::remove_all(dir);
}

TEST(BankFiles, ErrorsNameTheFile) {
  try {
    bank::save_bank("/nonexistent-dir/x.mienbank", sample());
    FAIL();
  } catch (const bank::BankError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x.mienbank"), std::string::npos) << e.what();
  }
  try {
    bank::load_bank("/nonexistent-dir/y.mienbank");
    FAIL();
  } catch (const bank::BankError& e) {
    EXPECT_NE(std::string(e.what()).find("y.mienbank: cannot open"), std::string::npos) << e.what();
  }
}

// mien/tools/write_file.hpp, the one writer of every tool file (issue 27 item 12).
std::string contents(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::size_t files_in(const fs::path& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

TEST(SafeWrite, RefusesAFifoASymlinkAndADevice) {
  const auto dir = temp_dir("safe_refuse");
  const auto fifo = dir / "out.fifo", link = dir / "out.link", victim = dir / "victim.txt";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  write_file_atomic(victim, "keep me");
  fs::create_symlink(victim, link);
  for (const auto& [path, kind] : {std::pair{fifo, "a FIFO"}, std::pair{link, "a symbolic link"},
                                   std::pair{fs::path("/dev/null"), "a character device"}, std::pair{dir, "a directory"}}) {
    try {
      write_file_atomic(path, "new bytes");
      ADD_FAILURE() << path << " accepted";
    } catch (const FileWriteError& e) {
      EXPECT_NE(std::string(e.what()).find(kind), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    }
  }
  EXPECT_TRUE(fs::is_fifo(fs::symlink_status(fifo)));
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(link)));
  EXPECT_EQ(contents(victim), "keep me");  // nothing written through the link
  EXPECT_EQ(files_in(dir), 3u);             // no temporary file left behind
  // A bank through the same helper: refused the same way.
  EXPECT_THROW(bank::save_bank(link, sample()), bank::BankError);
  EXPECT_EQ(contents(victim), "keep me");
  fs::remove_all(dir);
}

TEST(SafeWrite, AFailedWriteLeavesTheGoodFileAsItWas) {
  const auto dir = temp_dir("safe_fail");
  const auto good = dir / "good.glb";
  write_file_atomic(good, "the good file");
  // A file-size limit makes the write fail part-way, as a full disk does.
  struct rlimit old {};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old), 0);
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  struct rlimit small = old;
  small.rlim_cur = 4096;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  std::string error;
  try {
    write_file_atomic(good, std::string(1 << 20, 'x'));
  } catch (const FileWriteError& e) {
    error = e.what();
  }
  ::setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_NE(error.find("write failed"), std::string::npos) << error;
  EXPECT_NE(error.find("good.glb"), std::string::npos) << error;
  EXPECT_EQ(contents(good), "the good file");
  EXPECT_EQ(files_in(dir), 1u);
  // ENOSPC is said as a full disk, and the file is untouched then too.
  try {
    AtomicFile f(good);
    f.write("partial");
    f.fail(ENOSPC);
  } catch (const FileWriteError& e) {
    error = e.what();
  }
  EXPECT_NE(error.find("disk full"), std::string::npos) << error;
  EXPECT_EQ(contents(good), "the good file");
  EXPECT_EQ(files_in(dir), 1u);
  // And a write that succeeds replaces it whole.
  write_file_atomic(good, "a new file");
  EXPECT_EQ(contents(good), "a new file");
  EXPECT_EQ(files_in(dir), 1u);
  fs::remove_all(dir);
}

TEST(Prototypes, AreDeterministicAndVaried) {
  bank::PrototypeOptions o;
  o.seed = 9;
  EXPECT_EQ(bank::write_bank(bank::prototype_bank(o)), bank::write_bank(bank::prototype_bank(o)));
  const auto spec = bank::prototype_bank(o);
  for (const auto& [e, vs] : spec.emotions) {
    ASSERT_EQ(vs.size(), 4u);
    EXPECT_NE(vs[0].keyframes, vs[1].keyframes) << name_of(e) << ": variants must differ";
    // The prototype AUs are the strongest at the apex.
    const auto& apex = vs[0].keyframes.back();
    for (int au : facs::composite_aus(e)) {
      const int c = facs::default_control_index("AU" + std::to_string(au));
      EXPECT_GT(apex[c], 0.3f) << name_of(e) << " AU" << au;
    }
  }
}

}  // namespace
}  // namespace mien
