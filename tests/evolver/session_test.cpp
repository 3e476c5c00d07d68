// session_test.cpp — whole IGA runs: a simulated user converges and the result lands
// in a bank that verifies; runs are reproducible from their seeds; every reply is
// stored as it is given; a run interrupted by a failing rater, or stopped from another
// thread in the middle of a long generation, resumes and ends exactly as the
// uninterrupted run did.
#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <future>
#include <mutex>
#include <stop_token>
#include <thread>

#include "mien/bank/writer.hpp"
#include "mien/evolver/bank_export.hpp"
#include "mien/evolver/session.hpp"
#include "mien/evolver/sim_rater.hpp"
#include "mien/evolver/store.hpp"
#include "test_util.hpp"

using namespace mien;
using namespace mien::evolver;
using mien::evolver::test::small_settings;
using mien::evolver::test::TempDir;

namespace {

Surrogate starter_net(Emotion e) {
  return Surrogate::train(e, starter_samples(e, default_controls()), test::kControlCount, {}, nullptr);
}

// Passes replies through from another rater, failing once `fail_at` generation comes.
class FailingRater : public Rater {
 public:
  FailingRater(Rater& inner, int fail_at) : inner_(inner), fail_at_(fail_at) {}
  RateReply rate(const RateRequest& r) override {
    if (r.generation >= fail_at_) throw RaterError("the test rater gave up");
    return inner_.rate(r);
  }
  std::string name() const override { return inner_.name(); }
 private:
  Rater& inner_;
  int fail_at_;
};

}  // namespace

TEST(Session, SimulatedUsersConvergeAndTheBestGoesIntoAVerifiedBank) {
  TempDir dir;
  Store store(dir / "project.db");
  const Emotion e = Emotion::Happiness;
  store.ensure_starter(e, default_controls());
  int converged = 0;
  for (std::uint64_t user = 1; user <= 10 && converged == 0; ++user) {
    auto s = small_settings(e, user * 31, 100);
    SimUserOptions o;
    o.seed = user;
    SimRater rater(e, s.controls, o);
    Session session(s, rater, &store, starter_net(e), 0);
    const auto out = session.run();
    ASSERT_FALSE(out.run_id.empty());
    const auto rec = store.run(out.run_id);
    ASSERT_TRUE(rec);
    EXPECT_EQ(rec->status, out.status);
    EXPECT_EQ(store.rating_count(out.run_id), out.generations * s.ga.shown);
    if (out.status != RunStatus::Converged) continue;
    ++converged;
    ASSERT_TRUE(out.best);
    EXPECT_GE(out.best->rating, rater.threshold());

    const auto bank = dir / "out.mienbank";
    ExportOptions eo;
    eo.top_k = 3;
    const auto ids = export_to_bank(bank, s, out, rater.name(), eo);
    ASSERT_GE(ids.size(), 1u);
    const auto spec = bank::load_bank(bank);  // verified on load
    ASSERT_TRUE(spec.emotions.count(e));
    const auto& v = spec.emotions.at(e).front();
    EXPECT_EQ(v.id, ids.front());
    EXPECT_EQ(v.rating, static_cast<float>(out.best->rating));
    EXPECT_EQ(v.provenance.strategy, "seed");
    EXPECT_FALSE(v.provenance.manual);
    EXPECT_EQ(v.provenance.run_id, out.run_id);
    EXPECT_EQ(v.provenance.seed, s.ga.seed);
    EXPECT_EQ(v.provenance.rater, rater.name());
    EXPECT_EQ(v.provenance.generation, static_cast<std::uint32_t>(out.best->generation));
    ASSERT_EQ(v.keyframes.size(), out.best->keyframes.size());
    for (std::size_t k = 0; k < v.keyframes.size(); ++k)
      for (std::size_t c = 0; c < v.keyframes[k].size(); ++c)
        EXPECT_NEAR(v.keyframes[k][c], out.best->keyframes[k][c], 1e-5);
    // A second export appends with fresh ids instead of overwriting.
    const auto again = export_to_bank(bank, s, out, rater.name());
    EXPECT_EQ(bank::load_bank(bank).emotions.at(e).size(), ids.size() + again.size());
    EXPECT_NE(again.front(), ids.front());
  }
  EXPECT_GT(converged, 0) << "none of 10 simulated users was satisfied";
}

TEST(Session, ReproducibleFromItsSeeds) {
  auto once = [](std::uint64_t seed) {
    auto s = small_settings(Emotion::Sadness, seed);
    SimUserOptions o;
    o.seed = 4;
    SimRater rater(Emotion::Sadness, s.controls, o);
    Session session(s, rater, nullptr, starter_net(Emotion::Sadness), 0);
    return session.run();
  };
  const auto a = once(5), b = once(5), c = once(6);
  EXPECT_EQ(a.to_json(), b.to_json());
  ASSERT_EQ(a.rated.size(), b.rated.size());
  for (std::size_t i = 0; i < a.rated.size(); ++i) EXPECT_EQ(a.rated[i].keyframes, b.rated[i].keyframes);
  EXPECT_NE(a.rated.front().keyframes, c.rated.front().keyframes);
}

TEST(Session, WithoutSurrogateNoneIsNeeded) {
  auto s = small_settings(Emotion::Anger, 3);
  s.ga.use_surrogate = false;
  SimUserOptions o;
  o.seed = 2;
  SimRater rater(Emotion::Anger, s.controls, o);
  Session session(s, rater, nullptr, Surrogate{}, 0);
  const auto out = session.run();
  for (const auto& g : out.history) EXPECT_EQ(g.best_surrogate, 0.0);
  auto s2 = small_settings(Emotion::Anger, 3);
  EXPECT_THROW(Session(s2, rater, nullptr, Surrogate{}, 0), std::invalid_argument);
}

TEST(Session, FailedRaterLeavesTheRunResumableAndResumeEndsAsUninterrupted) {
  TempDir dir;
  const Emotion e = Emotion::Surprise;
  auto s = small_settings(e, 77);
  s.ga.max_generations = 8;
  SimUserOptions o;
  o.seed = 9;
  o.threshold = 10;
  o.patience = 100;  // runs to the generation limit

  // Uninterrupted reference, in its own project.
  RunOutcome reference;
  {
    Store ref(dir / "ref.db");
    SimRater rater(e, s.controls, o);
    Session session(s, rater, &ref, starter_net(e), 0);
    reference = session.run();
  }

  Store store(dir / "p.db");
  std::string run_id;
  {
    SimRater rater(e, s.controls, o);
    FailingRater failing(rater, 4);
    Session session(s, failing, &store, starter_net(e), store.save_surrogate(e, starter_net(e), {}));
    run_id = session.run_id();
    EXPECT_THROW(session.run(), RaterError);
  }
  EXPECT_EQ(store.run(run_id)->status, RunStatus::Running);
  EXPECT_EQ(store.rating_count(run_id), 3 * s.ga.shown) << "generations 1-3 were acknowledged";
  for (int g = 1; g <= 3; ++g) ASSERT_TRUE(store.reply(run_id, g)) << g;
  EXPECT_FALSE(store.reply(run_id, 4));

  SimRater rater(e, s.controls, o);
  auto resumed = Session::resume(store, run_id, rater);
  const auto out = resumed.run();
  EXPECT_EQ(out.status, reference.status);
  EXPECT_EQ(out.generations, reference.generations);
  EXPECT_EQ(out.ratings, reference.ratings);
  ASSERT_TRUE(out.best && reference.best);
  EXPECT_EQ(out.best->keyframes, reference.best->keyframes);
  EXPECT_EQ(out.best->rating, reference.best->rating);
  // Every generation stays in the history: the three rated before the failure with the
  // figures their stored ratings give, the rest as the uninterrupted run reported them.
  ASSERT_EQ(out.history.size(), reference.history.size());
  for (std::size_t g = 0; g < out.history.size(); ++g) {
    EXPECT_EQ(out.history[g].generation, reference.history[g].generation);
    EXPECT_EQ(out.history[g].best_subjective, reference.history[g].best_subjective) << g;
    EXPECT_DOUBLE_EQ(out.history[g].mean_subjective, reference.history[g].mean_subjective) << g;
    EXPECT_EQ(out.history[g].ratings_only, g < 3) << g;
  }
  EXPECT_THROW(Session::resume(store, run_id, rater), StoreError) << "a finished run is not resumed";
  EXPECT_THROW(Session::resume(store, "r999", rater), StoreError);
}

TEST(Session, SampleAdditionsAreStoredWithTheirSourceAndRetrainReplacesTheSurrogate) {
  TempDir dir;
  Store store(dir / "p.db");
  const Emotion e = Emotion::Happiness;
  store.ensure_starter(e, default_controls());
  const auto before = store.samples(e).size();
  auto s = small_settings(e, 12);
  s.ga.max_generations = 3;
  s.train.max_epochs = 30;
  mien::evolver::test::ScriptedRater rater(5, 3);
  const auto id0 = store.save_surrogate(e, starter_net(e), {});
  Session session(s, rater, &store, starter_net(e), id0);
  const auto out = session.run();
  const auto after = store.samples(e);
  ASSERT_EQ(after.size(), before + 2 * 3) << "one positive and one negative per generation";
  EXPECT_EQ(out.status, RunStatus::Converged);
  EXPECT_TRUE(after[before].positive);
  EXPECT_FALSE(after[before + 1].positive);
  EXPECT_EQ(after[before].w, out.rated.front().keyframes[0]) << "the added face is the candidate's key";
  for (std::size_t i = before; i < after.size(); ++i)
    EXPECT_EQ(after[i].source.rfind("run:" + out.run_id + "/g", 0), 0u) << after[i].source;
  bool retrained = false;
  for (const auto& g : out.history) retrained |= g.retrained;
  EXPECT_TRUE(retrained);
  EXPECT_GT(store.run(out.run_id)->surrogate_id, id0);
}

TEST(BankExport, RefusesABankWithOtherTimingAndLeavesItUntouched) {
  TempDir dir;
  const auto path = dir / "other.mienbank";
  bank::BankSpec other;
  other.name = "other";
  other.controls = default_controls();
  other.timing.frames_per_key = 6;
  bank::VariantSpec v;
  v.id = "keep-me";
  v.keyframes = {std::vector<float>(test::kControlCount, 0.1f)};
  other.emotions[Emotion::Happiness].push_back(v);
  bank::save_bank(path, other);
  const auto before = bank::read_file(path);

  RunOutcome out;
  out.status = RunStatus::Converged;
  out.best = RatedCandidate{1, "c1", 8, 4.0f, std::vector<std::vector<float>>(5, std::vector<float>(test::kControlCount, 0.2f))};
  out.rated = {*out.best};
  EXPECT_THROW(export_to_bank(path, small_settings(Emotion::Happiness, 1), out, "sim"), bank::BankError);
  EXPECT_EQ(bank::read_file(path), before);
}

namespace {
// Rates everything 5; at generation 1 trains and stores a surrogate itself (as the
// studio does while a generation is on show) and names it in the reply; aborts at
// `abort_at` without rating.
class SelfTrainingRater : public Rater {
 public:
  SelfTrainingRater(Store& store, Emotion e, int abort_at) : store_(store), e_(e), abort_at_(abort_at) {}
  RateReply rate(const RateRequest& r) override {
    RateReply reply;
    if (r.generation >= abort_at_) {
      reply.decision = Decision::Abort;
      return reply;
    }
    reply.ratings.assign(r.candidates.size(), 5);
    if (r.generation == 1) {
      TrainOptions t;
      t.max_epochs = 20;
      int calls = 0;
      t.progress = [&](int epoch, int max) {
        ++calls;
        EXPECT_EQ(max, 20);
        EXPECT_EQ(epoch, calls);
      };
      auto net = Surrogate::train(e_, store_.samples(e_), test::kControlCount, t, nullptr);
      EXPECT_GT(calls, 0);
      trained = store_.save_surrogate(e_, net, {{"by", "rater"}});
      reply.surrogate_id = trained;
    }
    return reply;
  }
  std::string name() const override { return "self-training"; }
  std::int64_t trained = 0;

 private:
  Store& store_;
  Emotion e_;
  int abort_at_;
};
}  // namespace

TEST(Session, AReplyNamingARaterTrainedSurrogateSwitchesToItAndAnUnratedAbortStoresNoRatings) {
  TempDir dir;
  Store store(dir / "p.db");
  const Emotion e = Emotion::Fear;
  store.ensure_starter(e, default_controls());
  const auto id0 = store.save_surrogate(e, starter_net(e), {});
  SelfTrainingRater rater(store, e, 3);
  Session session(small_settings(e, 5), rater, &store, starter_net(e), id0);
  const auto out = session.run();
  EXPECT_EQ(out.status, RunStatus::Aborted);
  ASSERT_EQ(out.history.size(), 3u);
  EXPECT_TRUE(out.history[0].retrained);
  EXPECT_FALSE(out.history[1].retrained);
  EXPECT_EQ(store.run(out.run_id)->surrogate_id, rater.trained) << "the run now breeds with the rater's surrogate";
  EXPECT_EQ(store.reply(out.run_id, 1)->reply.surrogate_id, rater.trained) << "and a resume would replay it";
  EXPECT_EQ(store.rating_count(out.run_id), 16) << "generations 1 and 2; the abort rated nothing";
  EXPECT_TRUE(store.reply(out.run_id, 3)->reply.ratings.empty());
  ASSERT_TRUE(out.best);
  EXPECT_EQ(out.best->generation, 2) << "the best stays the last rated generation's";
}

TEST(BankExport, AlsoAddsExactlyTheChosenCandidatesAndManualAnimationsAreTaggedManual) {
  TempDir dir;
  const auto path = dir / "b.mienbank";
  RunOutcome out;
  out.run_id = "r9";
  out.status = RunStatus::Converged;
  auto keys = [](float w) { return std::vector<std::vector<float>>(3, std::vector<float>(test::kControlCount, w)); };
  out.rated = {{1, "c1", 4, 1.0f, keys(0.1f)}, {2, "c2", 9, 2.0f, keys(0.2f)}, {2, "c3", 3, 0.5f, keys(0.2f)}};
  out.best = out.rated[1];
  ExportOptions eo;
  eo.also = {"c3", "c2"};  // c2 is the best: not added twice; c3 is a near copy but chosen
  const auto ids = export_to_bank(path, small_settings(Emotion::Anger, 1), out, "studio", eo);
  ASSERT_EQ(ids.size(), 2u);
  EXPECT_EQ(ids[0], "anger-r9-g2-c2");
  EXPECT_EQ(ids[1], "anger-r9-g2-c3");
  eo.also = {"c404"};
  EXPECT_THROW(export_to_bank(path, small_settings(Emotion::Anger, 1), out, "studio", eo), std::invalid_argument);

  ManualAnimation m;
  m.id = 4;
  m.emotion = Emotion::Happiness;
  m.name = "grin";
  m.keyframes = keys(0.3f);
  const auto mid = export_manual(path, RunSettings{}, m);
  EXPECT_EQ(mid, "happiness-manual-4");
  EXPECT_EQ(export_manual(path, RunSettings{}, m), "happiness-manual-4-2") << "ids stay unique";
  const auto spec = bank::load_bank(path);
  const auto& v = spec.emotions.at(Emotion::Happiness).at(0);
  EXPECT_TRUE(v.provenance.manual);
  EXPECT_EQ(v.provenance.strategy, "manual");
  EXPECT_EQ(v.rating, 0.0f);
  EXPECT_NE(v.provenance.parameters_json.find("grin"), std::string::npos);
  EXPECT_EQ(spec.emotions.at(Emotion::Anger).size(), 2u);
}

// A stop requested from another thread while a generation of 20,000 members is being
// bred ends run() there, at the next check (a test seam holds the breeding mid-loop
// until the stop is requested, so nothing depends on timing): Stopped, nothing of the
// new generation stored, the run still "running"; resume then ends it exactly as the
// uninterrupted run.
TEST(Session, AStopFromAnotherThreadEndsALongGenerationWhereItIsAndResumeEndsAsUninterrupted) {
  TempDir dir;
  const Emotion e = Emotion::Anger;
  auto s = small_settings(e, 31, 20000);
  s.ga.strategy = Strategy::Mien;
  s.ga.genes = 3;
  s.ga.max_generations = 3;
  SimUserOptions o;
  o.seed = 4;
  o.threshold = 10;
  o.patience = 100;  // runs to the generation limit

  RunOutcome reference;
  {
    Store ref(dir / "ref.db");
    SimRater rater(e, s.controls, o);
    Session session(s, rater, &ref, starter_net(e), 0);
    reference = session.run();
  }

  // The seam: the 4th check of breeding is inside next_generation's loop (after the
  // Session's check, the call's own and member 0's); it tells the test, then waits
  // until the stop has been requested.
  std::promise<void> reached;
  std::mutex mu;
  std::condition_variable cv;
  int breeding_checks = 0;
  const RunStop::Hook hook = [&](std::string_view where, const std::stop_token& token) {
    if (where != "breeding") return;
    {
      std::lock_guard lk(mu);
      if (++breeding_checks != 4) return;
    }
    // (made before mu is held: it runs at once, here, if the stop is already requested)
    std::stop_callback wake(token, [&] {
      std::lock_guard wl(mu);
      cv.notify_all();
    });
    std::unique_lock lk(mu);
    reached.set_value();
    cv.wait(lk, [&] { return token.stop_requested(); });
  };

  Store store(dir / "p.db");
  std::string run_id;
  {
    SimRater rater(e, s.controls, o);
    Session session(s, rater, &store, starter_net(e), store.save_surrogate(e, starter_net(e), {}));
    run_id = session.run_id();
    std::stop_source stop;
    std::string stopped_where;
    bool returned = false;
    std::thread worker([&] {
      try {
        session.run({}, RunStop(stop.get_token(), hook));
        returned = true;
      } catch (const Stopped& ex) {
        stopped_where = ex.where;
      }
    });
    auto arrived = reached.get_future();
    // (a guard against hanging, not a time bound: the seam is reached in generation 1's breeding)
    const bool in_breeding = arrived.wait_for(std::chrono::minutes(5)) == std::future_status::ready;
    stop.request_stop();  // from this thread, while the worker is inside the breeding loop
    worker.join();
    ASSERT_TRUE(in_breeding) << "the breeding loop never checked the stop";
    EXPECT_FALSE(returned);
    EXPECT_EQ(stopped_where, "breeding");
    std::lock_guard lk(mu);
    EXPECT_EQ(breeding_checks, 4) << "it stopped at the first check after the request";
  }
  EXPECT_EQ(store.run(run_id)->status, RunStatus::Running);
  ASSERT_TRUE(store.reply(run_id, 1));
  EXPECT_FALSE(store.reply(run_id, 2));
  EXPECT_EQ(store.last_generation(run_id)->generation, 1) << "the generation being bred was not stored";

  SimRater rater(e, s.controls, o);
  auto resumed = Session::resume(store, run_id, rater);
  const auto out = resumed.run();
  EXPECT_EQ(out.status, reference.status);
  EXPECT_EQ(out.generations, reference.generations);
  EXPECT_EQ(out.ratings, reference.ratings);
  ASSERT_TRUE(out.best && reference.best);
  EXPECT_EQ(out.best->id, reference.best->id);
  EXPECT_EQ(out.best->keyframes, reference.best->keyframes);
}

// The studio's abort while a generation is made: Session::end_aborted ends the stored
// run "aborted" with the ratings given; a run stopped while resuming is ended the same
// way from the store alone.
TEST(Session, AStoppedRunCanBeEndedAbortedKeepingItsRatings) {
  TempDir dir;
  const Emotion e = Emotion::Anger;
  auto s = small_settings(e, 8, 600);
  s.ga.strategy = Strategy::Mien;
  s.ga.max_generations = 5;
  SimUserOptions o;
  o.seed = 2;
  o.threshold = 10;
  o.patience = 100;
  Store store(dir / "p.db");
  for (bool live : {true, false}) {
    SimRater rater(e, s.controls, o);
    Session session(s, rater, &store, starter_net(e), store.save_surrogate(e, starter_net(e), {}));
    std::stop_source stop;
    int gens = 0;
    EXPECT_THROW(session.run([&](const GenerationReport&) { if (++gens == 2) stop.request_stop(); },
                             RunStop(stop.get_token())),
                 Stopped);
    const auto out = live ? session.end_aborted() : Session::end_aborted(store, session.run_id());
    EXPECT_EQ(out.status, RunStatus::Aborted);
    EXPECT_EQ(out.generations, 2);
    EXPECT_EQ(out.ratings, 2 * s.ga.shown);
    ASSERT_TRUE(out.best);
    EXPECT_EQ(out.best->generation, 2);
    const auto rec = store.run(session.run_id());
    EXPECT_EQ(rec->status, RunStatus::Aborted);
    ASSERT_TRUE(rec->result);
    EXPECT_EQ(rec->result->generations, 2);
    EXPECT_THROW(Session::resume(store, session.run_id(), rater), StoreError);
  }
}
