// rater.cpp — reply validation shared by every rater (see rater.hpp).
#include "mien/evolver/rater.hpp"

#include <algorithm>

#include "mien/tools/quoted.hpp"

namespace mien::evolver {

const char* to_string(Decision d) {
  switch (d) {
    case Decision::Continue: return "continue";
    case Decision::Satisfied: return "satisfied";
    case Decision::Abort: return "abort";
  }
  return "continue";
}

void check_reply(const RateRequest& request, const RateReply& reply) {
  if (reply.ratings.empty() && reply.decision == Decision::Abort) {
    // an abort before every candidate is rated: nothing is rated
  } else if (reply.ratings.size() != request.candidates.size())
    throw RaterError("expected " + std::to_string(request.candidates.size()) + " ratings, got " +
                     std::to_string(reply.ratings.size()));
  for (std::size_t i = 0; i < reply.ratings.size(); ++i)
    if (reply.ratings[i] < 1 || reply.ratings[i] > 10)
      throw RaterError("rating " + std::to_string(i + 1) + " is " + std::to_string(reply.ratings[i]) +
                       ", not in 1..10");
  auto check_ref = [&](const SampleRef& r, const char* list) {
    auto it = std::find_if(request.candidates.begin(), request.candidates.end(),
                           [&](const Candidate& c) { return c.id == r.id; });
    if (it == request.candidates.end())
      throw RaterError(std::string(list) + " names unknown candidate " + mien::quoted(r.id));
    if (r.key < 0 || r.key >= static_cast<int>(it->keyframes.size()))
      throw RaterError(std::string(list) + " asks for key " + std::to_string(r.key) + " of " + mien::quoted(r.id) +
                       ", which has " + std::to_string(it->keyframes.size()) + " keys");
  };
  for (const auto& r : reply.add_positive) check_ref(r, "add_positive");
  for (const auto& r : reply.add_negative) check_ref(r, "add_negative");
}

}  // namespace mien::evolver
