// mien/evolver/sim_rater.hpp — built-in simulated users for tests and experiments.
// Each is seeded and has its own hidden idea of the variant it wants (the emotion's
// Table-5 AUs at its own intensities, one of each "or" pair, and a personal touch of
// one to three other controls), judges the face as seen (composites folded into their
// AUs), penalises implausible or contradictory faces, exaggeration and jerky motion,
// adds noise, answers in whole ratings 1..10, is satisfied when a shown candidate
// reaches its threshold and gives up after its patience runs out. Its model
// deliberately shares nothing with the surrogate (a distance to a hidden target, not
// a classifier trained on prototypes), so a good rating is not circular.
#pragma once

#include <cstdint>
#include <vector>

#include "mien/evolver/rater.hpp"

namespace mien::evolver {

struct SimUserOptions {
  std::uint64_t seed = 1;
  int threshold = 0;          // satisfied when a shown candidate gets at least this;
                              // 0: the user's own, drawn in 6..8 (the dissertation's
                              // converged runs were rated 6-10, Appendix A)
  int patience = 5;           // aborts after this many generations without satisfaction
  double noise = -1;          // rating noise s.d.; < 0: the user's own, drawn in [0.4, 0.9]
  double tolerance = 1.0;     // how far (distance, see quality()) a face may be off and still please
  bool add_samples = false;   // adds keys of very good / very bad candidates to the sample sets
  bool retrain = false;       // and asks for retraining when it added some
};

class SimRater final : public Rater {
 public:
  SimRater(Emotion emotion, std::vector<std::string> controls, SimUserOptions options);

  RateReply rate(const RateRequest& request) override;
  std::string name() const override;
  int threshold() const { return threshold_; }

  // The user's judgement of one candidate before noise and rounding, in [0,1].
  double quality(const std::vector<std::vector<float>>& keyframes) const;
  // The hidden face this user wants (effective AU weights, one per control).
  const std::vector<float>& wanted() const { return wanted_; }

 private:
  Emotion emotion_;
  std::vector<std::string> controls_;
  SimUserOptions opt_;
  std::vector<float> wanted_;
  std::vector<float> weight_;  // how much the user cares about each control
  std::vector<bool> core_;     // controls of the wanted face (else: should stay still)
  double noise_sd_ = 0.6;
  int threshold_ = 8;
  int best_so_far_ = 0;
};

// "sim", "sim:seed=3", "sim:seed=3,threshold=7,patience=6,samples=1" -> options, by the
// raters' one option parser (rater_options.hpp: its rules, its one-line errors as
// std::invalid_argument).
SimUserOptions parse_sim_spec(const std::string& spec);

}  // namespace mien::evolver
