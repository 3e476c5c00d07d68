// mien/bank/facs_targets.hpp — the target AUs of each basic emotion (Matsumoto & Ekman
// 2008, the dissertation's Table 5): a tools-side FACS fact, used by the prototype banks
// here and by the evolver (its evolving sets, starter data and plausibility checks). In
// mien::bank_writer, the lowest tools library both use; the runtime never needs it.
// Pure constexpr data; no allocation, no I/O.
#pragma once

#include <span>

#include "mien/emotion.hpp"

namespace mien::facs {

namespace detail {
inline constexpr int kTargetHappiness[] = {6, 12};
inline constexpr int kTargetSadness[] = {1, 4, 15, 17};
inline constexpr int kTargetAnger[] = {4, 5, 7, 22, 23, 24};
inline constexpr int kTargetFear[] = {1, 2, 4, 5, 7, 20, 25, 26};
inline constexpr int kTargetSurprise[] = {1, 2, 5, 25, 26};
inline constexpr int kTargetDisgust[] = {10, 16, 22, 25, 26};
}  // namespace detail

// The target gene components of an emotion: its AUs in Matsumoto & Ekman 2008
// (the dissertation's Table 5), "or" alternatives all included. Empty for Neutral.
constexpr std::span<const int> target_aus(Emotion e) noexcept {
  switch (e) {
    case Emotion::Happiness: return detail::kTargetHappiness;
    case Emotion::Sadness: return detail::kTargetSadness;
    case Emotion::Anger: return detail::kTargetAnger;
    case Emotion::Fear: return detail::kTargetFear;
    case Emotion::Surprise: return detail::kTargetSurprise;
    case Emotion::Disgust: return detail::kTargetDisgust;
    case Emotion::Neutral: break;
  }
  return {};
}

}  // namespace mien::facs
