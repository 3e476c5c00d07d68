// mien/checksum.hpp — CRC-32 (IEEE 802.3 polynomial, the value zlib's crc32 gives),
// used for the bank's integrity field. Incremental: pass the previous value back in.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace mien {

std::uint32_t crc32(std::span<const std::byte> bytes, std::uint32_t previous = 0) noexcept;

}  // namespace mien
