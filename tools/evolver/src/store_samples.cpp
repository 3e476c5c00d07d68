// store_samples.cpp — face samples and trained surrogates (see store_samples.hpp).
#include "mien/evolver/store_samples.hpp"

#include "mien/evolver/controls.hpp"
#include "sqlite_stmt.hpp"

namespace mien::evolver {

int SampleStore::ensure_starter(Emotion e, const std::vector<std::string>& controls, const StarterOptions& opt) {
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
    BlobWriter w;
    w.floats(s.w);
    ins.bind(1, em).bind(2, s.positive ? 1 : 0).bind(3, w.b).bind(4, s.source).bind(5, now);
    ins.run();
    ins.reset();
  }
  t.commit();
  return static_cast<int>(set.size());
}


std::vector<FaceSample> SampleStore::samples(Emotion e) {
  Stmt q(db_, "SELECT positive, weights, source FROM samples WHERE emotion=?1 ORDER BY id", path_);
  q.bind(1, std::string(name_of(e)));
  std::vector<FaceSample> out;
  const std::string what = path_.string() + ": sample";
  while (q.step()) {
    BlobReader r{static_cast<const unsigned char*>(q.blob(1)), static_cast<std::size_t>(q.bytes(1)), 0, what};
    FaceSample s;
    s.positive = q.i64(0) != 0;
    s.w = r.floats(static_cast<std::size_t>(q.bytes(1)) / sizeof(float));
    s.source = q.text(2);
    out.push_back(std::move(s));
  }
  return out;
}

void SampleStore::add_sample(Emotion e, const FaceSample& s) {
  BlobWriter w;
  w.floats(s.w);
  Stmt ins(db_, "INSERT INTO samples(emotion, positive, weights, source, created_unix) VALUES(?1,?2,?3,?4,?5)", path_);
  ins.bind(1, std::string(name_of(e))).bind(2, s.positive ? 1 : 0).bind(3, w.b).bind(4, s.source).bind(5, now_unix());
  ins.run();
}

std::int64_t SurrogateStore::save_surrogate(Emotion e, const Surrogate& net, const nlohmann::json& report) {
  BlobWriter w;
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
  BlobReader r{static_cast<const unsigned char*>(q.blob(3)), static_cast<std::size_t>(q.bytes(3)), 0, what};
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

std::optional<StoredSurrogate> SurrogateStore::latest_surrogate(Emotion e) {
  Stmt q(db_, "SELECT id, inputs, hidden, weights, report FROM surrogates WHERE emotion=?1 ORDER BY id DESC LIMIT 1", path_);
  q.bind(1, std::string(name_of(e)));
  return load_surrogate(q, path_);
}

std::optional<StoredSurrogate> SurrogateStore::surrogate(std::int64_t id) {
  Stmt q(db_, "SELECT id, inputs, hidden, weights, report FROM surrogates WHERE id=?1", path_);
  q.bind(1, id);
  return load_surrogate(q, path_);
}

}  // namespace mien::evolver
