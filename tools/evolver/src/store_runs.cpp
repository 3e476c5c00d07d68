// store_runs.cpp — runs, their generations and replies (see store_runs.hpp).
#include "mien/evolver/store_runs.hpp"

#include <algorithm>

#include "mien/evolver/controls.hpp"
#include "sqlite_stmt.hpp"

namespace mien::evolver {

namespace {
constexpr std::uint32_t kMotionTrailer = 0x4e45494du;  // "MIEN": a mien snapshot's trailer
}  // namespace

std::string RunStore::create_run(Emotion e, const nlohmann::json& params, const std::string& rater,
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
    if (!q.is_null(6)) r.result = RunResult::from_json(nlohmann::json::parse(q.text(6)));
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

std::optional<RunRecord> RunStore::run(const std::string& id) {
  Stmt q(db_, "SELECT id, emotion, params, rater, status, surrogate_id, result FROM runs WHERE id=?1", path_);
  q.bind(1, id);
  if (!q.step()) return std::nullopt;
  return run_from(q, path_);
}

std::vector<RunRecord> RunStore::runs() {
  Stmt q(db_, "SELECT id, emotion, params, rater, status, surrogate_id, result FROM runs ORDER BY started_unix, rowid", path_);
  std::vector<RunRecord> out;
  while (q.step()) out.push_back(run_from(q, path_));
  return out;
}

void RunStore::set_run_surrogate(const std::string& run_id, std::int64_t surrogate_id) {
  Stmt u(db_, "UPDATE runs SET surrogate_id=?2 WHERE id=?1", path_);
  u.bind(1, run_id).bind(2, surrogate_id);
  u.run();
}

void RunStore::finish_run(const std::string& run_id, RunStatus status, const RunResult& result) {
  Stmt u(db_, "UPDATE runs SET status=?2, result=?3, ended_unix=?4 WHERE id=?1", path_);
  u.bind(1, run_id).bind(2, std::string(to_string(status))).bind(3, result.to_json().dump()).bind(4, now_unix());
  u.run();
}

void RunStore::save_generation(const std::string& run_id, const Snapshot& s, const RunStop& stop) {
  BlobWriter w;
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

std::optional<Snapshot> RunStore::last_generation(const std::string& run_id, const RunStop& stop) {
  Stmt q(db_, "SELECT generation, next_id, population FROM generations WHERE run_id=?1 ORDER BY generation DESC LIMIT 1", path_);
  q.bind(1, run_id);
  if (!q.step()) return std::nullopt;
  Snapshot s;
  s.generation = static_cast<int>(q.i64(0));
  s.next_id = static_cast<std::uint64_t>(q.i64(1));
  const std::string what = path_.string() + ": run " + run_id + " generation " + std::to_string(s.generation);
  BlobReader r{static_cast<const unsigned char*>(q.blob(2)), static_cast<std::size_t>(q.bytes(2)), 0, what};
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

void RunStore::save_reply(const std::string& run_id, Emotion e, int generation,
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
        BlobWriter w;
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

std::optional<StoredReply> RunStore::reply(const std::string& run_id, int generation) {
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

std::vector<RatedCandidate> RunStore::rated(const std::string& run_id) {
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

int RunStore::rating_count(const std::string& run_id) {
  Stmt q(db_, "SELECT COUNT(*) FROM ratings WHERE run_id=?1", path_);
  q.bind(1, run_id);
  return q.step() ? static_cast<int>(q.i64(0)) : 0;
}

}  // namespace mien::evolver
