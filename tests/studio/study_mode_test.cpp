// study_mode_test.cpp — the studio's Study mode over HTTP: composing the dissertation's
// 24 + 12 from the studio's bank, participants with links of their own that need no
// studio token, each answer stored as it is given and a reload resuming after the last
// one, nothing on the participant's side naming a source or a variant, bad answers and
// unknown links refused without a change, and the report and CSV being those of the
// stored answers (the browser side: browser/study.test.mjs).
#include <gtest/gtest.h>
#include <httplib.h>

#include <set>
#include <string>

#include "mien/bank/writer.hpp"
#include "mien/evolver/evaluation_stats.hpp"
#include "mien/evolver/store.hpp"
#include "mien/evolver/study.hpp"
#include "../evolver/study_bank_spec.hpp"
#include "../evolver/test_util.hpp"
#include "running.hpp"

namespace {

using nlohmann::json;
using mien::evolver::test::TempDir;
using mien::studio::test::Running;
namespace ev = mien::evolver::evaluation;

// A GET or POST without the studio token, as a participant's browser sends it.
std::pair<int, std::string> plain(const Running& s, const std::string& path, const json* body = nullptr) {
  auto c = s.client();
  auto r = body ? c.Post(path.c_str(), body->dump(), "application/json") : c.Get(path.c_str());
  if (!r) return {0, ""};
  return {r->status, r->body};
}

json take_json(const Running& s, const std::string& link, const std::string& file = "study.json") {
  const auto [st, body] = plain(s, link + file);
  EXPECT_EQ(st, 200) << link << file << ": " << body.substr(0, 200);
  return json::parse(body, nullptr, false);
}

// The answer fields the page posts for trial `position` of `task`, from study.json.
json rate_answer(const json& study, int position, const std::string& identified, int scale) {
  return {{"mien_task", "rate"},
          {"mien_position", std::to_string(position)},
          {"mien_animation", study["orders"][0]["rated"][position]},
          {"identification", identified},
          {"intensity", std::to_string(scale)},
          {"naturalness", std::to_string(scale)},
          {"sincerity", std::to_string(scale)},
          {"credibility", std::to_string(scale)},
          {"mien_first_answer_ms", "1234.5"}};
}
json pair_answer(const json& study, int position, const std::string& side) {
  const json& p = study["orders"][0]["pairs"][position];
  return {{"mien_task", "pair"}, {"mien_position", std::to_string(position)}, {"mien_left", p["left"]},
          {"mien_right", p["right"]}, {"mien_chosen", side}};
}

struct Fixture {
  TempDir dir;
  Running studio{dir};
  Fixture() { mien::bank::save_bank(dir / "p.mienbank", mien::evolver::test::study_bank_spec(3, 3)); }
};

TEST(StudyMode, TheDesignerComposesTheDissertationsStudyAndGivesEachParticipantALink) {
  Fixture f;
  const auto& s = f.studio;
  EXPECT_EQ(s.call("/api/studies").second["bank"]["manual"]["anger"], 3);
  // Without the token nothing of the designer's side answers.
  EXPECT_EQ(plain(s, "/api/studies").first, 403);
  const json made = s.ok("/api/study", json::object());
  const json& st = made["study"];
  EXPECT_EQ(st["rated"], 24);
  EXPECT_EQ(st["pairs"], 12);
  EXPECT_EQ(st["planned"], 8);
  EXPECT_EQ(st["training"], false);
  const auto id = st["id"].get<long long>();

  const json p1 = s.ok("/api/study/participant", {{"study", id}})["participant"];
  const json p2 = s.ok("/api/study/participant", {{"study", id}, {"label", "  Ana  "}})["participant"];
  EXPECT_EQ(p1["label"], "P1");
  EXPECT_EQ(p2["label"], "Ana");
  EXPECT_EQ(p1["index"], 0);
  EXPECT_EQ(p2["index"], 1);
  EXPECT_NE(p1["link"], p2["link"]);
  EXPECT_EQ(p1["rated_total"], 24);
  EXPECT_EQ(p1["pairs_total"], 12);
  EXPECT_EQ(s.post("/api/study/participant", {{"study", id}, {"label", "Ana"}}).first, 400);
  EXPECT_EQ(s.post("/api/study/participant", {{"study", 99}}).first, 404);
  EXPECT_EQ(s.call("/api/studies").second["studies"][0]["participants"].size(), 2u);

  // Each link is its participant's own order, and the page itself needs no token.
  const json a = take_json(s, p1["link"]), b = take_json(s, p2["link"]);
  ASSERT_EQ(a["orders"].size(), 1u);
  EXPECT_EQ(a["orders"][0]["rated"].size(), 24u);
  EXPECT_EQ(a["orders"][0]["pairs"].size(), 12u);
  EXPECT_NE(a["orders"][0]["rated"], b["orders"][0]["rated"]);
  EXPECT_EQ(a["session"]["participant_id"], "P1");
  const auto [page_status, page] = plain(s, p1["link"].get<std::string>());
  EXPECT_EQ(page_status, 200);
  EXPECT_NE(page.find("study.js"), std::string::npos);
  EXPECT_EQ(plain(s, p1["link"].get<std::string>() + "vendor/jspsych/jspsych.js").first, 200);
  EXPECT_EQ(plain(s, p1["link"].get<std::string>() + "vendor/three/three.module.js").first, 200);

  // A bank that cannot fill the study is refused with why.
  EXPECT_EQ(s.post("/api/study", {{"rated", 4}}).first, 400);
  EXPECT_EQ(s.post("/api/study", {{"colour", 4}}).first, 400);
}

TEST(StudyMode, AnswersAreStoredAsTheyAreGivenAndAReloadResumesAfterTheLastOne) {
  Fixture f;
  const auto& s = f.studio;
  const auto id = s.ok("/api/study", json::object())["study"]["id"].get<long long>();
  const std::string link = s.ok("/api/study/participant", {{"study", id}})["participant"]["link"];
  const json study = take_json(s, link);
  for (int k = 0; k < 5; ++k) {
    const json body = rate_answer(study, k, "Anger", 3 + k % 4);
    const auto [st, reply] = plain(s, link + "answer", &body);
    ASSERT_EQ(st, 200) << reply;
    EXPECT_EQ(json::parse(reply)["rated_done"], k + 1);
  }
  const json pair = pair_answer(study, 0, "left");
  ASSERT_EQ(plain(s, link + "answer", &pair).first, 200);

  // Stored: a fresh studio on the same project sees them, as a reload of the page does.
  f.studio.stop();
  Running again(f.dir);
  const json back = take_json(again, link);
  for (int k = 0; k < 24; ++k) EXPECT_EQ(back["session"]["answered"]["rate"][k], k < 5) << k;
  for (int k = 0; k < 12; ++k) EXPECT_EQ(back["session"]["answered"]["pair"][k], k == 0) << k;
  EXPECT_NE(back["text"]["welcome"][0].get<std::string>().find("6 of the 36"), std::string::npos)
      << back["text"]["welcome"];
  const json p = again.call("/api/studies").second["studies"][0]["participants"][0];
  EXPECT_EQ(p["rated_done"], 5);
  EXPECT_EQ(p["pairs_done"], 1);

  // A different answer to a trial answered already is refused (409) and the first one kept;
  // the same answer again (a retried POST whose reply was lost) is saved as it was.
  const json twice = rate_answer(study, 0, "Fear", 7);
  const auto [refused, why] = plain(again, link + "answer", &twice);
  EXPECT_EQ(refused, 409);
  EXPECT_NE(why.find("answered already (the first answer stays)"), std::string::npos) << why;
  const json changed_pair = pair_answer(study, 0, "right");
  EXPECT_EQ(plain(again, link + "answer", &changed_pair).first, 409);
  const json same = rate_answer(study, 0, "Anger", 3);
  const auto [retried, reply] = plain(again, link + "answer", &same);
  ASSERT_EQ(retried, 200) << reply;
  EXPECT_EQ(json::parse(reply)["saved"], true);
  EXPECT_EQ(json::parse(reply)["rated_done"], 5);
  ASSERT_EQ(plain(again, link + "answer", &pair).first, 200);
  mien::evolver::Store store(f.dir / "p.db");
  const auto ratings = store.study_ratings(id);
  ASSERT_EQ(ratings.size(), 5u);
  for (const auto& r : ratings) {
    EXPECT_EQ(r.participant, "P1");
    EXPECT_EQ(r.identified, mien::Emotion::Anger);
    EXPECT_DOUBLE_EQ(r.reaction_seconds, 1.2345);
  }
}

TEST(StudyMode, NothingTheParticipantReceivesNamesASourceOrAVariant) {
  Fixture f;
  const auto& s = f.studio;
  const auto id = s.ok("/api/study", json::object())["study"]["id"].get<long long>();
  const std::string link = s.ok("/api/study/participant", {{"study", id}})["participant"]["link"];
  const json study = take_json(s, link);
  const json answer = rate_answer(study, 0, "None of the above", 4);
  std::vector<std::string> seen = {study.dump(), plain(s, link + "answer", &answer).second,
                                   plain(s, link).second, plain(s, link + "study.js").second,
                                   plain(s, link + "study.css").second};
  const auto [glb_status, glb] = plain(s, link + "face.glb");
  ASSERT_EQ(glb_status, 200);
  ASSERT_GT(glb.size(), 20u);
  EXPECT_EQ(glb.compare(0, 4, "glTF"), 0);
  seen.push_back(glb.substr(20, std::min<std::size_t>(glb.size() - 20, 1'000'000)));  // its JSON chunk and more
  std::set<std::string> forbidden = {"evolved", "Evolved", "manual", "Manual", "IGA", "-evo-", "-hand-"};
  for (const auto& text : seen)
    for (const auto& word : forbidden) EXPECT_EQ(text.find(word), std::string::npos) << word << " in " << text.substr(0, 120);
}

TEST(StudyMode, BadAnswersAndUnknownLinksAreRefusedAndChangeNothing) {
  Fixture f;
  const auto& s = f.studio;
  const auto id = s.ok("/api/study", json::object())["study"]["id"].get<long long>();
  const std::string link = s.ok("/api/study/participant", {{"study", id}})["participant"]["link"];
  const json study = take_json(s, link);
  const std::string wrong = study["orders"][0]["rated"][1];
  std::vector<json> bad = {
      rate_answer(study, 0, "Joy", 4),           // not a choice
      rate_answer(study, 0, "Anger", 8),         // outside 1..7
      rate_answer(study, 24, "Anger", 4),        // no such position
      pair_answer(study, 0, "middle"),           // neither side
      json{{"mien_task", "rate"}},               // fields missing
      json{{"mien_task", "draw"}, {"mien_position", "0"}},
  };
  bad.push_back(rate_answer(study, 0, "Anger", 4));
  bad.back()["mien_animation"] = wrong;  // not what position 0 showed
  for (const json& b : bad) {
    const auto [st, reply] = plain(s, link + "answer", &b);
    EXPECT_EQ(st, 400) << b.dump() << " -> " << reply;
    EXPECT_FALSE(json::parse(reply, nullptr, false).value("error", "").empty());
  }
  const std::string unknown = "/take/0123456789abcdef0123456789abcdef/";
  const json fine = rate_answer(study, 0, "Anger", 4);
  EXPECT_EQ(plain(s, unknown + "study.json").first, 404);
  EXPECT_EQ(plain(s, unknown + "answer", &fine).first, 404);
  EXPECT_EQ(plain(s, unknown).first, 404);
  EXPECT_EQ(plain(s, link + "../../api/studies").first, 404);  // only the page's own files
  EXPECT_EQ(plain(s, link + "secret.txt").first, 404);
  mien::evolver::Store store(f.dir / "p.db");
  EXPECT_TRUE(store.study_ratings(id).empty());
  EXPECT_TRUE(store.study_preferences(id).empty());
}

TEST(StudyMode, TheReportAndTheCsvAreThoseOfTheStoredAnswers) {
  Fixture f;
  const auto& s = f.studio;
  const auto id = s.ok("/api/study", {{"name", "pilot"}})["study"]["id"].get<long long>();
  for (int who = 0; who < 2; ++who) {
    const std::string link = s.ok("/api/study/participant", {{"study", id}})["participant"]["link"];
    const json study = take_json(s, link);
    for (int k = 0; k < 24; ++k) {
      const json b = rate_answer(study, k, k % 3 ? "Happiness" : "None of the above", 1 + (k + who) % 7);
      ASSERT_EQ(plain(s, link + "answer", &b).first, 200);
    }
    for (int k = 0; k < 12; ++k) {
      const json b = pair_answer(study, k, k % 2 ? "left" : "right");
      ASSERT_EQ(plain(s, link + "answer", &b).first, 200);
    }
    if (who == 0) {  // two answers per emotion and source: too few for an interval, and the page is told so
      const json early = s.call("/api/study/report?study=" + std::to_string(id)).second;
      const json& row = early["rows"][0];
      ASSERT_EQ(row["scales"]["credibility"]["n"], 2) << row.dump();
      EXPECT_FALSE(row["scales"]["credibility"]["interval"].get<bool>());
      EXPECT_TRUE(row["scales"]["credibility"]["low"].is_null());
      EXPECT_TRUE(row["reaction"]["high"].is_null());
      EXPECT_EQ(early["intervals"]["min_n"], ev::kMinIntervalN);
    }
  }
  mien::evolver::Store store(f.dir / "p.db");
  const auto rec = store.study(id);
  ASSERT_TRUE(rec);
  const auto ratings = store.study_ratings(id);
  const auto prefs = store.study_preferences(id);
  ASSERT_EQ(ratings.size(), 48u);
  ASSERT_EQ(prefs.size(), 24u);
  const ev::Report want = ev::analyse(rec->design, ratings, prefs);

  const auto [st, report] = s.call("/api/study/report?study=" + std::to_string(id));
  ASSERT_EQ(st, 200) << report.dump();
  EXPECT_EQ(report["participants"], 2);
  EXPECT_EQ(report["study"]["name"], "pilot");
  EXPECT_EQ(report["choices"].size(), 7u);
  std::size_t checked = 0, clipped = 0;
  for (const auto& row : report["rows"]) {
    const auto& cell = row["emotion"] == "all"
                           ? want.overall[row["source"] == "evolved" ? 0 : 1]
                           : want.cells.at(*mien::parse_emotion(row["emotion"].get<std::string>()))[row["source"] == "evolved" ? 0 : 1];
    EXPECT_EQ(row["presented"], cell.presented);
    EXPECT_EQ(row["identified"], cell.identified);
    for (std::size_t c = 0; c < ev::kChoiceCount; ++c) EXPECT_EQ(row["confusion"][c], cell.confusion[c]);
    EXPECT_DOUBLE_EQ(row["scales"]["credibility"]["mean"].get<double>(), cell.scale[3].mean);
    for (std::size_t k = 0; k < ev::kScaleCount; ++k) {
      const json& m = row["scales"][std::string(ev::name_of(static_cast<ev::Scale>(k)))];
      ASSERT_TRUE(m["interval"].get<bool>()) << row.dump();  // 4 answers per emotion and source
      EXPECT_DOUBLE_EQ(m["low"].get<double>(), cell.scale[k].low);
      EXPECT_DOUBLE_EQ(m["high"].get<double>(), cell.scale[k].high);
      EXPECT_GE(m["low"].get<double>(), 1.0) << "a 1-7 scale's interval stays on the scale";
      EXPECT_LE(m["high"].get<double>(), 7.0);
      EXPECT_EQ(m["clipped"].get<bool>(), cell.scale[k].clipped);
      clipped += cell.scale[k].clipped ? 1 : 0;
    }
    EXPECT_DOUBLE_EQ(row["reaction"]["mean"].get<double>(), cell.reaction.mean);
    EXPECT_GE(row["reaction"]["low"].get<double>(), 0.0);
    ++checked;
  }
  EXPECT_EQ(checked, 14u);  // 6 emotions x 2 sources, then all x 2
  EXPECT_GT(clipped, 0u) << "four answers spread over 1..7 give t-intervals past the scale's ends";
  const json& all = report["preference"].back();
  EXPECT_EQ(all["emotion"], "all");
  EXPECT_EQ(all["shown"], 24);
  EXPECT_EQ(all["evolved_chosen"], want.preference_overall.evolved_chosen);
  EXPECT_DOUBLE_EQ(all["p"].get<double>(), want.preference_overall.p_value);
  EXPECT_EQ(report["dissertation"]["iga"]["identification"]["all"], 51);
  EXPECT_EQ(s.call("/api/study/report?study=x").first, 400);
  EXPECT_EQ(s.call("/api/study/report?study=42").first, 404);

  auto c = s.client();
  const auto csv = c.Get(("/api/study/answers.csv?study=" + std::to_string(id)).c_str(),
                         httplib::Headers{{"X-Mien-Token", s.token()}});
  ASSERT_TRUE(csv);
  EXPECT_EQ(csv->status, 200);
  EXPECT_EQ(csv->body, mien::evolver::answers_csv(rec->design, ratings, prefs));
  // Named by the study, on the download and in what the page is given for its link.
  EXPECT_EQ(csv->get_header_value("Content-Disposition"), "attachment; filename=\"mien-study-pilot-answers.csv\"");
  EXPECT_EQ(report["study"]["answers_file"], "mien-study-pilot-answers.csv");
}

TEST(StudyMode, TheAnswersFileIsNamedByTheStudyInSafeCharacters) {
  const auto name = [](std::int64_t id, const std::string& n) {
    mien::evolver::StudyRecord r;
    r.id = id;
    r.name = n;
    return mien::evolver::answers_csv_filename(r);
  };
  EXPECT_EQ(name(4, "Pilot (March) #2"), "mien-study-pilot-march-2-answers.csv");
  EXPECT_EQ(name(4, "../../etc/passwd\"; x=\"y"), "mien-study-etc-passwd-x-y-answers.csv") << "no quote, slash or dot";
  EXPECT_EQ(name(3, "study 3"), "mien-study-3-answers.csv") << "the default name gives the id once";
  EXPECT_EQ(name(7, "\xc3\xa9t\xc3\xa9 !!"), "mien-study-t-answers.csv");
  EXPECT_EQ(name(7, "\xc3\xa9\xc3\xa9"), "mien-study-7-answers.csv") << "nothing kept: the id";
  EXPECT_EQ(name(7, std::string(100, 'a')), "mien-study-" + std::string(48, 'a') + "-answers.csv");
}

}  // namespace
