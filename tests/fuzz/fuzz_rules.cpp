// tests/fuzz/fuzz_rules.cpp — libFuzzer target for the ECA sample's rules parser
// (samples/eca_demo/src/rules.cpp): any text either parses into rules that match every
// line (a rule or the fallback) or is refused with one RulesError line naming the
// source and line. Input: the rules text, then (after a NUL, if any) a line to match.
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <string_view>

#include "fuzz_check.hpp"
#include "rules.hpp"

namespace {

using mien::fuzz::expect;
using mien::fuzz::expect_one_line;

void check_phrase(std::string_view text) {
  const std::string p = mien::eca::normalise_phrase(text);
  expect(!p.empty() && p.front() == ' ' && p.back() == ' ', "a normalised phrase is padded with spaces");
  expect(p.find("  ") == std::string::npos, "runs of separators become one space");
  for (char c : p) expect(c == ' ' || !(c >= 'A' && c <= 'Z'), "a normalised phrase is lower case");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const std::size_t nul = input.find('\0');
  const std::string_view text = input.substr(0, nul);
  const std::string_view line = nul == std::string_view::npos ? std::string_view() : input.substr(nul + 1);
  check_phrase(line);
  mien::eca::Rules rules;
  try {
    rules = mien::eca::parse_rules(text, "fuzz.txt");
  } catch (const mien::eca::RulesError& e) {
    expect_one_line(e.what(), "parse_rules");
    expect(std::strncmp(e.what(), "fuzz.txt", 8) == 0, "a rules error names the source");
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: parse_rules threw something other than RulesError: %s\n", e.what());
    __builtin_trap();
  }
  expect(rules.settings.half_life > 0.0f && rules.settings.threshold >= 0.0f, "settings are usable");
  for (const auto& rule : rules.rules) {
    expect(!rule.reply.empty() && !rule.patterns.empty(), "every rule has a reply and a match");
    for (std::size_t e : rule.events) expect(e < rules.events.size(), "rule events are defined events");
  }
  const mien::eca::Rule& matched = rules.match(line);
  expect(!matched.reply.empty() || &matched == &rules.fallback, "match gives a rule or the fallback");
  return 0;
}
