// store_exports.cpp — bank exports promised for a run (see store_exports.hpp).
#include "mien/evolver/store_exports.hpp"

#include "sqlite_stmt.hpp"

namespace mien::evolver {

void ExportStore::set_pending_export(const std::string& run_id, const PendingExport& spec) {
  Stmt u(db_, "INSERT OR REPLACE INTO pending_exports(run_id, spec, recorded_unix) VALUES(?1,?2,?3)", path_);
  u.bind(1, run_id).bind(2, spec.to_json().dump()).bind(3, now_unix());
  u.run();
}

std::optional<PendingExport> ExportStore::pending_export(const std::string& run_id) {
  Stmt q(db_, "SELECT spec FROM pending_exports WHERE run_id=?1", path_);
  q.bind(1, run_id);
  if (!q.step()) return std::nullopt;
  try {
    return PendingExport::from_json(nlohmann::json::parse(q.text(0)));
  } catch (const std::exception& e) {
    throw StoreError(path_.string() + ": pending export of run " + run_id + ": " + e.what());
  }
}

void ExportStore::clear_pending_export(const std::string& run_id) {
  Stmt u(db_, "DELETE FROM pending_exports WHERE run_id=?1", path_);
  u.bind(1, run_id);
  u.run();
}

}  // namespace mien::evolver
