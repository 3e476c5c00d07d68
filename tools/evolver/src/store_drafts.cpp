// store_drafts.cpp — the reply in the making (see store_drafts.hpp).
#include "mien/evolver/store_drafts.hpp"

#include "sqlite_stmt.hpp"

namespace mien::evolver {

void DraftStore::save_draft(const std::string& run_id, int generation, const Draft& d) {
  Stmt u(db_, "INSERT OR REPLACE INTO drafts(run_id, generation, state, updated_unix) VALUES(?1,?2,?3,?4)", path_);
  u.bind(1, run_id).bind(2, generation).bind(3, d.to_json().dump()).bind(4, now_unix());
  u.run();
}

std::optional<Draft> DraftStore::draft(const std::string& run_id, int generation) {
  Stmt q(db_, "SELECT state FROM drafts WHERE run_id=?1 AND generation=?2", path_);
  q.bind(1, run_id).bind(2, generation);
  if (!q.step()) return std::nullopt;
  try {
    return Draft::from_json(nlohmann::json::parse(q.text(0)));
  } catch (const std::exception& e) {
    throw StoreError(path_.string() + ": draft of run " + run_id + " generation " + std::to_string(generation) +
                     ": " + e.what());
  }
}

}  // namespace mien::evolver
