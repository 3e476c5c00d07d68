// emotion.cpp — parsing of emotion and FACS control names (case-insensitive, no
// allocation).
#include <charconv>

#include "mien/emotion.hpp"
#include "mien/facs.hpp"

namespace mien {

std::optional<Emotion> parse_emotion(std::string_view text) noexcept {
  struct Alias {
    std::string_view word;
    Emotion emotion;
  };
  constexpr Alias aliases[] = {
      {"neutral", Emotion::Neutral},     {"none", Emotion::Neutral},
      {"happiness", Emotion::Happiness}, {"happy", Emotion::Happiness},
      {"joy", Emotion::Happiness},       {"sadness", Emotion::Sadness},
      {"sad", Emotion::Sadness},         {"anger", Emotion::Anger},
      {"angry", Emotion::Anger},         {"fear", Emotion::Fear},
      {"afraid", Emotion::Fear},         {"scared", Emotion::Fear},
      {"surprise", Emotion::Surprise},   {"surprised", Emotion::Surprise},
      {"disgust", Emotion::Disgust},     {"disgusted", Emotion::Disgust},
  };
  for (const auto& a : aliases)
    if (iequals(text, a.word)) return a.emotion;
  return std::nullopt;
}

namespace facs {

std::optional<int> parse_au(std::string_view code) noexcept {
  if (code.size() < 3 || !(code[0] == 'A' || code[0] == 'a') || !(code[1] == 'U' || code[1] == 'u'))
    return std::nullopt;
  int n = 0;
  const char* first = code.data() + 2;
  const char* last = code.data() + code.size();
  auto [p, ec] = std::from_chars(first, last, n);
  if (ec != std::errc{} || p != last || n <= 0 || *first == '0') return std::nullopt;
  return n;
}

std::optional<Emotion> parse_composite(std::string_view code) noexcept {
  for (Emotion e : kBasicEmotions)
    if (iequals(code, name_of(e))) return e;
  return std::nullopt;
}

int default_control_index(std::string_view code) noexcept {
  for (std::size_t i = 0; i < kDefaultControls.size(); ++i)
    if (iequals(code, kDefaultControls[i].code)) return static_cast<int>(i);
  return -1;
}

}  // namespace facs
}  // namespace mien
