// mien/evolver/rater.hpp — the one interface every rating source implements (the
// studio, the simulated users, an external command): given the emotion, the rig's
// controls and the shown candidates' keyframes, return one rating 1..10 per candidate
// and the user's word (continue, satisfied, abort), optionally with keyframes to add
// to the positive/negative face samples and a request to retrain the surrogate.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mien/emotion.hpp"

namespace mien::evolver {

// A rater failed or answered something unusable; what() names the problem.
struct RaterError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Candidate {
  std::string id;                              // "c<id>", unique within the request
  std::vector<std::vector<float>> keyframes;   // [key][control]; playback starts at neutral
  float surrogate = -1.0f;                     // the surrogate's score (-1: none); for display
};

struct RateRequest {
  Emotion emotion = Emotion::Neutral;
  int generation = 0;
  std::vector<std::string> controls;
  float fps = 24.0f;
  int frames_per_key = 4;
  int hold_frames = 8;
  std::vector<Candidate> candidates;
};

enum class Decision { Continue, Satisfied, Abort };
const char* to_string(Decision d);

struct SampleRef {
  std::string id;  // candidate id from the request
  int key = 0;     // 0-based keyframe index
};

struct RateReply {
  std::vector<int> ratings;              // one per candidate, 1..10, in request order;
                                         // may be empty only with Decision::Abort
  Decision decision = Decision::Continue;
  std::vector<SampleRef> add_positive;
  std::vector<SampleRef> add_negative;
  bool retrain = false;
  // Non-zero: the rater already trained this surrogate (stored in the project, on the
  // emotion's samples plus add_positive/add_negative) while the generation was on show;
  // the run switches to it instead of training again. Needs a store.
  std::int64_t surrogate_id = 0;
};

class Rater {
 public:
  virtual ~Rater() = default;
  // Throws RaterError when no usable reply can be had.
  virtual RateReply rate(const RateRequest& request) = 0;
  // The run is over; `result` describes it. Default: nothing.
  virtual void done(const nlohmann::json& result) { (void)result; }
  // "sim:seed=3", "cmd:<program>", "studio": recorded with ratings and in banks.
  virtual std::string name() const = 0;
};

// Checks a reply against its request (count, range, sample references); throws
// RaterError naming the first problem. Every Rater's reply passes through this.
void check_reply(const RateRequest& request, const RateReply& reply);

}  // namespace mien::evolver
