// tests/fuzz/fuzz_rater_reply.cpp — libFuzzer target for the command rater's reply
// parser (CommandRater::parse_reply, the seam the external program's line goes
// through): a line either parses into a reply that fits its request (one rating 1..10
// per candidate, or none with abort; sample references to shown candidates and keys) or
// is refused with one RaterError line "rater reply for generation G: ...". Input: one
// byte choosing the request's shape, then the reply line.
#include <cstdio>
#include <exception>
#include <string>

#include "fuzz_check.hpp"
#include "mien/evolver/command_rater.hpp"
#include "mien/evolver/rater.hpp"

namespace {

using mien::fuzz::expect;
using mien::fuzz::expect_one_line;
namespace ev = mien::evolver;

ev::RateRequest make_request(unsigned char shape) {
  ev::RateRequest request;
  request.emotion = mien::kBasicEmotions[shape % 6];
  request.generation = shape % 7;
  request.controls = {"AU1", "AU12", "Happiness"};
  const int candidates = 1 + (shape >> 3) % 4;
  const int keys = 1 + (shape >> 5) % 3;
  for (int c = 0; c < candidates; ++c)
    request.candidates.push_back({"c" + std::to_string(c + 1),
                                  std::vector<std::vector<float>>(keys, std::vector<float>(3, 0.5f)), -1.0f});
  return request;
}

void check_refs(const ev::RateRequest& request, const std::vector<ev::SampleRef>& refs) {
  for (const auto& r : refs) {
    bool found = false;
    for (const auto& c : request.candidates)
      if (c.id == r.id) {
        found = true;
        expect(r.key >= 0 && static_cast<std::size_t>(r.key) < c.keyframes.size(),
               "a sample reference names a shown key");
      }
    expect(found, "a sample reference names a shown candidate");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  if (size < 1) return 0;
  const ev::RateRequest request = make_request(data[0]);
  const std::string line(reinterpret_cast<const char*>(data) + 1, size - 1);
  ev::RateReply reply;
  try {
    reply = ev::CommandRater::parse_reply(line, request);
  } catch (const ev::RaterError& e) {
    const std::string message = e.what();
    expect_one_line(message, "CommandRater::parse_reply");
    const std::string prefix = "rater reply for generation " + std::to_string(request.generation) + ": ";
    expect(message.rfind(prefix, 0) == 0 && message.size() > prefix.size(),
           "a refused reply says which generation and what is wrong");
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: parse_reply threw something other than RaterError: %s\n", e.what());
    __builtin_trap();
  }
  if (reply.ratings.empty()) {
    expect(reply.decision == ev::Decision::Abort, "no ratings only with abort");
  } else {
    expect(reply.ratings.size() == request.candidates.size(), "one rating per candidate");
    for (int r : reply.ratings) expect(r >= 1 && r <= 10, "ratings are 1..10");
  }
  check_refs(request, reply.add_positive);
  check_refs(request, reply.add_negative);
  try {
    ev::check_reply(request, reply);
  } catch (const ev::RaterError& e) {
    std::fprintf(stderr, "fuzz: a parsed reply fails check_reply: %s\n", e.what());
    __builtin_trap();
  }
  return 0;
}
