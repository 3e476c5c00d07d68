// tests/fuzz/fuzz_studio_fields.cpp — libFuzzer target for the studio's request-field
// parsing (tools/evolver/studio/src/fields.cpp): any request body either gives values
// inside the ranges the API documents or is refused with ApiError 400 and one line naming
// the field. Covers POST /api/run's body (check_run_keys, run_settings_field) and the
// field readers the other endpoints use (rating, key, emotion, keyframes, string lists).
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>

#include <nlohmann/json.hpp>

#include "fields.hpp"
#include "mien/limits.hpp"
#include "fuzz_check.hpp"

namespace {

using mien::fuzz::expect;
using mien::fuzz::expect_one_line;
using nlohmann::json;
namespace st = mien::studio;

// Runs one reader; a refusal must be a 400 with one line, anything else thrown traps.
template <class F>
bool refused(const char* what, F&& f) {
  try {
    f();
    return false;
  } catch (const st::ApiError& e) {
    expect(e.status == 400, "a bad field is a 400");
    expect_one_line(e.what(), what);
    return true;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: %s threw something other than ApiError: %s\n", what, e.what());
    __builtin_trap();
  }
}

void check_run(const json& body) {
  mien::evolver::RunSettings s;
  if (refused("run_settings_field", [&] {
        st::check_run_keys(body);
        s = st::run_settings_field(body);
      }))
    return;
  const auto& g = s.ga;
  expect(g.population >= 2 && g.population <= 100000, "population in 2..100000");
  expect(g.genes >= 1 && g.genes <= static_cast<int>(mien::kMaxKeys), "genes in 1..64");
  expect(g.p_crossover >= 0 && g.p_crossover <= 1 && g.p_mutation >= 0 && g.p_mutation <= 1,
         "probabilities in [0, 1]");
  expect(g.max_generations >= 1 && g.max_generations <= 10000, "max_generations in 1..10000");
  // An accepted run is stored as JSON and read back on resume.
  try {
    (void)mien::evolver::RunSettings::from_json(s.to_json());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: accepted run settings do not read back: %s\n", e.what());
    __builtin_trap();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  const json body = json::parse(data, data + size, nullptr, false);
  if (body.is_discarded()) return 0;  // the server answers 400 "not JSON" before any field
  if (refused("require_object", [&] { st::require_object(body); })) return 0;
  check_run(body);
  refused("int_field", [&] {
    if (auto r = st::int_field(body, "rating", 1, 10)) expect(*r >= 1 && *r <= 10, "rating in 1..10");
  });
  refused("number_field", [&] {
    if (auto x = st::number_field(body, "p_mutation", 0, 1))
      expect(std::isfinite(*x) && *x >= 0 && *x <= 1, "a number field is finite and in range");
  });
  refused("emotion_field", [&] {
    const auto e = st::emotion_field(body, "emotion");
    expect(e != mien::Emotion::Neutral, "an emotion field is one of the six");
  });
  refused("string_list", [&] { (void)st::string_list(body, "also"); });
  refused("string_field", [&] { (void)st::string_field(body, "name"); });
  refused("keys_field", [&] {
    const st::Keys keys = st::keys_field(body, 39);
    expect(!keys.empty() && keys.size() <= mien::kMaxKeys, "1..64 keyframes");
    for (const auto& k : keys) {
      expect(k.size() == 39, "one weight per control");
      mien::fuzz::expect_unit_weights(k, "keys_field");
    }
  });
  return 0;
}
