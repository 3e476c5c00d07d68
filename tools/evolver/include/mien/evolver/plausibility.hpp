// mien/evolver/plausibility.hpp — the plausibility table: which AUs no face shows
// together at strength (anatomical contradictions: AU24 lip pressor with AU25/26/27,
// AU5 with AU43, AU61 with AU62, ...) and which AUs contradict an emotion (a jaw drop
// in sadness, a lip corner pull in anger, ...). The table is data —
// tools/evolver/data/plausibility.json, every row with its source and reasoning —
// compiled into the evolver at build time. The `mien` strategy repairs generated
// faces against it, the discerning simulated user marks violations down, and
// `mien-evolver bank lint` reports them.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mien/emotion.hpp"
#include "mien/evolver/controls.hpp"

namespace mien::evolver {

// One row of the table.
struct PlausibilityRule {
  enum class Kind { Pair, Emotion };
  Kind kind = Kind::Pair;
  int a = 0;                      // AU number
  int b = 0;                      // Pair: the other AU; Emotion: unused (0)
  Emotion emotion = Emotion::Neutral;  // Emotion rows: the emotion the AU contradicts
  float threshold = 0.3f;         // violated when the AU (both AUs, for a pair) exceed it
  std::string source;             // e.g. "FACS manual (Ekman, Friesen & Hager 2002)"
  std::string why;                // one sentence of reasoning
};

// One violation found in one face.
struct Violation {
  const PlausibilityRule* rule = nullptr;
  float a = 0, b = 0;             // the activations found (b = 0 for Emotion rows)
  std::string describe() const;   // "AU24 lip pressor 1.00 with AU25 lips part 0.97 (FACS manual ...)"
};

// The compiled-in table, parsed once (thread-safe). Throws std::runtime_error if the
// embedded data is malformed (a build problem, caught by the tests).
std::span<const PlausibilityRule> plausibility_rules();

// Parses a table in the data file's JSON form; throws std::invalid_argument naming the
// row and field on bad input (unknown AU, emotion or kind, threshold outside (0,1]).
std::vector<PlausibilityRule> parse_plausibility(std::string_view json_text);

// The table bound to one rig and one emotion: the rules' AUs resolved to control
// indices once (rules naming an AU the rig lacks drop out; emotion rows of other
// emotions too; Neutral keeps pair rows only). The evolver repairs thousands of faces
// of one rig per generation, so it keeps one checker per run. `rules` must outlive it.
class PlausibilityChecker {
 public:
  PlausibilityChecker(std::vector<std::string> controls, Emotion emotion,
                      std::span<const PlausibilityRule> rules = plausibility_rules());

  const std::vector<std::string>& controls() const { return controls_; }
  Emotion emotion() const { return emotion_; }
  const CompositeFold& fold() const { return fold_; }

  // Violations of `face` (one weight per control, composites folded in first, i.e. the
  // face as seen). Throws std::invalid_argument for a face of the wrong size.
  std::vector<Violation> violations(std::span<const float> face) const;

  // Repairs `face` in place so that violations() is empty: an emotion-contradicting AU
  // is set to 0; of a contradictory pair the weaker AU is set to 0, or the one not in
  // `keep` (AU numbers the face is built around, e.g. its prototype) when exactly one of
  // them is. Composite controls are left alone (the evolver never evolves them).
  // Returns the number of weights changed.
  int repair(std::span<float> face, std::span<const int> keep = {}) const;

 private:
  struct Bound {
    const PlausibilityRule* rule;
    int ia, ib;  // the rule's AUs as control indices (ib = -1 for emotion rows)
  };
  struct Found {
    const Bound* bound;
    float a, b;
  };
  void check_size(std::size_t n) const;
  std::vector<Found> find(std::span<const float> eff) const;

  std::vector<std::string> controls_;
  Emotion emotion_;
  CompositeFold fold_;
  std::vector<Bound> bound_;
};

// One face checked once: PlausibilityChecker(controls, emotion, rules).violations(face).
std::vector<Violation> violations(const std::vector<std::string>& controls, std::span<const float> face,
                                  Emotion emotion,
                                  std::span<const PlausibilityRule> rules = plausibility_rules());

// One face repaired once: PlausibilityChecker(controls, emotion, rules).repair(face, keep).
int repair(const std::vector<std::string>& controls, std::span<float> face, Emotion emotion,
           std::span<const int> keep = {}, std::span<const PlausibilityRule> rules = plausibility_rules());

}  // namespace mien::evolver
