// mien/text.hpp — the text helpers every part of mien shares: trim() and iequals(),
// which names and fields are matched with (ASCII only, as every name mien matches is),
// and quote_each()/quote_into(), how a user's text is quoted in a message. Constexpr
// and allocation-free, so the runtime, the tools and the samples share one copy
// (tools that build std::string messages use mien/tools/quoted.hpp).
#pragma once

#include <cstddef>
#include <string_view>

namespace mien {

// ' ', '\t', '\r', '\n', '\v', '\f': what std::isspace calls space in the "C" locale.
constexpr bool is_ascii_space(char c) noexcept {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
}

// `s` without its leading and trailing ASCII whitespace (a view into `s`).
constexpr std::string_view trim(std::string_view s) noexcept {
  while (!s.empty() && is_ascii_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_ascii_space(s.back())) s.remove_suffix(1);
  return s;
}

constexpr char ascii_lower(char c) noexcept { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; }

// ASCII case-insensitive equality, the comparison mien uses for every name it matches
// (emotions, controls, rig targets, HTTP header names).
constexpr bool iequals(std::string_view a, std::string_view b) noexcept {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (ascii_lower(a[i]) != ascii_lower(b[i])) return false;
  return true;
}

// How every message of mien quotes a user's text (a name, an id, a file's field), so a
// message stays one printable line whatever the text holds: in double quotes; '"' and
// '\\' escaped with a backslash; newline, carriage return and tab as \n \r \t; every
// other control byte (below 0x20, 0x7f) and every byte that is not part of well-formed
// UTF-8 as \xNN; the C1 controls U+0080..U+009F (which some terminals obey) as \u00NN;
// other UTF-8 as it is. After `max_chars` characters of `s` the quote ends with "..."
// after the closing quote. `put(char)` receives each output character.
template <class Put>
constexpr void quote_each(std::string_view s, std::size_t max_chars, Put&& put) {
  constexpr char hex[] = "0123456789abcdef";
  const auto byte_escape = [&](unsigned char c, char kind) {
    put('\\');
    put(kind);
    if (kind == 'u') {
      put('0');
      put('0');
    }
    put(hex[c >> 4]);
    put(hex[c & 15]);
  };
  put('"');
  std::size_t i = 0, chars = 0;
  while (i < s.size()) {
    if (chars == max_chars) {
      put('"');
      put('.');
      put('.');
      put('.');
      return;
    }
    ++chars;
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      ++i;
      if (c == '"' || c == '\\') {
        put('\\');
        put(static_cast<char>(c));
      } else if (c == '\n' || c == '\r' || c == '\t') {
        put('\\');
        put(c == '\n' ? 'n' : c == '\r' ? 'r' : 't');
      } else if (c < 0x20 || c == 0x7f) {
        byte_escape(c, 'x');
      } else {
        put(static_cast<char>(c));
      }
      continue;
    }
    // A UTF-8 sequence: its length from the lead byte, then each continuation byte and
    // the shortest-form and range rules (RFC 3629) checked; a bad one is one \xNN.
    const std::size_t len = c >= 0xc2 && c <= 0xdf ? 2 : c >= 0xe0 && c <= 0xef ? 3 : c >= 0xf0 && c <= 0xf4 ? 4 : 0;
    bool good = len != 0 && i + len <= s.size();
    for (std::size_t k = 1; good && k < len; ++k) good = (static_cast<unsigned char>(s[i + k]) & 0xc0) == 0x80;
    if (good && len == 3) {
      const auto c1 = static_cast<unsigned char>(s[i + 1]);
      good = !(c == 0xe0 && c1 < 0xa0) && !(c == 0xed && c1 >= 0xa0);  // overlong; surrogates
    }
    if (good && len == 4) {
      const auto c1 = static_cast<unsigned char>(s[i + 1]);
      good = !(c == 0xf0 && c1 < 0x90) && !(c == 0xf4 && c1 >= 0x90);  // overlong; > U+10FFFF
    }
    if (!good) {
      byte_escape(c, 'x');
      ++i;
      continue;
    }
    if (len == 2 && c == 0xc2 && static_cast<unsigned char>(s[i + 1]) < 0xa0) {
      byte_escape(static_cast<unsigned char>(s[i + 1]), 'u');  // C1 control U+0080..U+009F
    } else {
      for (std::size_t k = 0; k < len; ++k) put(s[i + k]);
    }
    i += len;
  }
  put('"');
}

// quote_each() into a fixed buffer of `cap` bytes, NUL-terminated; output that does not
// fit is cut (never inside an escape it began, never inside a UTF-8 sequence). Returns
// the length written (without the NUL). For the runtime's fixed-size messages.
constexpr std::size_t quote_into(char* out, std::size_t cap, std::string_view s, std::size_t max_chars = 64) noexcept {
  if (cap == 0) return 0;
  std::size_t n = 0;
  bool full = false;
  // Buffers each output unit (an escape or a UTF-8 sequence is at most 6 bytes) so a
  // unit is written whole or not at all.
  char unit[8] = {};
  std::size_t unit_len = 0;
  const auto flush = [&] {
    if (!full && n + unit_len < cap) {
      for (std::size_t k = 0; k < unit_len; ++k) out[n++] = unit[k];
    } else {
      full = true;
    }
    unit_len = 0;
  };
  quote_each(s, max_chars, [&](char ch) {
    const auto c = static_cast<unsigned char>(ch);
    // A new unit starts at a backslash, an ASCII character or a UTF-8 lead byte, unless
    // the unit so far is an escape still being written.
    const bool in_escape = unit_len > 0 && unit[0] == '\\' &&
                           (unit_len < 2 || (unit[1] == 'x' && unit_len < 4) || (unit[1] == 'u' && unit_len < 6));
    const bool continuation = (c & 0xc0) == 0x80;
    if (unit_len > 0 && !in_escape && !continuation) flush();
    unit[unit_len++] = ch;
  });
  if (unit_len > 0) flush();
  out[n] = '\0';
  return n;
}

}  // namespace mien
