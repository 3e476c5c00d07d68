// studio_test.cpp — the studio's HTTP API in process: the token, a whole run (rate,
// next, sample, retrain, satisfied, bank), bad input, resuming after a restart, a
// second client following by long poll, abort, the manual editor's store, static files,
// the frames the page plays being the runtime's own preview timeline, the run's strategy
// (mien by default, seed on request) and the controls' FACS names.
#include <gtest/gtest.h>
#include <httplib.h>

#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <future>
#include <mutex>
#include <stop_token>
#include <map>
#include <memory>
#include <thread>

#include "mien/bank/writer.hpp"
#include "mien/evolver/controls.hpp"
#include "mien/evolver/params.hpp"
#include "mien/evolver/project_lock.hpp"
#include "mien/evolver/store.hpp"
#include "mien/facs.hpp"
#include "mien/tools/preview.hpp"
#include "mien/studio/server.hpp"
#include "mien/studio/studio.hpp"
#include "../evolver/test_util.hpp"
#include "running.hpp"

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

using mien::evolver::test::TempDir;  // the evolver tests' temporary directory
using mien::studio::test::Running;

const json kSmallRun = {{"emotion", "anger"}, {"population", 30}, {"genes", 3}, {"max_generations", 4}, {"seed", 7}};

void rate_all(const Running& s, int rating) {
  const auto st = s.state();  // (not iterated as a temporary's member: it would dangle)
  for (const auto& c : st["run"]["candidates"]) s.ok("/api/rate", {{"id", c["id"]}, {"rating", rating}});
}

std::vector<std::string> ids_of(const json& state) {
  std::vector<std::string> ids;
  for (const auto& c : state["run"]["candidates"]) ids.push_back(c["id"].get<std::string>());
  return ids;
}

json wait_idle(const Running& s) {
  for (int i = 0; i < 6000; ++i) {
    auto st = s.state();
    if (st["busy"].is_null()) return st;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ADD_FAILURE() << "the studio stayed busy";
  return s.state();
}

TEST(StudioApi, EveryApiCallNeedsTheTokenAndAFailedOneChangesNothing) {
  TempDir dir;
  Running s(dir);
  s.ok("/api/run", kSmallRun);
  const auto before = s.state();
  const auto id = before["run"]["candidates"][0]["id"].get<std::string>();
  auto c = s.client();
  for (const char* path : {"/api/state", "/api/bank", "/api/stats", "/api/manual", "/api/rig.glb", "/api/bank/file"}) {
    auto none = c.Get(path);
    ASSERT_TRUE(none);
    EXPECT_EQ(none->status, 403) << path;
    auto wrong = c.Get((std::string(path) + "?token=" + std::string(32, '0')).c_str());
    EXPECT_EQ(wrong->status, 403) << path;
  }
  const json rate{{"id", id}, {"rating", 9}};
  auto r1 = c.Post("/api/rate", rate.dump(), "application/json");
  EXPECT_EQ(r1->status, 403);
  auto r2 = c.Post("/api/rate", httplib::Headers{{"X-Mien-Token", s.token() + "x"}}, rate.dump(), "application/json");
  EXPECT_EQ(r2->status, 403);
  auto r3 = c.Post("/api/abort", httplib::Headers{{"X-Mien-Token", "nope"}}, "{}", "application/json");
  EXPECT_EQ(r3->status, 403);
  EXPECT_NE(json::parse(r3->body)["error"].get<std::string>().find("token"), std::string::npos);
  const auto after = s.state();
  EXPECT_EQ(after["version"], before["version"]);
  EXPECT_TRUE(after["run"]["candidates"][0]["rating"].is_null());
  // The query parameter works as well as the header (downloads use it).
  auto q = c.Get(("/api/rig.glb?token=" + s.token()).c_str());
  ASSERT_EQ(q->status, 200);
  EXPECT_EQ(q->body.substr(0, 4), "glTF");
}

TEST(StudioApi, AWholeRunEndsWithItsVariantsInTheBankFile) {
  TempDir dir;
  Running s(dir);
  auto st = s.ok("/api/run", kSmallRun);
  ASSERT_FALSE(st["run"].is_null());
  EXPECT_EQ(st["run"]["generation"], 1);
  EXPECT_EQ(st["run"]["candidates"].size(), 8u);
  EXPECT_EQ(s.call("/api/run", &kSmallRun).first, 409);  // one active run at a time

  // Enter before all eight are rated is refused, and says which are missing.
  s.ok("/api/rate", {{"id", st["run"]["candidates"][0]["id"]}, {"rating", 4}});
  auto [code, err] = s.post("/api/next", json::object());
  EXPECT_EQ(code, 400);
  EXPECT_NE(err["error"].get<std::string>().find("unrated: 2, 3"), std::string::npos) << err.dump();
  rate_all(s, 5);
  const auto gen1 = ids_of(s.state());
  st = s.ok("/api/next", json::object());
  EXPECT_EQ(st["run"]["generation"], 2);
  EXPECT_TRUE(st.contains("next_ms"));
  EXPECT_NE(ids_of(st), gen1);
  for (const auto& c : st["run"]["candidates"]) EXPECT_TRUE(c["rating"].is_null());

  // A face sample, then retraining on it; the new surrogate's figures are shown.
  const auto c0 = st["run"]["candidates"][0]["id"].get<std::string>();
  st = s.ok("/api/sample", {{"id", c0}, {"key", 2}, {"positive", true}});
  ASSERT_EQ(st["run"]["samples"].size(), 1u);
  EXPECT_EQ(s.post("/api/sample", json{{"id", c0}, {"key", 3}, {"positive", true}}).first, 400);  // 3 keys
  const auto old_sur = st["run"]["surrogate"]["id"].get<int>();
  s.ok("/api/retrain", json::object());
  st = wait_idle(s);
  ASSERT_TRUE(st["error"].is_null()) << st["error"];
  EXPECT_TRUE(st["run"]["surrogate"]["retrained"].get<bool>());
  const auto retrained_id = st["run"]["surrogate"]["id"].get<std::int64_t>();
  EXPECT_GT(retrained_id, old_sur);
  EXPECT_EQ(st["run"]["surrogate"]["samples"], 1001);
  EXPECT_GT(st["run"]["surrogate"]["auc"].get<double>(), 0.5);

  const auto ids = ids_of(st);
  for (std::size_t i = 0; i < ids.size(); ++i) s.ok("/api/rate", {{"id", ids[i]}, {"rating", i == 3 ? 9 : 6}});
  st = s.ok("/api/satisfied", {{"also", {ids[5]}}});
  EXPECT_TRUE(st["run"].is_null());
  ASSERT_EQ(st["last_result"]["status"], "converged");
  const auto added = st["last_result"]["added"];
  ASSERT_EQ(added.size(), 2u);
  EXPECT_NE(added[0].get<std::string>().find(ids[3]), std::string::npos);  // the best first
  EXPECT_NE(added[1].get<std::string>().find(ids[5]), std::string::npos);

  const auto spec = mien::bank::load_bank(dir / "p.mienbank");
  const auto& v = spec.emotions.at(mien::Emotion::Anger);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[0].rating, 9.0f);
  EXPECT_EQ(v[0].provenance.rater, "studio");
  EXPECT_EQ(v[0].provenance.generation, 2u);
  EXPECT_EQ(v[0].keyframes.size(), 3u);

  auto bank = s.call("/api/bank").second;
  ASSERT_EQ(bank["emotions"]["anger"].size(), 2u);
  EXPECT_EQ(bank["emotions"]["anger"][0]["provenance"]["run_id"], st["last_result"]["run_id"]);
  EXPECT_FALSE(bank["emotions"]["anger"][0]["frames"].empty());
  auto file = s.client().Get(("/api/bank/file?token=" + s.token()).c_str());
  ASSERT_EQ(file->status, 200);
  EXPECT_EQ(file->body.substr(4, 4), "MIEN");

  // The run, its reply with the retrained surrogate, and the sample are in the store.
  mien::evolver::Store store(dir / "p.db");
  const auto runs = store.runs();
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].status, mien::evolver::RunStatus::Converged);
  EXPECT_EQ(runs[0].rater, "studio");
  EXPECT_EQ(runs[0].surrogate_id, retrained_id);
  EXPECT_EQ(store.rating_count(runs[0].id), 16);
  // The designer's sample is stored once, as given (a mien run — the default — also
  // turns clear ratings into samples of their own, so it need not be the only one).
  const std::string given = "run:" + runs[0].id + "/g2/" + c0 + "/k2";
  int from_designer = 0;
  for (const auto& smp : store.samples(mien::Emotion::Anger)) from_designer += smp.source == given && smp.positive;
  EXPECT_EQ(from_designer, 1) << given;

  // Stats: the run with two generations of history, and the emotion's ROC.
  auto stats = s.call("/api/stats").second;
  ASSERT_EQ(stats["runs"].size(), 1u);
  EXPECT_TRUE(stats["runs"][0]["converged"].get<bool>());
  EXPECT_EQ(stats["runs"][0]["history"].size(), 2u);
  EXPECT_FALSE(stats["surrogates"]["anger"]["roc"].empty());

  // Deleting a variant rewrites the bank.
  auto del = s.ok("/api/bank/delete", {{"id", added[1]}});
  EXPECT_EQ(del["emotions"]["anger"].size(), 1u);
  EXPECT_EQ(s.post("/api/bank/delete", json{{"id", "nope"}}).first, 404);
  EXPECT_EQ(mien::bank::load_bank(dir / "p.mienbank").emotions.at(mien::Emotion::Anger).size(), 1u);
}

TEST(StudioApi, BadInputGetsA4xxWithAMessageAndTheServerGoesOn) {
  TempDir dir;
  Running s(dir);
  EXPECT_EQ(s.post("/api/rate", json{{"id", "c1"}, {"rating", 5}}).first, 409);  // no run yet
  for (const json& bad : {json{{"emotion", "joyful-ish"}}, json{{"emotion", "anger"}, {"population", -3}},
                          json{{"emotion", "anger"}, {"genes", "five"}}, json{{"emotion", "anger"}, {"evolve", {"AU999"}}},
                          json{{"emotion", "anger"}, {"colour", 3}}, json::array(),
                          json{{"emotion", "anger"}, {"population", 100000}, {"genes", 64}}}) {
    auto [code, j] = s.call("/api/run", &bad);
    EXPECT_EQ(code, 400) << bad.dump();
    EXPECT_TRUE(j["error"].is_string()) << bad.dump();
  }
  // A number past the signed range is quoted as sent, not wrapped round (2^63).
  const auto huge = s.raw_post("/api/run", R"({"emotion": "anger", "population": 9223372036854775808})", 400);
  EXPECT_NE(huge["error"].get<std::string>().find("not 9223372036854775808"), std::string::npos) << huge.dump();
  // A caller's text with line breaks is escaped: the message stays one line.
  for (const json& bad : {json{{"emotion", "anger"}, {"colour\nred", 3}}, json{{"emotion", "an\rger"}},
                          json{{"emotion", "anger"}, {"strategy", "mien\nseed"}}}) {
    auto [code, j] = s.call("/api/run", &bad);
    EXPECT_EQ(code, 400) << bad.dump();
    EXPECT_EQ(j["error"].get<std::string>().find_first_of("\r\n"), std::string::npos) << j.dump();
  }
  s.ok("/api/run", kSmallRun);
  const auto id = s.state()["run"]["candidates"][0]["id"].get<std::string>();
  for (const json& bad : {json{{"id", id}, {"rating", 0}}, json{{"id", id}, {"rating", 11}},
                          json{{"id", id}, {"rating", 3.5}}, json{{"id", id}, {"rating", "x"}}, json{{"id", id}}}) {
    auto [code, j] = s.call("/api/rate", &bad);
    EXPECT_EQ(code, 400) << bad.dump();
    EXPECT_TRUE(j["error"].is_string());
  }
  auto [code, j] = s.post("/api/rate", json{{"id", "c424242"}, {"rating", 5}});
  EXPECT_EQ(code, 404);
  EXPECT_NE(j["error"].get<std::string>().find("c424242"), std::string::npos);
  EXPECT_TRUE(s.raw_post("/api/rate", "{\"id\": ", 400)["error"].get<std::string>().find("malformed JSON") == 0);
  EXPECT_NE(s.raw_post("/api/rate", std::string(2 << 20, ' '), 413)["error"].get<std::string>().find("larger"), std::string::npos);
  EXPECT_EQ(s.call("/api/state?since=abc").first, 400);
  EXPECT_EQ(s.post("/api/rig", json{{"name", "no such rig"}}).first, 404);
  EXPECT_EQ(s.call("/api/nothing-here").first, 404);
  // Still serving, nothing was rated.
  const auto st = s.state();
  EXPECT_EQ(st["run"]["generation"], 1);
  for (const auto& c : st["run"]["candidates"]) EXPECT_TRUE(c["rating"].is_null());
}

// One project, one writer: a second studio on the project is refused naming the first
// (the reproducer had both drive one run, the second's ratings replacing the first's),
// the first goes on with its run and ratings, and once it stops the project opens again.
TEST(StudioApi, ASecondStudioOnTheProjectIsRefusedNamingTheFirstWhichKeepsItsRun) {
  TempDir dir;
  mien::studio::StudioOptions so;
  so.project = dir / "p.db";
  so.bank = dir / "p.mienbank";
  std::vector<std::string> ids;
  {
    Running s(dir);
    s.ok("/api/run", kSmallRun);
    ids = ids_of(s.state());
    for (int i = 0; i < 3; ++i) s.ok("/api/rate", {{"id", ids[static_cast<std::size_t>(i)]}, {"rating", 3}});
    try {
      mien::studio::Studio second(so);
      ADD_FAILURE() << "a second studio opened the project";
    } catch (const mien::evolver::ProjectBusy& e) {
      const std::string why = e.what();
      EXPECT_NE(why.find("the project is open for writing by pid " + std::to_string(::getpid()) + " ("),
                std::string::npos)
          << why;
      EXPECT_NE(why.find(" UTC"), std::string::npos) << why;
      EXPECT_EQ(why.find('\n'), std::string::npos) << why;
    }
    // The first studio's acknowledged ratings are its own.
    const auto st = s.state();
    for (int i = 0; i < 3; ++i) EXPECT_EQ(st["run"]["candidates"][i]["rating"], 3) << i;
  }
  Running again(dir);
  const auto st = wait_idle(again);
  EXPECT_EQ(ids_of(st), ids);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(st["run"]["candidates"][i]["rating"], 3) << i;
}

TEST(StudioApi, ARestartResumesTheSameGenerationWithItsRatingsSamplesAndSurrogate) {
  TempDir dir;
  std::vector<std::string> ids;
  json sur;
  {
    Running s(dir);
    s.ok("/api/run", kSmallRun);
    rate_all(s, 4);
    s.ok("/api/next", json::object());
    const auto st = s.state();
    ids = ids_of(st);
    for (int i = 0; i < 3; ++i) s.ok("/api/rate", {{"id", ids[static_cast<std::size_t>(i)]}, {"rating", 7 + i}});
    s.ok("/api/sample", {{"id", ids[1]}, {"key", 0}, {"positive", false}});
    s.ok("/api/retrain", json::object());
    sur = wait_idle(s)["run"]["surrogate"];
    ASSERT_TRUE(sur["retrained"].get<bool>());
  }  // the server stops here, mid-generation
  Running s(dir);
  const auto st = wait_idle(s);  // resumed on the run's worker
  ASSERT_FALSE(st["run"].is_null());
  EXPECT_EQ(st["run"]["generation"], 2);
  EXPECT_EQ(ids_of(st), ids);
  EXPECT_EQ(st["run"]["candidates"][0]["rating"], 7);
  EXPECT_EQ(st["run"]["candidates"][2]["rating"], 9);
  EXPECT_TRUE(st["run"]["candidates"][3]["rating"].is_null());
  ASSERT_EQ(st["run"]["samples"].size(), 1u);
  EXPECT_EQ(st["run"]["samples"][0]["positive"], false);
  EXPECT_EQ(st["run"]["surrogate"]["id"], sur["id"]);
  EXPECT_TRUE(st["run"]["surrogate"]["retrained"].get<bool>());
  // The stats of the running run have generation 1's figures, surrogate included.
  const auto stats = s.call("/api/stats").second;
  ASSERT_EQ(stats["runs"][0]["history"].size(), 1u);
  EXPECT_EQ(stats["runs"][0]["status"], "running");
  EXPECT_GT(stats["runs"][0]["history"][0]["best_surrogate"].get<double>(), 0.0);
  // It goes on from there, breeding with the retrained surrogate.
  rate_all(s, 5);
  EXPECT_EQ(s.ok("/api/next", json::object())["run"]["generation"], 3);
  mien::evolver::Store store(dir / "p.db");
  EXPECT_EQ(store.runs()[0].surrogate_id, sur["id"].get<std::int64_t>());
}

// Rate generation 1, go on, stop the studio, start it again and finish the run: the
// stats keep every generation's figures, not only those rated after the restart.
TEST(StudioApi, StatsKeepEveryGenerationOfARunFinishedAfterARestart) {
  TempDir dir;
  {
    Running s(dir);
    s.ok("/api/run", kSmallRun);
    rate_all(s, 4);
    EXPECT_EQ(s.ok("/api/next", json::object())["run"]["generation"], 2);
  }  // the server stops here, on generation 2
  Running s(dir);
  ASSERT_EQ(wait_idle(s)["run"]["generation"], 2);
  rate_all(s, 6);
  s.ok("/api/satisfied", json::object());
  const auto stats = s.call("/api/stats").second;
  ASSERT_EQ(stats["runs"].size(), 1u);
  const auto& run = stats["runs"][0];
  EXPECT_EQ(run["status"], "converged");
  EXPECT_EQ(run["generations"], 2);
  EXPECT_EQ(run["ratings"], 16);
  ASSERT_EQ(run["history"].size(), 2u) << run["history"].dump();
  EXPECT_EQ(run["history"][0]["generation"], 1);
  EXPECT_EQ(run["history"][0]["best_subjective"], 4);
  EXPECT_GT(run["history"][0]["best_surrogate"].get<double>(), 0.0) << "generation 1's full report";
  EXPECT_EQ(run["history"][1]["generation"], 2);
  EXPECT_EQ(run["history"][1]["best_subjective"], 6);
}

TEST(StudioApi, ASecondClientSeesTheFirstOnesRatingByLongPoll) {
  TempDir dir;
  Running s(dir);
  s.ok("/api/run", kSmallRun);
  const auto st = s.state();
  const auto v = st["version"].get<std::uint64_t>();
  json seen;
  std::thread tab2([&] { seen = s.call("/api/state?since=" + std::to_string(v)).second; });
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  s.ok("/api/rate", {{"id", st["run"]["candidates"][4]["id"]}, {"rating", 8}});
  tab2.join();
  EXPECT_GT(seen["version"].get<std::uint64_t>(), v);
  EXPECT_EQ(seen["run"]["candidates"][4]["rating"], 8);
}

TEST(StudioApi, AbortEndsTheRunWithoutInventingRatings) {
  TempDir dir;
  Running s(dir);
  s.ok("/api/run", kSmallRun);
  s.ok("/api/rate", {{"id", s.state()["run"]["candidates"][0]["id"]}, {"rating", 3}});
  const auto st = s.ok("/api/abort", json::object());
  EXPECT_TRUE(st["run"].is_null());
  EXPECT_EQ(st["last_result"]["status"], "aborted");
  mien::evolver::Store store(dir / "p.db");
  EXPECT_EQ(store.runs()[0].status, mien::evolver::RunStatus::Aborted);
  EXPECT_EQ(store.rating_count(store.runs()[0].id), 0);
  EXPECT_FALSE(fs::exists(dir / "p.mienbank"));
  s.ok("/api/run", kSmallRun);  // a new run can start
}

TEST(StudioApi, TheStrategyIsRecordedMienByDefaultAndABadOneIsRefused) {
  TempDir dir;
  Running s(dir);
  // The start screen's defaults are the mien strategy's, and each strategy's population.
  const auto st0 = s.state();
  EXPECT_EQ(st0["defaults"]["strategy"], "mien");
  EXPECT_EQ(st0["defaults"]["population"], mien::evolver::kMienDefaultPopulation);
  EXPECT_EQ(st0["strategies"]["mien"]["population"], mien::evolver::kMienDefaultPopulation);
  EXPECT_EQ(st0["strategies"]["seed"]["population"], mien::evolver::GaParams{}.population);

  // A bad strategy: 400 naming it, and nothing starts or changes.
  for (const json& bad : {json{{"emotion", "anger"}, {"strategy", "darwin"}}, json{{"emotion", "anger"}, {"strategy", 3}},
                          json{{"emotion", "anger"}, {"strategy", "Seed "}}}) {
    auto [code, j] = s.call("/api/run", &bad);
    EXPECT_EQ(code, 400) << bad.dump();
    ASSERT_TRUE(j["error"].is_string()) << bad.dump();
    EXPECT_NE(j["error"].get<std::string>().find("strategy"), std::string::npos) << j.dump();
  }
  {
    auto [code, j] = s.call("/api/run", &kSmallRun);  // (just to be sure the bad ones left no run)
    ASSERT_EQ(code, 200) << j.dump();
    s.ok("/api/abort", json::object());
  }
  mien::evolver::Store store(dir / "p.db");
  ASSERT_EQ(store.runs().size(), 1u) << "a refused start stores no run";

  // seed, as asked: in the run's params (state and store), the stats and the run list.
  auto seed_run = kSmallRun;
  seed_run["strategy"] = "seed";
  auto st = s.ok("/api/run", seed_run);
  ASSERT_FALSE(st["run"].is_null());
  EXPECT_EQ(st["run"]["strategy"], "seed");
  EXPECT_EQ(st["run"]["params"]["strategy"], "seed");
  EXPECT_EQ(st["run"]["population"], 30);
  const auto seed_id = st["run"]["id"].get<std::string>();
  EXPECT_EQ(store.run(seed_id)->params["strategy"], "seed");
  s.ok("/api/abort", json::object());
  const auto before = s.state();

  // A bad strategy while idle changes nothing (version, runs).
  const json bad{{"emotion", "anger"}, {"strategy", "random"}};
  EXPECT_EQ(s.call("/api/run", &bad).first, 400);
  EXPECT_EQ(s.state()["version"], before["version"]);
  EXPECT_EQ(store.runs().size(), 2u);

  // No strategy: mien; no population: the mien default for a mien run, 100 for seed.
  // (Only the parameters are checked: the runs are aborted at once.)
  st = s.ok("/api/run", {{"emotion", "anger"}, {"genes", 2}, {"max_generations", 2}, {"seed", 3}});
  EXPECT_EQ(st["run"]["strategy"], "mien");
  EXPECT_EQ(st["run"]["params"]["strategy"], "mien");
  EXPECT_EQ(st["run"]["params"]["population"], mien::evolver::kMienDefaultPopulation);
  const auto mien_id = st["run"]["id"].get<std::string>();
  s.ok("/api/abort", json::object());
  st = s.ok("/api/run", {{"emotion", "anger"}, {"strategy", "seed"}, {"genes", 2}, {"max_generations", 2}});
  EXPECT_EQ(st["run"]["params"]["population"], 100);
  s.ok("/api/abort", json::object());
  EXPECT_EQ(store.run(mien_id)->params["strategy"], "mien");

  const auto stats = s.call("/api/stats").second;
  std::map<std::string, std::string> strategy_of;
  for (const auto& r : stats["runs"]) strategy_of[r["id"].get<std::string>()] = r["strategy"].get<std::string>();
  EXPECT_EQ(strategy_of[seed_id], "seed");
  EXPECT_EQ(strategy_of[mien_id], "mien");
}

TEST(StudioApi, TheControlsComeWithTheirFacsNames) {
  TempDir dir;
  Running s(dir);
  const auto st = s.state();
  const auto& names = st["facs_names"];
  ASSERT_TRUE(names.is_object());
  EXPECT_EQ(names["AU12"], "lip corner puller");
  EXPECT_EQ(names["AU1"], "inner brow raiser");
  EXPECT_EQ(names["AU4"], "brow lowerer");
  // Every control has one, as in mien::facs::kDefaultControls.
  for (const auto& c : st["controls"]) {
    const auto code = c.get<std::string>();
    ASSERT_TRUE(names.contains(code)) << code;
    const int i = mien::facs::default_control_index(code);
    ASSERT_GE(i, 0) << code;
    EXPECT_EQ(names[code].get<std::string>(), std::string(mien::facs::kDefaultControls[static_cast<std::size_t>(i)].facs_name));
  }
  EXPECT_EQ(names.size(), st["controls"].size());
}

TEST(StudioApi, TheGenerationLimitEndsTheRun) {
  TempDir dir;
  Running s(dir);
  auto run = kSmallRun;
  run["max_generations"] = 2;
  s.ok("/api/run", run);
  rate_all(s, 5);
  EXPECT_EQ(s.ok("/api/next", json::object())["run"]["generation"], 2);
  rate_all(s, 5);
  const auto st = s.ok("/api/next", json::object());
  EXPECT_TRUE(st["run"].is_null());
  EXPECT_EQ(st["last_result"]["status"], "limit");
}

TEST(StudioApi, ManualAnimationsAreStoredEditedAndExportedTaggedManual) {
  TempDir dir;
  Running s(dir);
  json keys = json::array();
  for (int k = 0; k < 2; ++k) {
    json row = json::array();
    for (int c = 0; c < mien::evolver::test::kControlCount; ++c) row.push_back(c == 9 ? 0.4 * (k + 1) : 0.0);  // AU12
    keys.push_back(row);
  }
  auto saved = s.ok("/api/manual", {{"emotion", "happiness"}, {"name", "smile"}, {"keyframes", keys}});
  const auto id = saved["animation"]["id"].get<int>();
  EXPECT_GT(id, 0);
  keys[1][9] = 1.0;
  s.ok("/api/manual", {{"id", id}, {"emotion", "happiness"}, {"name", "big smile"}, {"keyframes", keys}});
  auto list = s.call("/api/manual").second["animations"];
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0]["name"], "big smile");
  EXPECT_DOUBLE_EQ(list[0]["keyframes"][1][9].get<double>(), 1.0);
  for (const json& bad : {json{{"emotion", "happiness"}, {"name", "x"}, {"keyframes", json::array()}},
                          json{{"emotion", "happiness"}, {"name", ""}, {"keyframes", keys}},
                          json{{"emotion", "neutral"}, {"name", "x"}, {"keyframes", keys}},
                          json{{"emotion", "happiness"}, {"name", "x"}, {"keyframes", {{0.5, 0.5}}}},
                          json{{"emotion", "happiness"}, {"name", "x"}, {"keyframes", {json::array({1.5})}}}}) {
    EXPECT_EQ(s.call("/api/manual", &bad).first, 400) << bad.dump();
  }
  EXPECT_EQ(s.post("/api/manual", json{{"id", 99}, {"emotion", "happiness"}, {"name", "x"}, {"keyframes", keys}}).first, 404);

  const auto ex = s.ok("/api/manual/export", {{"id", id}});
  const auto bank_id = ex["bank_id"].get<std::string>();
  EXPECT_EQ(ex["animation"]["exported"], bank_id);
  const auto spec = mien::bank::load_bank(dir / "p.mienbank");
  const auto& v = spec.emotions.at(mien::Emotion::Happiness).at(0);
  EXPECT_EQ(v.id, bank_id);
  EXPECT_TRUE(v.provenance.manual);
  EXPECT_EQ(v.provenance.strategy, "manual");
  EXPECT_NEAR(v.keyframes[1][9], 1.0f, 1e-4f);

  s.ok("/api/manual/delete", {{"id", id}});
  EXPECT_TRUE(s.call("/api/manual").second["animations"].empty());
  EXPECT_EQ(s.post("/api/manual/delete", json{{"id", id}}).first, 404);
}

// Export twice adds one variant (the second answers "already"); the editor's "exported"
// follows the bank: gone once the variant is deleted there, and a changed animation
// exports anew.
TEST(StudioApi, ManualExportOfAnUnchangedAnimationAddsNoDuplicateAndExportedFollowsTheBank) {
  TempDir dir;
  Running s(dir);
  json keys = json::array();
  for (int k = 0; k < 2; ++k) {
    json row = json::array();
    for (int c = 0; c < mien::evolver::test::kControlCount; ++c) row.push_back(c == 9 ? 0.5 : 0.0);
    keys.push_back(row);
  }
  const auto id = s.ok("/api/manual", {{"emotion", "happiness"}, {"name", "smile"}, {"keyframes", keys}})["animation"]["id"];
  const auto happiness = [&] {
    const auto spec = mien::bank::load_bank(dir / "p.mienbank");
    return spec.emotions.contains(mien::Emotion::Happiness) ? spec.emotions.at(mien::Emotion::Happiness).size() : 0u;
  };
  const auto exported = [&] { return s.call("/api/manual").second["animations"].at(0)["exported"]; };

  const auto first = s.ok("/api/manual/export", {{"id", id}});
  EXPECT_FALSE(first["already"].get<bool>());
  const auto bank_id = first["bank_id"].get<std::string>();
  const auto version = s.state()["version"];
  const auto again = s.ok("/api/manual/export", {{"id", id}});
  EXPECT_TRUE(again["already"].get<bool>());
  EXPECT_EQ(again["bank_id"], bank_id);
  EXPECT_NE(again["message"].get<std::string>().find(bank_id), std::string::npos) << again["message"];
  EXPECT_EQ(happiness(), 1u) << "the second export added nothing";
  EXPECT_EQ(s.state()["version"], version) << "nothing changed";
  EXPECT_EQ(exported(), bank_id);

  s.ok("/api/bank/delete", {{"id", bank_id}});
  EXPECT_TRUE(exported().is_null()) << "deleted from the bank: the editor no longer says it is there";
  const auto back = s.ok("/api/manual/export", {{"id", id}});
  EXPECT_FALSE(back["already"].get<bool>()) << "a deleted variant is exported anew";
  EXPECT_EQ(happiness(), 1u);
  EXPECT_EQ(exported(), back["bank_id"]);

  keys[1][9] = 1.0;
  s.ok("/api/manual", {{"id", id}, {"emotion", "happiness"}, {"name", "smile"}, {"keyframes", keys}});
  EXPECT_TRUE(exported().is_null()) << "changed since its export";
  const auto changed = s.ok("/api/manual/export", {{"id", id}});
  EXPECT_FALSE(changed["already"].get<bool>());
  EXPECT_NE(changed["bank_id"], back["bank_id"]);
  EXPECT_EQ(happiness(), 2u) << "the changed animation is a second variant";
}

TEST(StudioApi, FramesAreTheRuntimePreviewTimelineOnTheRig) {
  TempDir dir;
  Running s(dir);
  const auto st = s.ok("/api/run", kSmallRun);
  const auto& run = st["run"];
  const auto& controls = st["controls"];
  const auto& targets = st["targets"];
  ASSERT_EQ(targets, controls);  // the default head has one target per control
  const mien::Timing timing{run["fps"].get<float>(), static_cast<std::uint16_t>(run["frames_per_key"].get<int>()),
                            static_cast<std::uint16_t>(run["hold_frames"].get<int>())};
  for (const auto& c : run["candidates"]) {
    std::vector<float> flat;
    for (const auto& k : c["keyframes"])
      for (const auto& w : k) flat.push_back(w.get<float>());
    const std::size_t keys = c["keyframes"].size();
    const auto& frames = c["frames"];
    EXPECT_EQ(frames.size(), static_cast<std::size_t>(std::lround(mien::preview_cycle_seconds(keys, timing) * timing.fps)));
    std::vector<float> w(controls.size());
    for (std::size_t f = 0; f < frames.size(); ++f) {
      mien::sample_preview(flat, keys, controls.size(), timing, static_cast<float>(f) / timing.fps, true, w);
      for (std::size_t t = 0; t < w.size(); ++t) ASSERT_NEAR(frames[f][t].get<float>(), w[t], 1.1e-4f) << f << "/" << t;
    }
    EXPECT_EQ(c["keys"].size(), keys);
  }
  // The editor's preview is sampled the same way.
  json one = json::array();
  one.push_back(json::array());
  for (int i = 0; i < mien::evolver::test::kControlCount; ++i) one[0].push_back(i == 2 ? 1.0 : 0.0);
  const auto p = s.ok("/api/preview", {{"keyframes", one}});
  EXPECT_EQ(p["frames"].size(), static_cast<std::size_t>(std::lround(mien::preview_cycle_seconds(1, timing) * timing.fps)));
  EXPECT_EQ(p["frames"][0][2], 0.0);   // starts at neutral
  EXPECT_EQ(p["frames"][4][2], 1.0);   // reaches the key after frames_per_key
}

TEST(StudioApi, StaticFilesComeFromTheWebRootAndNothingOutsideIt) {
  TempDir dir;
  Running s(dir);
  auto c = s.client();
  auto index = c.Get("/");
  ASSERT_TRUE(index);
  EXPECT_EQ(index->status, 200);
  EXPECT_NE(index->body.find("<html"), std::string::npos);
  auto three = c.Get("/vendor/three/three.module.js");
  ASSERT_EQ(three->status, 200);
  EXPECT_NE(three->get_header_value("Content-Type").find("javascript"), std::string::npos);
  EXPECT_EQ(c.Get("/vendor/three/addons/loaders/GLTFLoader.js")->status, 200);
  for (const char* p : {"/../CMakeCache.txt", "/vendor/../../CMakeCache.txt", "/%2e%2e/CMakeCache.txt",
                        "/..%2fCMakeCache.txt", "/no-such-file.js"}) {
    auto r = c.Get(p);
    ASSERT_TRUE(r) << p;
    EXPECT_GE(r->status, 400) << p;
    EXPECT_EQ(r->body.find("CMAKE"), std::string::npos) << p;
  }
}

// Chromium offers "gzip, deflate, br"; Debian's cpp-httplib would answer Brotli at its
// highest quality, seconds of CPU for three.js on every page load (server_routes.cpp,
// set_body). Files and API answers go out as they are, with one Content-Type.
TEST(StudioApi, AnswersGoOutUncompressedWhateverTheBrowserOffers) {
  TempDir dir;
  Running s(dir);
  auto c = s.client();
  c.set_decompress(false);
  const httplib::Headers offer{{"Accept-Encoding", "gzip, deflate, br"}};
  for (const std::string& path : {std::string("/vendor/three/three.module.js"), std::string("/app/main.js"),
                                  std::string("/"), "/api/state?token=" + s.token()}) {
    auto r = c.Get(path.c_str(), offer);
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 200) << path;
    EXPECT_FALSE(r->has_header("Content-Encoding")) << path << ": " << r->get_header_value("Content-Encoding");
    EXPECT_EQ(r->get_header_value_count("Content-Type"), 1u) << path;
    EXPECT_EQ(r->get_header_value("Content-Length"), std::to_string(r->body.size())) << path;
  }
  EXPECT_NE(c.Get("/vendor/three/three.module.js", offer)->body.find("three"), std::string::npos);
  EXPECT_TRUE(json::parse(c.Get(("/api/state?token=" + s.token()).c_str(), offer)->body).contains("version"));
  // a route's own error answer is kept (not replaced by the generic one)
  auto nope = c.Get(("/api/nope?token=" + s.token()).c_str(), offer);
  EXPECT_EQ(nope->status, 404);
  EXPECT_NE(nope->body.find("no API"), std::string::npos) << nope->body;
}

TEST(StudioApi, AnExportACrashInterruptedIsFinishedOnOpenWithoutDuplicates) {
  TempDir dir;
  std::string run;
  int gen = 0;
  {
    Running s(dir);
    s.ok("/api/run", kSmallRun);
    const auto st = s.state();
    rate_all(s, 6);
    const auto done = s.ok("/api/satisfied", {{"also", {st["run"]["candidates"][3]["id"]}}});
    run = done["last_result"]["run_id"].get<std::string>();
    gen = done["last_result"]["generations"].get<int>();
    ASSERT_EQ(done["last_result"]["added"].size(), 2u);
  }
  // As if the process died after the run was stored converged, before the bank write.
  fs::remove(dir / "p.mienbank");
  {
    mien::evolver::Store store(dir / "p.db");
    auto d = *store.draft(run, gen);
    d.exported = mien::evolver::DraftExport{true, {}, {}};
    store.save_draft(run, gen, d);
  }
  { Running s(dir); }
  auto spec = mien::bank::load_bank(dir / "p.mienbank");
  ASSERT_EQ(spec.emotions.at(mien::Emotion::Anger).size(), 2u) << "the best and the extra pick, as asked";
  // Interrupted again after the bank write but before the mark was cleared: no copies.
  {
    mien::evolver::Store store(dir / "p.db");
    auto d = *store.draft(run, gen);
    d.exported = mien::evolver::DraftExport{true, {}, {}};
    store.save_draft(run, gen, d);
  }
  { Running s(dir); }
  spec = mien::bank::load_bank(dir / "p.mienbank");
  EXPECT_EQ(spec.emotions.at(mien::Emotion::Anger).size(), 2u);
  { Running s(dir); }
  EXPECT_EQ(mien::bank::load_bank(dir / "p.mienbank").emotions.at(mien::Emotion::Anger).size(), 2u);
}

TEST(StudioApi, ARunThatCannotResumeIsMarkedFailedAndTheProjectStaysUsable) {
  TempDir dir;
  std::string run;
  {
    mien::evolver::Store store(dir / "p.db");
    auto settings = mien::evolver::RunSettings{};
    settings.controls = mien::evolver::default_controls();
    run = store.create_run(mien::Emotion::Fear, settings.to_json(), "studio", 999);  // no surrogate 999
  }
  Running s(dir);
  const auto st = wait_idle(s);
  EXPECT_TRUE(st["run"].is_null());
  ASSERT_TRUE(st["error"].is_string());
  EXPECT_NE(st["error"].get<std::string>().find(run), std::string::npos);
  EXPECT_NE(st["error"].get<std::string>().find("surrogate"), std::string::npos);
  mien::evolver::Store store(dir / "p.db");
  EXPECT_EQ(store.run(run)->status, mien::evolver::RunStatus::Failed);
  EXPECT_FALSE(s.ok("/api/run", kSmallRun)["run"].is_null());
}

// A test seam for the run's stop checks: the `at`-th check named `where` (any name when
// empty) tells the test, then waits there until the run's stop is requested or the
// test lets it go.
class Hold {
 public:
  Hold(std::string where, int at) : where_(std::move(where)), at_(at) {}
  mien::evolver::RunStop::Hook hook() {
    return [this](std::string_view where, const std::stop_token& token) {
      {
        std::lock_guard lk(mu_);
        if (!armed_ || (!where_.empty() && where != where_) || ++seen_ != at_) return;
      }
      // (made before mu_ is held: it runs at once, here, if the stop is already requested)
      std::stop_callback wake(token, [this] {
        std::lock_guard wl(mu_);
        cv_.notify_all();
      });
      std::unique_lock lk(mu_);
      reached_.set_value();
      cv_.wait(lk, [&] { return token.stop_requested() || released_; });
    };
  }
  void arm() {
    std::lock_guard lk(mu_);
    armed_ = true;
  }
  // True once the seam is reached (a guard against hanging, not a time bound).
  bool wait_reached() { return reached_future_.wait_for(std::chrono::minutes(5)) == std::future_status::ready; }
  void release() {
    std::lock_guard lk(mu_);
    released_ = true;
    cv_.notify_all();
  }

 private:
  std::string where_;
  int at_;
  std::mutex mu_;
  std::condition_variable cv_;
  bool armed_ = false, released_ = false;
  int seen_ = 0;
  std::promise<void> reached_;
  std::future<void> reached_future_ = reached_.get_future();
};

// Abort while generation 2 of a 2,000-member run is being bred (held mid-loop by the
// seam until the abort's stop arrives): a 200 with the run ended aborted, generation
// 1's ratings kept, generation 2 never stored or shown.
TEST(StudioApi, AnAbortWhileAGenerationIsBredEndsTheRunThere) {
  TempDir dir;
  Hold hold("breeding", 4);  // inside next_generation's loop
  Running s(dir, hold.hook());
  const json run = {{"emotion", "anger"}, {"population", 2000}, {"genes", 3}, {"max_generations", 5}, {"seed", 3}};
  s.ok("/api/run", run);
  rate_all(s, 5);
  hold.arm();
  std::pair<int, json> next;
  std::thread tab([&] { next = s.post("/api/next", json::object()); });
  const bool reached = hold.wait_reached();
  if (!reached) hold.release();
  ASSERT_TRUE(reached) << "the breeding loop never checked the stop";
  EXPECT_EQ(s.state()["busy"], "breeding");
  const auto [status, st] = s.post("/api/abort", json::object());
  tab.join();
  EXPECT_EQ(status, 200) << st.dump();
  EXPECT_TRUE(st["run"].is_null());
  EXPECT_TRUE(st["busy"].is_null());
  EXPECT_EQ(st["last_result"]["status"], "aborted");
  EXPECT_EQ(st["last_result"]["generations"], 1);
  EXPECT_EQ(next.first, 200) << "the /api/next that was waiting answers too";
  mien::evolver::Store store(dir / "p.db");
  const auto id = store.runs()[0].id;
  EXPECT_EQ(store.runs()[0].status, mien::evolver::RunStatus::Aborted);
  EXPECT_EQ(store.rating_count(id), 8);
  EXPECT_EQ(store.last_generation(id)->generation, 1);
  EXPECT_FALSE(s.ok("/api/run", kSmallRun)["run"].is_null()) << "a new run can start";
}

// A studio opened on a project whose run was left active answers while that run is
// being resumed (the seam holds the resume at its first stop check): the state says
// "resuming"; let go, the run is back on its generation. Stopping a studio during the
// resume leaves the run stored to resume the next time.
TEST(StudioApi, AStudioAnswersWhileItResumesARunAndStopsDuringTheResume) {
  TempDir dir;
  std::vector<std::string> ids;
  std::string run_id;
  {
    Running s(dir);
    const auto st = s.ok("/api/run", kSmallRun);
    ids = ids_of(st);
    run_id = st["run"]["id"].get<std::string>();
    s.ok("/api/rate", {{"id", ids[0]}, {"rating", 8}});
  }
  {
    Hold hold("", 1);
    hold.arm();
    Running s(dir, hold.hook());
    const bool reached = hold.wait_reached();
    if (!reached) hold.release();
    ASSERT_TRUE(reached);
    const auto [status, st] = s.call("/api/state");  // the resume is held: not finished
    EXPECT_EQ(status, 200);
    EXPECT_EQ(st["busy"], "resuming");
    ASSERT_FALSE(st["run"].is_null());
    EXPECT_EQ(st["run"]["id"], run_id);
    EXPECT_TRUE(st["run"]["generation"].is_null());
    EXPECT_EQ(s.post("/api/run", kSmallRun).first, 409) << "one run at a time, resuming included";
    s.stop();  // shutdown while resuming: the seam sees the stop
  }
  {
    mien::evolver::Store store(dir / "p.db");
    EXPECT_EQ(store.run(run_id)->status, mien::evolver::RunStatus::Running);
  }
  Hold hold("", 1);
  hold.arm();
  Running s(dir, hold.hook());
  ASSERT_TRUE(hold.wait_reached());
  EXPECT_EQ(s.state()["busy"], "resuming");
  hold.release();
  const auto st = wait_idle(s);
  EXPECT_EQ(st["run"]["generation"], 1);
  EXPECT_EQ(ids_of(st), ids);
  EXPECT_EQ(st["run"]["candidates"][0]["rating"], 8);
}

}  // namespace
