// glb_bytes.hpp — little-endian words of a GLB container (glTF 2.0 spec, "Binary glTF
// Layout": every header and chunk field is a little-endian uint32). Internal to
// mien::rig: read by the loader (gltf.cpp), read and written by the brow painter
// (brows.cpp).
#pragma once

#include <cstdint>
#include <vector>

namespace mien::rig::detail {

inline std::uint32_t le32(const std::uint8_t* p) {
  return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 | std::uint32_t(p[3]) << 24;
}

inline void put32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) out.push_back(std::uint8_t(v >> (8 * k)));
}

}  // namespace mien::rig::detail
