// target_lookup.hpp — a rig's morph target by its normalised name (the runtime's
// normalize_target_name: case, separators and side spellings folded, so "eyeBlink_L",
// "EyeBlinkLeft" and "eyeblinkleft" are one name). Shared by the eye and brow finders.
#pragma once

#include <array>
#include <string>
#include <string_view>

#include "mien/rig/rig.hpp"
#include "mien/rig_map.hpp"

namespace mien::rig::detail {

inline std::string normalised_name(std::string_view s) {
  std::array<char, 128> buf{};
  const std::size_t n = normalize_target_name(s, buf);
  return std::string(buf.data(), n);
}

// Index of the target whose normalised name is `want` ("eyeblinkleft"), or -1.
inline int find_target(const Rig& rig, const std::string& want) {
  for (std::size_t i = 0; i < rig.targets.size(); ++i)
    if (normalised_name(rig.targets[i].name) == want) return static_cast<int>(i);
  return -1;
}

}  // namespace mien::rig::detail
