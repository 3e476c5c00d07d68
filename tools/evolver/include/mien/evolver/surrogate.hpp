// mien/evolver/surrogate.hpp — the surrogate fitness function: one FANN multilayer
// perceptron per emotion (default 39-30-1, sigmoid, RPROP) classifying a single face
// as showing the emotion or not, its training on face samples with an 80/20 split,
// and the quality report of the dissertation's Tables 15-21 (confusion matrix,
// TPR/FPR, ROC points, AUC).
//
// FANN facts this respects: fann_create_* reseeds rand() from /dev/urandom, so the
// initial weights are written from the run's own seeded stream; fann_run writes into
// the network, so a Surrogate is never shared between threads (clone() one per
// thread); only the C API is used (FANN::neural_net's copy constructor is broken in
// 2.2.0); <fann.h> (float) is linked with libfann (float), as pkg-config gives.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include <nlohmann/json.hpp>

#include "mien/emotion.hpp"
#include "mien/evolver/population.hpp"
#include "mien/evolver/samples.hpp"

struct fann;

namespace mien::evolver {

struct TrainOptions {
  int hidden = 30;
  double desired_mse = 0.001;  // stop when the training MSE reaches this ...
  int max_epochs = 600;        // ... or after this many RPROP epochs
  double test_fraction = 0.2;  // held-out share (the dissertation's 80/20)
  std::uint64_t seed = 1;      // split and initial weights
  // Called after every epoch with (epochs done, max_epochs); not part of to_json().
  std::function<void(int, int)> progress;
  nlohmann::json to_json() const;
};

struct Confusion {
  int tp = 0, fp = 0, tn = 0, fn = 0;
  double tpr() const { return tp + fn > 0 ? static_cast<double>(tp) / (tp + fn) : 0.0; }
  double fpr() const { return fp + tn > 0 ? static_cast<double>(fp) / (fp + tn) : 0.0; }
};

struct RocPoint {
  double threshold = 0, tpr = 0, fpr = 0;
};

struct Evaluation {
  Confusion confusion;          // at threshold 0.5
  double mse = 0;
  double auc = 0;               // Mann-Whitney: P(score(pos) > score(neg)), ties 1/2
  std::vector<RocPoint> roc;    // thresholds 1.0, 0.95, ..., 0.0
};

struct SurrogateReport {
  Emotion emotion = Emotion::Neutral;
  int train_samples = 0, test_samples = 0;
  int train_positives = 0, test_positives = 0;
  int epochs = 0;
  double train_mse = 0;
  Evaluation test;
  nlohmann::json to_json() const;
};

class Surrogate final : public GeneScorer {
 public:
  Surrogate() = default;
  Surrogate(const Surrogate&) = delete;
  Surrogate& operator=(const Surrogate&) = delete;
  Surrogate(Surrogate&& o) noexcept;
  Surrogate& operator=(Surrogate&& o) noexcept;
  ~Surrogate() override;

  // Trains a fresh network on `samples` (each with `inputs` weights); fills `report`
  // with the held-out evaluation. Throws std::invalid_argument when there are too few
  // samples or no positives/negatives, std::runtime_error when FANN fails.
  static Surrogate train(Emotion e, const std::vector<FaceSample>& samples, int inputs,
                         const TrainOptions& options, SurrogateReport* report);
  // A network from stored weights (topology inputs-hidden-1).
  static Surrogate from_weights(int inputs, int hidden, std::span<const float> weights);

  bool valid() const { return ann_ != nullptr; }
  int inputs() const { return inputs_; }
  int hidden() const { return hidden_; }
  std::vector<float> weights() const;
  Surrogate clone() const;  // an independent copy for another thread

  float score(std::span<const float> gene) override;  // classifier output in [0,1]
  Evaluation evaluate(const std::vector<FaceSample>& samples);

 private:
  fann* ann_ = nullptr;
  int inputs_ = 0;
  int hidden_ = 0;
};

// Deterministic stratified-free 80/20 split: indices shuffled with `seed`.
void split_samples(const std::vector<FaceSample>& all, double test_fraction, std::uint64_t seed,
                   std::vector<FaceSample>& train, std::vector<FaceSample>& test);

}  // namespace mien::evolver
