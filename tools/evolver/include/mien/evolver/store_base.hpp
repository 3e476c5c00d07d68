// mien/evolver/store_base.hpp — what every record kind of the project store shares: the
// one SQLite connection of the project database (opened by Store, store.hpp) and the
// error a store operation throws. Each kind is a class of its own (store_samples.hpp,
// store_runs.hpp, store_drafts.hpp, store_exports.hpp, store_settings.hpp,
// store_manual.hpp, store_studies.hpp) over this base; Store is all of them on one
// connection, and code that needs one kind can take that class alone (DraftStore&).
#pragma once

#include <filesystem>
#include <stdexcept>

struct sqlite3;

namespace mien::evolver {

// A store operation failed; what() names the database file and the fault.
struct StoreError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The connection every kind works on (a virtual base: one per Store).
class StoreBase {
 public:
  StoreBase(const StoreBase&) = delete;
  StoreBase& operator=(const StoreBase&) = delete;
  const std::filesystem::path& path() const { return path_; }

 protected:
  StoreBase() = default;
  ~StoreBase() = default;
  std::filesystem::path path_;
  sqlite3* db_ = nullptr;
};

}  // namespace mien::evolver
