// store_settings.cpp — project settings (see store_settings.hpp).
#include "mien/evolver/store_settings.hpp"

#include "sqlite_stmt.hpp"

namespace mien::evolver {

void SettingStore::set_setting(const std::string& key, const std::string& value) {
  Stmt u(db_, "INSERT OR REPLACE INTO meta(key, value) VALUES(?1,?2)", path_);
  u.bind(1, key).bind(2, value);
  u.run();
}

std::optional<std::string> SettingStore::setting(const std::string& key) {
  Stmt q(db_, "SELECT value FROM meta WHERE key=?1", path_);
  q.bind(1, key);
  if (!q.step()) return std::nullopt;
  return q.text(0);
}

}  // namespace mien::evolver
