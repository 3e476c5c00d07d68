// mien/evolver/store_drafts.hpp — the project store's replies in the making
// (store_drafts.cpp; table `drafts`): an interactive rater's Draft (draft.hpp) of the
// generation on show, stored as its answers are given so a restart loses none of them.
#pragma once

#include <optional>
#include <string>

#include "mien/evolver/draft.hpp"
#include "mien/evolver/store_base.hpp"

namespace mien::evolver {

class DraftStore : public virtual StoreBase {
 public:
  // Stores (replacing) the draft of the run's generation.
  void save_draft(const std::string& run_id, int generation, const Draft& d);
  std::optional<Draft> draft(const std::string& run_id, int generation);

 protected:
  DraftStore() = default;
};

}  // namespace mien::evolver
