// mien/evolver/mien_population.hpp — the `mien` strategy (docs/evolver.md, "The mien
// strategy"): one run's population of motions (motion.hpp) that
//  - starts around the emotion's credible faces (credible_faces.hpp), the bank's
//    variants and the designer's samples, each with personal variation of intensity
//    and sometimes one plausible extra AU — never uniform [0,1];
//  - is repaired against the plausibility table (plausibility.hpp) and the emotion's
//    signature (signature.hpp) after every operator, so no candidate ever shows a
//    contradictory face or one that lacks the AUs its emotion needs to read;
//  - learns this designer from every rating (designer_model.hpp: GP regression with the
//    surrogate as prior mean) and shows the eight with the highest expected
//    improvement, no two closer than kDistinctVisible by what a viewer sees (apex.hpp:
//    VisibleMeasure, landmark displacement on the default head's mesh);
//  - breeds an evolution strategy around the best-rated motions so far: recombination
//    of the best three, mutation of the best with a step that shrinks as ratings rise,
//    and fresh credible starts for exploration.
// Every random step draws from a stream derived from (seed, generation, purpose); the
// rated members of earlier generations (its memory of the designer) travel in the
// snapshot, so a restored population continues exactly as the uninterrupted one.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mien/evolver/apex.hpp"
#include "mien/evolver/designer_model.hpp"
#include "mien/evolver/motion.hpp"
#include "mien/evolver/plausibility.hpp"
#include "mien/evolver/signature.hpp"
#include "mien/evolver/strategy.hpp"

namespace mien::evolver {

// Documented rating thresholds at which a rated candidate becomes a surrogate sample
// (its apex key): >= kPositiveRating a positive, <= kNegativeRating a negative.
inline constexpr int kPositiveRating = 7;
inline constexpr int kNegativeRating = 3;

class MienPopulation final : public RunPopulation {
 public:
  MienPopulation(GaParams params, std::vector<std::string> controls, std::vector<StartFace> start = {});
  // A restored population (`stop` is checked while its members' features are computed).
  MienPopulation(GaParams params, std::vector<std::string> controls, std::vector<StartFace> start,
                 int generation, std::vector<Chromosome> members, std::vector<Chromosome> archive,
                 std::uint64_t next_id, const RunStop& stop = {});

  int generation() const override { return generation_; }
  std::uint64_t next_id() const override { return next_id_; }
  std::vector<Chromosome>& members() override { return members_; }
  const std::vector<Chromosome>& members() const override { return members_; }
  const std::vector<Chromosome>& archive() const override { return archive_; }
  void score(GeneScorer* scorer, const RunStop& stop = {}) override;
  std::vector<std::size_t> shown(const RunStop& stop = {}) const override;
  void rate(std::size_t index, int rating) override;
  void next_generation(const RunStop& stop = {}) override;
  GenerationStats stats() const override;

  const std::vector<int>& evolving() const { return evolving_; }
  // The designer model fitted on every rating so far (archive and this generation).
  const DesignerModel& model() const;
  // The model's prediction for a chromosome of this run (scored or not).
  Prediction predict(const Chromosome& c) const;

 private:
  struct Features {
    std::vector<float> apex;  // over the evolving controls
    std::vector<float> x;     // apex + timing: the model's input
    std::vector<float> look;  // the apex as a viewer sees it (VisibleMeasure::project)
  };
  void set_up();  // what both constructors derive from params, controls and start
  Features features(const Chromosome& c) const;
  // The features of `members`, one per member (checks `stop`).
  std::vector<Features> features_of(const std::vector<Chromosome>& members, const RunStop& stop,
                                    std::string_view where) const;
  void breed(const RunStop& stop);  // next_generation() without the roll-back of a stop
  void archive_changed();  // recomputes ranked_ after archive_ grew
  float prior(const Chromosome& c) const;
  Chromosome fresh(Rng& rng);
  Chromosome child_of(const Motion& m);
  void mutate(Motion& m, double sigma, Rng& rng) const;
  void fit(bool with_current) const;

  GaParams params_;
  std::vector<std::string> controls_;
  std::vector<StartFace> start_;
  PlausibilityChecker checker_;        // the table bound to this rig and emotion
  SignatureChecker signature_;         // the emotion's signature (signature.hpp) on this rig
  const VisibleMeasure* visible_ = nullptr;  // the default head's landmarks for these controls
  std::vector<int> evolving_;
  std::vector<int> keep_aus_;          // the emotion's Table-5, prototype and signature AUs
  std::vector<Region> regions_;
  std::vector<int> extras_;            // plausible extra AUs (control indices) in the set
  int generation_ = 1;
  std::uint64_t next_id_ = 1;
  std::size_t plain_ = 0;              // generation 1: members [0, plain_) are the credible faces as tabled
  std::vector<Chromosome> members_;
  std::vector<Chromosome> archive_;
  // Derived state, computed once per chromosome: the model's features of members_[i]
  // and archive_[i] (from their weights, which nothing outside changes — a Session only
  // resets surrogate scores), and archive_ ranked best first (rating, then newest).
  std::vector<Features> feats_;
  std::vector<Features> archive_feats_;
  std::vector<std::size_t> ranked_;
  mutable DesignerModel model_;
  mutable int model_state_ = -1;       // -1 stale, 0 fitted on archive, 1 with current ratings
  mutable std::optional<std::vector<std::size_t>> shown_;
};

}  // namespace mien::evolver
