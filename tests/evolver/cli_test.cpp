// cli_test.cpp — mien-evolver run/train/experiment as a user calls them: a sim-rated
// run converges and writes a bank that the bank writer verifies; bad options and
// bad files give one-line errors and non-zero exits.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "mien/bank/writer.hpp"
#include "mien/evolver/store.hpp"
#include "test_util.hpp"
#include "../bank/run_command.hpp"

using mien::evolver::test::TempDir;

namespace {

struct Result {
  int code = -1;
  std::string out;
};

// The command's exit code and what it wrote (stdout, then stderr).
Result run(const std::string& args) {
  const auto r = mien::test::run_command(std::string(MIEN_EVOLVER_EXE) + " " + args);
  return {r.exit_code, r.out + r.err};
}

}  // namespace

TEST(Cli, RunWithSimRaterConvergesAndWritesAVerifiedBank) {
  TempDir dir;
  const auto db = (dir / "p.db").string(), bank = (dir / "out.mienbank").string();
  bool converged = false;
  for (int user = 1; user <= 10 && !converged; ++user) {
    const auto r = run("run --emotion happiness --rater sim:seed=" + std::to_string(user) + " --seed " +
                       std::to_string(user) + " --project " + db + " --bank " + bank + " --top-k 2");
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("gen  1  subjective best"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("result: "), std::string::npos) << r.out;
    converged = r.out.find("result: converged") != std::string::npos;
    if (converged) {
      EXPECT_NE(r.out.find("added happiness-r"), std::string::npos) << r.out;
    }
  }
  ASSERT_TRUE(converged) << "no simulated user was satisfied in 10 runs";
  const auto spec = mien::bank::load_bank(bank);
  ASSERT_TRUE(spec.emotions.count(mien::Emotion::Happiness));
  EXPECT_GE(spec.emotions.at(mien::Emotion::Happiness).size(), 1u);
}

// D10: a kill between "converged" and the bank write (the CLI's test seam ends the
// process there) must not lose the export: `--resume` finishes it, exactly once, and
// removes the temporary file an interrupted save left next to the bank.
TEST(Cli, AnExportAKillInterruptedIsFinishedByResumeExactlyOnce) {
  TempDir dir;
  const auto db = (dir / "p.db").string(), bank = (dir / "out.mienbank").string();
  std::string run_id;
  ::setenv("MIEN_EVOLVER_TEST_KILL_AT_EXPORT", "before", 1);
  for (int user = 1; user <= 10 && run_id.empty(); ++user) {
    const auto r = run("run --emotion happiness --rater sim:seed=" + std::to_string(user) + " --seed " +
                       std::to_string(user) + " --project " + db + " --bank " + bank + " --top-k 2");
    if (r.out.find("result: converged") == std::string::npos) {
      EXPECT_EQ(r.code, 0) << r.out;
      continue;
    }
    EXPECT_EQ(r.code, 137) << r.out;
    EXPECT_EQ(r.out.find("added "), std::string::npos) << r.out;
    std::smatch m;
    ASSERT_TRUE(std::regex_search(r.out, m, std::regex("run (r[0-9]+):"))) << r.out;
    run_id = m[1];
  }
  ::unsetenv("MIEN_EVOLVER_TEST_KILL_AT_EXPORT");
  ASSERT_FALSE(run_id.empty()) << "no simulated user was satisfied in 10 runs";
  ASSERT_FALSE(std::filesystem::exists(bank)) << "the kill came before the bank write";
  const auto stale = dir / ".out.mienbank.Xa1b2C";
  std::ofstream(stale) << "half a bank";

  auto count = [&] {
    std::size_t n = 0;
    for (const auto& [e, vs] : mien::bank::load_bank(bank).emotions) n += vs.size();
    return n;
  };
  auto r = run("run --resume " + run_id + " --project " + db + " --rater sim");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("finishing its export"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("added happiness-" + run_id + "-g"), std::string::npos) << r.out;
  const auto added = count();
  EXPECT_GE(added, 1u);
  std::size_t lines = 0;
  for (auto p = r.out.find("added "); p != std::string::npos; p = r.out.find("added ", p + 1)) ++lines;
  EXPECT_EQ(added, lines) << r.out;
  EXPECT_FALSE(std::filesystem::exists(stale));

  // Done: the run is converged with nothing pending, so --resume refuses again.
  r = run("run --resume " + run_id + " --project " + db + " --rater sim");
  EXPECT_NE(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("already converged"), std::string::npos) << r.out;

  // Killed after the bank write but before the pending mark was cleared: finishing it
  // again adds nothing twice.
  {
    mien::evolver::Store store(db);
    mien::evolver::PendingExport promise;
    promise.bank = bank;
    promise.top_k = 2;
    store.set_pending_export(run_id, promise);
  }
  r = run("run --resume " + run_id + " --project " + db + " --rater sim");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("added happiness-" + run_id + "-g"), std::string::npos) << r.out;
  EXPECT_EQ(count(), added);
}

TEST(Cli, TrainPrintsTheTableStyleReport) {
  const auto r = run("train --emotion sadness --epochs 40");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* s : {"Neural network: sadness", "true positive rate", "false positive rate", "AUC", "testing samples"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s << "\n" << r.out;
}

TEST(Cli, BadInputGivesOneLineErrors) {
  TempDir dir;
  auto r = run("run --emotion boredom --rater sim --project " + (dir / "p.db").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("unknown emotion 'boredom'"), std::string::npos) << r.out;
  r = run("run --emotion anger --project " + (dir / "p.db").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--rater"), std::string::npos) << r.out;
  r = run("run --emotion anger --rater sim:seed=x --project " + (dir / "p.db").string());
  EXPECT_EQ(r.code, 2);
  { std::FILE* f = std::fopen((dir / "junk.db").c_str(), "w"); std::fputs("not a database, just some text here....................................", f); std::fclose(f); }
  r = run("run --emotion anger --rater sim --project " + (dir / "junk.db").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("junk.db"), std::string::npos) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  r = run("run --emotion anger --rater-cmd 'exit 4' --project " + (dir / "p.db").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("exited with status 4"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--resume r1"), std::string::npos) << r.out;
}

TEST(Cli, ParameterLimitsAndHugeRaterNumbersAreOneLineErrors) {
  TempDir dir;
  const auto db = (dir / "p.db").string();
  auto r = run("run --emotion anger --rater sim --population 4294967296 --project " + db);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--population 4294967296 is out of range"), std::string::npos) << r.out;
  r = run("run --emotion anger --rater sim --population 100001 --project " + db);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("population 100001 is not in 2..100000"), std::string::npos) << r.out;
  r = run("run --emotion anger --strategy seed --rater sim --tournament 101 --project " + db);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("tournament size 101 is not in 1..100"), std::string::npos) << r.out;
  // A reply number a double cannot hold: the generation and the --resume hint survive.
  r = run("run --emotion anger --strategy seed --population 20 --genes 2 --project " + db +
          " --rater-cmd 'read l; echo {\\\"ratings\\\":[1e400],\\\"decision\\\":\\\"continue\\\"}; read l'");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("rater reply for generation 1: a number is out of range"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(continue it with --resume r1)"), std::string::npos) << r.out;
}

TEST(Cli, DemoEvolvesABankAndPlaysItThroughTheRuntime) {
  // README's quick start: the demo's output shape (runs as `run` prints them, then the
  // runtime playing anger three times without repeating a variant back to back).
  TempDir dir;
  const auto r = run("demo --out " + (dir / "demo.mienbank").string() + " --project " + (dir / "demo.db").string());
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* s : {"== evolving variants with the mien strategy (population 2000", "run r1: anger, strategy mien",
                        "gen  1  subjective best", "result: converged", "added anger-r", "added happiness-r",
                        "added sadness-r", "== playing", "express(happiness, 0.80): variant",
                        "express(sadness, 0.50): variant", "express(neutral): relaxing to neutral"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s << "\n" << r.out;
  std::vector<std::string> anger;
  for (std::size_t at = 0; (at = r.out.find("express(anger, 0.80): variant ", at)) != std::string::npos; ++at)
    anger.push_back(r.out.substr(at, r.out.find('\n', at) - at));
  ASSERT_EQ(anger.size(), 3u) << r.out;
  EXPECT_NE(anger[0], anger[1]);
  EXPECT_NE(anger[1], anger[2]);
}

TEST(Cli, BankMergeAndRemove) {
  TempDir dir;
  const auto a = (dir / "a.mienbank").string(), b = (dir / "b.mienbank").string(), m = (dir / "m.mienbank").string();
  ASSERT_EQ(run("bank prototypes -o " + a + " --seed 1 --variants 2").code, 0);
  ASSERT_EQ(run("bank prototypes -o " + b + " --seed 2 --variants 2").code, 0);
  auto r = run("bank merge -o " + m + " " + a + " " + b + " " + a);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto spec = mien::bank::load_bank(m);
  std::size_t n = 0;
  for (const auto& [e, v] : spec.emotions) n += v.size();
  EXPECT_EQ(n, 24u) << "2 x 6 from each of two distinct banks; the repeated one adds nothing";
  const std::string id = spec.emotions.begin()->second.front().id;
  r = run("bank remove " + m + " " + id);
  ASSERT_EQ(r.code, 0) << r.out;
  std::size_t after = 0;
  for (const auto& [e, v] : mien::bank::load_bank(m).emotions) after += v.size();
  EXPECT_EQ(after, 23u);
  r = run("bank remove " + m + " no-such-variant");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("no variant 'no-such-variant'"), std::string::npos) << r.out;
  r = run("bank merge " + a);
  EXPECT_EQ(r.code, 2) << r.out;
}

// bank lint: every variant's apex against its emotion's signature (signature.hpp): a
// disgust without nose wrinkle or upper-lip raise, and an anger with the brow lowered
// but neither glare nor tightened lips, are named with the clause they miss.
TEST(Cli, BankLintNamesVariantsThatLackTheirEmotionsSignature) {
  TempDir dir;
  mien::bank::BankSpec spec;
  spec.name = "signature lint test";
  spec.controls = mien::bank::default_controls();
  const auto control = [&](const std::string& code) {
    const auto it = std::find(spec.controls.begin(), spec.controls.end(), code);
    return static_cast<std::size_t>(it - spec.controls.begin());
  };
  const auto variant = [&](const std::string& id, std::vector<std::pair<std::string, float>> apex) {
    mien::bank::VariantSpec v;
    v.id = id;
    v.keyframes.assign(2, std::vector<float>(spec.controls.size(), 0.0f));
    for (const auto& [code, w] : apex) v.keyframes[1][control(code)] = w;
    return v;
  };
  spec.emotions[mien::Emotion::Disgust].push_back(variant("disgust-faint", {{"AU9", 0.2f}, {"AU16", 0.5f}}));
  spec.emotions[mien::Emotion::Disgust].push_back(variant("disgust-ok", {{"AU10", 0.6f}, {"AU17", 0.5f}}));
  spec.emotions[mien::Emotion::Anger].push_back(variant("anger-brow-only", {{"AU4", 0.7f}}));
  const auto path = (dir / "sig.mienbank").string();
  mien::bank::save_bank(path, spec);
  const auto r = run("bank lint " + path);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("disgust-faint: lacks the disgust signature: AU9|AU10 >= 0.40"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("anger-brow-only: lacks the anger signature: AU5|AU7|AU23|AU24 >= 0.30"), std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find("disgust-ok"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("3 variants, 0 with violations, 2 without their emotion's signature"), std::string::npos)
      << r.out;
}

// bank lint: every keyframe of every variant against the plausibility table, for the
// variant's emotion. A planted pressed-lips-yet-parted face is named with both AUs.
TEST(Cli, BankLintReportsAPlantedViolationAndPassesAPrototypeBank) {
  TempDir dir;
  mien::bank::BankSpec spec;
  spec.name = "lint test";
  spec.controls = mien::bank::default_controls();
  const auto control = [&](const std::string& code) {
    const auto it = std::find(spec.controls.begin(), spec.controls.end(), code);
    return static_cast<std::size_t>(it - spec.controls.begin());
  };
  const auto variant = [&](const std::string& id, std::vector<std::pair<std::string, float>> apex) {
    mien::bank::VariantSpec v;
    v.id = id;
    v.keyframes.assign(3, std::vector<float>(spec.controls.size(), 0.0f));
    for (const auto& [code, w] : apex) {
      v.keyframes[0][control(code)] = w * 0.5f;
      v.keyframes[1][control(code)] = w;
      v.keyframes[2][control(code)] = w;
    }
    return v;
  };
  auto& happy = spec.emotions[mien::Emotion::Happiness];
  happy.push_back(variant("happy-clean", {{"AU6", 0.6f}, {"AU12", 0.8f}}));
  happy.push_back(variant("happy-pressed", {{"AU6", 0.6f}, {"AU12", 0.8f}, {"AU24", 1.0f}, {"AU25", 0.97f}}));
  const auto bad = (dir / "bad.mienbank").string();
  mien::bank::save_bank(bad, spec);
  auto r = run("bank lint " + bad);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("happy-pressed key 1: AU24 lip pressor 1.00 with AU25 lips part 0.97"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("happy-pressed key 2: AU24"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("happy-pressed key 0: AU24 lip pressor 0.50 with AU25 lips part 0.4"), std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find("happy-clean"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("2 variants, 1 with violations"), std::string::npos) << r.out;
  // The emotion matters: a jaw drop is fine in surprise, not in sadness.
  spec.emotions.clear();
  spec.emotions[mien::Emotion::Sadness].push_back(
      variant("sad-open", {{"AU1", 0.6f}, {"AU4", 0.45f}, {"AU15", 0.6f}, {"AU26", 0.8f}}));
  spec.emotions[mien::Emotion::Surprise].push_back(
      variant("surprise-open", {{"AU1", 0.7f}, {"AU2", 0.7f}, {"AU5", 0.45f}, {"AU26", 0.8f}}));
  mien::bank::save_bank(bad, spec);
  r = run("bank lint " + bad);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("sad-open key 1: AU26 jaw drop 0.80 contradicts sadness"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("surprise-open"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("2 variants, 1 with violations"), std::string::npos) << r.out;
  // The FACS-prototype bank is clean.
  const auto good = (dir / "good.mienbank").string();
  ASSERT_EQ(run("bank prototypes -o " + good + " --seed 1").code, 0);
  r = run("bank lint " + good);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("24 variants, 0 with violations"), std::string::npos) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  // Usage and unreadable files.
  EXPECT_EQ(run("bank lint").code, 2);
  EXPECT_EQ(run("bank lint " + good + " " + good).code, 2);
  r = run("bank lint " + (dir / "missing.mienbank").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("missing.mienbank"), std::string::npos) << r.out;
}

TEST(Cli, StudioRefusesBadOptionsATakenPortAndAMissingRigWithOneLine) {
  TempDir dir;
  const auto db = (dir / "p.db").string();
  auto help = run("studio --help");
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("--project"), std::string::npos);
  EXPECT_EQ(run("studio --colour red").code, 2);
  EXPECT_EQ(run("studio --port 70000").code, 2);
  auto rig = run("studio --project " + db + " --rig " + (dir / "none.glb").string());
  EXPECT_EQ(rig.code, 2);
  EXPECT_NE(rig.out.find("none.glb"), std::string::npos);
  // Port 1 on 127.0.0.1 cannot be bound without privileges, or (as root) is refused
  // when taken; either way the message says which address. Use a port we hold instead.
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  ASSERT_EQ(listen(fd, 1), 0);
  socklen_t len = sizeof a;
  getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  const int port = ntohs(a.sin_port);
  auto taken = run("studio --project " + db + " --port " + std::to_string(port));
  close(fd);
  EXPECT_EQ(taken.code, 1);
  EXPECT_NE(taken.out.find("cannot listen on 127.0.0.1:" + std::to_string(port) + ": the port is in use"),
            std::string::npos)
      << taken.out;
}
