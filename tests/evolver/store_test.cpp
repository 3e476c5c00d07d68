// store_test.cpp — the SQLite project store: samples, surrogates and runs round-trip;
// a process killed with SIGKILL in the middle of a run loses no acknowledged rating,
// and the run resumes to the same end as an uninterrupted one.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "mien/evolver/session.hpp"
#include "mien/evolver/sim_rater.hpp"
#include "mien/evolver/store.hpp"
#include "test_util.hpp"

using namespace mien;
using namespace mien::evolver;
using mien::evolver::test::small_settings;
using mien::evolver::test::TempDir;

TEST(Store, SamplesSurrogatesAndRunsRoundTrip) {
  TempDir dir;
  const auto& ctl = default_controls();
  {
    Store s(dir / "p.db");
    EXPECT_EQ(s.ensure_starter(Emotion::Fear, ctl), 1000);
    EXPECT_EQ(s.ensure_starter(Emotion::Fear, ctl), 0) << "the starter set is added once";
    s.add_sample(Emotion::Fear, {std::vector<float>(39, 0.5f), true, "manual"});
    TrainOptions t;
    t.max_epochs = 20;
    Surrogate net = Surrogate::train(Emotion::Fear, s.samples(Emotion::Fear), 39, t, nullptr);
    const auto id = s.save_surrogate(Emotion::Fear, net, {{"tpr", 0.9}});
    const auto back = s.latest_surrogate(Emotion::Fear);
    ASSERT_TRUE(back);
    EXPECT_EQ(back->id, id);
    EXPECT_EQ(back->net.weights(), net.weights());
    EXPECT_EQ(back->report["tpr"], 0.9);
    EXPECT_FALSE(s.latest_surrogate(Emotion::Anger));
  }
  Store s(dir / "p.db");  // reopened
  const auto samples = s.samples(Emotion::Fear);
  ASSERT_EQ(samples.size(), 1001u);
  EXPECT_EQ(samples.back().source, "manual");
  EXPECT_EQ(samples.back().w, std::vector<float>(39, 0.5f));
  EXPECT_EQ(samples.front().w, starter_samples(Emotion::Fear, ctl).front().w);
  EXPECT_TRUE(s.samples(Emotion::Anger).empty());
}

// A promised bank export outlives the process until it is cleared, one per run.
TEST(Store, APendingExportSurvivesReopeningUntilCleared) {
  TempDir dir;
  std::string a, b;
  {
    Store st(dir / "p.db");
    a = st.create_run(Emotion::Anger, small_settings(Emotion::Anger, 1).to_json(), "sim", 0);
    b = st.create_run(Emotion::Fear, small_settings(Emotion::Fear, 1).to_json(), "sim", 0);
    st.set_pending_export(a, {{"bank", "x.mienbank"}, {"top_k", 1}});
    st.set_pending_export(a, {{"bank", "y.mienbank"}, {"top_k", 2}});
  }
  Store st(dir / "p.db");
  const auto p = st.pending_export(a);
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ((*p)["bank"], "y.mienbank") << "the latest promise replaces the earlier one";
  EXPECT_EQ((*p)["top_k"], 2);
  EXPECT_FALSE(st.pending_export(b).has_value());
  st.clear_pending_export(a);
  EXPECT_FALSE(st.pending_export(a).has_value());
}

TEST(Store, NotADatabaseIsAClearError) {
  TempDir dir;
  { std::ofstream(dir / "junk.db") << "this is not sqlite, just text that is long enough to matter............"; }
  try {
    Store s(dir / "junk.db");
    FAIL() << "opened a text file as a project";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("junk.db"), std::string::npos) << e.what();
  }
}

TEST(Store, SigkillMidRunLosesNoAcknowledgedRatingAndResumes) {
  TempDir dir;
  const auto db = dir / "p.db";
  const Emotion e = Emotion::Anger;
  auto settings = small_settings(e, 4242);
  settings.ga.max_generations = 12;
  SimUserOptions user;
  user.seed = 5;
  user.threshold = 10;
  user.patience = 100;
  {
    Store s(db);
    s.ensure_starter(e, settings.controls);
    TrainOptions t;
    t.max_epochs = 60;
    s.save_surrogate(e, Surrogate::train(e, s.samples(e), 39, t, nullptr), {});
  }

  int acks[2];
  ASSERT_EQ(pipe(acks), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // The child runs and reports each acknowledged generation: "<run> <gen> r1 r2 ...".
    ::close(acks[0]);
    try {
      Store s(db);
      auto net = s.latest_surrogate(e);
      SimRater rater(e, settings.controls, user);
      Session session(settings, rater, &s, std::move(net->net), net->id);
      const std::string id = session.run_id();
      session.run([&](const GenerationReport& g) {
        (void)g;
        std::ostringstream line;
        line << id << ' ' << g.generation;
        const auto stored = s.reply(id, g.generation);  // read back what was committed
        for (int r : stored->reply.ratings) line << ' ' << r;
        line << '\n';
        const std::string t = line.str();
        if (::write(acks[1], t.data(), t.size()) < 0) _exit(3);
        usleep(20000);  // let the parent's kill land anywhere in the next generation
      });
    } catch (...) {
      _exit(2);
    }
    _exit(0);
  }
  ::close(acks[1]);
  // Read three acknowledged generations, then kill the child wherever it is.
  std::string got;
  char buf[4096];
  int lines = 0;
  while (lines < 3) {
    const ssize_t n = ::read(acks[0], buf, sizeof buf);
    ASSERT_GT(n, 0) << "the child stopped early";
    got.append(buf, static_cast<std::size_t>(n));
    lines = static_cast<int>(std::count(got.begin(), got.end(), '\n'));
  }
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "the child finished before the kill";
  // Anything acknowledged after our three lines but before the kill counts too.
  while (true) {
    const ssize_t n = ::read(acks[0], buf, sizeof buf);
    if (n <= 0) break;
    got.append(buf, static_cast<std::size_t>(n));
  }
  ::close(acks[0]);

  Store s(db);
  std::istringstream in(got);
  std::string line, run_id;
  int acknowledged = 0;
  while (std::getline(in, line)) {
    std::istringstream l(line);
    int gen = 0;
    l >> run_id >> gen;
    std::vector<int> want;
    for (int r; l >> r;) want.push_back(r);
    const auto stored = s.reply(run_id, gen);
    ASSERT_TRUE(stored) << "generation " << gen << " was acknowledged but is missing";
    EXPECT_EQ(stored->reply.ratings, want);
    ++acknowledged;
  }
  ASSERT_GE(acknowledged, 3);
  const auto rec = s.run(run_id);
  ASSERT_TRUE(rec);
  EXPECT_EQ(rec->status, RunStatus::Running);

  // Resume to the end, and compare with the same run never interrupted.
  SimRater rater(e, settings.controls, user);
  const auto resumed = Session::resume(s, run_id, rater).run();
  EXPECT_EQ(s.run(run_id)->status, RunStatus::Limit);
  RunOutcome reference;
  {
    Store ref(dir / "ref.db");
    auto net = s.surrogate(rec->surrogate_id);
    SimRater r2(e, settings.controls, user);
    Session session(settings, r2, &ref, std::move(net->net), 0);
    reference = session.run();
  }
  EXPECT_EQ(resumed.generations, reference.generations);
  EXPECT_EQ(resumed.ratings, reference.ratings);
  ASSERT_TRUE(resumed.best && reference.best);
  EXPECT_EQ(resumed.best->keyframes, reference.best->keyframes);
  const auto a = s.rated(run_id);
  Store ref(dir / "ref.db");
  const auto b = ref.rated(reference.run_id);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].rating, b[i].rating) << i;
    EXPECT_EQ(a[i].keyframes, b[i].keyframes) << i;
  }
}

TEST(Store, DraftsSettingsAndManualAnimationsRoundTripAcrossReopening) {
  TempDir dir;
  std::int64_t id = 0;
  {
    Store s(dir / "p.db");
    const auto run = s.create_run(Emotion::Anger, small_settings(Emotion::Anger, 1).to_json(), "studio", 0);
    s.save_draft(run, 3, {{"ratings", {{"c7", 9}}}});
    s.save_draft(run, 3, {{"ratings", {{"c7", 4}}}});  // replaced, not added
    s.set_setting("studio.rig", "ict.glb");
    ManualAnimation a;
    a.emotion = Emotion::Sadness;
    a.name = "droop";
    a.keyframes = {std::vector<float>(39, 0.25f), std::vector<float>(39, 0.5f)};
    id = s.save_manual(a);
    EXPECT_GT(id, 0);
  }
  Store s(dir / "p.db");
  const auto run = s.runs().at(0).id;
  ASSERT_TRUE(s.draft(run, 3));
  EXPECT_EQ((*s.draft(run, 3))["ratings"]["c7"], 4);
  EXPECT_FALSE(s.draft(run, 2));
  EXPECT_EQ(s.setting("studio.rig"), "ict.glb");
  EXPECT_FALSE(s.setting("nothing"));
  auto a = s.manual_animation(id);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->emotion, Emotion::Sadness);
  EXPECT_EQ(a->keyframes[1], std::vector<float>(39, 0.5f));
  s.set_manual_exported(id, "sadness-manual-1");
  EXPECT_EQ(s.manual_animation(id)->exported, "sadness-manual-1");
  a->name = "deep droop";
  EXPECT_EQ(s.save_manual(*a), id);
  EXPECT_EQ(s.manual_animation(id)->name, "deep droop");
  EXPECT_EQ(s.manual_animation(id)->exported, "") << "an edited animation is no longer the exported one";
  a->id = 999;
  EXPECT_THROW(s.save_manual(*a), StoreError);
  EXPECT_EQ(s.manual_animations().size(), 1u);
  EXPECT_TRUE(s.delete_manual(id));
  EXPECT_FALSE(s.delete_manual(id));
  EXPECT_TRUE(s.manual_animations().empty());
}

// Stored projects and the studio's browser read a run's status as these words, and a
// sample taken from a run is named by where it came from.
TEST(Store, RunStatusIsStoredAsItsWordAndRunSamplesNameTheirSource) {
  const std::pair<RunStatus, const char*> words[] = {{RunStatus::Running, "running"},
                                                     {RunStatus::Converged, "converged"},
                                                     {RunStatus::Aborted, "aborted"},
                                                     {RunStatus::Limit, "limit"},
                                                     {RunStatus::Failed, "failed"}};
  for (const auto& [status, word] : words) {
    EXPECT_STREQ(to_string(status), word);
    RunStatus back = status == RunStatus::Failed ? RunStatus::Running : RunStatus::Failed;
    ASSERT_TRUE(parse_run_status(word, back)) << word;
    EXPECT_EQ(back, status);
  }
  RunStatus untouched = RunStatus::Limit;
  EXPECT_FALSE(parse_run_status("done", untouched));
  EXPECT_FALSE(parse_run_status("Converged", untouched));
  EXPECT_EQ(untouched, RunStatus::Limit);
  EXPECT_EQ(run_sample_source("r3", 2, "c17", 1), "run:r3/g2/c17/k1");

  TempDir dir;
  std::string run;
  {
    Store s(dir / "p.db");
    run = s.create_run(Emotion::Anger, small_settings(Emotion::Anger, 1).to_json(), "sim", 0);
    EXPECT_EQ(s.run(run)->status, RunStatus::Running);
    const std::vector<Candidate> shown{{"c5", {std::vector<float>(39, 0.1f), std::vector<float>(39, 0.7f)}, 0.5f}};
    RateReply reply;
    reply.ratings = {8};
    reply.add_positive = {{"c5", 1}};
    s.save_reply(run, Emotion::Anger, 2, shown, {0.5f}, reply);
    s.finish_run(run, RunStatus::Aborted, nlohmann::json::object());
  }
  Store s(dir / "p.db");
  EXPECT_EQ(s.run(run)->status, RunStatus::Aborted);
  const auto samples = s.samples(Emotion::Anger);
  ASSERT_EQ(samples.size(), 1u);
  EXPECT_EQ(samples[0].source, "run:" + run + "/g2/c5/k1");
  EXPECT_EQ(samples[0].w, std::vector<float>(39, 0.7f));
}
