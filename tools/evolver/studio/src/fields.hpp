// fields.hpp — request-field parsing for the studio's API: each reader takes the parsed
// body and a key, and refuses a bad value with ApiError 400 naming the field and why;
// plus the run request (a RunSettings from POST /api/run) and keyframes' wire form.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mien/emotion.hpp"
#include "mien/evolver/params.hpp"
#include "mien/evolver/session.hpp"
#include "mien/studio/frames.hpp"
#include "mien/studio/studio.hpp"

namespace mien::studio {

[[noreturn]] void bad(const std::string& message);  // throws ApiError 400
void require_object(const nlohmann::json& body);

// Missing or null: nullopt. Otherwise an integer in [lo, hi] / a finite number in [lo, hi].
std::optional<long long> int_field(const nlohmann::json& body, const char* key, long long lo, long long hi);
std::optional<double> number_field(const nlohmann::json& body, const char* key, double lo, double hi);
std::string string_field(const nlohmann::json& body, const char* key);              // required
std::vector<std::string> string_list(const nlohmann::json& body, const char* key);  // missing: empty
Emotion emotion_field(const nlohmann::json& body, const char* key);                 // one of the six
// "keyframes": 1..kMaxKeys keyframes of `controls` weights in [0,1].
Keys keys_field(const nlohmann::json& body, std::size_t controls);

// The population a run of strategy `s` has when the request gives none.
int default_population(evolver::Strategy s);
// The GA's parameters a studio run starts from: the mien strategy, its population.
evolver::GaParams studio_defaults();

// POST /api/run's body without "rig": refuses a key it does not know (call first,
// before anything else is checked).
void check_run_keys(const nlohmann::json& body);
// The run the body asks for over the default controls, validated (400 otherwise).
evolver::RunSettings run_settings_field(const nlohmann::json& body);

// Keyframes as the page gets them (weights rounded to 1e-5).
nlohmann::json keys_json(const Keys& keys);

}  // namespace mien::studio
