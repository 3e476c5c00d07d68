// mien/tools/quoted.hpp — a user's text quoted for a tool's message (std::string), by
// the one rule of mien/text.hpp's quote_each(): one printable line in double quotes,
// control bytes and broken UTF-8 escaped, long text cut after max_chars with "...".
// Tools-facing (not in mien/mien.hpp): the runtime itself uses quote_into().
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "mien/text.hpp"

namespace mien {

inline std::string quoted(std::string_view s, std::size_t max_chars = 64) {
  std::string out;
  out.reserve(s.size() < max_chars ? s.size() + 2 : max_chars + 5);
  quote_each(s, max_chars, [&](char c) { out += c; });
  return out;
}

}  // namespace mien
