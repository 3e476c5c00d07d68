// speech.hpp — a text-timed jaw and viseme layer for the sample agent: no audio and no
// phonemes, just the reply's letters timed at a speaking rate, grouped into the mouth
// shapes of Preston Blair's mouth chart, coarticulated with their neighbours and
// smoothed so the mouth never snaps. It writes only the bank's Mouth-region controls
// (mien::classify_control), so a caller that gives the Mouth region to it
// (Expresser::give_region) keeps the mood on the rest of the face.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mien/bank.hpp"

namespace mien::eca {

// Mouth shapes (Preston Blair's chart: A/I, E, O, U, C-D-G-K-N-R-S-Th-Y-Z, F/V, L,
// M/B/P, W/Q, rest) plus the brief gap between words.
enum class Viseme : std::uint8_t { Rest, Gap, AI, E, O, U, Etc, FV, L, MBP, WQ };
inline constexpr std::size_t kVisemeCount = 11;
std::string_view name_of(Viseme v);
// The viseme a lower-case ASCII letter shows on its own (digraphs aside).
Viseme viseme_of(char letter);

// ~13 characters a second is ~2.5 words a second of English (5.2 characters a word).
inline constexpr float kDefaultCharsPerSecond = 13.0f;

class Speech {
 public:
  struct Segment {
    float start = 0, end = 0;  // seconds from the start of speech
    Viseme viseme = Viseme::Rest;
  };

  // The mouth controls are found by name in `bank` (or `control_names`, in bank order).
  explicit Speech(const Bank& bank);
  explicit Speech(std::vector<std::string> control_names);

  // Starts saying `text` at `chars_per_second` (clamped to [2, 40]; non-finite or <= 0
  // gives the default): t = 0 is its first letter.
  void start(std::string_view text, float chars_per_second = kDefaultCharsPerSecond);

  // True while the mouth moves for the text: 0 <= t < duration().
  bool speaking(float t) const { return t >= 0.0f && t < duration_; }
  // Seconds from the first letter until the mouth is back at rest after the last one
  // (punctuation at the end adds no pause). 0 for no text.
  float duration() const { return duration_; }

  // Writes every Mouth-region control of the bank into `controls` (one float per bank
  // control, bank order) for time t, and no other control. With `baseline` (e.g. the
  // Expresser's weights(), region gain lowered while speaking) each mouth control is the
  // larger of the viseme and the baseline, the baseline's jaw and lip opening pressed
  // shut while the lips close for m/b/p. Outside [0, duration()) the visemes are 0.
  // A `controls` (or non-empty `baseline`) shorter than the bank's controls writes nothing.
  void mouth(float t, std::span<float> controls, std::span<const float> baseline = {}) const;

  // Seconds from the start of speech at which the byte at `offset` of the text given to
  // start() is reached (a BML <sync> mark there); past the text, when the last letter ends.
  float time_of(std::size_t offset) const;

  const std::vector<Segment>& segments() const { return segments_; }
  const std::vector<std::size_t>& mouth_controls() const { return mouth_; }

  // The fastest any control moves (per second): a frame at 30 fps changes a control by
  // at most kMaxSpeed / 30.
  static constexpr float kMaxSpeed = 7.0f;

 private:
  // Channels the visemes drive (AU10, AU16, AU18, AU20, AU22, AU24, AU25, AU26) and the
  // internal lip closure.
  static constexpr std::size_t kChannels = 9;
  static constexpr float kSampleRate = 200.0f;

  std::vector<std::string> names_;
  std::vector<std::size_t> mouth_;                // bank indices of Mouth-region controls
  std::vector<int> mouth_channel_;                // per mouth control: its channel, -1 none
  std::vector<bool> mouth_opens_;                 // per mouth control: AU25/AU26/AU27
  std::array<int, kChannels> channel_control_{};  // bank index per channel, -1 none
  std::vector<Segment> segments_;
  std::vector<float> letter_time_;                // per byte of the text: when it is reached
  std::vector<std::array<float, kChannels>> samples_;  // at kSampleRate from t = 0
  float duration_ = 0;
};

}  // namespace mien::eca
