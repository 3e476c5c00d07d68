// store.cpp — the SQLite project store (see store.hpp).
#include "mien/evolver/store.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <chrono>
#include <cstring>

#include "mien/evolver/controls.hpp"
#include "sqlite_stmt.hpp"

namespace mien::evolver {

namespace {

constexpr const char* kSchema = R"SQL(
CREATE TABLE IF NOT EXISTS meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS samples(
  id INTEGER PRIMARY KEY, emotion TEXT NOT NULL, positive INTEGER NOT NULL,
  weights BLOB NOT NULL, source TEXT NOT NULL, run_id TEXT, generation INTEGER,
  candidate TEXT, key INTEGER, created_unix INTEGER NOT NULL);
CREATE INDEX IF NOT EXISTS samples_by_emotion ON samples(emotion);
CREATE TABLE IF NOT EXISTS surrogates(
  id INTEGER PRIMARY KEY, emotion TEXT NOT NULL, inputs INTEGER NOT NULL, hidden INTEGER NOT NULL,
  weights BLOB NOT NULL, report TEXT NOT NULL, created_unix INTEGER NOT NULL);
CREATE TABLE IF NOT EXISTS runs(
  id TEXT PRIMARY KEY, emotion TEXT NOT NULL, params TEXT NOT NULL, rater TEXT NOT NULL,
  status TEXT NOT NULL, surrogate_id INTEGER, result TEXT, started_unix INTEGER NOT NULL,
  ended_unix INTEGER);
CREATE TABLE IF NOT EXISTS generations(
  run_id TEXT NOT NULL REFERENCES runs(id), generation INTEGER NOT NULL, next_id INTEGER NOT NULL,
  population BLOB NOT NULL, PRIMARY KEY(run_id, generation));
CREATE TABLE IF NOT EXISTS candidates(
  run_id TEXT NOT NULL REFERENCES runs(id), generation INTEGER NOT NULL, rank INTEGER NOT NULL,
  candidate TEXT NOT NULL, surrogate REAL, keyframes BLOB NOT NULL,
  PRIMARY KEY(run_id, generation, rank));
CREATE TABLE IF NOT EXISTS ratings(
  run_id TEXT NOT NULL REFERENCES runs(id), generation INTEGER NOT NULL, rank INTEGER NOT NULL,
  candidate TEXT NOT NULL, rating INTEGER NOT NULL CHECK(rating BETWEEN 1 AND 10),
  rated_unix INTEGER NOT NULL, PRIMARY KEY(run_id, generation, rank));
CREATE TABLE IF NOT EXISTS decisions(
  run_id TEXT NOT NULL REFERENCES runs(id), generation INTEGER NOT NULL, decision TEXT NOT NULL,
  retrain INTEGER NOT NULL, reply TEXT NOT NULL, decided_unix INTEGER NOT NULL,
  PRIMARY KEY(run_id, generation));
CREATE TABLE IF NOT EXISTS drafts(
  run_id TEXT NOT NULL REFERENCES runs(id), generation INTEGER NOT NULL, state TEXT NOT NULL,
  updated_unix INTEGER NOT NULL, PRIMARY KEY(run_id, generation));
CREATE TABLE IF NOT EXISTS manual(
  id INTEGER PRIMARY KEY, emotion TEXT NOT NULL, name TEXT NOT NULL, keyframes BLOB NOT NULL,
  created_unix INTEGER NOT NULL, updated_unix INTEGER NOT NULL, exported TEXT);
CREATE TABLE IF NOT EXISTS pending_exports(
  run_id TEXT PRIMARY KEY REFERENCES runs(id), spec TEXT NOT NULL, recorded_unix INTEGER NOT NULL);
CREATE TABLE IF NOT EXISTS studies(
  id INTEGER PRIMARY KEY, name TEXT NOT NULL, seed INTEGER NOT NULL, participants INTEGER NOT NULL,
  training INTEGER NOT NULL, design TEXT NOT NULL, bank BLOB NOT NULL, created_unix INTEGER NOT NULL);
CREATE TABLE IF NOT EXISTS study_ratings(
  study INTEGER NOT NULL REFERENCES studies(id), participant TEXT NOT NULL, stimulus INTEGER NOT NULL,
  identified TEXT NOT NULL, intensity INTEGER NOT NULL, naturalness INTEGER NOT NULL,
  sincerity INTEGER NOT NULL, credibility INTEGER NOT NULL, reaction_seconds REAL NOT NULL,
  answered_unix INTEGER NOT NULL, PRIMARY KEY(study, participant, stimulus));
CREATE TABLE IF NOT EXISTS study_preferences(
  study INTEGER NOT NULL REFERENCES studies(id), participant TEXT NOT NULL, pair INTEGER NOT NULL,
  chosen TEXT NOT NULL, answered_unix INTEGER NOT NULL, PRIMARY KEY(study, participant, pair));
CREATE TABLE IF NOT EXISTS study_participants(
  study INTEGER NOT NULL REFERENCES studies(id), number INTEGER NOT NULL, label TEXT NOT NULL,
  key TEXT NOT NULL UNIQUE, created_unix INTEGER NOT NULL, PRIMARY KEY(study, number), UNIQUE(study, label));
INSERT OR IGNORE INTO meta(key, value) VALUES('schema_version', '1');
)SQL";

std::int64_t now_unix() {
  return std::chrono::duration_cast<std::chrono::seconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// Little-endian-as-the-host blobs (the store is a local working file, not an exchange format).
constexpr std::uint32_t kMotionTrailer = 0x4e45494du;  // "MIEN": a mien snapshot's trailer
struct Writer {
  std::vector<unsigned char> b;
  template <class T> void put(T v) {
    const auto* p = reinterpret_cast<const unsigned char*>(&v);
    b.insert(b.end(), p, p + sizeof(T));
  }
  void floats(const std::vector<float>& v) {
    const auto* p = reinterpret_cast<const unsigned char*>(v.data());
    b.insert(b.end(), p, p + v.size() * sizeof(float));
  }
};
struct Reader {
  const unsigned char* p;
  std::size_t n, at = 0;
  const std::string& what;
  template <class T> T get() {
    if (at + sizeof(T) > n) throw StoreError(what + ": truncated blob");
    T v;
    std::memcpy(&v, p + at, sizeof(T));
    at += sizeof(T);
    return v;
  }
  std::vector<float> floats(std::size_t count) {
    if (at + count * sizeof(float) > n) throw StoreError(what + ": truncated blob");
    std::vector<float> v(count);
    std::memcpy(v.data(), p + at, count * sizeof(float));
    at += count * sizeof(float);
    return v;
  }
};

std::vector<unsigned char> keyframes_blob(const std::vector<std::vector<float>>& k) {
  Writer w;
  w.put<std::uint32_t>(static_cast<std::uint32_t>(k.size()));
  w.put<std::uint32_t>(k.empty() ? 0u : static_cast<std::uint32_t>(k[0].size()));
  for (const auto& key : k) w.floats(key);
  return w.b;
}

std::vector<std::vector<float>> keyframes_from(const void* data, int size, const std::string& what) {
  Reader r{static_cast<const unsigned char*>(data), static_cast<std::size_t>(size), 0, what};
  const auto keys = r.get<std::uint32_t>(), controls = r.get<std::uint32_t>();
  std::vector<std::vector<float>> k;
  for (std::uint32_t i = 0; i < keys; ++i) k.push_back(r.floats(controls));
  return k;
}

}  // namespace

Store::Store(const std::filesystem::path& path) : path_(path) {
  if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) != SQLITE_OK) {
    std::string m = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw StoreError(path.string() + ": cannot open project database: " + m);
  }
  sqlite3_busy_timeout(db_, 5000);
  try {
    exec("PRAGMA journal_mode=WAL");
    exec("PRAGMA synchronous=FULL");
    exec("PRAGMA foreign_keys=ON");
    exec(kSchema);
  } catch (...) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

Store::~Store() {
  if (db_) sqlite3_close(db_);
}

void Store::exec(const char* sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &err) != SQLITE_OK) {
    std::string m = err ? err : sqlite3_errmsg(db_);
    sqlite3_free(err);
    throw StoreError(path_.string() + ": " + m + " (is it a mien project database?)");
  }
}

int Store::ensure_starter(Emotion e, const std::vector<std::string>& controls, const StarterOptions& opt) {
  const std::string em(name_of(e));
  {
    Stmt q(db_, "SELECT COUNT(*) FROM samples WHERE emotion=?1 AND source LIKE 'starter:%'", path_);
    q.bind(1, em);
    if (q.step() && q.i64(0) > 0) return 0;
  }
  const auto set = starter_samples(e, controls, opt);
  Transaction t(db_, path_);
  Stmt ins(db_, "INSERT INTO samples(emotion, positive, weights, source, created_unix) VALUES(?1,?2,?3,?4,?5)", path_);
  const auto now = now_unix();
  for (const auto& s : set) {
    Writer w;
    w.floats(s.w);
    ins.bind(1, em).bind(2, s.positive ? 1 : 0).bind(3, w.b).bind(4, s.source).bind(5, now);
    ins.run();
    ins.reset();
  }
  t.commit();
  return static_cast<int>(set.size());
}


std::vector<FaceSample> Store::samples(Emotion e) {
  Stmt q(db_, "SELECT positive, weights, source FROM samples WHERE emotion=?1 ORDER BY id", path_);
  q.bind(1, std::string(name_of(e)));
  std::vector<FaceSample> out;
  const std::string what = path_.string() + ": sample";
  while (q.step()) {
    Reader r{static_cast<const unsigned char*>(q.blob(1)), static_cast<std::size_t>(q.bytes(1)), 0, what};
    FaceSample s;
    s.positive = q.i64(0) != 0;
    s.w = r.floats(static_cast<std::size_t>(q.bytes(1)) / sizeof(float));
    s.source = q.text(2);
    out.push_back(std::move(s));
  }
  return out;
}

void Store::add_sample(Emotion e, const FaceSample& s) {
  Writer w;
  w.floats(s.w);
  Stmt ins(db_, "INSERT INTO samples(emotion, positive, weights, source, created_unix) VALUES(?1,?2,?3,?4,?5)", path_);
  ins.bind(1, std::string(name_of(e))).bind(2, s.positive ? 1 : 0).bind(3, w.b).bind(4, s.source).bind(5, now_unix());
  ins.run();
}

std::int64_t Store::save_surrogate(Emotion e, const Surrogate& net, const nlohmann::json& report) {
  Writer w;
  w.floats(net.weights());
  Stmt ins(db_, "INSERT INTO surrogates(emotion, inputs, hidden, weights, report, created_unix) VALUES(?1,?2,?3,?4,?5,?6)", path_);
  ins.bind(1, std::string(name_of(e))).bind(2, net.inputs()).bind(3, net.hidden()).bind(4, w.b)
      .bind(5, report.dump()).bind(6, now_unix());
  ins.run();
  return sqlite3_last_insert_rowid(db_);
}

namespace {
std::optional<StoredSurrogate> load_surrogate(Stmt& q, const std::filesystem::path& path) {
  if (!q.step()) return std::nullopt;
  StoredSurrogate s;
  s.id = q.i64(0);
  const std::string what = path.string() + ": surrogate " + std::to_string(s.id);
  Reader r{static_cast<const unsigned char*>(q.blob(3)), static_cast<std::size_t>(q.bytes(3)), 0, what};
  const auto w = r.floats(static_cast<std::size_t>(q.bytes(3)) / sizeof(float));
  try {
    s.net = Surrogate::from_weights(static_cast<int>(q.i64(1)), static_cast<int>(q.i64(2)), w);
    s.report = nlohmann::json::parse(q.text(4));
  } catch (const std::exception& e) {
    throw StoreError(what + ": " + e.what());
  }
  return s;
}
}  // namespace

std::optional<StoredSurrogate> Store::latest_surrogate(Emotion e) {
  Stmt q(db_, "SELECT id, inputs, hidden, weights, report FROM surrogates WHERE emotion=?1 ORDER BY id DESC LIMIT 1", path_);
  q.bind(1, std::string(name_of(e)));
  return load_surrogate(q, path_);
}

std::optional<StoredSurrogate> Store::surrogate(std::int64_t id) {
  Stmt q(db_, "SELECT id, inputs, hidden, weights, report FROM surrogates WHERE id=?1", path_);
  q.bind(1, id);
  return load_surrogate(q, path_);
}

std::string Store::create_run(Emotion e, const nlohmann::json& params, const std::string& rater,
                              std::int64_t surrogate_id) {
  Transaction t(db_, path_);
  std::int64_t n = 0;
  {
    Stmt q(db_, "SELECT COUNT(*) FROM runs", path_);
    if (q.step()) n = q.i64(0);
  }
  std::string id = std::to_string(n + 1);
  id.insert(0, 1, 'r');  // (not "r" + s: GCC 12 -Wrestrict false positive)
  Stmt ins(db_, "INSERT INTO runs(id, emotion, params, rater, status, surrogate_id, started_unix) VALUES(?1,?2,?3,?4,?7,?5,?6)", path_);
  ins.bind(1, id).bind(2, std::string(name_of(e))).bind(3, params.dump()).bind(4, rater);
  ins.bind(7, std::string(to_string(RunStatus::Running)));
  if (surrogate_id > 0) ins.bind(5, surrogate_id);
  else ins.null(5);
  ins.bind(6, now_unix());
  ins.run();
  t.commit();
  return id;
}

namespace {
RunRecord run_from(Stmt& q, const std::filesystem::path& path) {
  RunRecord r;
  r.id = q.text(0);
  if (!parse_emotion_name(q.text(1), r.emotion)) throw StoreError(path.string() + ": run " + r.id + " has a bad emotion");
  try {
    r.params = nlohmann::json::parse(q.text(2));
    if (!q.is_null(6)) r.result = nlohmann::json::parse(q.text(6));
  } catch (const std::exception& e) {
    throw StoreError(path.string() + ": run " + r.id + ": " + e.what());
  }
  r.rater = q.text(3);
  if (!parse_run_status(q.text(4), r.status))
    throw StoreError(path.string() + ": run " + r.id + " has an unknown status '" + q.text(4) + "'");
  r.surrogate_id = q.is_null(5) ? 0 : q.i64(5);
  return r;
}
}  // namespace

std::optional<RunRecord> Store::run(const std::string& id) {
  Stmt q(db_, "SELECT id, emotion, params, rater, status, surrogate_id, result FROM runs WHERE id=?1", path_);
  q.bind(1, id);
  if (!q.step()) return std::nullopt;
  return run_from(q, path_);
}

std::vector<RunRecord> Store::runs() {
  Stmt q(db_, "SELECT id, emotion, params, rater, status, surrogate_id, result FROM runs ORDER BY started_unix, rowid", path_);
  std::vector<RunRecord> out;
  while (q.step()) out.push_back(run_from(q, path_));
  return out;
}

void Store::set_run_surrogate(const std::string& run_id, std::int64_t surrogate_id) {
  Stmt u(db_, "UPDATE runs SET surrogate_id=?2 WHERE id=?1", path_);
  u.bind(1, run_id).bind(2, surrogate_id);
  u.run();
}

void Store::finish_run(const std::string& run_id, RunStatus status, const nlohmann::json& result) {
  Stmt u(db_, "UPDATE runs SET status=?2, result=?3, ended_unix=?4 WHERE id=?1", path_);
  u.bind(1, run_id).bind(2, std::string(to_string(status))).bind(3, result.dump()).bind(4, now_unix());
  u.run();
}

void Store::save_generation(const std::string& run_id, const Snapshot& s, const RunStop& stop) {
  Writer w;
  auto put_member = [&](const Chromosome& m) {
    w.put<std::uint64_t>(m.id);
    w.put<std::int32_t>(m.rating);
    w.put<float>(m.surrogate);
    w.put<std::uint32_t>(static_cast<std::uint32_t>(m.genes));
    w.put<std::uint32_t>(static_cast<std::uint32_t>(m.controls));
    w.floats(m.w);
  };
  std::size_t bytes = 8;  // reserved at once: growing a ~500 MB buffer copies it over and over
  for (const auto& m : s.members) bytes += 28 + 4 * (m.w.size() + m.motion.size());
  for (const auto& m : s.archive) bytes += 36 + 4 * (m.w.size() + m.motion.size());
  w.b.reserve(bytes);
  w.put<std::uint32_t>(static_cast<std::uint32_t>(s.members.size()));
  for (std::size_t i = 0; i < s.members.size(); ++i) {
    stop.check(i, "storing");
    put_member(s.members[i]);
  }
  // `mien` runs: a trailer with each member's motion genome and the archive of rated
  // members (a `seed` snapshot has none, so its blob is exactly the old format).
  const bool motion = !s.archive.empty() ||
                      std::any_of(s.members.begin(), s.members.end(), [](const Chromosome& m) { return !m.motion.empty(); });
  if (motion) {
    w.put<std::uint32_t>(kMotionTrailer);
    for (std::size_t i = 0; i < s.members.size(); ++i) {
      stop.check(i, "storing");
      w.put<std::uint32_t>(static_cast<std::uint32_t>(s.members[i].motion.size()));
      w.floats(s.members[i].motion);
    }
    w.put<std::uint32_t>(static_cast<std::uint32_t>(s.archive.size()));
    for (const auto& m : s.archive) {
      put_member(m);
      w.put<std::int32_t>(m.rated_in);
      w.put<std::uint32_t>(static_cast<std::uint32_t>(m.motion.size()));
      w.floats(m.motion);
    }
  }
  // The blob goes in by incremental I/O, kStopStride × 4 KiB at a time, inside one
  // transaction: a stop between two pieces rolls the whole generation back (a
  // population of 100,000 × 20 genes is ~500 MB, seconds to write in one statement).
  Transaction tx(db_, path_);
  {
    Stmt ins(db_,
             "INSERT OR REPLACE INTO generations(run_id, generation, next_id, population) VALUES(?1,?2,?3,zeroblob(?4))",
             path_);
    ins.bind(1, run_id).bind(2, s.generation).bind(3, static_cast<std::int64_t>(s.next_id))
        .bind(4, static_cast<std::int64_t>(w.b.size()));
    ins.run();
  }
  sqlite3_blob* blob = nullptr;
  if (sqlite3_blob_open(db_, "main", "generations", "population", sqlite3_last_insert_rowid(db_), 1, &blob) != SQLITE_OK) {
    sqlite3_blob_close(blob);
    throw StoreError(path_.string() + ": SQLite blob open failed: " + sqlite3_errmsg(db_));
  }
  constexpr std::size_t kPiece = kStopStride * 4096;
  for (std::size_t at = 0; at < w.b.size(); at += kPiece) {
    if (stop.requested("storing")) {
      sqlite3_blob_close(blob);
      throw Stopped("storing");
    }
    const auto n = static_cast<int>(std::min(kPiece, w.b.size() - at));
    if (sqlite3_blob_write(blob, w.b.data() + at, n, static_cast<int>(at)) != SQLITE_OK) {
      const std::string err = sqlite3_errmsg(db_);
      sqlite3_blob_close(blob);
      throw StoreError(path_.string() + ": SQLite blob write failed: " + err);
    }
  }
  if (sqlite3_blob_close(blob) != SQLITE_OK) throw StoreError(path_.string() + ": SQLite blob write failed: " + sqlite3_errmsg(db_));
  tx.commit();
}

std::optional<Snapshot> Store::last_generation(const std::string& run_id, const RunStop& stop) {
  Stmt q(db_, "SELECT generation, next_id, population FROM generations WHERE run_id=?1 ORDER BY generation DESC LIMIT 1", path_);
  q.bind(1, run_id);
  if (!q.step()) return std::nullopt;
  Snapshot s;
  s.generation = static_cast<int>(q.i64(0));
  s.next_id = static_cast<std::uint64_t>(q.i64(1));
  const std::string what = path_.string() + ": run " + run_id + " generation " + std::to_string(s.generation);
  Reader r{static_cast<const unsigned char*>(q.blob(2)), static_cast<std::size_t>(q.bytes(2)), 0, what};
  auto get_member = [&] {
    Chromosome c;
    c.id = r.get<std::uint64_t>();
    c.rating = r.get<std::int32_t>();
    c.surrogate = r.get<float>();
    c.genes = static_cast<int>(r.get<std::uint32_t>());
    c.controls = static_cast<int>(r.get<std::uint32_t>());
    c.w = r.floats(static_cast<std::size_t>(c.genes) * static_cast<std::size_t>(c.controls));
    return c;
  };
  const auto count = r.get<std::uint32_t>();
  for (std::uint32_t i = 0; i < count; ++i) {
    stop.check(i, "restoring");
    s.members.push_back(get_member());
  }
  if (r.at < r.n) {
    if (r.get<std::uint32_t>() != kMotionTrailer) throw StoreError(what + ": unknown data after the population");
    for (std::size_t i = 0; i < s.members.size(); ++i) {
      stop.check(i, "restoring");
      s.members[i].motion = r.floats(r.get<std::uint32_t>());
    }
    const auto archived = r.get<std::uint32_t>();
    for (std::uint32_t i = 0; i < archived; ++i) {
      auto c = get_member();
      c.rated_in = r.get<std::int32_t>();
      c.motion = r.floats(r.get<std::uint32_t>());
      s.archive.push_back(std::move(c));
    }
  }
  return s;
}

void Store::save_reply(const std::string& run_id, Emotion e, int generation,
                       const std::vector<Candidate>& shown, const std::vector<float>& surrogate,
                       const RateReply& reply) {
  Transaction t(db_, path_);
  const auto now = now_unix();
  {
    Stmt c(db_, "INSERT OR REPLACE INTO candidates(run_id, generation, rank, candidate, surrogate, keyframes) VALUES(?1,?2,?3,?4,?5,?6)", path_);
    Stmt r(db_, "INSERT OR REPLACE INTO ratings(run_id, generation, rank, candidate, rating, rated_unix) VALUES(?1,?2,?3,?4,?5,?6)", path_);
    for (std::size_t i = 0; i < shown.size(); ++i) {
      c.bind(1, run_id).bind(2, generation).bind(3, static_cast<int>(i)).bind(4, shown[i].id)
          .bind(5, i < surrogate.size() ? static_cast<double>(surrogate[i]) : -1.0).bind(6, keyframes_blob(shown[i].keyframes));
      c.run();
      c.reset();
      if (reply.ratings.empty()) continue;  // an abort before rating
      r.bind(1, run_id).bind(2, generation).bind(3, static_cast<int>(i)).bind(4, shown[i].id)
          .bind(5, reply.ratings.at(i)).bind(6, now);
      r.run();
      r.reset();
    }
  }
  nlohmann::json j{{"ratings", reply.ratings}, {"decision", to_string(reply.decision)}, {"retrain", reply.retrain}};
  if (reply.surrogate_id > 0) j["surrogate_id"] = reply.surrogate_id;
  auto refs = [](const std::vector<SampleRef>& v) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& s : v) a.push_back({{"id", s.id}, {"key", s.key}});
    return a;
  };
  j["add_positive"] = refs(reply.add_positive);
  j["add_negative"] = refs(reply.add_negative);
  {
    Stmt d(db_, "INSERT OR REPLACE INTO decisions(run_id, generation, decision, retrain, reply, decided_unix) VALUES(?1,?2,?3,?4,?5,?6)", path_);
    d.bind(1, run_id).bind(2, generation).bind(3, std::string(to_string(reply.decision)))
        .bind(4, reply.retrain ? 1 : 0).bind(5, j.dump()).bind(6, now);
    d.run();
  }
  {
    Stmt ins(db_, "INSERT INTO samples(emotion, positive, weights, source, run_id, generation, candidate, key, created_unix) VALUES(?1,?2,?3,?4,?5,?6,?7,?8,?9)", path_);
    auto add = [&](const SampleRef& ref, bool positive) {
      for (const auto& c : shown) {
        if (c.id != ref.id) continue;
        Writer w;
        w.floats(c.keyframes.at(static_cast<std::size_t>(ref.key)));
        const std::string src = run_sample_source(run_id, generation, c.id, ref.key);
        ins.bind(1, std::string(name_of(e))).bind(2, positive ? 1 : 0).bind(3, w.b).bind(4, src).bind(5, run_id)
            .bind(6, generation).bind(7, c.id).bind(8, ref.key).bind(9, now);
        ins.run();
        ins.reset();
        return;
      }
    };
    for (const auto& s : reply.add_positive) add(s, true);
    for (const auto& s : reply.add_negative) add(s, false);
  }
  t.commit();
}

std::optional<StoredReply> Store::reply(const std::string& run_id, int generation) {
  Stmt q(db_, "SELECT reply FROM decisions WHERE run_id=?1 AND generation=?2", path_);
  q.bind(1, run_id).bind(2, generation);
  if (!q.step()) return std::nullopt;
  StoredReply s;
  s.generation = generation;
  try {
    const auto j = nlohmann::json::parse(q.text(0));
    s.reply.ratings = j.at("ratings").get<std::vector<int>>();
    const auto d = j.at("decision").get<std::string>();
    s.reply.decision = d == "satisfied" ? Decision::Satisfied : d == "abort" ? Decision::Abort : Decision::Continue;
    s.reply.retrain = j.value("retrain", false);
    s.reply.surrogate_id = j.value("surrogate_id", std::int64_t{0});
    for (const auto& r : j.at("add_positive")) s.reply.add_positive.push_back({r.at("id"), r.at("key")});
    for (const auto& r : j.at("add_negative")) s.reply.add_negative.push_back({r.at("id"), r.at("key")});
  } catch (const std::exception& e) {
    throw StoreError(path_.string() + ": run " + run_id + " generation " + std::to_string(generation) + ": " + e.what());
  }
  Stmt c(db_, "SELECT candidate FROM candidates WHERE run_id=?1 AND generation=?2 ORDER BY rank", path_);
  c.bind(1, run_id).bind(2, generation);
  while (c.step()) s.ids.push_back(c.text(0));
  return s;
}

std::vector<RatedCandidate> Store::rated(const std::string& run_id) {
  Stmt q(db_, "SELECT c.generation, c.candidate, r.rating, c.surrogate, c.keyframes FROM candidates c "
              "JOIN ratings r ON r.run_id=c.run_id AND r.generation=c.generation AND r.rank=c.rank "
              "WHERE c.run_id=?1 ORDER BY c.generation, c.rank", path_);
  q.bind(1, run_id);
  std::vector<RatedCandidate> out;
  const std::string what = path_.string() + ": run " + run_id + " candidate";
  while (q.step()) {
    RatedCandidate r;
    r.generation = static_cast<int>(q.i64(0));
    r.id = q.text(1);
    r.rating = static_cast<int>(q.i64(2));
    r.surrogate = static_cast<float>(q.dbl(3));
    r.keyframes = keyframes_from(q.blob(4), q.bytes(4), what);
    out.push_back(std::move(r));
  }
  return out;
}

int Store::rating_count(const std::string& run_id) {
  Stmt q(db_, "SELECT COUNT(*) FROM ratings WHERE run_id=?1", path_);
  q.bind(1, run_id);
  return q.step() ? static_cast<int>(q.i64(0)) : 0;
}

void Store::save_draft(const std::string& run_id, int generation, const nlohmann::json& state) {
  Stmt u(db_, "INSERT OR REPLACE INTO drafts(run_id, generation, state, updated_unix) VALUES(?1,?2,?3,?4)", path_);
  u.bind(1, run_id).bind(2, generation).bind(3, state.dump()).bind(4, now_unix());
  u.run();
}

std::optional<nlohmann::json> Store::draft(const std::string& run_id, int generation) {
  Stmt q(db_, "SELECT state FROM drafts WHERE run_id=?1 AND generation=?2", path_);
  q.bind(1, run_id).bind(2, generation);
  if (!q.step()) return std::nullopt;
  try {
    return nlohmann::json::parse(q.text(0));
  } catch (const std::exception& e) {
    throw StoreError(path_.string() + ": draft of run " + run_id + " generation " + std::to_string(generation) +
                     ": " + e.what());
  }
}

void Store::set_pending_export(const std::string& run_id, const nlohmann::json& spec) {
  Stmt u(db_, "INSERT OR REPLACE INTO pending_exports(run_id, spec, recorded_unix) VALUES(?1,?2,?3)", path_);
  u.bind(1, run_id).bind(2, spec.dump()).bind(3, now_unix());
  u.run();
}

std::optional<nlohmann::json> Store::pending_export(const std::string& run_id) {
  Stmt q(db_, "SELECT spec FROM pending_exports WHERE run_id=?1", path_);
  q.bind(1, run_id);
  if (!q.step()) return std::nullopt;
  try {
    return nlohmann::json::parse(q.text(0));
  } catch (const std::exception& e) {
    throw StoreError(path_.string() + ": pending export of run " + run_id + ": " + e.what());
  }
}

void Store::clear_pending_export(const std::string& run_id) {
  Stmt u(db_, "DELETE FROM pending_exports WHERE run_id=?1", path_);
  u.bind(1, run_id);
  u.run();
}

void Store::set_setting(const std::string& key, const std::string& value) {
  Stmt u(db_, "INSERT OR REPLACE INTO meta(key, value) VALUES(?1,?2)", path_);
  u.bind(1, key).bind(2, value);
  u.run();
}

std::optional<std::string> Store::setting(const std::string& key) {
  Stmt q(db_, "SELECT value FROM meta WHERE key=?1", path_);
  q.bind(1, key);
  if (!q.step()) return std::nullopt;
  return q.text(0);
}

namespace {
ManualAnimation manual_from(Stmt& q, const std::filesystem::path& path) {
  ManualAnimation a;
  a.id = q.i64(0);
  const auto em = q.text(1);
  if (!parse_emotion_name(em, a.emotion)) throw StoreError(path.string() + ": manual animation " + std::to_string(a.id) + " has unknown emotion '" + em + "'");
  a.name = q.text(2);
  a.keyframes = keyframes_from(q.blob(3), q.bytes(3), path.string() + ": manual animation " + std::to_string(a.id));
  a.created_unix = q.i64(4);
  a.updated_unix = q.i64(5);
  a.exported = q.is_null(6) ? std::string() : q.text(6);
  return a;
}
constexpr const char* kManualColumns = "SELECT id, emotion, name, keyframes, created_unix, updated_unix, exported FROM manual";
}  // namespace

std::int64_t Store::save_manual(const ManualAnimation& a) {
  const auto now = now_unix();
  if (a.id == 0) {
    Stmt ins(db_, "INSERT INTO manual(emotion, name, keyframes, created_unix, updated_unix) VALUES(?1,?2,?3,?4,?4)", path_);
    ins.bind(1, std::string(name_of(a.emotion))).bind(2, a.name).bind(3, keyframes_blob(a.keyframes)).bind(4, now);
    ins.run();
    return sqlite3_last_insert_rowid(db_);
  }
  Stmt u(db_, "UPDATE manual SET emotion=?2, name=?3, keyframes=?4, updated_unix=?5, exported=NULL WHERE id=?1", path_);
  u.bind(1, a.id).bind(2, std::string(name_of(a.emotion))).bind(3, a.name).bind(4, keyframes_blob(a.keyframes)).bind(5, now);
  u.run();
  if (sqlite3_changes(db_) == 0) throw StoreError(path_.string() + ": no manual animation " + std::to_string(a.id));
  return a.id;
}

std::vector<ManualAnimation> Store::manual_animations() {
  Stmt q(db_, (std::string(kManualColumns) + " ORDER BY id").c_str(), path_);
  std::vector<ManualAnimation> out;
  while (q.step()) out.push_back(manual_from(q, path_));
  return out;
}

std::optional<ManualAnimation> Store::manual_animation(std::int64_t id) {
  Stmt q(db_, (std::string(kManualColumns) + " WHERE id=?1").c_str(), path_);
  q.bind(1, id);
  if (!q.step()) return std::nullopt;
  return manual_from(q, path_);
}

bool Store::delete_manual(std::int64_t id) {
  Stmt d(db_, "DELETE FROM manual WHERE id=?1", path_);
  d.bind(1, id);
  d.run();
  return sqlite3_changes(db_) > 0;
}

void Store::set_manual_exported(std::int64_t id, const std::string& bank_id) {
  Stmt u(db_, "UPDATE manual SET exported=?2 WHERE id=?1", path_);
  u.bind(1, id).bind(2, bank_id);
  u.run();
}

}  // namespace mien::evolver
