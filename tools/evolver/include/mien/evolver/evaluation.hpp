// mien/evolver/evaluation.hpp — the participant evaluation of the dissertation's
// chapter 3 ("Genetic Algorithm Quality"), as mien runs it (issue 14): what a study
// shows and in which order, and the answers it collects. Each participant rates 24
// animations shown one at a time in random order, blind to their source — 2 evolved
// and 2 manual per basic emotion — on identification (the six emotions or "None of the
// above") and four 1-7 scales, with the time from the start of the animation to the
// first answer; then 12 evolved/manual pairs side by side (2 per emotion, the evolved
// one left or right at random) with "Which sequence captures the essence of the
// expression better?". The analysis is in evaluation_stats.hpp; docs/evaluation.md
// has the design, the wording and the dissertation's figures.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mien/emotion.hpp"

namespace mien::evolver::evaluation {

// Where an animation came from. Never shown to a participant.
enum class Source : std::uint8_t { Evolved, Manual };
inline constexpr std::size_t kSourceCount = 2;
std::string_view name_of(Source s);

// The four rating scales, in the order the dissertation asks them (its questions 2-5).
enum class Scale : std::uint8_t { Intensity, Naturalness, Sincerity, Credibility };
inline constexpr std::size_t kScaleCount = 4;
std::string_view name_of(Scale s);

// The identification choices in the dissertation's order (question 1): the six basic
// emotions, then "None of the above" (index 6).
inline constexpr std::array<Emotion, 6> kChoiceEmotions = {Emotion::Anger,     Emotion::Disgust, Emotion::Fear,
                                                           Emotion::Happiness, Emotion::Sadness, Emotion::Surprise};
inline constexpr std::size_t kChoiceCount = 7;
inline constexpr std::size_t kNoneOfTheAbove = 6;
// The choice index of an identification (nullopt = "None of the above").
std::size_t choice_of(std::optional<Emotion> identified);

// One animation of the study: a bank variant of `emotion`.
struct Stimulus {
  Emotion emotion = Emotion::Happiness;
  Source source = Source::Evolved;
  std::string variant_id;
};

// One side-by-side pair: an evolved and a manual variant of the same emotion.
struct Pair {
  Emotion emotion = Emotion::Happiness;
  std::string evolved_id;
  std::string manual_id;
};

// What a study shows every participant: the rated stimuli and the preference pairs.
struct Design {
  std::vector<Stimulus> rated;
  std::vector<Pair> pairs;
};

// The variants a study may draw from, per emotion and source (bank variant ids).
struct Candidates {
  std::map<Emotion, std::vector<std::string>> evolved;
  std::map<Emotion, std::vector<std::string>> manual;
};

struct DesignOptions {
  int rated_per_emotion_and_source = 2;  // the dissertation: 2 x 2 x 6 = 24 rated
  int pairs_per_emotion = 2;             // the dissertation: 12 pairs
  std::uint64_t seed = 1;                // which candidates are drawn
  std::vector<Emotion> emotions{kChoiceEmotions.begin(), kChoiceEmotions.end()};
};

// Draws the design: for each emotion, distinct variants of each source at random
// (seeded), and pairs of distinct evolved/manual variants (a variant may be both rated
// and in a pair, as in the dissertation). Throws std::invalid_argument naming the
// emotion and source when there are too few candidates.
Design compose(const Candidates& candidates, const DesignOptions& options = {});

// One participant's presentation order. The rated stimuli come in a random order, and
// so do the pairs. Exactly half the pairs (rounded down) show the evolved variant on
// the left, at random.
struct Presentation {
  std::vector<int> rated_order;    // indices into Design::rated
  std::vector<int> pair_order;     // indices into Design::pairs
  std::vector<bool> evolved_left;  // per entry of pair_order
};
Presentation present(const Design& design, std::uint64_t study_seed, int participant);

// A participant's answer about one rated stimulus.
struct Rating {
  std::string participant;
  int stimulus = 0;                        // index into Design::rated
  std::optional<Emotion> identified;       // nullopt: "None of the above"
  std::array<int, kScaleCount> scale{};    // 1..7 each
  double reaction_seconds = 0;             // from the animation's start to the first answer
};

// A participant's choice in one pair.
struct Preference {
  std::string participant;
  int pair = 0;  // index into Design::pairs
  Source chosen = Source::Evolved;
};

// What a study's answers teach the surrogate of the animation's intended emotion (opt-in
// per study, StudyRecord::training): an identification of the intended emotion rated
// credible (credibility >= kCredibleForTraining) is a positive, a wrong identification
// (another emotion or "None of the above") a negative; a right identification rated
// less credible teaches nothing. One label per answer, in answer order.
inline constexpr int kCredibleForTraining = 5;
struct TrainingLabel {
  std::string participant;
  int stimulus = 0;  // index into Design::rated
  Emotion emotion = Emotion::Happiness;  // the intended emotion: whose surrogate learns
  bool positive = false;
};
std::vector<TrainingLabel> training_labels(const Design& design, const std::vector<Rating>& ratings);

// Throws std::invalid_argument saying what is wrong with an answer (an index outside
// the design, a scale outside 1..7, a negative or non-finite reaction time).
void check(const Design& design, const Rating& r);
void check(const Design& design, const Preference& p);

}  // namespace mien::evolver::evaluation
