// store.cpp — the project store's database: opening it, its schema (every kind's tables),
// and its journal settings (see store.hpp). Each kind's statements are in its own file:
// store_samples.cpp, store_runs.cpp, store_drafts.cpp, store_exports.cpp,
// store_settings.cpp, store_manual.cpp, store_studies.cpp.
#include "mien/evolver/store.hpp"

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

}  // namespace

Store::Store(const std::filesystem::path& path) {
  path_ = path;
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

}  // namespace mien::evolver
