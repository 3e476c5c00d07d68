// store_studies.cpp — the project store's participant evaluations (store_studies.hpp,
// StudyStore): studies with their design and a copy of their bank, and every answer
// as it is given, never replaced (an identical answer again is skipped, a different one
// refused). The design is kept as JSON text in the studies table.
#include <array>
#include <cstdio>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "mien/evolver/store_studies.hpp"
#include "mien/tools/quoted.hpp"
#include "sqlite_stmt.hpp"

namespace mien::evolver {

namespace {

using evaluation::Design;
using evaluation::Preference;
using evaluation::Rating;
using evaluation::Source;

Source source_from(const std::string& s, const std::string& what) {
  if (s == "evolved") return Source::Evolved;
  if (s == "manual") return Source::Manual;
  throw StoreError(what + ": unknown source '" + s + "'");
}

Emotion emotion_from(const std::string& s, const std::string& what) {
  const auto e = parse_emotion(s);
  if (!e) throw StoreError(what + ": unknown emotion '" + s + "'");
  return *e;
}

std::string design_text(const Design& d) {
  nlohmann::json j;
  j["rated"] = nlohmann::json::array();
  for (const auto& s : d.rated)
    j["rated"].push_back({{"emotion", name_of(s.emotion)}, {"source", evaluation::name_of(s.source)}, {"variant", s.variant_id}});
  j["pairs"] = nlohmann::json::array();
  for (const auto& p : d.pairs)
    j["pairs"].push_back({{"emotion", name_of(p.emotion)}, {"evolved", p.evolved_id}, {"manual", p.manual_id}});
  return j.dump();
}

Design design_from(const std::string& text, const std::string& what) {
  try {
    const auto j = nlohmann::json::parse(text);
    Design d;
    for (const auto& s : j.at("rated"))
      d.rated.push_back({emotion_from(s.at("emotion").get<std::string>(), what),
                         source_from(s.at("source").get<std::string>(), what), s.at("variant").get<std::string>()});
    for (const auto& p : j.at("pairs"))
      d.pairs.push_back({emotion_from(p.at("emotion").get<std::string>(), what), p.at("evolved").get<std::string>(),
                         p.at("manual").get<std::string>()});
    return d;
  } catch (const nlohmann::json::exception& e) {
    throw StoreError(what + ": malformed study design: " + e.what());
  }
}

constexpr const char* kStudyColumns =
    "SELECT id, name, seed, participants, training, design, bank, created_unix FROM studies";

StudyRecord study_from(Stmt& q, const std::filesystem::path& path) {
  StudyRecord s;
  s.id = q.i64(0);
  const std::string what = path.string() + ": study " + std::to_string(s.id);
  s.name = q.text(1);
  s.seed = static_cast<std::uint64_t>(q.i64(2));
  s.participants = static_cast<int>(q.i64(3));
  s.training = q.i64(4) != 0;
  s.design = design_from(q.text(5), what);
  const auto* b = static_cast<const std::uint8_t*>(q.blob(6));
  s.bank.assign(b, b + q.bytes(6));
  s.created_unix = q.i64(7);
  return s;
}

}  // namespace

std::int64_t StudyStore::create_study(const StudyRecord& s) {
  if (s.design.rated.empty() && s.design.pairs.empty()) throw StoreError(path_.string() + ": a study needs animations");
  if (s.bank.empty()) throw StoreError(path_.string() + ": a study needs its bank");
  Stmt ins(db_,
           "INSERT INTO studies(name, seed, participants, training, design, bank, created_unix) "
           "VALUES(?1,?2,?3,?4,?5,?6,?7)",
           path_);
  ins.bind(1, s.name)
      .bind(2, static_cast<std::int64_t>(s.seed))
      .bind(3, s.participants)
      .bind(4, s.training ? 1 : 0)
      .bind(5, design_text(s.design))
      .bind(6, std::vector<unsigned char>(s.bank.begin(), s.bank.end()))
      .bind(7, s.created_unix ? s.created_unix : now_unix());
  ins.run();
  return sqlite3_last_insert_rowid(db_);
}

std::vector<StudyRecord> StudyStore::studies() {
  Stmt q(db_, (std::string(kStudyColumns) + " ORDER BY id").c_str(), path_);
  std::vector<StudyRecord> out;
  while (q.step()) out.push_back(study_from(q, path_));
  return out;
}

std::optional<StudyRecord> StudyStore::study(std::int64_t id) {
  Stmt q(db_, (std::string(kStudyColumns) + " WHERE id=?1").c_str(), path_);
  q.bind(1, id);
  if (!q.step()) return std::nullopt;
  return study_from(q, path_);
}

evaluation::Design StudyStore::study_design(std::int64_t study_id) {
  Stmt q(db_, "SELECT design FROM studies WHERE id=?1", path_);
  q.bind(1, study_id);
  if (!q.step()) throw StoreError(path_.string() + ": no study " + std::to_string(study_id));
  return design_from(q.text(0), path_.string() + ": study " + std::to_string(study_id));
}

namespace {

std::string identified_text(const std::optional<Emotion>& e) {
  return e ? std::string(name_of(*e)) : std::string("none");
}

std::string rating_text(const std::string& identified, const std::array<int, evaluation::kScaleCount>& scale,
                        double seconds) {
  std::string t = identified + ", scales";
  for (int v : scale) t += " " + std::to_string(v);
  char rt[32];
  std::snprintf(rt, sizeof rt, ", %.3f s", seconds);
  return t + rt;
}

}  // namespace

AnswerSaved StudyStore::put_answer(std::int64_t study_id, const Rating& r, std::size_t index) {
  const std::string identified = identified_text(r.identified);
  Stmt ins(db_,
           "INSERT INTO study_ratings(study, participant, stimulus, identified, intensity, naturalness, "
           "sincerity, credibility, reaction_seconds, answered_unix) VALUES(?1,?2,?3,?4,?5,?6,?7,?8,?9,?10) "
           "ON CONFLICT(study, participant, stimulus) DO NOTHING",
           path_);
  ins.bind(1, study_id)
      .bind(2, r.participant)
      .bind(3, r.stimulus)
      .bind(4, identified)
      .bind(5, r.scale[0])
      .bind(6, r.scale[1])
      .bind(7, r.scale[2])
      .bind(8, r.scale[3])
      .bind(9, r.reaction_seconds)
      .bind(10, now_unix());
  ins.run();
  if (sqlite3_changes(db_) > 0) return AnswerSaved::Added;
  Stmt q(db_,
         "SELECT identified, intensity, naturalness, sincerity, credibility, reaction_seconds FROM study_ratings "
         "WHERE study=?1 AND participant=?2 AND stimulus=?3",
         path_);
  q.bind(1, study_id).bind(2, r.participant).bind(3, r.stimulus);
  if (!q.step()) throw StoreError(path_.string() + ": an answer was neither added nor found");
  std::array<int, evaluation::kScaleCount> scale{};
  for (int k = 0; k < 4; ++k) scale[static_cast<std::size_t>(k)] = static_cast<int>(q.i64(1 + k));
  const std::string old_identified = q.text(0);
  const double old_seconds = q.dbl(5);
  if (old_identified == identified && scale == r.scale && old_seconds == r.reaction_seconds)
    return AnswerSaved::AlreadyThere;
  throw AnswerConflict(path_.string() + ": study " + std::to_string(study_id) + ": participant " +
                           mien::quoted(r.participant) + " already answered animation " + std::to_string(r.stimulus) +
                           " differently (stored: " + rating_text(old_identified, scale, old_seconds) +
                           "; given: " + rating_text(identified, r.scale, r.reaction_seconds) + ")",
                       false, index);
}

AnswerSaved StudyStore::put_answer(std::int64_t study_id, const Preference& p, std::size_t index) {
  const std::string chosen(evaluation::name_of(p.chosen));
  Stmt ins(db_,
           "INSERT INTO study_preferences(study, participant, pair, chosen, answered_unix) VALUES(?1,?2,?3,?4,?5) "
           "ON CONFLICT(study, participant, pair) DO NOTHING",
           path_);
  ins.bind(1, study_id).bind(2, p.participant).bind(3, p.pair).bind(4, chosen).bind(5, now_unix());
  ins.run();
  if (sqlite3_changes(db_) > 0) return AnswerSaved::Added;
  Stmt q(db_, "SELECT chosen FROM study_preferences WHERE study=?1 AND participant=?2 AND pair=?3", path_);
  q.bind(1, study_id).bind(2, p.participant).bind(3, p.pair);
  if (!q.step()) throw StoreError(path_.string() + ": an answer was neither added nor found");
  const std::string old = q.text(0);
  if (old == chosen) return AnswerSaved::AlreadyThere;
  throw AnswerConflict(path_.string() + ": study " + std::to_string(study_id) + ": participant " +
                           mien::quoted(p.participant) + " already chose in pair " + std::to_string(p.pair) +
                           " differently (stored: " + old + "; given: " + chosen + ")",
                       true, index);
}

template <class Answer>
AnswerSaved StudyStore::save_answer(std::int64_t study_id, const Answer& a) {
  evaluation::check(study_design(study_id), a);
  Transaction t(db_, path_);
  const AnswerSaved done = put_answer(study_id, a, 0);
  t.commit();
  return done;
}

AnswerSaved StudyStore::save_rating(std::int64_t study_id, const Rating& r) { return save_answer(study_id, r); }

AnswerSaved StudyStore::save_preference(std::int64_t study_id, const Preference& p) { return save_answer(study_id, p); }

AnswersAdded StudyStore::add_answers(std::int64_t study_id, const std::vector<Rating>& ratings,
                                const std::vector<Preference>& preferences) {
  const Design design = study_design(study_id);
  for (const Rating& r : ratings) evaluation::check(design, r);
  for (const Preference& p : preferences) evaluation::check(design, p);
  AnswersAdded n;
  Transaction t(db_, path_);
  for (std::size_t i = 0; i < ratings.size(); ++i)
    ++(put_answer(study_id, ratings[i], i) == AnswerSaved::Added ? n.ratings_added : n.ratings_skipped);
  for (std::size_t i = 0; i < preferences.size(); ++i)
    ++(put_answer(study_id, preferences[i], i) == AnswerSaved::Added ? n.preferences_added
                                                                            : n.preferences_skipped);
  t.commit();
  return n;
}

std::vector<Rating> StudyStore::study_ratings(std::int64_t study_id) {
  Stmt q(db_,
         "SELECT participant, stimulus, identified, intensity, naturalness, sincerity, credibility, reaction_seconds "
         "FROM study_ratings WHERE study=?1 ORDER BY participant, stimulus",
         path_);
  q.bind(1, study_id);
  std::vector<Rating> out;
  const std::string what = path_.string() + ": study " + std::to_string(study_id);
  while (q.step()) {
    Rating r;
    r.participant = q.text(0);
    r.stimulus = static_cast<int>(q.i64(1));
    const std::string id = q.text(2);
    if (id != "none") r.identified = emotion_from(id, what);
    for (int k = 0; k < 4; ++k) r.scale[static_cast<std::size_t>(k)] = static_cast<int>(q.i64(3 + k));
    r.reaction_seconds = q.dbl(7);
    out.push_back(r);
  }
  return out;
}

std::vector<Preference> StudyStore::study_preferences(std::int64_t study_id) {
  Stmt q(db_, "SELECT participant, pair, chosen FROM study_preferences WHERE study=?1 ORDER BY participant, pair",
         path_);
  q.bind(1, study_id);
  std::vector<Preference> out;
  const std::string what = path_.string() + ": study " + std::to_string(study_id);
  while (q.step()) out.push_back({q.text(0), static_cast<int>(q.i64(1)), source_from(q.text(2), what)});
  return out;
}

StudyParticipant StudyStore::add_participant(std::int64_t study_id, const std::string& label, const std::string& key) {
  const std::string what = path_.string() + ": study " + std::to_string(study_id);
  study_design(study_id);  // throws for an unknown study
  if (label.empty()) throw StoreError(what + ": a participant needs a label");
  if (key.empty()) throw StoreError(what + ": a participant needs a key");
  for (const StudyParticipant& p : participants(study_id))
    if (p.label == label) throw StoreError(what + ": there is already a participant '" + label + "'");
  if (participant_by_key(key)) throw StoreError(what + ": that participant key is taken");
  StudyParticipant p;
  p.study = study_id;
  p.label = label;
  p.key = key;
  p.created_unix = now_unix();
  Stmt n(db_, "SELECT COUNT(*) FROM study_participants WHERE study=?1", path_);
  n.bind(1, study_id);
  n.step();
  p.number = static_cast<int>(n.i64(0));
  Stmt ins(db_, "INSERT INTO study_participants(study, number, label, key, created_unix) VALUES(?1,?2,?3,?4,?5)",
           path_);
  ins.bind(1, study_id).bind(2, p.number).bind(3, p.label).bind(4, p.key).bind(5, p.created_unix);
  ins.run();
  return p;
}

namespace {
constexpr const char* kParticipantColumns = "SELECT study, number, label, key, created_unix FROM study_participants";
StudyParticipant participant_from(Stmt& q) {
  return {q.i64(0), static_cast<int>(q.i64(1)), q.text(2), q.text(3), q.i64(4)};
}
}  // namespace

std::vector<StudyParticipant> StudyStore::participants(std::int64_t study_id) {
  Stmt q(db_, (std::string(kParticipantColumns) + " WHERE study=?1 ORDER BY number").c_str(), path_);
  q.bind(1, study_id);
  std::vector<StudyParticipant> out;
  while (q.step()) out.push_back(participant_from(q));
  return out;
}

std::optional<StudyParticipant> StudyStore::participant_by_key(const std::string& key) {
  Stmt q(db_, (std::string(kParticipantColumns) + " WHERE key=?1").c_str(), path_);
  q.bind(1, key);
  if (!q.step()) return std::nullopt;
  return participant_from(q);
}

}  // namespace mien::evolver
