// study_test.cpp — participant studies kept in a project: the store keeps a study's
// design, its bank copy and every answer as it is given (across reopening), and
// `mien-evolver study create|list|report|answers` work as a designer calls them.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "../bank/run_command.hpp"
#include "mien/bank/writer.hpp"
#include "mien/facs.hpp"
#include "study_bank_spec.hpp"
#include "mien/evolver/csv.hpp"
#include "mien/evolver/store.hpp"
#include "mien/evolver/study.hpp"
#include "test_util.hpp"

namespace ev = mien::evolver::evaluation;
using mien::Emotion;
using mien::evolver::Store;
using mien::evolver::StudyRecord;
using mien::evolver::test::TempDir;

namespace {

// mien-evolver with `args`; what it printed on stdout and stderr together in `out`.
struct Run {
  int code = -1;
  std::string out;
};
Run run(const std::string& args) {
  const auto r = mien::test::run_command(std::string(MIEN_EVOLVER_EXE) + " " + args);
  return {r.exit_code, r.out + r.err};
}

using mien::evolver::test::study_bank_spec;

StudyRecord small_study() {
  StudyRecord s;
  s.name = "pilot";
  s.seed = 3;
  s.participants = 2;
  s.design.rated = {{Emotion::Anger, ev::Source::Evolved, "a1"}, {Emotion::Anger, ev::Source::Manual, "a2"}};
  s.design.pairs = {{Emotion::Anger, "a1", "a2"}};
  s.bank = {1, 2, 3, 4};
  return s;
}

TEST(StudyStore, AStudyAndItsAnswersSurviveReopeningAndAnAnswerIsNeverReplaced) {
  TempDir dir;
  const auto db = dir / "p.db";
  std::int64_t id = 0;
  {
    Store store(db);
    id = store.create_study(small_study());
    using mien::evolver::AnswerSaved;
    EXPECT_EQ(store.save_rating(id, {"p1", 0, Emotion::Anger, {6, 4, 3, 2}, 2.5}), AnswerSaved::Added);
    // The same answer again (a retried request) changes nothing; a different one is refused.
    EXPECT_EQ(store.save_rating(id, {"p1", 0, Emotion::Anger, {6, 4, 3, 2}, 2.5}), AnswerSaved::AlreadyThere);
    try {
      store.save_rating(id, {"p1", 0, Emotion::Disgust, {5, 4, 3, 2}, 1.5});
      ADD_FAILURE() << "a different answer replaced the stored one";
    } catch (const mien::evolver::AnswerConflict& e) {
      EXPECT_FALSE(e.preference);
      EXPECT_NE(std::string(e.what()).find("participant \"p1\" already answered animation 0 differently (stored: "
                                           "anger, scales 6 4 3 2, 2.500 s; given: disgust, scales 5 4 3 2, 1.500 s)"),
                std::string::npos)
          << e.what();
    }
    EXPECT_EQ(store.save_rating(id, {"p1", 1, std::nullopt, {1, 1, 1, 1}, 0.75}), AnswerSaved::Added);
    EXPECT_EQ(store.save_preference(id, {"p1", 0, ev::Source::Manual}), AnswerSaved::Added);
    EXPECT_EQ(store.save_preference(id, {"p1", 0, ev::Source::Manual}), AnswerSaved::AlreadyThere);
    EXPECT_THROW(store.save_preference(id, {"p1", 0, ev::Source::Evolved}), mien::evolver::AnswerConflict);
  }
  Store store(db);
  const auto s = store.study(id);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->name, "pilot");
  EXPECT_EQ(s->seed, 3u);
  EXPECT_EQ(s->participants, 2);
  EXPECT_EQ(s->bank, (std::vector<std::uint8_t>{1, 2, 3, 4}));
  ASSERT_EQ(s->design.rated.size(), 2u);
  EXPECT_EQ(s->design.rated[1].source, ev::Source::Manual);
  EXPECT_EQ(s->design.pairs[0].manual_id, "a2");
  const auto ratings = store.study_ratings(id);
  ASSERT_EQ(ratings.size(), 2u);
  EXPECT_EQ(ratings[0].identified, Emotion::Anger);
  EXPECT_EQ(ratings[0].scale[0], 6);
  EXPECT_DOUBLE_EQ(ratings[0].reaction_seconds, 2.5);
  EXPECT_FALSE(ratings[1].identified.has_value());  // None of the above
  const auto prefs = store.study_preferences(id);
  ASSERT_EQ(prefs.size(), 1u);
  EXPECT_EQ(prefs[0].chosen, ev::Source::Manual);
  EXPECT_EQ(store.studies().size(), 1u);
}

TEST(StudyStore, AnswersOutsideTheDesignOrForNoStudyAreRefused) {
  TempDir dir;
  Store store(dir / "p.db");
  const auto id = store.create_study(small_study());
  EXPECT_THROW(store.save_rating(id, {"p1", 2, Emotion::Anger, {5, 4, 3, 2}, 1.0}), std::invalid_argument);
  EXPECT_THROW(store.save_rating(id, {"p1", 0, Emotion::Anger, {0, 4, 3, 2}, 1.0}), std::invalid_argument);
  EXPECT_THROW(store.save_preference(id, {"p1", 1, ev::Source::Manual}), std::invalid_argument);
  EXPECT_THROW(store.save_rating(id + 1, {"p1", 0, Emotion::Anger, {5, 4, 3, 2}, 1.0}), mien::evolver::StoreError);
  EXPECT_TRUE(store.study_ratings(id).empty());
}

TEST(StudyCli, CreateListReportAndAnswersAsADesignerRunsThem) {
  TempDir dir;
  const auto bank = (dir / "b.mienbank").string(), db = (dir / "p.db").string();
  mien::bank::save_bank(bank, study_bank_spec(3, 3));
  auto r = run("study create --project " + db + " --bank " + bank + " --name first --seed 5");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("study 1 'first'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("24 animations to rate and 12 pairs"), std::string::npos) << r.out;

  // The study drew evolved variants as evolved and manual ones as manual.
  {
    Store store(db);
    const auto s = store.study(1);
    ASSERT_TRUE(s);
    for (const auto& st : s->design.rated)
      EXPECT_EQ(st.variant_id.find(st.source == ev::Source::Manual ? "-hand-" : "-evo-") != std::string::npos, true)
          << st.variant_id;
    // Two participants answer everything: identify the intended emotion, rate 5, prefer evolved.
    for (const char* who : {"1", "2"}) {
      for (int i = 0; i < 24; ++i)
        store.save_rating(1, {who, i, s->design.rated[static_cast<std::size_t>(i)].emotion, {5, 5, 5, 5}, 2.0});
      for (int i = 0; i < 12; ++i) store.save_preference(1, {who, i, ev::Source::Evolved});
    }
  }
  r = run("study list --project " + db);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("48 ratings and 24 choices so far"), std::string::npos) << r.out;

  r = run("study report --project " + db);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("2 participants, 48 ratings, 24 preference choices"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("  all        evolved        24/24  (100%)     51/96  ( 53%)"), std::string::npos) << r.out;
  // 24 of 24 for evolved: p = 2 / 2^24.
  EXPECT_NE(r.out.find("  all          24/24   (100%)  p = 1.19e-07"), std::string::npos) << r.out;

  const auto csv = (dir / "answers.csv").string();
  r = run("study answers --project " + db + " --study 1 -o " + csv);
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream in(csv);
  std::string line;
  int rows = 0, ratings = 0;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("kind,participant,index,emotion,source,variant,identified", 0), 0u) << line;
  while (std::getline(in, line)) {
    ++rows;
    ratings += line.rfind("rating,", 0) == 0;
  }
  EXPECT_EQ(rows, 72);
  EXPECT_EQ(ratings, 48);
}

TEST(StudyCli, ATrainingStudysAnswersBecomeSamplesOnceAndOnlyWhenOptedIn) {
  TempDir dir;
  const auto bank = (dir / "b.mienbank").string(), db = (dir / "p.db").string();
  mien::bank::save_bank(bank, study_bank_spec(2, 2));
  ASSERT_EQ(run("study create --project " + db + " --bank " + bank + " --name closed").code, 0);
  ASSERT_EQ(run("study create --project " + db + " --bank " + bank + " --name open --training").code, 0);
  {
    Store store(db);
    const auto s = store.study(2);
    ASSERT_TRUE(s && s->training);
    const Emotion first = s->design.rated[0].emotion;
    store.save_rating(2, {"1", 0, first, {5, 5, 5, 6}, 1.0});               // positive
    store.save_rating(2, {"1", 1, std::nullopt, {5, 5, 5, 6}, 1.0});        // negative
    store.save_rating(2, {"2", 0, first, {5, 5, 5, 3}, 1.0});               // not credible: nothing
    store.save_rating(1, {"1", 0, s->design.rated[0].emotion, {5, 5, 5, 6}, 1.0});
  }
  auto r = run("study samples --project " + db + " --study 1");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("was not created with --training"), std::string::npos) << r.out;
  r = run("study samples --project " + db);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("added 2 training samples (1 positive, 1 negative)"), std::string::npos) << r.out;
  r = run("study samples --project " + db);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("added 0 training samples (0 positive, 0 negative) to " + db + "; 2 already there"),
            std::string::npos) << r.out;
  Store store(db);
  const auto s = store.study(2);
  int from_study = 0;
  for (Emotion e : mien::kBasicEmotions)
    for (const auto& f : store.samples(e))
      if (f.source.rfind("study:2/", 0) == 0) {
        ++from_study;
        EXPECT_EQ(f.w.size(), mien::facs::kDefaultControlCount);
        EXPECT_EQ(f.positive, f.source == "study:2/1/a0") << f.source;
      }
  EXPECT_EQ(from_study, 2);
}

TEST(StudyCli, ExportWritesTheExperimentAndImportStoresItsCsvAllOrNothing) {
  TempDir dir;
  const auto bank = (dir / "b.mienbank").string(), db = (dir / "p.db").string(), out = (dir / "web").string();
  mien::bank::save_bank(bank, study_bank_spec(2, 2));
  ASSERT_EQ(run("study create --project " + db + " --bank " + bank + " --participants 3 --seed 4").code, 0);
  auto r = run("study export --project " + db + " -o " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("48 animations"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("3 participant orders"), std::string::npos) << r.out;
  for (const char* f : {"index.html", "study.js", "study.json", "face.glb"})
    EXPECT_TRUE(std::filesystem::exists(dir / "web" / f)) << f;
  r = run("study export --project " + db + " -o " + out);
  EXPECT_EQ(r.code, 1) << "a non-empty directory is refused: " << r.out;

  // Participant 0's first rated animation, answered in the page's CSV format.
  std::ifstream js(dir / "web" / "study.json");
  const auto study = nlohmann::json::parse(js);
  const std::string first = study["orders"][0]["rated"][0];
  const std::string header =
      "\"trial_type\",\"mien_task\",\"mien_participant\",\"mien_participant_id\",\"mien_position\","
      "\"mien_animation\",\"identification\",\"intensity\",\"naturalness\",\"sincerity\",\"credibility\","
      "\"mien_first_answer_ms\",\"response\"\r\n";
  const std::string row = "\"survey-html-form\",\"rate\",\"0\",\"p-7\",\"0\",\"" + first +
                          "\",\"Fear\",\"4\",\"5\",\"6\",\"7\",\"1500\",\"{}\"\r\n";
  const auto good = dir / "good.csv", bad = dir / "bad.csv";
  std::ofstream(good) << header << row;
  std::ofstream(bad) << header << "\"survey-html-form\",\"rate\"\r\n";
  r = run("study import --project " + db + " " + good.string() + " " + bad.string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("bad.csv: line 2: 2 fields; the header has 13"), std::string::npos) << r.out;
  EXPECT_TRUE(Store(db).study_ratings(1).empty()) << "a bad file stores nothing, not even the good one";
  r = run("study import --project " + db + " " + good.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("added 1 ratings and 0 preference choices from 1 file; skipped 0 ratings and 0 choices "
                       "already stored"),
            std::string::npos)
      << r.out;
  const auto stored = Store(db).study_ratings(1);
  ASSERT_EQ(stored.size(), 1u);
  EXPECT_EQ(stored[0].participant, "p-7");
  EXPECT_EQ(stored[0].identified, Emotion::Fear);
  EXPECT_DOUBLE_EQ(stored[0].reaction_seconds, 1.5);
}

// Participant `who`'s answers in the page's CSV format: the rated animation at each
// position of `positions` of participant 0's order, identified as `identified`.
std::string answers_csv(const nlohmann::json& study, const std::string& who, const std::vector<int>& positions,
                        const std::string& identified) {
  std::string csv =
      "\"trial_type\",\"mien_task\",\"mien_participant\",\"mien_participant_id\",\"mien_position\","
      "\"mien_animation\",\"identification\",\"intensity\",\"naturalness\",\"sincerity\",\"credibility\","
      "\"mien_first_answer_ms\",\"response\"\r\n";
  for (int k : positions)
    csv += "\"survey-html-form\",\"rate\",\"0\",\"" + who + "\",\"" + std::to_string(k) + "\",\"" +
           study["orders"][0]["rated"][k].get<std::string>() + "\",\"" + identified +
           "\",\"4\",\"5\",\"6\",\"7\",\"1500\",\"{}\"\r\n";
  return csv;
}

// An exported study of `db` (3 participants) and its study.json.
nlohmann::json exported_study(const TempDir& dir, const std::string& db) {
  const auto bank = (dir / "b.mienbank").string();
  mien::bank::save_bank(bank, study_bank_spec(2, 2));
  EXPECT_EQ(run("study create --project " + db + " --bank " + bank + " --participants 3 --seed 4").code, 0);
  const auto r = run("study export --project " + db + " -o " + (dir / "web").string());
  EXPECT_EQ(r.code, 0) << r.out;
  std::ifstream js(dir / "web" / "study.json");
  return nlohmann::json::parse(js);
}

TEST(StudyCli, ImportingTheSameAnswersTwiceAddsThemOnceAndSaysSo) {
  TempDir dir;
  const auto db = (dir / "p.db").string();
  const auto study = exported_study(dir, db);
  const auto csv = dir / "p7.csv";
  std::ofstream(csv) << answers_csv(study, "p-7", {0, 1, 2}, "Fear");
  // The same file twice in one import: its second copy is all already there.
  auto r = run("study import --project " + db + " " + csv.string() + " " + csv.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("added 3 ratings and 0 preference choices from 2 files; skipped 3 ratings and 0 choices "
                       "already stored"),
            std::string::npos)
      << r.out;
  r = run("study import --project " + db + " " + csv.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("added 0 ratings and 0 preference choices from 1 file; skipped 3 ratings"), std::string::npos)
      << r.out;
  EXPECT_EQ(Store(db).study_ratings(1).size(), 3u);
  r = run("study list --project " + db);
  EXPECT_NE(r.out.find("3 ratings and 0 choices so far"), std::string::npos) << r.out;
}

TEST(StudyCli, AnImportThatWouldChangeAStoredAnswerIsRefusedWholeWithNothingChanged) {
  TempDir dir;
  const auto db = (dir / "p.db").string();
  const auto study = exported_study(dir, db);
  const auto first = dir / "first.csv", other = dir / "new-participant.csv", changed = dir / "changed.csv";
  std::ofstream(first) << answers_csv(study, "p-7", {0}, "Fear");
  std::ofstream(other) << answers_csv(study, "p-8", {0, 1}, "Anger");
  // p-7 again: position 1 is new, position 0 answered differently from what is stored.
  std::ofstream(changed) << answers_csv(study, "p-7", {1, 0}, "Disgust");
  ASSERT_EQ(run("study import --project " + db + " " + first.string()).code, 0);
  const auto r = run("study import --project " + db + " " + other.string() + " " + changed.string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("changed.csv: " + db + ": study 1: participant \"p-7\" already answered animation "),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find(" differently (stored: fear, scales 4 5 6 7, 1.500 s; given: disgust, scales 4 5 6 7, "
                       "1.500 s); nothing imported"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find('\n'), r.out.size() - 1) << "one line: " << r.out;
  // Nothing of the refused import was stored: not p-8's answers, not p-7's new one.
  const auto stored = Store(db).study_ratings(1);
  ASSERT_EQ(stored.size(), 1u);
  EXPECT_EQ(stored[0].participant, "p-7");
  EXPECT_EQ(stored[0].identified, Emotion::Fear);
}

// Issue 27 item 14: text a spreadsheet would run as a formula is written as text.
TEST(StudyCsv, AFieldASpreadsheetWouldRunIsWrittenAsText) {
  using mien::evolver::csv_field;
  EXPECT_EQ(csv_field("=cmd|' /C calc'!A0"), "'=cmd|' /C calc'!A0");
  EXPECT_EQ(csv_field("=HYPERLINK(\"http://127.0.0.1/x\",\"click\")"),
            "\"'=HYPERLINK(\"\"http://127.0.0.1/x\"\",\"\"click\"\")\"");
  EXPECT_EQ(csv_field("+1"), "'+1");
  EXPECT_EQ(csv_field("-2+3"), "'-2+3");
  EXPECT_EQ(csv_field("@SUM(A1:A9)"), "'@SUM(A1:A9)");
  EXPECT_EQ(csv_field("\t=1"), "'\t=1");
  EXPECT_EQ(csv_field("\r=1"), "\"'\r=1\"");
  // Ordinary ids are untouched; RFC 4180 quoting as before.
  EXPECT_EQ(csv_field("p-7"), "p-7");
  EXPECT_EQ(csv_field("a=b"), "a=b");
  EXPECT_EQ(csv_field(""), "");
  EXPECT_EQ(csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_field("multi\nline"), "\"multi\nline\"");
  // What the answers CSV holds for such participants, read back as a spreadsheet would.
  const StudyRecord s = small_study();
  std::vector<ev::Rating> ratings(2);
  ratings[0].participant = "=HYPERLINK(\"http://127.0.0.1/x\",\"click\")";
  ratings[1].participant = "@cmd";
  for (std::size_t i = 0; i < ratings.size(); ++i) {
    ratings[i].stimulus = static_cast<int>(i);
    ratings[i].scale = {4, 4, 4, 4};
  }
  std::vector<ev::Preference> prefs(1);
  prefs[0].participant = "-1+1";
  prefs[0].pair = 0;
  const auto records = mien::evolver::parse_csv(mien::evolver::answers_csv(s.design, ratings, prefs));
  ASSERT_EQ(records.size(), 4u);
  EXPECT_EQ(records[1].fields[1], "'=HYPERLINK(\"http://127.0.0.1/x\",\"click\")");
  EXPECT_EQ(records[2].fields[1], "'@cmd");
  EXPECT_EQ(records[3].fields[1], "'-1+1");
}

// Issue 27 item 9: a CSV mien reads is bounded: rows and bytes, each refusal naming the cap.
TEST(StudyCsv, AHugeCsvIsRefusedAtItsCap) {
  using mien::evolver::kMaxCsvRecords;
  std::string rows;
  for (std::size_t i = 0; i < kMaxCsvRecords; ++i) rows += "x\n";
  EXPECT_EQ(mien::evolver::parse_csv(rows).size(), kMaxCsvRecords);
  try {
    (void)mien::evolver::parse_csv(rows + "x\n");
    FAIL() << "100,001 rows read";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "line 100001: more than 100000 rows, the most a CSV may have");
  }
  EXPECT_THROW((void)mien::evolver::parse_csv(std::string(mien::evolver::kMaxCsvBytes + 1, 'x')),
               std::invalid_argument);
}

TEST(StudyCli, ImportRefusesAFileOverTheCapAndStoresNothing) {
  TempDir dir;
  const auto db = (dir / "p.db").string();
  const auto study = exported_study(dir, db);
  const auto big = dir / "big.csv";
  {
    // A valid file padded with empty lines past 16 MiB (the 10^6-row reproducer is 39 MB).
    std::ofstream f(big, std::ios::binary);
    f << answers_csv(study, "p-7", {0}, "Fear");
    f << std::string(mien::evolver::kMaxCsvBytes, '\n');
  }
  const auto r = run("study import --project " + db + " " + big.string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("big.csv\": larger than the 16 MiB a study's answers file may be; nothing imported"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find('\n'), r.out.size() - 1) << "one line: " << r.out;
  EXPECT_EQ(Store(db).study_ratings(1).size(), 0u);
}

TEST(StudyCli, AnswersOfAnInjectingParticipantAreWrittenAsText) {
  TempDir dir;
  const auto db = (dir / "p.db").string();
  const auto study = exported_study(dir, db);
  const auto csv = dir / "inject.csv";
  std::ofstream(csv) << answers_csv(study, "=cmd|' /C calc'!A0", {0}, "Fear");
  ASSERT_EQ(run("study import --project " + db + " " + csv.string()).code, 0);
  const auto out = dir / "answers.csv";
  const auto r = run("study answers --project " + db + " --study 1 -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream in(out);
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  EXPECT_EQ(row.rfind("rating,'=cmd|' /C calc'!A0,", 0), 0u) << row;
}

TEST(StudyCli, TooFewManualVariantsAndBadCallsSayWhat) {
  TempDir dir;
  const auto bank = (dir / "b.mienbank").string(), db = (dir / "p.db").string();
  mien::bank::save_bank(bank, study_bank_spec(3, 1));
  auto r = run("study create --project " + db + " --bank " + bank);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("the study needs 2 manual anger variants; there are 1"), std::string::npos) << r.out;
  r = run("study create --bank " + bank);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("no project"), std::string::npos) << r.out;
  r = run("study report --project " + db);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("no study yet"), std::string::npos) << r.out;
  r = run("study frobnicate --project " + db);
  EXPECT_EQ(r.code, 2) << r.out;
}

}  // namespace
