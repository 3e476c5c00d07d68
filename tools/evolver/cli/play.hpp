// cli/play.hpp — playing a bank through the runtime as a game does (one Expresser,
// update(dt) per frame) and printing the strongest weights: `play` and `demo` share it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mien/emotion.hpp"

namespace mien::cli {

struct PlayStep {
  Emotion emotion;
  float intensity;
};

// "anger,sadness:0.5,neutral" with `intensity` where none is given; UsageError if bad.
std::vector<PlayStep> parse_steps(const std::string& list, float intensity);

// Plays `steps` from the bank file at `path`, `seconds` each at `fps`, printing the
// strongest few weights every `print_every` frames. Returns 0; Failure if the bank is bad.
int play(const std::string& path, const std::vector<PlayStep>& steps, float seconds, float fps, int print_every,
         std::uint64_t seed);

}  // namespace mien::cli
