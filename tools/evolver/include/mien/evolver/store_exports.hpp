// mien/evolver/store_exports.hpp — the project store's promised bank exports
// (store_exports.cpp; table `pending_exports`): the CLI's `run --bank` records its
// PendingExport before the run can converge and clears it once the bank is written, so
// `run --resume` can finish an export a kill interrupted.
#pragma once

#include <optional>
#include <string>

#include "mien/evolver/records.hpp"
#include "mien/evolver/store_base.hpp"

namespace mien::evolver {

class ExportStore : public virtual StoreBase {
 public:
  void set_pending_export(const std::string& run_id, const PendingExport& spec);
  std::optional<PendingExport> pending_export(const std::string& run_id);
  void clear_pending_export(const std::string& run_id);

 protected:
  ExportStore() = default;
};

}  // namespace mien::evolver
