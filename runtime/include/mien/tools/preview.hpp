// mien/tools/preview.hpp — how a keyframe list plays in time, for tools that show
// candidates (the evolver's studio, renderers, GIFs): the same timeline, easing and
// hold as an Expresser started from neutral with AfterPlay::Loop and
// transition_seconds <= 0 (a test holds the two together). Frame 0 is neutral,
// key i is reached at frame (i+1) * frames_per_key, the last key is held
// hold_frames, then the face eases back to neutral over one key interval and loops.
// Tools-facing (not in mien/mien.hpp); it lives in mien::runtime because it shares the
// Expresser's playback kernels.
#pragma once

#include <cstddef>
#include <span>

#include "mien/bank.hpp"

namespace mien {

// Seconds of one play: key_count key intervals plus the hold.
float preview_play_seconds(std::size_t key_count, const Timing& timing) noexcept;

// Seconds of one loop cycle: the play plus the return to neutral (one key interval).
float preview_cycle_seconds(std::size_t key_count, const Timing& timing) noexcept;

// Weights at time t (seconds). `keys` is key-major: key k's weight of control c at
// k * control_count + c. With loop, t wraps every cycle; without, the face stays on
// the last key after the play. Writes control_count weights; does nothing if a span
// is too short or key_count is 0.
void sample_preview(std::span<const float> keys, std::size_t key_count, std::size_t control_count,
                    const Timing& timing, float t, bool loop, std::span<float> out) noexcept;

}  // namespace mien
