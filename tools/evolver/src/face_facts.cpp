// face_facts.cpp — the plausibility lists of face_facts.hpp.
#include "mien/evolver/face_facts.hpp"

namespace mien::evolver {

std::span<const int> plausible_extra_aus(Emotion e) {
  static constexpr int happiness[] = {7, 13, 25, 26, 38};
  static constexpr int sadness[] = {11, 14, 25, 41, 64};
  static constexpr int anger[] = {9, 10, 17, 25, 38};
  static constexpr int fear[] = {11, 16, 25, 27, 38};
  static constexpr int surprise[] = {16, 27, 38, 63};
  static constexpr int disgust[] = {4, 7, 17, 38};
  switch (e) {
    case Emotion::Happiness: return happiness;
    case Emotion::Sadness: return sadness;
    case Emotion::Anger: return anger;
    case Emotion::Fear: return fear;
    case Emotion::Surprise: return surprise;
    case Emotion::Disgust: return disgust;
    case Emotion::Neutral: break;
  }
  return {};
}

std::span<const int> conflicting_aus(Emotion e) {
  static constexpr int happiness[] = {1, 4, 15, 20};
  static constexpr int sadness[] = {5, 12, 13, 27};
  static constexpr int anger[] = {1, 2, 12, 13};
  static constexpr int fear[] = {9, 12, 13, 43};
  static constexpr int surprise[] = {4, 7, 9, 24, 43};
  static constexpr int disgust[] = {1, 2, 5, 12};
  switch (e) {
    case Emotion::Happiness: return happiness;
    case Emotion::Sadness: return sadness;
    case Emotion::Anger: return anger;
    case Emotion::Fear: return fear;
    case Emotion::Surprise: return surprise;
    case Emotion::Disgust: return disgust;
    case Emotion::Neutral: break;
  }
  return {};
}

std::span<const std::pair<int, int>> alternative_aus(Emotion e) {
  static constexpr std::pair<int, int> anger[] = {{5, 7}};
  static constexpr std::pair<int, int> lips_or_jaw[] = {{25, 26}};
  switch (e) {
    case Emotion::Anger: return anger;
    case Emotion::Disgust:
    case Emotion::Fear:
    case Emotion::Surprise: return lips_or_jaw;
    default: break;
  }
  return {};
}

std::span<const int> random_movement_aus() {
  static constexpr int aus[] = {1,  2,  4,  5,  6,  7,  9,  10, 11, 12, 13, 14, 15, 16, 17, 18, 20,
                                22, 23, 24, 25, 26, 27, 28, 38, 41, 43, 51, 52, 61, 62, 63, 64};
  return aus;
}

std::span<const std::pair<int, int>> implausible_pairs() {
  static constexpr std::pair<int, int> pairs[] = {
      {61, 62},  // eyes turn left and right
      {51, 52},  // head turns left and right
      {53, 54},  // head up and down
      {55, 56},  // head tilts left and right
      {63, 64},  // eyes up and down
      {5, 43},   // upper lid raised while eyes closed
      {24, 26},  // lips pressed while the jaw drops
      {18, 20},  // lips puckered and stretched
  };
  return pairs;
}

}  // namespace mien::evolver
