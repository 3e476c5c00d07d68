// mien/limits.hpp — the runtime's fixed capacities. Per-agent state is sized by these
// at compile time, so an Expresser never allocates; banks and rigs beyond them are
// refused at set-up with Errc::CapacityExceeded.
#pragma once

#include <cstddef>

namespace mien {

// Controls a bank may have (the default head has 43; ARKit-only banks have 52).
inline constexpr std::size_t kMaxControls = 64;

// Keyframes a variant may have (the dissertation's default is 5).
inline constexpr std::size_t kMaxKeys = 64;

// A bank's timing (mien::Timing): at most this many frames from one keyframe to the next
// and held on the last, and at most these seconds. A facial action's onset or offset
// lasts well under a second or two and an apex is held a few seconds, so these bounds
// leave room for any expression while bounding what a bank can ask of whoever plays it:
// a variant lasts at most (kMaxKeys - 1) x 4 s + 10 s = 262 s and at most
// (kMaxKeys - 1) x 240 + 480 = 15,600 frames.
inline constexpr unsigned kMaxFramesPerKey = 240;
inline constexpr unsigned kMaxHoldFrames = 480;
inline constexpr float kMaxKeySeconds = 4.0f;
inline constexpr float kMaxHoldSeconds = 10.0f;

// Variants one emotion may have (picks are remembered as 16-bit indices).
inline constexpr std::size_t kMaxVariantsPerEmotion = 0xFFFE;

// Variants remembered per emotion for the "spread over the bank" rule.
inline constexpr std::size_t kRecentPicks = 3;

// Emotions an agent can mix in beside the one express() shows (Expresser::blend): with
// the expressed one, three emotions at once.
inline constexpr std::size_t kMaxBlends = 2;

// Controls an agent can drive directly at once (Expresser::drive, BML faceFacs).
inline constexpr std::size_t kMaxDriven = 8;

// (control -> target, weight) pairs a RigMap can hold.
inline constexpr std::size_t kMaxRigMapEntries = 1024;

// Morph targets a RigMap can address.
inline constexpr std::size_t kMaxRigTargets = 1024;

}  // namespace mien
