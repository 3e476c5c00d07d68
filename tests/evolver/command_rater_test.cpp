// command_rater_test.cpp — the external-command rater protocol: the request line has
// the documented fields, a well-behaved program drives a run to the end and receives
// the "done" line, and every kind of bad reply (not JSON, wrong count, rating out of
// range, bad decision, unknown candidate, the program dying, silence past the
// timeout) is a clear error after which the run so far stays saved.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <thread>

#include "mien/evolver/command_rater.hpp"
#include "mien/evolver/session.hpp"
#include "mien/evolver/store.hpp"
#include "test_util.hpp"

using namespace mien;
using namespace mien::evolver;
using mien::evolver::test::small_settings;
using mien::evolver::test::TempDir;

namespace {

RateRequest two_candidates() {
  RateRequest r;
  r.emotion = Emotion::Anger;
  r.generation = 3;
  r.controls = {"AU1", "AU4"};
  r.candidates = {{"c1", {{0.1f, 0.2f}, {0.3f, 0.4f}}}, {"c2", {{0.5f, 0.6f}, {0.7f, 0.8f}}}};
  return r;
}

std::string error_of(const std::string& reply) {
  try {
    CommandRater::parse_reply(reply, two_candidates());
  } catch (const RaterError& e) {
    return e.what();
  }
  return "";
}

// Writes a /bin/sh rater script and returns the command that runs it.
std::string script(const TempDir& dir, const std::string& name, const std::string& body) {
  const auto path = dir / name;
  std::ofstream(path) << "#!/bin/sh\n" << body;
  return "/bin/sh " + path.string();
}

struct Fixture {
  TempDir dir;
  Store store{dir / "p.db"};
  RunSettings settings = small_settings(Emotion::Anger, 8, 20);
  Surrogate net = Surrogate::train(Emotion::Anger, starter_samples(Emotion::Anger, default_controls()), test::kControlCount,
                                   [] { TrainOptions t; t.max_epochs = 20; return t; }(), nullptr);
};

// Replies with eight ratings ("ok" lines) for `good` generations, then with `bad`.
std::string rater_body(int good, const std::string& bad, const std::string& done_file = "/dev/null") {
  return "n=0\n"
         "while read -r line; do\n"
         "  case \"$line\" in *'\"type\":\"done\"'*) echo \"$line\" > " + done_file + "; exit 0;; esac\n"
         "  n=$((n+1))\n"
         "  if [ $n -le " + std::to_string(good) + " ]; then\n"
         "    echo '{\"ratings\":[5,6,5,5,4,5,5,5],\"decision\":\"continue\",\"add_positive\":[],\"extra\":1}'\n"
         "  else\n" + bad + "\n  fi\n"
         "done\n";
}

}  // namespace

TEST(CommandRater, RequestLineHasTheDocumentedFields) {
  const auto j = nlohmann::json::parse(CommandRater::request_line(two_candidates()));
  EXPECT_EQ(j["type"], "rate");
  EXPECT_EQ(j["emotion"], "anger");
  EXPECT_EQ(j["generation"], 3);
  EXPECT_EQ(j["controls"], (std::vector<std::string>{"AU1", "AU4"}));
  EXPECT_EQ(j["fps"], 24.0);
  EXPECT_EQ(j["frames_per_key"], 4);
  EXPECT_EQ(j["hold_frames"], 8);
  ASSERT_EQ(j["candidates"].size(), 2u);
  EXPECT_EQ(j["candidates"][1]["id"], "c2");
  EXPECT_FLOAT_EQ(j["candidates"][1]["keyframes"][1][0].get<float>(), 0.7f);
}

TEST(CommandRater, ParsesGoodRepliesAndNamesEveryFault) {
  const auto ok = CommandRater::parse_reply(
      R"({"ratings":[7,3],"decision":"satisfied","add_positive":[{"id":"c2","key":1}],"add_negative":[],"retrain":true,"note":"extra fields are fine"})",
      two_candidates());
  EXPECT_EQ(ok.ratings, (std::vector<int>{7, 3}));
  EXPECT_EQ(ok.decision, Decision::Satisfied);
  ASSERT_EQ(ok.add_positive.size(), 1u);
  EXPECT_EQ(ok.add_positive[0].id, "c2");
  EXPECT_TRUE(ok.retrain);

  EXPECT_NE(error_of("ratings: 7, 3").find("not JSON"), std::string::npos);
  EXPECT_NE(error_of("[7,3]").find("not a JSON object"), std::string::npos);
  EXPECT_NE(error_of(R"({"decision":"continue"})").find("no \"ratings\""), std::string::npos);
  EXPECT_NE(error_of(R"({"ratings":[7],"decision":"continue"})").find("expected 2 ratings, got 1"), std::string::npos);
  EXPECT_NE(error_of(R"({"ratings":[7,11],"decision":"continue"})").find("not in 1..10"), std::string::npos);
  EXPECT_NE(error_of(R"({"ratings":[7,0],"decision":"continue"})").find("not in 1..10"), std::string::npos);
  EXPECT_NE(error_of(R"({"ratings":[7,2.5],"decision":"continue"})").find("not a whole number"), std::string::npos);
  EXPECT_NE(error_of(R"({"ratings":[7,"x"],"decision":"continue"})").find("not a number"), std::string::npos);
  EXPECT_NE(error_of(R"({"ratings":[7,3]})").find("no \"decision\""), std::string::npos);
  EXPECT_NE(error_of(R"({"ratings":[7,3],"decision":"maybe"})").find("\"maybe\""), std::string::npos);
  EXPECT_NE(error_of(R"({"ratings":[7,3],"decision":"continue","add_positive":[{"id":"c9","key":0}]})").find("unknown candidate \"c9\""), std::string::npos);
  EXPECT_NE(error_of(R"({"ratings":[7,3],"decision":"continue","add_negative":[{"id":"c1","key":2}]})").find("key 2"), std::string::npos);
  EXPECT_NE(error_of(R"({"ratings":[7,3],"decision":"continue","retrain":"yes"})").find("retrain"), std::string::npos);
  EXPECT_NE(error_of("{}").find("generation 3"), std::string::npos) << "errors name the generation";
}

// Issue 27 item 13: a refusal quoting the rater's text is one printable line, whatever
// the text holds (a decision "x\n" used to print a two-line refusal; NUL cut the message,
// \r and ESC reached the terminal raw).
TEST(CommandRater, ARefusalQuotingTheReplyIsOnePrintableLine) {
  struct Case {
    std::string reply, says;
  };
  const std::vector<Case> cases = {
      {R"({"ratings":[7,3],"decision":"x\n"})", R"(decision "x\n" is not continue)"},
      {R"({"ratings":[7,3],"decision":"satisfied\nforged second line"})", R"("satisfied\nforged second line")"},
      {R"({"ratings":[7,3],"decision":"a\u0000b"})", R"("a\x00b")"},
      {R"({"ratings":[7,3],"decision":"a\rb\u001b[31m"})", R"("a\rb\x1b[31m")"},
      {R"({"ratings":[7,"\u001b]0;x\u0007"],"decision":"continue"})", R"(rating "\x1b]0;x\x07" is not a number)"},
      {R"({"ratings":[7,3],"decision":"continue","add_positive":[{"id":"c\n9","key":0}]})", R"(unknown candidate "c\n9")"},
      {"{\"ratings\":[7,3],\"decision\":\"continue\"\n\x1b[2J", "not JSON"},
  };
  for (const auto& k : cases) {
    const auto e = error_of(k.reply);
    EXPECT_NE(e.find(k.says), std::string::npos) << e;
    EXPECT_NE(e.find("rater reply for generation 3: "), std::string::npos) << e;
    for (const unsigned char ch : e) EXPECT_TRUE(ch >= 0x20 && ch != 0x7f) << "a control byte in: " << e;
  }
  // A long text is cut: the refusal stays short.
  const auto cut = error_of(R"({"ratings":[7,3],"decision":")" + std::string(100000, 'y') + R"("})");
  EXPECT_LT(cut.size(), 300u) << cut.substr(0, 300);
}

// Issue 27 item 10: without --rater-timeout an endless reply line grew until bad_alloc;
// now a line is refused at kMaxReplyBytes, in one line naming the cap.
TEST(CommandRater, AReplyLineLongerThanTheCapIsRefusedWithoutATimeout) {
  CommandRater rater("cat /dev/zero");  // no timeout; one endless line of NUL bytes
  try {
    rater.rate(two_candidates());
    FAIL() << "an endless line was taken as a reply";
  } catch (const RaterError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what, "rater reply for generation 3: a reply line longer than " +
                        std::to_string(CommandRater::kMaxReplyBytes) + " bytes refused (one JSON line per generation)");
  }
}

// ... and a stop (Ctrl-C) while the evolver waits for the rater ends the wait saying so,
// not "stopped while writing the project".
TEST(CommandRater, AStopWhileWaitingForTheRaterSaysSo) {
  std::stop_source stop;
  CommandRater rater("sleep 60", 0, stop.get_token());  // reads nothing, never replies
  std::jthread ctrl_c([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    stop.request_stop();
  });
  try {
    rater.rate(two_candidates());
    FAIL() << "a rater that never replied gave a reply";
  } catch (const RaterError& e) {
    EXPECT_EQ(std::string(e.what()), "stopped while waiting for the rater's reply to generation 3");
  }
}

TEST(CommandRater, IntegerFieldsAreRangeCheckedNotWrapped) {
  // get<int>() would turn 4294967296 into key 0, a valid reference.
  const auto big = error_of(R"({"ratings":[7,3],"decision":"continue","add_positive":[{"id":"c1","key":4294967296}]})");
  EXPECT_NE(big.find("rater reply for generation 3: \"add_positive\" key 4294967296 is not in 0..1"), std::string::npos)
      << big;
  const auto negative = error_of(R"({"ratings":[7,3],"decision":"continue","add_negative":[{"id":"c2","key":-1}]})");
  EXPECT_NE(negative.find("\"add_negative\" key -1 is not in 0..1"), std::string::npos) << negative;
  const auto huge = error_of(R"({"ratings":[7,3],"decision":"continue","add_positive":[{"id":"c1","key":18446744073709551615}]})");
  EXPECT_NE(huge.find("key 18446744073709551615 is not in 0..1"), std::string::npos) << huge;
  EXPECT_NE(error_of(R"({"ratings":[7,4294967303],"decision":"continue"})").find("rating 4294967303 is not in 1..10"),
            std::string::npos);
}

TEST(CommandRater, NumbersJsonCannotHoldAreARaterErrorNamingTheGeneration) {
  // 1e400 overflows a double: the JSON library raises out_of_range, which must come out
  // as the rater's error (so the CLI adds the --resume hint), not as a stray exception.
  for (const std::string reply : {R"({"ratings":[1e400,3],"decision":"continue"})",
                                  R"({"ratings":[7,3],"decision":"continue","add_positive":[{"id":"c1","key":-1e400}]})"}) {
    try {
      CommandRater::parse_reply(reply, two_candidates());
      ADD_FAILURE() << "accepted " << reply;
    } catch (const RaterError& e) {
      EXPECT_NE(std::string(e.what()).find("rater reply for generation 3: a number is out of range"), std::string::npos)
          << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not a RaterError: " << e.what();
    }
  }
}

TEST(CommandRater, DrivesARunToTheEndAndGetsTheDoneLine) {
  Fixture f;
  const auto done = f.dir / "done.json";
  CommandRater rater(script(f.dir, "r.sh", rater_body(2,
      "    echo '{\"ratings\":[9,5,5,5,5,5,5,5],\"decision\":\"satisfied\"}'", done.string())));
  Session session(f.settings, rater, &f.store, std::move(f.net), 0);
  const auto out = session.run();
  EXPECT_EQ(out.status, RunStatus::Converged);
  EXPECT_EQ(out.generations, 3);
  EXPECT_EQ(out.satisfaction, 9);
  EXPECT_EQ(f.store.rating_count(out.run_id), 24);
  std::ifstream in(done);
  std::string line;
  ASSERT_TRUE(std::getline(in, line)) << "the rater got no done line";
  const auto j = nlohmann::json::parse(line);
  EXPECT_EQ(j["type"], "done");
  EXPECT_EQ(j["status"], "converged");
  EXPECT_EQ(j["best"]["rating"], 9);
}

namespace {
// Runs one generation well, then lets the rater misbehave; returns the error text and
// checks that generation 1 stayed saved and the run is resumable.
std::string fails_after_one(const std::string& bad, double timeout = 0) {
  Fixture f;
  CommandRater rater(script(f.dir, "r.sh", rater_body(1, bad)), timeout);
  Session session(f.settings, rater, &f.store, std::move(f.net), 0);
  std::string what;
  try {
    session.run();
  } catch (const RaterError& e) {
    what = e.what();
  }
  EXPECT_FALSE(what.empty()) << "the bad reply was accepted";
  EXPECT_EQ(f.store.rating_count(session.run_id()), 8) << "generation 1 was lost";
  EXPECT_EQ(f.store.run(session.run_id())->status, RunStatus::Running);
  EXPECT_TRUE(f.store.last_generation(session.run_id()));
  return what;
}
}  // namespace

TEST(CommandRater, MalformedReplyIsAnErrorAndTheRunStaysSaved) {
  EXPECT_NE(fails_after_one("    echo 'I like the third one'").find("not JSON"), std::string::npos);
}

TEST(CommandRater, WrongCountIsAnError) {
  EXPECT_NE(fails_after_one("    echo '{\"ratings\":[5,5],\"decision\":\"continue\"}'").find("expected 8 ratings, got 2"),
            std::string::npos);
}

TEST(CommandRater, RatingOutOfRangeIsAnError) {
  EXPECT_NE(fails_after_one("    echo '{\"ratings\":[5,5,5,5,5,5,5,12],\"decision\":\"continue\"}'").find("12 is not in 1..10"),
            std::string::npos);
}

TEST(CommandRater, DyingRaterIsAnError) {
  const auto what = fails_after_one("    exit 3");
  EXPECT_NE(what.find("exited with status 3"), std::string::npos) << what;
  EXPECT_NE(what.find("generation 2"), std::string::npos) << what;
}

TEST(CommandRater, SilentRaterTimesOut) {
  EXPECT_NE(fails_after_one("    sleep 5", 0.3).find("did not reply to generation 2"), std::string::npos);
}

TEST(CommandRater, HugeNumberInARunIsARaterErrorAndTheRunStaysSaved) {
  const auto what = fails_after_one("    echo '{\"ratings\":[5,5,5,5,5,5,5,1e400],\"decision\":\"continue\"}'");
  EXPECT_NE(what.find("rater reply for generation 2: a number is out of range"), std::string::npos) << what;
}

TEST(CommandRater, ARaterThatNeverReadsTimesOutOnTheWrite) {
  // A request far larger than a pipe holds (64 keys of 43 controls for 8 candidates,
  // ~170 KB, as `run --genes 64` sends) to a program that never reads its stdin: the
  // write must give up at the deadline. A blocking write would hang here until the
  // program's 30 s are up (and ctest's own timeout), so returning at all is the test.
  RateRequest big;
  big.emotion = Emotion::Anger;
  big.generation = 1;
  big.controls = default_controls();
  for (int c = 0; c < 8; ++c)
    big.candidates.push_back({"c" + std::to_string(c), std::vector<std::vector<float>>(
                                  64, std::vector<float>(big.controls.size(), 0.123456f))});
  ASSERT_GT(CommandRater::request_line(big).size(), 150'000u);
  CommandRater rater("sleep 30", 0.3);
  try {
    rater.rate(big);
    FAIL() << "a rater that never read its request replied";
  } catch (const RaterError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("the rater did not reply to generation 1 within 0.3 s"), std::string::npos) << what;
    EXPECT_NE(what.find("stopped reading its input"), std::string::npos) << what;
  }
}

// Whether process `pid` has ended: gone, or a zombie nobody has reaped yet (a killed
// grandchild waits for whoever adopted it). A SIGKILL is delivered asynchronously, so this
// looks again for a while before it says no (a wait for the signal, not a time bound).
bool ended(const std::string& pid) {
  for (int tries = 0; tries < 500; ++tries) {
    std::ifstream stat("/proc/" + pid + "/stat");
    std::string line;
    if (!std::getline(stat, line)) return true;
    const auto close = line.rfind(')');
    if (close != std::string::npos && close + 2 < line.size() && line[close + 2] == 'Z') return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

std::vector<std::string> pids_in(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::vector<std::string> out;
  for (std::string p; in >> p;) out.push_back(p);
  return out;
}

// A rater that ignores SIGTERM (and so does the child it started, inheriting that) is
// ended by SIGKILL after the grace period once the run gives up on it: nothing outlives
// the CommandRater, so --rater-timeout bounds the run.
TEST(CommandRater, ARaterIgnoringSigtermIsKilledWithWhatItStarted) {
  TempDir dir;
  const auto pids = dir / "pids";
  {
    CommandRater rater(script(dir, "r.sh", "trap '' TERM\nsleep 60 &\necho $$ $! > " + pids.string() + "\nwait\n"), 0.3);
    EXPECT_THROW(rater.rate(two_candidates()), RaterError);
  }
  const auto p = pids_in(pids);
  ASSERT_EQ(p.size(), 2u) << "the rater wrote its pid and its child's";
  EXPECT_TRUE(ended(p[0])) << "the rater's shell " << p[0];
  EXPECT_TRUE(ended(p[1])) << "its background child " << p[1];
}

// A rater whose shell exits at once but leaves a background child: the child is ended too.
TEST(CommandRater, ABackgroundChildOfTheRaterDoesNotOutliveIt) {
  TempDir dir;
  const auto pids = dir / "pids";
  {
    CommandRater rater(script(dir, "r.sh", "sleep 60 </dev/null >/dev/null 2>&1 &\necho $! > " + pids.string() + "\nexit 0\n"), 5);
    try {
      rater.rate(two_candidates());
      ADD_FAILURE() << "a rater that exited replied";
    } catch (const RaterError& e) {
      EXPECT_NE(std::string(e.what()).find("exited with status 0"), std::string::npos) << e.what();
    }
  }
  const auto p = pids_in(pids);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_TRUE(ended(p[0])) << "the background child " << p[0];
}

TEST(CommandRater, ProgramThatCannotStartIsAnError) {
  Fixture f;
  CommandRater rater("/nonexistent/rater-program");
  Session session(f.settings, rater, &f.store, std::move(f.net), 0);
  try {
    session.run();
    FAIL() << "ran without a rater";
  } catch (const RaterError& e) {
    EXPECT_NE(std::string(e.what()).find("exited with status 127"), std::string::npos) << e.what();
  }
}
