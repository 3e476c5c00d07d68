// mien/text.hpp — the two text helpers every part of mien matches names and fields
// with: trim() and iequals(). Constexpr and allocation-free, so the runtime, the tools
// and the samples share them (one copy; ASCII only, as every name mien matches is).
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

}  // namespace mien
