// mien/emotion.hpp — the seven expressive states mien knows (Neutral and the six
// basic emotions), their canonical names and allocation-free parsing.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

#include "mien/text.hpp"  // iequals(), which every name match uses

namespace mien {

// Values are part of the bank format (schemas/bank.fbs `Emotion`); never renumber.
enum class Emotion : std::uint8_t {
  Neutral = 0,
  Happiness = 1,
  Sadness = 2,
  Anger = 3,
  Fear = 4,
  Surprise = 5,
  Disgust = 6,
};

inline constexpr std::size_t kEmotionCount = 7;

inline constexpr std::array<Emotion, kEmotionCount> kAllEmotions = {
    Emotion::Neutral, Emotion::Happiness, Emotion::Sadness, Emotion::Anger,
    Emotion::Fear,    Emotion::Surprise,  Emotion::Disgust};

// The six basic emotions, without Neutral.
inline constexpr std::array<Emotion, 6> kBasicEmotions = {
    Emotion::Happiness, Emotion::Sadness,  Emotion::Anger,
    Emotion::Fear,      Emotion::Surprise, Emotion::Disgust};

constexpr std::size_t index_of(Emotion e) noexcept { return static_cast<std::size_t>(e); }

// Lower-case canonical name: "neutral", "happiness", "sadness", "anger", "fear",
// "surprise", "disgust".
constexpr std::string_view name_of(Emotion e) noexcept {
  constexpr std::array<std::string_view, kEmotionCount> names = {
      "neutral", "happiness", "sadness", "anger", "fear", "surprise", "disgust"};
  const auto i = index_of(e);
  return i < names.size() ? names[i] : std::string_view{"invalid"};
}

// Case-insensitive; accepts the canonical names, the composite control names
// ("Happiness", ...) and the adjectives people type ("happy", "sad", "angry",
// "afraid"/"scared", "surprised", "disgusted"). Returns nullopt for anything else.
std::optional<Emotion> parse_emotion(std::string_view text) noexcept;

}  // namespace mien
