// mien/evolver/store_manual.hpp — the project's hand-made animations (store_manual.cpp;
// table `manual`): the dissertation's manual baseline, made in the studio's editor.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mien/evolver/records.hpp"
#include "mien/evolver/store_base.hpp"

namespace mien::evolver {

class ManualStore : public virtual StoreBase {
 public:
  // Inserts (id 0) or updates the animation; returns its id. Throws StoreError when an
  // update names an id the project does not have.
  std::int64_t save_manual(const ManualAnimation& a);
  std::vector<ManualAnimation> manual_animations();
  std::optional<ManualAnimation> manual_animation(std::int64_t id);
  bool delete_manual(std::int64_t id);
  void set_manual_exported(std::int64_t id, const std::string& bank_id);

 protected:
  ManualStore() = default;
};

}  // namespace mien::evolver
