// store_test.cpp — the SQLite project store: samples, surrogates and runs round-trip;
// the typed records (Draft, PendingExport, RunResult) come back as stored; a project
// made before them (tests/evolver/data/project-06a77d4.sql) opens unchanged; a process
// killed with SIGKILL in the middle of a run loses no acknowledged rating, and the run
// resumes to the same end as an uninterrupted one.
#include <gtest/gtest.h>

#include <signal.h>
#include <sqlite3.h>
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
    s.add_sample(Emotion::Fear, {std::vector<float>(test::kControlCount, 0.5f), true, "manual"});
    TrainOptions t;
    t.max_epochs = 20;
    Surrogate net = Surrogate::train(Emotion::Fear, s.samples(Emotion::Fear), test::kControlCount, t, nullptr);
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
  EXPECT_EQ(samples.back().w, std::vector<float>(test::kControlCount, 0.5f));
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
    PendingExport x;
    x.bank = "x.mienbank";
    st.set_pending_export(a, x);
    PendingExport y;
    y.bank = "y.mienbank";
    y.top_k = 2;
    st.set_pending_export(a, y);
  }
  Store st(dir / "p.db");
  const auto p = st.pending_export(a);
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->bank, "y.mienbank") << "the latest promise replaces the earlier one";
  EXPECT_EQ(p->top_k, 2);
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
    s.save_surrogate(e, Surrogate::train(e, s.samples(e), test::kControlCount, t, nullptr), {});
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
    Draft d;
    d.ratings["c7"] = 9;
    s.save_draft(run, 3, d);
    d.ratings["c7"] = 4;
    s.save_draft(run, 3, d);  // replaced, not added
    s.set_setting("studio.rig", "ict.glb");
    ManualAnimation a;
    a.emotion = Emotion::Sadness;
    a.name = "droop";
    a.keyframes = {std::vector<float>(test::kControlCount, 0.25f), std::vector<float>(test::kControlCount, 0.5f)};
    id = s.save_manual(a);
    EXPECT_GT(id, 0);
  }
  Store s(dir / "p.db");
  const auto run = s.runs().at(0).id;
  ASSERT_TRUE(s.draft(run, 3));
  EXPECT_EQ(s.draft(run, 3)->ratings, (std::map<std::string, int>{{"c7", 4}}));
  EXPECT_FALSE(s.draft(run, 2));
  EXPECT_EQ(s.setting("studio.rig"), "ict.glb");
  EXPECT_FALSE(s.setting("nothing"));
  auto a = s.manual_animation(id);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->emotion, Emotion::Sadness);
  EXPECT_EQ(a->keyframes[1], std::vector<float>(test::kControlCount, 0.5f));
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
    const std::vector<Candidate> shown{{"c5", {std::vector<float>(test::kControlCount, 0.1f), std::vector<float>(test::kControlCount, 0.7f)}, 0.5f}};
    RateReply reply;
    reply.ratings = {8};
    reply.add_positive = {{"c5", 1}};
    s.save_reply(run, Emotion::Anger, 2, shown, {0.5f}, reply);
    s.finish_run(run, RunStatus::Aborted, RunResult{});
  }
  Store s(dir / "p.db");
  EXPECT_EQ(s.run(run)->status, RunStatus::Aborted);
  const auto samples = s.samples(Emotion::Anger);
  ASSERT_EQ(samples.size(), 1u);
  EXPECT_EQ(samples[0].source, "run:" + run + "/g2/c5/k1");
  EXPECT_EQ(samples[0].w, std::vector<float>(test::kControlCount, 0.7f));
}

namespace {

GenerationReport report_of(int generation, bool ratings_only) {
  GenerationReport g;
  g.generation = generation;
  g.set_subjective({3, 7, 5});
  g.ratings_only = ratings_only;
  if (!ratings_only) {
    g.best_surrogate = 0.875;
    g.mean_surrogate = 0.25;
    g.decision = Decision::Satisfied;
    g.retrained = true;
    g.min_distance = 0.125;
    g.min_visible = 0.0625;
    g.rated_samples = 8;
  }
  return g;
}

void expect_same(const GenerationReport& a, const GenerationReport& b) {
  EXPECT_EQ(a.to_json(), b.to_json());
  EXPECT_EQ(a.ratings_only, b.ratings_only);
  EXPECT_EQ(a.decision, b.decision);
}

// The raw text of one column of one row (what is on disk), for comparing forms.
std::string column_text(const std::filesystem::path& db, const std::string& sql) {
  sqlite3* h = nullptr;
  EXPECT_EQ(sqlite3_open(db.c_str(), &h), SQLITE_OK);
  sqlite3_stmt* q = nullptr;
  std::string out;
  if (sqlite3_prepare_v2(h, sql.c_str(), -1, &q, nullptr) == SQLITE_OK && sqlite3_step(q) == SQLITE_ROW)
    out = reinterpret_cast<const char*>(sqlite3_column_text(q, 0));
  sqlite3_finalize(q);
  sqlite3_close(h);
  return out;
}

}  // namespace

// What the studio's rater, the CLI's `run --bank` and a run's end store comes back the
// same after the project is closed and opened again.
TEST(Store, TypedRecordsRoundTripAcrossReopening) {
  TempDir dir;
  Draft draft;
  draft.ratings = {{"c3", 7}, {"c9", 2}};
  draft.samples = {{"c3", 1, true}, {"c9", 0, false}};
  draft.surrogate = SurrogateSummary{12, 0.75, 0.125, 0.875, 340};
  draft.report = report_of(4, false);
  draft.also = {"c9"};
  draft.exported = DraftExport{false, {"anger-r1-g4-c3"}, "the bank is read-only"};
  PendingExport promise;
  promise.bank = "/projects/a/anger.mienbank";
  promise.top_k = 3;
  promise.min_rating = 6;
  promise.min_distance = 0.2;
  promise.bank_name = "anger set";
  RunResult result;
  result.generations = 4;
  result.ratings = 32;
  result.satisfaction = 7;
  result.best = RatedCandidate{4, "c3", 7, 0.5f, {std::vector<float>(test::kControlCount, 0.25f), std::vector<float>(test::kControlCount, 0.75f)}};
  result.history = {report_of(1, true), report_of(2, false)};
  std::string run, failed;
  {
    Store s(dir / "p.db");
    run = s.create_run(Emotion::Anger, small_settings(Emotion::Anger, 1).to_json(), "studio", 0);
    failed = s.create_run(Emotion::Fear, small_settings(Emotion::Fear, 1).to_json(), "studio", 0);
    s.save_draft(run, 4, draft);
    s.set_pending_export(run, promise);
    s.finish_run(run, RunStatus::Converged, result);
    s.finish_run(failed, RunStatus::Failed, RunResult::failed("the rig is gone"));
  }
  Store s(dir / "p.db");
  const auto d = s.draft(run, 4);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->ratings, draft.ratings);
  ASSERT_EQ(d->samples.size(), 2u);
  EXPECT_EQ(d->samples[1].id, "c9");
  EXPECT_EQ(d->samples[1].key, 0);
  EXPECT_FALSE(d->samples[1].positive);
  ASSERT_TRUE(d->surrogate);
  EXPECT_EQ(d->surrogate->to_json(), draft.surrogate->to_json());
  ASSERT_TRUE(d->report);
  expect_same(*d->report, *draft.report);
  EXPECT_EQ(d->also, draft.also);
  ASSERT_TRUE(d->exported);
  EXPECT_FALSE(d->exported->pending);
  EXPECT_EQ(d->exported->added, draft.exported->added);
  EXPECT_EQ(d->exported->error, "the bank is read-only");

  const auto p = s.pending_export(run);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->bank, promise.bank);
  EXPECT_EQ(p->top_k, 3);
  EXPECT_EQ(p->min_rating, 6);
  EXPECT_EQ(p->min_distance, 0.2);
  EXPECT_EQ(p->bank_name, "anger set");

  const auto rec = s.run(run);
  ASSERT_TRUE(rec && rec->result);
  EXPECT_EQ(rec->status, RunStatus::Converged);
  EXPECT_EQ(rec->result->generations, 4);
  EXPECT_EQ(rec->result->ratings, 32);
  EXPECT_EQ(rec->result->satisfaction, 7);
  EXPECT_EQ(rec->result->error, "");
  ASSERT_TRUE(rec->result->best);
  EXPECT_EQ(rec->result->best->id, "c3");
  EXPECT_EQ(rec->result->best->keyframes, result.best->keyframes);
  ASSERT_EQ(rec->result->history.size(), 2u);
  expect_same(rec->result->history[0], result.history[0]);
  expect_same(rec->result->history[1], result.history[1]);
  EXPECT_TRUE(rec->result->history[0].ratings_only) << "a report known from its ratings alone stays so";

  const auto f = s.run(failed);
  ASSERT_TRUE(f && f->result);
  EXPECT_EQ(f->status, RunStatus::Failed);
  EXPECT_EQ(f->result->error, "the rig is gone");
  EXPECT_TRUE(f->result->history.empty());
  const auto all = s.runs();
  ASSERT_EQ(all.size(), 2u);
  ASSERT_TRUE(all[0].result && all[1].result) << "runs() reads them too";
  EXPECT_EQ(all[0].result->satisfaction, 7);
  EXPECT_EQ(all[1].result->error, "the rig is gone");
}

// A project made by the store before the typed records and the split (the rows as that
// code wrote them: tests/evolver/data/project-06a77d4.sql) opens, reads as it was, goes
// on, and its rows keep their form when written again.
TEST(Store, AProjectMadeBeforeTheTypedRecordsOpensUnchanged) {
  TempDir dir;
  const auto db = dir / "old.db";
  {
    std::ifstream in(std::string(MIEN_SOURCE_DIR) + "/tests/evolver/data/project-06a77d4.sql");
    ASSERT_TRUE(in) << "the fixture is missing";
    std::stringstream sql;
    sql << in.rdbuf();
    sqlite3* h = nullptr;
    ASSERT_EQ(sqlite3_open(db.c_str(), &h), SQLITE_OK);
    char* err = nullptr;
    const int rc = sqlite3_exec(h, sql.str().c_str(), nullptr, nullptr, &err);
    const std::string message = err ? err : "";
    sqlite3_free(err);
    sqlite3_close(h);
    ASSERT_EQ(rc, SQLITE_OK) << message;
  }
  const std::string old_result = column_text(db, "SELECT result FROM runs WHERE id='r3'");
  const std::string old_draft = column_text(db, "SELECT state FROM drafts WHERE run_id='r3' AND generation=2");
  const std::string old_spec = column_text(db, "SELECT spec FROM pending_exports WHERE run_id='r3'");
  ASSERT_FALSE(old_result.empty() || old_draft.empty() || old_spec.empty());

  Store s(db);
  const auto runs = s.runs();
  ASSERT_EQ(runs.size(), 3u);
  EXPECT_EQ(runs[0].id, "r1");
  EXPECT_EQ(runs[0].status, RunStatus::Failed);
  EXPECT_EQ(runs[0].rater, "studio");
  ASSERT_TRUE(runs[0].result);
  EXPECT_EQ(runs[0].result->error, "run r1 could not be resumed");
  EXPECT_EQ(runs[1].id, "r2");
  EXPECT_EQ(runs[1].status, RunStatus::Limit);
  ASSERT_TRUE(runs[1].result);
  EXPECT_EQ(runs[1].result->generations, 3);
  EXPECT_EQ(runs[1].result->ratings, 24);
  EXPECT_EQ(runs[1].result->satisfaction, 4);
  ASSERT_TRUE(runs[1].result->best);
  EXPECT_EQ(runs[1].result->best->id, "c33");

  const auto& r3 = runs[2];
  ASSERT_EQ(r3.id, "r3");
  EXPECT_EQ(r3.status, RunStatus::Converged);
  ASSERT_TRUE(r3.result);
  EXPECT_EQ(r3.result->generations, 2);
  EXPECT_EQ(r3.result->ratings, 16);
  EXPECT_EQ(r3.result->satisfaction, 6);
  ASSERT_TRUE(r3.result->best);
  EXPECT_EQ(r3.result->best->id, "c22");
  EXPECT_EQ(r3.result->best->rating, 6);
  EXPECT_EQ(r3.result->best->generation, 2);
  ASSERT_EQ(r3.result->history.size(), 2u);
  EXPECT_EQ(r3.result->history[1].decision, Decision::Satisfied);
  EXPECT_FALSE(r3.result->history[1].ratings_only);

  // The run's outcome as the CLI's --json wrote it then (RunOutcome::to_json) is what
  // the typed result gives back, and the new writer writes the same figures.
  const auto out = RunOutcome::from_stored(r3, s.rated("r3"));
  EXPECT_EQ(out.to_json(), nlohmann::json::parse(old_result));
  EXPECT_EQ(out.rated.size(), 16u);
  auto figures = nlohmann::json::parse(old_result);
  figures.erase("run_id");
  figures.erase("status");
  EXPECT_EQ(r3.result->to_json(), figures);

  const auto p = s.pending_export("r3");
  ASSERT_TRUE(p);
  EXPECT_EQ(p->bank, "/tmp/oldproj/b.mienbank");
  EXPECT_EQ(p->top_k, 2);
  EXPECT_EQ(p->to_json(), nlohmann::json::parse(old_spec));

  const auto d = s.draft("r3", 2);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->ratings.at("c34"), 6);
  ASSERT_EQ(d->samples.size(), 1u);
  EXPECT_EQ(d->samples[0].key, 1);
  ASSERT_TRUE(d->exported);
  EXPECT_TRUE(d->exported->pending);
  EXPECT_EQ(d->also, std::vector<std::string>{"c33"});
  ASSERT_TRUE(d->report);
  EXPECT_EQ(d->report->generation, 2);
  ASSERT_TRUE(d->surrogate);
  EXPECT_EQ(d->surrogate->samples, 120);
  EXPECT_EQ(d->to_json(), nlohmann::json::parse(old_draft)) << "the draft is written back in the form it had";

  const auto snap = s.last_generation("r3");
  ASSERT_TRUE(snap);
  EXPECT_EQ(snap->generation, 2);
  EXPECT_EQ(snap->members.size(), 20u);
  const auto reply = s.reply("r3", 2);
  ASSERT_TRUE(reply);
  EXPECT_EQ(reply->reply.decision, Decision::Satisfied);
  EXPECT_EQ(reply->ids.size(), 8u);
  EXPECT_EQ(s.rating_count("r2"), 24);

  // It goes on: a new run beside the old ones, and the old draft written again.
  const auto next = s.create_run(Emotion::Happiness, small_settings(Emotion::Happiness, 1).to_json(), "sim", 0);
  EXPECT_EQ(next, "r4") << "run ids count the runs";
  s.save_draft("r3", 2, *d);
  EXPECT_EQ(nlohmann::json::parse(column_text(db, "SELECT state FROM drafts WHERE run_id='r3' AND generation=2")),
            nlohmann::json::parse(old_draft));
}
