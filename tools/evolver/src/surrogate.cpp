// surrogate.cpp — FANN-backed emotion classifier, training and evaluation (see surrogate.hpp).
#include "mien/evolver/surrogate.hpp"

#include <fann.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include "mien/evolver/random.hpp"

namespace mien::evolver {

namespace {

fann* create_net(int inputs, int hidden) {
  fann* ann = fann_create_standard(3, static_cast<unsigned>(inputs), static_cast<unsigned>(hidden), 1u);
  if (ann == nullptr) throw std::runtime_error("FANN could not create the network");
  fann_set_error_log(reinterpret_cast<struct fann_error*>(ann), nullptr);
  fann_set_activation_function_hidden(ann, FANN_SIGMOID);
  fann_set_activation_function_output(ann, FANN_SIGMOID);
  fann_set_training_algorithm(ann, FANN_TRAIN_RPROP);
  return ann;
}

struct TrainData {
  fann_train_data* d = nullptr;
  ~TrainData() { if (d) fann_destroy_train(d); }
};

}  // namespace

nlohmann::json TrainOptions::to_json() const {
  return {{"hidden", hidden}, {"desired_mse", desired_mse}, {"max_epochs", max_epochs},
          {"test_fraction", test_fraction}, {"seed", seed}};
}

nlohmann::json SurrogateReport::to_json() const {
  nlohmann::json roc = nlohmann::json::array();
  for (const auto& p : test.roc) roc.push_back({{"threshold", p.threshold}, {"tpr", p.tpr}, {"fpr", p.fpr}});
  return {{"emotion", std::string(name_of(emotion))},
          {"train_samples", train_samples},
          {"test_samples", test_samples},
          {"train_positives", train_positives},
          {"test_positives", test_positives},
          {"epochs", epochs},
          {"train_mse", train_mse},
          {"test_mse", test.mse},
          {"true_positive", test.confusion.tp},
          {"false_positive", test.confusion.fp},
          {"true_negative", test.confusion.tn},
          {"false_negative", test.confusion.fn},
          {"tpr", test.confusion.tpr()},
          {"fpr", test.confusion.fpr()},
          {"auc", test.auc},
          {"roc", roc}};
}

Surrogate::Surrogate(Surrogate&& o) noexcept : ann_(o.ann_), inputs_(o.inputs_), hidden_(o.hidden_) {
  o.ann_ = nullptr;
}
Surrogate& Surrogate::operator=(Surrogate&& o) noexcept {
  if (this != &o) {
    if (ann_) fann_destroy(ann_);
    ann_ = o.ann_;
    inputs_ = o.inputs_;
    hidden_ = o.hidden_;
    o.ann_ = nullptr;
  }
  return *this;
}
Surrogate::~Surrogate() {
  if (ann_) fann_destroy(ann_);
}

void split_samples(const std::vector<FaceSample>& all, double test_fraction, std::uint64_t seed,
                   std::vector<FaceSample>& train, std::vector<FaceSample>& test) {
  std::vector<std::size_t> idx(all.size());
  std::iota(idx.begin(), idx.end(), std::size_t{0});
  Rng rng = derive_rng(seed, {kTagSplit});
  std::shuffle(idx.begin(), idx.end(), rng);
  const auto n_test = static_cast<std::size_t>(std::lround(static_cast<double>(all.size()) * test_fraction));
  train.clear();
  test.clear();
  for (std::size_t k = 0; k < idx.size(); ++k) (k < n_test ? test : train).push_back(all[idx[k]]);
}

Surrogate Surrogate::train(Emotion e, const std::vector<FaceSample>& samples, int inputs,
                           const TrainOptions& options, SurrogateReport* report) {
  if (inputs < 1) throw std::invalid_argument("surrogate needs at least one input");
  if (options.hidden < 1) throw std::invalid_argument("surrogate needs at least one hidden neuron");
  for (const auto& s : samples)
    if (static_cast<int>(s.w.size()) != inputs)
      throw std::invalid_argument("a face sample has " + std::to_string(s.w.size()) +
                                  " weights, the network wants " + std::to_string(inputs));
  std::vector<FaceSample> train_set, test_set;
  split_samples(samples, options.test_fraction, options.seed, train_set, test_set);
  const auto pos = std::count_if(train_set.begin(), train_set.end(), [](const FaceSample& s) { return s.positive; });
  if (train_set.size() < 4 || pos == 0 || pos == static_cast<long>(train_set.size()))
    throw std::invalid_argument("training needs positive and negative samples (have " +
                                std::to_string(pos) + " positive of " +
                                std::to_string(train_set.size()) + " for " + std::string(name_of(e)) + ")");

  Surrogate s;
  s.inputs_ = inputs;
  s.hidden_ = options.hidden;
  s.ann_ = create_net(inputs, options.hidden);
  // Initial weights from the run's seed, not from FANN's rand() (reseeded from /dev/urandom).
  Rng rng = derive_rng(options.seed, {kTagSurrogateWeights, static_cast<std::uint64_t>(e)});
  for (unsigned i = 0; i < s.ann_->total_connections; ++i) s.ann_->weights[i] = uniformf(rng, -0.1f, 0.1f);

  TrainData data;
  data.d = fann_create_train(static_cast<unsigned>(train_set.size()), static_cast<unsigned>(inputs), 1u);
  if (data.d == nullptr) throw std::runtime_error("FANN could not allocate training data");
  for (std::size_t i = 0; i < train_set.size(); ++i) {
    std::copy(train_set[i].w.begin(), train_set[i].w.end(), data.d->input[i]);
    data.d->output[i][0] = train_set[i].positive ? 1.0f : 0.0f;
  }
  int epochs = 0;
  float mse = 1.0f;
  while (epochs < options.max_epochs) {
    mse = fann_train_epoch(s.ann_, data.d);
    ++epochs;
    if (options.progress) options.progress(epochs, options.max_epochs);
    if (mse <= options.desired_mse) break;
  }
  if (report) {
    report->emotion = e;
    report->train_samples = static_cast<int>(train_set.size());
    report->test_samples = static_cast<int>(test_set.size());
    report->train_positives = static_cast<int>(pos);
    report->test_positives = static_cast<int>(
        std::count_if(test_set.begin(), test_set.end(), [](const FaceSample& x) { return x.positive; }));
    report->epochs = epochs;
    report->train_mse = mse;
    report->test = s.evaluate(test_set);
  }
  return s;
}

Surrogate Surrogate::from_weights(int inputs, int hidden, std::span<const float> weights) {
  Surrogate s;
  s.inputs_ = inputs;
  s.hidden_ = hidden;
  s.ann_ = create_net(inputs, hidden);
  if (weights.size() != s.ann_->total_connections)
    throw std::invalid_argument("stored surrogate has " + std::to_string(weights.size()) +
                                " weights, a " + std::to_string(inputs) + "-" + std::to_string(hidden) +
                                "-1 network has " + std::to_string(s.ann_->total_connections));
  std::copy(weights.begin(), weights.end(), s.ann_->weights);
  return s;
}

std::vector<float> Surrogate::weights() const {
  if (!ann_) return {};
  return std::vector<float>(ann_->weights, ann_->weights + ann_->total_connections);
}

Surrogate Surrogate::clone() const {
  Surrogate s;
  if (!ann_) return s;
  s.ann_ = fann_copy(ann_);
  if (s.ann_ == nullptr) throw std::runtime_error("FANN could not copy the network");
  s.inputs_ = inputs_;
  s.hidden_ = hidden_;
  return s;
}

float Surrogate::score(std::span<const float> gene) {
  if (!ann_ || static_cast<int>(gene.size()) != inputs_) return 0.0f;
  // fann_run takes a non-const pointer but only reads the input.
  const fann_type* out = fann_run(ann_, const_cast<fann_type*>(gene.data()));
  return std::clamp(out[0], 0.0f, 1.0f);
}

Evaluation Surrogate::evaluate(const std::vector<FaceSample>& samples) {
  Evaluation ev;
  std::vector<float> pos, neg;
  double se = 0;
  for (const auto& s : samples) {
    const float y = score(s.w);
    const double t = s.positive ? 1.0 : 0.0;
    se += (y - t) * (y - t);
    (s.positive ? pos : neg).push_back(y);
    const bool said = y >= 0.5f;
    if (s.positive) (said ? ev.confusion.tp : ev.confusion.fn)++;
    else (said ? ev.confusion.fp : ev.confusion.tn)++;
  }
  if (!samples.empty()) ev.mse = se / static_cast<double>(samples.size());
  // AUC by ranks (Mann-Whitney U), ties count one half.
  if (!pos.empty() && !neg.empty()) {
    std::sort(neg.begin(), neg.end());
    double u = 0;
    for (float p : pos) {
      const auto lo = std::lower_bound(neg.begin(), neg.end(), p);
      const auto hi = std::upper_bound(neg.begin(), neg.end(), p);
      u += static_cast<double>(lo - neg.begin()) + 0.5 * static_cast<double>(hi - lo);
    }
    ev.auc = u / (static_cast<double>(pos.size()) * static_cast<double>(neg.size()));
  }
  for (int k = 20; k >= 0; --k) {
    const double th = k / 20.0;
    Confusion c;
    for (float p : pos) (p >= th ? c.tp : c.fn)++;
    for (float n : neg) (n >= th ? c.fp : c.tn)++;
    ev.roc.push_back({th, c.tpr(), c.fpr()});
  }
  return ev;
}

}  // namespace mien::evolver
