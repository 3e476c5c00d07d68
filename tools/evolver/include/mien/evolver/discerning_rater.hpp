// mien/evolver/discerning_rater.hpp — the discerning simulated user: the default user
// of `experiment`, `demo` and the sample's bank. Unlike SimRater (kept as it is for
// the Table 29 replay) it behaves as a discerning designer does:
//  - it wants its own variant, not the prototype: one of the emotion's credible faces
//    (credible_faces.hpp) at its own AU levels, often with one personal extra AU, and
//    its own preferred timing (how fast the face reaches its apex);
//  - it marks down every plausibility violation as a person would (plausibility.hpp):
//    an open-mouth sadness is not sadness;
//  - it marks down twitchy motion (large key-to-key jumps, a control that goes up,
//    down and up again);
//  - it complains about near-duplicate eights (the later of two near-identical
//    candidates is rated lower) and counts its complaints;
//  - it rates relatively: the best of a poor eight gets a 3-5, not a 1;
//  - it is satisfied at its threshold (8 by default) and patient for 20 generations.
// Deterministic per seed; the same question gets the same answer (resume-safe).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mien/evolver/apex.hpp"
#include "mien/evolver/plausibility.hpp"
#include "mien/evolver/rater.hpp"

namespace mien::evolver {

struct DiscerningOptions {
  std::uint64_t seed = 1;
  int threshold = 8;          // satisfied when a shown candidate gets at least this
  int patience = 20;          // aborts after this many generations without satisfaction
  double noise = -1;          // rating noise s.d.; < 0: the user's own, in [0.3, 0.7]
  // Apex poses closer than this as a viewer sees them (VisibleMeasure, apex.hpp: largest
  // landmark displacement, in face heights) are near-duplicates.
  double duplicate_distance = kDistinctVisible;
  // > 0: the shape match judged by what a viewer sees, exp(−(D/look)²) with D the
  // VisibleMeasure distance (face heights) of the apex from the wanted face, instead of
  // the AU-weight distance; 2 × kDistinctVisible = 0.04 makes a face a viewer cannot
  // tell from the wanted one side by side a satisfying one. 0 (default): AU weights.
  // An experimental variant, measured in docs/EXPERIMENTS.md, section 1c.
  double look = 0;
};

class DiscerningRater final : public Rater {
 public:
  DiscerningRater(Emotion emotion, std::vector<std::string> controls, DiscerningOptions options);

  RateReply rate(const RateRequest& request) override;
  std::string name() const override;   // "discerning:seed=N"
  int threshold() const { return opt_.threshold; }

  // Absolute judgement of one candidate before relative rating, noise and rounding, in [0,1]:
  // apex shape match × realism × timing × smoothness (the model and its measured
  // constants: discerning_rater.cpp). Throws std::invalid_argument for a key of the
  // wrong size.
  double quality(const std::vector<std::vector<float>>& keyframes) const;
  // The wanted apex face (effective AU weights, one per control).
  const std::vector<float>& wanted() const { return wanted_; }
  // How many shown eights held near-duplicates so far.
  int complaints() const { return complaints_; }

 private:
  Emotion emotion_;
  std::vector<std::string> controls_;
  PlausibilityChecker checker_;  // the table bound to this rig and emotion
  DiscerningOptions opt_;
  std::vector<float> wanted_;
  std::vector<float> wanted_look_;  // wanted_ as a viewer sees it (VisibleMeasure::project)
  std::vector<float> care_;    // per control: 1 for the wanted face's AUs, 0.6 other AUs, 0 composites
  double onset_ = 0.5;        // preferred fraction of the animation to reach the apex
  double noise_sd_ = 0.5;
  int complaints_ = 0;
};

// "discerning", "discerning:seed=3,threshold=8,patience=20,noise=0.5" -> options, by the
// raters' one option parser (rater_options.hpp: its rules, its one-line errors as
// std::invalid_argument).
DiscerningOptions parse_discerning_spec(const std::string& spec);

}  // namespace mien::evolver
