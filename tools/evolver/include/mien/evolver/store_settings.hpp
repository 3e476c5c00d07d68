// mien/evolver/store_settings.hpp — the project's settings (store_settings.cpp; table
// `meta`): key/value text, e.g. the studio's chosen rig.
#pragma once

#include <optional>
#include <string>

#include "mien/evolver/store_base.hpp"

namespace mien::evolver {

class SettingStore : public virtual StoreBase {
 public:
  void set_setting(const std::string& key, const std::string& value);
  std::optional<std::string> setting(const std::string& key);

 protected:
  SettingStore() = default;
};

}  // namespace mien::evolver
