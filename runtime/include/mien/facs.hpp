// mien/facs.hpp — the FACS facts the runtime and the tools share: the 43 controls of the
// default head (37 action units + 6 emotion composites), the AUs each composite drives
// (RigMap expands composites into them) and control-name parsing. The evolver's target
// AUs per emotion live with the tools (mien/bank/facs_targets.hpp).
// Pure constexpr data; no allocation, no I/O.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <string_view>

#include "mien/emotion.hpp"

namespace mien::facs {

struct ControlInfo {
  std::string_view code;       // control name as it appears in banks and rigs: "AU12", "Anger"
  std::string_view facs_name;  // FACS description: "lip corner puller"
  int au;                      // AU number, or 0 for a composite
  Emotion composite;           // the composite's emotion, Neutral for an AU
};

inline constexpr std::size_t kDefaultControlCount = 43;

// Of which action units (the first ones; the composites follow).
inline constexpr std::size_t kDefaultAuCount = 37;

// The default head's control order (37 AUs ascending, then the six composites).
// Banks store their own control list; this is only the default.
inline constexpr std::array<ControlInfo, kDefaultControlCount> kDefaultControls = {{
    {"AU1", "inner brow raiser", 1, Emotion::Neutral},
    {"AU2", "outer brow raiser", 2, Emotion::Neutral},
    {"AU4", "brow lowerer", 4, Emotion::Neutral},
    {"AU5", "upper lid raiser", 5, Emotion::Neutral},
    {"AU6", "cheek raiser", 6, Emotion::Neutral},
    {"AU7", "lid tightener", 7, Emotion::Neutral},
    {"AU9", "nose wrinkler", 9, Emotion::Neutral},
    {"AU10", "upper lip raiser", 10, Emotion::Neutral},
    {"AU11", "nasolabial deepener", 11, Emotion::Neutral},
    {"AU12", "lip corner puller", 12, Emotion::Neutral},
    {"AU13", "sharp lip puller", 13, Emotion::Neutral},
    {"AU14", "dimpler", 14, Emotion::Neutral},
    {"AU15", "lip corner depressor", 15, Emotion::Neutral},
    {"AU16", "lower lip depressor", 16, Emotion::Neutral},
    {"AU17", "chin raiser", 17, Emotion::Neutral},
    {"AU18", "lip pucker", 18, Emotion::Neutral},
    {"AU20", "lip stretcher", 20, Emotion::Neutral},
    {"AU22", "lip funneler", 22, Emotion::Neutral},
    {"AU23", "lip tightener", 23, Emotion::Neutral},
    {"AU24", "lip pressor", 24, Emotion::Neutral},
    {"AU25", "lips part", 25, Emotion::Neutral},
    {"AU26", "jaw drop", 26, Emotion::Neutral},
    {"AU27", "mouth stretch", 27, Emotion::Neutral},
    {"AU28", "lip suck", 28, Emotion::Neutral},
    {"AU38", "nostril dilator", 38, Emotion::Neutral},
    {"AU41", "lid droop", 41, Emotion::Neutral},
    {"AU43", "eyes closed", 43, Emotion::Neutral},
    {"AU51", "head turn left", 51, Emotion::Neutral},
    {"AU52", "head turn right", 52, Emotion::Neutral},
    {"AU53", "head up", 53, Emotion::Neutral},
    {"AU54", "head down", 54, Emotion::Neutral},
    {"AU55", "head tilt left", 55, Emotion::Neutral},
    {"AU56", "head tilt right", 56, Emotion::Neutral},
    {"AU61", "eyes turn left", 61, Emotion::Neutral},
    {"AU62", "eyes turn right", 62, Emotion::Neutral},
    {"AU63", "eyes up", 63, Emotion::Neutral},
    {"AU64", "eyes down", 64, Emotion::Neutral},
    {"Happiness", "happiness composite", 0, Emotion::Happiness},
    {"Sadness", "sadness composite", 0, Emotion::Sadness},
    {"Anger", "anger composite", 0, Emotion::Anger},
    {"Fear", "fear composite", 0, Emotion::Fear},
    {"Surprise", "surprise composite", 0, Emotion::Surprise},
    {"Disgust", "disgust composite", 0, Emotion::Disgust},
}};
static_assert(
    [] {
      for (std::size_t i = 0; i < kDefaultControlCount; ++i)
        if ((kDefaultControls[i].au != 0) != (i < kDefaultAuCount)) return false;
      return true;
    }(),
    "the default controls are kDefaultAuCount AUs, then the composites");

// The AUs a composite control drives, each at the composite's weight: the EMFACS
// prototypes (happiness 6+12; sadness 1+4+15; surprise 1+2+5+26;
// fear 1+2+4+5+7+20+26; anger 4+5+7+23; disgust 9+15+16). Empty for Neutral.
namespace detail {
inline constexpr int kCompositeHappiness[] = {6, 12};
inline constexpr int kCompositeSadness[] = {1, 4, 15};
inline constexpr int kCompositeAnger[] = {4, 5, 7, 23};
inline constexpr int kCompositeFear[] = {1, 2, 4, 5, 7, 20, 26};
inline constexpr int kCompositeSurprise[] = {1, 2, 5, 26};
inline constexpr int kCompositeDisgust[] = {9, 15, 16};
}  // namespace detail

constexpr std::span<const int> composite_aus(Emotion e) noexcept {
  switch (e) {
    case Emotion::Happiness: return detail::kCompositeHappiness;
    case Emotion::Sadness: return detail::kCompositeSadness;
    case Emotion::Anger: return detail::kCompositeAnger;
    case Emotion::Fear: return detail::kCompositeFear;
    case Emotion::Surprise: return detail::kCompositeSurprise;
    case Emotion::Disgust: return detail::kCompositeDisgust;
    case Emotion::Neutral: break;
  }
  return {};
}

// "AU12" / "au12" -> 12; anything else -> nullopt.
std::optional<int> parse_au(std::string_view code) noexcept;

// The composite a control name stands for ("Anger", "anger" -> Anger); nullopt if
// the name is not one of the six composites.
std::optional<Emotion> parse_composite(std::string_view code) noexcept;

// Index of a control in kDefaultControls by code (case-insensitive), or -1.
int default_control_index(std::string_view code) noexcept;

}  // namespace mien::facs
