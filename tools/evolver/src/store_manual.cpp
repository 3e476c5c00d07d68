// store_manual.cpp — hand-made animations (see store_manual.hpp).
#include "mien/evolver/store_manual.hpp"

#include "mien/evolver/controls.hpp"
#include "sqlite_stmt.hpp"

namespace mien::evolver {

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

std::int64_t ManualStore::save_manual(const ManualAnimation& a) {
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

std::vector<ManualAnimation> ManualStore::manual_animations() {
  Stmt q(db_, (std::string(kManualColumns) + " ORDER BY id").c_str(), path_);
  std::vector<ManualAnimation> out;
  while (q.step()) out.push_back(manual_from(q, path_));
  return out;
}

std::optional<ManualAnimation> ManualStore::manual_animation(std::int64_t id) {
  Stmt q(db_, (std::string(kManualColumns) + " WHERE id=?1").c_str(), path_);
  q.bind(1, id);
  if (!q.step()) return std::nullopt;
  return manual_from(q, path_);
}

bool ManualStore::delete_manual(std::int64_t id) {
  Stmt d(db_, "DELETE FROM manual WHERE id=?1", path_);
  d.bind(1, id);
  d.run();
  return sqlite3_changes(db_) > 0;
}

void ManualStore::set_manual_exported(std::int64_t id, const std::string& bank_id) {
  Stmt u(db_, "UPDATE manual SET exported=?2 WHERE id=?1", path_);
  u.bind(1, id).bind(2, bank_id);
  u.run();
}

}  // namespace mien::evolver
