// records.cpp — RunStatus's words and the run-sample source id (see records.hpp).
#include "mien/evolver/records.hpp"

#include <array>
#include <ostream>
#include <utility>

namespace mien::evolver {

namespace {
constexpr std::array<std::pair<RunStatus, const char*>, 5> kStatusWords{{
    {RunStatus::Running, "running"},
    {RunStatus::Converged, "converged"},
    {RunStatus::Aborted, "aborted"},
    {RunStatus::Limit, "limit"},
    {RunStatus::Failed, "failed"},
}};
}  // namespace

const char* to_string(RunStatus s) {
  for (const auto& [status, word] : kStatusWords)
    if (status == s) return word;
  return "running";
}

bool parse_run_status(std::string_view text, RunStatus& out) {
  for (const auto& [status, word] : kStatusWords) {
    if (text == word) {
      out = status;
      return true;
    }
  }
  return false;
}

std::ostream& operator<<(std::ostream& os, RunStatus s) { return os << to_string(s); }

std::string run_sample_source(const std::string& run_id, int generation, const std::string& candidate, int key) {
  return "run:" + run_id + "/g" + std::to_string(generation) + "/" + candidate + "/k" + std::to_string(key);
}

}  // namespace mien::evolver
